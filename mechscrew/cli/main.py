"""Command line: ``mechscrew check MODEL...``, ``sweep``, ``robots``, ``models``.

Exit codes: 0 analysed (and expectations met), 1 expectations not met, 2 bad input, 141
standard output closed early (``| head``), quietly. ``check`` holds each model to its file's
``<mechscrew:expect>`` and to ``--expect``, with one stderr line per unmet field; over several
models it prints a verdict line each and a summary table, and exits with the worst outcome
(2 > 1 > 0). Everything printed names files as the user gave them (``robot:NAME``,
``model:NAME``), never by this machine's absolute paths; each distinct warning is printed once.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import signal
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import NoReturn, TextIO

import numpy as np

import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.check import Analysis, analyse
from mechscrew.analysis.map.workspace import CHUNK, MAX_SCATTERED
from mechscrew.analysis.sweep import read_trajectory, sweep
from mechscrew.analysis.tolerance import DesignTolerance
from mechscrew.ci import expectations
from mechscrew.exceptions import ClosureError, MechscrewError, OutputError
from mechscrew.io import names as _paths
from mechscrew.io import output as _output
from mechscrew.io import validate
from mechscrew.io.numeric_warnings import numerical_warnings
from mechscrew.io.registry import DEFAULT_MODEL, bundled_models, expand, installed_robots, load
from mechscrew.io.text import escape_controls
from mechscrew.report import check as report
from mechscrew.report import summary as check_summary
from mechscrew.report import sweep as sweep_report
from mechscrew.utils import DEFAULT, Tolerances
from urdf_ext import ClosedLoopModel

__all__ = ["check_result", "main"]

class _BadInputError(MechscrewError):
    """A bad option value: one line, exit code 2."""


_EXIT_CODES = """exit codes:
  0    analysed (and every expectation met)
  1    an expectation (the file's <mechscrew:expect>, --expect) not met
  2    bad input: one line on stderr naming the file, element and fix
  141  standard output closed before the end (| head): stopped quietly"""

#: Warnings of this run, each distinct one once, in order; printed with the result (:func:`_emit`),
#: never beside the one line of an error.
_WARNED: dict[str, bool] = {}


def _warning(text: str) -> None:
    _WARNED.setdefault(f"mechscrew: warning: {escape_controls(text)}", False)


def _warn(model: ClosedLoopModel) -> None:
    for warning in model.warnings:
        _warning(str(warning))


def _emit_warnings() -> None:
    """Print the warnings not yet printed (stderr)."""
    for line, shown in _WARNED.items():
        if not shown:
            print(line, file=sys.stderr)
            _WARNED[line] = True


def _emit(text: str, end: str = "\n", file: TextIO | None = None) -> None:
    """Print a result (stdout, or ``file``), after the warnings not yet printed (stderr)."""
    _emit_warnings()
    print(text, end=end, file=file or sys.stdout, flush=file is not None)


class _Scrubbed(io.TextIOBase):
    """A text stream that names files the user's way (see :mod:`mechscrew.io.names`) before writing."""

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream

    def write(self, text: str) -> int:  # type: ignore[override]
        self._stream.write(_paths.scrub(text))
        return len(text)

    def flush(self) -> None:
        self._stream.flush()  # a closed pipe raises here, at the latest

    def isatty(self) -> bool:
        return bool(getattr(self._stream, "isatty", lambda: False)())

    def fileno(self) -> int:
        return int(self._stream.fileno())

    @property
    def encoding(self) -> str:  # type: ignore[override]
        return str(getattr(self._stream, "encoding", "utf-8"))


def _parse_q(items: Sequence[str]) -> dict[str, float]:
    values: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        try:
            value = float(text)
        except ValueError as err:
            raise _BadInputError(f"--q {item}: expected joint=value with a number [rad or m]") from err
        if not sep or not name or not math.isfinite(value) or abs(value) > validate.MAX_VALUE:
            raise _BadInputError(f"--q {item}: expected joint=value with a finite number within "
                                 f"±{validate.MAX_VALUE:g} [rad or m]")
        values[name] = value
    return values


def _parse_tolerance(text: str | None) -> DesignTolerance | None:
    """``ANGLE[,LENGTH]``: a design tolerance [rad, m]."""
    if text is None:
        return None
    parts = text.split(",")
    try:
        values = [float(x) for x in parts]
    except ValueError as err:
        raise _BadInputError(f"--tolerance {text}: expected ANGLE[,LENGTH], numbers [rad, m]") from err
    if len(values) not in (1, 2) or not all(math.isfinite(v) for v in values):
        raise _BadInputError(f"--tolerance {text}: expected ANGLE[,LENGTH], numbers [rad, m]")
    try:
        return DesignTolerance(values[0], values[1] if len(values) == 2 else None)
    except ValueError as err:
        raise _BadInputError(f"--tolerance {text}: {err}") from err


def _thresholds(value: float | None) -> Tolerances:
    """The rank thresholds, with ``--rank-tol`` when given."""
    if value is None:
        return DEFAULT
    try:
        return Tolerances(rank=value)
    except ValueError as err:
        raise _BadInputError(f"--rank-tol {value}: {err}") from err


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (no usage block), exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"mechscrew: error: {validate.one_line(message)}; see {self.prog} --help\n")


