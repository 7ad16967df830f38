"""Finding models by name: the bundled mechanism library and example-robot-data."""

from __future__ import annotations

import site
import sys
from dataclasses import replace
from pathlib import Path

import urdf_ext
from mechscrew.exceptions import ModelNotFoundError
from mechscrew.io import names as _paths
from mechscrew.io import patterns as _glob
from mechscrew.io.robots import ROBOTS, Robot
from urdf_ext import ClosedLoopModel

__all__ = ["DEFAULT_MODEL", "ROBOTS", "Robot", "bundled_models", "expand", "installed_robots", "load", "models_dir",
           "robots_dir"]

DEFAULT_MODEL = "slider_crank_rrrp"
_SUFFIXES = (".urdf", ".urdf.xacro", ".xacro")
_READ = (".urdf", ".xacro", ".sdf", ".xml", ".mjcf")


def models_dir() -> Path:
    """Directory of the bundled models (installed copy first, then the source tree)."""
    package = Path(__file__).resolve().parent.parent  # mechscrew/
    packaged = package / "models"
    if packaged.is_dir():
        return packaged
    return package.parent / "models"


def bundled_models() -> dict[str, Path]:
    """Bundled model name → file."""
    out: dict[str, Path] = {}
    directory = models_dir()
    if directory.is_dir():
        for path in sorted(directory.iterdir()):
            for suffix in _SUFFIXES:
                if path.name.endswith(suffix):
                    out[path.name[: -len(suffix)]] = path
    return out


def robots_dir() -> Path | None:
    """example-robot-data's robots directory under the install prefix, if installed."""
    candidates = [Path(p) for p in site.getsitepackages()] + [Path(p) for p in sys.path if p]
    for base in candidates:
        robots = base / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if robots.is_dir():
            return robots
    return None


def installed_robots() -> dict[str, tuple[Robot, Path]]:
    """example-robot-data robots whose file is installed: name → (entry, file)."""
    robots = robots_dir()
    if robots is None:
        return {}
    return {name: (robot, robot.file(robots)) for name, robot in ROBOTS.items() if robot.file(robots).is_file()}


def expand(pattern: str, root: Path | None = None) -> list[str]:
    """The models a command-line or configuration entry names: a glob's matching files
    (sorted, ``**`` recursive), else the entry itself (a path, bundled model or robot).

    Args:
        pattern: Path, glob, bundled model or robot name.
        root: Folder relative paths and globs are taken from (default: the current one);
            matches are given relative to it, as the pattern gave them.

    Returns:
        The matching paths, empty when a glob matches nothing.

    Raises:
        PatternError: The glob matches or visits too much (:mod:`mechscrew.io.patterns`; links
            to folders are not followed).
    """
    base = Path(".") if root is None else root
    if not _glob.is_pattern(pattern) or (base / pattern).exists():
        return [pattern]
    return _glob.matches(pattern, base)


def _dialect(name: str) -> Path | None:
    """A bundled dialect example by the name ``mechscrew models`` lists (``dialects/FILE``), if it is one."""
    parts = Path(name).parts
    if len(parts) != 2 or parts[0] != "dialects" or not parts[1].endswith(_READ):
        return None
    path = models_dir() / "dialects" / parts[1]
    return path if path.is_file() else None


def _resolve(name: str) -> tuple[Path, bool | None, str]:
    """File of a model given as a path, a bundled model name or an example-robot-data robot.

    Returns:
        The file; whether it is a robot that example-robot-data loads with a free-flyer root
        (``None`` for files and bundled models: the file decides); the name the file is shown
        by: the path as given, ``model:NAME`` or ``robot:NAME``.

    Raises:
        ModelNotFoundError: Nothing of that name (with the closest names), or a folder.
    """
    path = Path(name)
    if path.is_dir():
        files = sorted(p.name for p in path.iterdir() if p.name.endswith(_READ) and p.is_file())
        raise ModelNotFoundError(name, [], folder=True, files=files)
    if path.exists():
        return path, None, name
    bundled = bundled_models()
    if name in bundled:
        return bundled[name], None, f"model:{name}"
    dialect = _dialect(name)
    if dialect is not None:
        return dialect, None, f"model:{name}"
    robots = installed_robots()
    if name in robots:
        robot, file = robots[name]
        return file, robot.floating, f"robot:{name}"
    raise ModelNotFoundError(name, sorted(bundled) + sorted(robots))


def load(
    model: str | Path,
    *,
    contacts: str | Path | None = None,
    floating: bool | None = None,
    policy: urdf_ext.InputPolicy | None = None,
    model_name: str | None = None,
    naming: _paths.Naming | None = None,
    **xacro_args: str,
) -> ClosedLoopModel:
    """Read a model given as a file, a bundled model name or an example-robot-data robot.

    Args:
        model: Path, bundled model name (``four_bar``) or robot name (``cassie``).
        contacts: Sidecar TOML file of contacts and loops; a bare name is looked up in
            the bundled ``models/contacts`` directory too.
        floating: Free-flyer root; ``None`` follows example-robot-data for robots by
            name and the file otherwise (an SDFormat model with no joint to the world
            floats).
        policy: xacro trust and package folders (default: safe mode).
        model_name: The model to analyse in an SDFormat world of several.
        naming: How the caller names files to the user (:class:`mechscrew.io.names.Naming`); the
            model's file is added to it when given as a path. Default: a naming of this model only.
        xacro_args: xacro arguments.

    Returns:
        The model, its ``source`` named as the user gave it (the path) or
        ``model:NAME`` / ``robot:NAME``; its warnings name files the same way, each once.

    Raises:
        ModelNotFoundError: Nothing of that name.
        urdf_ext.DescriptionError: The file is malformed or inconsistent.
    """
    path, default_floating, shown = _resolve(str(model))
    naming = naming if naming is not None else _paths.Naming()
    if shown == str(model):
        naming.given_file(path, shown)
    sidecar = None
    if contacts is not None:
        sidecar = Path(contacts)
        if not sidecar.exists():
            bundled = models_dir() / "contacts" / sidecar.name
            for candidate in (bundled, bundled.with_name(bundled.name + ".toml")):
                if candidate.is_file():
                    sidecar = candidate
                    break
    loaded = urdf_ext.load(
        path, floating=default_floating if floating is None else floating, sidecar=sidecar, policy=policy,
        model=model_name, **xacro_args,
    )
    warnings = tuple(dict.fromkeys(naming.scrub(w) for w in loaded.warnings))
    return replace(loaded, source=shown, file=str(path), warnings=warnings)
