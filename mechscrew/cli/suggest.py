"""``mechscrew suggest MODEL``: joint changes that make the mechanism self-aligning.

``--lambda`` is the order the changes are screened at; ``--q`` the pose the search starts from.
"""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Callable
from pathlib import Path

from mechscrew.cli import console, options
from mechscrew.cli.console import BadInputError, emit
from mechscrew.io.progress import progress_bar

__all__ = ["add", "main"]


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``suggest`` subcommand's parser."""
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
    options.add_model_options(sug)


def main(args: argparse.Namespace) -> int:
    """``mechscrew suggest``: the exit code."""
    from mechscrew.design.reshetov import reshetov
    from mechscrew.design.rewrite import FREEDOMS
    from mechscrew.design.suggest import suggest
    from mechscrew.report import suggest as suggest_report

    if args.max_changes < 1 or args.limit < 1:
        raise BadInputError("--max-changes and --limit must be at least 1")
    allowed = None
    if args.allow:
        allowed = [a.strip() for a in args.allow.split(",") if a.strip()]
        unknown = [a for a in allowed if a not in FREEDOMS]
        if unknown:
            raise BadInputError(f"--allow {unknown[0]}: not a joint kind; use " + ", ".join(sorted(FREEDOMS)))
    if args.write and Path(args.write).exists() and not Path(args.write).is_dir():
        raise BadInputError(f"--write {args.write}: is a file, not a directory; give a directory for the files")
    if args.write and not Path(args.write).exists() and not (Path(args.write).parent or Path(".")).is_dir():
        raise BadInputError(f"--write {args.write}: its folder {Path(args.write).parent} does not exist; make it "
                            "first, or give a directory in an existing folder")
    given = options.model_options(args)
    model = options.load(args.model, given)
    q = options.pose(model, given)
    try:
        with contextlib.ExitStack() as bars:
            advances: list[Callable[[int], None]] = []

            def step(done: int, total: int) -> None:  # the bar opens once the search knows its size
                if not advances:
                    advances.append(bars.enter_context(
                        progress_bar(total, console.shows_progress(args), "screening", "change set")))
                advances[0](done)

            result = suggest(model, q, order=given.order, max_changes=args.max_changes, allowed=allowed,
                             accept_idle=args.accept_idle, limit=args.limit, write=args.write, force=args.force,
                             on_step=step)
    except OSError as err:
        raise BadInputError(f"--write {args.write}: cannot be written ({err.strerror or err}: "
                            f"{err.filename or args.write})") from err
    table = reshetov(model, q)
    text = suggest_report.to_json(result, table) if args.format == "json" else suggest_report.to_text(result, table)
    emit(text)
    return 0
