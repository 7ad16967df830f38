"""``mechscrew view MODEL -o PAGE.html``: one self-contained page (verdict, coupling graph, 3D view)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from mechscrew.cli import options
from mechscrew.cli.console import BadInputError, emit, naming, warn

if TYPE_CHECKING:
    import numpy as np

    from mechscrew.analysis.check import Analysis
    from mechscrew.ci.request import ModelOptions
    from urdf_ext import ClosedLoopModel

__all__ = ["add", "main", "write_page"]


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``view`` subcommand's parser."""
    view = sub.add_parser("view", help="one self-contained HTML page: verdict, coupling graph, 3D view")
    view.add_argument("model", help="file (.urdf, .xacro, .sdf, MJCF .xml), bundled model or example-robot-data robot")
    view.add_argument("-o", "--output", required=True, metavar="FILE.html", help="the page to write")
    view.add_argument("--drive", action="append", default=[], metavar="JOINT=START:STOP:COUNT",
                      help="also sweep: drive a joint over COUNT values [rad or m]; each sample selectable in 3D")
    add_assemble_option(view)
    options.add_model_options(view)
    view.add_argument("--actuated", metavar="J1,J2,...",
                      help="actuated joints to check (default: those the file declares)")
    options.add_near_options(view)


def add_assemble_option(parser: argparse.ArgumentParser) -> None:
    """``--assemble ANGLE[,LENGTH]``: the page's assembly panel (``view``, ``check --html``)."""
    parser.add_argument("--assemble", metavar="ANGLE[,LENGTH]",
                        help="also the page's assembly panel: the misfit of 1,000 builds with this tolerance per "
                        "joint feature [rad, m] (see mechscrew assemble)")


def write_page(analysis: Analysis, model: ClosedLoopModel, given: ModelOptions, target: str, option: str,
               drives: dict[str, np.ndarray] | None = None, assemble_text: str | None = None) -> None:
    """Write the page of ``analysis`` (and of a sweep over ``drives``, and of an assembly with
    the tolerance ``assemble_text``) to ``target``; ``given`` reads the meshes as the model was read."""
    from mechscrew.analysis.assemble import assemble
    from mechscrew.analysis.sweep import sweep
    from mechscrew.cli.assemble import page_tolerance
    from mechscrew.cli.console import warning
    from mechscrew.io import output
    from mechscrew.io.registry import robots_dir
    from mechscrew.view.html import page  # the page and its viewer bundle only when asked for
    from urdf_ext.visuals import read_visuals

    tolerance = page_tolerance(assemble_text)
    swept = sweep(model, drives, order=analysis.local.counts.order) if drives else None
    try:
        assembly = assemble(model, tolerance) if tolerance is not None else None
    except ValueError as err:
        raise BadInputError(f"--assemble {assemble_text}: {err}") from err
    robots = robots_dir()
    visuals = read_visuals(model, given.policy(), extra_roots=[robots.parent] if robots is not None else [],
                           **given.xacro_args)
    for remark in visuals.remarks:
        warning(remark)
    # Not scrubbed: the page names files as the analysis does (as given), and its bundled
    # viewer script holds strings a path rewrite would mangle.
    text = page(analysis, model, swept, visuals.items, assembly).html
    output.write_text(target, text, option)  # atomically, never through a link


def main(args: argparse.Namespace) -> int:
    """``mechscrew view``: the exit code."""
    from mechscrew.ci.request import analysed
    from mechscrew.cli.check import request
    from mechscrew.cli.console import warning
    from mechscrew.cli.sweep import parse_drive
    from mechscrew.io import output
    from mechscrew.io.text import escape_controls
    from mechscrew.report import check as report

    output.writable(args.output, "--output")
    drives = parse_drive(args.drive) if args.drive else None
    asked = request(args, args.model)
    model, analysis, outside = analysed(asked, naming())
    for item in outside:
        warning(f"--q {item}")
    warn(model)
    write_page(analysis, model, asked.options, args.output, "--output", drives, args.assemble)
    emit(escape_controls(f"{analysis.model}: {report.verdict(analysis.local.counts)}; page written to {args.output}"))
    return 0
