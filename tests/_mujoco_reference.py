"""Independent counts of an MJCF model from MuJoCo's own constraint Jacobian.

At ``qpos0``, the equality rows of ``efc_J`` (connect 3, weld 6, joint 1 each) have rank
r: the net freedom is nv − r and the redundant constraints are rows − r. This uses
MuJoCo's kinematics and constraint code only: none of mechscrew's tree, screws or ranks.
"""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["mujoco_counts"]


def mujoco_counts(model: mujoco.MjModel) -> tuple[int, int]:
    """(net freedom F_N, redundant constraints C_N) from MuJoCo's equality rows at qpos0."""
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    mujoco.mj_forward(model, data)
    rows = np.zeros((data.ne, model.nv))
    if data.ne:
        if mujoco.mj_isSparse(model):
            dense = np.zeros((data.nefc, model.nv))
            mujoco.mju_sparse2dense(dense, data.efc_J, data.efc_J_rownnz, data.efc_J_rowadr, data.efc_J_colind)
        else:
            dense = np.asarray(data.efc_J).reshape(data.nefc, model.nv)
        rows = dense[: data.ne]
    values = np.linalg.svd(rows, compute_uv=False) if rows.size else np.zeros(0)
    rank = int(np.sum(values > 1e-9 * max(1.0, float(values.max(initial=0.0)))))
    return model.nv - rank, data.ne - rank
