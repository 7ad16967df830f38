"""Sweep speed against the naive approach and against the linear-algebra floor, in one run.

For the 6-UPS platform, the Delta robot and chains of N = 1, 4, 16, 64 four-bars (each
mounted on the crank of the previous one, like the URDF+ four-bar chains of the shared
corpus, which are measured too), this script measures

(a) ``mechscrew.sweep`` throughput without closure (the samples given closed) and with
    closure (continuation, one driven joint held),
(b) the same work done the naive way a user would write it: a Python loop per sample
    with Pinocchio Jacobians, M_N assembled joint by joint, ``numpy.linalg.matrix_rank``
    of M_N and of M_N with the driven joint locked, and, with closure,
    ``scipy.optimize.least_squares`` on the loop residuals with a finite-difference
    Jacobian,
(c) the floor: one batched SVD (singular values only) of the stacked M_N matrices,

prints configurations per second and the ratios, and writes them to
``benchmarks/results.json`` (the previous run's figures are printed alongside).

Run: ``python benchmarks/run.py`` (about two minutes on two cores).
"""

from __future__ import annotations

import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import scipy.optimize

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew._batch import Batcher
from mechscrew.graph import coupling_graph
from urdf_ext.writer import JointSpec, MechanismSpec, to_urdfplus

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
CORPUS = ROOT.parent / "shared" / "data" / "urdfplus" / "four_bar_chains"
Z = (0.0, 0.0, 1.0)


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


def _load_spec(spec: MechanismSpec, directory: Path) -> urdf_ext.ClosedLoopModel:
    path = directory / f"{spec.name}.urdf"
    path.write_text(to_urdfplus(spec, chords=tuple(j.name for j in spec.joints if j.name.startswith("B"))))
    return urdf_ext.load(path)


