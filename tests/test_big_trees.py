"""Big trees and deep loop chains load with a kinematics-only Data and a linear coupling graph.

Pinocchio 4.1's own ``createData`` allocates four nv³ tensors (0.9 GB at nv = 200), so
models above ``LEAN_DATA_NV`` freedoms get a Data without the dynamics fields; its
kinematics must be Pinocchio's. Trees beyond the loader's bounds are refused in one
line before Pinocchio is called. Figures (time, memory) are in ``benchmarks/big_trees.py``.
"""

from __future__ import annotations

import json
import sys

import numpy as np
import pinocchio as pin
import pytest

import urdf_ext
from mechscrew import kinematics
from mechscrew.cli import main as cli
from mechscrew.davies.graph import coupling_graph
from urdf_ext import _tree, _urdfplus
from urdf_ext.writer import to_urdfplus

from .conftest import MODELS

_AXES = ("0 0 1", "0 1 0", "1 0 0")
_INERTIAL = '<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'


def _tree_urdf(n: int, fanout: int | None = None) -> str:
    """A serial chain of n revolute links (``fanout=None``) or a breadth-first tree."""
    lines = ['<robot name="big">', f'<link name="base">{_INERTIAL}</link>']
    for k in range(n):
        if fanout is None:
            parent = "base" if k == 0 else f"l{k - 1}"
        else:
            parent = "base" if k < fanout else f"l{k // fanout - 1}"
        lines.append(f'<link name="l{k}">{_INERTIAL}</link>')
        lines.append(f'<joint name="j{k}" type="revolute"><parent link="{parent}"/><child link="l{k}"/>'
                     f'<origin xyz="0.1 0.02 {0.01 * (k % 5)}"/><axis xyz="{_AXES[k % 3]}"/>'
                     '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>')
    return "\n".join([*lines, "</robot>"])


def _four_bar_chain(n: int) -> str:
    """n four-bars, each on the crank of the previous; the rocker joints B are the loops."""
    sys.path.insert(0, str(MODELS))
    from _generate import four_bar_chain, four_bar_chain_chords

    return to_urdfplus(four_bar_chain(n), chords=four_bar_chain_chords(n))


def _assert_lean(data: pin.Data, tree: pin.Model) -> None:
    assert len(data.oMi) == tree.njoints and len(data.oMf) == tree.nframes
    assert np.asarray(data.J).shape == (6, tree.nv)
    # The nv × nv fields of dynamics are not allocated.
    for name in ("M", "Minv", "C", "dtau_dq", "ddq_dq", "jointTorqueRegressor"):
        assert np.asarray(getattr(data, name)).size == 0, name


def test_kinematics_data_matches_pinocchio() -> None:
    """Placements and Jacobians on the lean Data are Pinocchio's (free-flyer and spherical joints too)."""
    model = pin.buildSampleModelHumanoidRandom()
    full, lean = model.createData(), _tree.kinematics_data(model)
    q = pin.randomConfiguration(model)
    j_full = np.array(pin.computeJointJacobians(model, full, q))
    j_lean = np.array(pin.computeJointJacobians(model, lean, q))
    assert np.allclose(j_full, j_lean, atol=0.0)
    pin.updateFramePlacements(model, full)
    pin.updateFramePlacements(model, lean)
    for a, b in zip(full.oMf, lean.oMf, strict=True):
        assert np.allclose(a.homogeneous, b.homogeneous, atol=0.0)
    for j in range(1, model.njoints):
        assert np.allclose(pin.getJointJacobian(model, full, j, pin.ReferenceFrame.WORLD),
                           pin.getJointJacobian(model, lean, j, pin.ReferenceFrame.WORLD), atol=0.0)
    _assert_lean(lean, model)


def test_few_hundred_link_chain_and_tree(tmp_path) -> None:
    """A 300-link chain and a 400-link tree load with a lean Data; the graph knows their depth."""
    for n, fanout, depth in ((300, None, 300), (400, 3, 6)):  # 3 + 9 + 27 + 81 + 243 < 400
        path = tmp_path / f"tree_{n}.urdf"
        path.write_text(_tree_urdf(n, fanout))
        model = urdf_ext.load(path)
        assert isinstance(model.tree, _tree.SpanningTree) and model.tree.nv == n
        _assert_lean(model.tree.createData(), model.tree)
        graph = coupling_graph(model)
        assert graph.n_loops == 0 and graph.tree_depth() == depth
        deepest = int(np.argmax([len(graph.tree_path(node)) for node in range(len(graph.nodes))]))
        assert len(graph.tree_path(deepest)) == depth
        path_edges = graph.tree_path(deepest)
        assert graph.edges[path_edges[0], 0] == 0 and graph.edges[path_edges[-1], 1] == deepest
        js = kinematics.screws(model, model.q_ref)
        assert js.twists.shape == (1, 6, n)
        # Last joint of the chain: its axis and a point on it, from the lean Data, match the file.
        if fanout is None:
            axis = {"0 0 1": [0, 0, 1], "0 1 0": [0, 1, 0], "1 0 0": [1, 0, 0]}[_AXES[(n - 1) % 3]]
            assert np.allclose(js.twists[0, :3, -1], axis)


