"""mechscrew against its peers, the careful naive loop and its own floor, in one process.

Models: chains of N = 1, 4, 16, 64 four-bars (each mounted on the crank of the previous),
the 6-UPS and 6-SPS Gough–Stewart platforms and the Delta robot (its parallelograms are
four ball joints each: the Delta with 4S parallelograms). Routes, all on the same closed
poses (random configurations near the reference closed once with ``mechscrew.close``):

* mechscrew (:func:`mechscrew_route`, idle detection included),
* MuJoCo and Pinocchio's own constraint Jacobians (``benchmarks/peers.py``),
* the careful naive loop (``benchmarks/naive.py``),
* the floor: the batched Gram eigenvalues (the cheapest exact singular values) of the
  reduced blocks that mechscrew itself ranks.

With closure, mechscrew and the naive loop start from the same unclosed guesses. The
``sample`` measurement analyses 2,000 random configurations near neutral, not closed,
on the 6-SPS and the Delta. Every route's net freedom and redundant constraints are
checked equal pose by pose; a disagreement stops the run. Times are CPU time per pose
(``time.process_time``), best of a few repeats, BLAS limited to one thread. Start-up is
the wall time of ``mechscrew --help`` and ``mechscrew check`` in a subprocess.

Run: ``nice python benchmarks/run.py`` (about four minutes on two cores) writes
``benchmarks/results.json``; ``--markdown`` prints the README table of the last results;
``--profile`` profiles the mechscrew route on the 6-UPS and the 64-loop chain.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import os
import platform
import pstats
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin
from threadpoolctl import threadpool_limits

import mechscrew
import urdf_ext
from mechscrew import kinematics

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from mechanisms import chords, delta_4s, expected, four_bar_chain, load_spec, six_sps  # noqa: E402
from naive import Naive  # noqa: E402
from peers import MujocoRoute, PinocchioRoute  # noqa: E402
from report import evaluate_targets, table, us  # noqa: E402
from startup import startup  # noqa: E402

GAP_TOL = 1e-6
SAMPLES = 2000
SPREAD = 0.05  # random configurations: rotations by ~0.05 rad, translations by ~0.05 L


# -- the mechscrew route ----------------------------------------------------------------------
def mechscrew_route(model: urdf_ext.ClosedLoopModel, qs: np.ndarray, close: bool) -> dict[str, np.ndarray]:
    """mechscrew on independent poses (``mechscrew.analysis.sample``, idle detection included): net freedom,
    redundant constraints, idle, mobility per pose."""
    result = mechscrew.sample(model, qs, close=close)
    return {k: np.asarray(getattr(result, k)) for k in ("net_freedom", "redundant_constraints", "idle", "mobility")}


def _svds(blocks: list[np.ndarray]) -> Callable[[], None]:
    """The cheapest exact spectrum of stacked blocks (N, r, c), blocks of one shape in one call: the
    eigenvalues of their Gram matrices (products included), what mechscrew's ranks cost on
    well-conditioned blocks (``mechscrew.davies.rank.singular_values``)."""
    groups: dict[tuple[int, int], list[np.ndarray]] = {}
    for m in blocks:
        if m.shape[1] and m.shape[2]:
            groups.setdefault(m.shape[1:], []).append(m)
    stacks = [np.ascontiguousarray(np.stack(ms, axis=1)) for ms in groups.values()]

    def run() -> None:
        for s in stacks:
            t = np.swapaxes(s, -1, -2)
            np.linalg.eigvalsh(s @ t if s.shape[-2] <= s.shape[-1] else t @ s)

    return run


def constraint_blocks(model: urdf_ext.ClosedLoopModel, qs: np.ndarray) -> list[np.ndarray]:
    """The loop-closure constraint Jacobian split into independent blocks, (N, rows, freedoms) each.

    Loops that share no tree freedom are independent (connected components of the
    loop–freedom incidence); freedoms in no loop are left out. These are the matrices
    mechscrew's reduced network ranks, made here from Pinocchio's constraint Jacobian.
    """
    route = PinocchioRoute(model)
    jacobians = np.array([_pinocchio_jacobian(route, q) for q in qs])  # (N, rows, nv)
    incidence = np.abs(Naive(model, 1.0).weights) > 0  # (l, nv)
    rows_of = np.cumsum([0, *route.row_counts])
    label = list(range(len(model.loops)))

    def find(i: int) -> int:
        while label[i] != i:
            label[i] = label[label[i]]
            i = label[i]
        return i

    for column in incidence.T:
        loops = np.flatnonzero(column)
        for other in loops[1:]:
            label[find(int(other))] = find(int(loops[0]))
    blocks = []
    for root in sorted({find(i) for i in range(len(model.loops))}):
        members = [i for i in range(len(model.loops)) if find(i) == root]
        rows = np.concatenate([np.arange(rows_of[i], rows_of[i + 1]) for i in members])
        columns = np.flatnonzero(incidence[members].any(axis=0))
        blocks.append(jacobians[:, rows][:, :, columns])
    return blocks


def _pinocchio_jacobian(route: PinocchioRoute, q: np.ndarray) -> np.ndarray:
    tree = route.model.tree
    pin.computeJointJacobians(tree, route.data, q)
    jac = pin.getConstraintsJacobian(tree, route.data, route.constraints, route.datas)
    return np.asarray(jac if route.identity else route.selection @ jac)


def floor_route(model: urdf_ext.ClosedLoopModel, qs: np.ndarray) -> tuple[Callable[[], None], str]:
    """The floor: the batched Gram eigenvalues of the reduced blocks mechscrew ranks.

    The blocks are the pipeline's own (``ReducedNetwork.blocks``), made beforehand; only the
    SVDs are timed. Where the pipeline has no reduced network, the same-shaped blocks of
    Pinocchio's constraint Jacobian (:func:`constraint_blocks`).
    """
    pipeline = mechscrew.Pipeline(model)
    if pipeline.reduced is None:
        return _svds(constraint_blocks(model, qs)), "constraint_blocks"
    js = kinematics.screws(model, qs)
    blocks = pipeline.reduced.blocks(pipeline.scaled(js), js.predecessor_frames, pipeline.length, pipeline.centre)
    return _svds(blocks), "ReducedNetwork.blocks"


def cpu(function: Callable[[], Any], repeat: int = 3) -> tuple[float, Any]:
    """Best CPU time of ``repeat`` runs [s] and the last result."""
    best, out = float("inf"), None
    for _ in range(repeat):
        start = time.process_time()
        out = function()
        best = min(best, time.process_time() - start)
    return best, out


def random_poses(model: urdf_ext.ClosedLoopModel, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([kinematics.perturb(model, model.q_ref, rng, SPREAD) for _ in range(n)])


def closed_poses(model: urdf_ext.ClosedLoopModel, n: int, seed: int) -> np.ndarray:
    return np.array([mechscrew.close(model, q).q for q in random_poses(model, n, seed)])


def agree(name: str, what: str, answers: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
    """Stop the run unless every route gives the same (net freedom, redundant) at every pose."""
    reference_name, (net, redundant) = next(iter(answers.items()))
    for route, (n, r) in answers.items():
        if not (np.array_equal(net, n) and np.array_equal(redundant, r)):
            bad = np.flatnonzero((net != n) | (redundant != r))
            raise SystemExit(f"ANSWERS DISAGREE on {name} ({what}): {route} vs {reference_name} at poses "
                             f"{bad[:10].tolist()}: net freedom {n[bad[:5]].tolist()} vs {net[bad[:5]].tolist()}, "
                             f"redundant {r[bad[:5]].tolist()} vs {redundant[bad[:5]].tolist()}")


def values(a: np.ndarray) -> list[int]:
    return sorted({int(x) for x in a})


def measure(name: str, model: urdf_ext.ClosedLoopModel, source: str, n_poses: int, n_closure: int,
            n_sample: int) -> dict[str, Any]:
    """Every route on one model; per-pose CPU times [s] and the answers."""
    setup_start = time.process_time()
    qs = closed_poses(model, n_poses, seed=1)
    guesses = random_poses(model, n_closure, seed=2)
    length = kinematics.characteristic_length(model)
    naive = Naive(model, length)
    mj, pr = MujocoRoute(model), PinocchioRoute(model)
    floor, floor_source = floor_route(model, qs)
    setup = time.process_time() - setup_start
    repeat = 5 if model.tree.nv < 100 else 3
    qpos = mj.prepare(qs)
    routes: dict[str, Callable[[], Any]] = {
        "mechscrew": lambda: mechscrew_route(model, qs, close=False),
        "mechscrew_one_pose_call": lambda: mechscrew_route(model, qs[:1], close=False),
        "mujoco": lambda: mj.ranks(qpos), "mujoco_forward": lambda: mj.ranks_forward(qpos),
        "pinocchio": lambda: pr.ranks(qs), "naive": lambda: naive.ranks(qs),
        "floor": floor,
    }
    # Repeats interleaved, so that every route sees the same machine load; the best of each is kept.
    best = dict.fromkeys(routes, float("inf"))
    outputs: dict[str, Any] = {}
    for _ in range(repeat):
        for key, function in routes.items():
            t, outputs[key] = cpu(function, 1)
            best[key] = min(best[key], t)
    per: dict[str, float] = {k: v if k == "mechscrew_one_pose_call" else v / n_poses for k, v in best.items()}
    ms, mj_rank, pin_rank, nv_answers = outputs["mechscrew"], outputs["mujoco"], outputs["pinocchio"], outputs["naive"]
    agree(name, "closed poses", {
        "mechscrew": (ms["net_freedom"], ms["redundant_constraints"]),
        "mujoco": (mj.nv - mj_rank, mj.rows - mj_rank),
        "mujoco_forward": (mj.nv - outputs["mujoco_forward"], mj.rows - outputs["mujoco_forward"]),
        "pinocchio": (pr.nv - pin_rank, pr.rows - pin_rank),
        "naive": nv_answers,
    })
    t, ms_closed = cpu(lambda: mechscrew_route(model, guesses, close=True), 2)
    per["mechscrew_closure"] = t / n_closure
    t, nv_closed = cpu(lambda: naive.ranks(np.array([naive.close(q) for q in guesses])), 2)
    per["naive_closure"] = t / n_closure
    agree(name, "with closure", {"mechscrew": (ms_closed["net_freedom"], ms_closed["redundant_constraints"]),
                                 "naive": nv_closed})
    result: dict[str, Any] = {
        "model": name, "source": source, "loops": len(model.loops), "nv": int(model.tree.nv),
        "freedoms": int(naive.n_free), "constraint_rows": int(pr.rows), "poses": n_poses,
        "closure_poses": n_closure, "setup_seconds": setup, "floor_blocks": floor_source,
        "answers": {"net_freedom": values(ms["net_freedom"]), "redundant_constraints":
                    values(ms["redundant_constraints"]), "idle": values(ms["idle"]),
                    "mobility": values(ms["mobility"]), "idle_expected": expected(model, "idle"),
                    "mobility_expected": expected(model, "mobility")},
        "seconds_per_pose": per,
        "ratios": {
            "vs_mujoco": per["mujoco"] / per["mechscrew"],
            "vs_mujoco_forward": per["mujoco_forward"] / per["mechscrew"],
            "vs_pinocchio": per["pinocchio"] / per["mechscrew"],
            "vs_naive_no_closure": per["naive"] / per["mechscrew"],
            "vs_naive_closure": per["naive_closure"] / per["mechscrew_closure"],
            "time_vs_floor": per["mechscrew"] / per["floor"],
        },
    }
    if n_sample:
        samples = random_poses(model, n_sample, seed=3)
        t, ms_sample = cpu(lambda: mechscrew_route(model, samples, close=False), 1)
        t_naive, nv_sample = cpu(lambda: naive.ranks(samples), 1)
        agree(name, "sample", {"mechscrew": (ms_sample["net_freedom"], ms_sample["redundant_constraints"]),
                               "naive": nv_sample})
        result["sample"] = {"configurations": n_sample, "mechscrew_seconds_per_sample": t / n_sample,
                            "naive_seconds_per_sample": t_naive / n_sample, "vs_naive": t_naive / t,
                            "idle": values(ms_sample["idle"]), "mobility": values(ms_sample["mobility"])}
    return result


def stages(model: urdf_ext.ClosedLoopModel, qs: np.ndarray, repeat: int = 5) -> dict[str, float]:
    """CPU time of each stage of the pipeline [s per pose] (construction: per model, then cached)."""
    n = len(qs)
    tree, data = model.tree, kinematics.workspace(model)
    out: dict[str, float] = {}
    t, pipeline = cpu(lambda: mechscrew.Pipeline(model), repeat)
    out["construction (per model, not per pose)"] = t
    t, js = cpu(lambda: kinematics.screws(model, qs), repeat)
    out["kinematics (Pinocchio loop + placements)"] = t / n
    t, _ = cpu(lambda: [pin.computeJointJacobians(tree, data, q) for q in qs], repeat)
    out["  of which computeJointJacobians alone"] = t / n
    t, twists = cpu(lambda: pipeline.scaled(js), repeat)
    out["twists (centroid, units)"] = t / n
    if pipeline.reduced is not None:
        t, _ = cpu(lambda: pipeline.reduced.blocks(twists, js.predecessor_frames, pipeline.length, pipeline.centre),
                   repeat)
        out["reduced blocks"] = t / n
        t, _ = cpu(lambda: pipeline.reduced.ranks(twists, js.predecessor_frames, pipeline.length, pipeline.centre,
                                                  pipeline.thresholds), repeat)
        out["ranks (blocks, elimination, SVDs)"] = t / n
    out["  the floor (Gram eigenvalues of the blocks)"] = cpu(floor_route(model, qs)[0], repeat)[0] / n
    t, _ = cpu(lambda: pipeline.idle.counts(twists), repeat)
    out["idle"] = t / n
    t, _ = cpu(lambda: kinematics.loop_errors(model, js), repeat)
    out["closure residuals"] = t / n
    t, _ = cpu(lambda: mechscrew_route(model, qs, close=False), repeat)
    out["whole route (per pose)"] = t / n
    return out


def profile() -> None:
    """Where the mechscrew route's time goes: stage by stage, then cProfile (6-UPS, 64-loop chain)."""
    with tempfile.TemporaryDirectory() as scratch, threadpool_limits(1):
        cases = [("gough_stewart_6ups", urdf_ext.load(ROOT / "models" / "gough_stewart_6ups.urdf"), 400),
                 ("four_bar_chain_64", load_spec(four_bar_chain(64), Path(scratch), chords(64)), 200)]
        for name, model, n in cases:
            qs = closed_poses(model, n, seed=1)
            mechscrew_route(model, qs[:2], close=False)  # warm caches
            print(f"== {name}: {n} poses, CPU time per pose [µs]")
            for stage, seconds in stages(model, qs).items():
                print(f"  {stage:<48} {seconds * 1e6:>10,.1f}")
            profiler = cProfile.Profile()
            profiler.enable()
            mechscrew_route(model, qs, close=False)
            profiler.disable()
            stream = io.StringIO()
            stats = pstats.Stats(profiler, stream=stream)
            stats.sort_stats("tottime").print_stats(20)
            stats.sort_stats("cumulative").print_stats(25)
            print(stream.getvalue())


