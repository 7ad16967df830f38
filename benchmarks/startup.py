"""Start-up of the command line: ``mechscrew --help`` and ``mechscrew check`` in a subprocess."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
CORPUS_40 = SHARED / "data" / "urdfplus" / "four_bar_chains" / "four_bar_branch_6_10.urdf"

__all__ = ["CORPUS_40", "startup"]


def startup() -> dict[str, Any]:
    """The command line in a subprocess: wall time [s] (best of a few) and the child's CPU time [s].

    As a user runs it (BLAS threads as they come), and, for the heavy checks, once more with
    ``OPENBLAS_NUM_THREADS=1`` to separate thread contention from the work itself.
    """
    base = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    single = dict(base, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    command = [sys.executable, "-c", "import sys; from mechscrew.cli.main import main_entry; "
               "sys.argv[0] = 'mechscrew'; sys.exit(main_entry())"]

    def wall(args: list[str], repeat: int, timeout: float, env: dict[str, str] = base) -> dict[str, Any]:
        # Paths as a user types them from the checkout (the subprocess runs there).
        shown = [os.path.relpath(a, ROOT) if os.path.isabs(a) else a for a in args]
        entry: dict[str, Any] = {"command": "mechscrew " + " ".join(shown), "runs": repeat,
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
