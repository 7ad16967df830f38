"""Command line: ``mechscrew check MODEL...``, ``view``, ``sweep``, ``sample``, ``map``, ``suggest``, ``export``,
``robots``, ``models``.

This module assembles the parser from the subcommands' modules (one each, ``mechscrew.cli.NAME``;
their model options are one shared group, :mod:`mechscrew.cli.options`), dispatches, and turns
errors into exit codes: 0 analysed (and expectations met), 1 expectations not met, 2 bad input
(one line), 141 standard output closed early (``| head``), quietly. Everything printed names
files as the user gave them (``robot:NAME``, ``model:NAME``), never by this machine's absolute
paths; each distinct warning is printed once.

Options are never abbreviated (``--lamb`` is refused), and an unknown option is answered with
the closest ones (``--lamda``: did you mean ``--lambda``?).
"""

from __future__ import annotations

import argparse
import difflib
import re
import signal
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

from mechscrew.cli import assemble as assemble_command
from mechscrew.cli import check as check_command
from mechscrew.cli import export as export_command
from mechscrew.cli import map as map_command
from mechscrew.cli import models as models_command
from mechscrew.cli import robots as robots_command
from mechscrew.cli import sample as sample_command
from mechscrew.cli import suggest as suggest_command
from mechscrew.cli import sweep as sweep_command
from mechscrew.cli import view as view_command
from mechscrew.cli.console import (
    BadInputError,
    Scrubbed,
    closed_stdout,
    emit_warnings,
    start_run,
    warning,
)
from mechscrew.cli.hints import message
from mechscrew.exceptions import MechscrewError
from mechscrew.io.text import one_line

__all__ = ["check_result", "main", "main_entry", "parser"]

check_result = check_command.check_result

_EXIT_CODES = """exit codes:
  0    analysed (and every expectation met)
  1    an expectation (the file's <mechscrew:expect>, --expect) not met
  2    bad input: one line on stderr naming the file, element and fix
  141  standard output closed before the end (| head): stopped quietly"""

#: The subcommands by name, in the order of the help: each module's ``add`` makes its parser,
#: its ``main`` runs it.
_COMMANDS = {"check": check_command, "view": view_command, "sweep": sweep_command, "sample": sample_command,
             "map": map_command, "suggest": suggest_command, "assemble": assemble_command,
             "export": export_command, "models": models_command, "robots": robots_command}


#: argparse's refusal of a value not among an option's choices.
_INVALID_CHOICE = re.compile(r"invalid choice: '(?P<given>[^']*)' \(choose from (?P<choices>.*)\)$")


def _with_close_choice(message: str) -> str:
    """An invalid choice with the closest valid ones (did you mean)."""
    found = _INVALID_CHOICE.search(message)
    if found is None:
        return message
    choices = re.findall(r"'([^']*)'", found["choices"])
    close = difflib.get_close_matches(found["given"], choices, n=2, cutoff=0.6)
    return f"{message}: did you mean {' or '.join(close)}?" if close else message


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (no usage block), exit code 2, and no abbreviations."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"mechscrew: error: {one_line(_with_close_choice(message))}; see {self.prog} --help\n")


def _version() -> str:
    from importlib import metadata

    from mechscrew import __version__

    try:
        return metadata.version("mechscrew")
    except metadata.PackageNotFoundError:  # pragma: no cover - run from a source tree
        return __version__


class _Version(argparse.Action):
    """``--version``, the version looked up only when asked for."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        print(f"mechscrew {_version()}")
        parser.exit()


def parser() -> argparse.ArgumentParser:
    """The command line's parser: every subcommand, its options and their help."""
    top = _Parser(
        prog="mechscrew",
        description="Overconstraint checker for robots and mechanisms (Davies method on Pinocchio screws).",
        epilog=_EXIT_CODES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    top.add_argument("--version", action=_Version, nargs=0, help="print the version and exit")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in _COMMANDS.values():
        command.add(sub)
    return top


def _subparser(top: argparse.ArgumentParser, command: str | None) -> argparse.ArgumentParser | None:
    for action in top._actions:
        if isinstance(action, argparse._SubParsersAction) and command in action.choices:
            chosen: argparse.ArgumentParser = action.choices[command]
            return chosen
    return None


def _parse(argv: Sequence[str] | None) -> argparse.Namespace:
    """The arguments; an unknown option refused with the closest known ones (did you mean)."""
    top = parser()
    args, extra = top.parse_known_args(argv)
    if not extra:
        return args
    chosen = _subparser(top, getattr(args, "command", None)) or top
    known = [o for action in chosen._actions for o in action.option_strings if o.startswith("--")]
    hints = []
    for item in extra:
        option = item.split("=", 1)[0]
        if option.startswith("--"):
            close = difflib.get_close_matches(option, known, n=2, cutoff=0.6)
            if close:
                hints.append(f"{option}: did you mean {' or '.join(close)}?")
    text = f"unrecognized arguments: {' '.join(extra)}"
    chosen.error(f"{text} ({'; '.join(hints)})" if hints else text)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    from mechscrew.io.numeric_warnings import numerical_warnings

    out, err = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = Scrubbed(out), Scrubbed(err)  # type: ignore[assignment]
    start_run()
    try:
        with numerical_warnings(warning):
            code = _main(argv)
        if code != 2:  # warnings after the last result (with an error, its one line says it all)
            emit_warnings()
        sys.stdout.flush()
    except BrokenPipeError:
        return closed_stdout()
    finally:
        sys.stdout, sys.stderr = out, err
    return code


def _input_error(error: Exception) -> bool:
    """Whether ``error`` is bad input: one line and exit code 2 (urdf_ext's only once it is imported)."""
    if isinstance(error, BadInputError | MechscrewError):
        return True
    urdf_ext = sys.modules.get("urdf_ext")
    return urdf_ext is not None and isinstance(error, urdf_ext.UrdfExtError)


def _main(argv: Sequence[str] | None) -> int:
    args = _parse(argv)
    try:
        run: Callable[[argparse.Namespace], int] = _COMMANDS[args.command].main
        return run(args)
    except Exception as error:
        if not _input_error(error):
            raise
        print(f"mechscrew: error: {one_line(message(error))}", file=sys.stderr)
        return 2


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


if __name__ == "__main__":  # pragma: no cover
    main_entry()
