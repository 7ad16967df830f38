"""The fuzzer in the test suite: a few hundred seeded cases, none of them unclean.

``pytest tests/fuzz --fuzz-budget 10000`` (or ``MECHSCREW_FUZZ_BUDGET=10000``) runs the
long campaign; ``python -m tests.fuzz`` does the same and writes the counts.
"""

from __future__ import annotations

import os

import pytest

from .harness import CLEAN, _classify, corpus, make_case, run_many

DEFAULT_BUDGET = 300


def _budget(config: pytest.Config) -> int:
    given = config.getoption("--fuzz-budget")
    if given is not None:
        return int(given)
    return int(os.environ.get("MECHSCREW_FUZZ_BUDGET", DEFAULT_BUDGET))


def test_cases_are_reproducible_from_their_seed() -> None:
    seeds = corpus()
    for index in (0, 7, 123):
        first, again = make_case(5, index, seeds), make_case(5, index, seeds)
        assert first.files == again.files and first.argv == again.argv


def test_corpus_holds_every_bundled_model_and_dialect() -> None:
    names = {seed.path.name for seed in corpus()}
    assert {"four_bar.urdf", "four_bar.sdf", "four_bar_connect.xml", "knee_connect.xml", "table.urdf",
            "table_point.toml"} <= names
    assert {seed.kind for seed in corpus()} >= {"urdf", "sdf", "mjcf", "toml", "csv", "npy", "mesh"}


def test_cases_include_meshes_and_mjcf_sizes() -> None:
    """Mesh files (mutated, bad face indices, containers and decompression bombs) drawn by view and
    check --html, and MJCF files asking MuJoCo for huge arrays, are among the cases."""
    seeds = corpus()
    operators = {make_case(0, index, seeds).operator for index in range(400)}
    assert {"mesh", "mjcf-sizes"} <= operators


@pytest.mark.parametrize(("code", "err", "kind"), [
    (0, "", "exit 0"),
    (0, "mechscrew: warning: x\n", "exit 0"),
    (1, "mechscrew: expectation not met: f.urdf: mobility is 1, expected 2 (--expect)\n", "exit 1"),
    (1, "mechscrew: expectation not met: f.urdf: idle is 1, expected 0 (--expect)\n"
        "mechscrew: expectation not met: f.urdf: mobility is 1, expected 2 (--expect)\n", "exit 1"),
    (1, "mechscrew: expectation not met: f.urdf: idle is 1, expected 0 (--expect)\nmechscrew: error: x\n", "unclean"),
    (2, "mechscrew: error: bad.urdf: <loop>: x; y\n", "exit 2 one line"),
    (2, "Error: urdfdom\nmechscrew: error: bad.urdf: x; y\n", "unclean"),
    (2, "Traceback (most recent call last):\n", "unclean"),
    (0, "RuntimeWarning: overflow\n", "unclean"),
    (3, "mechscrew: internal error\n", "unclean"),
    (2, "mechscrew: error: x.urdf: C_N from the motion side (6) differs from the action side (20)\n", "unclean"),
])
def test_outcomes_are_classified(code: int, err: str, kind: str) -> None:
    assert _classify(code, "" if code == 2 else "out", err, "", "")[0] == kind


def test_output_on_stdout_with_an_error_is_unclean() -> None:
    assert _classify(2, "half a report", "mechscrew: error: x\n", "", "")[0] == "unclean"


def test_a_forged_line_is_unclean() -> None:
    assert _classify(0, "x\u2028mechscrew: error: forged", "", "", "")[0] == "unclean"
    assert _classify(0, "x\\u2028mechscrew: error: forged", "", "", "")[0] == "exit 0"


def test_leaked_native_output_is_unclean() -> None:
    assert _classify(0, "out", "", " ** On entry to DLASCL parameter number 4", "")[0] == "unclean"


@pytest.mark.slow
def test_fuzz_outcomes_are_clean(request: pytest.FixtureRequest) -> None:
    budget = _budget(request.config)
    result = run_many(budget, seed_value=int(os.environ.get("MECHSCREW_FUZZ_SEED", "0")), time_limit=20.0)
    failures = result["failures"]
    assert isinstance(failures, list)
    shown = "\n".join(f"case {f['index']} ({f['seed']}, {f['operator']}, {f['argv']}): {f['reason']}"
                      for f in failures[:20])
    assert result["unclean"] == 0, f"{result['unclean']} unclean outcome(s) in {budget}:\n{shown}"
    assert sum(int(result[k]) for k in ("exit_0", "exit_1", "exit_2_one_line")) == budget
    assert set(CLEAN) == {"exit 0", "exit 1", "exit 2 one line"}
