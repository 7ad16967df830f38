"""Idiom invariance: a bundled loop mechanism written another equivalent way gives the same answers.

Every model of ``models/`` with loops is rewritten by the idioms of :mod:`tests._idioms`
(a ball as a loop, as three revolutes or three continuous joints through massless links;
a universal as a loop or as two revolutes; a point contact's slides as R–P–P; massless
links with a zero mass; the loop cut at another joint; the tree hung from another link;
the whole mechanism as MJCF read back through MuJoCo) and analysed at the reference pose.
F_N, C_N, idle, mobility and the joints that carry the self-stress states (the union over
the states, a basis-free set, named as in the original file) must not change.

Rewriting kinds that fail because of an open bug are marked ``xfail``
(``strict=False``) through :data:`KNOWN_BUGS`; remove a kind from it when its bug is fixed.
"""

from __future__ import annotations

import functools
import random
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

import mechscrew
import mechscrew.exceptions
import urdf_ext
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

from ._builders import block_on_table
from ._idioms import KINDS, NotApplicableError, apply
from ._idioms_mjcf import to_mjcf_text
from ._mechanism_text import Rewritten, canonical, parse

MODELS = Path(__file__).resolve().parents[1] / "models"
LOOP_MODELS = tuple(sorted(p.stem for p in MODELS.glob("*.urdf") if "<loop" in p.read_text()))
#: Every rewriting kind: the structural ones, then the export to MJCF.
ALL_KINDS = (*KINDS, "mjcf")

#: Rewriting kinds that fail because of an open bug, with the bug: marked ``xfail`` (not strict)
#: and kept out of the compositions of the other kinds. Empty: every kind passes on every
#: bundled loop model. Before the fold and idle fixes of issue 20 were merged, three kinds
#: failed: ``ball_continuous`` (the fold took only nq = 1 joints: the RSSR, RSSP, Delta,
#: 6-SPS and S-R-S legs lost their idle spins), ``reroot`` (idle tried only groups cut off by
#: two joints, and a hung leg's floating joint is a third: 6-SPS and S-R-S legs idle 5 of 6)
#: and ``cut_elsewhere`` (the humanoid's pose-only coaxial spins, counted idle 3, 2 or 0
#: depending on the tree).
KNOWN_BUGS: dict[str, str] = {}
#: Kinds that may be composed with the kind under test (those without a known bug).
COMPANIONS = tuple(k for k in KINDS if k not in KNOWN_BUGS)


def _marked(kind: str) -> object:
    reason = KNOWN_BUGS.get(kind)
    return pytest.param(kind, marks=pytest.mark.xfail(strict=False, reason=reason)) if reason else kind


@dataclass(frozen=True)
class Answer:
    """What must not depend on the idiom: the counts and the joints of the self-stresses."""

    net_freedom: int
    redundant_constraints: int
    idle: int
    mobility: int
    stressed: frozenset[str]


def _answer(path: Path, names: dict[str, str] | None) -> Answer:
    analysis = mechscrew.analyse(urdf_ext.load(path), close_reference=True)
    c = analysis.local.counts
    mapped = names or {}
    stressed = frozenset(mapped.get(j, f"?{j}") for r in analysis.local.redundancies for j in r.joints)
    return Answer(c.net_freedom, c.redundant_constraints, c.idle, c.mobility, stressed)


@functools.cache
def _text(model: str) -> str:
    return (MODELS / f"{model}.urdf").read_text()


@functools.cache
def _original(model: str) -> Answer:
    return _answer(MODELS / f"{model}.urdf", canonical(parse(_text(model))))


@functools.cache
def _applicable(kind: str) -> tuple[str, ...]:
    """Bundled loop models the rewriting has something to rewrite in."""
    if kind == "mjcf":
        return LOOP_MODELS
    out = []
    for model in LOOP_MODELS:
        try:
            KINDS[kind](parse(_text(model)), random.Random(0))
        except NotApplicableError:
            continue
        out.append(model)
    return tuple(out)


def _rewrite(model: str, steps: list[str], seed: int, workdir: Path, mjcf: bool) -> tuple[Rewritten, Path]:
    rewritten = apply(_text(model), steps, seed, workdir, mjcf=mjcf)
    path = workdir / f"{model}-{'-'.join(rewritten.steps)}-{seed}{rewritten.suffix}"
    path.write_text(rewritten.text)
    return rewritten, path


