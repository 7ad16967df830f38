"""``mechscrew check MODEL...``: each model held to its ``<mechscrew:expect>`` and to ``--expect``.

One model prints its report; several print a verdict line each and a summary table, and
exit with the worst outcome (2 > 1 > 0). The arguments become one
:class:`~mechscrew.ci.request.CheckRequest` per model, as the pytest plugin's entries do.

Files given on the command line are read with the project's configuration, as ruff reads
its own (the pre-commit hook): the first ``mechscrew.toml``, or ``pyproject.toml`` with
``[tool.mechscrew]``, in the current folder or above it gives its ``package_paths``, and the
model options of the first entry that names the file (``lambda``, ``q``, ``contacts``,
``close``, ``floating``, ``args``), as defaults; flags given win, ``--isolated`` ignores it.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from mechscrew.ci.request import CheckRequest, CheckRun, ModelOptions, run
from mechscrew.cli import options
from mechscrew.cli.console import BadInputError, emit, naming, warn, warning
from mechscrew.cli.hints import FIXES, message
from mechscrew.cli.view import add_assemble_option

if TYPE_CHECKING:
    from mechscrew.ci import expectations
    from mechscrew.ci.project_config import ProjectConfig
    from urdf_ext import ClosedLoopModel

__all__ = ["add", "check_result", "main", "models", "project", "request", "run_check"]


#: The model checked when none is given: :data:`mechscrew.io.registry.DEFAULT_MODEL`, written here
#: so that the parser does not import the registry (tests/test_cli_options.py holds them equal).
DEFAULT_MODEL = "slider_crank_rrrp"


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``check`` subcommand's parser."""
    check = sub.add_parser("check", help="analyse mobility, idle freedoms and redundant constraints")
    check.add_argument("model", nargs="*", metavar="MODEL",
                       help=f"file (.urdf, .xacro, .sdf, MJCF .xml), glob, bundled model or example-robot-data "
                       f"robot; several give one verdict line each and a summary table (default: {DEFAULT_MODEL})")
    options.add_model_options(check)
    check.add_argument("--actuated", metavar="J1,J2,...",
                       help="actuated joints to check (default: those the file declares)")
    options.add_near_options(check)
    check.add_argument("--format", choices=("text", "json", "markdown"), default="text",
                       help="report for a person (text), the mechscrew.report/1 JSON contract (a list of them for "
                       "several models), or Markdown for CI summaries (default: text)")
    check.add_argument("--expect", metavar="FIELD=VALUE,...",
                       help="expected values, checked with the file's <mechscrew:expect> (exit 1 when not met): "
                       "report fields (redundant_constraints, net_freedom, idle, mobility, loops, singular, lambda, "
                       "...), generic.FIELD for generic poses nearby, aliases redundant, C_N, F_N, gruebler")
    check.add_argument("--no-expect", dest="file_expect", action="store_false",
                       help="do not check the file's <mechscrew:expect> (--expect is still checked)")
    check.add_argument("--explain", action="store_true",
                       help="a legend of the report's symbols and terms (λ, F_N, C_N, MinCD, RedCD...) under the table")
    check.add_argument("--verbose", action="store_true",
                       help="list every self-stress state (large mechanisms get a per-block summary)")
    check.add_argument("--html", metavar="FILE.html", help="also write the report as a page (see mechscrew view)")
    add_assemble_option(check)
    check.add_argument("--isolated", action="store_true",
                       help="ignore the project's mechscrew.toml or [tool.mechscrew] (read from the current "
                       "folder or above it for the files given)")


def project(args: argparse.Namespace) -> ProjectConfig | None:
    """The project configuration of the current folder (or above it), when a file is checked."""
    if getattr(args, "isolated", True) or not any(Path(item).exists() for item in args.model):
        return None
    from mechscrew.ci import project_config

    here = Path.cwd()
    file = project_config.find(here, *here.parents)
    return project_config.read(file) if file is not None else None


def _defaults(name: str, config: ProjectConfig | None) -> ModelOptions | None:
    if config is None or not Path(name).exists():
        return None
    return config.model_options(Path(name))


def request(args: argparse.Namespace, name: str, config: ProjectConfig | None = None, label: str | None = None,
            origin: str = "--expect") -> CheckRequest:
    """The request of one model with the options of ``check`` (``label`` names it in the result,
    ``origin`` the source of ``--expect``)."""
    from mechscrew.ci import expectations

    return CheckRequest(
        name, options.model_options(args, _defaults(name, config)),
        expect=expectations.parse(getattr(args, "expect", None), "--expect"),
        file_expect=getattr(args, "file_expect", True),
        actuated=options.actuated(args.actuated, required=True), tolerance=options.tolerance(args.tolerance),
        thresholds=options.thresholds(args.rank_tol), name=label, origin=origin,
    )


def run_check(checked: CheckRequest) -> CheckRun:
    """Run one request; its overrides outside their limits are warnings."""
    done = run(checked, naming())
    for item in done.outside:
        warning(f"--q {item}")
    return done


