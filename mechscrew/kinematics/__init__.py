"""The Pinocchio bridge: joint screws and loop residuals at a configuration.

This package holds the only modules of :mod:`mechscrew` that import Pinocchio. Pinocchio's
motions are ``[v; ω]``; everything returned here is ``[ω; v]`` at the world origin.

- :mod:`~mechscrew.kinematics.context`: one model's tables, computed once, and a Pinocchio
  ``Data`` per thread (:func:`context_of`);
- :mod:`~mechscrew.kinematics.layout`: the joints' slots in ``q`` and ``v``, the freedoms' columns;
- :mod:`~mechscrew.kinematics.joint_screws`: joint screws, loop frames and joint centres at configurations;
- :mod:`~mechscrew.kinematics.residuals`: how far the loops and couplings are from closing;
- :mod:`~mechscrew.kinematics.coordinates`: joint values, steps on the configuration manifold, units;
- :mod:`~mechscrew.kinematics.anchors`: a loop as Pinocchio's constraint model;
- :mod:`~mechscrew.kinematics.from_pinocchio`: a closed-loop model from Pinocchio's.
"""

from __future__ import annotations

from mechscrew.kinematics.anchors import anchor_constraint
from mechscrew.kinematics.context import (
    SUBGROUP,
    Context,
    characteristic_centre,
    characteristic_length,
    context_of,
    pin,
    workspace,
)
from mechscrew.kinematics.coordinates import (
    coordinate_unit,
    difference,
    held_values,
    integrate,
    interpolate,
    is_joint,
    is_revolute,
    joint_freedoms,
    joint_name,
    joint_values,
    outside_limits,
    perturb,
    scaled_step,
    set_joint_values,
    sizes,
    velocity_indices,
    velocity_scale,
)
from mechscrew.kinematics.joint_screws import JointScrews, gather, link_placements, screws, tree_columns
from mechscrew.kinematics.residuals import (
    LoopResiduals,
    coupling_errors,
    coupling_matrix,
    loop_errors,
    loop_residual,
    loop_residuals,
    loop_velocities,
    relative_placements,
    rotation_vector,
)

__all__ = [
    "SUBGROUP",
    "Context",
    "JointScrews",
    "LoopResiduals",
    "anchor_constraint",
    "characteristic_centre",
    "characteristic_length",
    "context_of",
    "coordinate_unit",
    "coupling_errors",
    "coupling_matrix",
    "difference",
    "gather",
    "held_values",
    "integrate",
    "interpolate",
    "is_joint",
    "is_revolute",
    "joint_freedoms",
    "joint_name",
    "joint_values",
    "link_placements",
    "loop_errors",
    "loop_residual",
    "loop_residuals",
    "loop_velocities",
    "outside_limits",
    "perturb",
    "pin",
    "relative_placements",
    "rotation_vector",
    "scaled_step",
    "screws",
    "set_joint_values",
    "sizes",
    "tree_columns",
    "velocity_indices",
    "velocity_scale",
    "workspace",
]
