"""mechscrew: overconstraint checker for robots and mechanisms (Davies method)."""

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
    "Analysis",
    "Closure",
    "ClosureError",
    "ConfigurationError",
    "CouplingGraph",
    "IdentityError",
    "MechscrewError",
    "ModelNotFoundError",
    "PlanarityError",
    "analyse",
    "close",
    "coupling_graph",
]

__version__ = "0.1.0"
