"""The careful naive loop a user would write with Pinocchio, without mechscrew's machinery.

Per pose: one ``computeJointJacobians`` (world Jacobian of every tree freedom, joint
placements with it), the loop frames from joint placements looked up once before the
loop (ids and constant offsets cached), ``M_N`` assembled with whole-array operations
(every loop's rows at once: the tree part is the circuit weights times the tree twists,
the loop-joint part the loops' twists scattered into their diagonal blocks), one
``numpy.linalg.svd``. Closure: Gauss–Newton on the loop residuals (``log6`` of the
relative placement of each loop's two frames, projected on the loop's constrained
directions) with the analytic Jacobian (``Jlog6`` times the relative Jacobian), a
minimum-norm least-squares step and simple step halving.

It uses mechscrew for nothing but the model (tree, loop frames, loop freedoms) and the
characteristic length the units are scaled by, so its ranks mean the same thing.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from peers import RANK_TOL, constrained_rows, loop_anchors, rank_of

from urdf_ext import ClosedLoopModel

__all__ = ["Naive"]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross products along axis 1 of (l, 3, ·) arrays (``np.cross`` costs more than the arithmetic)."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


class Naive:
    """Ranks of ``M_N`` pose by pose, and Gauss–Newton closure.

    Args:
        model: The mechanism (no couplings).
        length: Characteristic length linear components are divided by [m].
    """

    def __init__(self, model: ClosedLoopModel, length: float) -> None:
        if model.couplings:
            raise NotImplementedError("couplings")
        tree = model.tree
        self.model, self.tree, self.length = model, tree, length
        self.data = tree.createData()
        self.nv = tree.nv
        anchors = loop_anchors(model)
        self.pred_joint = np.array([a[0] for a in anchors], dtype=int)
        self.succ_joint = np.array([a[2] for a in anchors], dtype=int)
        self.pred_offset = np.array([a[1] for a in anchors])
        self.succ_offset = np.array([a[3] for a in anchors])
        self.joints = sorted({int(j) for j in (*self.pred_joint, *self.succ_joint)} - {0})
        where = {j: i + 1 for i, j in enumerate(self.joints)}  # 0: the ground (identity)
        self.pred_slot = np.array([where.get(int(j), 0) for j in self.pred_joint], dtype=int)
        self.succ_slot = np.array([where.get(int(j), 0) for j in self.succ_joint], dtype=int)
        # Circuit weights of the tree freedoms: +1 on the successor's support, −1 on the predecessor's.
        n_loops = len(model.loops)
        support = np.zeros((tree.njoints, tree.nv))
        for j in range(1, tree.njoints):
            for k in tree.supports[j]:
                if k > 0:
                    joint = tree.joints[k]
                    support[j, joint.idx_v:joint.idx_v + joint.nv] = 1.0
        self.weights = support[self.succ_joint] - support[self.pred_joint]  # (l, nv)
        # Loop-joint freedoms, padded to the widest loop, and where each goes in M_N.
        locals_ = [np.asarray(loop.local_freedoms, dtype=float) for loop in model.loops]
        width = max((f.shape[1] for f in locals_), default=0)
        self.local = np.zeros((n_loops, 6, width))
        rows, cols, mask = [], [], np.zeros((n_loops, 6, width), dtype=bool)
        column = tree.nv
        for i, f in enumerate(locals_):
            self.local[i, :, :f.shape[1]] = f
            mask[i, :, :f.shape[1]] = True
            for r in range(6):
                for c in range(f.shape[1]):
                    rows.append(6 * i + r)
                    cols.append(column + c)
            column += f.shape[1]
        self.mask, self.rows_index, self.cols_index = mask, np.array(rows, dtype=int), np.array(cols, dtype=int)
        self.n_free = column
        self.shape = (6 * n_loops, column)
        self.projectors = constrained_rows(model)
        self._placements = np.empty((len(self.joints) + 1, 4, 4))
        self._placements[0] = np.eye(4)
        self.constrained = sum(p.shape[0] for p in self.projectors)

    # -- ranks ---------------------------------------------------------------------------
    def _frames(self) -> tuple[np.ndarray, np.ndarray]:
        """World placements (l, 4, 4) of the loop frames, both sides, from the current data."""
        o_mi = self.data.oMi
        placements = self._placements
        for i, j in enumerate(self.joints):
            placements[i + 1] = o_mi[j].homogeneous
        return placements[self.pred_slot] @ self.pred_offset, placements[self.succ_slot] @ self.succ_offset

    def motion_network(self, q: np.ndarray) -> np.ndarray:
        """``M_N`` (6l × F) at ``q``, lengths divided by the characteristic length."""
        jac = pin.computeJointJacobians(self.tree, self.data, q)  # (6, nv) [v; ω], world
        twists = np.empty((6, self.nv))
        twists[:3], twists[3:] = jac[3:], jac[:3] / self.length
        pred, _ = self._frames()
        rotation, position = pred[:, :3, :3], pred[:, :3, 3] / self.length
        omega = rotation @ self.local[:, :3]
        v = rotation @ self.local[:, 3:] / self.length + _cross(position[:, :, None], omega)
        loop = np.concatenate([omega, v], axis=1)  # (l, 6, width)
        m_n = np.zeros(self.shape)
        m_n[:, :self.nv] = (self.weights[:, None, :] * twists[None]).reshape(-1, self.nv)
        m_n[self.rows_index, self.cols_index] = -loop[self.mask]
        return m_n

    def answers(self, q: np.ndarray) -> tuple[int, int]:
        """(net freedom F − m, redundant constraints λl − m) at ``q``."""
        m = rank_of(np.linalg.svd(self.motion_network(q), compute_uv=False), RANK_TOL)
        return self.n_free - m, self.shape[0] - m

    def ranks(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``answers`` at every pose: (net freedom (N,), redundant constraints (N,))."""
        out = np.array([self.answers(q) for q in qs], dtype=int).reshape(-1, 2)
        return out[:, 0], out[:, 1]

    # -- closure -------------------------------------------------------------------------
    def residual(self, q: np.ndarray, jacobian: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
        """Scaled loop residuals and (optionally) their analytic Jacobian (rows × nv)."""
        if jacobian:
            jac = pin.computeJointJacobians(self.tree, self.data, q)
        else:
            pin.forwardKinematics(self.tree, self.data, q)
        pred, succ = self._frames()
        rows, jac_rows = [], []
        scale = np.ones(6)
        scale[:3] = 1.0 / self.length
        for i, projector in enumerate(self.projectors):
            rel = pin.SE3(np.linalg.solve(pred[i], succ[i]))
            rows.append(projector @ (scale * pin.log6(rel).vector))
            if jacobian:
                relative = pin.SE3(succ[i]).inverse().action @ (jac * self.weights[i][None, :])
                jac_rows.append(projector @ (scale[:, None] * (pin.Jlog6(rel) @ relative)))
        return np.concatenate(rows), (np.vstack(jac_rows) if jacobian else None)

    def close(self, q: np.ndarray, tol: float = 1e-9, iterations: int = 50) -> np.ndarray:
        """Closed configuration near ``q`` (Gauss–Newton with the analytic Jacobian)."""
        r, jac = self.residual(q)
        norm = float(np.linalg.norm(r))
        for _ in range(iterations):
            if norm < tol:
                return q
            step = np.linalg.lstsq(jac, -r, rcond=1e-12)[0]
            for _ in range(20):
                candidate = pin.integrate(self.tree, q, step)
                trial, _ = self.residual(candidate, jacobian=False)
                if np.linalg.norm(trial) < norm:
                    break
                step = step * 0.5
            q = candidate
            r, jac = self.residual(q)
            norm = float(np.linalg.norm(r))
        if norm >= tol:
            raise RuntimeError(f"naive closure failed: residual {norm:.3g}")
        return q