def _best(function: Any, repeat: int = 3) -> float:
    """Best wall time of ``repeat`` runs [s]."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


class Naive:
    """What a user would write: per sample, Jacobians, M_N joint by joint, matrix_rank."""

    def __init__(self, model: urdf_ext.ClosedLoopModel, locked_freedom: int) -> None:
        self.model = model
        self.graph = coupling_graph(model)
        self.data = model.tree.createData()
        self.locked = locked_freedom

    def ranks(self, q: np.ndarray) -> tuple[int, int]:
        model, tree, data = self.model, self.model.tree, self.data
        jac = pin.computeJointJacobians(tree, data, q)
        pin.updateFramePlacements(tree, data)
        columns, edges = [], []
        for e, tj in enumerate(model.tree_joints):
            for j in tj.joints:
                joint = tree.joints[j]
                for c in range(joint.idx_v, joint.idx_v + joint.nv):
                    columns.append(np.concatenate([jac[3:, c], jac[:3, c]]))
                    edges.append(e)
        for i, loop in enumerate(model.loops):
            frame = data.oMf[tree.getFrameId(loop.predecessor, pin.FrameType.BODY)].homogeneous @ \
                loop.predecessor_frame
            local = loop.local_freedoms
            for c in range(local.shape[1]):
                w = frame[:3, :3] @ local[:3, c]
                v = frame[:3, :3] @ local[3:, c] + np.cross(frame[:3, 3], w)
                columns.append(np.concatenate([w, v]))
                edges.append(len(model.tree_joints) + i)
        length = kinematics.characteristic_length(model)
        m_d = np.array(columns).T
        m_d[3:] /= length
        rows = []
        for c in range(self.graph.n_loops):
            block = np.zeros((6, m_d.shape[1]))
            for f, e in enumerate(edges):
                block[:, f] = self.graph.circuit[c, e] * m_d[:, f]
            rows.append(block)
        m_n = np.vstack(rows)
        locked = np.delete(m_n, self.locked, axis=1)
        return int(np.linalg.matrix_rank(m_n)), int(np.linalg.matrix_rank(locked))

    def close(self, q_guess: np.ndarray, joint: str, value: float) -> np.ndarray:
        model = self.model
        q0 = kinematics.set_joint_values(model, q_guess, {joint: value})
        held = kinematics.velocity_indices(model, [joint])[0]
        free = [i for i in range(model.tree.nv) if i != held]

        def residual(x: np.ndarray) -> np.ndarray:
            dv = np.zeros(model.tree.nv)
            dv[free] = x
            return kinematics.loop_residuals(model, kinematics.integrate(model, q0, dv)).residual

        solution = scipy.optimize.least_squares(residual, np.zeros(len(free)), jac="2-point", xtol=1e-12,
                                                ftol=1e-12, gtol=1e-12)
        dv = np.zeros(model.tree.nv)
        dv[free] = solution.x
        return kinematics.integrate(model, q0, dv)


def measure(name: str, model: urdf_ext.ClosedLoopModel, joint: str, span: float, samples: int,
            closure_samples: int, naive_closure_samples: int, start: float = 0.0) -> dict[str, Any]:
    values = np.linspace(start, start + span, samples)
    closed = mechscrew.sweep(model, {joint: values})
    qs = np.array(closed.q)
    assert closed.closed.all(), name
    batcher = Batcher(model, 6, [kinematics.velocity_indices(model, [joint])[0]], 1e-8, 1e-6)
    jac, pred, succ = batcher.kinematics(qs)
    stack = batcher.motion_stack(batcher.twists(jac, pred, succ))
    freedom = list(kinematics.screws(model, model.q_ref).freedom_names).index(joint)
    naive = Naive(model, freedom)

    t_sweep = _best(lambda: mechscrew.sweep(model, qs, close=False, actuated=[joint]))
    t_floor = _best(lambda: np.linalg.svd(stack, compute_uv=False))
    t_naive = _best(lambda: [naive.ranks(q) for q in qs], repeat=1)
    few = {joint: values[:closure_samples]}
    t_close = _best(lambda: mechscrew.sweep(model, few), repeat=1)

    def naive_closed() -> None:
        q = np.array(closed.q[0])
        for v in values[:naive_closure_samples]:
            q = naive.close(q, joint, float(v))
            naive.ranks(q)

    t_naive_close = _best(naive_closed, repeat=1)
    per = {
        "sweep_no_closure": samples / t_sweep, "naive_no_closure": samples / t_naive, "svd_floor": samples / t_floor,
        "sweep_closure": closure_samples / t_close, "naive_closure": naive_closure_samples / t_naive_close,
    }
    return {
        "model": name, "freedoms": int(stack.shape[2]), "rows": int(stack.shape[1]), "loops": len(model.loops),
        "blocks": len(batcher.decomposition.blocks), "samples": samples, "configurations_per_second": per,
        "ratios": {
            "speedup_vs_naive_no_closure": per["sweep_no_closure"] / per["naive_no_closure"],
            "speedup_vs_naive_closure": per["sweep_closure"] / per["naive_closure"],
            "time_vs_svd_floor": per["svd_floor"] / per["sweep_no_closure"],
        },
        "seconds_per_sample_no_closure": t_sweep / samples,
    }


def main() -> int:
    previous = {}
    results_path = HERE / "results.json"
    if results_path.exists():
        previous = {r["model"]: r for r in json.loads(results_path.read_text()).get("results", [])}
    runs = []
    with tempfile.TemporaryDirectory() as scratch:
        directory = Path(scratch)
        cases = [
            ("gough_stewart_6ups", urdf_ext.load(ROOT / "models" / "gough_stewart_6ups.urdf"), "P0", 0.05, 400, 40, 10),
            ("delta", urdf_ext.load(ROOT / "models" / "delta.urdf"), None, 0.2, 400, 40, 10),
        ]
        for n in (1, 4, 16, 64):
            cases.append((f"four_bar_chain_{n}", _load_spec(four_bar_chain(n), directory), "O0", 0.5,
                          400 if n < 64 else 200, 40, 10 if n < 16 else 3))
        for stem in ("four_bar_branch_1_1", "four_bar_branch_1_5", "four_bar_branch_1_10"):
            path = CORPUS / f"{stem}.urdf"
            if path.exists():
                # The corpus chains are assembled at q = 0 with every pin collinear (singular):
                # sweep them from 0.2 rad, away from that pose.
                cases.append((f"corpus/{stem}", urdf_ext.load(path), "base_to_link_2", 0.3, 400, 40, 5, 0.2))
        for name, model, joint, span, samples, closure_samples, naive_samples, *start in cases:
            if joint is None:
                joint = model.tree.names[model.tree_joints[0].joints[0]]
            result = measure(name, model, joint, span, samples, closure_samples, naive_samples, *start)
            runs.append(result)
            per, ratios = result["configurations_per_second"], result["ratios"]
            before = previous.get(name, {}).get("configurations_per_second", {}).get("sweep_no_closure")
            change = f" (last run {before:,.0f})" if before else ""
            print(f"{name:<32} F={result['freedoms']:>4} blocks={result['blocks']:>3}  "
                  f"sweep {per['sweep_no_closure']:>9,.0f}/s{change}  naive {per['naive_no_closure']:>7,.0f}/s  "
                  f"floor {per['svd_floor']:>9,.0f}/s  | closure: sweep {per['sweep_closure']:>6,.0f}/s "
                  f"naive {per['naive_closure']:>6,.1f}/s  | ×naive {ratios['speedup_vs_naive_no_closure']:.1f} "
                  f"×naive(closure) {ratios['speedup_vs_naive_closure']:.1f} vs floor "
                  f"{ratios['time_vs_svd_floor']:.2f}", flush=True)
    chains = {r["model"]: r for r in runs if r["model"].startswith("four_bar_chain_")}
    costs = [(int(name.rsplit("_", 1)[1]), r["seconds_per_sample_no_closure"]) for name, r in chains.items()]
    costs.sort()
    exponent = float(np.polyfit(np.log([n for n, _ in costs]), np.log([c for _, c in costs]), 1)[0])
    targets = {
        "speedup_vs_naive_no_closure_min": min(r["ratios"]["speedup_vs_naive_no_closure"] for r in runs),
        "speedup_vs_naive_closure_min": min(r["ratios"]["speedup_vs_naive_closure"] for r in runs),
        "time_vs_svd_floor_max": max(r["ratios"]["time_vs_svd_floor"] for r in runs),
        "chain_cost_exponent": exponent,
        "chain_cost_64_over_1": costs[-1][1] / costs[0][1],
    }
    met = {
        "≥ 10× naive without closure": targets["speedup_vs_naive_no_closure_min"] >= 10,
        "≥ 5× naive with closure": targets["speedup_vs_naive_closure_min"] >= 5,
        "within 3× of the SVD floor": targets["time_vs_svd_floor_max"] <= 3,
        "per-sample cost at most linear in N": exponent <= 1.05,
    }
    print(f"\nchain cost exponent (per-sample time ∝ N^k): k = {exponent:.2f}; "
          f"cost(64)/cost(1) = {targets['chain_cost_64_over_1']:.1f}")
    for what, ok in met.items():
        print(f"  {'met ' if ok else 'MISSED'} {what}")
    document = {
        "schema": "mechscrew.benchmark/1",
        "date": time.strftime("%Y-%m-%d"),
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(), "python": sys.version.split()[0],
                    "numpy": np.__version__, "pinocchio": pin.__version__},
        "results": runs, "targets": targets, "met": met,
    }
    results_path.write_text(json.dumps(document, indent=2) + "\n")
    return 0 if all(met.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
