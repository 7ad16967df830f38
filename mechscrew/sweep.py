"""Configuration sweeps and trajectories: the state of constraint along a motion.

:func:`sweep` analyses many configurations at once (one batched SVD per block of
``M_N``), closes each from the previous one when asked (continuation, the driven joints
held), and locates the **transitions**: where a rank changes between two samples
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

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from urdf_ext import ClosedLoopModel

from . import kinematics, validate
from ._batch import Batcher, BatchResult
from .actuation import actuated_freedoms, declared_actuated
from .closure import CLOSURE_TOL, close
from .exceptions import ClosureError, ConfigurationError, TrajectoryError
from .rank import DEFAULT_GAP_TOL, DEFAULT_RANK_TOL

__all__ = ["SCHEMA", "Sweep", "Transition", "read_trajectory", "sweep"]

SCHEMA = "mechscrew.sweep/1"
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
_DIP = 1e-2  # a margin that falls below this fraction of its neighbours' is a singular pose
_LOCAL_TOL = 1e-4  # rank threshold at a located singular pose, at most [-]
_REFINE_TOL = 1e-12  # closure tolerance of the refinement points [-]
_SAME = 1e-3  # two transitions closer than this fraction of a sample apart are one
_KEYS = ("net_freedom", "redundant_constraints", "idle", "locked_remaining")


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


@dataclass(frozen=True)
class Sweep:
    """Result of :func:`sweep`: arrays with one entry per sample, and the transitions.

    Counts of samples that could not be closed are −1, their margins NaN.
    """

    model: str
    source: str
    driven: tuple[str, ...]
    actuated: tuple[str, ...]
    values: np.ndarray
    q: np.ndarray
    closed: np.ndarray
    net_freedom: np.ndarray
    redundant_constraints: np.ndarray
    idle: np.ndarray
    locked_remaining: np.ndarray
    margin: np.ndarray
    locked_margin: np.ndarray
    residual: np.ndarray
    singular: np.ndarray
    transitions: tuple[Transition, ...]

    def __len__(self) -> int:
        return int(self.q.shape[0])


def _readonly(array: np.ndarray) -> np.ndarray:
    array = np.array(array)
    array.setflags(write=False)
    return array


def read_trajectory(path: str | Path, model: ClosedLoopModel) -> dict[str, np.ndarray] | np.ndarray:
    """Read a trajectory: CSV with a header of joint names (driven values), or .npy (N, nq).

    Raises:
        TrajectoryError: Unreadable file, unknown joint, wrong column count, a
            non-numeric or non-finite cell, fewer than two samples; names file and line.
    """
    file = Path(path)
    name = str(path)
    if file.suffix == ".npy":
        return validate.npy_trajectory(file, model.tree.nq, name)
    rows = validate.csv_rows(file, name)
    if len(rows) < 3:
        raise TrajectoryError(name, None, "has fewer than two samples", "give a header and at least two rows")
    header = [c.strip() for c in rows[0]]
    for joint in header:
        if not model.tree.existJointName(joint) or joint == "universe":
            raise TrajectoryError(name, 1, f"column {joint!r} is not a joint of the model",
                                  "name one-freedom joints of the file in the header")
        if model.tree.joints[model.tree.getJointId(joint)].nv != 1:
            raise TrajectoryError(name, 1, f"column {joint!r} is not a one-freedom joint",
                                  "drive revolute or prismatic joints")
    if len(set(header)) != len(header):
        raise TrajectoryError(name, 1, "a joint appears twice in the header", "give each joint one column")
    values = np.empty((len(rows) - 1, len(header)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise TrajectoryError(name, i, f"has {len(row)} cells for {len(header)} columns",
                                  "give one value per header column")
        for j, cell in enumerate(row):
            try:
                value = float(cell)
            except ValueError as err:
                raise TrajectoryError(name, i, f"cell {cell.strip()[:40]!r} in column {header[j]!r} is not a number",
                                      "write values in rad or m") from err
            if not math.isfinite(value) or abs(value) > validate.MAX_VALUE:
                raise TrajectoryError(name, i, f"cell {cell.strip()[:40]!r} is not a finite joint value within "
                                      f"±{validate.MAX_VALUE:g}", "write finite values [rad or m]")
            values[i - 2, j] = value
    return {joint: values[:, j] for j, joint in enumerate(header)}


def _counts(result: BatchResult, k: int) -> dict[str, int]:
    return {key: int(getattr(result, key)[k]) for key in _KEYS}


class _Runner:
    """State shared by the sweep and the refinement of its transitions."""

    def __init__(self, model: ClosedLoopModel, driven: tuple[str, ...], actuated: Sequence[str], batcher: Batcher,
                 tol: float, do_close: bool) -> None:
        self.model, self.driven, self.batcher, self.tol, self.do_close = model, driven, batcher, tol, do_close
        self.actuated = tuple(actuated)

    def configure(self, q_from: np.ndarray, values: np.ndarray | None, q_target: np.ndarray | None,
                  tol: float = CLOSURE_TOL) -> np.ndarray:
        """A configuration with the driven values (or near ``q_target``), closed if asked.

        Raises:
            ClosureError: The loops cannot be closed there.
        """
        if values is not None:
            fixed = dict(zip(self.driven, (float(v) for v in values), strict=True))
            guess = kinematics.set_joint_values(self.model, q_from, fixed)
            if not self.do_close:
                return guess
            return np.array(close(self.model, guess, fixed, tol=tol, restarts=0, max_iterations=100).q)
        assert q_target is not None
        if not self.do_close:
            return q_target
        return np.array(close(self.model, q_target, tol=tol, restarts=0, max_iterations=100).q)


def sweep(
    model: ClosedLoopModel,
    qs: np.ndarray | str | Path | Mapping[str, Sequence[float]] | Mapping[str, np.ndarray],
    *,
    close: bool = True,
    order: int = 6,
    actuated: Sequence[str] | None = None,
    tol: float = 1e-7,
    rank_tol: float = DEFAULT_RANK_TOL,
    gap_tol: float = DEFAULT_GAP_TOL,
    progress: Callable[[int], None] | None = None,
) -> Sweep:
    """Analyse a mechanism along a motion and locate its transitions.

    Args:
        model: The mechanism.
        qs: An (N, nq) array of configurations, a trajectory file (CSV with a header
            of joint names, or .npy), or a mapping joint → N values [rad or m] of
            driven joints moved together.
        close: Close every sample from the previous one (continuation), holding the
            driven joints; without it the samples are analysed as given.
        order: λ, 6 or 3.
        actuated: Joints locked for the actuation test (default: the driven joints,
            or the joints the file declares actuated for full configurations).
        tol: Location tolerance of transitions in the driven coordinate [rad or m]
            (in the fractional sample index for full configurations).
        rank_tol: Relative singular-value threshold.
        gap_tol: Ambiguity threshold on the rank margin.
        progress: Called with the number of samples done, when given.

    Raises:
        TrajectoryError: A trajectory file or mapping is malformed.
        ConfigurationError: A joint name is unknown.
        PlanarityError: ``order == 3`` for a mechanism that is not planar.
    """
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
                                  "give every --drive the same count, at least 2")
        for joint in driven:
            if not model.tree.existJointName(joint) or model.tree.joints[model.tree.getJointId(joint)].nv != 1:
                raise ConfigurationError(model.source, joint, "is not a one-freedom joint of the tree",
                                         "drive a revolute or prismatic <joint> of the file", option="--drive")
        values = validate.samples(np.stack(columns, axis=1), "drive", "driven values")
    else:
        full = validate.samples(np.atleast_2d(np.asarray(qs, dtype=float)), "configurations")
        if full.shape[1] != model.tree.nq or full.shape[0] < 2:
            raise TrajectoryError("configurations", None, f"have shape {full.shape}",
                                  f"give an (N, {model.tree.nq}) array with N ≥ 2")
        values = np.arange(full.shape[0], dtype=float)[:, None]
    if actuated is None:
        actuated = list(driven) if driven else list(declared_actuated(model))
    batcher_probe = kinematics.screws(model, model.q_ref)
    locked = actuated_freedoms(model, actuated, batcher_probe.freedom_names) if actuated else []
    batcher = Batcher(model, order, locked, rank_tol, gap_tol)
    runner = _Runner(model, driven, actuated, batcher, tol, close)

    n = values.shape[0]
    q = np.empty((n, model.tree.nq))
    closed = np.zeros(n, dtype=bool)
    previous = np.array(model.q_ref)
    if full is not None and not close:  # configurations analysed as given: nothing to do per sample
        q[:], closed[:] = full, True
        if progress is not None:
            progress(n)
    for k in range(n if (full is None or close) else 0):
        target = None if full is None else full[k]
        start = previous
        if close and driven and k >= 2 and closed[k - 1] and closed[k - 2]:
            # Secant predictor: continue the last step, so Gauss–Newton starts on the curve.
            start = kinematics.integrate(model, q[k - 1], kinematics.difference(model, q[k - 2], q[k - 1]))
        try:
            try:
                q[k] = runner.configure(start, values[k] if driven else None, target)
            except ClosureError:
                if start is previous:
                    raise
                q[k] = runner.configure(previous, values[k] if driven else None, target)
            closed[k] = True
            previous = q[k]
        except ClosureError:
            q[k] = kinematics.set_joint_values(model, previous, dict(zip(driven, values[k], strict=True))) \
                if target is None else target
        if progress is not None:
            progress(k + 1)
    result = batcher.evaluate(q[closed]) if closed.any() else None
    arrays = {key: np.full(n, -1, dtype=int) for key in _KEYS}
    margin, locked_margin, residual = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    if result is not None:
        for key in _KEYS:
            arrays[key][closed] = getattr(result, key)
        margin[closed], locked_margin[closed], residual[closed] = result.margin, result.locked_margin, result.residual
    generic = {key: int(arrays[key][closed].min()) if closed.any() else -1 for key in _KEYS}
    singular = closed & ((arrays["net_freedom"] > generic["net_freedom"])
                         | (arrays["locked_remaining"] > generic["locked_remaining"]))
    if result is not None:
        ambiguous = np.zeros(n, dtype=bool)
        ambiguous[closed] = result.motion.ambiguous
        singular |= ambiguous
    transitions = _transitions(runner, values, q, closed, arrays, margin, locked_margin, full)
    return Sweep(
        model=model.name, source=model.source, driven=driven, actuated=tuple(actuated), values=_readonly(values),
        q=_readonly(q), closed=_readonly(closed), net_freedom=_readonly(arrays["net_freedom"]),
        redundant_constraints=_readonly(arrays["redundant_constraints"]), idle=_readonly(arrays["idle"]),
        locked_remaining=_readonly(arrays["locked_remaining"]), margin=_readonly(margin),
        locked_margin=_readonly(locked_margin), residual=_readonly(residual), singular=_readonly(singular),
        transitions=tuple(transitions),
    )


# -- transitions ----------------------------------------------------------------------------

def _interpolate(values: np.ndarray, full: np.ndarray | None, model: ClosedLoopModel, k: int, s: float
                 ) -> tuple[np.ndarray | None, np.ndarray | None]:
    """Driven values (or a full configuration) at fractional position k + s."""
    if full is None:
        return values[k] + s * (values[k + 1] - values[k]), None
    return None, kinematics.interpolate(model, full[k], full[k + 1], s)


def _at(runner: _Runner, values: np.ndarray, full: np.ndarray | None, k: int, s: float, q: np.ndarray
        ) -> dict[str, float]:
    if full is None:
        v = values[k] + s * (values[k + 1] - values[k])
        return {j: float(x) for j, x in zip(runner.driven, v, strict=True)}
    return kinematics.joint_values(runner.model, q)


def _span(values: np.ndarray, full: np.ndarray | None, k: int) -> float:
    if full is None:
        return float(np.max(np.abs(values[k + 1] - values[k])))
    return 1.0


def _key(result: BatchResult) -> tuple[int, ...]:
    return tuple(int(getattr(result, key)[0]) for key in _KEYS)


def _classify(reference: Mapping[str, int], other: Mapping[str, int]) -> str:
    if reference["net_freedom"] != other["net_freedom"] or \
            reference["redundant_constraints"] != other["redundant_constraints"]:
        return "constraint singularity"
    if reference["locked_remaining"] != other["locked_remaining"]:
        return "actuation singularity"
    return "idle change"


def _finite(runner: _Runner, q_star: np.ndarray, q_generic: np.ndarray, kind: str, rank_tol: float) -> bool | None:
    """Step along the extra freedom at a singular pose, re-close, and see whether it stays."""
    batcher, model = runner.batcher, runner.model
    locked = kind == "actuation singularity"
    here = batcher.null_space(q_star, rank_tol, locked)
    there = batcher.null_space(q_generic, batcher.rank_tol, locked)
    extra = here - there @ (there.T @ here)
    u, sigma, _ = np.linalg.svd(extra, full_matrices=False)
    count = int(np.sum(sigma > 0.5))
    if count == 0:
        return None
    reference = batcher.evaluate(q_star, rank_tol)
    base = _key(reference)
    n_tree = batcher.tree_columns.size
    values = kinematics.joint_values(model, q_star)
    held = {j: values[j] for j in runner.actuated if j in values} if locked else {}
    step = 0.02  # [rad], lengths scaled by the characteristic length
    for k in range(count):
        dv = np.zeros(model.tree.nv)
        dv[batcher.tree_columns] = u[:n_tree, k]
        norm = float(np.linalg.norm(dv))
        if norm < 1e-9:
            continue
        unit = dv / norm
        try:
            q_new = np.array(close(model, kinematics.integrate(model, q_star, step * unit), held, restarts=0).q)
        except ClosureError:
            continue
        along = float(unit @ kinematics.difference(model, q_star, q_new))
        if along > 0.5 * step and _key(batcher.evaluate(q_new)) == base:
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


def _transitions(
    runner: _Runner, values: np.ndarray, q: np.ndarray, closed: np.ndarray, arrays: Mapping[str, np.ndarray],
    margin: np.ndarray, locked_margin: np.ndarray, full: np.ndarray | None,
) -> list[Transition]:
    n = values.shape[0]
    batcher = runner.batcher
    out: list[Transition] = []

    def counts(k: int) -> dict[str, int]:
        return {key: int(arrays[key][k]) for key in _KEYS}

    def point(k: int, s: float, q_from: np.ndarray) -> np.ndarray:
        v, target = _interpolate(values, full, runner.model, k, s)
        return runner.configure(q_from, v, target, _REFINE_TOL)

    def record(k: int, s: float, q_star: np.ndarray, before: dict[str, int], after: dict[str, int], limit: bool,
               q_generic: np.ndarray, dip: float | None = None) -> None:
        if any(abs(tr.parameter - (k + s)) < _SAME for tr in out):
            return
        evaluated = batcher.evaluate(q_star)
        m = min(float(evaluated.margin[0]), float(evaluated.locked_margin[0]))
        # A located singular pose is within the location tolerance of the exact one: its
        # vanishing singular value is small, not zero. Decide its rank just above it.
        small = dip if dip is not None else (m if limit else 0.0)
        local_tol = max(batcher.rank_tol, min(_LOCAL_TOL, 100.0 * small))
        at_pose = _counts(batcher.evaluate(q_star, local_tol), 0)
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

    keys = np.stack([arrays[key] for key in _KEYS], axis=1)
    same = np.all(keys[1:] == keys[:-1], axis=1)  # (n - 1,) sample k and k + 1 agree
    both = closed[1:] & closed[:-1]
    interesting = np.flatnonzero((both & ~same) | (closed[1:] != closed[:-1])).tolist()
    k = 0
    pending = iter(interesting)
    while True:
        k_next = next(pending, None)
        if k_next is None:
            break
        if k_next < k:
            continue
        k = k_next
        if closed[k] and closed[k + 1] and counts(k) != counts(k + 1):
            # An isolated singular sample: the rank changes at k + 1 and back at k + 2.
            if k + 2 < n and closed[k + 2] and counts(k + 2) == counts(k):
                record(k + 1, 0.0, q[k + 1], counts(k), counts(k + 2), False, q[k]) if k + 1 < n - 1 else None
                k += 2
                continue
            lo, hi, q_lo = 0.0, 1.0, q[k]
            tol_s = validate.location_tol(runner.tol, _span(values, full, k), values)
            target = counts(k)
            while hi - lo > tol_s:
                mid = 0.5 * (lo + hi)
                try:
                    q_mid = point(k, mid, q_lo)
                except ClosureError:
                    hi = mid
                    continue
                if _counts(batcher.evaluate(q_mid), 0) == target:
                    lo, q_lo = mid, q_mid
                else:
                    hi = mid
            q_star = point(k, hi, q_lo) if hi < 1.0 else q[k + 1]
            record(k, hi, q_star, counts(k), counts(k + 1), False, q[k])
        elif closed[k] != closed[k + 1]:
            # Closure is lost between the samples: bisect from the closed side to the edge.
            inside = k if closed[k] else k + 1
            good, bad, q_good = float(inside - k), float(k + 1 - inside), q[inside]
            tol_s = validate.location_tol(runner.tol, _span(values, full, k), values)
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
            dips = (closed[:-2] & closed[1:-1] & closed[2:] & same[:-1] & same[1:] & (inner <= left)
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
                return float(getattr(batcher.evaluate(q_t), name)[0])

            span = max(_span(values, full, k - 1), _span(values, full, k))
            t_star, value = _golden(dip, 0.0, 2.0, validate.location_tol(runner.tol, span, values))
            if not value < _DIP * min(series[k - 1], series[k + 1]):
                continue
            base, s = (k - 1, t_star) if t_star < 1.0 else (k, t_star - 1.0)
            record(base, s, best[t_star], counts(k), counts(k), False, q[k], value)
    out.sort(key=lambda tr: tr.parameter)
    return out
