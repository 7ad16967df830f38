"""Motions common to the joints on an idle group's boundary (:mod:`mechscrew.davies.idle`).

With everything outside the group still, its twist is one that each boundary joint produces on
its own: the null space of :func:`intersection_matrix`. Two kinds of groups have closed forms,
decided on whole stacks of poses at once: groups bounded by one-freedom joints only move when
those lie on one screw (:func:`coaxial`), groups bounded by ball joints turn about their centres'
common point or line (:func:`ball_centres`, :func:`common_rotations`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mechscrew.utils import ROUNDING, TINY, cross

__all__ = ["ball_centres", "coaxial", "common_rotations", "independent_axes", "intersection_matrix"]

#: Three unit rotation axes span space when the determinant of their directions exceeds this [-].
_SPANS = 1e-6


def intersection_matrix(spans: Sequence[np.ndarray]) -> np.ndarray:
    """(N, λ(k − 1), Σ f_i) matrix of ``T_1 x_1 = T_2 x_2 = … = T_k x_k`` for stacked joint spaces.

    Its nullity is the dimension of the intersection of the k joints' twist spaces (plus
    the joints' own dependent freedoms, when a joint is at a singular pose).
    """
    n, order = spans[0].shape[0], spans[0].shape[1]
    widths = [s.shape[2] for s in spans]
    matrix = np.zeros((n, order * (len(spans) - 1), sum(widths)))
    offset = widths[0]
    for r, other in enumerate(spans[1:]):
        rows = slice(r * order, (r + 1) * order)
        matrix[:, rows, :widths[0]] = spans[0]
        matrix[:, rows, offset:offset + other.shape[2]] = -other
        offset += other.shape[2]
    return matrix


def coaxial(units: np.ndarray, norms: np.ndarray, index: np.ndarray, rank_tol: float) -> np.ndarray:
    """(N, m) idle count of groups bounded by one-freedom joints only: 1 where all their twists
    lie on one screw (coaxial revolutes), 0 otherwise. ``‖u_i ∓ u_1‖`` of the unit twists is
    the angle between them, accurate to rounding (1 − cos would square it).

    Args:
        units: (N, U, λ) unit twists of the freedoms the groups take.
        norms: (N, U) their sizes before normalising.
        index: (m, k) positions in ``units`` of each group's k boundary freedoms.
        rank_tol: Relative rank threshold.
    """
    first = units[:, index[:, 0]][:, :, None, :]  # (N, m, 1, λ)
    others = units[:, index[:, 1:]]  # (N, m, k − 1, λ)
    sizes = norms[:, index]  # (N, m, k)
    shortest = np.maximum(sizes.min(axis=2), TINY)
    largest = sizes.max(axis=2)
    # ‖u_i ∓ u_1‖² = 2 − 2 |u_i · u_1| for unit twists: a lower bound of the angle, less a margin
    # for rounding, that clears the test below by a factor 2 decides "not on one screw" (nearly
    # every group, nearly always); only the rest, and groups with a zero twist, take the accurate form.
    dots = np.abs(np.einsum("nmkl,nmol->nmk", others, first))
    lower = np.sqrt(np.maximum(2.0 - 2.0 * dots - ROUNDING, 0.0)).max(axis=2)  # (N, m)
    near = np.flatnonzero(((lower * shortest <= 2.0 * np.sqrt(2.0) * rank_tol * largest)
                           | (sizes.min(axis=2) <= 0.0)).reshape(-1))
    out = np.zeros(largest.shape, dtype=int)
    if near.size:
        pose, group = np.unravel_index(near, largest.shape)
        a, b = first[pose, group], others[pose, group]  # (c, 1, λ), (c, k − 1, λ)
        sign = np.sign(np.sum(b * a, axis=-1, keepdims=True))
        apart = np.linalg.norm(b - np.where(sign == 0, 1.0, sign) * a, axis=-1).max(axis=1)  # (c,)
        # [t_1, −t_2] has σ_min ≈ ‖t‖ · angle / √2: the angle that the rank threshold (relative to
        # the group's largest twist) allows.
        out[pose, group] = apart * shortest[pose, group] <= np.sqrt(2.0) * rank_tol * largest[pose, group]
    return out


def _ball_axes(twists: np.ndarray, spans: np.ndarray) -> np.ndarray:
    """(N, J, 3, 3) the rotation axes of each of J ball joints (spans (J, 3)), by column."""
    return np.moveaxis(twists[:, :3][:, :, spans], 1, 2)


def _spanning(omega: np.ndarray) -> np.ndarray:
    """(N, J) whether each ball joint's three axes (N, J, 3, 3) are independent (|det ω| > 0)."""
    return np.abs(np.sum(omega[..., 0] * cross(omega[..., 1], omega[..., 2]), axis=-1)) > _SPANS


