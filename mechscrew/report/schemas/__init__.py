"""JSON Schemas (draft 2020-12) of every JSON output, shipped with the package.

``mechscrew.report/1`` (``check --format json``), ``mechscrew.sweep/1``,
``mechscrew.suggest/1``, ``mechscrew.sample/1``, ``mechscrew.export/1`` (``export --to
pinocchio``), ``mechscrew.assemble/1`` and the listings of ``robots`` and ``models`` (``--format json``). The files
sit beside this module (``mechscrew/schemas/report-1.json``, …); :func:`schema` reads one,
:func:`validate` checks data against it with the ``jsonschema`` package (not a dependency
of mechscrew: ``pip install jsonschema``).
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Any

__all__ = ["FILES", "schema", "validate"]

#: Contract name → schema file.
FILES: dict[str, str] = {
    "mechscrew.report/1": "report-1.json",
    "mechscrew.sweep/1": "sweep-1.json",
    "mechscrew.suggest/1": "suggest-1.json",
    "mechscrew.sample/1": "sample-1.json",
    "mechscrew.export/1": "export-1.json",
    "mechscrew.assemble/1": "assemble-1.json",
    "mechscrew.robots/1": "robots-1.json",
    "mechscrew.models/1": "models-1.json",
}


@cache
def _text(file: str) -> str:
    return resources.files(__name__).joinpath(file).read_text(encoding="utf-8")


def schema(name: str) -> dict[str, Any]:
    """The JSON Schema of contract ``name`` (``mechscrew.report/1``), as a new dict.

    Raises:
        KeyError: No such contract.
    """
    data: dict[str, Any] = json.loads(_text(FILES[name]))
    return data


def validate(data: Any, name: str | None = None) -> None:
    """Check ``data`` against its schema: ``name``, else the contract its ``schema`` field names.

    Raises:
        KeyError: No such contract (or ``data`` names none).
        jsonschema.ValidationError: ``data`` breaks the contract.
    """
    import jsonschema
    from referencing import Registry, Resource

    chosen = name if name is not None else data["schema"]
    registry: Registry[Any] = Registry().with_resources(
        (doc["$id"], Resource.from_contents(doc)) for doc in (schema(n) for n in FILES))
    validator = jsonschema.Draft202012Validator(schema(chosen), registry=registry)
    error = jsonschema.exceptions.best_match(validator.iter_errors(data))
    if error is not None:
        raise error
