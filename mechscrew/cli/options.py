"""The options every command that loads a model shares, and the values they become.

One group (:func:`add_model_options`): ``--arg``, ``--contacts``, ``--floating``/``--fixed``,
``--package-path``, ``--trust-xacro``, ``--model``, ``--lambda``, ``--q``, ``--close`` (and
``--no-close`` where closing is the command's default). Each option that takes a value takes
exactly one argument, repeatable where it lists several (``--q O=1.2 --q D=0.3`` or
``--q O=1.2,D=0.3``), so that a model after it is never read as one of its values.
:func:`model_options` turns them into :class:`~mechscrew.ci.request.ModelOptions`,
:func:`load` reads the model with them.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from mechscrew.ci.request import ModelOptions, ToleranceTextError, load_model, parse_tolerance
from mechscrew.cli.console import BadInputError, naming, warn
from mechscrew.io.text import escape_controls

if TYPE_CHECKING:
    import numpy as np

    from mechscrew.analysis.tolerance import DesignTolerance
    from mechscrew.utils import Tolerances
    from urdf_ext import ClosedLoopModel

__all__ = ["ORDER", "actuated", "add_model_options", "add_near_options", "load", "model_options", "parse_q", "pose",
           "refuse", "thresholds", "tolerance"]

#: ``--lambda``'s default: spatial.
ORDER = 6


def add_model_options(parser: argparse.ArgumentParser, *, closes: bool = False) -> None:
    """The shared model options.

    Args:
        parser: A subcommand's parser.
        closes: The command closes the loops by default (``--no-close`` turns it off) rather
            than analysing the file's pose as given (``--close`` turns closure on).
    """
    group = parser.add_argument_group("model options (every command that loads a model)")
    group.add_argument("--arg", action="append", default=[], metavar="NAME:=VALUE",
                       help="xacro argument (repeatable)")
    group.add_argument("--contacts", metavar="FILE.toml",
                       help="sidecar file of ground contacts, loops and actuated joints")
    base = group.add_mutually_exclusive_group()
    base.add_argument("--floating", dest="floating", action="store_true", default=None,
                      help="give the root link a free-flyer joint (default for floating robots by name)")
    base.add_argument("--fixed", dest="floating", action="store_false", help="keep the root link fixed")
    group.add_argument("--package-path", action="append", default=[], metavar="NAME=DIR",
                       help="package folder for $(find NAME) and for files included by xacro or MJCF "
                       "(repeatable; ROS_PACKAGE_PATH is searched too)")
    group.add_argument("--trust-xacro", action="store_true", default=None,
                       help="run full xacro (Python expressions, environment, any file) for a file you trust; "
                       "by default xacro runs in a limited sandbox")
    group.add_argument("--model", dest="model_name", metavar="NAME",
                       help="the model to analyse in an SDFormat world of several (default: the one that is "
                       "not static and has joints)")
    group.add_argument("--lambda", dest="order", type=int, choices=(6, 3), default=None,
                       help="screw-system order: 6 spatial, 3 planar (default: 6)")
    group.add_argument("--q", action="append", default=[], metavar="JOINT=VALUE[,JOINT=VALUE...]",
                       help="configuration overrides [rad or m], repeatable; loops are closed holding these joints")
    closing = group.add_mutually_exclusive_group()
    if closes:
        closing.add_argument("--close", dest="close", action="store_true", default=None,
                             help="close the loops by continuation (the default)")
        closing.add_argument("--no-close", dest="close", action="store_false",
                             help="analyse the configurations as given (no closure); those whose loops or "
                             "couplings are open there are not closed and have no counts")
    else:
        closing.add_argument("--close", dest="close", action="store_true", default=None,
                             help="solve loop closure when the file's reference pose does not close")
    parser.set_defaults(closes=closes)


def add_near_options(parser: argparse.ArgumentParser) -> None:
    """``--tolerance`` and ``--rank-tol``."""
    parser.add_argument("--tolerance", metavar="ANGLE[,LENGTH]",
                        help="design tolerance [rad, m]: decisions closer than it are near (default 1e-9 rad; "
                        "LENGTH defaults to ANGLE × the mechanism's size)")
    parser.add_argument("--rank-tol", type=float, metavar="X",
                        help="raw rank threshold: singular values below X × the largest are zero (default 1e-8)")


def parse_q(items: Sequence[str]) -> dict[str, float]:
    """``--q`` values: ``JOINT=VALUE`` items, several in one argument separated by commas."""
    from mechscrew.io.validate import MAX_VALUE

    values: dict[str, float] = {}
    for item in (part for given in items for part in given.split(",")):
        name, sep, text = item.partition("=")
        try:
            value = float(text)
        except ValueError as err:
            raise BadInputError(f"--q {item}: expected joint=value with a number [rad or m]") from err
        if not sep or not name or not math.isfinite(value) or abs(value) > MAX_VALUE:
            raise BadInputError(f"--q {item}: expected joint=value with a finite number within "
                                f"±{MAX_VALUE:g} [rad or m]")
        values[name] = value
    return values


def _xacro_args(items: Sequence[str]) -> dict[str, str]:
    out = {}
    for item in items:
        name, sep, value = item.partition(":=")
        if not sep or not name:
            raise BadInputError(f"--arg {item}: expected name:=value")
        out[name] = value
    return out


def _packages(items: Sequence[str]) -> dict[str, str]:
    packages: dict[str, str] = {}
    for item in items:
        name, sep, folder = item.partition("=")
        if not sep or not name or not folder:
            raise BadInputError(f"--package-path {escape_controls(item)}: expected NAME=DIR")
        if not Path(folder).is_dir():
            raise BadInputError(f"--package-path {escape_controls(item)}: {escape_controls(folder)} is not a folder")
        packages[name] = str(Path(folder).resolve())
        naming().alias(packages[name], folder)
    return packages


def model_options(args: argparse.Namespace, defaults: ModelOptions | None = None) -> ModelOptions:
    """The model options given on the command line; what is not given comes from ``defaults``
    (a project configuration's), else the command's default.

    Raises:
        BadInputError: A value that is not of the option's form (one line naming it).
    """
    base = defaults or ModelOptions()
    packages = {**base.package_paths, **_packages(args.package_path)}
    close = args.close if args.close is not None else base.close
    return ModelOptions(
        xacro_args={**base.xacro_args, **_xacro_args(args.arg)},
        contacts=args.contacts if args.contacts is not None else base.contacts,
        floating=args.floating if args.floating is not None else base.floating,
        package_paths=packages,
        trust_xacro=bool(args.trust_xacro) if args.trust_xacro is not None else base.trust_xacro,
        model_name=args.model_name if args.model_name is not None else base.model_name,
        order=args.order if args.order is not None else base.order,
        q={**base.q, **parse_q(args.q)},
        close=bool(args.closes) if close is None else close,
    )


def refuse(options: ModelOptions, command: str, *, q: bool = False, order: bool = False) -> None:
    """Refuse, in one line naming it, a model option that ``command`` cannot honour yet.

    Args:
        options: The model options given.
        command: The subcommand, named in the line.
        q: Refuse ``--q``.
        order: Refuse a ``--lambda`` other than 6.
    """
    if q and options.q:
        raise BadInputError(f"--q: {command} does not take configuration overrides yet; set the pose in the file")
    if order and options.order != ORDER:
        raise BadInputError(f"--lambda {options.order}: {command} analyses at λ = 6 only yet; drop --lambda")


def load(model: str, options: ModelOptions) -> ClosedLoopModel:
    """Read the model with its options; its warnings go with the next result."""
    loaded = load_model(model, options, naming())
    warn(loaded)
    return loaded


def tolerance(text: str | None) -> DesignTolerance | None:
    """``--tolerance ANGLE[,LENGTH]`` as a design tolerance [rad, m] (``None`` when not given)."""
    if text is None:
        return None
    try:
        return parse_tolerance(text)
    except ToleranceTextError as err:
        raise BadInputError(f"--tolerance {err.text}: {err.problem}") from err


def thresholds(value: float | None) -> Tolerances:
    """The rank thresholds, with ``--rank-tol`` when given."""
    from mechscrew.utils import DEFAULT, Tolerances

    if value is None:
        return DEFAULT
    try:
        return Tolerances(rank=value)
    except ValueError as err:
        raise BadInputError(f"--rank-tol {value}: {err}") from err


def actuated(text: str | None, required: bool = False) -> tuple[str, ...] | None:
    """``--actuated J1,J2,...`` (``None`` when not given); ``required``: refuse an empty list."""
    if text is None:
        return None
    joints = tuple(a.strip() for a in text.split(",") if a.strip())
    if required and not joints:
        raise BadInputError("--actuated: give joint names separated by commas")
    return joints



def pose(model: ClosedLoopModel, given: ModelOptions) -> np.ndarray | None:
    """The model's reference pose with the ``--q`` overrides (``None`` without any), for a command
    whose library function takes a configuration vector."""
    if not given.q:
        return None
    from mechscrew import kinematics

    for joint in given.q:
        if not kinematics.is_joint(model, joint):
            raise BadInputError(f"--q {joint}: is not a joint of the tree of {model.source}; name a <joint> of "
                                "the file")
    try:
        return kinematics.set_joint_values(model, model.q_ref, dict(given.q))
    except ValueError as err:
        raise BadInputError(f"--q: {err}") from err
