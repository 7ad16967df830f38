"""What a workspace-map file holds: its columns, its metadata items, and the checks that they agree.

The metadata is passed around as the NPZ holds it (name → small numpy array, :data:`META_NAMES`);
:func:`meta_json` and :func:`meta_arrays` turn it into the JSON a Parquet file keeps and back,
:func:`metadata_of` makes it for a new map and :func:`map_info` gives the fields of
:class:`mechscrew.WorkspaceMap` from it. :func:`check` tells a damaged file from a map.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from mechscrew.analysis.map.classes import CLASSES, INT_COLUMNS
from mechscrew.analysis.results import COUNTS
from mechscrew.analysis.tolerance import DesignTolerance
from mechscrew.exceptions import OutputError
from urdf_ext import ClosedLoopModel

__all__ = ["ADDED", "COLUMNS", "INT_COLUMNS", "META_NAMES", "SCHEMA", "check", "map_info", "meta_arrays",
           "meta_json", "metadata_of"]

SCHEMA = "mechscrew.map/1"
#: Columns of a map file besides the driven values (``values`` in the NPZ, one column a joint in Parquet).
COLUMNS = ("values", "q", "closed", *INT_COLUMNS, "distance", "code", "residual")
#: Float columns added after the first map files: a file without one reads it as NaN.
ADDED = ("residual",)

#: The metadata items of a map, as the NPZ holds them (name → small array); nothing else is read.
META_NAMES = ("schema", "model", "source", "driven", "shape", "class_names", "generic_keys", "generic", "actuated",
              "scattered", "tolerance")


def meta_json(meta: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """The metadata as plain JSON values (NaN length tolerance → null)."""
    length = float(meta["tolerance"][1])
    return {
        "schema": str(meta["schema"]), "model": str(meta["model"]), "source": str(meta["source"]),
        "driven": [str(x) for x in meta["driven"]], "shape": [int(x) for x in meta["shape"]],
        "class_names": [str(x) for x in meta["class_names"]],
        "generic": dict(zip((str(k) for k in meta["generic_keys"]), (int(v) for v in meta["generic"]), strict=True)),
        "actuated": [str(x) for x in meta["actuated"]], "scattered": bool(meta["scattered"]),
        "tolerance": {"angle": float(meta["tolerance"][0]), "length": None if np.isnan(length) else length},
    }


def meta_arrays(data: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The JSON metadata back as the NPZ holds it."""
    length = data["tolerance"]["length"]
    return {
        "schema": np.array(data["schema"]), "model": np.array(data["model"]), "source": np.array(data["source"]),
        "driven": np.array(data["driven"], dtype=str), "shape": np.array(data["shape"], dtype=np.int64),
        "class_names": np.array(data["class_names"], dtype=str),
        "generic_keys": np.array(list(data["generic"]), dtype=str),
        "generic": np.array(list(data["generic"].values()), dtype=np.int64),
        "actuated": np.array(data["actuated"], dtype=str), "scattered": np.array(bool(data["scattered"])),
        "tolerance": np.array([float(data["tolerance"]["angle"]), np.nan if length is None else float(length)]),
    }


