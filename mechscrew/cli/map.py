"""``mechscrew map MODEL --grid ...|--samples FILE -o FILE``: every configuration of a grid classified."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from mechscrew.cli import console, options
from mechscrew.cli.console import BadInputError, emit

__all__ = ["add", "main"]

#: Configurations per chunk by default: :data:`mechscrew.analysis.map.workspace.CHUNK`, written
#: here so that the parser does not import the map (tests/test_cli_options.py holds them equal).
CHUNK = 32768


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``map`` subcommand's parser."""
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
    wmap.add_argument("--chunk", type=int, default=None,
                      help=f"configurations per chunk (bounds the memory; default {CHUNK:,})")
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
    options.add_model_options(wmap, closes=True)
    options.add_near_options(wmap)


def _refuse_combinations(args: argparse.Namespace) -> None:
    if args.samples is not None and (args.grid or args.random is not None):
        raise BadInputError("--samples: give the driven values either as --samples or as --grid (with --random)")
    if args.samples is not None and not args.driven:
        raise BadInputError("--samples: name the joint of each column with --driven J1,J2,...")
    if args.samples is None and not args.grid:
        raise BadInputError("map: give --grid NAME=A:B:N, or --samples FILE.npy with --driven")
    if args.driven and args.samples is None:
        raise BadInputError("--driven names the columns of --samples: with --grid the joints are named there")
    if args.workers and args.scheduler:
        raise BadInputError("--workers and --scheduler: give one (a LocalCluster here, or an existing cluster)")


def main(args: argparse.Namespace) -> int:
    """``mechscrew map``: the exit code."""
    import numpy as np

    from mechscrew import kinematics
    from mechscrew.analysis.map import connect as dask_connect
    from mechscrew.analysis.map.workspace import CHUNK as DEFAULT_CHUNK
    from mechscrew.analysis.map.workspace import MAX_SCATTERED, parse_grid, workspace_map
    from mechscrew.cli.hints import message
    from mechscrew.exceptions import OutputError
    from mechscrew.io import output, validate
    from mechscrew.report import map as workspace_map_report

    chunk = DEFAULT_CHUNK if args.chunk is None else args.chunk
    _refuse_combinations(args)
    tls = None
    if args.tls_ca_file is not None:
        tls = dask_connect.TlsFiles(args.tls_ca_file, args.tls_cert, args.tls_key)
    elif args.tls_cert is not None or args.tls_key is not None:
        raise BadInputError("--tls-cert, --tls-key: give the scheduler's certificate authority with --tls-ca-file")
    if args.scheduler is not None and args.scheduler.startswith("tls://") and tls is None:
        raise BadInputError(f"--scheduler {args.scheduler}: a tls:// scheduler needs --tls-ca-file CA.pem "
                            "(and --tls-cert, --tls-key when it asks for a client certificate)")
    grid = parse_grid(args.grid, "--grid") if args.grid else {}
    if args.random is not None and not 1 <= args.random <= MAX_SCATTERED:
        raise BadInputError(f"--random {args.random}: give a count from 1 to {MAX_SCATTERED:,}")
    if chunk < 1:
        raise BadInputError(f"--chunk {chunk}: give at least 1 configuration a chunk")
    if not 0 <= args.workers <= 256:
        raise BadInputError(f"--workers {args.workers}: give 0 (this process) to 256 worker processes")
    if not (math.isfinite(args.connect_timeout) and 0 < args.connect_timeout <= 3600):
        raise BadInputError(f"--connect-timeout {args.connect_timeout}: give 0 < SECONDS <= 3600")
    if args.plot and Path(args.plot).suffix.lower() not in (".png", ".svg"):
        raise BadInputError(f"--plot {args.plot}: pictures are written as .png or .svg")
    if args.plot and (args.random is not None or args.samples is not None):
        raise BadInputError("--plot: scattered samples (--random, --samples) have no cells; give a --grid to draw")
    if args.plot:
        output.writable(args.plot, "--plot")  # before the map is computed
    given = options.model_options(args)
    options.refuse(given, "map", q=True)
    model = options.load(args.model, given)
    samples = None
    if args.samples is not None:
        names = [j.strip() for j in args.driven.split(",") if j.strip()]
        if len(set(names)) != len(names):
            raise BadInputError(f"--driven {args.driven}: a joint is named twice")
        columns = validate.npy_trajectory(Path(args.samples), len(names), "--samples")
        samples = dict(zip(names, columns.T, strict=True))
    if args.random is not None:
        rng = np.random.default_rng(args.seed)
        samples = {name: rng.uniform(axis[0], axis[-1], args.random) for name, axis in grid.items()}
    actuated = options.actuated(args.actuated)
    result = workspace_map(model, None if samples else grid, samples=samples, close=bool(given.close),
                           order=given.order, actuated=None if actuated is None else list(actuated),
                           tolerance=options.tolerance(args.tolerance), thresholds=options.thresholds(args.rank_tol),
                           chunk=chunk, output=args.output, workers=args.workers, scheduler=args.scheduler,
                           timeout=args.connect_timeout, progress=console.shows_progress(args), tls=tls)
    if args.plot:
        try:
            units = {name: kinematics.coordinate_unit(model, name) for name in result.driven}
            workspace_map_report.plot(result, args.plot, units)  # atomically, never through a link
        except OutputError as err:
            raise BadInputError(f"--plot {message(err)}") from err
    emit(workspace_map_report.to_text(result))
    return 0
