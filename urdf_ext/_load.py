"""Entry point: read a description file (URDF+, xacro) into a ClosedLoopModel."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from . import _xml
from ._mjcf import parse_mjcf
from ._model import ClosedLoopModel
from ._sdf import parse_sdf
from ._sidecar import read_sidecar
from ._urdfplus import parse_urdfplus
from ._xacro import InputPolicy, expansion
from ._xacro_origins import SourceLines
from .exceptions import DescriptionError

_XACRO_SUFFIXES = (".xacro", ".urdf.xacro")


def load(
    path: str | Path,
    *,
    floating: bool = False,
    sidecar: str | Path | None = None,
    policy: InputPolicy | None = None,
    **xacro_args: str,
) -> ClosedLoopModel:
    """Read a robot description with its loop closures.

    Args:
        path: A URDF+ (``.urdf``), xacro (``.xacro``, ``.urdf.xacro``), SDFormat
            (``.sdf``) or MJCF (``.xml``, ``.mjcf``) file.
        floating: Give the root link a free-flyer joint to the ground (floating base).
            A URDF that uses Drake's implicit world or has several parentless links
            floats each of those links instead (see :mod:`urdf_ext._drake`).
        sidecar: TOML file adding loops, ground contacts and actuated joints to a
            description that must not be edited (see :mod:`urdf_ext._sidecar`).
        policy: What the file may reach: xacro trust and the package folders that
            ``$(find)``, ``xacro:include`` and MJCF ``<include>`` may read (default: safe
            mode, the model's folder and ``ROS_PACKAGE_PATH``).
        xacro_args: xacro arguments (``name:=value`` on the command line).

    Returns:
        The closed-loop model, assembled at its reference configuration (q = 0).

    Raises:
        DescriptionError: The file is unreadable, malformed or inconsistent; the
            message names the file, the element and the fix (for a xacro file, the
            source or included file and line where the element is written).
    """
    file = Path(path)
    if not file.is_file():
        raise DescriptionError(
            str(path), "file", "does not exist or is not a file",
            "give the path of a .urdf/.xacro file or the name of a bundled model",
        )
    name = file.name
    extra = None
    mjcf_floating = floating
    if sidecar is not None:
        extra = read_sidecar(sidecar)
        has_contacts = any(loop.role == "contact" for loop in extra.loops)
        mjcf_floating = floating or bool(extra.floating)
        floating = floating or (extra.floating if extra.floating is not None else has_contacts)
    stem = name.split(".")[0]
    if name.endswith(_XACRO_SUFFIXES):
        try:
            expanded = expansion(file, xacro_args, policy)
        except OSError as err:
            raise DescriptionError(str(path), "file", f"cannot be read ({err})", "check the path") from err
        root = _xml.parse_bytes(expanded.data, f"{path} (after xacro)")
        origins = SourceLines.attach(root, str(path), expanded.files, expanded.origins)
        try:
            model = parse_urdfplus(root, str(path), stem, floating, extra)
        except DescriptionError as err:
            raise origins.error(err) from err
        sidecar_loops = {loop.name for loop in extra.loops} if extra is not None else set()
        loops = tuple(lp if lp.name in sidecar_loops else origins.loop(lp) for lp in model.loops)
        return replace(model, warnings=origins.remarks(model.warnings), loops=loops)
    if xacro_args:
        raise DescriptionError(
            str(path), "arguments", f"xacro arguments {sorted(xacro_args)} given for a non-xacro file",
            "pass name:=value only with .xacro files",
        )
    root = _xml.parse_file(file)
    source = str(path)
    tag = _xml.local_name(root)
    if tag == "sdf":
        return parse_sdf(root, source, stem, floating, extra)
    if tag == "mujoco":
        return parse_mjcf(root, file, stem, mjcf_floating, extra, roots=(policy or InputPolicy()).roots(file))
    return parse_urdfplus(root, source, stem, floating, extra)
