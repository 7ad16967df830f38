"""Joint coordinates: reading and setting joint values, moving on the configuration manifold, units.

A configuration ``q`` is Pinocchio's (nq,) vector and a velocity its (nv,) vector: an
unbounded revolute has two coordinates (cos, sin) and one freedom, so joints are always
read through their slots (:class:`~mechscrew.kinematics.layout.JointSlot`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from mechscrew.kinematics.context import context_of, pin
from mechscrew.kinematics.layout import JointSlot
from urdf_ext import ClosedLoopModel

__all__ = ["coordinate_unit", "difference", "held_values", "integrate", "interpolate", "is_joint", "is_revolute",
           "joint_freedoms", "joint_name", "joint_values", "outside_limits", "perturb", "scaled_step",
           "set_joint_values", "sizes", "velocity_indices", "velocity_scale"]

#: A joint value beyond its limit by less than this fraction of the limits' size (at least 1)
#: is within it [-]: rounding of the value read from the file.
_LIMIT_SLACK = 1e-9


def integrate(model: ClosedLoopModel, q: np.ndarray, dv: np.ndarray) -> np.ndarray:
    """Configuration reached from ``q`` by the velocity increment ``dv`` (Pinocchio's integrate)."""
    return np.asarray(pin.integrate(model.tree, np.asarray(q, dtype=float), np.asarray(dv, dtype=float)))


def difference(model: ClosedLoopModel, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Velocity that takes ``q0`` to ``q1`` in unit time (Pinocchio's difference)."""
    return np.asarray(pin.difference(model.tree, np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)))


def interpolate(model: ClosedLoopModel, q0: np.ndarray, q1: np.ndarray, s: float) -> np.ndarray:
    """Configuration a fraction ``s`` of the way from ``q0`` to ``q1`` (Pinocchio's interpolate)."""
    return np.asarray(pin.interpolate(model.tree, np.asarray(q0, dtype=float), np.asarray(q1, dtype=float), s))


def perturb(model: ClosedLoopModel, q: np.ndarray, rng: np.random.Generator, size: float) -> np.ndarray:
    """A random configuration near ``q``: rotations by ~``size`` rad, translations by ~``size``·L."""
    context = context_of(model)
    dv = rng.normal(0.0, size, model.tree.nv)
    dv[context.translational] *= context.length
    return integrate(model, q, dv)


def _slot(model: ClosedLoopModel, name: str) -> JointSlot:
    """The named joint's slot (Pinocchio's own names, the universe included).

    Raises:
        KeyError: Unknown joint name.
    """
    return context_of(model).slot(name)


def set_joint_values(model: ClosedLoopModel, q: np.ndarray, values: Mapping[str, float | np.ndarray]) -> np.ndarray:
    """Copy of ``q`` (nq,), or of a stack (N, nq), with one-freedom tree joints set to ``values``
    [rad or m]: numbers, or (N,) arrays for a stack.

    Raises:
        KeyError: Unknown joint name.
        ValueError: The joint has more than one freedom.
    """
    out = np.array(q, dtype=float)
    for name, value in values.items():
        slot = _slot(model, name)
        if slot.nq == 1:
            out[..., slot.idx_q] = value
        elif slot.nq == 2:
            out[..., slot.idx_q], out[..., slot.idx_q + 1] = np.cos(value), np.sin(value)
        else:
            raise ValueError(name)
    return out


def joint_values(model: ClosedLoopModel, q: np.ndarray) -> dict[str, float]:
    """Value of every one-freedom tree joint [rad or m] (continuous joints as angles)."""
    out: dict[str, float] = {}
    for name, slot in context_of(model).joints.items():
        if slot.index == 0:
            continue
        if slot.nq == 1:
            out[name] = float(q[slot.idx_q])
        elif slot.nq == 2 and slot.nv == 1:
            out[name] = float(np.arctan2(q[slot.idx_q + 1], q[slot.idx_q]))
    return out


def held_values(model: ClosedLoopModel, q: np.ndarray, values: Mapping[str, float | np.ndarray]
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the one-freedom joints named in ``values`` are in ``q`` (nq,) or a stack (N, nq), and
    where ``values`` takes them [rad or m], as (..., d) arrays, with each joint's unit (d,) [-, or m]:
    the characteristic length for a translation, 1 for a rotation. A continuous joint's target is
    the angle nearest its value in ``q``.

    Raises:
        KeyError: Unknown joint name.
        ValueError: The joint has more than one freedom.
    """
    qs = np.asarray(q, dtype=float)
    context = context_of(model)
    here, there, unit = [], [], []
    for name, value in values.items():
        slot = context.slot(name)
        target = np.broadcast_to(np.asarray(value, dtype=float), qs.shape[:-1])
        if slot.nq == 1:
            here.append(qs[..., slot.idx_q])
            there.append(target)
            unit.append(context.length if context.translational[slot.idx_v] else 1.0)
        elif slot.nq == 2:
            angle = np.arctan2(qs[..., slot.idx_q + 1], qs[..., slot.idx_q])
            here.append(angle)
            there.append(angle + np.angle(np.exp(1j * (target - angle))))
            unit.append(1.0)
        else:
            raise ValueError(name)
    shape = (*qs.shape[:-1], len(here))
    if not here:
        return np.zeros(shape), np.zeros(shape), np.ones(0)
    return np.stack(here, axis=-1), np.stack(there, axis=-1), np.array(unit)


def velocity_indices(model: ClosedLoopModel, names: list[str]) -> list[int]:
    """Velocity indices of the named tree joints.

    Raises:
        KeyError: Unknown joint name.
    """
    out: list[int] = []
    for name in names:
        slot = _slot(model, name)
        out.extend(range(slot.idx_v, slot.idx_v + slot.nv))
    return out


def sizes(model: ClosedLoopModel) -> tuple[int, int]:
    """(nq, nv): configuration and velocity sizes of the model's tree."""
    return int(model.tree.nq), int(model.tree.nv)


def is_joint(model: ClosedLoopModel, name: str) -> bool:
    """Whether ``name`` is a joint of the tree (the universe is not)."""
    return name != "universe" and name in context_of(model).joints


def joint_freedoms(model: ClosedLoopModel, name: str) -> int:
    """Number of freedoms (nv) of the named tree joint.

    Raises:
        KeyError: Unknown joint name.
    """
    if not is_joint(model, name):
        raise KeyError(name)
    return _slot(model, name).nv


def joint_name(model: ClosedLoopModel, index: int) -> str:
    """Name of the tree's Pinocchio joint ``index`` (as couplings refer to joints)."""
    return str(model.tree.names[index])


def scaled_step(model: ClosedLoopModel, q0: np.ndarray, q1: np.ndarray, length: float) -> float:
    """Size of the step from ``q0`` to ``q1``: the largest joint motion [rad], translations
    divided by ``length`` [m]."""
    dv = difference(model, q0, q1)
    translational = context_of(model).translational
    scale = translational / length + ~translational
    return float(np.max(np.abs(dv) * scale)) if dv.size else 0.0


def velocity_scale(model: ClosedLoopModel) -> np.ndarray:
    """(nv,) the characteristic length [m] for each translation coordinate, 1 for the others: a
    velocity ``dv`` is ``velocity_scale · x`` for x in scaled units (rad, lengths / L)."""
    context = context_of(model)
    return np.where(context.translational, context.length, 1.0)


def is_revolute(model: ClosedLoopModel, name: str) -> bool:
    """Whether the named one-freedom tree joint turns (its coordinate is an angle [rad]).

    Raises:
        KeyError: Unknown joint name.
    """
    context = context_of(model)
    return not bool(context.translational[context.slot(name).idx_v])


def coordinate_unit(model: ClosedLoopModel, name: str) -> str:
    """The unit of a one-freedom tree joint's coordinate: ``rad`` when it turns, else ``m``."""
    return "rad" if is_revolute(model, name) else "m"


def outside_limits(model: ClosedLoopModel, values: Mapping[str, float]) -> list[tuple[str, float, float, float]]:
    """One-coordinate joints of ``values`` set outside the file's ``<limit>``: (joint, value, lower, upper) [rad or m].

    Joints without a coordinate of their own, unknown names and unlimited joints are
    left out (the caller reports unknown names).
    """
    tree = model.tree
    out = []
    for name, value in values.items():
        if not is_joint(model, name):
            continue
        slot = _slot(model, name)
        if slot.nq != 1:
            continue
        lower, upper = float(tree.lowerPositionLimit[slot.idx_q]), float(tree.upperPositionLimit[slot.idx_q])
        if not (np.isfinite(lower) and np.isfinite(upper)) or lower > upper or max(-lower, upper) > 1e300:
            continue
        slack = _LIMIT_SLACK * max(1.0, abs(lower), abs(upper))
        if value < lower - slack or value > upper + slack:
            out.append((name, float(value), lower, upper))
    return out
