"""The result of an assembly assessment: frozen values, read-only arrays."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.davies.screws import ScrewAxis

__all__ = ["Assembly", "FeatureShare", "LoopMisfit", "Misfits", "RedundancyShare", "Spread", "spread"]


@dataclass(frozen=True)
class Spread:
    """The spread of one misfit quantity over the builds.

    Attributes:
        rms: Root mean square [m or rad].
        p50: Median [m or rad].
        p95: 95th percentile [m or rad].
        max: Largest (``None`` for a prediction, which has no largest) [m or rad].
    """

    rms: float
    p50: float
    p95: float
    max: float | None


def spread(values: np.ndarray) -> Spread:
    """The spread of sampled values (0 for none)."""
    if values.size == 0:
        return Spread(0.0, 0.0, 0.0, 0.0)
    p50, p95 = np.percentile(values, [50.0, 95.0])
    return Spread(float(np.sqrt(np.mean(values**2))), float(p50), float(p95), float(values.max()))


@dataclass(frozen=True)
class Misfits:
    """A translation and a rotation misfit.

    Attributes:
        length_m: Of the translation misfit norm over all loops [m].
        angle_rad: Of the rotation misfit norm over all loops [rad].
    """

    length_m: Spread
    angle_rad: Spread


@dataclass(frozen=True)
class LoopMisfit:
    """One loop joint's misfit over the builds, at the joint, in its frame.

    Attributes:
        loop: The loop joint (or contact).
        misfit: Its translation [m] and rotation [rad] misfit.
        direction: (3,) the world direction of its RMS translation misfit (unit, or zero) [-].
    """

    loop: str
    misfit: Misfits
    direction: tuple[float, float, float]


@dataclass(frozen=True)
class RedundancyShare:
    """One self-stress state and the part of the misfit it takes up.

    Attributes:
        joint: The loop joint it is relieved at (its pivot).
        joints: The joints that carry it.
        kind: ``force``, ``couple`` or ``wrench``.
        axis: Its Poinsot axis at the pivot [m, m/rad].
        share: Its share of the misfit [-].
        p95_length_m: 95th percentile of its translation part [m].
        p95_angle_rad: 95th percentile of its rotation part [rad].
    """

    joint: str
    joints: tuple[str, ...]
    kind: str
    axis: ScrewAxis
    share: float
    p95_length_m: float
    p95_angle_rad: float


@dataclass(frozen=True)
class FeatureShare:
    """One tolerance's part of the misfit variance (first order).

    Attributes:
        joint: The joint.
        feature: ``parent``, ``child``, ``predecessor`` or ``successor``.
        body: The link the feature is on.
        kind: ``angle`` or ``length``.
        share: Its part of the misfit variance (in the least squares' metric: rad², (m / L)²) [-].
    """

    joint: str
    feature: str
    body: str
    kind: str
    share: float


@dataclass(frozen=True, eq=False)
class Assembly:
    """Will it assemble? The misfit of a mechanism's builds under manufacturing tolerances.

    Compared by identity (it holds arrays): compare its fields (``misfit``, ``lengths``, …).

    Attributes:
        model: Model name.
        source: The file it was read from.
        samples: Builds drawn.
        seed: Seed of the draws.
        tolerance: (angle [rad], length [m]) standard deviations of every feature's error
            (per-joint overrides aside).
        length: The characteristic length L [m].
        redundant_constraints: C_N at the pose (λ = 6) [-].
        reached: Builds whose best assembly was found near the pose (the others are left out).
        misfit: The sampled misfit.
        first_order: The first-order prediction (``max`` is ``None``).
        loops: Each loop joint's sampled misfit.
        per_redundancy: Each self-stress state's share, largest first.
        sensitivity: Each tolerance's share, largest first.
        clearance: (length [m], angle [rad]) of ``assembled_fraction``, or ``None``.
        assembled_fraction: Builds whose every loop's misfit fits within the clearance [-].
        lengths: (N,) each build's translation misfit norm [m] (NaN: not reached).
        angles: (N,) each build's rotation misfit norm [rad] (NaN: not reached).
        first_order_weights: The first-order norms' χ² weights (translation [m²], rotation
            [rad²]): each norm is distributed as √(Σ wᵢ zᵢ²), zᵢ standard normal.
        compared: The same builds of another model with the same joints (``--with``), or ``None``.
    """

    model: str
    source: str
    samples: int
    seed: int
    tolerance: tuple[float, float]
    length: float
    redundant_constraints: int
    reached: int
    misfit: Misfits
    first_order: Misfits
    loops: tuple[LoopMisfit, ...]
    per_redundancy: tuple[RedundancyShare, ...]
    sensitivity: tuple[FeatureShare, ...]
    clearance: tuple[float, float] | None
    assembled_fraction: float | None
    lengths: np.ndarray
    angles: np.ndarray
    first_order_weights: tuple[np.ndarray, np.ndarray]
    compared: Assembly | None = None
