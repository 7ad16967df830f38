"""mechscrew against its peers, the careful naive loop and its own floor, in one process.

Models: chains of N = 1, 4, 16, 64 four-bars (each mounted on the crank of the previous),
the 6-UPS and 6-SPS Gough–Stewart platforms and the Delta robot (its parallelograms are
four ball joints each: the Delta with 4S parallelograms). Routes, all on the same closed
poses (random configurations near the reference closed once with ``mechscrew.close``):

* mechscrew (:func:`mechscrew_route`, idle detection included),
* MuJoCo and Pinocchio's own constraint Jacobians (``benchmarks/peers.py``),
* the careful naive loop (``benchmarks/naive.py``),
* the floor: the batched SVDs (singular values only) of the reduced blocks that
  mechscrew itself ranks.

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
import importlib.util
import io
import json
import os
import platform
import pstats
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin
from threadpoolctl import threadpool_limits

import mechscrew
import urdf_ext
from mechscrew import kinematics
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from naive import Naive  # noqa: E402
from peers import RANK_TOL, MujocoRoute, PinocchioRoute  # noqa: E402

SHARED = ROOT.parent / "shared" if (ROOT.parent / "shared").exists() else Path("/work/shared")
CORPUS_40 = SHARED / "data" / "urdfplus" / "four_bar_chains" / "four_bar_branch_6_10.urdf"
GAP_TOL = 1e-6
Z = (0.0, 0.0, 1.0)
SAMPLES = 2000
SPREAD = 0.05  # random configurations: rotations by ~0.05 rad, translations by ~0.05 L


# -- models ---------------------------------------------------------------------------------
def four_bar_chain(n: int) -> MechanismSpec:
    """N four-bars, each mounted on the crank of the previous (the first on the ground)."""
    links, joints = ["ground"], []
    base = "ground"
    for k in range(n):
        x = 5.0 * k
        o, a, b, d = (x, 0.0, 0.0), (x + 0.75, 1.299038105676658, 0.0), (x + 4.381675632008827, 2.9756215673251636,
                                                                          0.0), (x + 4.0, 0.0, 0.0)
        crank, coupler, rocker = f"crank{k}", f"coupler{k}", f"rocker{k}"
        links += [crank, coupler, rocker]
        joints += [JointSpec(f"O{k}", "revolute", base, crank, o, Z),
                   JointSpec(f"A{k}", "revolute", crank, coupler, a, Z),
                   JointSpec(f"B{k}", "revolute", coupler, rocker, b, Z),
                   JointSpec(f"D{k}", "revolute", rocker, base, d, Z)]
        base = crank
    return MechanismSpec(f"four_bar_chain_{n}", tuple(links), tuple(joints))


def _load_spec(spec: MechanismSpec, directory: Path, chords: tuple[str, ...] = ()) -> urdf_ext.ClosedLoopModel:
    path = directory / f"{spec.name}.urdf"
    path.write_text(to_urdfplus(spec, chords=chords))
    return urdf_ext.load(path)


def six_sps(directory: Path) -> tuple[urdf_ext.ClosedLoopModel, str]:
    """The 6-SPS: ``models/`` once merged, else the ``idle-models`` branch, else the 6-UPS with S for U."""
    if (ROOT / "models" / "gough_stewart_6sps.urdf").exists():
        return urdf_ext.load(ROOT / "models" / "gough_stewart_6sps.urdf"), "models/gough_stewart_6sps.urdf"
    try:
        text = subprocess.run(["git", "-C", str(ROOT), "show", "idle-models:models/gough_stewart_6sps.urdf"],
                              capture_output=True, text=True, check=True).stdout
        path = directory / "gough_stewart_6sps.urdf"
        path.write_text(text)
        return urdf_ext.load(path), "idle-models:models/gough_stewart_6sps.urdf"
    except (subprocess.CalledProcessError, OSError):
        pass
    generate = importlib.util.spec_from_file_location("_generate", ROOT / "models" / "_generate.py")
    assert generate is not None and generate.loader is not None
    module = importlib.util.module_from_spec(generate)
    generate.loader.exec_module(module)
    ups = module.gough_stewart()
    joints = tuple(replace(j, name="B" + j.name[1:], kind="spherical", axis2=None) if j.name.startswith("U") else j
                   for j in ups.joints)
    spec = MechanismSpec("gough_stewart_6sps", ups.links, joints, (module.expect(6, 5, 42, 12, 12, 6, 0),))
    return _load_spec(spec, directory), "generated here from models/_generate.py gough_stewart() (U → S)"


def delta_4s(directory: Path) -> tuple[urdf_ext.ClosedLoopModel, str]:
    """The Delta with 4S parallelograms (``models/delta.urdf`` is one), from ``idle-models`` when there."""
    if (ROOT / "models" / "delta_4s.urdf").exists():
        return urdf_ext.load(ROOT / "models" / "delta_4s.urdf"), "models/delta_4s.urdf"
    for name in ("delta_4s.urdf", "delta.urdf"):
        try:
            text = subprocess.run(["git", "-C", str(ROOT), "show", f"idle-models:models/{name}"],
                                  capture_output=True, text=True, check=True).stdout
        except (subprocess.CalledProcessError, OSError):
            continue
        path = directory / name
        path.write_text(text)
        return urdf_ext.load(path), f"idle-models:models/{name}"
    return urdf_ext.load(ROOT / "models" / "delta.urdf"), "models/delta.urdf"


def expected(model: urdf_ext.ClosedLoopModel, key: str) -> int | None:
    """A count the file declares at a regular pose (``mechscrew:expect idle=…``), if any."""
    for e in model.expectations:
        if key in e and e.get("singular", "false") == "false":
            return int(e[key])
    return None


# -- the mechscrew route ----------------------------------------------------------------------
def mechscrew_route(model: urdf_ext.ClosedLoopModel, qs: np.ndarray, close: bool) -> dict[str, np.ndarray]:
    """mechscrew on independent poses: net freedom, redundant constraints, idle, mobility per pose.

    ``mechscrew.sample`` when it exists; today's batched analysis otherwise (each pose
    closed first with ``mechscrew.close`` when ``close``).
    """
    if hasattr(mechscrew, "sample"):
        result = mechscrew.sample(model, qs, close=close)

        def get(name: str) -> np.ndarray:
            return np.asarray(result[name] if isinstance(result, dict) else getattr(result, name))

        return {k: get(k) for k in ("net_freedom", "redundant_constraints", "idle", "mobility")}
    from mechscrew._batch import Batcher  # the one private name: until mechscrew.sample lands

    if close:
        qs = np.array([mechscrew.close(model, q).q for q in qs])
    result = Batcher(model, 6, [], RANK_TOL, GAP_TOL).evaluate(qs)
    return {"net_freedom": np.asarray(result.net_freedom), "redundant_constraints":
            np.asarray(result.redundant_constraints), "idle": np.asarray(result.idle),
            "mobility": np.asarray(result.net_freedom - result.idle)}


def _svds(blocks: list[np.ndarray]) -> Callable[[], None]:
    """Batched SVDs (values only) of stacked blocks (N, r, c), blocks of one shape in one call."""
    groups: dict[tuple[int, int], list[np.ndarray]] = {}
    for m in blocks:
        if m.shape[1] and m.shape[2]:
            groups.setdefault(m.shape[1:], []).append(m)
    stacks = [np.ascontiguousarray(np.stack(ms, axis=1)) for ms in groups.values()]

    def run() -> None:
        for s in stacks:
            np.linalg.svd(s, compute_uv=False)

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
    """The floor: the batched SVDs (singular values only) of the reduced blocks mechscrew ranks.

    Today's blocks (``Batcher.reduced_blocks``) while ``mechscrew._batch`` exists, else the
    same-shaped blocks of the constraint Jacobian (:func:`constraint_blocks`). Returns the
    timed part only (the blocks are made beforehand) and which blocks were used.
    """
    try:
        from mechscrew._batch import Batcher  # the blocks of today's analysis
    except ImportError:
        return _svds(constraint_blocks(model, qs)), "constraint_blocks"
    batcher = Batcher(model, 6, [], RANK_TOL, GAP_TOL)
    jac, pred, succ = batcher.kinematics(qs)
    twists = batcher.twists(jac, pred, succ)
    blocks = batcher.reduced_blocks(twists, pred, batcher.reduced_decomposition, np.arange(batcher.tree_columns.size))
    ours = sorted(b.shape for b in constraint_blocks(model, qs[:1]))
    theirs = sorted((1, *b.shape[1:]) for b in blocks)
    if ours != theirs:
        raise SystemExit(f"{model.name}: the floor's blocks differ from the constraint Jacobian's: {theirs} vs {ours}")
    return _svds(blocks), "Batcher.reduced_blocks"


# -- measuring --------------------------------------------------------------------------------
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
        "mujoco": lambda: mj.ranks(qpos), "pinocchio": lambda: pr.ranks(qs), "naive": lambda: naive.ranks(qs),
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


def startup() -> dict[str, Any]:
    """The command line in a subprocess: wall time [s] (best of a few) and the child's CPU time [s].

    As a user runs it (BLAS threads as they come), and, for the heavy checks, once more with
    ``OPENBLAS_NUM_THREADS=1`` to separate thread contention from the work itself.
    """
    base = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    single = dict(base, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    command = [sys.executable, "-c", "import sys; from mechscrew.cli import main_entry; "
               "sys.argv[0] = 'mechscrew'; sys.exit(main_entry())"]

    def wall(args: list[str], repeat: int, timeout: float, env: dict[str, str] = base) -> dict[str, Any]:
        entry: dict[str, Any] = {"command": "mechscrew " + " ".join(args), "runs": repeat,
                                 "blas_threads": "1" if env is single else "default"}
        best, best_cpu, code = float("inf"), float("inf"), None
        for _ in range(repeat):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            try:
                done = subprocess.run(command + args, env=env, cwd=ROOT, capture_output=True, timeout=timeout)
            except subprocess.TimeoutExpired:
                return {**entry, "seconds": None, "timed_out_after": timeout}
            elapsed = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu_time = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
            best, best_cpu, code = min(best, elapsed), min(best_cpu, cpu_time), done.returncode
        return {**entry, "seconds": best, "cpu_seconds": best_cpu, "exit": code, "load_average": os.getloadavg()[0]}

    out = {"help": wall(["--help"], 5, 60), "check_four_bar": wall(["check", "models/four_bar.urdf"], 5, 60)}
    if CORPUS_40.exists():
        out["check_corpus_40_loops"] = wall(["check", str(CORPUS_40)], 1, 60)
    out["check_romeo"] = wall(["check", "romeo"], 2, 60)
    out["check_tiago_dual"] = wall(["check", "tiago_dual"], 2, 60)
    if CORPUS_40.exists():
        out["check_corpus_40_loops_one_thread"] = wall(["check", str(CORPUS_40)], 1, 60, single)
    out["check_romeo_one_thread"] = wall(["check", "romeo"], 1, 60, single)
    out["check_tiago_dual_one_thread"] = wall(["check", "tiago_dual"], 1, 60, single)
    return out


# -- reporting ---------------------------------------------------------------------------------
def _us(seconds: float) -> str:
    return f"{seconds * 1e6:,.1f}" if seconds < 1e-3 else f"{seconds * 1e6:,.0f}"


def table(document: dict[str, Any], markdown: bool) -> str:
    """The per-model figures as a markdown or a plain-text table."""
    head = ["model", "loops", "nv", "mechscrew [µs/pose]", "MuJoCo", "Pinocchio", "naive", "floor", "× MuJoCo",
            "× Pinocchio", "× naive", "÷ floor", "closure: mechscrew", "naive", "×"]
    rows = []
    for r in document["results"]:
        p, x = r["seconds_per_pose"], r["ratios"]
        rows.append([r["model"], str(r["loops"]), str(r["nv"]), _us(p["mechscrew"]), _us(p["mujoco"]),
                     _us(p["pinocchio"]), _us(p["naive"]), _us(p["floor"]), f"{x['vs_mujoco']:.2f}",
                     f"{x['vs_pinocchio']:.2f}", f"{x['vs_naive_no_closure']:.1f}", f"{x['time_vs_floor']:.2f}",
                     _us(p["mechscrew_closure"]), _us(p["naive_closure"]), f"{x['vs_naive_closure']:.1f}"])
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
        lines += ["| " + " | ".join(row) + " |" for row in rows]
    else:
        widths = [max(len(h), *(len(row[i]) for row in rows)) for i, h in enumerate(head)]
        lines = ["  ".join(h.rjust(w) if i else h.ljust(w) for i, (h, w) in enumerate(zip(head, widths, strict=True)))]
        lines += ["  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(row, widths, strict=True)))
                  for row in rows]
    samples = [r for r in document["results"] if "sample" in r]
    if samples:
        lines.append("")
        if markdown:
            lines += ["| `sample`, 2,000 random configurations | mechscrew [µs/sample] | naive [µs/sample] | × naive |",
                      "|---|---:|---:|---:|"]
        for r in samples:
            s = r["sample"]
            cells = [r["model"], _us(s["mechscrew_seconds_per_sample"]), _us(s["naive_seconds_per_sample"]),
                     f"{s['vs_naive']:.1f}"]
            lines.append("| " + " | ".join(cells) + " |" if markdown else
                         f"sample {cells[0]:<24} mechscrew {cells[1]:>9} µs  naive {cells[2]:>9} µs  × {cells[3]}")
    start = document.get("startup", {})
    if start:
        lines.append("")
        if markdown:
            lines += ["| command | BLAS threads | wall time [s] | CPU time [s] |", "|---|---|---:|---:|"]
        for entry in start.values():
            if entry.get("seconds") is None:
                seconds, cpu_time = f"over {entry['timed_out_after']:.0f}", "–"
            else:
                seconds, cpu_time = f"{entry['seconds']:.2f}", f"{entry['cpu_seconds']:.2f}"
            threads = entry.get("blas_threads", "default")
            lines.append(f"| `{entry['command']}` | {threads} | {seconds} | {cpu_time} |" if markdown else
                         f"{entry['command']:<72} threads {threads:<7} wall {seconds:>8}  cpu {cpu_time:>6}")
    return "\n".join(lines)


def evaluate_targets(runs: list[dict[str, Any]], start: dict[str, Any]) -> tuple[dict[str, Any], dict[str, bool]]:
    chains = sorted((r["loops"], r["seconds_per_pose"]["mechscrew"]) for r in runs
                    if r["model"].startswith("four_bar_chain_"))
    exponent = float(np.polyfit(np.log([n for n, _ in chains]), np.log([c for _, c in chains]), 1)[0])
    samples = [r for r in runs if "sample" in r]
    targets: dict[str, Any] = {
        "vs_mujoco_min": min(r["ratios"]["vs_mujoco"] for r in runs),
        "vs_pinocchio_min": min(r["ratios"]["vs_pinocchio"] for r in runs),
        "time_vs_floor_max": max(r["ratios"]["time_vs_floor"] for r in runs),
        "vs_naive_no_closure_min": min(r["ratios"]["vs_naive_no_closure"] for r in runs),
        "vs_naive_closure_min": min(r["ratios"]["vs_naive_closure"] for r in runs),
        "sample_vs_naive_min": min((r["sample"]["vs_naive"] for r in samples), default=None),
        "chain_cost_exponent": exponent,
        "chain_cost_64_over_1": chains[-1][1] / chains[0][1],
    }

    def seconds(key: str) -> float:
        entry = start.get(key)
        if entry is None:
            return float("nan")
        return float("inf") if entry.get("seconds") is None else float(entry["seconds"])

    met = {
        "≥ 1.5× MuJoCo on every model (idle included)": targets["vs_mujoco_min"] >= 1.5,
        "≥ 1.5× Pinocchio on every model (idle included)": targets["vs_pinocchio_min"] >= 1.5,
        "within 2× of the floor": targets["time_vs_floor_max"] <= 2,
        "≥ 10× naive without closure": targets["vs_naive_no_closure_min"] >= 10,
        "≥ 5× naive with closure": targets["vs_naive_closure_min"] >= 5,
        "sample ≥ 10× naive on 6-SPS and Delta-4S": targets["sample_vs_naive_min"] is not None
        and targets["sample_vs_naive_min"] >= 10,
        "per-sample cost linear in loops": exponent <= 1.05,
    }
    if start:
        targets["startup_seconds"] = {k: v.get("seconds") for k, v in start.items()}
        met["mechscrew --help under 0.3 s"] = seconds("help") < 0.3
        met["check of a bundled model under 0.6 s"] = seconds("check_four_bar") < 0.6
        met["check of the 40-loop corpus chain, romeo, tiago_dual each under 5 s"] = all(
            seconds(k) < 5 for k in ("check_corpus_40_loops", "check_romeo", "check_tiago_dual"))
    return targets, met


def stages(model: urdf_ext.ClosedLoopModel, qs: np.ndarray, repeat: int = 5) -> dict[str, float]:
    """CPU time of each stage of today's batched analysis [s per pose] (construction: per call)."""
    from mechscrew._batch import Batcher  # today's stages, to say where the route's time goes
    from mechscrew.decompose import rank_matrices

    n = len(qs)
    tree, data = model.tree, kinematics.workspace(model)
    out: dict[str, float] = {}
    t, batcher = cpu(lambda: Batcher(model, 6, [], RANK_TOL, GAP_TOL), repeat)
    out["construction (per call, not per pose)"] = t
    t, (jac, pred, succ) = cpu(lambda: batcher.kinematics(qs), repeat)
    out["kinematics (Pinocchio loop + placements)"] = t / n
    t, _ = cpu(lambda: [pin.computeJointJacobians(tree, data, q) for q in qs], repeat)
    out["  of which computeJointJacobians alone"] = t / n
    t, twists = cpu(lambda: batcher.twists(jac, pred, succ), repeat)
    out["twists"] = t / n
    columns = np.arange(batcher.tree_columns.size)
    t, blocks = cpu(lambda: batcher.reduced_blocks(twists, pred, batcher.reduced_decomposition, columns), repeat)
    out["reduced blocks"] = t / n
    t, _ = cpu(lambda: rank_matrices(blocks, n, RANK_TOL, GAP_TOL), repeat)
    out["rank (grouping + batched SVD + decision)"] = t / n
    out["  of which the SVDs (the floor)"] = cpu(floor_route(model, qs)[0], repeat)[0] / n
    t, _ = cpu(lambda: batcher.idle_counts(twists, batcher.actuated), repeat)
    out["idle"] = t / n
    t, _ = cpu(lambda: batcher.residuals(pred, succ), repeat)
    out["closure residuals"] = t / n
    t, _ = cpu(lambda: mechscrew_route(model, qs, close=False), repeat)
    out["whole route (per pose, construction included)"] = t / n
    return out


