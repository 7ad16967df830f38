"""``mechscrew assemble`` against the careful naive loop: 10,000 builds of the 6-SPS on one core.

Routes, on the same builds (the same feature errors, drawn by ``mechscrew.analysis.assemble``):

* mechscrew: ``mechscrew assemble gough_stewart_6sps --tolerance 1e-4,1e-5 --samples 10000
  --format json`` in a subprocess pinned to one core (``taskset -c 0`` where there is one),
  BLAS on one thread: wall and CPU time, start-up included (Python, imports, the model read).
* the careful naive loop: for each build, a Pinocchio model with the build's joint placements
  (its own copy; parent features on the joint placements, child features on the placements of
  the joints and loop frames the child carries), then ``scipy.optimize.least_squares`` (trust
  region reflective, tolerances 1e-15, finite-difference Jacobian) over every joint coordinate
  (tree joints, and each loop joint's own: a ball's rotation is free, a revolute loop's angle
  is one more unknown), on the scaled residuals ``[θ; p / L]`` (only positions for balls).
  It runs on a few hundred builds and is extrapolated to 10,000 (per-build time × 10,000).

The two misfits are compared build by build on the 6-SPS (both zero: exactly constrained)
and on the four-bar (over-constrained: the misfit of every build, equal to 1e-6 relative).

Run: ``nice python benchmarks/assemble.py`` (about a minute) writes ``benchmarks/assemble_results.json``.
"""

from __future__ import annotations

import copy
import json
import os
import platform
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from scipy.optimize import least_squares

from mechscrew import kinematics, load
from mechscrew.analysis.assemble import AssemblyTolerance, assemble, rigid
from mechscrew.analysis.assemble import errors as draws
from mechscrew.analysis.assemble.chain import Chain

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "assemble_results.json"
MODEL = "gough_stewart_6sps"
TOLERANCE = (1e-4, 1e-5)
SAMPLES = 10_000
NAIVE = 200  # builds of the naive loop (extrapolated to SAMPLES)
GOAL = 5.0  # seconds for SAMPLES builds, start-up included


