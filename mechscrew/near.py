"""How close to the other state of constraint: the geometric distance of every rank decision.

Every singular value σ of a block of the length-normalised motion network ``M_N`` is a
rank decision: kept (a constraint that stops a motion) or dropped (a redundant constraint
and a freedom). Its **distance** is the smallest change of one joint's geometry that
makes σ exactly zero, to first order:

- a joint e is moved rigidly by a small displacement ξ_e = (α_e, β_e): a rotation α_e
  [rad] about its centre (its axis tilts by |α_e|) and a translation β_e [m];
- each of its freedoms' unit twists $ changes by the Lie bracket [ξ_e, $];
- σ_i = 0 where some v gives M v = 0. With v = v_i + δv, the rows of the larger singular
  values take up δv, and the others must vanish: for every left singular vector u_j,
  j ≥ i (the left null space included), Σ_f v_if u_jᵀ[ξ, $_f] = −σ_i δ_ij, a linear
  system in ξ (first-order perturbation of the singular value and of its neighbours);
- each joint's least-norm solution is its distance: ``distance_rad`` the smallest axis
  rotation of one joint (positions held) [rad], ``distance_m`` the smallest displacement
  of one joint (axes held) [m], ``distance`` the smallest change of one joint measured as
  √(|α|² + |β/L|²), L the mechanism's characteristic length
  (:func:`mechscrew.kinematics.characteristic_length`, the RMS distance of the joint
  centres from their centroid) [rad, lengths / L]. A joint that cannot make the system
  hold (a ratio of a coupling, which no geometry changes) is infinitely far.

The distance does not depend on the units (metres or millimetres give the same radians,
and metres in the file's units), nor, to first order, on how the rows of ``M_N`` are
normalised (the set of degenerate geometries is the same). A change spread over every
joint would need less (σ / |G|, G the gradient of σ over all joints' displacements); one joint alone needs
at least σ / |G_e|, and is what a designer changes.

Every reported change is checked beyond first order: applied exactly to the joint's screws
(a rigid rotation about its centre and a shift), it must bring σ below 5 % of its value (or
below twice the change's size, what a first-order step of that size leaves); a change that
does not, or is larger than :data:`FAR_DISTANCE`, is *far* (infinite distance).

A **design tolerance** (angle τ_a [rad], length τ_ℓ [m], default τ_ℓ = τ_a·L) measures
the change in its own units, |α|/τ_a and |β|/τ_ℓ: at the tolerance a singular value counts
as zero when one joint's change of weighted size below 1 makes it exact. A kept decision
that near is a *near-freedom* (within the tolerance the mechanism moves, and carries one
more redundant constraint); a dropped one that is not (its geometry is off exact by more
than the tolerance, though its σ fell under the rank threshold) is a *near-redundancy*.
The *fix* is that change, joint by joint.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import kinematics
from .rank import Spectrum, decompose, gram_ratio
from .utils import cross, readonly

if TYPE_CHECKING:
    from .pipeline import Pipeline

__all__ = [
    "DEFAULT_ANGLE",
    "DEFAULT_TOLERANCE",
    "FAR_DISTANCE",
    "Decision",
    "DesignTolerance",
    "JointFix",
    "Nearness",
    "decisions",
    "nearness",
    "stack_distances",
]

#: Default design tolerance [rad]: tight, so that only decisions within rounding error are near.
DEFAULT_ANGLE = 1e-9
#: Largest first-order change taken at its word [rad, / L]; larger ones are reported as infinite.
FAR_DISTANCE = 0.3
#: A joint takes part in a singular vector when its freedoms' rates reach this fraction of the largest.
_SUPPORT = 1e-3
#: Elements (N · k · f) of one gradient batch: sweeps are chunked under it.
_CHUNK = 2_000_000


@dataclass(frozen=True)
class DesignTolerance:
    """A design or manufacturing tolerance.

    Attributes:
        angle: Axis rotation that counts as zero [rad].
        length: Axis displacement that counts as zero [m]; ``None``: ``angle`` × the
            mechanism's characteristic length.
    """

    angle: float = DEFAULT_ANGLE
    length: float | None = None

    def __post_init__(self) -> None:
        # Up to the reach of the first-order distances: beyond it no decision is searched.
        if not (isinstance(self.angle, float | int) and 1e-12 <= float(self.angle) <= FAR_DISTANCE):
            raise ValueError(f"tolerance angle {self.angle!r} must lie in [1e-12, {FAR_DISTANCE}] rad (distances "
                             "are first order up to there)")
        if self.length is not None and not (isinstance(self.length, float | int) and float(self.length) > 0.0
                                            and math.isfinite(float(self.length))):
            raise ValueError(f"tolerance length {self.length!r} must be a positive length [m]")

    def resolved(self, length: float) -> tuple[float, float]:
        """(angle [rad], length [m]) with the default length for a mechanism of size ``length``."""
        return float(self.angle), float(self.length) if self.length is not None else float(self.angle) * length

    def describe(self, length: float) -> str:
        """``1e-09 rad`` or ``1e-09 rad, 2e-06 m``."""
        angle, span = self.resolved(length)
        return f"{angle:.3g} rad" if self.length is None else f"{angle:.3g} rad, {span:.3g} m"


#: The default design tolerance.
DEFAULT_TOLERANCE = DesignTolerance()


@dataclass(frozen=True)
class JointFix:
    """One joint's share of the change that makes a decision exact.

    Attributes:
        joint: Joint name.
        rotation: Angle to rotate its axis by, about its centre [rad].
        about: Unit direction of that rotation (world frame).
        displacement: Distance to move it by [m].
        along: Unit direction of that displacement (world frame).
    """

    joint: str
    rotation: float
    about: tuple[float, float, float]
    displacement: float
    along: tuple[float, float, float]

    def describe(self) -> str:
        """``rotate J's axis by 4.2e-05 rad about (0, 1, 0)`` and/or ``move J by 1e-3 m along (…)``."""
        parts = []
        if self.rotation > 0.0:
            parts.append(f"rotate {self.joint}'s axis by {self.rotation:.2g} rad about {_vec(self.about)}")
        if self.displacement > 0.0:
            parts.append(f"move {self.joint} by {self.displacement:.2g} m along {_vec(self.along)}")
        return " and ".join(parts)


