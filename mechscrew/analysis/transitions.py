"""Transitions along a path of configurations: where the state of constraint changes.

Between neighbouring samples whose counts differ, the change is located by bisection;
an isolated singular pose (a rank margin dipping to zero between samples that agree)
by golden-section search on the margin; the end of the closed range by bisection. Each
is classified (``constraint singularity``, ``actuation singularity``, ``idle change``,
``closure lost``), and at singular poses the extra freedom is called *finite* when
stepping along it and re-closing keeps the rank, *instantaneous* otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.pipeline import Pipeline, StackResult
from mechscrew.analysis.results import COUNTS
from mechscrew.closure.continuation import Closer
from mechscrew.closure.pose import CLOSURE_TOL, close
from mechscrew.exceptions import ClosureError
from mechscrew.io import validate
from mechscrew.utils import UNIT_ZERO, Tolerances
from urdf_ext import ClosedLoopModel

__all__ = ["KEYS", "Runner", "Transition", "locate", "sample_span"]

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
_DIP = 1e-2  # a margin that falls below this fraction of its neighbours' is a singular pose
_LOCAL_TOL = 1e-4  # rank threshold at a located singular pose, at most [-]
_REFINE_TOL = 1e-12  # closure tolerance of the refinement points [-]
_SAME = 1e-3  # two transitions closer than this fraction of a sample apart are one
#: The counts compared between samples (:data:`mechscrew.analysis.results.COUNTS`).
KEYS = COUNTS


@dataclass(frozen=True)
class Transition:
    """A located change of the state of constraint.

    Attributes:
        at: Driven joint → value at the located pose [rad or m] (every one-freedom
            joint for trajectories without driven joints).
        parameter: Fractional sample index of the located pose.
        kind: ``constraint singularity``, ``actuation singularity``, ``idle change``
            or ``closure lost``.
        before: Counts on the side of the lower sample.
        after: Counts on the side of the higher sample.
        singular: Counts at the located pose itself (an isolated singular pose has
            ``before == after``).
        finite: Whether the extra freedom at the pose is a finite motion (``None``
            when there is no extra freedom).
        limit: The driven joints cannot go further (closure is lost beyond).
        margin: Smallest kept singular value there, relative [-].
    """

    at: Mapping[str, float]
    parameter: float
    kind: str
    before: Mapping[str, int]
    after: Mapping[str, int]
    singular: Mapping[str, int]
    finite: bool | None
    limit: bool
    margin: float


class Runner:
    """State shared by the sweep and the refinement of its transitions: the path's continuation
    (:class:`~mechscrew.closure.continuation.Closer`) and the location tolerance."""

    def __init__(self, model: ClosedLoopModel, driven: tuple[str, ...], actuated: Sequence[str], pipeline: Pipeline,
                 location_tol: float, do_close: bool) -> None:
        self.model, self.driven, self.pipeline, self.do_close = model, driven, pipeline, do_close
        self.location_tol = location_tol
        self.actuated = tuple(actuated)
        self.closer = Closer(model, pipeline, driven, do_close)

    def point(self, values: np.ndarray, full: np.ndarray | None, k: int, s: float, q_from: np.ndarray,
              closure_tol: float = CLOSURE_TOL) -> np.ndarray:
        """The path's configuration at fractional position k + s, closed if asked: with the driven
        values interpolated (from ``q_from``), or near the given configurations interpolated
        (``full``, nothing held).

        Raises:
            ClosureError: The loops cannot be closed there.
        """
        if full is None:
            return self.closer.close_one((q_from,), values[k] + s * (values[k + 1] - values[k]), closure_tol)
        return self.closer.close_one((kinematics.interpolate(self.model, full[k], full[k + 1], s),), None,
                                     closure_tol)


def _at(runner: Runner, values: np.ndarray, full: np.ndarray | None, k: int, s: float, q: np.ndarray
        ) -> dict[str, float]:
    if full is None:
        v = values[k] + s * (values[k + 1] - values[k])
        return {j: float(x) for j, x in zip(runner.driven, v, strict=True)}
    return kinematics.joint_values(runner.model, q)


def sample_span(values: np.ndarray, full: np.ndarray | None, k: int) -> float:
    """The largest step of the driven values from sample k to k + 1 (1 for given configurations)."""
    if full is None:
        return float(np.max(np.abs(values[k + 1] - values[k])))
    return 1.0


def _key(result: StackResult) -> tuple[int, ...]:
    return tuple(result.counts(0).values())


def _classify(reference: Mapping[str, int], other: Mapping[str, int]) -> str:
    if reference["net_freedom"] != other["net_freedom"] or \
            reference["redundant_constraints"] != other["redundant_constraints"]:
        return "constraint singularity"
    if reference["locked_remaining"] != other["locked_remaining"]:
        return "actuation singularity"
    return "idle change"


def _finite(runner: Runner, q_star: np.ndarray, q_generic: np.ndarray, kind: str,
            thresholds: Tolerances) -> bool | None:
    """Step along the extra freedom at a singular pose, re-close, and see whether it stays."""
    pipeline, model = runner.pipeline, runner.model
    locked = kind == "actuation singularity" and bool(pipeline.actuated.size)
    here = pipeline.null_space(q_star, locked, thresholds)
    there = pipeline.null_space(q_generic, locked)
    extra = here - there @ (there.T @ here)
    u, sigma, _ = np.linalg.svd(extra, full_matrices=False)
    count = int(np.sum(sigma > 0.5))
    if count == 0:
        return None
    base = _key(pipeline.evaluate(q_star[None], thresholds))
    values = kinematics.joint_values(model, q_star)
    held = {j: values[j] for j in runner.actuated if j in values} if locked else {}
    step = 0.02  # [rad], lengths scaled by the characteristic length
    for k in range(count):
        dv = pipeline.tree_velocity(u[:, k])
        norm = float(np.linalg.norm(dv))
        if norm < UNIT_ZERO:
            continue
        unit = dv / norm
        try:
            q_new = np.array(close(model, kinematics.integrate(model, q_star, step * unit), held, restarts=0).q)
        except ClosureError:
            continue
        along = float(unit @ kinematics.difference(model, q_star, q_new))
        if along > 0.5 * step and _key(pipeline.evaluate(q_new[None])) == base:
            return True
    return False


def _golden(f: Callable[[float], float], lo: float, hi: float, tol: float) -> tuple[float, float]:
    a, b = lo, hi
    c, d = b - _GOLDEN * (b - a), a + _GOLDEN * (b - a)
    fc, fd = f(c), f(d)
    while b - a > tol:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - _GOLDEN * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + _GOLDEN * (b - a)
            fd = f(d)
    return (c, fc) if fc < fd else (d, fd)


def locate(
    runner: Runner, values: np.ndarray, q: np.ndarray, closed: np.ndarray, arrays: Mapping[str, np.ndarray],
    margin: np.ndarray, locked_margin: np.ndarray, full: np.ndarray | None, gaps: np.ndarray,
    advance: Callable[[int], None] | None = None,
) -> list[Transition]:
    """Locate and classify the transitions between neighbouring samples of a path.

    Args:
        runner: The sweep's state (model, pipeline, driven joints, tolerance).
        values: (N, d) driven values (the sample index for full configurations).
        q: (N, nq) the samples' configurations.
        closed: (N,) whether each sample closed.
        arrays: The integer results per sample, by name (:data:`KEYS`).
        margin: (N,) rank margin of each sample [-].
        locked_margin: (N,) the same with the actuated joints locked [-].
        full: The given configurations, for sweeps without driven joints.
        gaps: (N − 1,) neighbours too far apart to search between.
        advance: Called with the number of neighbouring pairs searched so far.
    """
    n = values.shape[0]
    pipeline = runner.pipeline
    out: list[Transition] = []

    def counts(k: int) -> dict[str, int]:
        return {key: int(arrays[key][k]) for key in KEYS}

    def point(k: int, s: float, q_from: np.ndarray) -> np.ndarray:
        return runner.point(values, full, k, s, q_from, _REFINE_TOL)

    def record(k: int, s: float, q_star: np.ndarray, before: dict[str, int], after: dict[str, int], limit: bool,
               q_generic: np.ndarray, dip: float | None = None) -> None:
        if any(abs(tr.parameter - (k + s)) < _SAME for tr in out):
            return
        evaluated = pipeline.evaluate(q_star[None])
        m = min(float(evaluated.margin[0]), float(evaluated.locked_margin[0]))
        # A located singular pose is within the location tolerance of the exact one: its
        # vanishing singular value is small, not zero. Decide its rank just above it.
        small = dip if dip is not None else (m if limit else 0.0)
        local_tol = replace(pipeline.thresholds, rank=max(pipeline.thresholds.rank, min(_LOCAL_TOL, 100.0 * small)))
        at_pose = pipeline.evaluate(q_star[None], local_tol).counts(0)
        kind = _classify(before, at_pose) if at_pose != before else _classify(before, after)
        if limit and kind == "idle change" and at_pose == before:
            kind = "closure lost"
        finite = None if kind in ("idle change", "closure lost") else _finite(runner, q_star, q_generic, kind,
                                                                              local_tol)
        out.append(Transition(
            at=MappingProxyType(_at(runner, values, full, k, s, q_star)), parameter=k + s, kind=kind,
            before=MappingProxyType(before), after=MappingProxyType(after), singular=MappingProxyType(at_pose),
            finite=finite, limit=limit, margin=m,
        ))

    keys = np.stack([arrays[key] for key in KEYS], axis=1)
    same = np.all(keys[1:] == keys[:-1], axis=1)  # (n - 1,) sample k and k + 1 agree
    both = closed[1:] & closed[:-1]
    interesting = np.flatnonzero(((both & ~same) | (closed[1:] != closed[:-1])) & ~gaps).tolist()
    k = 0
    pending = iter(interesting)
    while True:
        k_next = next(pending, None)
        if k_next is None:
            break
        if k_next < k:
            continue
        k = k_next
        if advance is not None:
            advance(k)
        if closed[k] and closed[k + 1] and counts(k) != counts(k + 1):
            # An isolated singular sample: the rank changes at k + 1 and back at k + 2.
            if k + 2 < n and closed[k + 2] and counts(k + 2) == counts(k):
                record(k + 1, 0.0, q[k + 1], counts(k), counts(k + 2), False, q[k]) if k + 1 < n - 1 else None
                k += 2
                continue
            lo, hi, q_lo = 0.0, 1.0, q[k]
            tol_s = validate.location_tol(runner.location_tol, sample_span(values, full, k), values)
            target = counts(k)
            while hi - lo > tol_s:
                mid = 0.5 * (lo + hi)
                try:
                    q_mid = point(k, mid, q_lo)
                except ClosureError:
                    hi = mid
                    continue
                if pipeline.evaluate(q_mid[None]).counts(0) == target:
                    lo, q_lo = mid, q_mid
                else:
                    hi = mid
            q_star = point(k, hi, q_lo) if hi < 1.0 else q[k + 1]
            record(k, hi, q_star, counts(k), counts(k + 1), False, q[k])
        elif closed[k] != closed[k + 1] and runner.do_close:
            # Closure is lost between the samples: bisect from the closed side to the edge (taken as
            # given, an open sample is no pose of the mechanism: there is no edge of its range to find).
            inside = k if closed[k] else k + 1
            good, bad, q_good = float(inside - k), float(k + 1 - inside), q[inside]
            tol_s = validate.location_tol(runner.location_tol, sample_span(values, full, k), values)
            while abs(bad - good) > tol_s:
                mid = 0.5 * (good + bad)
                try:
                    q_good, good = point(k, mid, q_good), mid
                except ClosureError:
                    bad = mid
            record(k, good, q_good, counts(inside), counts(inside), True, q[inside])
        k += 1

    # Isolated singular poses between samples: a margin dips towards zero and comes back.
    for series, name in ((margin, "margin"), (locked_margin, "locked_margin")):
        if n < 3:
            break
        inner, left, right = series[1:-1], series[:-2], series[2:]
        # A margin that goes to zero between samples is V-shaped: the lowest sample is at
        # most half the higher neighbour. Smooth minima and the kinks of a minimum over
        # blocks are not, and are not searched.
        with np.errstate(invalid="ignore"):
            dips = (closed[:-2] & closed[1:-1] & closed[2:] & same[:-1] & same[1:] & ~gaps[:-1] & ~gaps[1:]
                    & (inner <= left)
                    & (inner <= right) & (inner <= 0.5 * np.maximum(left, right)))
        for k in (int(i) + 1 for i in np.flatnonzero(dips)):
            q_from = q[k]
            best: dict[float, np.ndarray] = {}

            def dip(t: float, k: int = k, name: str = name, best: dict[float, np.ndarray] = best) -> float:
                nonlocal q_from
                base, s = (k - 1, t) if t < 1.0 else (k, t - 1.0)
                try:
                    q_t = point(base, s, q_from)
                except ClosureError:
                    return math.inf
                q_from = best[t] = q_t
                return float(getattr(pipeline.evaluate(q_t[None]), name)[0])

            span = max(sample_span(values, full, k - 1), sample_span(values, full, k))
            t_star, value = _golden(dip, 0.0, 2.0, validate.location_tol(runner.location_tol, span, values))
            if not value < _DIP * min(series[k - 1], series[k + 1]):
                continue
            base, s = (k - 1, t_star) if t_star < 1.0 else (k, t_star - 1.0)
            record(base, s, best[t_star], counts(k), counts(k), False, q[k], value)
    out.sort(key=lambda tr: tr.parameter)
    if advance is not None:
        advance(n - 1)
    return out
