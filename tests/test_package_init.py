"""``import mechscrew``: cheap (each public name imported on first use), the same public names."""

from __future__ import annotations

import subprocess
import sys

import pytest

import mechscrew


def test_importing_mechscrew_imports_no_analysis() -> None:
    code = ("import sys, mechscrew\n"
            "print(' '.join(sorted(m for m in ('numpy', 'pinocchio', 'scipy', 'networkx', 'urdf_ext') "
            "if m in sys.modules)))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == []


def test_every_public_name_is_the_object_of_its_module() -> None:
    from mechscrew.analysis.check import analyse
    from mechscrew.analysis.map.workspace import workspace_map
    from mechscrew.design import export
    from mechscrew.report import sweep as sweep_report

    for name in mechscrew.__all__:
        assert getattr(mechscrew, name) is not None, name
    assert mechscrew.analyse is analyse and mechscrew.map is workspace_map and mechscrew.export is export
    assert mechscrew.sweep_report is sweep_report and "map" not in mechscrew.__all__
    assert set(mechscrew.__all__) <= set(dir(mechscrew))


def test_an_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no_such_name"):
        mechscrew.no_such_name  # noqa: B018


def test_star_import_gives_every_public_name() -> None:
    names: dict[str, object] = {}
    exec("from mechscrew import *", names)  # noqa: S102
    assert set(mechscrew.__all__) <= set(names)


def test_the_typed_imports_the_lazy_table_and_all_name_the_same_objects() -> None:
    """The three lists of ``mechscrew/__init__.py`` (imports for type checkers, the lazy table,
    ``__all__``) cannot be derived from one another at no cost: they are held equal here."""
    import ast
    import importlib
    from pathlib import Path

    tree = ast.parse(Path(mechscrew.__file__).read_text(encoding="utf-8"))
    block = next(node for node in tree.body if isinstance(node, ast.If))
    typed = set()
    for node in block.body:
        if isinstance(node, ast.ImportFrom) and node.module is not None:
            for alias in node.names:
                name = alias.asname or alias.name
                assert getattr(mechscrew, name) is getattr(importlib.import_module(node.module), alias.name), name
                typed.add(name)
    assert typed | {"map"} == set(mechscrew._LAZY)
    assert sorted(mechscrew.__all__) == sorted(set(mechscrew._LAZY) - {"map"})
