"""``mechscrew sweep MODEL --drive ...|--trajectory FILE``: the state of constraint along a motion."""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from mechscrew.cli import console, options
from mechscrew.cli.console import BadInputError, emit, note

if TYPE_CHECKING:
    import numpy as np

__all__ = ["add", "main", "parse_drive"]


#: Default location tolerance of a transition [rad or m]: :data:`mechscrew.utils.LOCATION_TOL`, written
#: here so that the parser does not import numpy (tests/test_cli_options.py holds them equal).
LOCATION_TOL = 1e-7

def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``sweep`` subcommand's parser."""
    sweep = sub.add_parser("sweep", help="the state of constraint along a motion, transitions located")
    sweep.add_argument("model", help="file, bundled model or example-robot-data robot")
    source = sweep.add_mutually_exclusive_group(required=True)
    source.add_argument("--drive", action="append", default=[], metavar="JOINT=START:STOP:COUNT",
                        help="drive a joint over COUNT values [rad or m]; several drives move together")
    source.add_argument("--trajectory", metavar="FILE", help="CSV with a header of joint names, or .npy (N, nq)")
    sweep.add_argument("--format", choices=("text", "json", "csv"), default="text",
                       help="transitions for a person (text), the mechscrew.sweep/1 JSON contract, or one CSV row "
                       "per sample (default: text)")
    sweep.add_argument("--plot", metavar="OUT.png|OUT.svg", help="plot F_N, C_N and the rank margin")
    sweep.add_argument("--actuated", metavar="J1,J2,...", help="joints locked for the actuation test "
                       "(default: the driven joints)")
    sweep.add_argument("--tol", type=float, default=LOCATION_TOL,
                       help="location tolerance of a transition in the driven coordinate [rad or m] (default: 1e-7)")
    options.add_model_options(sweep, closes=True)
    options.add_near_options(sweep)


def parse_drive(items: Sequence[str]) -> dict[str, np.ndarray]:
    """``--drive JOINT=START:STOP:COUNT`` values: joint → its COUNT values [rad or m]."""
    import numpy as np

    from mechscrew.io import validate

    drives: dict[str, np.ndarray] = {}
    for item in items:
        name, sep, spec = item.partition("=")
        parts = spec.split(":")
        if not sep or not name or len(parts) != 3:
            raise BadInputError(f"--drive {item}: expected JOINT=START:STOP:COUNT")
        try:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError as err:
            raise BadInputError(f"--drive {item}: START and STOP are numbers [rad or m], COUNT an integer") from err
        if not (math.isfinite(start) and math.isfinite(stop)) or max(abs(start), abs(stop)) > validate.MAX_VALUE:
            raise BadInputError(f"--drive {item}: START and STOP must be finite, within ±{validate.MAX_VALUE:g}")
        if count < 2:
            raise BadInputError(f"--drive {item}: COUNT must be at least 2")
        if count > validate.MAX_SAMPLES:
            raise BadInputError(f"--drive {item}: COUNT must be at most {validate.MAX_SAMPLES}; split the sweep")
        if name in drives:
            raise BadInputError(f"--drive {item}: {name} is driven twice")
        drives[name] = np.linspace(start, stop, count)
    if len({v.size for v in drives.values()}) > 1:
        raise BadInputError("--drive: drives move together and need the same COUNT")
    return drives


def main(args: argparse.Namespace) -> int:
    """``mechscrew sweep``: the exit code."""
    from mechscrew import kinematics
    from mechscrew.analysis.sweep import read_trajectory, sweep
    from mechscrew.cli.hints import message
    from mechscrew.exceptions import OutputError
    from mechscrew.io import output
    from mechscrew.report import sweep as sweep_report

    if args.plot and Path(args.plot).suffix.lower() not in (".png", ".svg"):
        raise BadInputError(f"--plot {args.plot}: write the plot as .png or .svg")
    if args.plot:
        output.writable(args.plot, "--plot")
    if not math.isfinite(args.tol) or args.tol <= 0:
        raise BadInputError(f"--tol {args.tol}: give a positive tolerance [rad or m]")
    drives = parse_drive(args.drive) if args.drive else None
    tolerance = options.tolerance(args.tolerance)
    given = options.model_options(args)
    options.refuse(given, "sweep", q=True)
    model = options.load(args.model, given)
    qs = drives if drives is not None else read_trajectory(args.trajectory, model)
    actuated = options.actuated(args.actuated)
    result = sweep(model, qs, close=bool(given.close), order=given.order,
                   actuated=None if actuated is None else list(actuated), location_tol=args.tol,
                   thresholds=options.thresholds(args.rank_tol), progress=console.shows_progress(args),
                   tolerance=tolerance)
    given_tolerance = args.tolerance is not None
    text = {"json": sweep_report.to_json, "csv": sweep_report.to_csv,
            "text": lambda s: sweep_report.to_text(s, tolerance_given=given_tolerance)}[args.format](result)
    if args.plot:
        unit = kinematics.coordinate_unit(model, result.driven[0]) if result.driven else None
        try:
            sweep_report.plot(result, args.plot, unit)  # atomically, never through a link
        except OutputError as err:
            raise BadInputError(f"--plot {message(err)}") from err
    emit(text, end="" if args.format == "csv" else "\n")
    gap = sweep_report.gap_note(result)
    if gap:
        note(gap)
    opened = sweep_report.open_note(result)
    if opened and args.format != "text":  # the text summary says it already
        note(opened)
    return 0