def check(path: str | Path, meta: Mapping[str, np.ndarray], columns: Mapping[str, Any]) -> None:
    """That a map's metadata and columns agree: every item present and of its kind, every column
    N rows of its type (``values`` (N, d) for the d driven joints, ``q`` (N, nq)), a grid's shape of
    N cells and, for columns in memory or mapped, class codes within the class names.

    Raises:
        OutputError: They do not.
    """
    def bad(what: str) -> OutputError:
        return OutputError(str(path), f"is a damaged map ({what})", "give a file written by mechscrew map")

    missing = [name for name in META_NAMES if name not in meta]
    if missing:
        raise bad(f"no {missing[0]}")
    for name in ("schema", "model", "source", "scattered"):
        if np.asarray(meta[name]).ndim != 0:
            raise bad(f"{name} is not one value")
    if not np.asarray(meta["scattered"]).dtype == bool:
        raise bad("scattered is not true or false")
    for name in ("driven", "class_names", "generic_keys", "actuated"):
        if np.asarray(meta[name]).ndim != 1 or np.asarray(meta[name]).dtype.kind != "U":
            raise bad(f"{name} is not a list of names")
    for name in ("shape", "generic"):
        if np.asarray(meta[name]).ndim != 1 or np.asarray(meta[name]).dtype.kind not in "iu":
            raise bad(f"{name} is not a list of integers")
    if len(meta["generic"]) != len(meta["generic_keys"]):
        raise bad("generic counts and their names differ in number")
    tolerance = np.asarray(meta["tolerance"])
    if tolerance.shape != (2,) or tolerance.dtype.kind != "f":
        raise bad("tolerance is not an angle and a length")
    kinds = {"values": "f", "q": "f", "closed": "b", "distance": "f", "code": "iu", "residual": "f",
             **dict.fromkeys(INT_COLUMNS, "iu")}
    n = columns["code"].shape[0] if getattr(columns["code"], "ndim", 0) == 1 else -1
    if n < 0:
        raise bad("code is not a column")
    driven = len(meta["driven"])
    for name, kind in kinds.items():
        column = columns[name]
        if column.shape[0] != n or column.dtype.kind not in kind:
            raise bad(f"column {name} is not {n} rows of its type")
        expected = 2 if name in ("values", "q") else 1
        if column.ndim != expected or (name == "values" and column.shape[1] != driven):
            raise bad(f"column {name} has shape {column.shape}")
    if not bool(meta["scattered"]) and int(np.prod(np.asarray(meta["shape"]), dtype=object)) != n:
        raise bad(f"a grid of shape {tuple(int(x) for x in meta['shape'])} is not {n} rows")
    if isinstance(columns["code"], np.ndarray) and n:
        codes = np.asarray(columns["code"])
        if int(codes.min()) < 0 or int(codes.max()) >= len(meta["class_names"]):
            raise bad("a class code out of range")


def map_info(meta: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """A map's metadata (as the NPZ holds it, checked by :func:`check`) in the fields of
    :class:`mechscrew.WorkspaceMap` and :class:`mechscrew.LazyMap`: ``model``, ``source``,
    ``driven``, ``shape``, ``generic``, ``actuated``, ``tolerance``, ``scattered``, ``class_names``."""
    length = float(meta["tolerance"][1])
    return {
        "model": str(meta["model"]), "source": str(meta["source"]), "driven": tuple(str(x) for x in meta["driven"]),
        "shape": tuple(int(x) for x in meta["shape"]),
        "generic": dict(zip((str(k) for k in meta["generic_keys"]), (int(v) for v in meta["generic"]), strict=True)),
        "actuated": tuple(str(x) for x in meta["actuated"]),
        "tolerance": DesignTolerance(float(meta["tolerance"][0]), None if np.isnan(length) else length),
        "scattered": bool(meta["scattered"]), "class_names": tuple(str(x) for x in meta["class_names"]),
    }


def metadata_of(model: ClosedLoopModel, driven: tuple[str, ...], shape: tuple[int, ...], generic: Mapping[str, int],
                actuated: tuple[str, ...], tolerance: DesignTolerance, scattered: bool) -> dict[str, np.ndarray]:
    """The metadata of a new map, as the NPZ holds it."""
    return {
        "schema": np.array(SCHEMA), "model": np.array(model.name), "source": np.array(model.source),
        "driven": np.array(driven, dtype=str), "shape": np.array(shape, dtype=np.int64),
        "class_names": np.array(CLASSES, dtype=str), "generic_keys": np.array(COUNTS, dtype=str),
        "generic": np.array([generic[k] for k in COUNTS], dtype=np.int64),
        "actuated": np.array(actuated, dtype=str),
        "scattered": np.array(len(shape) != len(driven) or scattered),
        "tolerance": np.array([tolerance.angle, np.nan if tolerance.length is None else tolerance.length]),
    }
