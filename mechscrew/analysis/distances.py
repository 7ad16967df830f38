"""First-order distances of the singular values of ``M_N``'s blocks (see :mod:`mechscrew.analysis.near`).

Every singular value σ_i of a block of the length-normalised motion network is made exactly zero,
to first order, by the least rigid change ξ_e = (α_e, β_e) of one joint e: with v = v_i + δv,
the rows of the larger singular values take up δv and the others must vanish, so that for every
left singular vector u_j, j ≥ i (the left null space included), Σ_f v_if u_jᵀ[ξ_e, $_f] = −σ_i δ_ij.
Each joint's least-norm solution of that linear system is its distance. This module builds the
block's SVD (or takes the pipeline's), the derivatives of u_jᵀ M v_i, and solves the systems for all
poses of one decision index at once; :func:`stack_distances` gives the per-pose summaries that
sweeps and workspace maps use.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.tolerance import FAR_DISTANCE, DesignTolerance
from mechscrew.davies.rank import Spectrum, gram_ratio, svd_stack
from mechscrew.utils import cross, readonly

if TYPE_CHECKING:
    from mechscrew.analysis.pipeline import Pipeline

__all__ = ["BlockSpectrum", "Found", "block_rows", "block_spectrum", "solve", "stack_distances", "tolerance_scale"]

#: Relative cutoff of the pseudo-inverse of a decision's first-order system [-].
_PINV_RCOND = 1e-10

#: Elements (N · k · f) of one gradient batch: sweeps are chunked under it.
_CHUNK = 2_000_000
#: Largest first-order change taken at its word [rad, / L] (beyond it a joint is far).
_LINEAR = FAR_DISTANCE
#: A singular value below this fraction of its block's largest is zero to rounding: exact, distance 0.
_NOISE = 1e-13


@dataclass(frozen=True)
class BlockSpectrum:
    """Singular values, vectors and derivative pieces of one block at N poses."""

    sigma: np.ndarray  # (N, k) absolute singular values
    vt: np.ndarray  # (N, k, f) right singular vectors
    u: np.ndarray  # (N, L_b, λ, R) the left singular vectors' rows of each loop of the block
    weights: np.ndarray  # (L_b, f) the loops' circuit weights of each freedom
    basis: np.ndarray | None  # (λ, 6) the plane's basis (λ = 3), or None
    twists: np.ndarray  # (N, 6, f) the block's spatial twists
    member: np.ndarray  # (f, E_b) freedom → joint
    centres: np.ndarray  # (N, E_b, 3) joint centres, relative to the centroid, / L
    edges: np.ndarray  # (E_b,) edges of the block with freedoms


def _weights_of(pipeline: Pipeline, b: int) -> np.ndarray:
    """(L_b, f) the circuit weights of block ``b``'s loops on its freedoms."""
    block = pipeline.decomposition.blocks[b]
    loops = np.array(block.loops, dtype=int)
    f = block.freedoms
    return pipeline.graph.circuit[np.ix_(loops, pipeline.freedom_edge[f])] if loops.size else np.zeros((0, f.size))


def block_rows(pipeline: Pipeline, spatial: np.ndarray, b: int) -> tuple[np.ndarray, np.ndarray]:
    """Block ``b`` of ``M_N`` (N, rows, f) assembled from spatial twists, and its loops' circuit weights."""
    p = pipeline
    block = p.decomposition.blocks[b]
    f = block.freedoms
    order, basis = p.order, p.basis
    loops = np.array(block.loops, dtype=int)
    t6 = spatial[:, :, f]  # (N, 6, f)
    tl = t6 if basis is None else np.einsum("ij,njf->nif", basis, t6)
    weights = _weights_of(p, b)
    n = spatial.shape[0]
    rows = (weights[None, :, None, :] * tl[:, None, :, :]).reshape(n, loops.size * order, f.size)
    if block.couplings:
        coupled = p.couplings[np.ix_(np.array(block.couplings, dtype=int), f)]
        rows = np.concatenate([rows, np.broadcast_to(coupled, (n, *coupled.shape))], axis=1)
    return rows, weights


def block_spectrum(pipeline: Pipeline, spatial: np.ndarray, centres: np.ndarray, b: int,
                   spectrum: Spectrum | None = None) -> BlockSpectrum | None:
    """SVD of block ``b`` of ``M_N`` at N poses (``spectrum``, when the pipeline took it), with what
    the derivatives of its singular values need."""
    p = pipeline
    block = p.decomposition.blocks[b]
    f = block.freedoms
    if f.size == 0:
        return None
    order, basis = p.order, p.basis
    loops = np.array(block.loops, dtype=int)
    edge_of = p.freedom_edge[f]
    t6 = spatial[:, :, f]  # (N, 6, f)
    n = spatial.shape[0]
    if spectrum is not None:
        weights = _weights_of(p, b)
        u, sigma, vt = spectrum.u, spectrum.sigma, spectrum.vt  # (N, R, R), (N, k), (N, k, f)
    else:
        rows, weights = block_rows(p, spatial, b)
        if rows.shape[1] == 0:
            return None
        u, sigma, vt = svd_stack(rows, gram_ratio(p.thresholds))
    ul = u[:, : loops.size * order].reshape(n, loops.size, order, u.shape[1])
    edges, position = np.unique(edge_of, return_inverse=True)
    member = np.zeros((f.size, edges.size))
    member[np.arange(f.size), position] = 1.0
    c = (centres[:, edges] - p.centre[None, None, :]) / p.length  # (N, E_b, 3)
    return BlockSpectrum(sigma, vt, ul, weights, basis, t6, member, c, edges)


