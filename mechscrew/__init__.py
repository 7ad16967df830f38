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

Importing :mod:`mechscrew` is cheap: each public name is imported from its module on its first
use (PEP 562), so that ``mechscrew --help``, and the pytest plugin where no project uses it, do
not import numpy or Pinocchio.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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


#: Public name → (module, name in it): imported on first use.
_LAZY: dict[str, tuple[str, str]] = {
    "Actuation": ("mechscrew.analysis.actuation", "Actuation"),
    "Analysis": ("mechscrew.analysis.check", "Analysis"),
    "Change": ("mechscrew.design.suggest", "Change"),
    "Closure": ("mechscrew.closure.pose", "Closure"),
    "ClosureError": ("mechscrew.exceptions", "ClosureError"),
    "ConfigurationError": ("mechscrew.exceptions", "ConfigurationError"),
    "Counts": ("mechscrew.davies.result", "Counts"),
    "CouplingGraph": ("mechscrew.davies.graph", "CouplingGraph"),
    "Decision": ("mechscrew.analysis.near", "Decision"),
    "DesignTolerance": ("mechscrew.analysis.tolerance", "DesignTolerance"),
    "IdentityError": ("mechscrew.exceptions", "IdentityError"),
    "IdleFreedom": ("mechscrew.davies.result", "IdleFreedom"),
    "JointScrews": ("mechscrew.kinematics", "JointScrews"),
    "LazyMap": ("mechscrew.analysis.map.workspace", "LazyMap"),
    "LoopRows": ("mechscrew.design.export", "LoopRows"),
    "MechscrewError": ("mechscrew.exceptions", "MechscrewError"),
    "ModelNotFoundError": ("mechscrew.exceptions", "ModelNotFoundError"),
    "Nearness": ("mechscrew.analysis.near", "Nearness"),
    "Pipeline": ("mechscrew.analysis.pipeline", "Pipeline"),
    "PlanarityError": ("mechscrew.exceptions", "PlanarityError"),
    "PoseResult": ("mechscrew.davies.result", "PoseResult"),
    "ROBOTS": ("mechscrew.io.registry", "ROBOTS"),
    "Rank": ("mechscrew.davies.rank", "Rank"),
    "Redundancy": ("mechscrew.davies.result", "Redundancy"),
    "ReshetovResult": ("mechscrew.design.reshetov", "ReshetovResult"),
    "Robot": ("mechscrew.io.registry", "Robot"),
    "Samples": ("mechscrew.analysis.sample", "Samples"),
    "ScrewAxis": ("mechscrew.davies.screws", "ScrewAxis"),
    "StackResult": ("mechscrew.analysis.pipeline", "StackResult"),
    "Suggestion": ("mechscrew.design.suggest", "Suggestion"),
    "Suggestions": ("mechscrew.design.suggest", "Suggestions"),
    "Sweep": ("mechscrew.analysis.sweep", "Sweep"),
    "Tolerances": ("mechscrew.utils", "Tolerances"),
    "TrajectoryError": ("mechscrew.exceptions", "TrajectoryError"),
    "Transition": ("mechscrew.analysis.sweep", "Transition"),
    "WorkspaceMap": ("mechscrew.analysis.map.workspace", "WorkspaceMap"),
    "analyse": ("mechscrew.analysis.check", "analyse"),
    "assemble": ("mechscrew.analysis.assemble", "assemble"),
    "bundled_models": ("mechscrew.io.registry", "bundled_models"),
    "check_actuation": ("mechscrew.analysis.actuation", "check_actuation"),
    "close": ("mechscrew.closure.pose", "close"),
    "coupling_graph": ("mechscrew.davies.graph", "coupling_graph"),
    "export": ("mechscrew.design.export", ""),
    "from_pinocchio": ("mechscrew.kinematics.from_pinocchio", "from_pinocchio"),
    "installed_robots": ("mechscrew.io.registry", "installed_robots"),
    "load": ("mechscrew.io.registry", "load"),
    "minimal_constraints": ("mechscrew.design.export", "minimal_constraints"),
    "pinocchio_constraints": ("mechscrew.design.export", "pinocchio_constraints"),
    "read_map": ("mechscrew.analysis.map.workspace", "read_map"),
    "read_trajectory": ("mechscrew.analysis.sweep", "read_trajectory"),
    "report": ("mechscrew.report", ""),
    "reshetov": ("mechscrew.design.reshetov", "reshetov"),
    "robots_dir": ("mechscrew.io.registry", "robots_dir"),
    "sample": ("mechscrew.analysis.sample", "sample"),
    "sample_report": ("mechscrew.report.sample", ""),
    "schemas": ("mechscrew.report.schemas", ""),
    "screws": ("mechscrew.kinematics", "screws"),
    "suggest": ("mechscrew.design.suggest", "suggest"),
    "suggest_report": ("mechscrew.report.suggest", ""),
    "sweep": ("mechscrew.analysis.sweep", "sweep"),
    "sweep_report": ("mechscrew.report.sweep", ""),
    "workspace_map": ("mechscrew.analysis.map.workspace", "workspace_map"),
    "map": ("mechscrew.analysis.map.workspace", "workspace_map"),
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


def __getattr__(name: str) -> Any:
    """The public name ``name``, imported from its module on first use (and kept)."""
    try:
        module, attribute = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'mechscrew' has no attribute {name!r}") from None
    found = importlib.import_module(module)
    value = found if attribute == "" else getattr(found, attribute)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
