"""Validation of untrusted numbers and files before the analysis sees them.

Trajectory files come from pull requests like the descriptions: an ``.npy`` header may
claim 1e11 rows, a CSV cell may be megabytes long, a value may be 1e308. Everything here
is checked before memory is allocated or a bisection starts, and refused with a
:class:`~mechscrew.exceptions.TrajectoryError` naming the file, the line and the fix.

Bounds (stated in the README):

- :data:`MAX_SAMPLES` rows in a trajectory or a ``--drive`` (larger sweeps are refused,
  not streamed: each sample costs a closure solve);
- :data:`MAX_VALUE` for every joint value [rad or m], the same bound as the readers'
  (``urdf_ext``) on lengths and angles;
- transitions are located to the given tolerance, but never below the spacing of
  floating-point numbers, so a bisection always ends (about 50 halvings at most).
"""

from __future__ import annotations

import csv
import math
import stat
import tokenize
import warnings
from pathlib import Path

import numpy as np

from mechscrew.exceptions import TrajectoryError
from mechscrew.io.text import one_line

__all__ = ["MAX_SAMPLES", "MAX_TRAJECTORY_BYTES", "MAX_VALUE", "csv_rows", "location_tol", "npy_trajectory",
           "regular_file", "samples", "value"]

#: Most samples in one sweep (trajectory rows or ``--drive`` COUNT).
MAX_SAMPLES = 100_000
#: Largest joint value accepted [rad or m].
MAX_VALUE = 1e6
#: Largest trajectory file read [bytes].
MAX_TRAJECTORY_BYTES = 256 * 1024 * 1024


def value(number: float, source: str, what: str, fix: str = "give finite values within ±1e6 [rad or m]") -> float:
    """``number`` if finite and within ±:data:`MAX_VALUE`.

    Raises:
        TrajectoryError: Otherwise, naming ``what``.
    """
    if not math.isfinite(number) or abs(number) > MAX_VALUE:
        raise TrajectoryError(source, None, f"{what} {number:g} is not a physical joint value", fix)
    return number


def samples(array: np.ndarray, source: str, what: str = "configuration values", limit: int = MAX_SAMPLES,
            split: str = "split the motion into shorter sweeps") -> np.ndarray:
    """``array`` if it has at most ``limit`` rows of finite values within ±:data:`MAX_VALUE`.

    Raises:
        TrajectoryError: Too many rows (``split`` says what to do), or a non-finite or
            non-physical value (its row is named).
    """
    if array.shape[0] > limit:
        raise TrajectoryError(source, None, f"has {array.shape[0]:,} samples; at most {limit:,} are analysed", split)
    bad = ~np.isfinite(array) | (np.abs(np.where(np.isfinite(array), array, 0.0)) > MAX_VALUE)
    if bad.any():
        row = int(np.flatnonzero(bad.any(axis=tuple(range(1, array.ndim))) if array.ndim > 1 else bad)[0])
        raise TrajectoryError(source, None, f"sample {row + 1} has {what} that are NaN, inf or beyond ±{MAX_VALUE:g}",
                              "give finite joint values [rad or m]")
    return array


def location_tol(given: float, span: float, values: np.ndarray | None = None) -> float:
    """Bisection tolerance in the fractional sample index, never below float spacing.

    Args:
        given: Location tolerance in the driven coordinate [rad or m].
        span: Change of the driven coordinate over one sample step [rad or m].
        values: Driven values, whose own spacing bounds the useful resolution.

    Returns:
        A tolerance in (0, 1] that a bisection on [0, 1] (or a golden-section search on
        [0, 2]) reaches in at most about 55 steps.
    """
    floor = 4.0 * float(np.spacing(2.0))
    if values is not None and values.size and span > 0:
        floor = max(floor, 4.0 * float(np.spacing(np.max(np.abs(values)))) / span)
    if not (math.isfinite(given) and math.isfinite(span)) or span <= 0:
        return floor
    return min(1.0, max(given / span, floor))


def regular_file(file: Path, source: str) -> None:
    """Refuse anything but an existing regular file (a FIFO would block the read, a device never end).

    Raises:
        TrajectoryError: Missing, a directory, a FIFO or a device.
    """
    try:
        mode = file.stat().st_mode
    except OSError as err:
        raise TrajectoryError(source, None, f"cannot be read ({err.strerror or err})", "check the path") from err
    if not stat.S_ISREG(mode):
        raise TrajectoryError(source, None, "is not a regular file (a directory, FIFO or device)",
                              "give a .csv or .npy file")