def tolerance_scale(pipeline: Pipeline, tolerance: DesignTolerance) -> np.ndarray:
    """(6,) the tolerance's size of each displacement component: rotation [rad], translation / L."""
    angle, span = tolerance.resolved(pipeline.length)
    return np.array([angle] * 3 + [span / pipeline.length] * 3)


def _jacobian(raw: BlockSpectrum, poses: np.ndarray, i: int) -> np.ndarray:
    """(G, R − i, E_b, 6) d(u_jᵀ M v_i)/dξ_e for j ≥ i at the given poses, ξ_e = (rotation about the
    joint's centre, β/L)."""
    w = np.einsum("nlrj,lf->njrf", raw.u[poses, ..., i:], raw.weights)  # (G, R - i, λ, f) each column's row weight
    if raw.basis is not None:
        w = np.einsum("ri,njrf->njif", raw.basis, w)  # back to spatial (6 rows)
    t6 = raw.twists[poses]
    omega, lin = t6[:, None, :3, :], t6[:, None, 3:, :]
    w1, w2 = w[:, :, :3], w[:, :, 3:]
    # uᵀ[ζ, $] with [ζ, $] = [a × ω; a × v + b × ω]: d/da = ω × w1 + v × w2, d/db = ω × w2.
    g = np.concatenate([cross(omega, w1, axis=2) + cross(lin, w2, axis=2), cross(omega, w2, axis=2)], axis=2)
    a = np.einsum("njcf,nf,fe->njec", g, raw.vt[poses, i], raw.member)
    # ζ at the centroid = (α, β + c × α) for a rotation α about the joint's centre c.
    a[..., :3] += cross(a[..., 3:], raw.centres[poses][:, None], axis=-1)
    return a

