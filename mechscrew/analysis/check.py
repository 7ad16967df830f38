"""The check: the Davies analysis at a configuration and at generic configurations nearby."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.actuation import Actuation, check_actuation, declared_actuated
from mechscrew.analysis.generic import nearby_configurations
from mechscrew.analysis.near import Nearness, nearness
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.analysis.tolerance import DEFAULT_ANGLE, DesignTolerance
from mechscrew.closure.pose import CLOSURE_TOL, close, residual_norm
from mechscrew.davies.result import PoseResult
from mechscrew.exceptions import ClosureError, ConfigurationError
from mechscrew.utils import DEFAULT, Tolerances, one_thread, renamed
from urdf_ext import ClosedLoopModel

__all__ = ["Analysis", "analyse"]


@dataclass(frozen=True)
class Analysis:
    """Result of :func:`analyse`.

    Attributes:
        model: Model name.
        source: File it was read from.
        configuration: Joint → value [rad or m] of the analysed configuration.
        closure_residual: Largest loop residual there (scaled) [-].
        local: Analysis at that configuration.
        generic: Analysis at the most generic nearby closed configuration.
        singular: Local and generic results differ.
        closure: Residual of every loop and coupling at the analysed configuration [-].
        reference_closure: The same at the file's reference configuration [-].
        actuation: The actuation check of the declared or given actuated joints, or
            ``None`` when there are none.
        generic_actuation: The same check at the generic nearby pose (it differs from
            ``actuation`` when the analysed pose is singular).
        base: ``fixed`` or ``floating``, with the reason when the file's format decided
            it (``floating (SDFormat: no joint to world)``).
        loops: Names of the loop joints (closures and contacts), in the file's order;
            the other keys of ``closure`` are couplings.
    """

    model: str
    source: str
    configuration: Mapping[str, float]
    closure_residual: float
    local: PoseResult
    generic: PoseResult
    singular: bool
    closure: Mapping[str, float] = field(default_factory=dict)
    reference_closure: Mapping[str, float] = field(default_factory=dict)
    actuation: Actuation | None = None
    generic_actuation: Actuation | None = None
    base: str = "fixed"
    near: Nearness | None = None
    loops: tuple[str, ...] = ()

    @property
    def ambiguous(self) -> bool:
        """Whether any rank decision had too small a margin, or is near at the default tolerance
        (:data:`~mechscrew.analysis.near.DEFAULT_ANGLE`)."""
        return self.local.ambiguous or self.generic.ambiguous or self.near_default

    @property
    def near_default(self) -> bool:
        """Whether a decision at the analysed pose is near at the default design tolerance."""
        if self.near is None:
            return False
        return any((d.distance < DEFAULT_ANGLE) if d.kept else (d.distance >= DEFAULT_ANGLE)
                   for d in self.near.decisions)

    @property
    def mobility(self) -> int:
        """Mobility at the analysed configuration: net freedom less idle freedoms [-]."""
        return self.local.counts.mobility

    @property
    def redundant_constraints(self) -> int:
        """C_N at the analysed configuration: redundant constraints (self-stress states) [-]."""
        return self.local.counts.redundant_constraints

    @property
    def net_freedom(self) -> int:
        """F_N at the analysed configuration: independent motions, idle freedoms included [-]."""
        return self.local.counts.net_freedom

    @property
    def idle(self) -> int:
        """Idle freedoms at the analysed configuration (a rod spinning between two balls) [-]."""
        return self.local.counts.idle


def _key(result: PoseResult) -> tuple[int, int, int]:
    c = result.counts
    return (c.net_freedom, c.redundant_constraints, c.idle)


@renamed(tol="thresholds")
def analyse(
    model: ClosedLoopModel,
    q: Mapping[str, float] | np.ndarray | None = None,
    order: int = 6,
    samples: int = 3,
    seed: int = 0,
    close_reference: bool = False,
    thresholds: Tolerances = DEFAULT,
    actuated: Sequence[str] | None = None,
    tolerance: DesignTolerance | None = None,
) -> Analysis:
    """Analyse a mechanism at a configuration and at generic closed configurations nearby.

    Args:
        model: The mechanism.
        q: A full configuration, or joint → value overrides of the reference pose
            (those joints are then held while the loops are closed), or ``None`` for
            the reference pose.
        order: λ, 6 or 3.
        samples: Number of random nearby closed configurations for the generic result.
        seed: Random seed of those samples.
        close_reference: Close the loops when the reference pose does not close,
            instead of refusing it.
        thresholds: Rank thresholds.
        actuated: Actuated joints to check; ``None`` checks the ones the file
            declares (``independent``, ``<actuator>``, ``<transmission>``).
        tolerance: Design tolerance of the near decisions and of the counts within it
            (default: :class:`~mechscrew.analysis.near.DesignTolerance`, 1e-9 rad).

    Raises:
        ClosureError: The configuration does not close (or cannot be closed).
        ConfigurationError: ``q`` names an unknown joint.
        PlanarityError: ``order == 3`` for a non-planar mechanism.
    """
    with one_thread():
        return _analyse(model, q, order, samples, seed, close_reference, thresholds, actuated, tolerance)


def _analyse(
    model: ClosedLoopModel,
    q: Mapping[str, float] | np.ndarray | None,
    order: int,
    samples: int,
    seed: int,
    close_reference: bool,
    thresholds: Tolerances,
    actuated: Sequence[str] | None,
    tolerance: DesignTolerance | None = None,
) -> Analysis:
    if isinstance(q, np.ndarray):
        start, fixed = np.asarray(q, dtype=float), {}
    else:
        fixed = dict(q or {})
        for name in fixed:
            if not kinematics.is_joint(model, name):
                known = [lp.name for lp in model.loops]
                hint = " (a loop joint has no coordinate)" if name in known else ""
                raise ConfigurationError(
                    model.source, name, f"is not a joint of the tree{hint}",
                    "name a <joint> of the file, for example "
                    + ", ".join(list(kinematics.joint_values(model, model.q_ref))[:4]),
                )
        start = np.array(model.q_ref)
    q_start = kinematics.set_joint_values(model, start, fixed)
    residual, loop = residual_norm(model, q_start)
    if residual < CLOSURE_TOL:
        q_closed = q_start
    elif fixed or close_reference:
        q_closed = np.array(close(model, start, fixed).q)
    else:
        raise ClosureError(
            model.source, loop, residual,
            "fix the file's reference pose, or solve closure from it", ClosureError.AT_REFERENCE,
        )
    residual, _ = residual_norm(model, q_closed)
    closure = kinematics.loop_residuals(model, q_closed).per_owner()
    reference = kinematics.loop_residuals(model, model.q_ref).per_owner()
    pipeline = pipeline_for(model, order, thresholds)
    rng = np.random.default_rng(seed)
    nearby = nearby_configurations(model, q_closed, samples, rng) if samples > 0 else []
    # Idle spins are decided structural near this pose (it may lie on another assembly branch
    # than the file's reference pose), at the same nearby configurations as the generic counts.
    search = pipeline.idle_near(q_closed, np.stack(nearby)) if nearby else pipeline.idle
    local = pipeline.pose(q_closed, search)
    near = nearness(pipeline, q_closed, tolerance or DesignTolerance(), local.counts.idle, local.counts.motion_rank)
    generic = local
    generic_q = q_closed
    if nearby:  # trees too: their counts at the pose are compared with those a little way off
        # Counts of every nearby pose in one stack; the named results only at the most generic.
        stack = pipeline.evaluate(np.stack(nearby), idle_search=search)
        best = min(range(len(nearby)), key=lambda k: (-int(stack.motion.rank[k]), int(stack.idle[k])))
        c = local.counts
        if (int(stack.motion.rank[best]), -int(stack.idle[best])) > (c.motion_rank, -c.idle):
            generic_q = nearby[best]
            generic = pipeline.pose(generic_q, search)
    chosen = tuple(actuated) if actuated is not None else declared_actuated(model)
    actuation = check_actuation(model, q_closed, chosen, order, thresholds) if chosen else None
    generic_actuation = actuation
    if chosen and generic is not local:
        generic_actuation = check_actuation(model, generic_q, chosen, order, thresholds)
    return Analysis(
        model=model.name,
        source=model.source,
        base=model.base,
        loops=tuple(lp.name for lp in model.loops),
        configuration=kinematics.joint_values(model, q_closed),
        closure_residual=residual,
        local=local,
        generic=generic,
        singular=_key(local) != _key(generic),
        closure=MappingProxyType(closure),
        reference_closure=MappingProxyType(reference),
        actuation=actuation,
        generic_actuation=generic_actuation,
        near=near,
    )
