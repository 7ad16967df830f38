"""``mechscrew export MODEL --to pinocchio|mjcf|urdfplus``: minimal closure constraints for simulators."""

from __future__ import annotations

import argparse

from mechscrew.cli import options
from mechscrew.cli.console import emit

__all__ = ["add", "main"]


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``export`` subcommand's parser."""
    exp = sub.add_parser("export", help="minimal closure constraints for simulators")
    exp.add_argument("model", help="file, bundled model or example-robot-data robot")
    exp.add_argument("--to", choices=("pinocchio", "mjcf", "urdfplus"), required=True,
                     help="pinocchio: JSON of constraint models with the rows to keep; mjcf: <equality> elements; "
                     "urdfplus: the model rewritten with loops of exactly the kept rows")
    options.add_model_options(exp)


def main(args: argparse.Namespace) -> int:
    """``mechscrew export``: the exit code. The rows are chosen at a closed generic pose near the
    file's pose (with ``--q``, near that configuration), so the loops are always closed."""
    from mechscrew.design.export import minimal_constraints, to_mjcf, to_pinocchio, to_urdfplus_text

    given = options.model_options(args)
    options.refuse(given, "export", order=True)
    model = options.load(args.model, given)
    rows = minimal_constraints(model, options.pose(model, given))
    writer = {"pinocchio": to_pinocchio, "mjcf": to_mjcf, "urdfplus": to_urdfplus_text}[args.to]
    emit(writer(model, rows))
    return 0
