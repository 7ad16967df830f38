"""The mechanism as an assembly of made parts: its kinematics with every joint feature displaced.

A joint joins two features, one on each link: for a tree joint, its origin as located in the
parent link and as located in the child link; for a loop joint (or a contact), its
predecessor and successor origin frames. A made part has each feature displaced by a small
rigid error ``[θ; t]`` (a rotation vector about the feature's own origin [rad] and a
translation along its axes [m]). :class:`Chain` holds the nominal mechanism at its pose and
evaluates, on a stack of samples at once, the closure error of every loop of the made
mechanism and its derivatives:

- tree joint ``j`` places its child as ``B_j = B_parent · M_j · D(δ_parent) · T_j · D(δ_child)⁻¹``,
  with ``M_j`` Pinocchio's joint placement and ``T_j`` the joint's motion, stepped as
  ``T_j ← T_j · exp(S_j dx)`` with its constant unit twist ``S_j`` in its own frame;
- loop ``i`` compares ``A_i = B_pred · O_pred · D(δ_pred) · F_i`` with ``B_succ · O_succ · D(δ_succ)``,
  where ``F_i`` is the loop joint's own motion, a product of factors each stepped like a tree
  joint (one factor for the subgroup kinds; two for universal, sphere-in-cylinder and point
  contact). Its error is the placement ``E_i = A_i⁻¹ B_i``: a rotation vector [rad] and a
  translation [m] in the loop-joint frame, at the joint.

Residuals are scaled as the closure's everywhere (``[θ; p / L]``, L the characteristic length),
and so are coordinates (prismatic ones divided by L): the least squares do not depend on units.
Tree joints are read when their motion is stepped so: one-freedom joints (revolute, continuous,
prismatic, helical; compound joints are chains of them) and Pinocchio's spherical, free-flyer,
planar and translation joints; couplings are refused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.assemble import rigid
from mechscrew.exceptions import ConfigurationError
from mechscrew.utils import cross, readonly
from urdf_ext import ClosedLoopModel, orthonormal_pair

__all__ = ["Chain", "Feature", "State"]


@dataclass(frozen=True)
class Feature:
    """One joint feature: the frame of a joint as located in one of the two links it joins.

    Attributes:
        joint: The joint's name.
        body: The link (coupling-graph body) the feature is on.
        side: ``parent`` / ``child`` (tree joint) or ``predecessor`` / ``successor`` (loop joint).
        rotation: (3, 3) the feature frame's orientation in the world at the nominal pose.
    """

    joint: str
    body: str
    side: str
    rotation: np.ndarray


@dataclass
class State:
    """The motions of a stack of samples (N of them), stepped in place by the least squares.

    Attributes:
        motion: (N, J, 4, 4) each Pinocchio joint's motion ``T_j`` (index 0 unused).
        factors: (N, K, 4, 4) each loop factor's motion.
    """

    motion: np.ndarray
    factors: np.ndarray

    def select(self, rows: np.ndarray) -> State:
        """The motions of some samples (a copy)."""
        return State(self.motion[rows], self.factors[rows])


#: Pinocchio joints of several freedoms whose motion is stepped by right multiplication with the
#: exponential of their local twist (as Pinocchio integrates them).
_LIE_JOINTS = frozenset({"JointModelSpherical", "JointModelFreeFlyer", "JointModelPlanar", "JointModelTranslation"})


def _refuse(model: ClosedLoopModel, where: str, problem: str, fix: str) -> ConfigurationError:
    return ConfigurationError(model.source, where, problem, fix, option="assemble:")


class Chain:
    """The nominal mechanism at a closed pose, ready to be assembled from made parts.

    Args:
        model: The mechanism (one-freedom tree joints, no couplings).
        q: Its closed configuration (Pinocchio ``nq``).
    """

    def __init__(self, model: ClosedLoopModel, q: np.ndarray) -> None:
        tree = model.tree
        if model.couplings:
            raise _refuse(model, model.couplings[0].name, "is a coupling; assembly under tolerances reads joints "
                          "and loops only", "remove the coupling (or its mimic tag) to assess the linkage")
        self.source = model.source
        self.loop_names = tuple(loop.name for loop in model.loops)
        self.length = kinematics.characteristic_length(model)
        self.centre = readonly(kinematics.characteristic_centre(model))
        self.n_joints = int(tree.njoints)
        parents = np.array([int(p) for p in tree.parents], dtype=int)
        placements = np.array([np.asarray(m.homogeneous) for m in tree.jointPlacements])
        js = kinematics.screws(model, np.asarray(q, dtype=float))
        twists = js.twists[0]
        nominal = np.tile(np.eye(4), (self.n_joints, 1, 1))
        world = np.tile(np.eye(4), (self.n_joints, 1, 1))
        column_joint = [j for tj in model.tree_joints for j in tj.joints for _ in range(int(tree.joints[j].nv))]
        first = {j: column_joint.index(j) for j in set(column_joint)}
        unit = np.zeros((len(column_joint), 6))
        bodies = {b.index: b.name for b in model.bodies}
        multiple = []
        for j in range(1, self.n_joints):
            joint = tree.joints[j]
            nv, columns = int(joint.nv), np.arange(first[j], first[j] + int(joint.nv))
            frame = world[parents[j]] @ placements[j]
            if nv == 1 and int(joint.nq) in (1, 2):  # revolute, continuous, prismatic, helical
                unit[columns] = rigid.adjoint(rigid.inverse(frame), twists[:, columns])[..., :].T
                value = q[joint.idx_q] if int(joint.nq) == 1 else np.arctan2(q[joint.idx_q + 1], q[joint.idx_q])
                nominal[j] = rigid.screw_motion(unit[columns[0]] * float(value))
            elif joint.shortname() in _LIE_JOINTS and j in bodies:  # stepped by right multiplication, as Pinocchio
                placed = kinematics.link_placements(model, q, [bodies[j]])[bodies[j]]
                unit[columns] = rigid.adjoint(rigid.inverse(placed), twists[:, columns]).T
                nominal[j] = rigid.inverse(frame) @ placed
                multiple.append((j, columns))
            else:
                raise _refuse(model, str(tree.names[j]), f"is a Pinocchio {joint.shortname()} ({nv} freedoms)",
                              "describe it as a chain of revolute and prismatic joints")
            world[j] = frame @ nominal[j]
        self.parents, self.placements = readonly(parents, int), readonly(placements)
        self.unit, self.nominal = readonly(unit), readonly(nominal)
        self.world = readonly(world)  # nominal joint frames (after their motion) [m]
        self.n_tree = len(column_joint)
        self.tree_order = np.array(column_joint, dtype=int)  # the Pinocchio joint of each tree column
        self._multiple = tuple(multiple)
        self._single = np.array([c for c, j in enumerate(column_joint) if all(j != m for m, _ in multiple)], dtype=int)
        self._loops(model, js)
        self._features(model, world)
        self.translational = readonly(np.concatenate([
            np.linalg.norm(unit[:, :3], axis=1) < 1e-12,
            np.concatenate([np.linalg.norm(s[:3], axis=0) < 1e-12 for s in self.factor_units])
            if self.factor_units else np.zeros(0, dtype=bool)]), bool)
        #: Scale of each coordinate: L for translations, 1 for rotations (coordinates are stepped scaled).
        self.scale = readonly(np.where(self.translational, self.length, 1.0))
        self._index()

    def _index(self) -> None:
        """Index arrays of the stacked evaluation, made once."""
        depth = np.zeros(self.n_joints, dtype=int)
        for j in range(1, self.n_joints):
            depth[j] = depth[self.parents[j]] + 1
        self._levels = tuple(np.flatnonzero(depth == d) for d in range(1, int(depth.max(initial=0)) + 1))
        self._parent_index = (np.array([k for k, _ in self.parent_features], dtype=int),
                              np.array([j for _, j in self.parent_features], dtype=int))
        self._child_index = (np.array([k for k, _ in self.child_features], dtype=int),
                             np.array([j for _, j in self.child_features], dtype=int))
        counts = np.bincount(self.factor_loop, minlength=self.n_loops) if self.factor_loop.size else \
            np.zeros(self.n_loops, dtype=int)
        firsts = {int(i): int(np.flatnonzero(self.factor_loop == i)[0]) for i in np.flatnonzero(counts)}
        self._one = np.flatnonzero(counts == 1)
        self._one_factor = np.array([firsts[int(i)] for i in self._one], dtype=int)
        self._two = np.flatnonzero(counts == 2)
        self._second = np.array([firsts[int(i)] + 1 for i in self._two], dtype=int)
        self._last = np.array([int(np.flatnonzero(self.factor_loop == i)[-1]) for i in np.flatnonzero(counts)],
                              dtype=int)
        units = self.unit[self._single]
        w, v = units[:, :3], units[:, 3:]
        k = rigid.skew(w)
        kk = k @ k
        turns = (np.linalg.norm(w, axis=1) > 0.5)[:, None, None]
        self._screws = (k, kk, v, (k @ v[..., None])[..., 0], (kk @ v[..., None])[..., 0], turns)

    # -- construction -------------------------------------------------------------------------------

    def _loops(self, model: ClosedLoopModel, js: kinematics.JointScrews) -> None:
        """Each loop's sides, its joint's factors and the signs of its circuit."""
        tree = model.tree
        pred_joint, succ_joint, pred_offset, succ_offset = [], [], [], []
        factor_units: list[np.ndarray] = []
        factor_nominal: list[np.ndarray] = []
        factor_loop: list[int] = []
        signs = np.zeros((len(model.loops), self.n_joints))
        for i, loop in enumerate(model.loops):
            pj, sj = int(loop.predecessor_body), int(loop.successor_body)
            pred_w, succ_w = js.predecessor_frames[0, i], js.successor_frames[0, i]
            pred_joint.append(pj)
            succ_joint.append(sj)
            pred_offset.append(rigid.inverse(self.world[pj]) @ pred_w)
            succ_offset.append(rigid.inverse(self.world[sj]) @ succ_w)
            for body, sign in ((sj, 1.0), (pj, -1.0)):
                for j in list(tree.supports[body])[1:]:
                    signs[i, int(j)] += sign
            for unit_twists, start in _factors(loop.kind, loop.axis, loop.axis2, loop.local_freedoms,
                                               rigid.inverse(pred_w) @ succ_w):
                factor_units.append(unit_twists)
                factor_nominal.append(start)
                factor_loop.append(i)
        self.n_loops = len(model.loops)
        self.pred_joint, self.succ_joint = np.array(pred_joint, dtype=int), np.array(succ_joint, dtype=int)
        self.pred_offset = readonly(np.array(pred_offset).reshape(-1, 4, 4))
        self.succ_offset = readonly(np.array(succ_offset).reshape(-1, 4, 4))
        self.signs = readonly(signs)
        self.tree_signs = readonly(signs[:, self.tree_order].reshape(len(model.loops), self.n_tree))
        self.factor_units = tuple(readonly(u) for u in factor_units)
        self.factor_nominal = readonly(np.array(factor_nominal).reshape(-1, 4, 4))
        self.factor_loop = np.array(factor_loop, dtype=int)
        widths = [u.shape[1] for u in factor_units]
        self.factor_columns = tuple(np.arange(w) + self.n_tree + sum(widths[:k]) for k, w in enumerate(widths))
        self.n_columns = self.n_tree + sum(widths)

    def _features(self, model: ClosedLoopModel, world: np.ndarray) -> None:
        """Two features per joint: tree joints first (parent, child), then loops (predecessor, successor)."""
        features: list[Feature] = []
        first, last = [], []  # (feature, Pinocchio joint) of each tree joint's two features
        names = {b.index: b.name for b in model.bodies}
        for tj in model.tree_joints:
            j0, j1 = tj.joints[0], tj.joints[-1]
            parent_frame = world[self.parents[j0]] @ self.placements[j0]
            first.append((len(features), j0))
            features.append(Feature(tj.name, names[tj.parent], "parent", readonly(parent_frame[:3, :3])))
            last.append((len(features), j1))
            features.append(Feature(tj.name, names[tj.child], "child", readonly(world[j1][:3, :3])))
        self.loop_feature = len(features)  # loops' features from here, two per loop
        for i, loop in enumerate(model.loops):
            pred = world[self.pred_joint[i]] @ self.pred_offset[i]
            succ = world[self.succ_joint[i]] @ self.succ_offset[i]
            features.append(Feature(loop.name, names[int(loop.predecessor_body)], "predecessor",
                                    readonly(pred[:3, :3])))
            features.append(Feature(loop.name, names[int(loop.successor_body)], "successor", readonly(succ[:3, :3])))
        self.features = tuple(features)
        self.parent_features = tuple(first)
        self.child_features = tuple(last)

    # -- evaluation ---------------------------------------------------------------------------------

    def start(self, n: int) -> State:
        """The nominal motions for ``n`` samples."""
        return State(np.broadcast_to(self.nominal, (n, *self.nominal.shape)).copy(),
                     np.broadcast_to(self.factor_nominal, (n, *self.factor_nominal.shape)).copy())

    def loop_frames(self) -> np.ndarray:
        """(L, 4, 4) each loop joint's frame ``A_i`` in the world at the nominal pose [m]."""
        parts = self.made(np.zeros((1, len(self.features), 6)))
        return self.frames(parts, self.start(1))[1][0]

    def made(self, errors: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The made parts of samples with feature ``errors`` (N, features, 6) ``[θ; t]`` [rad, m]:
        each joint's placement with its parent feature (N, J, 4, 4), each body's correction
        for its child feature (N, J, 4, 4) and each loop side's offset (N, L, 2, 4, 4)."""
        n = errors.shape[0]
        shift = rigid.displacement(errors)  # (N, features, 4, 4)
        placements = np.broadcast_to(self.placements, (n, *self.placements.shape)).copy()
        correction = np.broadcast_to(np.eye(4), (n, self.n_joints, 4, 4)).copy()
        first, first_joint = self._parent_index
        last, last_joint = self._child_index
        placements[:, first_joint] = self.placements[first_joint] @ shift[:, first]
        correction[:, last_joint] = rigid.inverse(shift[:, last])
        sides = np.stack([self.pred_offset, self.succ_offset], axis=1) @ shift[:, self.loop_feature:].reshape(
            n, self.n_loops, 2, 4, 4)
        return placements, correction, sides

    def frames(self, parts: tuple[np.ndarray, np.ndarray, np.ndarray], state: State
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """World frames of a stack: joint frames after their motion (N, J, 4, 4), each loop's
        joint frame ``A_i`` (N, L, 4, 4), its error ``E_i`` (N, L, 4, 4) and each factor's
        remainder ``R_k`` (the factors after it in its loop, N, K, 4, 4)."""
        placements, correction, sides = parts
        n = state.motion.shape[0]
        joint = np.empty((n, self.n_joints, 4, 4))
        body = np.empty((n, self.n_joints, 4, 4))
        joint[:, 0] = body[:, 0] = np.eye(4)
        for level in self._levels:  # the joints of one depth at once: their parents are placed
            joint[:, level] = body[:, self.parents[level]] @ (placements[:, level] @ state.motion[:, level])
            body[:, level] = joint[:, level] @ correction[:, level]
        a = body[:, self.pred_joint] @ sides[:, :, 0]
        b = body[:, self.succ_joint] @ sides[:, :, 1]
        remainder = np.empty_like(state.factors)
        if self._second.size:  # two-factor loops: the first factor's remainder is the second factor
            remainder[:, self._second - 1] = state.factors[:, self._second]
        remainder[:, self._last] = np.eye(4)
        if self._two.size:
            a[:, self._two] = a[:, self._two] @ (state.factors[:, self._second - 1] @ state.factors[:, self._second])
        if self._one.size:
            a[:, self._one] = a[:, self._one] @ state.factors[:, self._one_factor]
        return joint, a, rigid.inverse(a) @ b, remainder

    def residual(self, error: np.ndarray) -> np.ndarray:
        """(N, 6L) scaled closure residuals ``[θ; p / L]`` of loop errors (N, L, 4, 4)."""
        theta = kinematics.rotation_vector(error[..., :3, :3])
        return np.concatenate([theta, error[..., :3, 3] / self.length], axis=-1).reshape(error.shape[0], -1)

    def jacobian(self, joint: np.ndarray, a: np.ndarray, error: np.ndarray, remainder: np.ndarray) -> np.ndarray:
        """(N, 6L, n) derivatives of the scaled residuals with respect to the scaled coordinates."""
        n = joint.shape[0]
        eta = np.zeros((n, self.n_loops, 6, self.n_columns))  # each loop's error twist per coordinate
        world = rigid.adjoint(joint[:, self.tree_order], self.unit[:, :, None])[..., 0]  # (N, n_tree, 6)
        signed = np.swapaxes(world, 1, 2)[:, None] * self.tree_signs[None, :, None, :]  # (N, L, 6, n_tree)
        eta[..., :self.n_tree] = rigid.adjoint(rigid.inverse(a), signed)
        for f, columns in enumerate(self.factor_columns):
            units = np.broadcast_to(self.factor_units[f], (n, *self.factor_units[f].shape))
            eta[:, self.factor_loop[f], :, columns[0]:columns[-1] + 1] = -rigid.adjoint(
                rigid.inverse(remainder[:, f]), units)
        theta = kinematics.rotation_vector(error[..., :3, :3])
        out = np.empty((n, self.n_loops, 6, self.n_columns))
        out[:, :, :3] = rigid.log_jacobian_inverse(theta) @ eta[:, :, :3]
        lever = cross(np.broadcast_to(error[..., :3, 3, None], eta[:, :, :3].shape), eta[:, :, :3], axis=-2)
        out[:, :, 3:] = (eta[:, :, 3:] - lever) / self.length
        return out.reshape(n, 6 * self.n_loops, self.n_columns) * self.scale[None, None, :]

    def step(self, state: State, rows: np.ndarray, dx: np.ndarray) -> None:
        """Step the samples ``rows`` by scaled coordinate changes ``dx`` (len(rows), n), in place."""
        physical = dx * self.scale[None, :]
        single = self._single
        angle = physical[:, single]  # (n, columns of one-freedom joints) [rad or m]
        sin, cos = np.sin(angle)[..., None, None], np.cos(angle)[..., None, None]
        k, kk, v, kv, kkv, turns = self._screws
        motion = np.zeros((*angle.shape, 4, 4))
        motion[..., :3, :3] = np.eye(3) + np.where(turns, sin, 0.0) * k + np.where(turns, 1.0 - cos, 0.0) * kk
        t = angle[..., None]
        motion[..., :3, 3] = t * v + np.where(turns[..., 0], (1.0 - cos[..., 0]) * kv + (t - sin[..., 0]) * kkv, 0.0)
        motion[..., 3, 3] = 1.0
        joints = self.tree_order[single]
        state.motion[rows[:, None], joints[None, :]] = state.motion[rows][:, joints] @ motion
        for j, columns in self._multiple:
            twist = rigid.per_row(physical[:, columns], self.unit[columns])
            state.motion[rows, j] = state.motion[rows, j] @ rigid.screw_motion(twist)
        for f, columns in enumerate(self.factor_columns):
            twist = rigid.per_row(physical[:, columns], self.factor_units[f].T)
            state.factors[rows, f] = state.factors[rows, f] @ rigid.screw_motion(twist)

    def feature_jacobian(self) -> np.ndarray:
        """(6L, features × 6) first-order change of the scaled residuals at the nominal pose per
        feature error component ``[θ; t]`` [rad, m]."""
        n_features = len(self.features)
        state = self.start(1)
        parts = self.made(np.zeros((1, n_features, 6)))
        joint, a, _, _ = self.frames(parts, state)
        a_inv = rigid.inverse(a[0])
        out = np.zeros((self.n_loops, 6, n_features, 6))
        eye = np.eye(6)
        for k, j in self.parent_features:
            frame = joint[0, self.parents[j]] @ self.placements[j]
            for i in np.flatnonzero(self.signs[:, j]):
                out[i, :, k] = self.signs[i, j] * rigid.adjoint(a_inv[i] @ frame, eye)
        for k, j in self.child_features:
            for i in np.flatnonzero(self.signs[:, j]):
                out[i, :, k] = -self.signs[i, j] * rigid.adjoint(a_inv[i] @ joint[0, j], eye)
        for index in range(self.n_loops):
            first = self.loop_feature + 2 * index
            loop = np.eye(4)
            for f in self.factor_nominal[self.factor_loop == index]:
                loop = loop @ f
            out[index, :, first] = -rigid.adjoint(rigid.inverse(loop), eye)
            out[index, :, first + 1] = eye
        out[:, 3:] /= self.length
        return out.reshape(6 * self.n_loops, n_features * 6)


def _factors(kind: str, axis: np.ndarray, axis2: np.ndarray | None, freedoms: np.ndarray, relative: np.ndarray
             ) -> list[tuple[np.ndarray, np.ndarray]]:
    """A loop joint's motion as factors (unit twists (6, w) in the factor's frame, nominal motion),
    the nominal relative placement ``relative`` of its two frames split among them."""
    if freedoms.shape[1] == 0:
        return []
    if kind in kinematics.SUBGROUP:
        return [(np.asarray(freedoms, dtype=float), relative)]
    rotations = np.vstack([np.eye(3), np.zeros((3, 3))])
    first = np.eye(4)
    if kind == "universal":
        assert axis2 is not None
        u = axis2 - (axis @ axis2) * axis
        v = relative[:3, :3] @ axis2
        v = v - (axis @ v) * axis
        angle = float(np.arctan2(axis @ np.cross(u, v), u @ v))
        first = rigid.screw_motion(np.concatenate([axis * angle, np.zeros(3)]))
        return [(np.concatenate([axis, np.zeros(3)])[:, None], first),
                (np.concatenate([axis2, np.zeros(3)])[:, None], rigid.inverse(first) @ relative)]
    p = relative[:3, 3]
    if kind == "sphere_cylinder":
        units = np.concatenate([np.zeros(3), axis])[:, None]
        first[:3, 3] = (axis @ p) * axis
    else:  # point_contact: the centre slides on the plane
        u, w = orthonormal_pair(axis)
        units = np.vstack([np.zeros((3, 2)), np.stack([u, w], axis=1)])
        first[:3, 3] = p - (axis @ p) * axis
    return [(units, first), (rotations, rigid.inverse(first) @ relative)]
