"""Workspace-map speed: the cost of a pose with closure on a 3-UPU grid, serial and on Dask workers.

Usage: ``python benchmarks/workspace_map.py [--lines N] [--per-line M] [--workers W]
[--moonshot-lines K] [--repeat R] [--out FILE.json]``.
The grid swings leg 0 of ``tsai_3upu_base_plane`` about its first U axis (N values through the
base plane) and extends it (M values); every configuration is closed by continuation along
the grid lines and classified. Each run is a child process, so its peak memory is its own;
the workers' peak is that of the largest worker process. Times are wall times, start-up of the
cluster included, the fastest of ``--repeat`` runs of each; the moonshot is the same map with
K lines (1,000,000 configurations by default) on the workers, run once.
``start_up_seconds``: a 2-line map on the workers less the same map serially (the
LocalCluster's start-up and shutdown).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

_CHILD = """
import json, resource, sys, time
import numpy as np, urdf_ext
from mechscrew.analysis.map.workspace import workspace_map

if __name__ == "__main__":
    lines, per_line, workers = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    close, output = sys.argv[4] == "1", sys.argv[5]
    model = urdf_ext.load({model!r})
    grid = {{"UA0_r0": np.linspace(-0.5, 0.5, lines), "P0": np.linspace(-0.25, 0.25, per_line)}}
    workspace_map(model, {{k: v[:2] for k, v in grid.items()}})  # warm: the pipeline is made once
    start = time.perf_counter()
    result = workspace_map(model, grid, close=close, workers=workers, output=output)
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    workers_peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(json.dumps({{"seconds": seconds, "poses": len(result), "us_per_pose": seconds / len(result) * 1e6,
                      "peak_mb": peak, "workers_peak_mb": workers_peak, "counts": result.counts()}}))
"""


def _best(repeat: int, lines: int, per_line: int, workers: int, close: bool, folder: Path) -> dict[str, object]:
    """The fastest of ``repeat`` runs (their counts checked equal), with every run's seconds."""
    found = [_run(lines, per_line, workers, close, folder) for _ in range(repeat)]
    if any(f["counts"] != found[0]["counts"] for f in found):
        raise SystemExit("the runs' counts differ")
    best = dict(min(found, key=lambda f: float(f["seconds"])))  # type: ignore[arg-type]
    best["all_seconds"] = [f["seconds"] for f in found]
    return best


def _run(lines: int, per_line: int, workers: int, close: bool, folder: Path) -> dict[str, object]:
    script = folder / "child.py"
    script.write_text(_CHILD.format(model=str(ROOT / "models" / "tsai_3upu_base_plane.urdf")))
    done = subprocess.run([sys.executable, str(script), str(lines), str(per_line), str(workers), "1" if close else "0",
                           str(folder / "map.npz")], capture_output=True, text=True, check=True,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, timeout=3600)
    return dict(json.loads(done.stdout.strip().splitlines()[-1]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--lines", type=int, default=1250)
    parser.add_argument("--per-line", type=int, default=160)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--moonshot-lines", type=int, default=6250, help="lines of the moonshot map (0: none)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each 200,000 map, the fastest kept "
                        "(this VM's timings vary by up to 40 %%)")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "map_results.json"))
    args = parser.parse_args()
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        runs = {
            "closure, serial": _best(args.repeat, args.lines, args.per_line, 0, True, Path(folder)),
            "no closure, serial": _best(args.repeat, args.lines, args.per_line, 0, False, Path(folder)),
            f"closure, {args.workers} workers": _best(args.repeat, args.lines, args.per_line, args.workers, True,
                                                      Path(folder)),
        }
        if args.moonshot_lines:
            runs[f"moonshot: closure, {args.workers} workers"] = _run(args.moonshot_lines, args.per_line, args.workers,
                                                                      True, Path(folder))
        # Start-up of the workers: a map of 2 lines on them against the same serially.
        tiny = {"serial": _run(2, args.per_line, 0, True, Path(folder)),
                "workers": _run(2, args.per_line, args.workers, True, Path(folder))}
    serial, parallel = runs["closure, serial"], runs[f"closure, {args.workers} workers"]
    record = {"grid": [args.lines, args.per_line], "runs": runs,
              "start_up_seconds": float(tiny["workers"]["seconds"]) - float(tiny["serial"]["seconds"]),  # type: ignore[arg-type]
              "speed_up": float(serial["seconds"]) / float(parallel["seconds"]),  # type: ignore[arg-type]
              "when": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
              "parent_peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    Path(args.out).write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
