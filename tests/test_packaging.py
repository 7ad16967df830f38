"""pyproject.toml: ranges, not pins; the test extra apart from the lint tools; nothing declared unused."""

from __future__ import annotations

import re
import tomllib

from packaging.requirements import Requirement

from .conftest import ROOT

PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
LOCK = dict(line.split("==") for line in (ROOT / "constraints.txt").read_text().split() if "==" in line)


def _normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def test_dependencies_are_ranges_that_the_lock_satisfies() -> None:
    locked = {_normal(k): v for k, v in LOCK.items()}
    every = PROJECT["dependencies"] + [r for extra in PROJECT["optional-dependencies"].values() for r in extra]
    for text in every:
        requirement = Requirement(text)
        operators = {spec.operator for spec in requirement.specifier}
        assert operators == {">=", "<"}, f"{text}: give a range (>=lower,<upper), not a pin"
        assert requirement.specifier.contains(locked[_normal(requirement.name)]), f"{text}: the lock is outside it"
    assert PROJECT["requires-python"] == ">=3.11"


def test_the_test_extra_holds_no_lint_tool() -> None:
    extras = {name: {_normal(Requirement(r).name) for r in reqs}
              for name, reqs in PROJECT["optional-dependencies"].items()}
    view = {"meshcat", "trimesh", "pycollada"}  # the page: its viewer bundle, the links' meshes
    assert extras["test"] == {"pytest", "hypothesis", "jsonschema", "dask", "pyarrow"} | view  # the page and map tests
    assert extras["lint"] == {"ruff", "mypy"} and extras["view"] == view and extras["dask"] == {"dask"}
    assert extras["parquet"] == {"pyarrow"}


def test_every_dependency_is_used() -> None:
    """Each declared package is imported (or, for example-robot-data, its files read) by the code."""
    code = "\n".join(p.read_text() for folder in ("mechscrew", "urdf_ext") for p in (ROOT / folder).rglob("*.py"))
    # pin is imported as pinocchio and mujoco-core as mujoco; example-robot-data's files are read, trimesh reads
    # .dae meshes with pycollada.
    modules = {"pin": "pinocchio", "mujoco-core": "import mujoco", "example-robot-data": "example-robot-data",
               "pycollada": "trimesh"}
    for text in PROJECT["dependencies"]:
        name = _normal(Requirement(text).name)
        module = modules.get(name, name.replace("-", "_"))
        assert module in code, f"{name} is declared but never used"
    assert "yourdfpy" not in code and all("yourdfpy" not in r for r in PROJECT["dependencies"])


def test_typed_markers() -> None:
    assert (ROOT / "mechscrew" / "py.typed").is_file() and (ROOT / "urdf_ext" / "py.typed").is_file()
