"""The JSON Schemas shipped in mechscrew/schemas: valid schemas, and what they refuse."""

from __future__ import annotations

import copy
import json
from importlib import resources

import jsonschema
import pytest

from mechscrew import analyse, load
from mechscrew.report import check as report
from mechscrew.report import schemas
from mechscrew.report import sweep as sweep_report


def test_every_contract_has_a_valid_schema_beside_the_package() -> None:
    folder = resources.files("mechscrew.report.schemas")
    for name, file in schemas.FILES.items():
        document = json.loads(folder.joinpath(file).read_text(encoding="utf-8"))
        jsonschema.Draft202012Validator.check_schema(document)
        assert document["title"].startswith(name.split("/")[0]) and document == schemas.schema(name)


def test_every_json_output_of_the_tests_is_validated() -> None:
    """tests/conftest.py wraps the writers: a report that breaks its schema fails the test that wrote it."""
    assert hasattr(report.to_dict, "__wrapped__") and hasattr(sweep_report.to_dict, "__wrapped__")


@pytest.fixture(scope="module")
def four_bar_report() -> dict:
    return json.loads(report.to_json(analyse(load("four_bar"))))


def test_a_report_names_its_contract_and_base(four_bar_report: dict) -> None:
    schemas.validate(four_bar_report)
    assert four_bar_report["schema"] == "mechscrew.report/1" and four_bar_report["base"] == "fixed"


@pytest.mark.parametrize("change", [
    lambda d: d.update(redundant_constraints=-1),  # counts are never negative
    lambda d: d.pop("base"),  # every field is required
    lambda d: d.update(unknown=1),  # a field added without its schema
    lambda d: d.update(base="wobbly"),
    lambda d: d["generic"].update(mobility="1"),
    lambda d: d.update({"lambda": 4}),
    lambda d: d["redundancies"][0].update(kind="torque"),
])
def test_a_report_that_breaks_the_contract_is_refused(four_bar_report: dict, change) -> None:
    broken = copy.deepcopy(four_bar_report)
    change(broken)
    with pytest.raises(jsonschema.ValidationError):
        schemas.validate(broken)


def test_an_unclosed_sweep_sample_is_null_never_minus_one() -> None:
    sample = {"at": {"D": 1.0}, "closed": False, "net_freedom": None, "redundant_constraints": None, "idle": None,
              "locked_remaining": None, "rank_margin": None, "closure_residual": None, "singular": False}
    data = {"schema": "mechscrew.sweep/1", "model": "m", "source": "model:m", "driven": ["D"], "actuated": ["D"],
            "samples": [sample], "transitions": [], "path": True, "gaps": []}
    schemas.validate(data)
    for value in (-1, 0):
        with pytest.raises(jsonschema.ValidationError):
            schemas.validate({**data, "samples": [{**sample, "net_freedom": value}]})
    with pytest.raises(jsonschema.ValidationError):  # a closed sample has its counts
        schemas.validate({**data, "samples": [{**sample, "closed": True}]})


def test_suggest_names_its_free_joints() -> None:
    document = schemas.schema("mechscrew.suggest/1")
    assert "free_joints" in document["required"] and document["properties"]["before"]["$ref"] == "report-1.json"
