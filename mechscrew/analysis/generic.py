"""Generic configurations near a pose: where the structure of a mechanism shows, not its pose.

A pose can line axes up (a straight arm, a humanoid's knees coaxial in double support):
motions then exist that the mechanism does not have a little way off. Random closed
configurations a small distance away are generic with probability one: the analysis reads
its ``generic`` counts there, and the idle search decides there which groups turn idly by
their structure (rule (d) of :mod:`mechscrew.davies.idle`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from mechscrew import kinematics
from mechscrew.closure.pose import close
from mechscrew.exceptions import ClosureError
from urdf_ext import ClosedLoopModel

__all__ = ["GENERIC_SAMPLES", "GENERIC_STEP", "generic_configurations", "nearby_configurations"]

#: Generic configurations taken per model, and the size of the random step to each [rad, or L].
GENERIC_SAMPLES = 2
GENERIC_STEP = 0.05


def nearby_configurations(model: ClosedLoopModel, q: np.ndarray, count: int, rng: np.random.Generator,
                          size: float = GENERIC_STEP) -> list[np.ndarray]:
    """Up to ``count`` closed configurations a random step away from ``q`` (nq,): rotations by
    ~``size`` rad, translations by ~``size``·L, each then closed (those that do not close are left
    out). For an open tree the steps themselves."""
    out = []
    for _ in range(count):
        trial = kinematics.perturb(model, q, rng, size)
        if not model.loops:
            out.append(trial)
            continue
        try:
            out.append(np.array(close(model, trial).q))
        except ClosureError:
            continue
    return out


@lru_cache(maxsize=32)
def generic_configurations(model: ClosedLoopModel) -> np.ndarray:
    """(K, nq) generic closed configurations near the model's reference pose (read-only).

    Seeded, so the same model always gets the same ones. When none of the steps closes (a
    mechanism that cannot be assembled near its reference pose), the steps themselves are
    returned unclosed: the geometry of each group's joints is still that of the mechanism.
    """
    rng = np.random.default_rng(0)
    q_ref = np.asarray(model.q_ref, dtype=float)
    found = nearby_configurations(model, q_ref, GENERIC_SAMPLES, rng)
    if not found:
        rng = np.random.default_rng(0)
        found = [kinematics.perturb(model, q_ref, rng, GENERIC_STEP) for _ in range(GENERIC_SAMPLES)]
    out = np.stack(found)
    out.setflags(write=False)
    return out
