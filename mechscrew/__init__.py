"""mechscrew: overconstraint checker for robots and mechanisms (Davies method)."""

from . import kinematics
from ._registry import ROBOTS, Robot, bundled_models, installed_robots, load, robots_dir
from .actuation import Actuation, check_actuation
from .analysis import Analysis, analyse
from .closure import Closure, close
from .exceptions import (
    ClosureError,
    ConfigurationError,
    IdentityError,
    MechscrewError,
    ModelNotFoundError,
    PlanarityError,
    TrajectoryError,
)
from .export import LoopRows, minimal_constraints, pinocchio_constraints
from .graph import CouplingGraph, coupling_graph
from .reshetov import ReshetovResult, reshetov
from .suggest import Change, Suggestion, Suggestions, suggest
from .sweep import Sweep, Transition, read_trajectory, sweep

__all__ = [
    "Actuation",
    "Analysis",
    "Change",
    "Closure",
    "ClosureError",
    "ConfigurationError",
    "CouplingGraph",
    "IdentityError",
    "LoopRows",
    "MechscrewError",
    "ModelNotFoundError",
    "PlanarityError",
    "ROBOTS",
    "ReshetovResult",
    "Robot",
    "Suggestion",
    "Suggestions",
    "Sweep",
    "TrajectoryError",
    "Transition",
    "analyse",
    "bundled_models",
    "check_actuation",
    "close",
    "coupling_graph",
    "installed_robots",
    "kinematics",
    "load",
    "minimal_constraints",
    "pinocchio_constraints",
    "read_trajectory",
    "reshetov",
    "robots_dir",
    "suggest",
    "sweep",
]

__version__ = "0.1.0"
