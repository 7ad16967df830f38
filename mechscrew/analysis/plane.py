"""The plane of a planar mechanism (λ = 3): the three motions of a plane, as projections of twists."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mechscrew.exceptions import PlanarityError
from mechscrew.utils import PLANE_NORMAL, UNIT_ZERO
from urdf_ext import ClosedLoopModel, orthonormal_pair

__all__ = ["plane_basis"]


def plane_basis(model: ClosedLoopModel, twists: np.ndarray, names: Sequence[str]) -> np.ndarray:
    """(3, 6) projection of spatial twists (6, F) onto the plane's motions: the rotation about the
    plane's normal and the two translations in it.

    The normal is the first rotation axis among the freedoms, or else the normal of the first two
    translation directions that are not parallel.

    Raises:
        PlanarityError: The freedoms neither rotate nor translate in two directions.
    """
    omegas = twists[:3]
    norms = np.linalg.norm(omegas, axis=0)
    normal: np.ndarray | None = None
    if np.any(norms > UNIT_ZERO):
        first = int(np.argmax(norms > UNIT_ZERO))
        normal = omegas[:, first] / norms[first]
    else:
        vs = twists[3:]
        for a in range(vs.shape[1]):
            for b in range(a + 1, vs.shape[1]):
                cross = np.cross(vs[:, a], vs[:, b])
                if np.linalg.norm(cross) > PLANE_NORMAL:
                    normal = cross / np.linalg.norm(cross)
                    break
            if normal is not None:
                break
    if normal is None:
        raise PlanarityError(model.source, names[0] if names else "-", "does not define a plane of motion")
    u, w = orthonormal_pair(normal)
    basis = np.zeros((3, 6))
    basis[0, :3] = normal
    basis[1, 3:] = u
    basis[2, 3:] = w
    return basis
