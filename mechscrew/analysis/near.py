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
below twice the change's size, what a first-order step of that size leaves). A joint whose
change does not is passed over for the next nearest (to first order, another pin's tilt can
cancel a tilted pin's and still leave σ once applied); when none of the nearest few holds, or
the change is larger than :data:`FAR_DISTANCE`, the decision is *far* (infinite distance).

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

from mechscrew import kinematics
from mechscrew.analysis.distances import (
    BlockSpectrum,
    Found,
    block_rows,
    block_spectrum,
    solve,
    stack_distances,
    tolerance_scale,
)
from mechscrew.analysis.tolerance import DEFAULT_ANGLE, DEFAULT_TOLERANCE, FAR_DISTANCE, DesignTolerance
from mechscrew.utils import TINY

if TYPE_CHECKING:
    from mechscrew.analysis.pipeline import Pipeline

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

#: A direction's component below this prints as 0 (directions are printed to 4 digits) [-].
_PRINTED_ZERO = 5e-5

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
    return "(" + ", ".join(f"{0.0 if abs(x) < _PRINTED_ZERO else x:.4g}" for x in v) + ")"


@dataclass(frozen=True)
class _Solved:
    """The single-joint changes that make one singular value exact."""

    rotation: float  # smallest axis rotation alone, over the joints [rad]
    displacement: float  # smallest displacement alone [/ L]
    combined: float  # smallest change of one joint, rotation and displacement [rad, / L]
    weighted: float  # the same in units of the tolerance [-]
    changes: tuple[tuple[int, np.ndarray], ...]  # (joint position, change (6,) [rad, / L]): best weighted,
    # then best rotation alone and best displacement alone when other joints


#: Kinds of single-joint change, as :class:`~mechscrew.analysis.distances.Found` orders its per-joint solutions.
_KINDS = ("weighted", "rotation", "displacement", "combined")

#: Joints tried per kind of change, nearest first to first order: the first whose change holds
#: beyond first order gives the distance; when none of these does, that kind is far.
_CANDIDATES = 8


def _candidates(found: Found, k: int) -> dict[str, list[tuple[float, int, np.ndarray]]]:
    """Pose ``k`` of a :func:`~mechscrew.analysis.distances.solve` with ``alone``: for each kind of change, the
    joints with a first-order solution, nearest first, as (its norm, joint position, change (6,) [rad, / L])."""
    assert found.x_weighted is not None and found.x_rotation is not None and found.x_displacement is not None
    assert found.x_combined is not None
    changes = {"weighted": found.x_weighted[k], "combined": found.x_combined[k]}
    for kind, x, part in (("rotation", found.x_rotation[k], slice(0, 3)),
                          ("displacement", found.x_displacement[k], slice(3, 6))):
        full = np.zeros((x.shape[0], 6))
        full[:, part] = x
        changes[kind] = full
    out = {}
    for kind, norms in zip(_KINDS, found.per_joint, strict=True):
        norms = norms[k]
        order = [int(e) for e in np.argsort(norms, kind="stable") if np.isfinite(norms[e])][:_CANDIDATES]
        out[kind] = [(float(norms[e]), e, changes[kind][e]) for e in order]
    return out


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
            first = solve(raw, np.zeros(1, dtype=int), i, scale, alone=True)
            rates = np.abs(raw.vt[0, i])
            on = np.flatnonzero(rates > _SUPPORT * max(float(rates.max()), TINY))
            joints = tuple(dict.fromkeys(names[int(e)] for e in p.freedom_edge[freedoms[on]]))
            found = _verified(p, spatial, b, i, raw, first)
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


def _holds(pipeline: Pipeline, spatial: np.ndarray, b: int, i: int, raw: BlockSpectrum, e: int,
           change: np.ndarray) -> bool:
    """Whether joint ``e``'s change, applied exactly to its screws (not to first order), brings σ_i below
    :data:`_VERIFIED` of its value (twice the change's size when larger)."""
    freedoms = pipeline.decomposition.blocks[b].freedoms
    on = freedoms[pipeline.freedom_edge[freedoms] == int(raw.edges[e])]
    moved = _moved(spatial, on, raw.centres[0, e], change)
    after = np.linalg.svd(block_rows(pipeline, moved, b)[0][0], compute_uv=False)
    allowed = max(_VERIFIED, 2.0 * float(np.linalg.norm(change)))
    return i < after.size and float(after[i]) <= allowed * float(raw.sigma[0, i])


def _verified(pipeline: Pipeline, spatial: np.ndarray, b: int, i: int, raw: BlockSpectrum, found: Found) -> _Solved:
    """The distances of σ_i checked beyond first order, kind by kind (weighted, rotation alone,
    displacement alone, combined): the nearest joint whose change, applied exactly, holds (see
    :func:`_holds`) gives the distance; a kind none of whose first :data:`_CANDIDATES` joints holds is
    far (infinite). A first-order minimum over joints is not enough: the nearest joint to first
    order may have no exact change at all (a tilted pin of a four-bar is undone only at that pin,
    though another pin's tilt cancels it to first order), and the next one is the distance."""
    assert found.rotation is not None and found.displacement is not None
    settled = {"weighted": float(found.weighted[0]), "rotation": float(found.rotation[0]),
               "displacement": float(found.displacement[0]), "combined": float(found.combined[0])}
    if float(raw.sigma[0, i]) <= 0.0:
        return _Solved(settled["rotation"], settled["displacement"], settled["combined"], settled["weighted"], ())
    checked: dict[tuple[int, bytes], bool] = {}

    def holds(e: int, change: np.ndarray) -> bool:
        key = (e, change.tobytes())
        if key not in checked:
            checked[key] = _holds(pipeline, spatial, b, i, raw, e, change)
        return checked[key]

    best: dict[str, tuple[int, np.ndarray] | None] = {}
    for kind, candidates in _candidates(found, 0).items():
        if not candidates:  # exact (0) or far (inf) as solved, or no joint at all
            best[kind] = None
            continue
        chosen = next(((norm, e, change) for norm, e, change in candidates if holds(e, change)), None)
        settled[kind] = math.inf if chosen is None else chosen[0]
        best[kind] = None if chosen is None else (chosen[1], chosen[2])
    changes: list[tuple[int, np.ndarray]] = []
    for kind in ("weighted", "rotation", "displacement"):
        pick = best[kind]
        if pick is not None and all(pick[0] != e for e, _ in changes):
            changes.append(pick)
    return _Solved(settled["rotation"], settled["displacement"], settled["combined"], settled["weighted"],
                   tuple(changes))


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
        pipeline: The model's :class:`~mechscrew.analysis.pipeline.Pipeline`.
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
