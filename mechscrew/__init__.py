"""mechscrew: overconstraint checker for robots and mechanisms (Davies method).

``analyse`` checks one configuration (and generic ones nearby), ``sample`` analyses
independent configurations, ``sweep`` follows a path and locates its transitions,
``suggest`` proposes self-aligning joint changes. All of them run the one
:class:`Pipeline`; thresholds come in one :class:`Tolerances` value.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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
    from .kinematics import JointScrews, screws
    from .pipeline import Pipeline, StackResult
    from .rank import Rank
    from .reshetov import ReshetovResult, reshetov
    from .result import Counts, IdleFreedom, PoseResult, Redundancy
    from .sample import Samples, sample
    from .screws import ScrewAxis
    from .suggest import Change, Suggestion, Suggestions, suggest
    from .sweep import Sweep, Transition, read_trajectory, sweep
    from .utils import Tolerances

# Names are imported on first use, so ``mechscrew --help`` does not load Pinocchio or scipy.
_LAZY = {
    "Actuation": "actuation",
    "Analysis": "analysis",
    "Change": "suggest",
    "Closure": "closure",
    "ClosureError": "exceptions",
    "ConfigurationError": "exceptions",
    "Counts": "result",
    "CouplingGraph": "graph",
    "IdentityError": "exceptions",
    "IdleFreedom": "result",
    "JointScrews": "kinematics",
    "LoopRows": "export",
    "MechscrewError": "exceptions",
    "ModelNotFoundError": "exceptions",
    "Pipeline": "pipeline",
    "PlanarityError": "exceptions",
    "PoseResult": "result",
    "ROBOTS": "_registry",
    "Rank": "rank",
    "Redundancy": "result",
    "ReshetovResult": "reshetov",
    "Robot": "_registry",
    "Samples": "sample",
    "ScrewAxis": "screws",
    "StackResult": "pipeline",
    "Suggestion": "suggest",
    "Suggestions": "suggest",
    "Sweep": "sweep",
    "Tolerances": "utils",
    "TrajectoryError": "exceptions",
    "Transition": "sweep",
    "analyse": "analysis",
    "bundled_models": "_registry",
    "check_actuation": "actuation",
    "close": "closure",
    "coupling_graph": "graph",
    "installed_robots": "_registry",
    "load": "_registry",
    "minimal_constraints": "export",
    "pinocchio_constraints": "export",
    "read_trajectory": "sweep",
    "reshetov": "reshetov",
    "robots_dir": "_registry",
    "sample": "sample",
    "screws": "kinematics",
    "suggest": "suggest",
    "sweep": "sweep",
}

__all__ = [
    "ROBOTS",
    "Actuation",
    "Analysis",
    "Change",
    "Closure",
    "ClosureError",
    "ConfigurationError",
    "Counts",
    "CouplingGraph",
    "IdentityError",
    "IdleFreedom",
    "JointScrews",
    "LoopRows",
    "MechscrewError",
    "ModelNotFoundError",
    "Pipeline",
    "PlanarityError",
    "PoseResult",
    "Rank",
    "Redundancy",
    "ReshetovResult",
    "Robot",
    "Samples",
    "ScrewAxis",
    "StackResult",
    "Suggestion",
    "Suggestions",
    "Sweep",
    "Tolerances",
    "TrajectoryError",
    "Transition",
    "analyse",
    "bundled_models",
    "check_actuation",
    "close",
    "coupling_graph",
    "installed_robots",
    "load",
    "minimal_constraints",
    "pinocchio_constraints",
    "read_trajectory",
    "reshetov",
    "robots_dir",
    "sample",
    "screws",
    "suggest",
    "sweep",
]

__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'mechscrew' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
