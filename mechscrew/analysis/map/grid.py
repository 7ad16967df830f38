"""The driven values of a workspace map: a grid's axes (``--grid``) or scattered samples, parsed and checked."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from mechscrew import kinematics
from mechscrew.exceptions import ConfigurationError, TrajectoryError
from mechscrew.io import validate
from urdf_ext import ClosedLoopModel

__all__ = ["MAX_SCATTERED", "check_driven", "driven_values", "parse_grid", "row_values"]

#: Most scattered samples in one map (a grid goes to MAX_CONFIGURATIONS).
MAX_SCATTERED = 10_000_000


def parse_grid(spec: str | Sequence[str], source: str = "grid") -> dict[str, np.ndarray]:
    """``NAME=a:b:n[,NAME=a:b:n...]`` → joint → n values from a to b [rad or m].

    Raises:
        TrajectoryError: The text is malformed, a count is below 2 or a joint given twice.
    """
    items = [part.strip() for text in ([spec] if isinstance(spec, str) else spec) for part in text.split(",")]
    out: dict[str, np.ndarray] = {}
    for item in items:
        name, _, rest = item.partition("=")
        fields = rest.split(":")
        if not name.strip() or len(fields) != 3:
            raise TrajectoryError(source, None, f"{item!r} is not NAME=START:STOP:COUNT",
                                  "give e.g. O=0:3.14:50,D=-1:1:20", hint="grid.example")
        try:
            a, b, n = float(fields[0]), float(fields[1]), int(fields[2])
        except ValueError:
            raise TrajectoryError(source, None, f"{item!r}: START and STOP are numbers [rad or m], COUNT an integer",
                                  "give e.g. O=0:3.14:50") from None
        a = validate.value(a, source, "START")
        b = validate.value(b, source, "STOP")
        if not 2 <= n <= validate.MAX_SAMPLES:
            raise TrajectoryError(source, None, f"{item!r}: COUNT must lie in [2, {validate.MAX_SAMPLES}]",
                                  "give a count of grid values per joint")
        if name.strip() in out:
            raise TrajectoryError(source, None, f"{name.strip()} is given twice", "give each joint once")
        if a == b:
            raise TrajectoryError(source, None, f"{item!r}: START and STOP are equal",
                                  "give an axis of some width (or leave the joint out of the grid)")
        out[name.strip()] = np.linspace(a, b, n)
    return out


def check_driven(model: ClosedLoopModel, names: Sequence[str], option: str) -> None:
    """That every driven joint is a one-freedom joint of the tree.

    Raises:
        ConfigurationError: One is not.
    """
    for joint in names:
        if not kinematics.is_joint(model, joint) or kinematics.joint_freedoms(model, joint) != 1:
            raise ConfigurationError(model.source, joint, "is not a one-freedom joint of the tree",
                                     "give a revolute or prismatic <joint> of the file to drive", option=option,
                                     hint=f"{option}.joint")


def row_values(axes: Sequence[np.ndarray], rows: np.ndarray) -> np.ndarray:
    """(len(rows), d) grid values of the given C-order rows."""
    index = np.unravel_index(rows, tuple(a.size for a in axes))
    return np.stack([a[i] for a, i in zip(axes, index, strict=True)], axis=1)


def driven_values(grid: Mapping[str, Sequence[float]] | Mapping[str, np.ndarray] | None,
                  samples: Mapping[str, Sequence[float]] | Mapping[str, np.ndarray] | None
                  ) -> tuple[tuple[str, ...], list[np.ndarray]]:
    """The driven joints and their values [rad or m]: a grid's axes, or the N values of each joint.

    Raises:
        TrajectoryError: Neither or both given, no values, samples of different counts, or a
            grid axis that is not strictly increasing or decreasing.
    """
    if (grid is None) == (samples is None):
        raise TrajectoryError("map", None, "give a grid or samples", "give exactly one of grid and samples")
    given = grid if grid is not None else samples
    assert given is not None
    driven = tuple(given)
    limit = MAX_SCATTERED if samples is not None else validate.MAX_SAMPLES
    columns = [validate.samples(np.asarray(given[j], dtype=float).reshape(-1, 1), "map", "driven values", limit,
                                "split the samples into several maps")[:, 0] for j in driven]
    if not driven or any(c.size < 1 for c in columns):
        raise TrajectoryError("map", None, "no driven values", "give at least one joint with values")
    if samples is not None and len({c.size for c in columns}) != 1:
        raise TrajectoryError("samples", None, "the driven joints have different numbers of values",
                              "give every joint the same count")
    if grid is not None:  # continuation walks each axis in the order given: it must be a path
        for joint, axis in zip(driven, columns, strict=True):
            steps = np.diff(axis)
            if axis.size > 1 and not (np.all(steps > 0) or np.all(steps < 0)):
                raise TrajectoryError("map", None, f"the grid values of {joint} are not strictly increasing or "
                                      "decreasing", "give each axis sorted, without repeated values (np.linspace)")
    return driven, columns
