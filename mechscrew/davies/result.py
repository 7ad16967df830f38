"""The values an analysis returns: counts, idle freedoms, self-stresses, one pose's result."""

from __future__ import annotations

from dataclasses import dataclass

from mechscrew.davies.rank import Rank
from mechscrew.davies.screws import ScrewAxis

__all__ = ["Counts", "IdleFreedom", "PoseResult", "Redundancy"]


@dataclass(frozen=True)
class Counts:
    """The integers of a Davies analysis (names follow the report contract)."""

    order: int
    links: int
    joints: int
    loops: int
    gross_freedom: int
    gross_constraint: int
    gruebler_mobility: int
    motion_rank: int
    action_rank: int
    net_freedom: int
    redundant_constraints: int
    idle: int
    mobility: int


@dataclass(frozen=True)
class IdleFreedom:
    """An idle freedom: one group of links turning alone (a rod spinning between two ball joints).

    The group never holds the ground and joins at least two other links: a group that
    hangs from a single neighbour (a shaft in its bearings, an end effector) moving
    alone is an output, and its motion is mobility (see :mod:`mechscrew.davies.idle`).

    Attributes:
        link: The links that move, joined by ``+`` when the group has several.
        freedoms: Freedoms taking part in the motion.
        axis: Screw axis of the body's motion (direction, point [m], pitch [m/rad]).
    """

    link: str
    freedoms: tuple[str, ...]
    axis: ScrewAxis


@dataclass(frozen=True)
class Redundancy:
    """One self-stress state: a redundant constraint.

    Attributes:
        joint: Joint whose constraint it relieves (where a freedom would remove it).
        joints: Joints that carry the self-stress.
        kind: ``force``, ``couple`` or ``wrench`` (force with a pitch).
        axis: Poinsot axis of the wrench carried at ``joint`` [m, m/rad].
        description: For self-stresses through ground contacts, the contact forces
            that the model cannot determine ("contact FL normal force ↔ contact HR
            normal force"); empty otherwise.
        block: Block of ``M_N`` (loops sharing freedoms) the state lives in (−1: unknown).
    """

    joint: str
    joints: tuple[str, ...]
    kind: str
    axis: ScrewAxis
    description: str = ""
    block: int = -1


@dataclass(frozen=True)
class PoseResult:
    """Result of the analysis at one configuration."""

    counts: Counts
    idle_freedoms: tuple[IdleFreedom, ...]
    locked_freedoms: tuple[str, ...]
    independent_freedoms: tuple[str, ...]
    redundancies: tuple[Redundancy, ...]
    motion_margin: Rank
    action_margin: Rank

    @property
    def ambiguous(self) -> bool:
        """Whether either rank decision has too small a margin to trust."""
        return self.motion_margin.ambiguous or self.action_margin.ambiguous
