"""urdf_ext: robot descriptions with loop closures, read into a Pinocchio spanning tree.

:func:`load` reads URDF+ (``<loop>``, ``<loop_constraint>``, ``<coupling>``) and xacro
files into a :class:`ClosedLoopModel`. The package knows XML dialects and kinematic
trees; it knows nothing of the Davies analysis.
"""

from ._joint_types import LOOP_TYPES, freedom_labels, local_freedoms
from ._load import load
from ._model import Body, ClosedLoopModel, Coupling, LoopJoint, TreeJoint
from ._tree import LEAN_DATA_NV, MAX_TREE_DEPTH, MAX_TREE_LINKS, SpanningTree, kinematics_data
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
    "SpanningTree",
    "TreeJoint",
    "UnsafeXMLError",
    "UnsafeXacroError",
    "UrdfExtError",
    "freedom_labels",
    "kinematics_data",
    "load",
    "local_freedoms",
]

__version__ = "0.1.0"
