"""The actuation check: does locking the actuated joints leave the mechanism rigid?

With the actuated freedoms locked (one row each added to ``M_N``), the motions that
remain, apart from idle ones, are the mechanism's unactuated motions (under-actuated);
actuator rows that depend on the others and on the loops fight each other (redundant
actuation: their torques are not determined by the load).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.davies.network import motion
from mechscrew.davies.rank import rank_and_null_space
from mechscrew.exceptions import ConfigurationError
from mechscrew.utils import DEFAULT, PART, TINY, UNIT_RANK, Tolerances, renamed
from urdf_ext import ClosedLoopModel

__all__ = ["Actuation", "actuated_freedoms", "check_actuation", "declared_actuated"]


@dataclass(frozen=True)
class Actuation:
    """Result of the actuation check at one configuration.

    Attributes:
        actuated: Actuated joints.
        status: ``determinate``, ``under-actuated``, ``redundant`` or
            ``under-actuated, redundant``.
        remaining: Number of non-idle motions left with the actuators locked.
        remaining_motions: Freedoms taking part in each remaining motion.
        redundant: Number of actuators that fight the others.
        fighting: Actuators taking part in each fighting set.
    """

    actuated: tuple[str, ...]
    status: str
    remaining: int
    remaining_motions: tuple[tuple[str, ...], ...]
    redundant: int
    fighting: tuple[tuple[str, ...], ...]


def declared_actuated(model: ClosedLoopModel) -> tuple[str, ...]:
    """Joints the description declares actuated (``independent``, actuators, transmissions).

    Declared joints without a freedom in the model (a transmission on a fixed joint)
    are left out.
    """
    names = {f for tj in model.tree_joints for f in tj.freedom_names} | {tj.name for tj in model.tree_joints}
    names |= {f for loop in model.loops for f in loop.freedom_names} | {loop.name for loop in model.loops}
    return tuple(name for name, flag in model.independent.items() if flag and name in names)


def actuated_freedoms(model: ClosedLoopModel, names: Sequence[str], freedom_names: Sequence[str]) -> list[int]:
    """Freedom indices of the named joints (a multi-freedom joint gives all of its freedoms).

    Raises:
        ConfigurationError: A name is not a joint of the model.
    """
    out: list[int] = []
    for name in names:
        found = [f for f, fname in enumerate(freedom_names) if fname == name or fname.startswith(f"{name}:")]
        if not found:
            for tj in model.tree_joints:
                if tj.name == name:
                    found = [f for f, fname in enumerate(freedom_names) if fname in tj.freedom_names]
        if not found:
            raise ConfigurationError(
                model.source, name, "is not a joint of the model",
                "name actuated joints as the file does, for example " + ", ".join(list(freedom_names)[:4]),
                option="actuated",
            )
        out.extend(f for f in found if f not in out)
    return out


def _groups(vectors: np.ndarray, names: Sequence[str]) -> tuple[tuple[str, ...], ...]:
    groups = []
    for k in range(vectors.shape[1]):
        v = vectors[:, k]
        scale = float(np.abs(v).max()) if v.size else 0.0
        if scale > 0:
            groups.append(tuple(names[int(i)] for i in np.flatnonzero(np.abs(v) > PART * scale)))
    return tuple(groups)


@renamed(tol="thresholds")
def check_actuation(
    model: ClosedLoopModel,
    q: np.ndarray,
    actuated: Sequence[str],
    order: int = 6,
    thresholds: Tolerances = DEFAULT,
) -> Actuation:
    """Check an actuated set at a closed configuration.

    Args:
        model: The mechanism.
        q: A closed configuration.
        actuated: Names of the actuated joints.
        order: λ, 6 or 3.
        thresholds: Rank thresholds.

    Raises:
        ConfigurationError: An actuated name is not a joint of the model.
    """
    probe = pipeline_for(model, order, thresholds)
    freedoms = actuated_freedoms(model, actuated, probe.names)
    pipeline = pipeline_for(model, order, thresholds, tuple(freedoms))
    js = kinematics.screws(model, q)
    result = pipeline.evaluate(js)
    n_remaining = int(result.locked_remaining[0])
    twists = pipeline.scaled(js)[0]
    m_n = motion(pipeline.graph, twists, pipeline.freedom_edge, pipeline.couplings).M_N
    locks = np.zeros((len(freedoms), twists.shape[1]))
    locks[np.arange(len(freedoms)), freedoms] = 1.0
    stacked = np.vstack([m_n, locks])
    base = int(result.motion.rank[0])
    locked_rank = int(result.locked_rank[0])
    redundant = base - locked_rank
    fighting: tuple[tuple[str, ...], ...] = ()
    if redundant > 0:
        # Left null space of the stacked rows, read on the actuator rows.
        _, left = rank_and_null_space(stacked.T, thresholds)
        on_actuators = left[m_n.shape[0]:]
        u, sigma, _ = np.linalg.svd(on_actuators, full_matrices=False)
        keep = u[:, : int(np.sum(sigma > UNIT_RANK * max(float(sigma.max(initial=0.0)), TINY)))]
        fighting = _groups(keep, [probe.names[f] for f in freedoms])
    motions: tuple[tuple[str, ...], ...] = ()
    if n_remaining > 0:
        remaining = pipeline.null_space(q, locked=True)
        motions = _groups(remaining, probe.names)[:n_remaining]
    parts = []
    if n_remaining > 0:
        parts.append("under-actuated")
    if redundant > 0:
        parts.append("redundant")
    return Actuation(
        actuated=tuple(actuated),
        status=", ".join(parts) or "determinate",
        remaining=n_remaining,
        remaining_motions=motions,
        redundant=redundant,
        fighting=fighting,
    )