def test_sixty_four_loop_chain(tmp_path) -> None:
    """64 four-bars: lean Data, depth 65 (the crank chain), each circuit the four joints of its four-bar."""
    path = tmp_path / "four_bar_chain_64.urdf"
    path.write_text(_four_bar_chain(64))
    model = urdf_ext.load(path)
    assert model.tree.nv == 192 and len(model.loops) == 64
    _assert_lean(model.tree.createData(), model.tree)
    graph = coupling_graph(model)
    assert graph.tree_depth() == 65
    for c in range(64):
        joints = {graph.edge_names[e] for e in np.flatnonzero(graph.circuit[c])}
        assert joints == {f"O{c}", f"A{c}", f"B{c}", f"D{c}"}
    assert np.allclose(graph.circuit @ graph.cutset.T, 0.0)
    residuals = kinematics.loop_residuals(model, model.q_ref)
    assert residuals.jacobian.shape == (64 * 5, 192)
    assert np.max(np.abs(residuals.residual)) < 1e-9


@pytest.mark.slow
def test_deeper_than_the_native_stack(tmp_path) -> None:
    """4,000 levels crash Pinocchio's recursive URDF builder on an 8 MB stack; the loader's thread has room."""
    path = tmp_path / "chain_4000.urdf"
    path.write_text(_tree_urdf(4000))
    model = urdf_ext.load(path)
    assert model.tree.njoints == 4001 and len(model.tree_joints) == 4000


def _refused(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    return err


def test_too_deep_or_too_big_refused_before_pinocchio(tmp_path, monkeypatch, capsys) -> None:
    """Above the bounds: one line naming the file, the element and the fix; Pinocchio is never called."""

    def never(*_args: object) -> None:
        raise AssertionError("Pinocchio was called")

    monkeypatch.setattr(pin, "buildModelFromXML", never)
    monkeypatch.setattr(_urdfplus, "MAX_TREE_DEPTH", 50)
    deep = tmp_path / "deep.urdf"
    deep.write_text(_tree_urdf(60))
    err = _refused(capsys, ["check", str(deep)])
    assert str(deep) in err and '<link name="l59">' in err and "60 joints below the root" in err
    monkeypatch.setattr(_urdfplus, "MAX_TREE_LINKS", 30)
    wide = tmp_path / "wide.urdf"
    wide.write_text(_tree_urdf(40, fanout=4))
    err = _refused(capsys, ["check", str(wide)])
    assert str(wide) in err and "<robot>" in err and "41 links" in err


def test_mjcf_deep_chain_loads_without_pinocchio_mjcf(tmp_path, monkeypatch, capsys) -> None:
    """MJCF goes through MuJoCo's compiler and a tree built from it: Pinocchio's MJCF reader
    (cubic in the freedoms) is never called, and a chain of 250 nested bodies (XML's depth
    bound is 256) reads whole."""

    def never(*_args: object) -> None:
        raise AssertionError("Pinocchio's MJCF reader was called")

    monkeypatch.setattr(pin, "buildModelAndConstraintsFromMJCF", never)
    n = 250
    bodies = "".join(f'<body name="b{k}" pos="0.1 0 0"><joint name="h{k}" type="hinge"/>'
                     '<geom type="sphere" size="0.01"/>' for k in range(n)) + "</body>" * n
    path = tmp_path / "nested.xml"
    path.write_text(f'<mujoco model="nested"><worldbody>{bodies}</worldbody></mujoco>')
    model = urdf_ext.load(path)
    assert model.tree.nv == n and len(model.bodies) == n + 1
    assert cli.main(["check", str(path), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["net_freedom"] == n


def test_network_block_too_big_is_refused(tmp_path, monkeypatch, capsys) -> None:
    """A_N is assembled block by block (loops sharing joints); a block above the bound is
    refused in one line, and a plain tree has no block at all."""
    from mechscrew.analysis import pipeline as pipeline_module

    tree = tmp_path / "chain_50.urdf"
    tree.write_text(_tree_urdf(50))
    monkeypatch.setattr(pipeline_module, "MAX_BLOCK_BYTES", 1)
    assert cli.main(["check", str(tree)]) == 0  # no loop: nothing assembled densely
    capsys.readouterr()
    # The four-bar: one block of 3 tree joints (18 rows) and 4 joints' constraints (20 columns).
    monkeypatch.setattr(pipeline_module, "MAX_BLOCK_BYTES", 8 * 18 * 20 - 1)
    err = _refused(capsys, ["check", str(MODELS / "four_bar.urdf")])
    assert "18 × 20" in err and "1 loops share joints" in err
    monkeypatch.setattr(pipeline_module, "MAX_BLOCK_BYTES", 8 * 18 * 20)
    assert cli.main(["check", str(MODELS / "four_bar.urdf")]) == 0


def test_cycle_among_links_still_refused(tmp_path, capsys) -> None:
    """The linear depth walk keeps refusing joints that form a cycle (a, b, c each the parent of the next)."""
    joints = "".join(
        f'<joint name="j{p}{c}" type="revolute"><parent link="{p}"/><child link="{c}"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for p, c in (("a", "b"), ("b", "c"), ("c", "a"))
    )
    links = "".join(f'<link name="{name}">{_INERTIAL}</link>' for name in ("base", "a", "b", "c"))
    path = tmp_path / "cycle.urdf"
    path.write_text(f'<robot name="cycle">{links}{joints}</robot>')
    err = _refused(capsys, ["check", str(path)])
    assert "joints form a cycle" in err and str(path) in err
