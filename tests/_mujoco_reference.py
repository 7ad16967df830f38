"""Independent counts of an MJCF model from MuJoCo's own constraint Jacobian.

At ``qpos0``, the equality rows of ``efc_J`` (connect 3, weld 6, joint 1 each) have rank
r: the net freedom is nv − r and the redundant constraints are rows − r. This uses
MuJoCo's kinematics and constraint code only: none of mechscrew's tree, screws or ranks.
The rows come the way a careful MuJoCo user takes them: ``mj_kinematics``, ``mj_comPos``
and ``mj_makeConstraint`` (no inertia, actuators or solver; the same rows as
``mj_forward``'s on every Menagerie file).

:func:`stand_in_model` reads a file with MuJoCo's own parser (its includes, its merge of
several ``<worldbody>`` sections) and compiles it with its mesh, height-field, skin and
texture assets removed, geoms that used them made 1 mm spheres: none of mechscrew's
reader is involved.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

__all__ = ["assembled", "equality_rows", "mujoco_counts", "stand_in_model"]

_RANK_TOL = 1e-9
_ASSET_GEOMS = (mujoco.mjtGeom.mjGEOM_MESH, mujoco.mjtGeom.mjGEOM_HFIELD, mujoco.mjtGeom.mjGEOM_SDF)


def stand_in_model(path: str | Path) -> mujoco.MjModel:
    """MuJoCo's compile of the file, asset files replaced by stand-ins (massless bodies let through).

    Raises:
        ValueError: MuJoCo cannot read or compile the file (an include fragment).
    """
    spec = mujoco.MjSpec.from_file(str(path))
    for assets in (spec.meshes, spec.hfields, spec.skins, spec.textures):
        for asset in list(assets):
            spec.delete(asset)
    for material in spec.materials:
        material.textures = [""] * len(material.textures)
    for geom in spec.geoms:
        if geom.meshname or geom.hfieldname or geom.type in _ASSET_GEOMS:
            geom.type, geom.size, geom.meshname, geom.hfieldname = mujoco.mjtGeom.mjGEOM_SPHERE, [1e-3, 0, 0], "", ""
    spec.compiler.boundmass, spec.compiler.boundinertia = 1e-6, 1e-9
    return spec.compile()


def equality_rows(model: mujoco.MjModel) -> np.ndarray:
    """The equality rows of ``efc_J`` at ``qpos0`` (ne × nv), dense."""
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_makeConstraint(model, data)
    if not data.ne:
        return np.zeros((0, model.nv))
    if mujoco.mj_isSparse(model):
        dense = np.zeros((data.nefc, model.nv))
        mujoco.mju_sparse2dense(dense, data.efc_J, data.efc_J_rownnz, data.efc_J_rowadr, data.efc_J_colind)
    else:
        dense = np.asarray(data.efc_J).reshape(data.nefc, model.nv)
    return dense[: data.ne].copy()


def mujoco_counts(model: mujoco.MjModel) -> tuple[int, int]:
    """(net freedom F_N, redundant constraints C_N) from MuJoCo's equality rows at qpos0."""
    rows = equality_rows(model)
    values = np.linalg.svd(rows, compute_uv=False) if rows.size else np.zeros(0)
    rank = int(np.sum(values > _RANK_TOL * max(1.0, float(values.max(initial=0.0)))))
    return model.nv - rank, rows.shape[0] - rank


def assembled(model: mujoco.MjModel) -> tuple[mujoco.MjModel, float]:
    """A copy of the model with the second site of every site equality moved onto the first
    at ``qpos0`` (its position, and for a weld its orientation), and the largest move [m].

    A file whose sites close only to its rounding is unassembled at ``qpos0``; MuJoCo's
    rows then count the gap's tiny singular values. The copy is assembled exactly.
    """
    copy = model.__copy__()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    moved = 0.0
    for k in range(model.neq):
        if int(model.eq_objtype[k]) != int(mujoco.mjtObj.mjOBJ_SITE):
            continue
        one, two = int(model.eq_obj1id[k]), int(model.eq_obj2id[k])
        body = int(model.site_bodyid[two])
        rotation = data.xmat[body].reshape(3, 3)
        target = rotation.T @ (data.site_xpos[one] - data.xpos[body])
        moved = max(moved, float(np.linalg.norm(target - model.site_pos[two])))
        copy.site_pos[two] = target
        if int(model.eq_type[k]) == int(mujoco.mjtEq.mjEQ_WELD):
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, (rotation.T @ data.site_xmat[one].reshape(3, 3)).ravel())
            copy.site_quat[two] = quat
    return copy, moved