def _unmet(result: expectations.CheckResult) -> None:
    for line in result.unmet_lines():
        print(f"mechscrew: expectation not met: {line}", file=sys.stderr, flush=True)


def models(items: Sequence[str]) -> list[tuple[str, str]]:
    """The models named on the command line, globs expanded: (name, problem) pairs."""
    from mechscrew.io.registry import expand
    from mechscrew.io.text import escape_controls

    out: list[tuple[str, str]] = []
    for item in items or [DEFAULT_MODEL]:
        found = expand(item)
        if not found:
            out.append((item, f"{escape_controls(item)}: matches no file; check the pattern (quote it to let "
                              "mechscrew expand it)"))
        out.extend((name, "") for name in found)
    return out


def _one(args: argparse.Namespace, name: str, config: ProjectConfig | None) -> int:
    from mechscrew.cli.view import write_page
    from mechscrew.io import output
    from mechscrew.report import check as report

    if args.html:
        output.writable(args.html, "--html")
    asked = request(args, name, config)
    done = run_check(asked)
    result = done.result
    if args.format == "json":
        text = report.to_json(result.analysis)
    elif args.format == "markdown":
        text = report.to_markdown(result.analysis, verbose=args.verbose, explain=args.explain,
                                  tolerance_given=args.tolerance is not None, fixes=FIXES)
    else:
        text = report.to_text(result.analysis, verbose=args.verbose, explain=args.explain,
                              tolerance_given=args.tolerance is not None, fixes=FIXES)
    warn(done.model)
    if args.html:
        write_page(result.analysis, done.model, asked.options, args.html, "--html", assemble_text=args.assemble)
    emit(text)
    _unmet(result)
    return 0 if result.met else 1


def main(args: argparse.Namespace) -> int:
    """``mechscrew check``: the exit code."""
    import urdf_ext
    from mechscrew.exceptions import MechscrewError
    from mechscrew.io.text import one_line
    from mechscrew.report import check as report
    from mechscrew.report import summary

    names = models(args.model)
    if args.assemble is not None and not args.html:
        raise BadInputError(f"--assemble {args.assemble}: the assembly panel is part of the page; add --html FILE.html")
    if args.html and len(names) != 1:
        raise BadInputError(f"--html {args.html}: a page shows one model; give one model, or drop --html")
    config = project(args)
    if len(names) == 1:
        name, problem = names[0]
        if problem:
            raise BadInputError(problem)
        return _one(args, name, config)
    outcomes = []
    for name, problem in names:
        try:
            if problem:
                raise BadInputError(problem)
            done = run_check(request(args, name, config))
        except (MechscrewError, urdf_ext.UrdfExtError) as err:
            outcomes.append(summary.Outcome(name, error=one_line(message(err))))
        else:
            warn(done.model)
            outcomes.append(summary.Outcome(name, done.result))
        if args.format == "text":  # the verdict as each model is done, then its details on stderr
            emit(summary.verdict_line(outcomes[-1]), file=sys.stdout)
        if outcomes[-1].result is None:
            print(f"mechscrew: error: {outcomes[-1].error}", file=sys.stderr, flush=True)
        else:
            _unmet(outcomes[-1].result)
    if args.format == "json":
        emit(json.dumps([report.to_dict(o.result.analysis) for o in outcomes if o.result is not None], indent=2))
    elif args.format == "markdown":
        emit(summary.to_markdown(outcomes))
    else:
        print()
        print(summary.to_text(outcomes))
    return summary.exit_code(outcomes)


def check_result(argv: Sequence[str], name: str | None = None,
                 origin: str = "--expect") -> tuple[ClosedLoopModel, expectations.CheckResult]:
    """Run ``mechscrew check`` on one model in-process and return the model and its check.

    Args:
        argv: The arguments after ``check`` (one model and its options); nothing is printed.
        name: The model's name in the result (default: as ``argv`` gives it).
        origin: Where the ``--expect`` values came from, named in the unmet lines.

    Raises:
        MechscrewError: A bad option (argparse's message, on one line), or an analysis error.
        urdf_ext.UrdfExtError: The model cannot be read.
    """
    import contextlib
    import io

    from mechscrew.cli.main import parser

    errors = io.StringIO()
    try:
        with contextlib.redirect_stderr(errors):
            args = parser().parse_args(["check", *argv])
    except SystemExit as err:
        text = errors.getvalue().strip().removeprefix("mechscrew: error: ")
        raise BadInputError(text or "mechscrew check: bad arguments") from err
    names = models(args.model)
    if len(names) != 1:
        raise BadInputError("mechscrew check: give exactly one model")
    if names[0][1]:
        raise BadInputError(names[0][1])
    try:
        done = run(request(args, names[0][0], label=name, origin=origin))
    except Exception as err:
        if message(err) != str(err):
            raise BadInputError(message(err)) from err
        raise
    return done.model, done.result
