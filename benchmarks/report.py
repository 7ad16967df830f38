"""The benchmark's tables (plain text or markdown for the README) and its targets."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["evaluate_targets", "table", "us"]


def us(seconds: float) -> str:
    return f"{seconds * 1e6:,.1f}" if seconds < 1e-3 else f"{seconds * 1e6:,.0f}"


def table(document: dict[str, Any], markdown: bool) -> str:
    """The per-model figures as a markdown or a plain-text table."""
    head = ["model", "loops", "nv", "mechscrew [µs/pose]", "MuJoCo", "Pinocchio", "naive", "floor", "× MuJoCo",
            "× Pinocchio", "× naive", "÷ floor", "closure: mechscrew", "naive", "×", "MuJoCo mj_forward"]
    rows = []
    for r in document["results"]:
        p, x = r["seconds_per_pose"], r["ratios"]
        rows.append([r["model"], str(r["loops"]), str(r["nv"]), us(p["mechscrew"]), us(p["mujoco"]),
                     us(p["pinocchio"]), us(p["naive"]), us(p["floor"]), f"{x['vs_mujoco']:.2f}",
                     f"{x['vs_pinocchio']:.2f}", f"{x['vs_naive_no_closure']:.1f}", f"{x['time_vs_floor']:.2f}",
                     us(p["mechscrew_closure"]), us(p["naive_closure"]), f"{x['vs_naive_closure']:.1f}",
                     us(p["mujoco_forward"]) if "mujoco_forward" in p else "–"])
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
            cells = [r["model"], us(s["mechscrew_seconds_per_sample"]), us(s["naive_seconds_per_sample"]),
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
    parallel = [r for r in runs if not r["model"].startswith("four_bar_chain_")]
    long_chains = [r for r in runs if r["model"] in ("four_bar_chain_16", "four_bar_chain_64")]
    targets: dict[str, Any] = {
        "parallel_vs_mujoco_min": min(r["ratios"]["vs_mujoco"] for r in parallel),
        "parallel_vs_pinocchio_min": min(r["ratios"]["vs_pinocchio"] for r in parallel),
        "chains_16_64_vs_peers_min": min(min(r["ratios"]["vs_mujoco"], r["ratios"]["vs_pinocchio"])
                                         for r in long_chains),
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
        "≥ 1.0× lean MuJoCo on the 6-UPS, 6-SPS and Delta (idle included)": targets["parallel_vs_mujoco_min"] >= 1.0,
        "≥ 1.0× Pinocchio on the 6-UPS, 6-SPS and Delta (idle included)": targets["parallel_vs_pinocchio_min"] >= 1.0,
        "≥ 1.5× lean MuJoCo and Pinocchio on chains of 16 and 64 loops": targets["chains_16_64_vs_peers_min"] >= 1.5,
        "within 2× of the floor": targets["time_vs_floor_max"] <= 2,
        "≥ 10× naive without closure": targets["vs_naive_no_closure_min"] >= 10,
        "≥ 5× naive with closure": targets["vs_naive_closure_min"] >= 5,
        "sample ≥ 10× naive on 6-SPS and Delta-4S": targets["sample_vs_naive_min"] is not None
        and targets["sample_vs_naive_min"] >= 10,
        "per-sample cost linear in loops": exponent <= 1.05,
    }
    if start:
        targets["startup_seconds"] = {k: v.get("seconds") for k, v in start.items()}
        met["mechscrew --help within 0.2 s"] = seconds("help") <= 0.2
        met["check of a bundled model within 0.4 s"] = seconds("check_four_bar") <= 0.4
        met["check of the 40-loop corpus chain, romeo, tiago_dual each under 5 s"] = all(
            seconds(k) < 5 for k in ("check_corpus_40_loops", "check_romeo", "check_tiago_dual"))
    return targets, met
