"""A design or manufacturing tolerance: the size of a joint change that counts as zero.

Its angle bounds what :mod:`mechscrew.analysis.distances` measures: first-order changes are taken at
their word up to :data:`FAR_DISTANCE`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["DEFAULT_ANGLE", "DEFAULT_TOLERANCE", "FAR_DISTANCE", "SMALLEST_ANGLE", "DesignTolerance"]

#: Default design tolerance [rad]: tight, so that only decisions within rounding error are near.
DEFAULT_ANGLE = 1e-9
#: Largest first-order change taken at its word [rad, / L]; larger ones are reported as infinite.
FAR_DISTANCE = 0.3
#: Smallest design tolerance taken [rad]: below it, rounding of the first-order distances dominates.
SMALLEST_ANGLE = 1e-12

@dataclass(frozen=True)
class DesignTolerance:
    """A design or manufacturing tolerance.

    Attributes:
        angle: Axis rotation that counts as zero [rad].
        length: Axis displacement that counts as zero [m]; ``None``: ``angle`` × the
            mechanism's characteristic length.
    """

    angle: float = DEFAULT_ANGLE
    length: float | None = None

    def __post_init__(self) -> None:
        # Up to the reach of the first-order distances: beyond it no decision is searched.
        if not (isinstance(self.angle, float | int) and SMALLEST_ANGLE <= float(self.angle) <= FAR_DISTANCE):
            raise ValueError(f"tolerance angle {self.angle!r} must lie in [{SMALLEST_ANGLE:g}, {FAR_DISTANCE}] rad "
                             "(distances are first order up to there)")
        if self.length is not None and not (isinstance(self.length, float | int) and float(self.length) > 0.0
                                            and math.isfinite(float(self.length))):
            raise ValueError(f"tolerance length {self.length!r} must be a positive length [m]")

    def resolved(self, length: float) -> tuple[float, float]:
        """(angle [rad], length [m]) with the default length for a mechanism of size ``length``."""
        return float(self.angle), float(self.length) if self.length is not None else float(self.angle) * length

    def describe(self, length: float) -> str:
        """``1e-09 rad`` or ``1e-09 rad, 2e-06 m``."""
        angle, span = self.resolved(length)
        return f"{angle:.3g} rad" if self.length is None else f"{angle:.3g} rad, {span:.3g} m"


#: The default design tolerance.
DEFAULT_TOLERANCE = DesignTolerance()


