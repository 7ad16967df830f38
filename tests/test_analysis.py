"""The Analysis value: its counts as attributes, and models and results that pickle."""

from __future__ import annotations

import pickle

import numpy as np

import mechscrew
from mechscrew import analyse, load, sample, suggest, sweep


def test_counts_as_attributes() -> None:
    result = analyse(load("four_bar"))
    # Planar four-bar in space: F = 4, rank 3 → F_N = 1, C_N = 6 − 3 = 3, no idle freedom.
    assert (result.mobility, result.redundant_constraints, result.net_freedom, result.idle) == (1, 3, 1, 0)
    assert result.generic.counts.redundant_constraints == 3 and result.loops == ("B",)


def test_models_and_results_pickle() -> None:
    model = load("four_bar")
    again = pickle.loads(pickle.dumps(model))
    assert type(again.tree).__name__ == "SpanningTree" and again.source == "model:four_bar"
    assert np.array_equal(again.q_ref, model.q_ref) and [lp.name for lp in again.loops] == ["B"]
    result = analyse(model)
    assert pickle.loads(pickle.dumps(result)) == result
    assert analyse(again).local.counts == result.local.counts  # the unpickled model analyses alike
    path = sweep(model, {"O": np.linspace(0.0, 0.2, 4)})
    assert list(pickle.loads(pickle.dumps(path)).net_freedom) == [1, 1, 1, 1]
    samples = sample(model, np.stack([model.q_ref] * 2))
    assert list(pickle.loads(pickle.dumps(samples)).redundant_constraints) == [3, 3]
    found = suggest(model, limit=1)
    assert pickle.loads(pickle.dumps(found)).suggestions[0].after.redundant_constraints == 0


def test_a_model_from_pinocchio_pickles() -> None:
    model = load("four_bar")
    given = mechscrew.from_pinocchio(model.tree, mechscrew.pinocchio_constraints(model))
    assert analyse(pickle.loads(pickle.dumps(given))).redundant_constraints == 0


def test_the_report_modules_are_reachable_after_import_mechscrew() -> None:
    for name in ("report", "sweep_report", "sample_report", "suggest_report", "export"):
        assert hasattr(getattr(mechscrew, name), "to_dict" if name != "export" else "to_pinocchio"), name
    assert mechscrew.report.SCHEMA == "mechscrew.report/1"
