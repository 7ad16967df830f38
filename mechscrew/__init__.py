"""mechscrew: overconstraint checker for robots and mechanisms (Davies method).

``analyse`` checks one configuration (and generic ones nearby), ``sample`` analyses
independent configurations, ``sweep`` follows a path and locates its transitions,
``suggest`` proposes self-aligning joint changes. All of them run the one
:class:`Pipeline`; thresholds come in one :class:`Tolerances` value. ``load`` reads a
file or a model by name, ``from_pinocchio`` takes a ``pin.Model`` with its closure
constraint models; ``report``, ``sweep_report``, ``sample_report`` and ``suggest_report``
write the results as text and as the JSON contracts (schemas in ``mechscrew/schemas``).
``map`` (the documented name of ``workspace_map``) classifies every configuration of a grid
or of scattered samples, serially or on Dask, into an NPZ or Parquet file; ``read_map``
reads it back, in memory or (``lazy=True``) as dask arrays backed by the file.
"""

from . import export, report, sample_report, schemas, suggest_report, sweep_report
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
from .from_pinocchio import from_pinocchio
from .graph import CouplingGraph, coupling_graph
from .kinematics import JointScrews, screws
from .near import Decision, Nearness
from .pipeline import Pipeline, StackResult
from .rank import Rank
from .reshetov import ReshetovResult, reshetov
from .result import Counts, IdleFreedom, PoseResult, Redundancy
from .sample import Samples, sample
from .screws import ScrewAxis
from .suggest import Change, Suggestion, Suggestions, suggest
from .sweep import Sweep, Transition, read_trajectory, sweep
from .tolerance import DesignTolerance
from .utils import Tolerances
from .workspace_map import LazyMap, WorkspaceMap, read_map, workspace_map

#: ``mechscrew.map(model, grid, ...)``: the documented name of :func:`workspace_map` (kept out
#: of ``__all__``, so that ``from mechscrew import *`` does not shadow the builtin ``map``).
map = workspace_map  # noqa: A001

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
    "Decision",
    "DesignTolerance",
    "IdentityError",
    "IdleFreedom",
    "JointScrews",
    "LazyMap",
    "LoopRows",
    "MechscrewError",
    "ModelNotFoundError",
    "Nearness",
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
    "WorkspaceMap",
    "analyse",
    "bundled_models",
    "check_actuation",
    "close",
    "coupling_graph",
    "export",
    "from_pinocchio",
    "installed_robots",
    "load",
    "minimal_constraints",
    "pinocchio_constraints",
    "read_map",
    "read_trajectory",
    "report",
    "reshetov",
    "robots_dir",
    "sample",
    "sample_report",
    "schemas",
    "screws",
    "suggest",
    "suggest_report",
    "sweep",
    "sweep_report",
    "workspace_map",
]

__version__ = "0.1.0"