@dataclass(frozen=True)
class Decision:
    """One rank decision of ``M_N``: a singular value of one block, with its distance.

    Attributes:
        block: Block of ``M_N``.
        index: Position of the singular value in its block (0 the largest).
        kept: Counted as a constraint (``True``) or as zero (``False``) at the rank threshold.
        singular_value: σ relative to the largest singular value of the network [-].
        distance: Smallest change of one joint (rotation and displacement, |α|² + |β/L|²)
            that makes σ exactly zero [rad, lengths / L] (see the module).
        distance_rad: Smallest rotation of one joint's axis alone (positions held) [rad].
        distance_m: Smallest displacement of one joint alone (axes held) [m].
        weighted: The smallest change of one joint in units of the tolerance [-]: zero at
            the tolerance when < 1.
        joints: Joints whose freedoms take part in the singular vector (the motion).
        fix: The change that makes the decision exact: the joint nearest in the tolerance's
            units first, then the nearest by rotation alone and by displacement alone.
    """

    block: int
    index: int
    kept: bool
    singular_value: float
    distance: float
    distance_rad: float
    distance_m: float
    weighted: float
    joints: tuple[str, ...]
    fix: tuple[JointFix, ...]

    @property
    def near(self) -> bool:
        """Whether the tolerance decides otherwise than the rank threshold."""
        return (self.weighted < 1.0) if self.kept else (self.weighted >= 1.0)

    @property
    def kind(self) -> str:
        """``freedom`` (kept, within the tolerance of moving) or ``redundancy`` (dropped, not exact)."""
        return "freedom" if self.kept else "redundancy"

    @property
    def label(self) -> str:
        """What the decision is, in the reports' words."""
        return ("near-freedom (moves within the tolerance)" if self.kept
                else "near-redundancy (not exact beyond the tolerance)")

    def fix_text(self) -> str:
        """The fix in words: the nearest change, then the alternatives."""
        words = [f.describe() for f in self.fix if f.describe()]
        return "; or ".join(words)