def _summary(record: dict[str, Any]) -> dict[str, Any]:
    """The headline figures of a fuzz or big-model record (its long lists left in its own file)."""
    keep = ("inputs", "seed", "exit_0", "exit_1", "exit_2_one_line", "unclean", "slowest_case_s", "commit", "date")
    if "inputs" in record:
        return {k: record[k] for k in keep if k in record}
    if "cases" in record:  # the page's figures (benchmarks/view_speed.py)
        return {"cases": record["cases"], "targets": record.get("targets", {})}
    if "by_stage_us" in record:  # what a map's pose costs (benchmarks/map_profile.py)
        return {k: record[k] for k in ("grid", "us_per_pose", "by_kind_us", "by_stage_us", "floor_us", "when")}
    if "speed_up" in record:  # workspace maps (benchmarks/workspace_map.py)
        return {"grid": record["grid"], "speed_up": record["speed_up"],
                "start_up_seconds": record.get("start_up_seconds"), "when": record.get("when"),
                "runs": {name: {k: r.get(k) for k in ("seconds", "all_seconds", "poses", "us_per_pose", "peak_mb",
                                                      "workers_peak_mb")} for name, r in record["runs"].items()}}
    runs = record.get("after", record.get("runs", []))
    return {"runs": [{k: r.get(k) for k in ("case", "wall_s", "cpu_s", "peak_rss_mb", "exit")} for r in runs
                     if isinstance(r, dict)]}


