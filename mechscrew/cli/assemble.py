"""``mechscrew assemble MODEL --tolerance ANGLE[,LENGTH]``: will it assemble with these tolerances?

Exit codes as every command: 0 assessed, 2 bad input (one line, nothing written).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mechscrew.analysis.assemble.limits import MAX_SAMPLES
from mechscrew.cli import console, options
from mechscrew.exceptions import MechscrewError

if TYPE_CHECKING:
    from mechscrew.analysis.assemble import AssemblyTolerance

__all__ = ["AssembleInputError", "add", "add_parser", "main", "page_tolerance", "run"]


class AssembleInputError(MechscrewError):
    """A bad option value of ``assemble``: one line, exit code 2."""


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``assemble`` command to a ``add_subparsers()`` object; returns its parser."""
    parser: argparse.ArgumentParser = subparsers.add_parser(
        "assemble", help="misfit of builds under manufacturing tolerances: will it assemble without force?")
    parser.add_argument("model", help="file (.urdf, .xacro, .sdf, MJCF .xml), bundled model or robot name")
    parser.add_argument("--tolerance", metavar="ANGLE[,LENGTH]",
                        help="standard deviation of every joint feature's error [rad, m] (as in check: LENGTH "
                        "defaults to ANGLE × the mechanism's size); per-joint values in the sidecar's [tolerance]")
    parser.add_argument("--samples", type=int, default=1000, metavar="N",
                        help=f"builds to draw (default 1000, at most {MAX_SAMPLES:,})")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the draws (default 0)")
    parser.add_argument("--clearance", metavar="LENGTH[,ANGLE]",
                        help="joint clearance [m, rad]: report the builds that assemble by hand (ANGLE defaults "
                        "to LENGTH / the mechanism's size)")
    parser.add_argument("--with", dest="compare", metavar="FILE",
                        help="the same builds on another model with the same joints (the file suggest --write made)")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="report for a person (text) or the mechscrew.assemble/1 JSON contract (default: text)")
    parser.add_argument("--plot", metavar="OUT.png|OUT.svg", help="the misfit histogram with the first-order curve")
    parser.add_argument("--workers", type=int, default=0, metavar="N",
                        help="Dask worker processes on this machine (default 0: this process; the same numbers)")
    options.add_model_options(parser)  # --contacts: also the per-joint tolerances ([tolerance])
    return parser


add = add_parser


def _numbers(text: str, option: str, form: str) -> list[float]:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError as err:
        raise AssembleInputError(f"{option} {text}: expected {form}, numbers") from err
    if len(values) not in (1, 2) or not all(math.isfinite(v) and v >= 0.0 for v in values):
        raise AssembleInputError(f"{option} {text}: expected {form}, finite numbers ≥ 0")
    return values


def page_tolerance(text: str | None, option: str = "--assemble") -> AssemblyTolerance | None:
    """The tolerance of an ``ANGLE[,LENGTH]`` option [rad, m] (``None`` when not given): ``--tolerance``
    here, ``--assemble`` of ``view`` and ``check --html`` (the page's assembly panel)."""
    from mechscrew.analysis.assemble import AssemblyTolerance

    if text is None:
        return None
    values = _numbers(text, option, "ANGLE[,LENGTH] [rad, m]")
    return AssemblyTolerance(values[0], values[1] if len(values) == 2 else None)


def _tolerance(args: argparse.Namespace) -> AssemblyTolerance:
    from mechscrew.analysis.assemble import read_tolerances

    base = page_tolerance(args.tolerance, "--tolerance")
    if args.contacts is not None and Path(args.contacts).exists():
        base = read_tolerances(args.contacts, base)
    if base is None:
        raise AssembleInputError("assemble: give --tolerance ANGLE[,LENGTH] [rad, m] (or angle and length in the "
                                 "sidecar's [tolerance] table)")
    return base


def run(args: argparse.Namespace) -> int:
    """Run ``assemble`` with parsed options; returns the exit code."""
    from mechscrew.analysis.assemble import assemble
    from mechscrew.exceptions import OutputError
    from mechscrew.io import output as _output
    from mechscrew.io.progress import progress_bar
    from mechscrew.report import assemble as report

    tolerance = _tolerance(args)
    if not 1 <= args.samples <= MAX_SAMPLES:
        raise AssembleInputError(f"--samples {args.samples}: give 1 to {MAX_SAMPLES:,} builds")
    if not 0 <= args.workers <= 256:
        raise AssembleInputError(f"--workers {args.workers}: give 0 (this process) to 256 worker processes")
    clearance = None
    if args.clearance is not None:
        values = _numbers(args.clearance, "--clearance", "LENGTH[,ANGLE] [m, rad]")
        clearance = (values[0], values[1] if len(values) == 2 else None)
    if args.plot:
        if Path(args.plot).suffix.lower() not in (".png", ".svg"):
            raise AssembleInputError(f"--plot {args.plot}: pictures are written as .png or .svg")
        _output.writable(args.plot, "--plot")  # before the builds are drawn
    given = options.model_options(args)
    options.refuse(given, "assemble", q=True, order=True)
    model = options.load(args.model, given)
    other = options.load(args.compare, given) if args.compare else None
    try:
        with progress_bar(args.samples, console.shows_progress(args), "assembling", "build") as advance:
            result = assemble(model, tolerance, args.samples, args.seed, clearance=clearance, compare=other,
                              workers=args.workers, on_step=lambda done, total: advance(done))
    except ValueError as err:
        raise AssembleInputError(f"assemble: {err}") from err
    if args.plot:
        try:
            report.plot(result, args.plot)  # atomically, never through a link
        except OutputError as err:
            raise AssembleInputError(f"--plot {err}") from err
    text = report.to_json(result, args.compare) if args.format == "json" else report.to_text(result, args.compare)
    console.emit(text)
    return 0


main = run