@dataclass(frozen=True)
class Nearness:
    """The distances of one pose's rank decisions and the counts at a design tolerance.

    Attributes:
        tolerance: The design tolerance.
        length: Characteristic length L [m].
        decisions: Every decision that has a singular value, block by block.
        motion_rank: Rank of ``M_N`` at the tolerance.
        net_freedom: F_N at the tolerance.
        redundant_constraints: C_N at the tolerance.
        idle: Idle freedoms (as at the rank threshold: not re-decided).
        mobility: F_N − idle at the tolerance.
        blocks: Loops of each block of ``M_N``.
    """

    tolerance: DesignTolerance
    length: float
    decisions: tuple[Decision, ...]
    motion_rank: int
    net_freedom: int
    redundant_constraints: int
    idle: int
    mobility: int
    blocks: tuple[tuple[int, ...], ...] = ()

    @property
    def near(self) -> tuple[Decision, ...]:
        """The decisions the tolerance decides otherwise, nearest first."""
        return tuple(sorted((d for d in self.decisions if d.near), key=lambda d: d.distance))

    @property
    def nearest_kept(self) -> Decision | None:
        """The kept decision closest to the other state."""
        kept = [d for d in self.decisions if d.kept]
        return min(kept, key=lambda d: d.distance) if kept else None

    @property
    def farthest_dropped(self) -> Decision | None:
        """The dropped decision farthest from exact."""
        dropped = [d for d in self.decisions if not d.kept]
        return max(dropped, key=lambda d: d.distance) if dropped else None

    def within(self) -> dict[str, int]:
        """The integer fields at the tolerance (names of the report contract)."""
        return {"motion_rank": self.motion_rank, "net_freedom": self.net_freedom,
                "redundant_constraints": self.redundant_constraints, "idle": self.idle, "mobility": self.mobility}


def _vec(v: Sequence[float]) -> str:
    return "(" + ", ".join(f"{0.0 if abs(x) < 5e-5 else x:.4g}" for x in v) + ")"


@dataclass(frozen=True)
class _Raw:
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


def _rows(pipeline: Pipeline, spatial: np.ndarray, b: int) -> tuple[np.ndarray, np.ndarray]:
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


def _block(pipeline: Pipeline, spatial: np.ndarray, centres: np.ndarray, b: int, spectrum: Spectrum | None = None
           ) -> _Raw | None:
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
        rows, weights = _rows(p, spatial, b)
        if rows.shape[1] == 0:
            return None
        u, sigma, vt = decompose(rows, gram_ratio(p.tol))
    ul = u[:, : loops.size * order].reshape(n, loops.size, order, u.shape[1])
    edges, position = np.unique(edge_of, return_inverse=True)
    member = np.zeros((f.size, edges.size))
    member[np.arange(f.size), position] = 1.0
    c = (centres[:, edges] - p.centre[None, None, :]) / p.length  # (N, E_b, 3)
    return _Raw(sigma, vt, ul, weights, basis, t6, member, c, edges)


def _weights(pipeline: Pipeline, tolerance: DesignTolerance) -> np.ndarray:
    """(6,) the tolerance's size of each displacement component: rotation [rad], translation / L."""
    angle, span = tolerance.resolved(pipeline.length)
    return np.array([angle] * 3 + [span / pipeline.length] * 3)


def _jacobian(raw: _Raw, poses: np.ndarray, i: int) -> np.ndarray:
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

_LINEAR = FAR_DISTANCE
#: A singular value below this fraction of its block's largest is zero to rounding: exact, distance 0.
_NOISE = 1e-13


@dataclass(frozen=True)
class _Solved:
    """The single-joint changes that make one singular value exact."""

    rotation: float  # smallest axis rotation alone, over the joints [rad]
    displacement: float  # smallest displacement alone [/ L]
    combined: float  # smallest change of one joint, rotation and displacement [rad, / L]
    weighted: float  # the same in units of the tolerance [-]
    changes: tuple[tuple[int, np.ndarray], ...]  # (joint position, change (6,) [rad, / L]): best weighted,
    # then best rotation alone and best displacement alone when other joints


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
            x = -sigma[:, None, None] * np.linalg.pinv(a, rcond=1e-10)[..., 0]
        residual = np.einsum("gemc,gec->gem", a, x)
        residual[..., 0] += sigma[:, None]
        norms = np.linalg.norm(x, axis=-1)
        physical = norms if scale is None else np.abs(x * scale).max(axis=-1)
        # Beyond _LINEAR the first-order change means nothing: that joint is far, not near.
        ok = (np.linalg.norm(residual, axis=-1) <= 0.5 * sigma[:, None]) & (physical <= _LINEAR)
    return np.where(ok, norms, np.inf), x