def others() -> dict[str, Any]:
    """The headline figures of the project's other benchmark files, by key."""
    out = {}
    for key, name in (("fuzz", "fuzz_results.json"), ("big_models", "big_results.json"),
                      ("view", "view_results.json"), ("workspace_map", "map_results.json"),
                      ("map_profile", "map_profile.json")):
        other = HERE / name
        if other.exists():
            out[key] = {"file": f"benchmarks/{name}", **_summary(json.loads(other.read_text()))}
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", action="store_true", help="print the README table of the last results")
    parser.add_argument("--profile", action="store_true", help="profile the mechscrew route (6-UPS, 64 loops)")
    parser.add_argument("--others", action="store_true", help="only refresh the other benchmarks' figures kept in "
                        "results.json (fuzz, big models, page, workspace maps)")
    parser.add_argument("--no-startup", action="store_true", help="skip the command-line start-up times")
    args = parser.parse_args(argv)
    results_path = HERE / "results.json"
    if args.markdown:
        print(table(json.loads(results_path.read_text()), markdown=True))
        return 0
    if args.profile:
        profile()
        return 0
    if args.others:
        document = json.loads(results_path.read_text())
        document.update(others())
        results_path.write_text(json.dumps(document, indent=2, ensure_ascii=False) + "\n")
        return 0
    wall_start = time.perf_counter()
    runs = []
    with tempfile.TemporaryDirectory() as scratch, threadpool_limits(1):
        directory = Path(scratch)
        sps, sps_source = six_sps(directory)
        delta, delta_source = delta_4s(directory)
        cases: list[tuple[str, urdf_ext.ClosedLoopModel, str, int, int, int]] = []
        for n, poses, closure in ((1, 400, 200), (4, 400, 200), (16, 400, 100), (64, 200, 20)):
            cases.append((f"four_bar_chain_{n}", load_spec(four_bar_chain(n), directory, chords(n)),
                          "benchmarks/run.py four_bar_chain", poses, closure, 0))
        cases += [
            ("gough_stewart_6ups", urdf_ext.load(ROOT / "models" / "gough_stewart_6ups.urdf"),
             "models/gough_stewart_6ups.urdf", 400, 200, 0),
            ("gough_stewart_6sps", sps, sps_source, 400, 200, SAMPLES),
            ("delta_4s", delta, delta_source, 400, 200, SAMPLES),
        ]
        for name, model, source, poses, closure, n_sample in cases:
            result = measure(name, model, source, poses, closure, n_sample)
            runs.append(result)
            p, x = result["seconds_per_pose"], result["ratios"]
            idle = result["answers"]
            note = "" if idle["idle_expected"] is None or idle["idle"] == [idle["idle_expected"]] else \
                f"  IDLE WRONG: {idle['idle']} (file expects {idle['idle_expected']})"
            print(f"{name:<20} mechscrew {us(p['mechscrew']):>8} µs  MuJoCo ×{x['vs_mujoco']:.2f}  "
                  f"Pinocchio ×{x['vs_pinocchio']:.2f}  naive ×{x['vs_naive_no_closure']:.1f}  "
                  f"÷floor {x['time_vs_floor']:.2f}  closure ×{x['vs_naive_closure']:.1f}{note}", flush=True)
    start = {} if args.no_startup else startup()
    targets, met = evaluate_targets(runs, start)
    document = {
        "schema": "mechscrew.benchmark/2",
        "date": time.strftime("%Y-%m-%d"),
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(), "python": sys.version.split()[0],
                    "numpy": np.__version__, "pinocchio": pin.__version__, "mujoco": mujoco.__version__,
                    "blas_threads": 1, "load_average": list(os.getloadavg())},
        "method": "CPU time per pose (time.process_time), best of 3–5 repeats, BLAS one thread, one process; "
                  "the same closed poses for every route; start-up is subprocess wall time",
        "mechscrew_route": "mechscrew.analysis.sample",
        "routes": {
            "mechscrew": "mechscrew_route(model, qs, close): mechscrew.analysis.sample(model, qs, close=close) (idle "
                         "included; the model's pipeline is made once and cached, as for any user)",
            "mujoco": "MJCF written from the Pinocchio tree (benchmarks/peers.py); the lean route: mj_kinematics, "
                      "mj_comPos, mj_makeConstraint, equality rows of the dense efc_J, one SVD per pose; a spherical "
                      "loop is one connect, a revolute loop two connects on its axis (6 rows, 5 constraints)",
            "mujoco_forward": "the same with mj_forward in place of the three calls (inertia, actuation and the "
                              "constraint solve included): a second line, not the peer",
            "pinocchio": "RigidConstraintModel per loop (CONTACT_3D for spherical, else CONTACT_6D with the "
                         "constrained rows selected), computeJointJacobians, getConstraintsJacobian, one SVD per pose",
            "naive": "benchmarks/naive.py: per pose computeJointJacobians, cached loop-frame joints, M_N assembled "
                     "with whole-array operations, one numpy.linalg.svd; closure by Gauss-Newton with the analytic "
                     "loop Jacobian",
            "floor": "batched eigenvalues of the Gram matrices (products included) of the reduced blocks "
                     "mechscrew ranks (ReducedNetwork.blocks; mechscrew itself eliminates each loop's own columns "
                     "first): the cheapest exact singular values, mechscrew's own rank route on well-conditioned "
                     "blocks",
        },
        "answers_checked": "net freedom and redundant constraints equal pose by pose across every route (the run "
                           "stops otherwise)",
        "idle_mismatches": {r["model"]: {"reported": r["answers"]["idle"], "expected": r["answers"]["idle_expected"]}
                            for r in runs if r["answers"]["idle_expected"] is not None
                            and r["answers"]["idle"] != [r["answers"]["idle_expected"]]},
        "results": runs, "startup": start, "targets": targets, "met": met,
        "run_seconds": time.perf_counter() - wall_start,
    }
    # The other measurements of the project, kept beside these: the fuzzer's outcome counts
    # (tests/fuzz, run with its own budget), the big-model runs (benchmarks/big_trees.py), the
    # page's (benchmarks/view_speed.py) and the workspace maps' (benchmarks/workspace_map.py,
    # benchmarks/map_profile.py).
    document.update(others())
    print()
    print(table(document, markdown=False))
    print(f"\nchain cost exponent (per-pose time ∝ N^k): k = {targets['chain_cost_exponent']:.2f}")
    for what, ok in met.items():
        print(f"  {'met   ' if ok else 'MISSED'} {what}")
    if args.no_startup and results_path.exists():
        document["startup"] = json.loads(results_path.read_text()).get("startup", {})
        document["startup_note"] = "start-up not re-measured in this run (--no-startup): previous figures"
    results_path.write_text(json.dumps(document, indent=2, ensure_ascii=False) + "\n")
    print(f"\n{time.perf_counter() - wall_start:.0f} s")
    return 0 if all(met.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
