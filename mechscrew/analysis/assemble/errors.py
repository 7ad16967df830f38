"""Manufacturing tolerances and the feature errors drawn from them.

A tolerance ``ANGLE[,LENGTH]`` means what it means in ``check``: ``ANGLE`` [rad] and ``LENGTH``
[m], the length defaulting to ``ANGLE`` × the mechanism's characteristic length. For an
assembly they are standard deviations: every joint feature's frame gets an independent
rigid error with normal components, three translations of standard deviation LENGTH along
its axes and a rotation vector of standard deviation ANGLE about its own origin.

Per-joint overrides are read from a sidecar TOML file (the file given to ``--contacts``)::

    [tolerance]                  # every joint's, when the command line gives no --tolerance
    angle = 1e-4                 # [rad]
    length = 1e-5                # [m]

    [tolerance.joints.B]         # joint B: both of its features
    length = 2e-6

Errors are drawn in blocks of :data:`BLOCK` samples, block ``b`` from its own generator
``numpy.random.default_rng([seed, b])``: a sample's errors depend on the seed and its index
only, never on how the samples are split among chunks or workers.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from mechscrew.exceptions import ConfigurationError

__all__ = ["BLOCK", "MAX_FILE_BYTES", "AssemblyTolerance", "draw", "nonnegative", "read_tolerances",
           "sigmas"]

#: Samples drawn from one generator [-].
BLOCK = 1024
#: Largest sidecar file read for its tolerances [bytes] (as urdf_ext reads sidecars).
MAX_FILE_BYTES = 1024 * 1024


def nonnegative(value: Any, what: str) -> float:
    """``value`` as a float, refused unless it is a finite number ≥ 0 (``what`` names it).

    Raises:
        ValueError: A bool, a non-number, a non-finite or a negative value.
    """
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(float(value)) \
            or float(value) < 0.0:
        raise ValueError(f"{what} {value!r} must be a finite number ≥ 0")
    return float(value)


@dataclass(frozen=True)
class AssemblyTolerance:
    """The manufacturing tolerance of every joint feature (standard deviations).

    Attributes:
        angle: Rotation of a feature about its origin [rad].
        length: Translation of a feature [m]; ``None``: ``angle`` × the characteristic length.
        joints: Per-joint overrides: joint name → (angle [rad] or ``None``, length [m] or ``None``).
    """

    angle: float = 0.0
    length: float | None = None
    joints: Mapping[str, tuple[float | None, float | None]] = field(default_factory=lambda: MappingProxyType({}))

    def __post_init__(self) -> None:
        object.__setattr__(self, "angle", nonnegative(self.angle, "tolerance angle [rad]"))
        if self.length is not None:
            object.__setattr__(self, "length", nonnegative(self.length, "tolerance length [m]"))
        checked = {}
        for name, (angle, length) in dict(self.joints).items():
            checked[str(name)] = (None if angle is None else nonnegative(angle, f"joint {name} tolerance angle [rad]"),
                                  None if length is None else nonnegative(length, f"joint {name} tolerance length [m]"))
        object.__setattr__(self, "joints", MappingProxyType(checked))

    def resolved(self, size: float, joint: str | None = None) -> tuple[float, float]:
        """(angle [rad], length [m]) of a joint's features in a mechanism of characteristic length ``size`` [m]."""
        angle = float(self.angle)
        length = float(self.length) if self.length is not None else angle * size
        if joint is not None and joint in self.joints:
            own_angle, own_length = self.joints[joint]
            angle = angle if own_angle is None else own_angle
            length = length if own_length is None else own_length
        return angle, length


def sigmas(tolerance: AssemblyTolerance, size: float, joints: Sequence[str]) -> np.ndarray:
    """(features, 6) standard deviations ``[θ; t]`` [rad, m] of features of the joints ``joints``."""
    out = np.empty((len(joints), 6))
    for k, joint in enumerate(joints):
        angle, length = tolerance.resolved(size, joint)
        out[k, :3], out[k, 3:] = angle, length
    return out


def draw(seed: int, block: int, count: int, scale: np.ndarray) -> np.ndarray:
    """(count, features, 6) feature errors of block ``block`` (count ≤ :data:`BLOCK`) [rad, m]."""
    rng = np.random.default_rng([int(seed), int(block)])
    return rng.standard_normal((count, *scale.shape)) * scale[None]


def read_tolerances(path: str | Path, base: AssemblyTolerance | None) -> AssemblyTolerance | None:
    """The tolerance of a sidecar TOML file's ``[tolerance]`` table: its joints over ``base``
    (the command line's), its own angle and length only without ``base``; ``None`` when neither gives one.

    Raises:
        ConfigurationError: The file cannot be read, or its table has unknown keys or bad values.
    """
    name = str(path)

    def refuse(where: str, problem: str, fix: str) -> ConfigurationError:
        return ConfigurationError(name, where, problem, fix, option="sidecar")

    file = Path(path)
    if not file.is_file() or file.stat().st_size > MAX_FILE_BYTES:
        raise refuse("file", f"is not a regular file of at most {MAX_FILE_BYTES:,} bytes", "give the sidecar TOML file")
    try:
        data = tomllib.loads(file.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as err:
        raise refuse("document", f"cannot be read as TOML ({' '.join(str(err).split())[:120]})",
                     "give a readable TOML file") from err
    table = data.get("tolerance")
    if table is None:
        return base
    if not isinstance(table, dict) or set(table) - {"angle", "length", "joints"}:
        raise refuse("[tolerance]", "holds keys other than angle, length and joints",
                     "write angle = RAD, length = M and [tolerance.joints.NAME] tables")

    def pair(values: Any, where: str) -> tuple[float | None, float | None]:
        if not isinstance(values, dict) or set(values) - {"angle", "length"}:
            raise refuse(where, "holds keys other than angle and length", "write angle = RAD, length = M")
        try:
            angle = None if "angle" not in values else nonnegative(values["angle"], "angle [rad]")
            length = None if "length" not in values else nonnegative(values["length"], "length [m]")
        except ValueError as err:
            raise refuse(where, str(err), "give finite numbers ≥ 0") from err
        return angle, length

    angle, length = pair({k: v for k, v in table.items() if k != "joints"}, "[tolerance]")
    joints = dict(base.joints) if base is not None else {}
    given = table.get("joints", {})
    if not isinstance(given, dict):
        raise refuse("[tolerance.joints]", "is not a table", "write [tolerance.joints.NAME] tables")
    for joint, values in given.items():
        joints[str(joint)] = pair(values, f"[tolerance.joints.{joint}]")
    if base is not None:
        return AssemblyTolerance(base.angle, base.length, joints)
    if angle is None and length is None:
        return None
    return AssemblyTolerance(angle or 0.0, length, joints)