@dataclass(frozen=True)
class _Found:
    """The smallest single-joint changes that make σ_i exact, at G poses [rad, / L]: ``combined``
    (rotation and displacement) and ``weighted`` (in the tolerance's units) (G,); with ``alone``, also
    ``rotation`` and ``displacement`` alone and each pose's per-joint solutions."""

    combined: np.ndarray
    weighted: np.ndarray
    rotation: np.ndarray | None = None
    displacement: np.ndarray | None = None
    x_weighted: np.ndarray | None = None  # (G, E, 6) [tolerance units]
    x_rotation: np.ndarray | None = None  # (G, E, 3) [rad]
    x_displacement: np.ndarray | None = None  # (G, E, 3) [/ L]
    per_joint: tuple[np.ndarray, ...] = ()  # (G, E) norms of the weighted, rotation and displacement solutions


def _solve(raw: _Raw, poses: np.ndarray, i: int, scale: np.ndarray, alone: bool = False) -> _Found:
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
    both, _ = _least(per_joint, sigma)
    weighted, x_w = _least(per_joint * scale, sigma, scale)

    def settle(norms: np.ndarray) -> np.ndarray:
        out = norms.min(axis=-1) if norms.shape[-1] else np.full(g, np.inf)
        return np.where(exact, 0.0, np.where(far, np.inf, out))

    if not alone:
        return _Found(settle(both), settle(weighted))
    rot, x_rot = _least(per_joint[..., :3], sigma)
    disp, x_disp = _least(per_joint[..., 3:], sigma)
    hidden = (exact | far)[:, None]
    return _Found(settle(both), settle(weighted), settle(rot), settle(disp), x_w * scale, x_rot, x_disp,
                  tuple(np.where(hidden, np.inf, v) for v in (weighted, rot, disp)))


def _one(found: _Found, k: int) -> _Solved:
    """Pose ``k`` of a :func:`_solve` with ``alone``, with its changes: the best weighted joint's, then
    the best rotation alone and the best displacement alone when other joints."""
    assert found.rotation is not None and found.displacement is not None
    assert found.x_weighted is not None and found.x_rotation is not None and found.x_displacement is not None
    weighted, rot, disp = (v[k] for v in found.per_joint)
    changes: list[tuple[int, np.ndarray]] = []
    if np.isfinite(weighted).any():
        e = int(np.argmin(weighted))
        changes.append((e, found.x_weighted[k, e]))
    for norms, x, part in ((rot, found.x_rotation[k], slice(0, 3)), (disp, found.x_displacement[k], slice(3, 6))):
        if np.isfinite(norms).any():
            e = int(np.argmin(norms))
            if all(e != c for c, _ in changes):
                change = np.zeros(6)
                change[part] = x[e]
                changes.append((e, change))
    return _Solved(float(found.rotation[k]), float(found.displacement[k]), float(found.combined[k]),
                   float(found.weighted[k]), tuple(changes))


