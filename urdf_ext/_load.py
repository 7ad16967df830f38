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
    floating: bool | None = None,
    sidecar: str | Path | None = None,
    policy: InputPolicy | None = None,
    model: str | None = None,
    **xacro_args: str,
) -> ClosedLoopModel:
    """Read a robot description with its loop closures.

    Args:
        path: A URDF+ (``.urdf``), xacro (``.xacro``, ``.urdf.xacro``), SDFormat
            (``.sdf``) or MJCF (``.xml``, ``.mjcf``) file.
        floating: Give the root link a free-flyer joint to the ground (floating base);
            ``False`` keeps it fixed; ``None`` (default) follows the file: fixed, but for an
            SDFormat model that is not static and has no joint to ``world`` (free in
            SDFormat, so floated). A URDF in Drake's dialect that uses its implicit world or
            has several parentless links floats each of those links; a plain URDF with several
            is refused unless ``floating`` is ``True`` (see :mod:`urdf_ext._drake`).
        sidecar: TOML file adding loops, ground contacts and actuated joints to a
            description that must not be edited (see :mod:`urdf_ext._sidecar`).
        policy: What the file may reach: xacro trust and the package folders that
            ``$(find)``, ``xacro:include`` and MJCF ``<include>`` may read (default: safe
            mode, the model's folder and ``ROS_PACKAGE_PATH``).
        model: In an SDFormat world of several models, the name of the one to analyse
            (default: the one that is not static and has joints).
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
    requested = floating
    floating = bool(floating)
    mjcf_floating = floating
    if sidecar is not None:
        extra = read_sidecar(sidecar)
        has_contacts = any(loop.role == "contact" for loop in extra.loops)
        mjcf_floating = floating or bool(extra.floating)
        side = extra.floating if extra.floating is not None else (True if has_contacts else None)
        floating = floating or bool(side)
        if side is not None:
            requested = floating
    stem = name.split(".")[0]
    if name.endswith(_XACRO_SUFFIXES):
        try:
            expanded = expansion(file, xacro_args, policy)
        except OSError as err:
            raise DescriptionError(str(path), "file", f"cannot be read ({err})", "check the path") from err
        if model is not None:
            raise DescriptionError(str(path), "xacro", f"model {model!r} is chosen, but the file is not "
                                   "SDFormat", "choose a model only in an SDFormat world", hint="model.not_sdf",
                                   value=model)
        root = _xml.parse_bytes(expanded.data, f"{path} (after xacro)")
        origins = SourceLines.attach(root, str(path), expanded.files, expanded.origins)
        try:
            loaded = parse_urdfplus(root, str(path), stem, floating, extra)
        except DescriptionError as err:
            raise origins.error(err) from err
        sidecar_loops = {loop.name for loop in extra.loops} if extra is not None else set()
        loops = tuple(lp if lp.name in sidecar_loops else origins.loop(lp) for lp in loaded.loops)
        return replace(loaded, warnings=origins.remarks(loaded.warnings), loops=loops)
    if xacro_args:
        raise DescriptionError(
            str(path), "arguments", f"xacro arguments {sorted(xacro_args)} given for a non-xacro file",
            "pass name:=value only with .xacro files",
        )
    root = _xml.parse_file(file)
    source = str(path)
    tag = _xml.local_name(root)
    if tag == "sdf":
        return parse_sdf(root, source, stem, requested, extra, file=file,
                         roots=(policy or InputPolicy()).roots(file), model=model)
    if model is not None:
        raise DescriptionError(
            str(path), f"<{tag}>", f"model {model!r} is chosen, but the file is not SDFormat",
            "choose a model only in an SDFormat world", hint="model.not_sdf", value=model,
        )
    if tag == "mujoco":
        return parse_mjcf(root, file, stem, mjcf_floating, extra, roots=(policy or InputPolicy()).roots(file))
    return parse_urdfplus(root, source, stem, floating, extra)
