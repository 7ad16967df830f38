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

from mechscrew import report
from mechscrew.analysis.actuation import Actuation, check_actuation
from mechscrew.analysis.assemble import assemble
from mechscrew.analysis.check import Analysis, analyse
from mechscrew.analysis.map.workspace import LazyMap, WorkspaceMap, read_map, workspace_map
from mechscrew.analysis.near import Decision, Nearness
from mechscrew.analysis.pipeline import Pipeline, StackResult
from mechscrew.analysis.sample import Samples, sample
from mechscrew.analysis.sweep import Sweep, Transition, read_trajectory, sweep
from mechscrew.analysis.tolerance import DesignTolerance
from mechscrew.closure.pose import Closure, close
from mechscrew.davies.graph import CouplingGraph, coupling_graph
from mechscrew.davies.rank import Rank
from mechscrew.davies.result import Counts, IdleFreedom, PoseResult, Redundancy
from mechscrew.davies.screws import ScrewAxis
from mechscrew.design import export
from mechscrew.design.export import LoopRows, minimal_constraints, pinocchio_constraints
from mechscrew.design.reshetov import ReshetovResult, reshetov
from mechscrew.design.suggest import Change, Suggestion, Suggestions, suggest
from mechscrew.exceptions import (
    ClosureError,
    ConfigurationError,
    IdentityError,
    MechscrewError,
    ModelNotFoundError,
    PlanarityError,
    TrajectoryError,
)
from mechscrew.io.registry import ROBOTS, Robot, bundled_models, installed_robots, load, robots_dir
from mechscrew.kinematics import JointScrews, screws
from mechscrew.kinematics.from_pinocchio import from_pinocchio
from mechscrew.report import sample as sample_report
from mechscrew.report import schemas
from mechscrew.report import suggest as suggest_report
from mechscrew.report import sweep as sweep_report
from mechscrew.utils import Tolerances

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
    "assemble",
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