def stack_distances(pipeline: Pipeline, js: kinematics.JointScrews, block_ranks: np.ndarray,
                    tolerance: DesignTolerance | None = None, spectra: Sequence[Spectrum | None] = ()
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per pose of a stack: the distance of the nearest kept decision [rad, /L], of the
    farthest dropped one, and the change of the rank of ``M_N`` at the tolerance.

    Only the decisions next to the rank threshold (the smallest kept and the largest
    dropped singular value of each block) are measured, to first order (the changes are
    not applied and checked as :func:`decisions` does), all poses of one decision index at once.

    Args:
        pipeline: The :class:`~mechscrew.pipeline.Pipeline` the poses were ranked by.
        js: Screws of the N poses (with ``centres``).
        block_ranks: (N, B) each block's rank as the pipeline decided it.
        tolerance: The design tolerance (default :class:`DesignTolerance`).
        spectra: Each block's SVD as the pipeline took it (``StackResult.spectra``): not
            decomposed again.
    """
    tolerance = tolerance or DesignTolerance()
    n = len(js)
    spatial = pipeline.spatial(js.twists)
    scale = _weights(pipeline, tolerance)
    kept_min, dropped_max = np.full(n, np.inf), np.zeros(n)
    change = np.zeros(n, dtype=int)
    for b, block in enumerate(pipeline.decomposition.blocks):
        size = max(1, block.freedoms.size ** 2 * (len(block.loops) * 6 + len(block.couplings)) * 6)
        step = max(1, _CHUNK // size)
        for start in range(0, n, step):
            stop = min(n, start + step)
            spectrum = spectra[b] if spectra else None
            raw = _block(pipeline, spatial[start:stop], js.centres[start:stop], b,
                         None if spectrum is None else spectrum.select(slice(start, stop)))
            if raw is None:
                continue
            k = raw.sigma.shape[1]
            ranks = np.asarray(block_ranks[start:stop, b], dtype=int)
            for r in np.unique(ranks):
                at = np.flatnonzero(ranks == r)
                rows = start + at
                if 0 < r <= k:
                    found = _solve(raw, at, int(r) - 1, scale)
                    kept_min[rows] = np.minimum(kept_min[rows], found.combined)
                    change[rows] -= (found.weighted < 1.0).astype(int)
                if r < k:
                    found = _solve(raw, at, int(r), scale)
                    dropped_max[rows] = np.maximum(dropped_max[rows], found.combined)
                    change[rows] += (found.weighted >= 1.0).astype(int)
    return readonly(kept_min), readonly(dropped_max), readonly(change, int)


def decisions(pipeline: Pipeline, js: kinematics.JointScrews, block_ranks: np.ndarray,
              tolerance: DesignTolerance | None = None) -> tuple[Decision, ...]:
    """Every rank decision of ``M_N`` at one pose (``js`` a stack of one, with centres), with
    its distance, joints and fix."""
    tolerance = tolerance or DesignTolerance()
    p = pipeline
    spatial = p.spatial(js.twists)
    scale = _weights(p, tolerance)
    length = float(p.length)
    names = p.graph.edge_names
    raws = [_block(p, spatial, js.centres, b) for b in range(len(p.decomposition.blocks))]
    peak = max((float(r.sigma[0].max()) for r in raws if r is not None and r.sigma.size), default=1.0) or 1.0
    out = []
    for b, raw in enumerate(raws):
        if raw is None:
            continue
        freedoms = p.decomposition.blocks[b].freedoms
        rank = int(block_ranks[0, b])
        for i in range(raw.sigma.shape[1]):
            found = _one(_solve(raw, np.zeros(1, dtype=int), i, scale, alone=True), 0)
            rates = np.abs(raw.vt[0, i])
            on = np.flatnonzero(rates > _SUPPORT * max(float(rates.max()), 1e-300))
            joints = tuple(dict.fromkeys(names[int(e)] for e in p.freedom_edge[freedoms[on]]))
            found = _verified(p, spatial, js.centres, b, i, raw, found, scale)
            fixes = tuple(_joint_fix(names[int(raw.edges[e])], change, length) for e, change in found.changes)
            out.append(Decision(
                block=b, index=i, kept=i < rank, singular_value=float(raw.sigma[0, i]) / peak,
                distance=found.combined, distance_rad=found.rotation, distance_m=found.displacement * length,
                weighted=found.weighted, joints=joints, fix=fixes,
            ))
    return tuple(out)


#: A fix is kept when, applied exactly to the joint's screws, it leaves σ below this fraction of its value
#: (or below twice the change's size [rad, / L], what a first-order step of that size leaves).
_VERIFIED = 0.05


def _moved(spatial: np.ndarray, freedoms: np.ndarray, centre: np.ndarray, change: np.ndarray) -> np.ndarray:
    """Spatial twists (1, 6, F) with the given freedoms' joint moved rigidly: turned by change[:3] [rad]
    about its ``centre`` (relative to the centroid, / L), then shifted by change[3:] [/ L]."""
    angle = float(np.linalg.norm(change[:3]))
    k = change[:3] / angle if angle > 0 else np.zeros(3)
    skew = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    rotation = np.eye(3) + math.sin(angle) * skew + (1.0 - math.cos(angle)) * skew @ skew
    shift = centre + change[3:] - rotation @ centre
    out = np.array(spatial)
    omega = rotation @ out[0, :3, freedoms].T
    out[0, :3, freedoms] = omega.T
    out[0, 3:, freedoms] = (rotation @ out[0, 3:, freedoms].T + np.cross(shift[:, None], omega, axis=0)).T
    return out


def _verified(pipeline: Pipeline, spatial: np.ndarray, centres: np.ndarray, b: int, i: int, raw: _Raw,
              found: _Solved, scale: np.ndarray) -> _Solved:
    """``found`` with each change checked exactly (not to first order): applied to the joint's screws,
    it must bring σ_i below :data:`_VERIFIED` of its value (twice the change's size when larger); a
    distance whose change fails is infinite."""
    sigma = float(raw.sigma[0, i])
    if sigma <= 0.0 or not found.changes:
        return found
    freedoms = pipeline.decomposition.blocks[b].freedoms
    kept: list[tuple[int, np.ndarray]] = []
    failed = {"weighted": False, "rotation": False, "displacement": False}
    for n_change, (e, change) in enumerate(found.changes):
        edge = int(raw.edges[e])
        on = freedoms[pipeline.freedom_edge[freedoms] == edge]
        moved = _moved(spatial, on, raw.centres[0, e], change)
        after = np.linalg.svd(_rows(pipeline, moved, b)[0][0], compute_uv=False)
        allowed = max(_VERIFIED, 2.0 * float(np.linalg.norm(change)))
        ok = i < after.size and float(after[i]) <= allowed * sigma
        if ok:
            kept.append((e, change))
            continue
        rotation, shift = float(np.linalg.norm(change[:3])), float(np.linalg.norm(change[3:]))
        if n_change == 0:
            failed["weighted"] = True
        if shift == 0.0:
            failed["rotation"] = True
        elif rotation == 0.0:
            failed["displacement"] = True
    inf = math.inf
    return _Solved(inf if failed["rotation"] else found.rotation, inf if failed["displacement"] else found.displacement,
                   inf if failed["weighted"] else found.combined, inf if failed["weighted"] else found.weighted,
                   tuple(kept))


def _joint_fix(name: str, change: np.ndarray, length: float) -> JointFix:
    """One joint's change (6,) [rad, / L] in words' units."""
    a, d = change[:3], change[3:] * length
    rotation, shift = float(np.linalg.norm(change[:3])), float(np.linalg.norm(change[3:]))
    if shift < 0.01 * rotation:  # a part below 1 % of the other (radians against lengths / L) is left out
        d = np.zeros(3)
    elif rotation < 0.01 * shift:
        a = np.zeros(3)
    return JointFix(name, float(np.linalg.norm(a)), _unit(a), float(np.linalg.norm(d)), _unit(d))


def _unit(v: np.ndarray) -> tuple[float, float, float]:
    norm = float(np.linalg.norm(v))
    u = v / norm if norm > 0 else np.zeros(3)
    return (float(u[0]), float(u[1]), float(u[2]))


def nearness(pipeline: Pipeline, q: np.ndarray, tolerance: DesignTolerance, idle: int,
             motion_rank: int | None = None) -> Nearness:
    """The decisions at one closed pose and the counts at ``tolerance``.

    Args:
        pipeline: The model's :class:`~mechscrew.pipeline.Pipeline`.
        q: The configuration.
        tolerance: The design tolerance.
        idle: Idle freedoms at the pose (kept at the tolerance).
        motion_rank: Rank of ``M_N`` at the rank threshold (checked against the blocks').
    """
    p = pipeline
    js = kinematics.screws(p.model, q, centres=True)
    stack = p.evaluate(js)
    ranks = np.asarray(stack.motion.blocks)
    found = decisions(p, js, ranks, tolerance)
    rank = int(stack.motion.rank[0])
    if motion_rank is not None and motion_rank != rank:
        raise AssertionError("the nearness ranks differ from the pose's")  # a bug, never bad input
    change = sum(1 for d in found if not d.kept and d.near) - sum(1 for d in found if d.kept and d.near)
    at_tol = rank + change
    n_free = int(p.n_free)
    rows = int(p.order) * int(p.graph.n_loops) + int(p.couplings.shape[0])
    blocks = tuple(tuple(b.loops) for b in p.decomposition.blocks)
    return Nearness(tolerance, float(p.length), found, at_tol, n_free - at_tol, rows - at_tol, idle,
                    n_free - at_tol - idle, blocks)
