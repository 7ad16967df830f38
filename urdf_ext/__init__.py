"""urdf_ext: robot descriptions with loop closures, read into a Pinocchio spanning tree.

:func:`load` reads URDF+ (``<loop>``, ``<loop_constraint>``, ``<coupling>``) and xacro
files into a :class:`ClosedLoopModel`. The package knows XML dialects and kinematic
trees; it knows nothing of the Davies analysis.
"""

from ._fold import chain_name
from ._joint_types import LOOP_TYPES, freedom_labels, local_freedoms, orthonormal_pair
from ._lazy import lazy_module
from ._load import load
from ._model import Body, ClosedLoopModel, Coupling, LoopJoint, TreeJoint
from ._tree import LEAN_DATA_NV, MAX_TREE_DEPTH, MAX_TREE_LINKS, kinematics_data
from ._urdfplus import MECHSCREW_NS
from ._xacro import InputPolicy
from .exceptions import DescriptionError, UnsafeXacroError, UnsafeXMLError, UrdfExtError

__all__ = [
    "LEAN_DATA_NV",
    "LOOP_TYPES",
    "MAX_TREE_DEPTH",
    "MAX_TREE_LINKS",
    "MECHSCREW_NS",
    "Body",
    "ClosedLoopModel",
    "Coupling",
    "DescriptionError",
    "InputPolicy",
    "LoopJoint",
    "TreeJoint",
    "UnsafeXMLError",
    "UnsafeXacroError",
    "UrdfExtError",
    "chain_name",
    "freedom_labels",
    "kinematics_data",
    "lazy_module",
    "load",
    "local_freedoms",
    "orthonormal_pair",
]

__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    # ``SpanningTree`` subclasses Pinocchio's Model: made on first use, so importing
    # urdf_ext (``mechscrew --help``) does not import Pinocchio.
    if name == "SpanningTree":
        from . import _tree

        return _tree.SpanningTree
    raise AttributeError(f"module 'urdf_ext' has no attribute {name!r}")