def independent_axes(twists: np.ndarray, spans: np.ndarray) -> np.ndarray:
    """(N, J) whether each ball joint's three axes are independent, as :func:`ball_centres`
    decides it, without the centres."""
    return _spanning(_ball_axes(twists, spans))


def ball_centres(twists: np.ndarray, spans: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centre (N, J, 3) of each of J ball joints (lengths scaled), from its three twists, and
    whether its three axes are independent there (N, J) (a ball folded from three revolutes may
    be at gimbal lock, where the closed form does not hold).

    Args:
        twists: (N, λ, F) scaled twists.
        spans: (J, 3) the freedoms of each ball joint.
    """
    omega = _ball_axes(twists, spans)  # (N, J, 3, 3): axes through the centre, by column
    v = np.moveaxis(twists[:, 3:][:, :, spans], 1, 2)
    axes = [omega[..., i] for i in range(3)]
    valid = _spanning(omega)
    # The centre is where two of the axis lines meet (v_i = c × ω_i); take the pair of axes
    # farthest from parallel, so a ball folded from revolutes near gimbal lock still works.
    crosses = np.stack([cross(axes[i], axes[j]) for i, j in ((0, 1), (0, 2), (1, 2))], axis=2)  # (N, J, 3, 3)
    best = np.argmax(np.linalg.norm(crosses, axis=3), axis=2)  # (N, J)
    pose, joint = np.indices(best.shape)
    first, second = np.array([0, 0, 1])[best], np.array([1, 2, 2])[best]
    d1, d2 = omega[pose, joint, :, first], omega[pose, joint, :, second]  # (N, J, 3)
    # (an axis of zero length has no line: the guard keeps its centre finite, and ``valid`` false)
    a1 = cross(d1, v[pose, joint, :, first]) / np.maximum(np.sum(d1 * d1, axis=-1), TINY)[..., None]
    a2 = cross(d2, v[pose, joint, :, second]) / np.maximum(np.sum(d2 * d2, axis=-1), TINY)[..., None]
    n12 = crosses[pose, joint, best]
    t = np.sum(cross(a2 - a1, d2) * n12, axis=-1) / np.maximum(np.sum(n12 * n12, axis=-1), TINY)
    return a1 + t[..., None] * d1, valid


def common_rotations(points: np.ndarray, threshold: float) -> np.ndarray:
    """(N, m) dimension of the rotations common to the k ball joints of each of m groups, their
    centres (N, m, k, 3) given: every rotation if the centres coincide, those about their line if
    they are collinear, none otherwise (``threshold``: the scaled distance that is zero)."""
    offsets = points[:, :, 1:] - points[:, :, :1]
    lengths = np.linalg.norm(offsets, axis=3)  # (N, m, k − 1)
    far = np.argmax(lengths, axis=2)
    reach = np.take_along_axis(lengths, far[..., None], axis=2)[..., 0]
    direction = np.take_along_axis(offsets, far[..., None, None], axis=2)[:, :, 0] / \
        np.maximum(reach, TINY)[..., None]
    off_line = np.linalg.norm(cross(offsets, direction[:, :, None, :]), axis=3).max(axis=2)
    return np.where(reach <= threshold, 3, np.where(off_line <= threshold, 1, 0)).astype(int)
