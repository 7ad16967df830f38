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
from .distances import BlockSpectrum, Found, block_rows, block_spectrum, solve, stack_distances, tolerance_scale
from .tolerance import DEFAULT_ANGLE, DEFAULT_TOLERANCE, FAR_DISTANCE, DesignTolerance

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

#: A joint takes part in a singular vector when its freedoms' rates reach this fraction of the largest.
_SUPPORT = 1e-3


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
class _Solved:
    """The single-joint changes that make one singular value exact."""

    rotation: float  # smallest axis rotation alone, over the joints [rad]
    displacement: float  # smallest displacement alone [/ L]
    combined: float  # smallest change of one joint, rotation and displacement [rad, / L]
    weighted: float  # the same in units of the tolerance [-]
    changes: tuple[tuple[int, np.ndarray], ...]  # (joint position, change (6,) [rad, / L]): best weighted,
    # then best rotation alone and best displacement alone when other joints


def _one(found: Found, k: int) -> _Solved:
    """Pose ``k`` of a :func:`~mechscrew.distances.solve` with ``alone``, with its changes: the best
    weighted joint's, then the best rotation alone and the best displacement alone when other joints."""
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


def decisions(pipeline: Pipeline, js: kinematics.JointScrews, block_ranks: np.ndarray,
              tolerance: DesignTolerance | None = None) -> tuple[Decision, ...]:
    """Every rank decision of ``M_N`` at one pose (``js`` a stack of one, with centres), with
    its distance, joints and fix."""
    tolerance = tolerance or DesignTolerance()
    p = pipeline
    spatial = p.spatial(js.twists)
    scale = tolerance_scale(p, tolerance)
    length = float(p.length)
    names = p.graph.edge_names
    raws = [block_spectrum(p, spatial, js.centres, b) for b in range(len(p.decomposition.blocks))]
    peak = max((float(r.sigma[0].max()) for r in raws if r is not None and r.sigma.size), default=1.0) or 1.0
    out = []
    for b, raw in enumerate(raws):
        if raw is None:
            continue
        freedoms = p.decomposition.blocks[b].freedoms
        rank = int(block_ranks[0, b])
        for i in range(raw.sigma.shape[1]):
            found = _one(solve(raw, np.zeros(1, dtype=int), i, scale, alone=True), 0)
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


def _verified(pipeline: Pipeline, spatial: np.ndarray, centres: np.ndarray, b: int, i: int, raw: BlockSpectrum,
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
        after = np.linalg.svd(block_rows(pipeline, moved, b)[0][0], compute_uv=False)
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
