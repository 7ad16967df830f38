"""Build fuzz cases from the bundled models, run them through the CLI, classify outcomes.

A case is reproduced from ``(seed, index)`` alone: :func:`make_case` draws the seed
file, the mutation and the command line from ``random.Random(f"{seed}:{index}")``.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import random
import signal
import sys
import tempfile
import time
import traceback
import warnings
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType

import numpy as np

from . import mutators, mutators_mesh

__all__ = ["CLEAN", "Case", "Outcome", "corpus", "make_case", "run_case", "run_many"]

ROOT = Path(__file__).resolve().parents[2]
#: Outcome classes that count as clean.
CLEAN = ("exit 0", "exit 1", "exit 2 one line")
#: Time limit of one case [s]; a case that runs longer is a hang.
DEFAULT_TIME_LIMIT = 30.0

# Contact files of example-robot-data robots; the robot they are written for.
_SIDECAR_ROBOTS = {"solo12_point_feet.toml": "solo12", "solo12_stance.toml": "solo12",
                   "talos_double_support.toml": "talos"}
# One-freedom joints to drive in sweeps, per bundled model (absent: no sweep case).
_DRIVE = {"four_bar.urdf": ("O", -0.2, 1.1), "parallelogram.urdf": ("O", 0.0, 6.283), "rssr.urdf": None,
          "slider_crank_rrrp.urdf": ("A", 0.0, 3.0), "five_bar.urdf": None}


@dataclass(frozen=True)
class Seed:
    """A file of the corpus and how it is used on the command line."""

    path: Path
    kind: str  # urdf, sdf, mjcf, toml, csv, npy, mesh
    model: str = ""  # the model a sidecar or trajectory belongs to


@dataclass
class Case:
    """One fuzz input: files to write and the command line that reads them."""

    index: int
    seed: str
    operator: str
    files: dict[str, bytes]
    argv: list[str]


@dataclass
class Outcome:
    """What happened, and whether it was clean."""

    case: Case
    kind: str  # one of CLEAN, or "unclean"
    code: int | None
    stdout: str
    stderr: str
    seconds: float
    reason: str = ""
    extra: dict[str, str] = field(default_factory=dict)


def corpus() -> list[Seed]:
    """Every bundled model, dialect example, contact file and test datum, plus trajectories."""
    seeds: list[Seed] = []
    for path in sorted((ROOT / "models").glob("*.urdf")):
        seeds.append(Seed(path, "urdf"))
    for path in sorted((ROOT / "models" / "dialects").iterdir()):
        kind = {".urdf": "urdf", ".sdf": "sdf", ".xml": "mjcf"}.get(path.suffix)
        if kind:
            seeds.append(Seed(path, kind))
    table = ROOT / "tests" / "data" / "table.urdf"
    for path in sorted((ROOT / "tests" / "data").iterdir()):
        if path.suffix == ".urdf":
            seeds.append(Seed(path, "urdf"))
        elif path.suffix == ".toml":
            seeds.append(Seed(path, "toml", str(table)))
    from mechscrew.io.registry import installed_robots

    robots = installed_robots()
    for path in sorted((ROOT / "models" / "contacts").glob("*.toml")):
        robot = _SIDECAR_ROBOTS.get(path.name)
        if robot in robots:
            seeds.append(Seed(path, "toml", robot))
    four_bar = ROOT / "models" / "four_bar.urdf"
    seeds += [Seed(four_bar, "mesh")] * 4  # a link drawn with a mutated mesh (a seed drawn about one case in 12)
    seeds.append(Seed(four_bar, "csv", str(four_bar)))
    seeds.append(Seed(four_bar, "npy", str(four_bar)))
    return seeds


def _trajectory_csv() -> bytes:
    values = np.linspace(-0.2, 1.1, 6)
    return ("O\n" + "\n".join(f"{v:.6f}" for v in values) + "\n").encode()


def _trajectory_array() -> np.ndarray:
    import urdf_ext
    from mechscrew.closure import pose as closure

    model = urdf_ext.load(ROOT / "models" / "four_bar.urdf")
    return np.array([closure.close(model, model.q_ref).q for _ in range(4)], dtype=float)


_ARRAY: list[np.ndarray] = []


def _model_args(rng: random.Random, seed: Seed, name: str) -> list[str]:
    roll = rng.random()
    if roll < 0.74:
        argv = ["check", name]
        extra = rng.random()
        if extra < 0.1:
            argv += ["--lambda", "3"]
        elif extra < 0.2:
            argv += ["--format", rng.choice(("json", "markdown"))]
        elif extra < 0.27:
            argv += ["--expect", rng.choice(("mobility=1", "redundant=0,idle=0", "loops=1"))]
        elif extra < 0.3:
            argv += ["--close"]
        elif extra < 0.34:
            argv += ["--q", f"{rng.choice(('O', 'A', 'B', 'D', 'x'))}={rng.choice(mutators.SPECIAL_NUMBERS)}"]
        elif extra < 0.37:
            argv += ["--actuated", rng.choice(("O", "O,D", ",", "B", "nowhere"))]
        return argv
    if roll < 0.84:
        return ["export", name, "--to", rng.choice(("pinocchio", "mjcf", "urdfplus"))]
    if roll < 0.94 and seed.path.name in _DRIVE and _DRIVE[seed.path.name]:
        joint, lo, hi = _DRIVE[seed.path.name]  # type: ignore[misc]
        count = rng.choice((3, 6, 12))
        argv = ["sweep", name, "--drive", f"{joint}={lo}:{hi}:{count}"]
        if rng.random() < 0.3:
            argv += ["--tol", rng.choice(("1e-30", "1e-300", "5e-324", "0.5", "1e308"))]
        if rng.random() < 0.2:
            argv += ["--no-close"]
        if rng.random() < 0.2:
            argv += ["--format", rng.choice(("json", "csv"))]
        return argv
    if roll < 0.97:
        return ["suggest", name, "--max-changes", "1", "--limit", "1"]
    return ["check", name]


def make_case(seed_value: int, index: int, seeds: list[Seed]) -> Case:
    """The case ``index`` of a run seeded with ``seed_value``."""
    rng = random.Random(f"{seed_value}:{index}")
    seed = rng.choice(seeds)
    files: dict[str, bytes] = {}
    if seed.kind == "mesh":
        mesh, data = mutators_mesh.mutate_mesh(rng)
        files[mesh] = data
        files["fuzz.urdf"] = mutators_mesh.mesh_robot(mesh, rng)
        argv = ["view", "fuzz.urdf", "-o", "page.html"] if rng.random() < 0.5 else \
            ["check", "fuzz.urdf", "--html", "page.html"]
        return Case(index, "mesh", "mesh", files, argv)
    if seed.kind == "mjcf" and rng.random() < 0.5:
        files["fuzz.xml"] = mutators.mutate_mjcf_sizes(seed.path.read_bytes(), rng)
        return Case(index, str(seed.path.relative_to(ROOT)), "mjcf-sizes", files, _model_args(rng, seed, "fuzz.xml"))
    if seed.kind in ("urdf", "sdf", "mjcf"):
        data = seed.path.read_bytes()
        if rng.random() < 0.3:
            operator, mutated = "bytes", mutators.mutate_bytes(data, rng)
        else:
            operator, mutated = "xml", mutators.mutate_xml(data, rng)
            if rng.random() < 0.15:  # stacked: the mutated tree, then its bytes
                operator, mutated = "xml+bytes", mutators.mutate_bytes(mutated, rng)
        name = "fuzz" + seed.path.suffix
        files[name] = mutated
        return Case(index, str(seed.path.relative_to(ROOT)), operator, files, _model_args(rng, seed, name))
    if seed.kind == "toml":
        data = seed.path.read_bytes()
        if rng.random() < 0.25:
            operator, mutated = "bytes", mutators.mutate_bytes(data, rng)
        else:
            operator, mutated = "toml", mutators.mutate_toml(data, rng)
        files["contacts.toml"] = mutated
        model = seed.model
        if model.endswith(".urdf") and rng.random() < 0.15:  # the description mutated too
            operator, model = operator + "+xml", "model.urdf"
            files[model] = mutators.mutate_xml(Path(seed.model).read_bytes(), rng)
        return Case(index, str(seed.path.relative_to(ROOT)), operator, files,
                    ["check", model, "--contacts", "contacts.toml"])
    if seed.kind == "csv":
        mutated = mutators.mutate_csv(_trajectory_csv(), rng) if rng.random() < 0.8 else \
            mutators.mutate_bytes(_trajectory_csv(), rng)
        files["trajectory.csv"] = mutated
        return Case(index, "trajectory.csv", "csv", files, ["sweep", seed.model, "--trajectory", "trajectory.csv"])
    if not _ARRAY:
        _ARRAY.append(_trajectory_array())
    files["trajectory.npy"] = mutators.mutate_npy(_ARRAY[0], rng)
    argv = ["sweep", seed.model, "--trajectory", "trajectory.npy"]
    if rng.random() < 0.5:
        argv.append("--no-close")
    return Case(index, "trajectory.npy", "npy", files, argv)


class _Timeout(BaseException):
    """Raised in the case by the interval timer (not an Exception: nothing may catch it)."""


@contextlib.contextmanager
def _fd_capture(fd: int) -> Iterator[Callable[[], str]]:
    """Capture what C code writes on file descriptor ``fd``; yields a reader of it."""
    saved = os.dup(fd)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), fd)
        text: list[str] = []
        try:
            yield lambda: "".join(text)
        finally:
            os.dup2(saved, fd)
            os.close(saved)
            sink.seek(0)
            text.append(sink.read().decode("utf-8", "replace"))


# Messages of errors that are mechscrew's bugs, never the input's (IdentityError).
_BUG_MARKERS = ("differs from the action side",)


def _classify(code: int | None, out: str, err: str, c_out: str, c_err: str) -> tuple[str, str]:
    # Every line break Python knows (\r, U+0085, U+2028, ...): a name's must show escaped.
    if any(line.lstrip("*>-|` ").startswith(mutators.FORGED) for line in (out + "\n" + err).splitlines()):
        return "unclean", "a name forged a line"
    lines = [line for line in err.splitlines() if line.strip()]
    errors = [line for line in lines if not line.startswith(("mechscrew: warning:", "mechscrew: note:"))]
    if c_out.strip() or c_err.strip():
        return "unclean", "C-level output: " + (c_out.strip() or c_err.strip()).splitlines()[0][:200]
    if any("Traceback" in line for line in lines):
        return "unclean", "traceback"
    if code == 0:
        return ("exit 0", "") if not errors else ("unclean", "exit 0 with stderr: " + errors[0][:200])
    if code == 1:
        # One line per unmet field: a mutated file may no longer meet its <mechscrew:expect>.
        if errors and all(e.startswith("mechscrew: expectation not met") for e in errors):
            return "exit 1", ""
        return "unclean", f"exit 1 with {len(errors)} stderr line(s)"
    if code == 2:
        if any(marker in err for marker in _BUG_MARKERS):
            return "unclean", "a bug reported as bad input: " + lines[0][:200]
        if len(lines) == 1 and lines[0].startswith("mechscrew: error:") and not out.strip():
            return "exit 2 one line", ""
        if out.strip():
            return "unclean", "exit 2 with output on stdout"
        return "unclean", f"exit 2 with {len(lines)} stderr line(s)"
    return "unclean", f"exit code {code}"


def run_case(case: Case, directory: Path, time_limit: float = DEFAULT_TIME_LIMIT) -> Outcome:
    """Write the case's files in ``directory`` and run the CLI on them in-process."""
    from mechscrew.cli.main import main

    for name, data in case.files.items():
        (directory / name).write_bytes(data)
    out, err = io.StringIO(), io.StringIO()
    code: int | None = None
    reason = ""
    start = time.perf_counter()

    def alarm(_signum: int, _frame: FrameType | None) -> None:
        raise _Timeout

    previous = signal.signal(signal.SIGALRM, alarm)
    cwd = os.getcwd()
    sys.stdout.flush()
    sys.stderr.flush()
    with _fd_capture(1) as c_out, _fd_capture(2) as c_err:
        try:
            os.chdir(directory)
            signal.setitimer(signal.ITIMER_REAL, time_limit)
            with warnings.catch_warnings():
                warnings.simplefilter("always")
                with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                    code = main(list(case.argv))
        except _Timeout:
            reason = f"hang (over {time_limit:g} s)"
        except SystemExit as exc:  # argparse
            code = exc.code if isinstance(exc.code, int) else 2
        except BaseException as exc:  # noqa: BLE001 - an uncaught exception is the finding
            if isinstance(exc, KeyboardInterrupt):
                raise
            reason = f"uncaught {type(exc).__name__}: {str(exc).splitlines()[0][:200] if str(exc) else ''}"
            where = traceback.extract_tb(exc.__traceback__)[-3:]
            reason += " at " + " < ".join(f"{Path(f.filename).name}:{f.lineno}" for f in reversed(where))
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
            os.chdir(cwd)
    seconds = time.perf_counter() - start
    if reason:
        return Outcome(case, "unclean", None, out.getvalue(), err.getvalue(), seconds, reason)
    kind, why = _classify(code, out.getvalue(), err.getvalue(), c_out(), c_err())
    return Outcome(case, kind, code, out.getvalue(), err.getvalue(), seconds, why,
                   {"c_stdout": c_out()[:2000], "c_stderr": c_err()[:2000]})