def _check(model: str, steps: list[str], seed: int, workdir: Path, mjcf: bool = False) -> None:
    rewritten, path = _rewrite(model, steps, seed, workdir, mjcf)
    assert _answer(path, dict(rewritten.names)) == _original(model), (
        f"{model} rewritten by {' → '.join(rewritten.steps)} (seed {seed}, {path})")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("idioms")


@pytest.mark.parametrize("kind", [_marked(k) for k in ALL_KINDS])
# No shrinking: the first failing example is reported as it is (its message names the model,
# the rewritings and the file), and a known bug does not cost a search for a smaller one.
@settings(max_examples=24, deadline=None, derandomize=True, database=None, phases=[Phase.explicit, Phase.generate],
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
@pytest.mark.slow
def test_idiom_invariance(kind: str, data: st.DataObject, workdir: Path) -> None:
    """A model rewritten by ``kind`` composed with up to two other rewritings keeps its answers."""
    model = data.draw(st.sampled_from(_applicable(kind)), label="model")
    companions = data.draw(st.lists(st.sampled_from(COMPANIONS), max_size=2), label="companions")
    seed = data.draw(st.integers(0, 2**16), label="seed")
    if kind == "mjcf":
        steps, mjcf = companions, True
    else:
        at = data.draw(st.integers(0, len(companions)), label="position")
        steps, mjcf = [*companions[:at], kind, *companions[at:]], False
    try:
        rewritten, path = _rewrite(model, steps, seed, workdir, mjcf)
    except NotApplicableError:
        assume(False)
        return
    assume(mjcf or kind in rewritten.steps)  # the companions may leave it nothing to rewrite
    assert _answer(path, dict(rewritten.names)) == _original(model), (
        f"{model} rewritten by {' → '.join(rewritten.steps)} (seed {seed}, {path})")


@pytest.mark.parametrize("kind", [_marked(k) for k in ALL_KINDS])
@pytest.mark.slow
def test_every_model(kind: str, workdir: Path) -> None:
    """Every bundled loop model the rewriting applies to, rewritten by it alone (three seeds), keeps its answers."""
    failures = []
    for model in _applicable(kind):
        for seed in (0, 1, 2):
            rewritten, path = _rewrite(model, [] if kind == "mjcf" else [kind], seed, workdir, kind == "mjcf")
            got, want = _answer(path, dict(rewritten.names)), _original(model)
            if got != want:
                failures.append(f"{model} (seed {seed}): {want} → {got} ({path})")
            if kind in ("mjcf", "zero_mass"):
                break  # the same file whatever the seed
    assert not failures, "\n".join(failures)


def test_every_kind_applies() -> None:
    """No rewriting is vacuous: each has bundled models to rewrite (at least those of today's library)."""
    counts = {kind: len(_applicable(kind)) for kind in ALL_KINDS}
    assert len(LOOP_MODELS) >= 33
    assert counts["cut_elsewhere"] == counts["reroot"] == counts["mjcf"] == len(LOOP_MODELS)
    assert counts["ball_revolutes"] >= 9 and counts["ball_loop"] >= 14 and counts["ball_continuous"] >= 14
    assert counts["zero_mass"] >= 21
    assert {"gough_stewart_6ups", "hooke_skew", "tsai_3upu", "tsai_3upu_base_plane"} <= set(_applicable("universal"))
    assert {"stool_point_feet", "table_point_feet", "kelvin_six_contacts"} <= set(_applicable("contact_rpp"))


def _structure(text: str) -> dict[tuple[str, str], int]:
    root = urdf_ext._xml.parse_bytes(text.encode(), "<test>")
    out: dict[tuple[str, str], int] = {}
    for element in root:
        if isinstance(element.tag, str) and element.tag in ("joint", "loop"):
            key = (element.tag, str(element.get("type")))
            out[key] = out.get(key, 0) + 1
    return out


@pytest.mark.parametrize(("kind", "model", "change", "joints"), [
    # rssr: R1, R2 revolute; S1 three revolutes in the tree, S2 a spherical loop.
    ("ball_revolutes", "rssr", {("joint", "revolute"): 3 - 1, ("loop", "spherical"): -1, ("loop", "revolute"): 1},
     {"S2_rx", "S2_ry", "S2_rz"}),
    ("ball_loop", "rssr", {}, {"S2_rx", "S2_ry", "S2_rz"}),  # S1 out as a loop, S2 in as three revolutes
    ("ball_continuous", "rssp", {("joint", "revolute"): -3, ("joint", "continuous"): 3}, {"S1_rx"}),
    ("universal", "hooke_skew", {("joint", "revolute"): 2 - 1, ("loop", "universal"): -1, ("loop", "revolute"): 1},
     {"U_r1", "U_r2"}),
    # the tree contact: two slides then three turns, now a turn, two slides, two turns
    ("contact_rpp", "stool_point_feet", {}, {"foot0_rn", "foot0_tu", "foot0_tw", "foot0_ru", "foot0_rw"}),
    ("zero_mass", "rssr", {}, {"S1_rx"}),
    ("reroot", "four_bar", {("joint", "floating"): 1, ("loop", "fixed"): 1}, {"idiom_float"}),
    ("cut_elsewhere", "four_bar", {}, {"B"}),  # the loop pin B into the tree, another pin out
])
def test_rewriting_rewrites(kind: str, model: str, change: dict[tuple[str, str], int], joints: set[str],
                            workdir: Path) -> None:
    """Each rewriting changes the file's joints and loops as it says (a rewriting doing nothing would pass)."""
    before = _structure(_text(model))
    rewritten, _ = _rewrite(model, [kind], 0, workdir, False)
    after = _structure(rewritten.text)
    keys = set(before) | set(after)
    delta = {k: after.get(k, 0) - before.get(k, 0) for k in keys if after.get(k, 0) != before.get(k, 0)}
    assert delta == change
    tree_joints = {str(e.get("name")) for e in urdf_ext._xml.parse_bytes(rewritten.text.encode(), "<test>")
                   if e.tag == "joint"}
    assert joints <= tree_joints
    assert rewritten.text != _text(model)


def _placements(path: Path) -> tuple[dict[str, np.ndarray], float, np.ndarray]:
    """World placement of every tree joint, the mass and the centre of mass at the reference pose.

    The mass counts every body, the ground's too (Pinocchio keeps the root link's inertia
    on the universe, which ``computeTotalMass`` leaves out).
    """
    model = urdf_ext.load(path)
    tree = model.tree
    data = tree.createData()
    pin.forwardKinematics(tree, data, model.q_ref)
    joints = {tree.names[j]: np.asarray(data.oMi[j].homogeneous) for j in range(1, tree.njoints)}
    masses = [float(tree.inertias[j].mass) for j in range(tree.njoints)]
    moments = [m * np.asarray(data.oMi[j].act(tree.inertias[j].lever)) for j, m in enumerate(masses)]
    return joints, sum(masses), np.sum(moments, axis=0) / sum(masses)


@pytest.mark.parametrize(("kind", "model", "kept"), [
    ("ball_loop", "rssr", 2), ("ball_revolutes", "rssp", 2), ("ball_continuous", "delta", 24),
    ("universal", "tsai_3upu", 9), ("contact_rpp", "table_point_feet", 0), ("zero_mass", "gough_stewart_6sps", 27),
    ("cut_elsewhere", "watt_six_bar", 4), ("cut_elsewhere", "delta", 21), ("reroot", "rssr", 5),
    ("reroot", "tsai_3upu", 11), ("reroot", "watt_six_bar", 5), ("reroot", "human_shoulder", 7),
])
def test_nothing_moves(kind: str, model: str, kept: int, workdir: Path) -> None:
    """Joints kept by name stay where they were in the world (reversed ones too); mass and centre of mass stay.

    ``kept``: how many tree joints keep their name (a point contact rewritten keeps none:
    the table's top then shows only through the centre of mass).
    """
    rewritten, path = _rewrite(model, [kind], 3, workdir, False)
    joints, mass, com = _placements(path)
    old_joints, old_mass, old_com = _placements(MODELS / f"{model}.urdf")
    shared = set(joints) & set(old_joints)
    assert len(shared) == kept
    for name in shared:
        np.testing.assert_allclose(joints[name], old_joints[name], atol=1e-12, err_msg=name)
    assert mass == pytest.approx(old_mass, abs=1e-12)
    np.testing.assert_allclose(com, old_com, atol=1e-12)
    assert not np.allclose(com, 0.0)  # a centre of mass at the origin would not show a link moved


def test_a_wrong_rewriting_is_caught(workdir: Path) -> None:
    """The comparison sees a change of mechanism: the RSSR with its loop ball made a revolute loses its idle spin."""
    text = _text("rssr").replace('<loop name="S2" type="spherical">', '<loop name="S2" type="revolute">')
    path = workdir / "rssr-wrong.urdf"
    path.write_text(text)
    got = _answer(path, canonical(parse(text)))
    assert got != _original("rssr")
    assert got.idle == 0 and _original("rssr").idle == 1




@pytest.mark.parametrize(("chord", "steps"), [
    pytest.param(chord, steps, id=f"{chord}-{'+'.join(steps)}") for chord in ("R", "E")
    for steps in (["contact_rpp"], ["cut_elsewhere"], ["reroot"], ["contact_rpp", "reroot"])
] + [pytest.param("R", [], id="R-mjcf"),
     pytest.param("E", [], id="E-mjcf")])
def test_planar_pair(chord: str, steps: list[str], workdir: Path) -> None:
    """A planar pair, which no bundled model has: the block of ``tests/_builders`` on a planar pair E
    (normal tilted) and a pin R parallel to its normal, with E in the tree (URDF's planar joint) or
    as a loop. The block only turns about R: F_N 1; E and R each forbid the two tilts and R the
    slides too, so C_N = 6 − 3 = 3, all carried by E and R. Written R–P–P, cut at the other
    joint, hung from the block, as MJCF (``[]``): the same."""
    text = to_urdfplus(block_on_table((0.2, 0.3, 1.0)), chords=(chord,))
    original = workdir / f"block-{chord}.urdf"
    original.write_text(text)
    want = _answer(original, canonical(parse(text)))
    assert want == Answer(1, 3, 0, 1, frozenset({"E", "R"}))
    rewritten = apply(text, steps, 0, workdir, mjcf=not steps)
    path = workdir / f"block-{chord}-{'-'.join(rewritten.steps)}{rewritten.suffix}"
    path.write_text(rewritten.text)
    assert _answer(path, dict(rewritten.names)) == want, path


@pytest.mark.parametrize("chord", ["R", "E", pytest.param("W")])
def test_weld_is_one_body(chord: str, workdir: Path) -> None:
    """The block of :func:`test_planar_pair` with its pin R in a bearing welded (W, fixed) to the
    ground: the weld as a tree joint (Pinocchio merges the bearing into the ground) or as a loop,
    the block still turns about R as the output, with nothing idle."""
    n = (0.2, 0.3, 1.0)
    spec = MechanismSpec("block_welded_bearing", ("ground", "block", "bearing"), (
        JointSpec("E", "planar", "ground", "block", (0.2, 0.1, 0.0), n),
        JointSpec("R", "revolute", "block", "bearing", (1.0, 0.5, 0.3), n),
        JointSpec("W", "fixed", "bearing", "ground", (1.0, 0.5, 0.3)),
    ))
    text = to_urdfplus(spec, chords=(chord,))
    path = workdir / f"block-welded-{chord}.urdf"
    path.write_text(text)
    got = _answer(path, canonical(parse(text)))
    assert (got.net_freedom, got.redundant_constraints, got.idle, got.mobility) == (1, 3, 0, 1)


#: Loop kinds no MuJoCo equality represents when they keep a rotation row or allow a slide.
NO_EQUALITY = {"prismatic", "cylindrical", "universal", "planar", "sphere_cylinder", "point_contact", "helical"}


@pytest.mark.slow
def test_default_mjcf_export_keeps_the_motion(workdir: Path) -> None:
    """``to_mjcf`` as a user runs it (the file's tree, the independent rows only) keeps F_N, or refuses.

    Dropping redundant rows may lower C_N (that is the export's purpose), never the motion.
    A ``weld`` for a pin or a ``connect`` for a contact would lock the loop's own freedoms
    (it did: Bennett, Hooke, both 3-UPU, the humanoid, the quadruped, the RSRC and the
    contact models lost F_N); a pin keeping a rotation row is two connects on its axis, and
    a loop no equality can write is refused, naming it.
    """
    exported, refused, failures = [], [], []
    for model in LOOP_MODELS:
        try:
            rewritten = to_mjcf_text(parse(_text(model)), workdir, exact=False)
        except mechscrew.exceptions.OutputError as err:
            assert "MuJoCo has no equality" in str(err), model
            kinds = {lp.kind for lp in urdf_ext.load(MODELS / f"{model}.urdf").loops}
            assert kinds & NO_EQUALITY, (model, kinds)
            refused.append(model)
            continue
        path = workdir / f"{model}-default-mjcf.xml"
        path.write_text(rewritten.text)
        got, want = _answer(path, dict(rewritten.names)), _original(model)
        if got.net_freedom != want.net_freedom:
            failures.append(f"{model}: F_N {want.net_freedom} → {got.net_freedom}")
        exported.append(model)
    assert not failures, "\n".join(failures)
    assert {"bennett", "humanoid_double_support", "quadruped_point_feet", "slider_crank_rsrc"} <= set(exported)
    assert {"hooke_skew", "tsai_3upu", "stool_point_feet", "table_point_feet"} <= set(refused)
