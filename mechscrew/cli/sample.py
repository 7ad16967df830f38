"""``mechscrew sample MODEL --random N|--configurations FILE``: independent configurations, no path search."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from mechscrew.cli import console, options
from mechscrew.cli.console import BadInputError, emit, note

__all__ = ["add", "main"]


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``sample`` subcommand's parser."""
    smp = sub.add_parser("sample", help="independent configurations (random poses or a file), no path search")
    smp.add_argument("model", help="file, bundled model or example-robot-data robot")
    given = smp.add_mutually_exclusive_group(required=True)
    given.add_argument("--random", type=int, metavar="N", help="N random configurations near the reference pose")
    given.add_argument("--configurations", metavar="FILE.npy", help="an (N, nq) array of configurations")
    smp.add_argument("--spread", type=float, default=0.05,
                     help="size of the random perturbation [rad; lengths scaled by the model's size]")
    smp.add_argument("--seed", type=int, default=0, help="random seed of --random (default: 0)")
    smp.add_argument("--format", choices=("text", "json", "csv"), default="text",
                     help="summary for a person (text), the mechscrew.sample/1 JSON contract, or one CSV row per "
                     "configuration (default: text)")
    options.add_model_options(smp)


def main(args: argparse.Namespace) -> int:
    """``mechscrew sample``: the exit code."""
    import numpy as np

    from mechscrew import kinematics
    from mechscrew.analysis.sample import sample
    from mechscrew.cli.hints import FIXES
    from mechscrew.io import validate
    from mechscrew.report import sample as sample_report

    if args.random is not None and not 1 <= args.random <= validate.MAX_SAMPLES:
        raise BadInputError(f"--random {args.random}: give a count from 1 to {validate.MAX_SAMPLES:,}")
    if not (math.isfinite(args.spread) and 0 <= args.spread <= 3.2):
        raise BadInputError(f"--spread {args.spread}: give a perturbation from 0 to 3.2 rad")
    given = options.model_options(args)
    options.refuse(given, "sample", q=True)
    model = options.load(args.model, given)
    if args.random is not None:
        rng = np.random.default_rng(args.seed)
        qs = np.stack([kinematics.perturb(model, model.q_ref, rng, args.spread) for _ in range(args.random)])
    else:
        qs = validate.npy_trajectory(Path(args.configurations), kinematics.sizes(model)[0], args.configurations)
    result = sample(model, qs, close=bool(given.close), order=given.order, progress=console.shows_progress(args))
    write = {"json": sample_report.to_json, "csv": sample_report.to_csv,
             "text": lambda s: sample_report.to_text(s, FIXES)}[args.format]
    emit(write(result), end="" if args.format == "csv" else "\n")
    opened = sample_report.open_note(result, FIXES)
    if opened and args.format != "text":  # the text summary says it already
        note(opened)
    return 0
