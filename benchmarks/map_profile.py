"""What bounds a workspace map: the cost of one pose of the 3-UPU grid, split by what it does.

Usage: ``python benchmarks/map_profile.py [--lines N] [--per-line M] [--out FILE.json]``.

The same grid as ``benchmarks/workspace_map.py`` (leg 0 of ``tsai_3upu_base_plane`` swung about
its first U axis and extended; closure by continuation along the lines), in this process, one
BLAS thread. The map is timed without a profiler (CPU time per pose), then profiled once; the
profile's shares are applied to the unprofiled time:

* Pinocchio: its ``computeJointJacobians`` calls (in C++),
* placements read: copying Pinocchio's joint placements out to NumPy (Python objects),
* LAPACK: eigenvalue solvers, SVDs, determinants and solves,
* NumPy and Python: everything else (the stacked arithmetic, the bookkeeping),

and, by stage, closure (its kinematics included), counts (ranks, idle freedoms) and distances.
The floor is what the same calls cost alone on the same shapes: Pinocchio's calls at the
map's poses, and the Gram eigendecompositions of the networks the map ranks.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from threadpoolctl import threadpool_limits

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.davies.network import motion_stack

ROOT = Path(__file__).resolve().parent.parent
MODEL = ROOT / "models" / "tsai_3upu_base_plane.urdf"

_LAPACK = ("eigh", "eigvalsh", "svd", "det", "solve", "pinv", "qr", "matrix_rank")
_STAGES = {"closure": "close_stack", "counts": "evaluate", "distances": "stack_distances"}


def _grid(lines: int, per_line: int) -> dict[str, np.ndarray]:
    return {"UA0_r0": np.linspace(-0.5, 0.5, lines), "P0": np.linspace(-0.25, 0.25, per_line)}


def _shares(stats: pstats.Stats, pinocchio: float) -> tuple[dict[str, float], dict[str, float]]:
    """Shares by kind and seconds by stage in a profile; ``pinocchio`` the seconds of Pinocchio's own
    calls (Boost.Python functions are not profiled: their time is their caller's, ``_placements``)."""
    kinds = {"Pinocchio": 0.0, "placements read": 0.0, "LAPACK": 0.0, "NumPy and Python": 0.0}
    stages = dict.fromkeys(_STAGES, 0.0)
    raw = stats.stats  # type: ignore[attr-defined]
    total = 0.0
    for (filename, _, name), (_, _, tottime, cumtime, _) in raw.items():
        total += tottime
        if name in ("_placements", "_viewed", "<method 'extend' of 'list' objects>",
                    "<built-in method numpy.array>") or \
                "homogeneous" in name or "tolist" in name:
            kinds["placements read"] += tottime
        elif filename.endswith("_linalg.py") and name in _LAPACK:
            kinds["LAPACK"] += tottime
        for stage, function in _STAGES.items():
            if name == function and filename.endswith(("closure/stack.py", "analysis/pipeline.py",
                                                        "analysis/distances.py")):
                stages[stage] += cumtime
    kinds["Pinocchio"] = min(pinocchio, kinds["placements read"])
    kinds["placements read"] -= kinds["Pinocchio"]
    kinds["NumPy and Python"] = total - sum(v for k, v in kinds.items() if k != "NumPy and Python")
    return {k: v / total for k, v in kinds.items()}, stages


def _pinocchio_calls(model: urdf_ext.ClosedLoopModel, grid: dict[str, np.ndarray]) -> int:
    """Pinocchio kinematics calls of one map (counted through a wrapper, in a run not timed)."""
    original = pin.computeJointJacobians
    holder = kinematics.pin  # mechscrew's lazy stand-in holds its own copy of Pinocchio's names
    count = 0

    def counting(*args: object) -> object:
        nonlocal count
        count += 1
        return original(*args)

    setattr(holder, "computeJointJacobians", counting)  # noqa: B010
    try:
        mechscrew.workspace_map(model, grid)
    finally:
        setattr(holder, "computeJointJacobians", original)  # noqa: B010
    return count


def _floor(model: urdf_ext.ClosedLoopModel, qs: np.ndarray, calls_per_pose: float) -> dict[str, float]:
    """µs a pose of the same calls alone: Pinocchio's, and the Gram eigendecompositions of the map."""
    data = model.tree.createData()
    start = time.process_time()
    for _ in range(5):
        for q in qs:
            pin.computeJointJacobians(model.tree, data, q)
    pinocchio = (time.process_time() - start) / (5 * qs.shape[0]) * calls_per_pose
    pipeline = pipeline_for(model)
    motion = motion_stack(pipeline.graph, pipeline.scaled(kinematics.screws(model, qs)), pipeline.freedom_edge,
                          pipeline.couplings)
    gram = motion @ np.swapaxes(motion, 1, 2)
    locked = motion[:, :, 2:] @ np.swapaxes(motion[:, :, 2:], 1, 2)  # two columns fewer, as the locked network
    start = time.process_time()
    np.linalg.eigh(gram)
    np.linalg.eigvalsh(gram)
    np.linalg.eigvalsh(locked)
    lapack = (time.process_time() - start) / qs.shape[0]
    return {"pinocchio_us": pinocchio * 1e6, "eigen_us": lapack * 1e6, "total_us": (pinocchio + lapack) * 1e6}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--lines", type=int, default=200)
    parser.add_argument("--per-line", type=int, default=160)
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "map_profile.json"))
    args = parser.parse_args()
    model = urdf_ext.load(MODEL)
    grid = _grid(args.lines, args.per_line)
    with threadpool_limits(1):
        mechscrew.workspace_map(model, {k: v[:2] for k, v in grid.items()})  # the pipeline is made once
        best = np.inf
        for _ in range(3):
            start = time.process_time()
            result = mechscrew.workspace_map(model, grid)
            best = min(best, time.process_time() - start)
        n = len(result)
        calls = _pinocchio_calls(model, grid)
        floor = _floor(model, np.asarray(result.q[:: max(1, n // 4000)]), calls / n)
        profile = cProfile.Profile()
        start = time.process_time()
        profile.runcall(mechscrew.workspace_map, model, grid)
        profiled_seconds = time.process_time() - start
        kinds, stages = _shares(pstats.Stats(profile), floor["pinocchio_us"] * 1e-6 * n * profiled_seconds / best)
        profiled = sum(stages.values())
    us = best / n * 1e6
    record = {
        "grid": [args.lines, args.per_line], "poses": n, "us_per_pose": us,
        "pinocchio_calls_per_pose": calls / n,
        "by_kind_us": {k: v * us for k, v in kinds.items()},
        "by_stage_us": {k: v / profiled * us for k, v in stages.items()},
        "floor_us": floor,
        "when": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    Path(args.out).write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