def _input_options(parser: argparse.ArgumentParser) -> None:
    """Options of every command that reads a model: xacro trust and package folders."""
    parser.add_argument("--package-path", action="append", default=[], metavar="NAME=DIR",
                        help="package folder for $(find NAME) and for files included by xacro or MJCF "
                        "(repeatable; ROS_PACKAGE_PATH is searched too)")
    parser.add_argument("--trust-xacro", action="store_true",
                        help="run full xacro (Python expressions, environment, any file) for a file you trust; "
                        "by default xacro runs in a limited sandbox")
    parser.add_argument("--model", dest="model_name", metavar="NAME",
                        help="the model to analyse in an SDFormat world of several (default: the one that is "
                        "not static and has joints)")


def _near_options(parser: argparse.ArgumentParser) -> None:
    """--tolerance and --rank-tol."""
    parser.add_argument("--tolerance", metavar="ANGLE[,LENGTH]",
                        help="design tolerance [rad, m]: decisions closer than it are near (default 1e-9 rad; "
                        "LENGTH defaults to ANGLE × the mechanism's size)")
    parser.add_argument("--rank-tol", type=float, metavar="X",
                        help="raw rank threshold: singular values below X × the largest are zero (default 1e-8)")


def _base_options(parser: argparse.ArgumentParser) -> None:
    """``--floating`` / ``--fixed``: the root link's joint to the ground."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--floating", dest="floating", action="store_true", default=None,
                       help="give the root link a free-flyer joint (default for floating robots by name)")
    group.add_argument("--fixed", dest="floating", action="store_false", help="keep the root link fixed")


def _version() -> str:
    from importlib import metadata

    from mechscrew import __version__

    try:
        return metadata.version("mechscrew")
    except metadata.PackageNotFoundError:  # pragma: no cover - run from a source tree
        return __version__


def _analysis_options(parser: argparse.ArgumentParser) -> None:
    """Options of the commands that analyse one pose (check, view)."""
    parser.add_argument("--q", nargs="+", action="extend", default=[], metavar="JOINT=VALUE",
                        help="configuration overrides [rad or m]; loops are closed holding these joints")
    parser.add_argument("--lambda", dest="order", type=int, choices=(6, 3), default=6,
                        help="screw-system order: 6 spatial, 3 planar")
    parser.add_argument("--close", action="store_true",
                        help="solve loop closure when the file's reference pose does not close")
    parser.add_argument("--arg", nargs="+", action="extend", default=[], metavar="NAME:=VALUE",
                        help="xacro arguments")
    parser.add_argument("--contacts", metavar="FILE.toml",
                        help="sidecar file of ground contacts, loops and actuated joints")
    parser.add_argument("--actuated", metavar="J1,J2,...",
                        help="actuated joints to check (default: those the file declares)")
    _near_options(parser)
    _input_options(parser)
    _base_options(parser)


def _policy(args: argparse.Namespace) -> urdf_ext.InputPolicy:
    packages: dict[str, str] = {}
    for item in args.package_path:
        name, sep, folder = item.partition("=")
        if not sep or not name or not folder:
            raise _BadInputError(f"--package-path {escape_controls(item)}: expected NAME=DIR")
        if not Path(folder).is_dir():
            raise _BadInputError(f"--package-path {escape_controls(item)}: {escape_controls(folder)} is not a folder")
        packages[name] = str(Path(folder).resolve())
        _paths.alias(packages[name], folder)
    return urdf_ext.InputPolicy(trust_xacro=args.trust_xacro, package_paths=packages)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="mechscrew",
        description="Overconstraint checker for robots and mechanisms (Davies method on Pinocchio screws).",
        epilog=_EXIT_CODES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"mechscrew {_version()}",
                        help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    check = sub.add_parser("check", help="analyse mobility, idle freedoms and redundant constraints")
    check.add_argument("model", nargs="*", metavar="MODEL",
                       help=f"file (.urdf, .xacro, .sdf, MJCF .xml), glob, bundled model or example-robot-data "
                       f"robot; several give one verdict line each and a summary table (default: {DEFAULT_MODEL})")
    _analysis_options(check)
    check.add_argument("--format", choices=("text", "json", "markdown"), default="text",
                       help="report for a person (text), the mechscrew.report/1 JSON contract (a list of them for "
                       "several models), or Markdown for CI summaries (default: text)")
    check.add_argument("--expect", metavar="FIELD=VALUE,...",
                       help="expected values, checked with the file's <mechscrew:expect> (exit 1 when not met): "
                       "report fields (redundant_constraints, net_freedom, idle, mobility, loops, singular, lambda, "
                       "...), generic.FIELD for generic poses nearby, aliases redundant, C_N, F_N, gruebler")
    check.add_argument("--no-expect", dest="file_expect", action="store_false",
                       help="do not check the file's <mechscrew:expect> (--expect is still checked)")
    check.add_argument("--verbose", action="store_true",
                       help="list every self-stress state (large mechanisms get a per-block summary)")
    check.add_argument("--html", metavar="FILE.html", help="also write the report as a page (see mechscrew view)")
    view = sub.add_parser("view", help="one self-contained HTML page: verdict, coupling graph, 3D view")
    view.add_argument("model", help="file (.urdf, .xacro, .sdf, MJCF .xml), bundled model or example-robot-data robot")
    view.add_argument("-o", "--output", required=True, metavar="FILE.html", help="the page to write")
    view.add_argument("--drive", action="append", default=[], metavar="JOINT=START:STOP:COUNT",
                      help="also sweep: drive a joint over COUNT values [rad or m]; each sample selectable in 3D")
    _analysis_options(view)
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
    sweep.add_argument("--no-close", dest="close", action="store_false",
                       help="analyse the samples as given (no continuation closure); those whose loops or "
                       "couplings are open there are not closed and have no counts")
    sweep.add_argument("--actuated", metavar="J1,J2,...", help="joints locked for the actuation test "
                       "(default: the driven joints)")
    sweep.add_argument("--lambda", dest="order", type=int, choices=(6, 3), default=6,
                       help="screw-system order: 6 spatial, 3 planar")
    sweep.add_argument("--tol", type=float, default=1e-7,
                       help="location tolerance of a transition in the driven coordinate [rad or m] (default: 1e-7)")
    sweep.add_argument("--contacts", metavar="FILE.toml", help="sidecar file of contacts and loops")
    _near_options(sweep)
    _input_options(sweep)
    _base_options(sweep)
    smp = sub.add_parser("sample", help="independent configurations (random poses or a file), no path search")
    smp.add_argument("model", help="file, bundled model or example-robot-data robot")
    given = smp.add_mutually_exclusive_group(required=True)
    given.add_argument("--random", type=int, metavar="N", help="N random configurations near the reference pose")
    given.add_argument("--configurations", metavar="FILE.npy", help="an (N, nq) array of configurations")
    smp.add_argument("--spread", type=float, default=0.05,
                     help="size of the random perturbation [rad; lengths scaled by the model's size]")
    smp.add_argument("--seed", type=int, default=0, help="random seed of --random (default: 0)")
    smp.add_argument("--close", action="store_true", help="close each configuration's loops first")
    smp.add_argument("--lambda", dest="order", type=int, choices=(6, 3), default=6,
                     help="screw-system order: 6 spatial, 3 planar")
    smp.add_argument("--format", choices=("text", "json", "csv"), default="text",
                     help="summary for a person (text), the mechscrew.sample/1 JSON contract, or one CSV row per "
                     "configuration (default: text)")
    smp.add_argument("--contacts", metavar="FILE.toml", help="sidecar file of contacts and loops")
    _input_options(smp)
    smp.set_defaults(floating=None)
    wmap = sub.add_parser("map", help="workspace singularity map: every configuration of a grid classified")
    wmap.add_argument("model", help="file, bundled model or example-robot-data robot")
    wmap.add_argument("--grid", action="append", metavar="NAME=A:B:N[,NAME=A:B:N...]",
                      help="driven joints and their grid axes [rad or m] (with --random: the box sampled)")
    wmap.add_argument("--samples", metavar="FILE.npy", help="an (N, d) array of driven values, one column for each "
                      "joint of --driven (instead of --grid)")
    wmap.add_argument("--driven", metavar="J1,J2,...", help="the joints of the --samples columns")
    wmap.add_argument("--random", type=int, metavar="N", help="N configurations drawn uniformly in the --grid box")
    wmap.add_argument("--seed", type=int, default=0, help="random seed of --random (default: 0)")
    wmap.add_argument("-o", "--output", required=True, metavar="FILE.npz|FILE.parquet",
                      help="the columns, one row a configuration (.parquet needs the parquet extra: pyarrow)")
    wmap.add_argument("--plot", metavar="OUT.png|OUT.svg", help="a heat map of the classes (slices for > 2 axes)")
    wmap.add_argument("--chunk", type=int, default=CHUNK,
                      help=f"configurations per chunk (bounds the memory; default {CHUNK:,})")
    wmap.add_argument("--no-close", dest="close", action="store_false",
                      help="do not close the loops: the reference pose with the driven values, classed 'open as "
                      "given' where its loops or couplings are open")
    wmap.add_argument("--workers", type=int, default=0, metavar="N", help="run the chunks on a dask.distributed "
                      "LocalCluster of N processes (default 0: in this process; needs dask.distributed)")
    wmap.add_argument("--scheduler", metavar="ADDRESS", help="run the chunks on an existing Dask scheduler "
                      "(tcp:// or tls://); it runs code in this process by design: connect only to your own")
    wmap.add_argument("--tls-ca-file", metavar="CA.pem", help="a tls:// scheduler's certificate authority "
                      "(Dask's distributed.security.Security)")
    wmap.add_argument("--tls-cert", metavar="CERT.pem", help="this client's certificate for a tls:// scheduler")
    wmap.add_argument("--tls-key", metavar="KEY.pem", help="its private key (when not in --tls-cert)")
    wmap.add_argument("--connect-timeout", type=float, default=60.0, metavar="SECONDS",
                      help="seconds to wait for the Dask scheduler or cluster (default: 60)")
    wmap.add_argument("--actuated", metavar="J1,J2,...", help="joints locked for the actuation count "
                      "(default: the driven joints)")
    wmap.add_argument("--lambda", dest="order", type=int, choices=(6, 3), default=6,
                      help="screw-system order: 6 spatial, 3 planar")
    wmap.add_argument("--contacts", metavar="FILE.toml", help="sidecar file of contacts and loops")
    _near_options(wmap)
    _input_options(wmap)
    wmap.set_defaults(floating=None)
    sug = sub.add_parser("suggest", help="joint changes that make the mechanism self-aligning")
    sug.add_argument("model", help="file, bundled model or example-robot-data robot")
    sug.add_argument("--max-changes", type=int, default=3, help="most joints changed in one suggestion")
    sug.add_argument("--allow", metavar="KIND,...", help="kinds joints may become (default: all upgrades and "
                     "'removed')")
    sug.add_argument("--accept-idle", action="store_true", help="accept suggestions that add idle freedoms")
    sug.add_argument("--limit", type=int, default=10, help="most alternatives shown")
    sug.add_argument("--write", metavar="DIR", help="write each alternative as a URDF+ file in DIR (made if "
                     "missing; its parent folder must exist)")
    sug.add_argument("--force", action="store_true", help="with --write, overwrite files that exist")
    sug.add_argument("--format", choices=("text", "json"), default="text",
                     help="alternatives for a person (text) or the mechscrew.suggest/1 JSON contract (default: text)")
    sug.add_argument("--close", action="store_true", help="solve closure when the file's pose does not close")
    _input_options(sug)
    sug_base = sug.add_mutually_exclusive_group()
    sug_base.add_argument("--floating", dest="floating", action="store_true", default=None,
                          help="give the root link a free-flyer joint, kept as the world (default for floating "
                          "robots by name)")
    sug_base.add_argument("--fixed", dest="floating", action="store_false",
                          help="keep the root link fixed: the same redundancies, 6 fewer mobilities")
    exp = sub.add_parser("export", help="minimal closure constraints for simulators")
    exp.add_argument("model", help="file, bundled model or example-robot-data robot")
    exp.add_argument("--to", choices=("pinocchio", "mjcf", "urdfplus"), required=True,
                     help="pinocchio: JSON of constraint models with the rows to keep; mjcf: <equality> elements; "
                     "urdfplus: the model rewritten with loops of exactly the kept rows")
    _input_options(exp)
    _base_options(exp)
    listing = {"models": "list the bundled mechanism models", "robots": "list example-robot-data's robots with "
               "their loop counts"}
    for name, text in listing.items():
        lister = sub.add_parser(name, help=text)
        lister.add_argument("--format", choices=("text", "json"), default="text",
                            help="a table for a person (text) or a JSON list (default: text)")
    return parser


def _writable(target: str, option: str) -> None:
    """Refuse, before any work, an output file that cannot be created or is a symbolic link."""
    _output.writable(target, option)


def _xacro_args(args: argparse.Namespace) -> dict[str, str]:
    xacro_args = {}
    for item in args.arg:
        name, sep, value = item.partition(":=")
        if not sep or not name:
            raise _BadInputError(f"--arg {item}: expected name:=value")
        xacro_args[name] = value
    return xacro_args


def _analysed(args: argparse.Namespace, name: str | None = None) -> tuple[ClosedLoopModel, Analysis]:
    """Load the model the options name (or ``name``) and analyse it at the pose they give."""
    q = _parse_q(args.q)
    model = load(name or args.model, contacts=args.contacts, floating=args.floating, policy=_policy(args),
                 model_name=args.model_name, **_xacro_args(args))
    actuated = None
    if args.actuated is not None:
        actuated = [a.strip() for a in args.actuated.split(",") if a.strip()]
        if not actuated:
            raise _BadInputError("--actuated: give joint names separated by commas")
    outside = [f"--q {joint}={value:g} is outside the joint's limits [{lower:g}, {upper:g}] [rad or m] in the file"
               for joint, value, lower, upper in kinematics.outside_limits(model, q)]
    try:
        analysis = analyse(model, q or None, order=args.order, close_reference=args.close, actuated=actuated,
                           tol=_thresholds(args.rank_tol), tolerance=_parse_tolerance(args.tolerance))
    except ClosureError as err:
        if not outside:
            raise
        raise _BadInputError(f"{err} (note: {outside[0]})") from err
    for line in outside:
        _warning(line)
    return model, analysis


def _write_page(args: argparse.Namespace, analysis: Analysis, model: ClosedLoopModel, target: str, option: str,
                drives: dict[str, np.ndarray] | None = None) -> None:
    from mechscrew.io.registry import robots_dir
    from mechscrew.view.html import page  # the page and its viewer bundle only when asked for
    from urdf_ext.visuals import read_visuals

    swept = sweep(model, drives, order=analysis.local.counts.order) if drives else None
    robots = robots_dir()
    visuals = read_visuals(model, _policy(args), extra_roots=[robots.parent] if robots is not None else [],
                           **_xacro_args(args))
    for remark in visuals.remarks:
        _warning(remark)
    # Not scrubbed: the page names files as the analysis does (as given), and its bundled
    # viewer script holds strings a path rewrite would mangle.
    text = page(analysis, model, swept, visuals.items).html
    _output.write_text(target, text, option)  # atomically, never through a link


def _check_one(args: argparse.Namespace, name: str, given: Mapping[str, int | bool], label: str | None = None,
               origin: str = "--expect") -> tuple[ClosedLoopModel, expectations.CheckResult]:
    """Load, analyse and check one model with the options of ``check`` (``label`` names it in
    the result, ``origin`` the source of ``given``)."""
    model, analysis = _analysed(args, name)
    return model, expectations.check(label or name, analysis, model, given, origin, args.file_expect)


def _unmet(result: expectations.CheckResult) -> None:
    for line in result.unmet_lines():
        print(f"mechscrew: expectation not met: {line}", file=sys.stderr, flush=True)


def _models(items: Sequence[str]) -> list[tuple[str, str]]:
    """The models named on the command line, globs expanded: (name, problem) pairs."""
    out: list[tuple[str, str]] = []
    for item in items or [DEFAULT_MODEL]:
        found = expand(item)
        if not found:
            out.append((item, f"{escape_controls(item)}: matches no file; check the pattern (quote it to let "
                              "mechscrew expand it)"))
        out.extend((name, "") for name in found)
    return out


def _check(args: argparse.Namespace) -> int:
    given = expectations.parse(args.expect)
    names = _models(args.model)
    if args.html and len(names) != 1:
        raise _BadInputError(f"--html {args.html}: a page shows one model; give one model, or drop --html")
    if len(names) == 1:
        name, problem = names[0]
        if problem:
            raise _BadInputError(problem)
        if args.html:
            _writable(args.html, "--html")
        model, result = _check_one(args, name, given)
        if args.format == "json":
            text = report.to_json(result.analysis)
        elif args.format == "markdown":
            text = report.to_markdown(result.analysis, verbose=args.verbose)
        else:
            text = report.to_text(result.analysis, verbose=args.verbose)
        _warn(model)
        if args.html:
            _write_page(args, result.analysis, model, args.html, "--html")
        _emit(text)
        _unmet(result)
        return 0 if result.met else 1
    outcomes = []
    for name, problem in names:
        try:
            if problem:
                raise _BadInputError(problem)
            model, result = _check_one(args, name, given)
        except (MechscrewError, urdf_ext.UrdfExtError) as err:
            outcomes.append(check_summary.Outcome(name, error=validate.one_line(str(err))))
        else:
            _warn(model)
            outcomes.append(check_summary.Outcome(name, result))
        if args.format == "text":  # the verdict as each model is done, then its details on stderr
            _emit(check_summary.verdict_line(outcomes[-1]), file=sys.stdout)
        if outcomes[-1].result is None:
            print(f"mechscrew: error: {outcomes[-1].error}", file=sys.stderr, flush=True)
        else:
            _unmet(outcomes[-1].result)
    if args.format == "json":
        _emit(json.dumps([report.to_dict(o.result.analysis) for o in outcomes if o.result is not None], indent=2))
    elif args.format == "markdown":
        _emit(check_summary.to_markdown(outcomes))
    else:
        print()
        print(check_summary.to_text(outcomes))
    return check_summary.exit_code(outcomes)


def check_result(argv: Sequence[str], name: str | None = None,
                 origin: str = "--expect") -> tuple[ClosedLoopModel, expectations.CheckResult]:
    """Run ``mechscrew check`` on one model in-process and return the model and its check.

    Args:
        argv: The arguments after ``check`` (one model and its options), as the pytest
            plugin builds them from a ``[tool.mechscrew]`` entry; nothing is printed.
        name: The model's name in the result (default: as ``argv`` gives it).
        origin: Where the ``--expect`` values came from, named in the unmet lines.

    Raises:
        MechscrewError: A bad option (argparse's message, on one line), or an analysis error.
        urdf_ext.UrdfExtError: The model cannot be read.
    """
    errors = io.StringIO()
    try:
        with contextlib.redirect_stderr(errors):
            args = _parser().parse_args(["check", *argv])
    except SystemExit as err:
        message = errors.getvalue().strip().removeprefix("mechscrew: error: ")
        raise _BadInputError(message or "mechscrew check: bad arguments") from err
    names = _models(args.model)
    if len(names) != 1:
        raise _BadInputError("mechscrew check: give exactly one model")
    if names[0][1]:
        raise _BadInputError(names[0][1])
    return _check_one(args, names[0][0], expectations.parse(args.expect), label=name, origin=origin)


def _view(args: argparse.Namespace) -> int:
    _writable(args.output, "--output")
    drives = _parse_drive(args.drive) if args.drive else None
    model, analysis = _analysed(args)
    _warn(model)
    _write_page(args, analysis, model, args.output, "--output", drives)
    _emit(escape_controls(f"{analysis.model}: {report.verdict(analysis.local.counts)}; page written to {args.output}"))
    return 0


def _parse_drive(items: Sequence[str]) -> dict[str, np.ndarray]:
    drives: dict[str, np.ndarray] = {}
    for item in items:
        name, sep, spec = item.partition("=")
        parts = spec.split(":")
        if not sep or not name or len(parts) != 3:
            raise _BadInputError(f"--drive {item}: expected JOINT=START:STOP:COUNT")
        try:
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError as err:
            raise _BadInputError(f"--drive {item}: START and STOP are numbers [rad or m], COUNT an integer") from err
        if not (math.isfinite(start) and math.isfinite(stop)) or max(abs(start), abs(stop)) > validate.MAX_VALUE:
            raise _BadInputError(f"--drive {item}: START and STOP must be finite, within ±{validate.MAX_VALUE:g}")
        if count < 2:
            raise _BadInputError(f"--drive {item}: COUNT must be at least 2")
        if count > validate.MAX_SAMPLES:
            raise _BadInputError(f"--drive {item}: COUNT must be at most {validate.MAX_SAMPLES}; split the sweep")
        if name in drives:
            raise _BadInputError(f"--drive {item}: {name} is driven twice")
        drives[name] = np.linspace(start, stop, count)
    if len({v.size for v in drives.values()}) > 1:
        raise _BadInputError("--drive: drives move together and need the same COUNT")
    return drives


def _sweep(args: argparse.Namespace) -> int:
    if args.plot and Path(args.plot).suffix.lower() not in (".png", ".svg"):
        raise _BadInputError(f"--plot {args.plot}: write the plot as .png or .svg")
    if args.plot:
        _writable(args.plot, "--plot")
    if not math.isfinite(args.tol) or args.tol <= 0:
        raise _BadInputError(f"--tol {args.tol}: give a positive tolerance [rad or m]")
    drives = _parse_drive(args.drive) if args.drive else None
    tolerance = _parse_tolerance(args.tolerance)
    model = load(args.model, contacts=args.contacts, floating=args.floating, policy=_policy(args),
                 model_name=args.model_name)
    _warn(model)
    qs = drives if drives is not None else read_trajectory(args.trajectory, model)
    actuated = None
    if args.actuated is not None:
        actuated = [a.strip() for a in args.actuated.split(",") if a.strip()]
    total = len(next(iter(qs.values()))) if isinstance(qs, dict) else len(qs)
    from tqdm import tqdm

    with tqdm(total=total, disable=not sys.stderr.isatty() or total < 50, file=sys.stderr, unit="pose",
              leave=False) as bar:
        def advance(done: int) -> None:
            bar.update(done - bar.n)

        result = sweep(model, qs, close=args.close, order=args.order, actuated=actuated, tol=args.tol,
                       thresholds=_thresholds(args.rank_tol), progress=advance, tolerance=tolerance)
    text = {"json": sweep_report.to_json, "csv": sweep_report.to_csv, "text": sweep_report.to_text}[args.format](
        result)
    if args.plot:
        unit = kinematics.coordinate_unit(model, result.driven[0]) if result.driven else None
        try:
            sweep_report.plot(result, args.plot, unit)  # atomically, never through a link
        except OutputError as err:
            raise _BadInputError(f"--plot {err}") from err
    _emit(text, end="" if args.format == "csv" else "\n")
    note = sweep_report.gap_note(result)
    if note:
        print(f"mechscrew: note: {escape_controls(note)}", file=sys.stderr)
    note = sweep_report.open_note(result)
    if note and args.format != "text":  # the text summary says it already
        print(f"mechscrew: note: {escape_controls(note)}", file=sys.stderr)
    return 0


def _sample(args: argparse.Namespace) -> int:
    from mechscrew import kinematics
    from mechscrew.analysis.sample import sample
    from mechscrew.report import sample as sample_report

    if args.random is not None and not 1 <= args.random <= validate.MAX_SAMPLES:
        raise _BadInputError(f"--random {args.random}: give a count from 1 to {validate.MAX_SAMPLES:,}")
    if not (math.isfinite(args.spread) and 0 <= args.spread <= 3.2):
        raise _BadInputError(f"--spread {args.spread}: give a perturbation from 0 to 3.2 rad")
    model = load(args.model, contacts=args.contacts, floating=args.floating, policy=_policy(args),
                 model_name=args.model_name)
    _warn(model)
    if args.random is not None:
        rng = np.random.default_rng(args.seed)
        qs = np.stack([kinematics.perturb(model, model.q_ref, rng, args.spread) for _ in range(args.random)])
    else:
        qs = validate.npy_trajectory(Path(args.configurations), kinematics.sizes(model)[0], args.configurations)
    result = sample(model, qs, close=args.close, order=args.order)
    _emit({"json": sample_report.to_json, "csv": sample_report.to_csv, "text": sample_report.to_text}[args.format](
        result), end="" if args.format == "csv" else "\n")
    note = sample_report.open_note(result)
    if note and args.format != "text":  # the text summary says it already
        print(f"mechscrew: note: {escape_controls(note)}", file=sys.stderr)
    return 0


def _map(args: argparse.Namespace) -> int:
    from mechscrew.analysis.map import cluster as workspace_map_dask
    from mechscrew.analysis.map import connect as dask_connect
    from mechscrew.analysis.map.workspace import parse_grid, workspace_map
    from mechscrew.report import map as workspace_map_report

    if args.samples is not None and (args.grid or args.random is not None):
        raise _BadInputError("--samples: give the driven values either as --samples or as --grid (with --random)")
    if args.samples is not None and not args.driven:
        raise _BadInputError("--samples: name the joint of each column with --driven J1,J2,...")
    if args.samples is None and not args.grid:
        raise _BadInputError("map: give --grid NAME=A:B:N, or --samples FILE.npy with --driven")
    if args.driven and args.samples is None:
        raise _BadInputError("--driven names the columns of --samples: with --grid the joints are named there")
    if args.workers and args.scheduler:
        raise _BadInputError("--workers and --scheduler: give one (a LocalCluster here, or an existing cluster)")
    tls = None
    if args.tls_ca_file is not None:
        tls = dask_connect.TlsFiles(args.tls_ca_file, args.tls_cert, args.tls_key)
    elif args.tls_cert is not None or args.tls_key is not None:
        raise _BadInputError("--tls-cert, --tls-key: give the scheduler's certificate authority with --tls-ca-file")
    if args.scheduler is not None and args.scheduler.startswith("tls://") and tls is None:
        raise _BadInputError(f"--scheduler {args.scheduler}: a tls:// scheduler needs --tls-ca-file CA.pem "
                             "(and --tls-cert, --tls-key when it asks for a client certificate)")
    grid = parse_grid(args.grid) if args.grid else {}
    if args.random is not None and not 1 <= args.random <= MAX_SCATTERED:
        raise _BadInputError(f"--random {args.random}: give a count from 1 to {MAX_SCATTERED:,}")
    if args.chunk < 1:
        raise _BadInputError(f"--chunk {args.chunk}: give at least 1 configuration a chunk")
    if not 0 <= args.workers <= 256:
        raise _BadInputError(f"--workers {args.workers}: give 0 (this process) to 256 worker processes")
    if not (math.isfinite(args.connect_timeout) and 0 < args.connect_timeout <= 3600):
        raise _BadInputError(f"--connect-timeout {args.connect_timeout}: give 0 < SECONDS <= 3600")
    if args.plot and Path(args.plot).suffix.lower() not in (".png", ".svg"):
        raise _BadInputError(f"--plot {args.plot}: pictures are written as .png or .svg")
    if args.plot and (args.random is not None or args.samples is not None):
        raise _BadInputError("--plot: scattered samples (--random, --samples) have no cells; give a --grid to draw")
    if args.plot:
        _writable(args.plot, "--plot")  # before the map is computed
    model = load(args.model, contacts=args.contacts, floating=args.floating, policy=_policy(args),
                 model_name=args.model_name)
    _warn(model)
    samples = None
    if args.samples is not None:
        names = [j.strip() for j in args.driven.split(",") if j.strip()]
        if len(set(names)) != len(names):
            raise _BadInputError(f"--driven {args.driven}: a joint is named twice")
        given = validate.npy_trajectory(Path(args.samples), len(names), "--samples")
        samples = dict(zip(names, given.T, strict=True))
    if args.random is not None:
        rng = np.random.default_rng(args.seed)
        samples = {name: rng.uniform(axis[0], axis[-1], args.random) for name, axis in grid.items()}
    actuated = None if args.actuated is None else [a.strip() for a in args.actuated.split(",") if a.strip()]
    total = len(next(iter(samples.values()))) if samples else int(np.prod([len(a) for a in grid.values()]))

    def progress(done: int) -> None:  # on a terminal only: configurations done, on one line of stderr
        print(f"\rmechscrew map: {done:,} of {total:,} configurations", end="\n" if done >= total else "",
              file=sys.stderr, flush=True)

    shown: Callable[[int], None] | None = progress if sys.stderr.isatty() else None
    if shown is not None and (args.workers or args.scheduler):  # on Dask: distributed's text progress bar
        with contextlib.suppress(ImportError):  # without distributed, workspace_map refuses in one line
            shown = workspace_map_dask.TerminalBar(total)

    result = workspace_map(model, None if samples else grid, samples=samples, close=args.close, order=args.order,
                           actuated=actuated, tolerance=_parse_tolerance(args.tolerance),
                           thresholds=_thresholds(args.rank_tol), chunk=args.chunk, output=args.output,
                           workers=args.workers, scheduler=args.scheduler, timeout=args.connect_timeout,
                           progress=shown, tls=tls)
    if args.plot:
        try:
            workspace_map_report.plot(result, args.plot,  # atomically, never through a link
                                      {name: kinematics.coordinate_unit(model, name) for name in result.driven})
        except OutputError as err:
            raise _BadInputError(f"--plot {err}") from err
    _emit(workspace_map_report.to_text(result))
    return 0


def _suggest(args: argparse.Namespace) -> int:
    from mechscrew.design.reshetov import reshetov
    from mechscrew.design.rewrite import FREEDOMS
    from mechscrew.design.suggest import suggest
    from mechscrew.report import suggest as suggest_report

    if args.max_changes < 1 or args.limit < 1:
        raise _BadInputError("--max-changes and --limit must be at least 1")
    allowed = None
    if args.allow:
        allowed = [a.strip() for a in args.allow.split(",") if a.strip()]
        unknown = [a for a in allowed if a not in FREEDOMS]
        if unknown:
            raise _BadInputError(f"--allow {unknown[0]}: not a joint kind; use " + ", ".join(sorted(FREEDOMS)))
    if args.write and Path(args.write).exists() and not Path(args.write).is_dir():
        raise _BadInputError(f"--write {args.write}: is a file, not a directory; give a directory for the files")
    if args.write and not Path(args.write).exists() and not (Path(args.write).parent or Path(".")).is_dir():
        raise _BadInputError(f"--write {args.write}: its folder {Path(args.write).parent} does not exist; make it "
                             "first, or give a directory in an existing folder")
    model = load(args.model, floating=args.floating, policy=_policy(args), model_name=args.model_name)
    _warn(model)
    try:
        result = suggest(model, max_changes=args.max_changes, allowed=allowed, accept_idle=args.accept_idle,
                         limit=args.limit, write=args.write, force=args.force)
    except OSError as err:
        raise _BadInputError(f"--write {args.write}: cannot be written ({err.strerror or err}: "
                             f"{err.filename or args.write})") from err
    table = reshetov(model)
    text = suggest_report.to_json(result, table) if args.format == "json" else suggest_report.to_text(result, table)
    _emit(text)
    return 0


def _export(args: argparse.Namespace) -> int:
    from mechscrew.design.export import minimal_constraints, to_mjcf, to_pinocchio, to_urdfplus_text

    model = load(args.model, floating=args.floating, policy=_policy(args), model_name=args.model_name)
    _warn(model)
    rows = minimal_constraints(model)
    writer = {"pinocchio": to_pinocchio, "mjcf": to_mjcf, "urdfplus": to_urdfplus_text}[args.to]
    _emit(writer(model, rows))
    return 0


def _robots(fmt: str) -> int:
    robots = installed_robots()
    if not robots:
        print("mechscrew: error: example-robot-data is not installed; pip install example-robot-data",
              file=sys.stderr)
        return 2
    rows: list[dict[str, object]] = []
    if fmt == "text":
        print(f"{'robot':<28} {'base':<9} {'joints':>6} {'F':>4} {'loops':>5} {'couplings':>9}  file")
    for name, (robot, file) in robots.items():
        shown = str(file.relative_to(file.parents[2]))
        try:
            model = urdf_ext.load(file, floating=robot.floating)
        except urdf_ext.UrdfExtError as err:
            rows.append({"robot": name, "file": shown, "error": _paths.scrub(str(err))})
            if fmt == "text":
                print(f"{name:<28} error: {escape_controls(str(err))}")
            continue
        row: dict[str, object] = {
            "robot": name, "base": "floating" if robot.floating else "fixed", "joints": len(model.tree_joints),
            "gross_freedom": kinematics.sizes(model)[1] + sum(lp.local_freedoms.shape[1] for lp in model.loops),
            "loops": len(model.loops), "couplings": len(model.couplings), "file": shown,
        }
        rows.append(row)
        if fmt == "text":
            print(escape_controls(f"{name:<28} {row['base']:<9} {row['joints']:>6} {row['gross_freedom']:>4} "
                                  f"{row['loops']:>5} {row['couplings']:>9}  {shown}"))
    if fmt == "json":
        print(json.dumps(rows, indent=2))
    return 0


def _list_models(fmt: str) -> int:
    from mechscrew.io.registry import models_dir

    folder = models_dir()
    rows = [{"model": name, "file": path.relative_to(folder).as_posix()} for name, path in bundled_models().items()]
    if fmt == "json":
        print(json.dumps(rows, indent=2))
    else:
        for row in rows:
            print(escape_controls(f"{row['model']:<34} {row['file']}"))
    return 0


def _closed_stdout() -> int:
    """Standard output was closed early (``| head``): stop quietly, with nothing left to flush."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.__stdout__.fileno() if sys.__stdout__ is not None else 1)
    except (OSError, ValueError):
        pass
    return 141


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    out, err = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = _Scrubbed(out), _Scrubbed(err)  # type: ignore[assignment]
    _WARNED.clear()
    _paths.forget()
    try:
        with numerical_warnings(_warning):
            code = _main(argv)
        if code != 2:  # warnings after the last result (with an error, its one line says it all)
            _emit_warnings()
        sys.stdout.flush()
    except BrokenPipeError:
        return _closed_stdout()
    finally:
        sys.stdout, sys.stderr = out, err
    return code


def _main(argv: Sequence[str] | None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "models":
            return _list_models(args.format)
        if args.command == "robots":
            return _robots(args.format)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "suggest":
            return _suggest(args)
        if args.command == "sample":
            return _sample(args)
        if args.command == "map":
            return _map(args)
        if args.command == "view":
            return _view(args)
        if args.command == "export":
            return _export(args)
        return _check(args)
    except (_BadInputError, MechscrewError, urdf_ext.UrdfExtError) as err:
        print(f"mechscrew: error: {validate.one_line(str(err))}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())


def _terminated(signum: int, frame: object) -> None:
    raise SystemExit(128 + signum)  # unwinds: temporary folders and worker processes are cleaned up


def main_entry() -> None:
    """Console-script entry point: SIGTERM unwinds as an exit (cleaning up what is half-written),
    Ctrl-C is one line and exit code 130."""
    signal.signal(signal.SIGTERM, _terminated)
    try:
        code = main()
    except KeyboardInterrupt:
        print("mechscrew: interrupted", file=sys.stderr)
        code = 130
    sys.exit(code)
