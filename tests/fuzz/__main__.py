"""Long fuzz run: ``python -m tests.fuzz --budget 10000 --out benchmarks/fuzz_results.json``."""

from __future__ import annotations

import argparse
import datetime
import faulthandler
import json
import resource
import subprocess
import sys
from pathlib import Path

from .harness import DEFAULT_TIME_LIMIT, Outcome, run_many


def main() -> int:
    """Run the fuzzer and write the outcome counts; exit 1 when any outcome is unclean."""
    parser = argparse.ArgumentParser(prog="python -m tests.fuzz")
    parser.add_argument("--budget", type=int, default=10_000, help="number of inputs")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--start", type=int, default=0, help="index of the first case")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, help="per case [s]")
    parser.add_argument("--out", type=Path, help="JSON file for the counts (benchmarks/fuzz_results.json)")
    parser.add_argument("--save", type=Path, help="directory for the inputs of unclean cases")
    parser.add_argument("--memory-gb", type=float, default=6.0, help="address-space limit of this process")
    args = parser.parse_args()
    limit = int(args.memory_gb * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    faulthandler.enable(file=sys.__stdout__)
    log = sys.__stdout__
    assert log is not None

    def progress(outcome: Outcome) -> None:
        index = outcome.case.index
        if outcome.kind == "unclean":
            log.write(f"UNCLEAN {index} {outcome.case.seed} {outcome.case.operator} {outcome.case.argv}: "
                      f"{outcome.reason}\n")
        if index % 100 == 0:
            log.write(f"case {index} ({outcome.seconds:.2f} s)\n")
        log.flush()

    described = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True,
                               check=False, cwd=Path(__file__).parent)
    commit = described.stdout.strip() or "unknown"  # the code the run imports, at its start
    result = run_many(args.budget, args.seed, args.time_limit, args.start, args.save, progress)
    result["date"] = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%MZ")
    result["commit"] = commit
    summary = {k: v for k, v in result.items() if k != "failures"}
    log.write(json.dumps(summary) + "\n")
    if args.out is not None:
        failures = result["failures"]
        assert isinstance(failures, list)
        result["failures"] = [{k: f[k] for k in ("index", "seed", "operator", "argv", "reason")} for f in failures]
        args.out.write_text(json.dumps(result, indent=1) + "\n")
    return 1 if result["unclean"] else 0


if __name__ == "__main__":
    sys.exit(main())
