"""SDFormat ``<include>``: local resolution only, confined to the allowed folders, bounded.

* ``model://NAME`` (the including file's folder, then the :data:`SEARCH_PATH_VARIABLES`
  folders, :func:`search_path`), relative paths and ``file://`` URIs; network URIs are
  refused, a model folder's file is the one its ``model.config`` names, else ``model.sdf``;
* every included file is read through :func:`urdf_ext._guard.read_confined` (the
  allowed folders, the document size bound), and every candidate is tested with
  :func:`urdf_ext._guard.confined` before it is looked for: a file outside the allowed
  folders gets the answer of a missing one, whether it exists or not;
* :data:`MAX_INCLUDE_DEPTH` nested includes and :data:`MAX_INCLUDES` includes per file
  at most; merge-includes and ``<placement_frame>`` are refused.

:func:`load_include` gives the included ``<model>`` with the scope of its own file.
Part of the SDFormat reader (:mod:`urdf_ext._sdf`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from xml.sax.saxutils import quoteattr

from lxml import etree

from . import _guard, _xml
from ._sdf_frames import MODEL, Scope, child_of, is_true, sdf_version, text_of
from .exceptions import DescriptionError

__all__ = ["MAX_INCLUDES", "MAX_INCLUDE_DEPTH", "SEARCH_PATH_VARIABLES", "load_include", "search_path"]

#: Environment variables whose folders ``model://`` URIs are looked up in (``os.pathsep``-separated).
SEARCH_PATH_VARIABLES = ("SDF_PATH", "GZ_SIM_RESOURCE_PATH")
#: Deepest chain of included files.
MAX_INCLUDE_DEPTH = 8
#: Most ``<include>`` elements expanded for one file.
MAX_INCLUDES = 256

def search_path() -> list[str]:
    """Folders of :data:`SEARCH_PATH_VARIABLES`, absolute, in order, each once."""
    folders: list[str] = []
    for variable in SEARCH_PATH_VARIABLES:
        folders += [str(Path(p).resolve()) for p in os.environ.get(variable, "").split(os.pathsep) if p.strip()]
    return list(dict.fromkeys(folders))

def _include_target(include: etree._Element, scope: Scope, roots: Sequence[str | Path]) -> Path:
    """The SDFormat file an ``<include>`` names, found locally (never over a network).

    Raises:
        DescriptionError: The URI is a network address, or names nothing readable.
    """
    uri = text_of(child_of(include, "uri"))
    where = f"<include uri={quoteattr(_xml.shorten(uri))}>"
    if not uri:
        raise DescriptionError(scope.path, "<include>", "has no <uri>", "write <uri>model://NAME</uri> or a path",
                               include.sourceline)
    scheme = uri.split("://", 1)[0].lower() if "://" in uri else ""
    if scheme not in ("", "model", "file"):
        raise DescriptionError(scope.path, where, f"names {uri!r}, which is on a network ({scheme}://); mechscrew "
                               "never downloads", "download the model and include it by a relative path, or as "
                               "model://NAME from a folder on SDF_PATH or GZ_SIM_RESOURCE_PATH", include.sourceline)
    rest = uri.split("://", 1)[1] if scheme else uri
    if scheme == "model":
        bases = ([scope.directory] if scope.directory is not None else []) + [Path(d) for d in search_path()]
        candidates = [base / rest for base in bases]
    else:
        candidates = [Path(rest) if Path(rest).is_absolute() or scope.directory is None else scope.directory / rest]
    for candidate in candidates:
        if _guard.confined(candidate, roots) is None:
            continue  # never looked at: outside the allowed folders is answered as missing
        if candidate.is_dir():
            return _model_file(candidate, scope, where, include, roots)
        if candidate.is_file():
            return candidate
    searched = ", ".join(str(c) for c in candidates[:4]) or "no folder (SDF_PATH and GZ_SIM_RESOURCE_PATH are unset)"
    raise DescriptionError(scope.path, where, f"{uri!r} resolves to no file in the allowed folders (looked for "
                           f"{searched})", "give a path relative to this file, or put the model's folder on SDF_PATH "
                           "or GZ_SIM_RESOURCE_PATH (files outside the allowed folders are never read)",
                           include.sourceline)


def _model_file(folder: Path, scope: Scope, where: str, include: etree._Element,
                roots: Sequence[str | Path]) -> Path:
    """The SDFormat file of a model folder: the one ``model.config`` names, else ``model.sdf``."""
    config = folder / "model.config"
    if _guard.confined(config, roots) is not None and config.is_file():
        data = _read_confined(config, scope, where, include, roots)
        root = _xml.parse_bytes(data, str(config))
        names = [text_of(e) for e in root.iter() if _xml.local_name(e) == "sdf" and text_of(e)]
        if names:
            return folder / names[0]
    return folder / "model.sdf"


def _read_confined(target: Path, scope: Scope, where: str, include: etree._Element,
                   roots: Sequence[str | Path]) -> bytes:
    try:
        return _guard.read_confined(target, roots, _xml.MAX_DOCUMENT_BYTES, "included file")
    except _guard.MissingFile as err:
        raise DescriptionError(scope.path, where, f"{target} cannot be read ({err.reason})",
                               "check the include's URI", include.sourceline) from err
    except _guard.FileRefused as err:
        raise DescriptionError(scope.path, where, err.reason, err.fix, include.sourceline, hint=err.hint) from err


def load_include(include: etree._Element, scope: Scope, roots: Sequence[str | Path], depth: int,
                  count: list[int]) -> tuple[etree._Element, Scope]:
    """The ``<model>`` an ``<include>`` brings, with the scope of its own file (prefix not yet set)."""
    uri = text_of(child_of(include, "uri"))
    where = f"<include uri={quoteattr(_xml.shorten(uri))}>"
    if depth >= MAX_INCLUDE_DEPTH:
        raise DescriptionError(scope.path, where, f"includes nest more than {MAX_INCLUDE_DEPTH} deep",
                               "flatten the includes", include.sourceline)
    count[0] += 1
    if count[0] > MAX_INCLUDES:
        raise DescriptionError(scope.path, where, f"is include number {count[0]}; at most {MAX_INCLUDES} are read",
                               "include fewer models", include.sourceline)
    if is_true(child_of(include, "merge")) or (include.get("merge") or "").lower() in ("1", "true"):
        raise DescriptionError(scope.path, where, "merge-includes are not supported",
                               "include the model without merge (its names are then scoped)", include.sourceline)
    if child_of(include, "placement_frame") is not None:
        raise DescriptionError(scope.path, where, "<placement_frame> is not supported",
                               "give the include's <pose> for the model frame", include.sourceline)
    target = _include_target(include, scope, roots)
    data = _read_confined(target, scope, where, include, roots)
    root = _xml.parse_bytes(data, str(target))
    if _xml.local_name(root) != "sdf":
        raise DescriptionError(str(target), f"<{_xml.local_name(root)}>", "included file is not SDFormat",
                               "include a file that starts with <sdf version=...>", root.sourceline)
    models = [e for e in root if _xml.local_name(e) == "model"]
    if len(models) != 1:
        raise DescriptionError(str(target), "<sdf>", f"included file has {len(models)} <model> elements",
                               "include a file with exactly one <model>", root.sourceline)
    return models[0], Scope("", MODEL, sdf_version(root), str(target), target.parent)