def run_many(budget: int, seed_value: int = 0, time_limit: float = DEFAULT_TIME_LIMIT, start: int = 0,
             save: Path | None = None, progress: Callable[[Outcome], None] | None = None) -> dict[str, object]:
    """Run ``budget`` cases; returns the counts and the unclean outcomes (as dictionaries)."""
    seeds = corpus()
    counts: Counter[str] = Counter()
    unclean: list[dict[str, object]] = []
    slowest = 0.0
    slowest_case: dict[str, object] = {}
    began = time.perf_counter()
    for index in range(start, start + budget):
        case = make_case(seed_value, index, seeds)
        with tempfile.TemporaryDirectory(prefix="mechscrew-fuzz-") as scratch:
            outcome = run_case(case, Path(scratch), time_limit)
        counts[outcome.kind] += 1
        if outcome.seconds > slowest:
            slowest, slowest_case = outcome.seconds, {"index": index, "seed": case.seed, "argv": case.argv}
        if outcome.kind == "unclean":
            record = {"index": index, "seed": case.seed, "operator": case.operator, "argv": case.argv,
                      "reason": outcome.reason, "code": outcome.code, "stderr": outcome.stderr[-1500:],
                      "stdout": outcome.stdout[-300:], **outcome.extra}
            unclean.append(record)
            if save is not None:
                folder = save / f"case_{index}"
                folder.mkdir(parents=True, exist_ok=True)
                for name, data in case.files.items():
                    (folder / name).write_bytes(data)
                (folder / "outcome.json").write_text(json.dumps(record, indent=1))
        if progress is not None:
            progress(outcome)
    return {
        "inputs": budget, "seed": seed_value, "first_index": start,
        "exit_0": counts["exit 0"], "exit_1": counts["exit 1"], "exit_2_one_line": counts["exit 2 one line"],
        "unclean": counts["unclean"], "time_limit_s": time_limit, "slowest_case_s": round(slowest, 2),
        "slowest_case": slowest_case,
        "seconds": round(time.perf_counter() - began, 1), "failures": unclean,
    }