def _least(a: np.ndarray, sigma: np.ndarray, scale: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Per pose and joint, the least-norm x with a_e x = −σ e_0 (a: (G, E, m, c)): norms (G, E) (inf: no
    solution) and x (G, E, c).

    ``scale`` (c,): the size of each unknown's unit [rad, / L], for the check of linearity.
    """
    with np.errstate(over="ignore", invalid="ignore"):  # a joint nearly without effect: far (inf), below
        if a.shape[-2] == 1:  # one equation: x = −σ aᵀ / |a|² (the pseudo-inverse of a row)
            row = a[..., 0, :]
            square = np.einsum("gec,gec->ge", row, row)
            factor = np.divide(-sigma[:, None], square, out=np.zeros_like(square), where=square > 0.0)
            x = row * factor[..., None]
        else:  # −σ times the first column of each pseudo-inverse
            x = -sigma[:, None, None] * np.linalg.pinv(a, rcond=_PINV_RCOND)[..., 0]
        residual = np.einsum("gemc,gec->gem", a, x)
        residual[..., 0] += sigma[:, None]
        norms = np.linalg.norm(x, axis=-1)
        physical = norms if scale is None else np.abs(x * scale).max(axis=-1)
        # Beyond _LINEAR the first-order change means nothing: that joint is far, not near.
        ok = (np.linalg.norm(residual, axis=-1) <= 0.5 * sigma[:, None]) & (physical <= _LINEAR)
    return np.where(ok, norms, np.inf), x


@dataclass(frozen=True)
class Found:
    """The smallest single-joint changes that make σ_i exact, at G poses [rad, / L]: ``combined``
    (rotation and displacement) and ``weighted`` (in the tolerance's units) (G,); with ``alone``, also
    ``rotation`` and ``displacement`` alone and each pose's per-joint solutions (every joint's, so
    that a caller that checks the nearest joint's change beyond first order can fall back on the next)."""

    combined: np.ndarray
    weighted: np.ndarray
    rotation: np.ndarray | None = None
    displacement: np.ndarray | None = None
    x_weighted: np.ndarray | None = None  # (G, E, 6) [tolerance units]
    x_rotation: np.ndarray | None = None  # (G, E, 3) [rad]
    x_displacement: np.ndarray | None = None  # (G, E, 3) [/ L]
    x_combined: np.ndarray | None = None  # (G, E, 6) [rad, / L]
    per_joint: tuple[np.ndarray, ...] = ()  # (G, E) norms of the weighted, rotation, displacement and combined
    # solutions


def solve(raw: BlockSpectrum, poses: np.ndarray, i: int, scale: np.ndarray, alone: bool = False) -> Found:
    """The smallest change of one joint that makes σ_i exactly zero, to first order, at each of the poses.

    σ_i vanishes where some v gives M v = 0: with v = v_i + δv, the rows of the large
    singular values take up δv, and the others (u_j, j ≥ i, left null space included)
    must vanish: Σ_e ∂(u_jᵀ M v_i)/∂ξ_e ξ_e = −σ_i δ_ij. Each joint's least-norm solution
    (rotation alone, displacement alone, both) is its distance; a joint that cannot
    make the system hold (a coupling ratio, which no geometry changes) is infinitely far.
    A σ_i at rounding level is exact (0); one that the first row alone puts beyond first order is
    far (inf) without solving.
    """
    g = poses.size
    sigma = raw.sigma[poses, i]
    exact = sigma <= _NOISE * raw.sigma[poses, 0]
    a = _jacobian(raw, poses, i)  # (G, m, E, 6)
    # u_i's equation alone bounds every distance from below: far beyond first order, nothing to solve.
    first = a[:, 0]  # (G, E, 6)
    far = ~exact & (np.linalg.norm(first, axis=-1).max(axis=-1) * _LINEAR < sigma) \
        & (np.linalg.norm(first * scale, axis=-1).max(axis=-1) < sigma)
    per_joint = np.swapaxes(a, 1, 2)  # (G, E, m, 6)
    both, x_both = _least(per_joint, sigma)
    weighted, x_w = _least(per_joint * scale, sigma, scale)

    def settle(norms: np.ndarray) -> np.ndarray:
        out = norms.min(axis=-1) if norms.shape[-1] else np.full(g, np.inf)
        return np.where(exact, 0.0, np.where(far, np.inf, out))

    if not alone:
        return Found(settle(both), settle(weighted))
    rot, x_rot = _least(per_joint[..., :3], sigma)
    disp, x_disp = _least(per_joint[..., 3:], sigma)
    hidden = (exact | far)[:, None]
    return Found(settle(both), settle(weighted), settle(rot), settle(disp), x_w * scale, x_rot, x_disp, x_both,
                 tuple(np.where(hidden, np.inf, v) for v in (weighted, rot, disp, both)))


def stack_distances(pipeline: Pipeline, js: kinematics.JointScrews, block_ranks: np.ndarray,
                    tolerance: DesignTolerance | None = None, spectra: Sequence[Spectrum | None] = ()
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per pose of a stack: the distance of the nearest kept decision [rad, /L], of the
    farthest dropped one, and the change of the rank of ``M_N`` at the tolerance.

    Only the decisions next to the rank threshold (the smallest kept and the largest
    dropped singular value of each block) are measured, to first order (the changes are
    not applied and checked as :func:`decisions` does), all poses of one decision index at once.

    Args:
        pipeline: The :class:`~mechscrew.analysis.pipeline.Pipeline` the poses were ranked by.
        js: Screws of the N poses (with ``centres``).
        block_ranks: (N, B) each block's rank as the pipeline decided it.
        tolerance: The design tolerance (default :class:`DesignTolerance`).
        spectra: Each block's SVD as the pipeline took it (``StackResult.spectra``): not
            decomposed again.
    """
    tolerance = tolerance or DesignTolerance()
    n = len(js)
    spatial = pipeline.spatial(js.twists)
    scale = tolerance_scale(pipeline, tolerance)
    kept_min, dropped_max = np.full(n, np.inf), np.zeros(n)
    change = np.zeros(n, dtype=int)
    for b, block in enumerate(pipeline.decomposition.blocks):
        size = max(1, block.freedoms.size ** 2 * (len(block.loops) * 6 + len(block.couplings)) * 6)
        step = max(1, _CHUNK // size)
        for start in range(0, n, step):
            stop = min(n, start + step)
            spectrum = spectra[b] if spectra else None
            raw = block_spectrum(pipeline, spatial[start:stop], js.centres[start:stop], b,
                         None if spectrum is None else spectrum.select(slice(start, stop)))
            if raw is None:
                continue
            k = raw.sigma.shape[1]
            ranks = np.asarray(block_ranks[start:stop, b], dtype=int)
            for r in np.unique(ranks):
                at = np.flatnonzero(ranks == r)
                rows = start + at
                if 0 < r <= k:
                    found = solve(raw, at, int(r) - 1, scale)
                    kept_min[rows] = np.minimum(kept_min[rows], found.combined)
                    change[rows] -= (found.weighted < 1.0).astype(int)
                if r < k:
                    found = solve(raw, at, int(r), scale)
                    dropped_max[rows] = np.maximum(dropped_max[rows], found.combined)
                    change[rows] += (found.weighted >= 1.0).astype(int)
    return readonly(kept_min), readonly(dropped_max), readonly(change, int)