def profile() -> None:
    """Where the mechscrew route's time goes: stage by stage, then cProfile (6-UPS, 64-loop chain)."""
    with tempfile.TemporaryDirectory() as scratch, threadpool_limits(1):
        cases = [("gough_stewart_6ups", urdf_ext.load(ROOT / "models" / "gough_stewart_6ups.urdf"), 400),
                 ("four_bar_chain_64", _load_spec(four_bar_chain(64), Path(scratch), _chords(64)), 200)]
        for name, model, n in cases:
            qs = closed_poses(model, n, seed=1)
            mechscrew_route(model, qs[:2], close=False)  # warm caches
            print(f"== {name}: {n} poses, CPU time per pose [µs]")
            if not hasattr(mechscrew, "sample"):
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


def _chords(n: int) -> tuple[str, ...]:
    return tuple(f"B{k}" for k in range(n))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", action="store_true", help="print the README table of the last results")
    parser.add_argument("--profile", action="store_true", help="profile the mechscrew route (6-UPS, 64 loops)")
    parser.add_argument("--no-startup", action="store_true", help="skip the command-line start-up times")
    args = parser.parse_args(argv)
    results_path = HERE / "results.json"
    if args.markdown:
        print(table(json.loads(results_path.read_text()), markdown=True))
        return 0
    if args.profile:
        profile()
        return 0
    wall_start = time.perf_counter()
    runs = []
    with tempfile.TemporaryDirectory() as scratch, threadpool_limits(1):
        directory = Path(scratch)
        sps, sps_source = six_sps(directory)
        delta, delta_source = delta_4s(directory)
        cases: list[tuple[str, urdf_ext.ClosedLoopModel, str, int, int, int]] = []
        for n, poses, closure in ((1, 400, 40), (4, 400, 40), (16, 400, 20), (64, 200, 6)):
            cases.append((f"four_bar_chain_{n}", _load_spec(four_bar_chain(n), directory, _chords(n)),
                          "benchmarks/run.py four_bar_chain", poses, closure, 0))
        cases += [
            ("gough_stewart_6ups", urdf_ext.load(ROOT / "models" / "gough_stewart_6ups.urdf"),
             "models/gough_stewart_6ups.urdf", 400, 40, 0),
            ("gough_stewart_6sps", sps, sps_source, 400, 40, SAMPLES),
            ("delta_4s", delta, delta_source, 400, 40, SAMPLES),
        ]
        for name, model, source, poses, closure, n_sample in cases:
            result = measure(name, model, source, poses, closure, n_sample)
            runs.append(result)
            p, x = result["seconds_per_pose"], result["ratios"]
            idle = result["answers"]
            note = "" if idle["idle_expected"] is None or idle["idle"] == [idle["idle_expected"]] else \
                f"  IDLE WRONG: {idle['idle']} (file expects {idle['idle_expected']})"
            print(f"{name:<20} mechscrew {_us(p['mechscrew']):>8} µs  MuJoCo ×{x['vs_mujoco']:.2f}  "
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
        "mechscrew_route": "mechscrew.sample" if hasattr(mechscrew, "sample") else "mechscrew._batch.Batcher",
        "routes": {
            "mechscrew": "mechscrew_route(model, qs, close): mechscrew.sample when it exists, else "
                         "Batcher(model, 6, [], 1e-8, 1e-6).evaluate(qs) (construction included, idle included)",
            "mujoco": "MJCF written from the Pinocchio tree (benchmarks/peers.py); mj_forward, equality rows of the "
                      "dense efc_J, one SVD per pose; a spherical loop is one connect, a revolute loop two connects "
                      "on its axis (6 rows, 5 constraints)",
            "pinocchio": "RigidConstraintModel per loop (CONTACT_3D for spherical, else CONTACT_6D with the "
                         "constrained rows selected), computeJointJacobians, getConstraintsJacobian, one SVD per pose",
            "naive": "benchmarks/naive.py: per pose computeJointJacobians, cached loop-frame joints, M_N assembled "
                     "with whole-array operations, one numpy.linalg.svd; closure by Gauss-Newton with the analytic "
                     "loop Jacobian",
            "floor": "batched SVDs (singular values only) of the reduced blocks mechscrew ranks "
                     "(Batcher.reduced_blocks)",
        },
        "answers_checked": "net freedom and redundant constraints equal pose by pose across every route (the run "
                           "stops otherwise)",
        "idle_mismatches": {r["model"]: {"reported": r["answers"]["idle"], "expected": r["answers"]["idle_expected"]}
                            for r in runs if r["answers"]["idle_expected"] is not None
                            and r["answers"]["idle"] != [r["answers"]["idle_expected"]]},
        "results": runs, "startup": start, "targets": targets, "met": met,
        "run_seconds": time.perf_counter() - wall_start,
    }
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
