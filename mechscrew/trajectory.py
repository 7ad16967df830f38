"""Trajectory files: CSV with a header of joint names (driven values), or .npy configurations."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from urdf_ext import ClosedLoopModel

from . import kinematics
from .exceptions import TrajectoryError

__all__ = ["read_trajectory"]


def read_trajectory(path: str | Path, model: ClosedLoopModel) -> dict[str, np.ndarray] | np.ndarray:
    """Read a trajectory: CSV with a header of joint names (driven values), or .npy (N, nq).

    Raises:
        TrajectoryError: Unreadable file, unknown joint, wrong column count, a
            non-numeric or non-finite cell, fewer than two samples; names file and line.
    """
    file = Path(path)
    name = str(path)
    nq, _ = kinematics.sizes(model)
    if file.suffix == ".npy":
        try:
            array = np.load(file, allow_pickle=False)
        except (OSError, ValueError) as err:
            raise TrajectoryError(name, None, f"cannot be read as .npy ({err})", "save an (N, nq) float array") from err
        if array.ndim != 2 or array.shape[1] != nq or array.shape[0] < 2:
            raise TrajectoryError(name, None, f"has shape {array.shape}",
                                  f"give an (N, {nq}) array of configurations with N ≥ 2")
        if not np.all(np.isfinite(array)):
            raise TrajectoryError(name, None, "contains NaN or inf", "give finite configurations")
        return np.asarray(array, dtype=float)
    try:
        with file.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError) as err:
        raise TrajectoryError(name, None, f"cannot be read ({err})", "give a CSV file with a header row") from err
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if len(rows) < 3:
        raise TrajectoryError(name, None, "has fewer than two samples", "give a header and at least two rows")
    header = [c.strip() for c in rows[0]]
    for joint in header:
        if not kinematics.is_joint(model, joint):
            raise TrajectoryError(name, 1, f"column {joint!r} is not a joint of the model",
                                  "name one-freedom joints of the file in the header")
        if kinematics.joint_freedoms(model, joint) != 1:
            raise TrajectoryError(name, 1, f"column {joint!r} is not a one-freedom joint",
                                  "drive revolute or prismatic joints")
    if len(set(header)) != len(header):
        raise TrajectoryError(name, 1, "a joint appears twice in the header", "give each joint one column")
    values = np.empty((len(rows) - 1, len(header)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise TrajectoryError(name, i, f"has {len(row)} cells for {len(header)} columns",
                                  "give one value per header column")
        for j, cell in enumerate(row):
            try:
                value = float(cell)
            except ValueError as err:
                raise TrajectoryError(name, i, f"cell {cell.strip()!r} in column {header[j]!r} is not a number",
                                      "write values in rad or m") from err
            if not math.isfinite(value):
                raise TrajectoryError(name, i, f"cell {cell.strip()!r} is not finite", "write finite values")
            values[i - 2, j] = value
    return {joint: values[:, j] for j, joint in enumerate(header)}
