"""Rigid motions on stacks of samples: 4×4 placements, their small displacements and twists.

Twists and displacements are ``[ω; v]`` (the order of :mod:`mechscrew.kinematics`), in the
frame named by each function. Every function works on the trailing axes of its arrays, one
sample per leading index, so that each sample's arithmetic is the same whatever the stack.
"""

from __future__ import annotations

import numpy as np

from mechscrew.utils import cross

__all__ = ["adjoint", "displacement", "inverse", "log_jacobian_inverse", "per_row", "rotation", "screw_motion",
           "skew"]


def per_row(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for a stack of rows ``a`` (N, k) and one matrix ``b`` (k, m), row by row: each
    row's arithmetic is the same whatever N (one matrix product of the whole stack is blocked
    differently for different N, and its last bits with it)."""
    return (a[:, None, :] @ b)[:, 0, :]


def skew(w: np.ndarray) -> np.ndarray:
    """(…, 3, 3) cross-product matrices of (…, 3) vectors."""
    zero = np.zeros(w.shape[:-1])
    return np.stack([np.stack([zero, -w[..., 2], w[..., 1]], axis=-1),
                     np.stack([w[..., 2], zero, -w[..., 0]], axis=-1),
                     np.stack([-w[..., 1], w[..., 0], zero], axis=-1)], axis=-2)


def rotation(w: np.ndarray) -> np.ndarray:
    """(…, 3, 3) rotations of rotation vectors (…, 3) [rad] (Rodrigues)."""
    angle = np.sqrt(np.sum(w * w, axis=-1))[..., None, None]
    k = skew(w)
    small = angle < 1e-8
    safe = np.where(small, 1.0, angle)
    a = np.where(small, 1.0 - angle**2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - angle**2 / 24.0, (1.0 - np.cos(safe)) / safe**2)
    return np.eye(3) + a * k + b * (k @ k)


def displacement(delta: np.ndarray) -> np.ndarray:
    """(…, 4, 4) small displacements of a feature frame: ``delta`` (…, 6) is a rotation vector
    [rad] about the frame's own origin and a translation [m] along its axes, ``[θ; t]``."""
    out = np.zeros((*delta.shape[:-1], 4, 4))
    out[..., :3, :3] = rotation(delta[..., :3])
    out[..., :3, 3] = delta[..., 3:]
    out[..., 3, 3] = 1.0
    return out


def screw_motion(twist: np.ndarray) -> np.ndarray:
    """(…, 4, 4) exponentials of twists (…, 6) ``[ω; v]`` [rad, m] (the motion of a joint whose
    unit twist, in its own frame, is the twist divided by the coordinate change)."""
    w, v = twist[..., :3], twist[..., 3:]
    angle = np.sqrt(np.sum(w * w, axis=-1))[..., None, None]
    k = skew(w)
    small = angle < 1e-8
    safe = np.where(small, 1.0, angle)
    b = np.where(small, 0.5 - angle**2 / 24.0, (1.0 - np.cos(safe)) / safe**2)
    c = np.where(small, 1.0 / 6.0 - angle**2 / 120.0, (safe - np.sin(safe)) / safe**3)
    kk = k @ k
    out = np.zeros((*twist.shape[:-1], 4, 4))
    out[..., :3, :3] = rotation(w)
    out[..., :3, 3] = ((np.eye(3) + b * k + c * kk) @ v[..., None])[..., 0]
    out[..., 3, 3] = 1.0
    return out


def inverse(t: np.ndarray) -> np.ndarray:
    """(…, 4, 4) inverses of rigid placements."""
    out = np.zeros_like(t)
    rt = np.swapaxes(t[..., :3, :3], -1, -2)
    out[..., :3, :3] = rt
    out[..., :3, 3] = -(rt @ t[..., :3, 3, None])[..., 0]
    out[..., 3, 3] = 1.0
    return out


def adjoint(t: np.ndarray, twists: np.ndarray) -> np.ndarray:
    """Twists (…, 6, k) ``[ω; v]`` given in the frame of ``t`` (…, 4, 4), expressed in the
    frame ``t`` is placed in."""
    r, p = t[..., :3, :3], t[..., :3, 3]
    omega = r @ twists[..., :3, :]
    v = r @ twists[..., 3:, :] + cross(np.broadcast_to(p[..., None], omega.shape), omega, axis=-2)
    return np.concatenate([omega, v], axis=-2)


def log_jacobian_inverse(theta: np.ndarray) -> np.ndarray:
    """(…, 3, 3) J such that the rotation vector of exp(ε) R is θ + J ε to first order, for
    rotation vectors θ (…, 3) of R [rad] (the inverse of SO(3)'s left Jacobian)."""
    angle = np.sqrt(np.sum(theta * theta, axis=-1))[..., None, None]
    k = skew(theta)
    small = angle < 1e-6
    safe = np.where(small, 1.0, angle)
    coefficient = np.where(small, 1.0 / 12.0,
                           1.0 / safe**2 - (1.0 + np.cos(safe)) / (2.0 * safe * np.sin(np.where(small, 1.0, safe))))
    return np.eye(3) - 0.5 * k + coefficient * (k @ k)

