"""Configuration sweeps and trajectories: the state of constraint along a motion.

:func:`sweep` treats its samples as a **path**: it analyses them through the one
pipeline (:class:`~mechscrew.analysis.pipeline.Pipeline`), closes each from the previous one when
asked (continuation, the driven joints held), and locates the **transitions** between
neighbours (:mod:`mechscrew.analysis.transitions`): where a rank changes between two samples
(bisection), where a rank margin dips to zero between samples (an isolated singular
pose: golden-section search on the smallest kept singular value), and where closure is
lost (the end of the driven joint's range, by bisection). Each is classified:

- ``constraint singularity``: F_N or C_N of the whole mechanism changes (bifurcation);
- ``actuation singularity``: with the actuated (by default the driven) joints locked,
  the rest is no longer rigid;
- ``idle change``: the number of idle freedoms changes;

and, at singular poses, the extra freedom is called **finite** when stepping along it
and re-closing keeps the rank (a continuous motion exists), **instantaneous** otherwise.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis import driver
from mechscrew.analysis.actuation import declared_actuated
from mechscrew.analysis.distances import stack_distances
from mechscrew.analysis.results import COUNTS, ConfiguredColumns
from mechscrew.analysis.tolerance import DEFAULT_TOLERANCE, DesignTolerance
from mechscrew.analysis.transitions import Runner, Transition, locate, sample_span
from mechscrew.closure.as_given import open_poses
from mechscrew.exceptions import ClosureError, ConfigurationError, TrajectoryError
from mechscrew.io import validate
from mechscrew.io.progress import progress_bar
from mechscrew.io.trajectory import read_trajectory
from mechscrew.utils import DEFAULT, LOCATION_TOL, Tolerances, one_thread, readonly, renamed
from urdf_ext import ClosedLoopModel

__all__ = ["PATH_STEP", "SCHEMA", "Stretch", "Sweep", "Transition", "read_trajectory", "sweep"]

SCHEMA = "mechscrew.sweep/1"
#: Largest step between neighbouring samples of a path [rad, lengths scaled by the model's size].
PATH_STEP = 0.5


@dataclass(frozen=True)
class Stretch:
    """A near-singular stretch: consecutive samples where a decision is within the tolerance.

    Attributes:
        first: First sample of the stretch.
        last: Last sample of the stretch.
        start: Fractional sample index where it begins, located by bisection between the
            samples on either side (as transitions are; interpolated in log distance where
            closure fails or beyond the first 64 ends); the first sample when it starts there.
        stop: Fractional sample index where it ends.
        closest: Smallest distance along it [rad, lengths / L].
        at: Sample of the smallest distance.
    """

    first: int
    last: int
    start: float
    stop: float
    closest: float
    at: int


#: Most stretch ends located by bisection; further ones are interpolated in log distance.
_LOCATED = 64


def _stretches(distance: np.ndarray, near: np.ndarray, limit: float,
               edge: Callable[[int, int], float | None] | None = None,
               advance: Callable[[int], None] | None = None) -> tuple[Stretch, ...]:
    """Runs of near samples, each end located between the samples on either side: by ``edge(a, b)``
    (a bisection from the far sample a to the near sample b, giving the fractional index, or
    ``None``), else where the log distance crosses ``limit``. ``advance``: the samples passed."""
    out = []
    n = near.size
    located = 0

    def cross(a: int, b: int) -> float:
        nonlocal located
        if edge is not None and located < _LOCATED:
            located += 1
            found = edge(a, b)
            if found is not None:
                return found
        da, db = distance[a], distance[b]
        if not (np.isfinite(da) and np.isfinite(db) and da > 0 and db > 0 and da != db):
            return float(b)
        t = (np.log(limit) - np.log(da)) / (np.log(db) - np.log(da))
        return float(a + min(max(t, 0.0), 1.0) * (b - a))

    k = 0
    while k < n:
        if not near[k]:
            k += 1
            continue
        first = k
        while k + 1 < n and near[k + 1]:
            k += 1
        last = k
        start = cross(first - 1, first) if first > 0 else float(first)
        stop = cross(last + 1, last) if last + 1 < n else float(last)
        finite = np.where(np.isfinite(distance[first:last + 1]), distance[first:last + 1], np.inf)
        at = first + int(np.argmin(finite))
        out.append(Stretch(first, last, start, stop, float(distance[at]), at))
        k += 1
        if advance is not None:
            advance(k)
    return tuple(out)


def _edge_finder(runner: Runner, values: np.ndarray, full: np.ndarray | None, q: np.ndarray, closed: np.ndarray,
                 gaps: np.ndarray, tolerance: DesignTolerance) -> Callable[[int, int], float | None]:
    """Bisection of where a decision comes within the tolerance, between a far and a near sample."""
    pipeline, model = runner.pipeline, runner.model

    def is_near(q_at: np.ndarray) -> bool:
        js = kinematics.screws(model, q_at[None], centres=True)
        result = pipeline.evaluate(js, spectra=True)
        return bool(stack_distances(pipeline, js, np.asarray(result.motion.blocks), tolerance, result.spectra)[2][0]
                    != 0)

    def edge(a: int, b: int) -> float | None:
        lo_k = min(a, b)
        if not (closed[a] and closed[b]) or gaps[lo_k]:
            return None
        tol_s = validate.location_tol(runner.location_tol, sample_span(values, full, lo_k), values)
        far, close_, q_far = 0.0, 1.0, q[a]  # s from a (far) towards b (near)
        while close_ - far > tol_s:
            mid = 0.5 * (far + close_)
            s = mid if b > a else 1.0 - mid  # position between lo_k and lo_k + 1
            try:
                q_mid = runner.point(values, full, lo_k, s, q_far)
            except ClosureError:
                return None
            if is_near(q_mid):
                close_ = mid
            else:
                far, q_far = mid, q_mid
        return float(a + close_ * (b - a))

    return edge


@dataclass(frozen=True)
class Sweep(ConfiguredColumns):
    """Result of :func:`sweep`: arrays with one entry per sample, and the transitions.

    Counts of samples that are not closed are −1, their margins NaN: those that could not be
    closed, and those analysed as given (``close=False``) whose loops or couplings are open
    (:attr:`open`, :func:`mechscrew.closure.as_given.given_closure`), which keep their residual. ``gaps`` lists
    the samples k whose successor k + 1 is too far away (more than :data:`PATH_STEP` rad,
    lengths scaled by the model's size) for the samples to be a path: no transition is
    searched between them (analyse independent configurations with :func:`mechscrew.analysis.sample`).
    The columns ``q``, ``closed``, ``residual`` and the counts are those of
    :class:`~mechscrew.analysis.results.ConfiguredColumns`.
    """

    model: str
    source: str
    driven: tuple[str, ...]
    actuated: tuple[str, ...]
    values: np.ndarray
    margin: np.ndarray
    locked_margin: np.ndarray
    singular: np.ndarray
    transitions: tuple[Transition, ...]
    gaps: tuple[int, ...] = ()
    distance: np.ndarray | None = None
    near: np.ndarray | None = None
    stretches: tuple[Stretch, ...] = ()
    tolerance: DesignTolerance = DEFAULT_TOLERANCE

    @property
    def is_path(self) -> bool:
        """Whether every pair of neighbouring samples is close enough to search between."""
        return not self.gaps



def _gaps(model: ClosedLoopModel, q: np.ndarray, measured: np.ndarray, driven: tuple[str, ...], values: np.ndarray,
          length: float) -> np.ndarray:
    """(N − 1,) whether sample k + 1 is too far from sample k for the two to be a path.

    Driven sweeps are measured in the driven values, given configurations in the joint
    motion between them where ``measured`` (closed, or taken as given: samples that could not
    be closed are measured by their driven values only, so the end of the closed range is
    still searched).
    """
    out = np.zeros(max(q.shape[0] - 1, 0), dtype=bool)
    if driven:
        scale = np.array([1.0 if kinematics.is_revolute(model, j) else 1.0 / length for j in driven])
        steps = np.max(np.abs(np.diff(values, axis=0)) * scale, axis=1) if out.size else np.zeros(0)
        return steps > PATH_STEP
    for k in range(out.size):
        if measured[k] and measured[k + 1]:
            out[k] = kinematics.scaled_step(model, q[k], q[k + 1], length) > PATH_STEP
    return out


@renamed(tol="location_tol")
def sweep(
    model: ClosedLoopModel,
    qs: np.ndarray | str | Path | Mapping[str, Sequence[float]] | Mapping[str, np.ndarray],
    *,
    close: bool = True,
    order: int = 6,
    actuated: Sequence[str] | None = None,
    location_tol: float = LOCATION_TOL,
    thresholds: Tolerances = DEFAULT,
    progress: bool = False,
    tolerance: DesignTolerance | None = None,
) -> Sweep:
    """Analyse a mechanism along a motion and locate its transitions.

    Args:
        model: The mechanism.
        qs: An (N, nq) array of configurations, a trajectory file (CSV with a header
            of joint names, or .npy), or a mapping joint → N values [rad or m] of
            driven joints moved together.
        close: Close every sample from the previous one (continuation), holding the
            driven joints; without it the samples are analysed as given, and those whose
            loops or couplings are open there are not closed (their residual kept).
        order: λ, 6 or 3.
        actuated: Joints locked for the actuation test (default: the driven joints,
            or the joints the file declares actuated for full configurations).
        location_tol: Location tolerance of transitions in the driven coordinate [rad or m]
            (in the fractional sample index for full configurations).
        thresholds: Rank thresholds.
        progress: Draw a progress bar of each phase (closing, analysing, locating the
            transitions and the stretches) on stderr when it is a terminal
            (:func:`mechscrew.io.progress.progress_bar`).
        tolerance: Design tolerance of the near-singular stretches (default 1e-9 rad).

    Raises:
        TrajectoryError: A trajectory file or mapping is malformed.
        ConfigurationError: A joint name is unknown.
        PlanarityError: ``order == 3`` for a mechanism that is not planar.
    """
    with one_thread():
        return _sweep(model, qs, close, order, actuated, location_tol, thresholds, progress,
                      tolerance or DesignTolerance())


def _path(model: ClosedLoopModel,
          qs: np.ndarray | str | Path | Mapping[str, Sequence[float]] | Mapping[str, np.ndarray]
          ) -> tuple[tuple[str, ...], np.ndarray, np.ndarray | None]:
    """The driven joints, the (N, d) driven values (the sample index for given configurations) and
    the given (N, nq) configurations (``None`` when driven), checked."""
    if isinstance(qs, (str, Path)):
        qs = read_trajectory(qs, model)  # type: ignore[assignment]
    driven: tuple[str, ...] = ()
    values: np.ndarray
    full: np.ndarray | None = None
    if isinstance(qs, Mapping):
        driven = tuple(qs)
        columns = [np.asarray(qs[j], dtype=float).reshape(-1) for j in driven]
        if not columns or len({c.size for c in columns}) != 1 or columns[0].size < 2:
            raise TrajectoryError("drive", None, "driven joints need the same number (≥ 2) of values",
                                  "give every driven joint the same count, at least 2", hint="drive.count")
        for joint in driven:
            if not kinematics.is_joint(model, joint) or kinematics.joint_freedoms(model, joint) != 1:
                raise ConfigurationError(model.source, joint, "is not a one-freedom joint of the tree",
                                         "drive a revolute or prismatic <joint> of the file", option="drive")
        values = validate.samples(np.stack(columns, axis=1), "drive", "driven values")
    else:
        full = validate.samples(np.atleast_2d(np.asarray(qs, dtype=float)), "configurations")
        nq, _ = kinematics.sizes(model)
        if full.shape[1] != nq or full.shape[0] < 2:
            raise TrajectoryError("configurations", None, f"have shape {full.shape}",
                                  f"give an (N, {nq}) array with N ≥ 2")
        values = np.arange(full.shape[0], dtype=float)[:, None]
    return driven, values, full


def _sweep(
    model: ClosedLoopModel,
    qs: np.ndarray | str | Path | Mapping[str, Sequence[float]] | Mapping[str, np.ndarray],
    close: bool,
    order: int,
    actuated: Sequence[str] | None,
    location_tol: float,
    thresholds: Tolerances,
    progress: bool,
    tolerance: DesignTolerance,
) -> Sweep:
    driven, values, full = _path(model, qs)
    if actuated is None:
        actuated = list(driven) if driven else list(declared_actuated(model))
    pipeline = driver.Setup(model, order, thresholds, tuple(actuated)).pipeline()
    runner = Runner(model, driven, actuated, pipeline, location_tol, close)

    n = values.shape[0]
    if full is not None and not close:  # configurations analysed as given: nothing to do per sample
        q, closed = np.array(full), np.ones(n, dtype=bool)
    else:
        with progress_bar(n, progress, "closing") as advance:
            q, closed = runner.closer.path(values, full, advance)
    with progress_bar(n, progress, "analysing") as advance:
        found = driver.evaluate(pipeline, q, closed, tolerance=tolerance, as_given=not close, progress=advance)
    closed = found.closed
    arrays = {key: np.asarray(getattr(found, key)) for key in COUNTS}
    distance, near = np.full(n, np.nan), np.zeros(n, dtype=bool)
    if closed.any():
        rank = found.rank[closed]
        # The distance to the nearest other state: of the nearest kept decision at generic samples, of
        # the farthest dropped one at samples of lower rank (a singular sample is at its singular state).
        distance[closed] = np.where(rank < rank.max(), found.dropped[closed], found.kept[closed])
        # An isolated sample of lower rank sits on the singular state itself: within any tolerance of it.
        lower = np.zeros(rank.size, dtype=bool)
        if rank.size >= 3:
            lower[1:-1] = (rank[1:-1] < rank[:-2]) & (rank[1:-1] < rank[2:])
        near[closed] = (found.change[closed] != 0) | lower
    generic = {key: int(arrays[key][closed].min()) if closed.any() else -1 for key in COUNTS}
    singular = closed & ((arrays["net_freedom"] > generic["net_freedom"])
                         | (arrays["locked_remaining"] > generic["locked_remaining"]) | found.ambiguous)
    margin, locked_margin, residual = found.margin, found.locked_margin, found.residual
    # Given configurations are measured whether or not their loops are open as given: the path is theirs.
    gaps = _gaps(model, q, closed | open_poses(closed, residual), driven, values, pipeline.length)
    with progress_bar(n - 1, progress, "transitions", "step") as advance:
        transitions = locate(runner, values, q, closed, arrays, margin, locked_margin, full, gaps, advance)
    with progress_bar(n, progress, "stretches") as advance:
        stretches = _stretches(distance, near, tolerance.angle,
                               _edge_finder(runner, values, full, q, closed, gaps, tolerance), advance)
    return Sweep(
        model=model.name, source=model.source, driven=driven, actuated=tuple(actuated), values=readonly(values),
        q=readonly(q), closed=closed, **{key: getattr(found, key) for key in COUNTS}, margin=margin,
        locked_margin=locked_margin, residual=residual, singular=readonly(singular, bool),
        transitions=tuple(transitions), gaps=tuple(int(k) for k in np.flatnonzero(gaps)),
        distance=readonly(distance), near=readonly(near, bool), stretches=stretches,
        tolerance=tolerance,
    )
