"""mechscrew: overconstraint checker for robots and mechanisms (Davies method)."""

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
)
from .graph import CouplingGraph, coupling_graph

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
    "analyse",
    "bundled_models",
    "check_actuation",
    "close",
    "coupling_graph",
    "installed_robots",
    "load",
    "robots_dir",
]

__version__ = "0.1.0"