def npy_trajectory(file: Path, nq: int, source: str) -> np.ndarray:
    """Read an ``(N, nq)`` float ``.npy`` file, its header checked before any data is read.

    Raises:
        TrajectoryError: Not an ``.npy`` file (an ``.npz`` renamed, say), a dtype that
            is not real numbers (strings, records, complex, objects), a shape other
            than ``(N, nq)``, more than :data:`MAX_SAMPLES` rows, a file shorter than
            its header says, NaN, inf or values beyond ±:data:`MAX_VALUE`.
    """
    fix = f"save an (N, {nq}) float array with numpy.save"
    regular_file(file, source)
    with warnings.catch_warnings():  # numpy warns on headers it must repair: refused as malformed
        warnings.simplefilter("error")
        return _npy(file, nq, source, fix)


def _npy(file: Path, nq: int, source: str, fix: str) -> np.ndarray:
    try:
        with file.open("rb") as handle:
            try:
                version = np.lib.format.read_magic(handle)
            except ValueError as err:
                raise TrajectoryError(source, None, "is not an .npy file (an .npz archive or another format?)",
                                      fix) from err
            if version == (1, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(handle)
            elif version == (2, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_2_0(handle)
            else:
                raise TrajectoryError(source, None, f"is an .npy file of version {version}", fix)
            offset = handle.tell()
        size = file.stat().st_size
    except OSError as err:
        raise TrajectoryError(source, None, f"cannot be read ({err.strerror or err})", fix) from err
    except (ValueError, SyntaxError, TypeError, KeyError, RecursionError, tokenize.TokenError, Warning) as err:
        raise TrajectoryError(source, None, "has a malformed .npy header", fix) from err
    if dtype.hasobject or dtype.fields is not None or dtype.shape != () or dtype.kind not in "fiu":
        raise TrajectoryError(source, None, f"holds {dtype.str} values, not real numbers", fix)
    if len(shape) != 2 or shape[1] != nq or shape[0] < 2:
        raise TrajectoryError(source, None, f"has shape {tuple(shape)}",
                              f"give an (N, {nq}) array of configurations with N ≥ 2")
    if shape[0] > MAX_SAMPLES:
        raise TrajectoryError(source, None, f"has {shape[0]} samples; at most {MAX_SAMPLES} are analysed",
                              "split the motion into shorter sweeps")
    if offset + shape[0] * shape[1] * dtype.itemsize > size:
        raise TrajectoryError(source, None, f"is shorter than its header says ({shape[0]} × {shape[1]} values)",
                              "save the array again")
    try:
        array = np.load(file, allow_pickle=False, mmap_mode="r")
        data = np.array(array, dtype=float)
    except (OSError, ValueError, Warning) as err:
        raise TrajectoryError(source, None, "cannot be read as .npy", fix) from err
    return samples(data, source)


def csv_rows(file: Path, source: str) -> list[list[str]]:
    """Rows of a CSV file, at most :data:`MAX_SAMPLES` of them after the header.

    Raises:
        TrajectoryError: Unreadable, not UTF-8, too large, more rows than allowed, or a
            cell longer than the csv module's field limit (131,072 characters); the line is named.
    """
    rows: list[list[str]] = []
    reader = None
    regular_file(file, source)
    try:
        if file.stat().st_size > MAX_TRAJECTORY_BYTES:
            raise TrajectoryError(source, None, f"is larger than {MAX_TRAJECTORY_BYTES} bytes",
                                  "split the motion into shorter sweeps")
        with file.open(newline="", encoding="utf-8") as handle:
            reader = csv.reader(handle)
            for row in reader:
                if row and any(cell.strip() for cell in row):
                    rows.append(row)
                    if len(rows) > MAX_SAMPLES + 1:
                        raise TrajectoryError(source, reader.line_num, f"has more than {MAX_SAMPLES} samples",
                                              "split the motion into shorter sweeps")
    except csv.Error as err:
        line = reader.line_num if reader is not None else None
        raise TrajectoryError(source, line, f"cannot be read as CSV ({err})",
                              "write one number per cell, separated by commas") from err
    except (OSError, UnicodeDecodeError) as err:
        raise TrajectoryError(source, None, f"cannot be read ({one_line(str(err))[:200]})",
                              "give a UTF-8 CSV file with a header row") from err
    return rows
