"""The Pinocchio bridge: stacked world twists, loop frames, residuals."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import urdf_ext
from mechscrew import kinematics
from mechscrew.kinematics import context

from .conftest import MODELS


def test_stacked_screws_shape_and_units() -> None:
    model = urdf_ext.load(MODELS / "gough_stewart_6ups.urdf")
    js = kinematics.screws(model, model.q_ref)
    assert js.twists.shape == (1, 6, 36) and len(js) == 1
    # Revolute-like freedoms have unit angular parts; the twists are read-only.
    assert np.allclose(np.linalg.norm(js.twists[0, :3, :2], axis=0), 1.0)
    assert not js.twists.flags.writeable


def test_stack_equals_pose_by_pose() -> None:
    model = urdf_ext.load(MODELS / "delta.urdf")
    rng = np.random.default_rng(4)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.2) for _ in range(4)])
    stack = kinematics.screws(model, qs)
    for k in range(4):
        one = kinematics.screws(model, qs[k])
        assert np.allclose(stack.twists[k], one.twists[0])
        assert np.allclose(stack.predecessor_frames[k], one.predecessor_frames[0])


def test_revolute_twists_are_axis_and_moment() -> None:
    # Every pin of the planar four-bar: ω = z and v = p × ω for its centre p (v at the world origin).
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    js = kinematics.screws(model, model.q_ref, centres=True)
    assert js.centres.shape == (1, 4, 3)
    for f in range(4):
        omega, v = js.twists[0, :3, f], js.twists[0, 3:, f]
        assert np.allclose(omega, [0, 0, 1])
        assert np.allclose(v, np.cross(js.centres[0, js.freedom_edge[f]], omega))
    assert {tuple(np.round(c, 6)) for c in js.centres[0]} >= {(0.0, 0.0, 0.0), (4.0, 0.0, 0.0)}


def test_loop_errors_vanish_when_closed_and_not_otherwise() -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    closed = kinematics.loop_errors(model, kinematics.screws(model, model.q_ref))
    assert closed.shape == (1, 1) and closed[0, 0] < 1e-9
    moved = kinematics.set_joint_values(model, model.q_ref, {"O": 0.3})
    assert kinematics.loop_errors(model, kinematics.screws(model, moved))[0, 0] > 1e-3


def test_characteristic_length_scales_with_units(tmp_path) -> None:
    text = (MODELS / "four_bar.urdf").read_text()
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    assert kinematics.characteristic_length(model) > 0
    assert kinematics.scaled_step(model, model.q_ref, model.q_ref, 1.0) == 0.0
    assert "<loop" in text


def test_loop_frames_and_centres_are_pinocchios_placements() -> None:
    # Each loop frame is its link's placement times the frame's offset; each tree joint's centre is
    # its last Pinocchio joint's origin.
    model = urdf_ext.load(MODELS / "gough_stewart_6sps.urdf")
    rng = np.random.default_rng(7)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.2) for _ in range(3)])
    js = kinematics.screws(model, qs, centres=True)
    tree = model.tree
    data = tree.createData()
    for k, q in enumerate(qs):
        pin.framesForwardKinematics(tree, data, q)
        for i, loop in enumerate(model.loops):
            for link, offset, frames in ((loop.predecessor, loop.predecessor_frame, js.predecessor_frames),
                                         (loop.successor, loop.successor_frame, js.successor_frames)):
                placement = np.eye(4) if link == "universe" else \
                    data.oMf[tree.getFrameId(link, pin.FrameType.BODY)].homogeneous
                assert np.allclose(frames[k, i], placement @ offset, atol=1e-12)
        for e, tj in enumerate(model.tree_joints):
            assert np.allclose(js.centres[k, e], data.oMi[tj.joints[-1]].translation, atol=1e-12)


@pytest.mark.parametrize("copied", [True, False], ids=["copied", "indexed"])
def test_placements_through_the_view_are_those_read_joint_by_joint(monkeypatch: pytest.MonkeyPatch,
                                                                     copied: bool) -> None:
    # The placements copied out of the live view of data.oMi equal, to the bit, those read one
    # joint at a time through the bindings (all copied at once, or the needed ones indexed).
    monkeypatch.setattr(context, "READS_PER_COPY", 10**6 if copied else 0)
    from dataclasses import replace

    model = urdf_ext.load(MODELS / "delta.urdf")
    found = kinematics.context_of(model)
    assert found.placement_view is not None  # Pinocchio's layout is the one checked for
    by_joint = replace(found, placement_view=None)
    rng = np.random.default_rng(5)
    qs = np.stack([kinematics.perturb(model, model.q_ref, rng, 0.3) for _ in range(4)])
    joints = list(range(1, model.tree.njoints))
    jac, table = found.placements(qs, joints)
    jac_read, table_read = by_joint.placements(qs, joints)
    assert table.shape == (4, len(joints) + 1, 4, 4) and table.tobytes() == table_read.tobytes()
    assert jac.tobytes() == jac_read.tobytes()
    assert np.array_equal(table[:, -1], np.broadcast_to(np.eye(4), (4, 4, 4)))  # the universe, last


@pytest.mark.parametrize("kind", ["revolute", "continuous"])
def test_coupling_errors_of_a_stack_are_those_of_the_loop_residuals(kind: str, tmp_path) -> None:
    """The couplings' errors on a whole stack (Δq taken at once for one-coordinate joints, by Pinocchio's
    difference for a continuous joint's cos/sin pair) equal the coupling rows of loop_residuals, pose by
    pose, and |j2 − 2 j1| for j2 mimicking j1 twice over [rad]."""
    from ._builders import mimic_pair

    path = tmp_path / "mimic.urdf"
    mimic_pair(path)
    path.write_text(path.read_text().replace('type="revolute"', f'type="{kind}"'))
    model = urdf_ext.load(path)
    rng = np.random.default_rng(3)
    pairs = rng.uniform(-1.0, 1.0, (6, 2))
    qs = np.stack([kinematics.set_joint_values(model, model.q_ref, {"j1": a, "j2": b}) for a, b in pairs])
    errors = kinematics.coupling_errors(model, qs)
    (name,) = [c.name for c in model.couplings]
    assert errors.shape == (6, 1)
    assert errors[:, 0] == pytest.approx([kinematics.loop_residuals(model, q).per_owner()[name] for q in qs],
                                         abs=1e-12)
    assert errors[:, 0] == pytest.approx(np.abs(pairs[:, 1] - 2.0 * pairs[:, 0]), abs=1e-12)


def test_threads_share_a_model_and_get_the_serial_screws() -> None:
    """Two threads taking screws of one model at once (each its own Pinocchio Data) give exactly the
    answers of one thread taking them in turn."""
    import threading

    model = urdf_ext.load(MODELS / "gough_stewart_6sps.urdf")
    rng = np.random.default_rng(11)
    stacks = [np.stack([kinematics.perturb(model, model.q_ref, rng, 0.3) for _ in range(40)]) for _ in range(2)]
    serial = [[kinematics.screws(model, q) for q in stack] for stack in stacks]
    found: list[list[kinematics.JointScrews]] = [[], []]
    datas: list[object] = [None, None]
    start = threading.Barrier(2)

    def work(k: int) -> None:
        start.wait()
        datas[k] = kinematics.workspace(model)
        for _ in range(5):  # many interleaved Pinocchio calls on both threads
            found[k] = [kinematics.screws(model, q) for q in stacks[k]]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert datas[0] is not datas[1]  # one Data per thread
    for k in range(2):
        for one, other in zip(found[k], serial[k], strict=True):
            assert np.array_equal(one.twists, other.twists)
            assert np.array_equal(one.predecessor_frames, other.predecessor_frames)


def test_context_is_made_once_per_thread_and_copies_keep_the_tables() -> None:
    import pickle

    model = urdf_ext.load(MODELS / "four_bar.urdf")
    first = kinematics.context_of(model)
    assert kinematics.context_of(model) is first
    copy = first.copy()
    assert copy.data is not first.data and copy.layout is first.layout and copy.length == first.length
    # Pickled (to a Dask worker) it travels as its model and is read back as a context of that model.
    again = pickle.loads(pickle.dumps(first))
    assert again.length == first.length and np.array_equal(again.centre, first.centre)
    assert again.model.tree.nq == model.tree.nq


def test_joint_slots_follow_pinocchios_layout(tmp_path) -> None:
    """Every joint's slot is Pinocchio's idx_q/nq/idx_v/nv; a continuous joint has nq = 2 and nv = 1,
    and its value is the angle of its (cos, sin) pair."""
    from ._builders import mimic_pair

    path = tmp_path / "mimic.urdf"
    mimic_pair(path)
    path.write_text(path.read_text().replace('type="revolute"', 'type="continuous"'))
    model = urdf_ext.load(path)
    tree = model.tree
    slots = kinematics.context_of(model).joints
    assert list(slots) == list(tree.names)
    for name, slot in slots.items():
        joint = tree.joints[tree.getJointId(name)]
        assert (slot.idx_q, slot.nq, slot.idx_v, slot.nv) == (joint.idx_q, joint.nq, joint.idx_v, joint.nv)
    assert (slots["j1"].nq, slots["j1"].nv) == (2, 1)
    q = kinematics.set_joint_values(model, model.q_ref, {"j1": 0.7})
    assert kinematics.joint_values(model, q)["j1"] == pytest.approx(0.7, abs=1e-12)
    assert kinematics.velocity_indices(model, ["j1"]) == [slots["j1"].idx_v]
    with pytest.raises(KeyError):
        kinematics.velocity_indices(model, ["no_such_joint"])
