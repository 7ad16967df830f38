"""Trajectory files: CSV with a header of joint names (driven values), or .npy configurations."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mechscrew import kinematics
from mechscrew.exceptions import TrajectoryError
from mechscrew.io import validate
from urdf_ext import ClosedLoopModel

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
        return validate.npy_trajectory(file, nq, name)
    rows = validate.csv_rows(file, name)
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
                raise TrajectoryError(name, i, f"cell {cell.strip()[:40]!r} in column {header[j]!r} is not a number",
                                      "write values in rad or m") from err
            if not math.isfinite(value) or abs(value) > validate.MAX_VALUE:
                raise TrajectoryError(name, i, f"cell {cell.strip()[:40]!r} is not a finite joint value within "
                                      f"±{validate.MAX_VALUE:g}", "write finite values [rad or m]")
            values[i - 2, j] = value
    return {joint: values[:, j] for j, joint in enumerate(header)}
