"""Big inputs: time and peak memory of ``mechscrew check`` on trees and chains far larger than real robots.

Writes to a temporary directory

- ``chain_N.urdf``: a serial chain of N revolute links (axes cycling z, y, x, every
  link with mass, so nothing folds);
- ``branched_N.urdf``: a wide tree of N links (every link carries three children until
  N are placed: depth about log₃ N);
- ``four_bar_chain_N.urdf``: N four-bars, each mounted on the crank of the previous one
  (the benchmark mechanism of ``run.py``), written with the rocker joints as loops;
- ``nested_N.xml``: an MJCF chain of N bodies nested in each other, one hinge each;

runs ``python -m mechscrew.cli check FILE --format json`` on each in a subprocess with an
address-space cap and a wall-time limit, and prints one JSON record per run: wall and CPU
time [s] (CPU time is the fairer figure on a shared machine), peak RSS [MB] (``wait4``'s
``ru_maxrss`` of that child alone), exit code, the first stderr line and the report's
counts. The figures are merged into the ``after`` runs of ``benchmarks/big_results.json``
(which also keeps the figures from before the big-tree work, Pinocchio's own memory
figures and a CPU profile of the analysis stages).

Run: ``python benchmarks/big_trees.py`` (the 128 and 256 four-bars take most of it, tens
of minutes: the analysis is still superlinear in loops); ``--quick`` skips them (a minute
or two of CPU); ``--case chain:5000`` runs one case; ``--timeout`` bounds each run.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from urdf_ext.writer import to_urdfplus  # noqa: E402

#: Address-space cap of each run [bytes]: far above the targets, far below the machine.
CAP_BYTES = 8 * 2**30
#: Wall-time limit of each run [s].
TIMEOUT = 300.0
_AXES = ("0 0 1", "0 1 0", "1 0 0")
_INERTIAL = ('<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>'
             "</inertial>")


def serial_chain(n: int) -> str:
    """URDF of a serial chain of ``n`` revolute links on a fixed base."""
    lines = ['<robot name="chain">', f'  <link name="base">{_INERTIAL}</link>']
    for k in range(n):
        parent = "base" if k == 0 else f"l{k - 1}"
        lines.append(f'  <link name="l{k}">{_INERTIAL}</link>')
        lines.append(
            f'  <joint name="j{k}" type="revolute"><parent link="{parent}"/><child link="l{k}"/>'
            f'<origin xyz="0.1 0.02 0" rpy="0 0 0"/><axis xyz="{_AXES[k % 3]}"/>'
            '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
        )
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def branched_tree(n: int, fanout: int = 3) -> str:
    """URDF of a wide tree of ``n`` revolute links (breadth-first, ``fanout`` children each)."""
    lines = ['<robot name="branched">', f'  <link name="base">{_INERTIAL}</link>']
    for k in range(n):
        parent = "base" if k < fanout else f"l{k // fanout - 1}"
        side = (k % fanout) - (fanout - 1) / 2
        lines.append(f'  <link name="l{k}">{_INERTIAL}</link>')
        lines.append(
            f'  <joint name="j{k}" type="revolute"><parent link="{parent}"/><child link="l{k}"/>'
            f'<origin xyz="0.1 {0.05 * side} 0.01" rpy="0 0 0"/><axis xyz="{_AXES[k % 3]}"/>'
            '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
        )
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def four_bar_chain(n: int) -> str:
    """URDF+ of ``n`` four-bars, each on the crank of the previous; rocker joints B are the loops."""
    sys.path.insert(0, str(ROOT / "models"))
    from _generate import four_bar_chain as chain
    from _generate import four_bar_chain_chords

    return to_urdfplus(chain(n), chords=four_bar_chain_chords(n))


def nested_mjcf(n: int) -> str:
    """MJCF of ``n`` bodies nested in each other, one hinge joint each."""
    opening, closing = [], []
    for k in range(n):
        opening.append(f'<body name="b{k}" pos="0.1 0 0"><joint name="h{k}" type="hinge" axis="{_AXES[k % 3]}"/>'
                       '<geom type="sphere" size="0.01" mass="1"/>')
        closing.append("</body>")
    return ('<mujoco model="nested"><worldbody>\n' + "\n".join(opening) + "\n" + "".join(closing)
            + "\n</worldbody></mujoco>\n")


CASES: dict[str, tuple[Callable[[int], str], str]] = {
    "chain": (serial_chain, "urdf"),
    "branched": (branched_tree, "urdf"),
    "four_bar_chain": (four_bar_chain, "urdf"),
    "nested": (nested_mjcf, "xml"),
}
FULL = ["chain:200", "chain:400", "chain:5000", "branched:5000", "four_bar_chain:64", "four_bar_chain:128",
        "four_bar_chain:256", "nested:250"]
QUICK = ["chain:200", "chain:5000", "branched:5000", "four_bar_chain:64", "nested:250"]


def _limit() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (CAP_BYTES, CAP_BYTES))


def measure(case: str, directory: Path, timeout: float = TIMEOUT) -> dict[str, Any]:
    """Write one case and time ``mechscrew check`` on it in a capped subprocess."""
    kind, _, size = case.partition(":")
    writer, suffix = CASES[kind]
    n = int(size)
    path = directory / f"{kind}_{n}.{suffix}"
    path.write_text(writer(n))
    env = dict(os.environ, PYTHONPATH=str(ROOT), OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
               MKL_NUM_THREADS="1")
    command = [sys.executable, "-m", "mechscrew.cli", "check", str(path), "--format", "json"]
    start = time.perf_counter()
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        process = subprocess.Popen(command, stdout=out, stderr=err, env=env, preexec_fn=_limit)
        timed_out = False
        deadline = start + timeout
        while True:
            pid, status, usage = os.wait4(process.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                process.kill()
                pid, status, usage = os.wait4(process.pid, 0)
                timed_out = True
                break
            time.sleep(0.02)
        wall = time.perf_counter() - start
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read().decode(errors="replace"), err.read().decode(errors="replace")
    code = os.waitstatus_to_exitcode(status)
    record: dict[str, Any] = {
        "case": case, "file_bytes": path.stat().st_size, "wall_s": round(wall, 2),
        "cpu_s": round(usage.ru_utime + usage.ru_stime, 2),
        "peak_rss_mb": round(usage.ru_maxrss / 1024, 1), "exit": code, "timed_out": timed_out,
        "stderr": next((line for line in stderr.splitlines() if line.strip()), ""),
    }
    try:
        report = json.loads(stdout)
        record["counts"] = {k: report[k] for k in ("links", "joints", "loops", "gross_freedom", "mobility",
                                                    "redundant_constraints")}
    except (json.JSONDecodeError, KeyError):
        pass
    return record


def main(argv: list[str] | None = None) -> int:
    """Run the cases, print and record their figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the smaller sizes only")
    parser.add_argument("--case", action="append", help="KIND:N (chain, branched, four_bar_chain, nested)")
    parser.add_argument("--no-write", action="store_true", help="do not update big_results.json")
    parser.add_argument("--timeout", type=float, default=TIMEOUT, help=f"wall-time limit of each run [s] ({TIMEOUT:g})")
    args = parser.parse_args(argv)
    cases = args.case or (QUICK if args.quick else FULL)
    records = []
    with tempfile.TemporaryDirectory(prefix="mechscrew-big-") as scratch:
        for case in cases:
            record = measure(case, Path(scratch), args.timeout)
            print(json.dumps(record), flush=True)
            records.append(record)
    if not args.no_write:  # merged into the "after" runs; the other records of the file are kept
        target = HERE / "big_results.json"
        result = json.loads(target.read_text()) if target.exists() else {}
        runs = {r["case"]: r for r in result.get("after", [])}
        runs.update({r["case"]: r for r in records})
        result["after"] = [runs[c] for c in sorted(runs)]
        machine = f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
        result.setdefault("machine", machine)
        target.write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