def _cli_run() -> dict[str, float]:
    """Wall and CPU time of the command, best of three."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
           "MKL_NUM_THREADS": "1"}
    argv = [sys.executable, "-m", "mechscrew", "assemble", MODEL, "--tolerance", ",".join(map(str, TOLERANCE)),
            "--samples", str(SAMPLES), "--format", "json"]
    if shutil.which("taskset"):
        argv = ["taskset", "-c", "0", *argv]
    walls, cpus = [], []
    for _ in range(3):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run(argv, env=env, capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
        data = json.loads(done.stdout)
        assert data["samples"] == SAMPLES and data["reached"] == SAMPLES and data["zero"], data["misfit"]
    return {"wall_s": min(walls), "cpu_s": min(cpus)}


class _Naive:
    """One build at a time: its own Pinocchio model, least squares by finite differences."""

    def __init__(self, name: str) -> None:
        self.model = load(name)
        self.q = np.asarray(self.model.q_ref, dtype=float)
        self.chain = Chain(self.model, self.q)
        self.length = self.chain.length
        for loop in self.model.loops:
            assert loop.kind in ("spherical", "revolute"), loop.kind

    def build(self, errors: np.ndarray) -> tuple[pin.Model, np.ndarray, np.ndarray]:
        """The build's tree and its loop frames in their joints (L, 2, 4, 4)."""
        chain, tree = self.chain, copy.deepcopy(self.model.tree)
        shift = rigid.displacement(errors)
        placements = [np.asarray(m.homogeneous) for m in tree.jointPlacements]
        sides = np.stack([chain.pred_offset, chain.succ_offset], axis=1).copy()
        for k, j in chain.parent_features:
            placements[j] = placements[j] @ shift[k]
        for k, j in chain.child_features:  # the child's other features move against its joint's
            back = rigid.inverse(shift[k])
            for c in range(1, tree.njoints):
                if tree.parents[c] == j:
                    placements[c] = back @ placements[c]
            for i in range(chain.n_loops):
                for s, body in enumerate((chain.pred_joint[i], chain.succ_joint[i])):
                    if body == j:
                        sides[i, s] = back @ sides[i, s]
        for i in range(chain.n_loops):
            sides[i, 0] = sides[i, 0] @ shift[chain.loop_feature + 2 * i]
            sides[i, 1] = sides[i, 1] @ shift[chain.loop_feature + 2 * i + 1]
        for j in range(1, tree.njoints):
            tree.jointPlacements[j] = pin.SE3(placements[j][:3, :3].copy(), placements[j][:3, 3].copy())
        return tree, sides, shift

    def misfit(self, errors: np.ndarray) -> np.ndarray:
        """(L, 2) translation [m] and rotation [rad] misfit of each loop of one build."""
        tree, sides, _ = self.build(errors)
        data = tree.createData()
        chain, loops = self.chain, self.model.loops
        revolute = [i for i, loop in enumerate(loops) if loop.kind == "revolute"]
        axes = {i: np.asarray(loops[i].axis, dtype=float) for i in revolute}
        nv = tree.nv

        def frames(x: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
            pin.forwardKinematics(tree, data, x[:nv])
            out = []
            for i in range(chain.n_loops):
                a = np.asarray(data.oMi[int(chain.pred_joint[i])].homogeneous) @ sides[i, 0]
                b = np.asarray(data.oMi[int(chain.succ_joint[i])].homogeneous) @ sides[i, 1]
                if i in revolute:
                    a = a @ rigid.screw_motion(np.concatenate([axes[i] * x[nv + revolute.index(i)], np.zeros(3)]))
                out.append((a, b))
            return out

        def residual(x: np.ndarray) -> np.ndarray:
            parts = []
            for i, (a, b) in enumerate(frames(x)):
                e = rigid.inverse(a) @ b
                if i in revolute:
                    parts.append(kinematics.rotation_vector(e[:3, :3]))
                parts.append(e[:3, 3] / self.length)
            return np.concatenate(parts)

        x0 = np.concatenate([self.q, [0.0] * len(revolute)])
        x0[nv:] = [self._nominal_angle(i) for i in revolute]
        solved = least_squares(residual, x0, method="trf", xtol=1e-15, ftol=1e-15, gtol=1e-15)
        out = np.zeros((chain.n_loops, 2))
        for i, (a, b) in enumerate(frames(solved.x)):
            e = rigid.inverse(a) @ b
            out[i] = np.linalg.norm(e[:3, 3]), np.linalg.norm(kinematics.rotation_vector(e[:3, :3])) \
                if i in revolute else 0.0
        return out

    def _nominal_angle(self, i: int) -> float:
        """The revolute loop's angle at the pose (its factor's rotation about its axis)."""
        motion = self.chain.factor_nominal[self.chain.factor_loop == i][0]
        theta = kinematics.rotation_vector(motion[:3, :3])
        return float(theta @ np.asarray(self.model.loops[i].axis, dtype=float))


def _naive_route(name: str, count: int, tolerance: tuple[float, float]) -> dict[str, Any]:
    """The naive loop on the first ``count`` builds, and its misfit against mechscrew's."""
    naive = _Naive(name)
    scale = draws.sigmas(AssemblyTolerance(*tolerance), naive.length, [f.joint for f in naive.chain.features])
    errors = draws.draw(0, 0, count, scale)
    start = time.process_time()
    found = np.array([naive.misfit(errors[k]) for k in range(count)])
    per_build = (time.process_time() - start) / count
    ours = assemble(naive.model, tolerance, samples=count, seed=0)
    naive_length = np.sqrt(np.sum(found[..., 0] ** 2, axis=1))
    ours_length = np.asarray(ours.lengths)
    scale_m = max(float(np.max(ours_length)), 1e-300)
    return {"model": name, "builds": count, "cpu_s_per_build": per_build,
            "largest_misfit_m": {"naive": float(naive_length.max()), "mechscrew": float(ours_length.max())},
            "largest_difference_m": float(np.max(np.abs(naive_length - ours_length))),
            "largest_difference_relative": float(np.max(np.abs(naive_length - ours_length)) / scale_m)}


def main() -> None:
    cli = _cli_run()
    stewart = _naive_route(MODEL, NAIVE, TOLERANCE)
    four_bar = _naive_route("four_bar", NAIVE, (0.0, 1e-5))
    naive_total = stewart["cpu_s_per_build"] * SAMPLES
    assert stewart["largest_misfit_m"]["naive"] < 1e-9 and stewart["largest_misfit_m"]["mechscrew"] < 1e-11
    assert four_bar["largest_difference_relative"] < 1e-6, four_bar
    results = {
        "machine": {"python": platform.python_version(), "numpy": np.__version__, "processor": platform.machine(),
                    "cores": os.cpu_count(), "load_average": list(os.getloadavg())},
        "task": f"{SAMPLES:,} builds of the {MODEL} (5 loops), tolerance {TOLERANCE[0]} rad, {TOLERANCE[1]} m",
        "mechscrew": {**cli, "goal_s": GOAL, "met": cli["wall_s"] < GOAL},
        "naive": {"cpu_s_per_build": stewart["cpu_s_per_build"], "extrapolated_cpu_s": naive_total,
                  "speed_up": naive_total / cli["cpu_s"]},
        "agreement": {MODEL: stewart, "four_bar": four_bar},
    }
    OUT.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
