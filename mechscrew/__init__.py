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
from .graph import CouplingGraph, coupling_graph
from .sweep import Sweep, Transition, read_trajectory, sweep

__all__ = [
    "ROBOTS",
    "Actuation",
    "Analysis",
    "Closure",
    "ClosureError",
    "ConfigurationError",
    "CouplingGraph",
    "IdentityError",
    "MechscrewError",
    "ModelNotFoundError",
    "PlanarityError",
    "Robot",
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
    "read_trajectory",
    "robots_dir",
    "sweep",
]

__version__ = "0.1.0"
