"""``$(find PKG)``: where a package's folder is, in safe and trusted mode alike.

xacro (2.1) resolves ``$(find PKG)`` through ``xacro.substitution_args._eval_find``, which
imports ``ament_index_python`` (a ROS 2 installation) and fails without it. mechscrew
replaces that hook with :func:`find_package`: the folders given as package paths
first, then ``ROS_PACKAGE_PATH`` (a folder holding ``PKG``, or the package folder itself),
then, in trusted mode only, the ament index of ``AMENT_PREFIX_PATH`` (``PREFIX/share/PKG``
when ``PREFIX/share/ament_index/resource_index/packages/PKG`` exists, as
``ament_index_python`` reads it). A package found nowhere is refused by name, with the
option that gives it.

Only the standard library is imported here (the sandbox imports it as a script).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any

__all__ = ["PackageNotFoundError", "ament_prefixes", "find_package", "hint", "trusted_find"]


class PackageNotFoundError(LookupError):
    """``$(find PKG)`` names a package in none of the places searched.

    Attributes:
        package: The package.
        searched: The places searched, in words.
    """

    def __init__(self, package: str, searched: str) -> None:
        super().__init__(f"$(find {package}): no package {package} in {searched}")
        self.package = package
        self.searched = searched


def hint(package: str) -> str:
    """The fix for a package not found: give its folder."""
    return f"give the folder of package {package} as a package path, or set ROS_PACKAGE_PATH"


def _in_search_path(package: str, search_path: Sequence[str]) -> str | None:
    for root in search_path:
        candidate = os.path.join(root, package)
        if os.path.isdir(candidate):
            return candidate
        if os.path.basename(os.path.normpath(root)) == package and os.path.isdir(root):
            return root
    return None


def ament_prefixes(environment: Mapping[str, str]) -> list[str]:
    """The install prefixes of ``AMENT_PREFIX_PATH``."""
    return [p for p in environment.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p.strip()]


def _in_ament_index(package: str, prefixes: Sequence[str]) -> str | None:
    for prefix in prefixes:
        marker = os.path.join(prefix, "share", "ament_index", "resource_index", "packages", package)
        if os.path.isfile(marker):
            return os.path.join(prefix, "share", package)
    return None


def find_package(package: str, packages: Mapping[str, str], search_path: Sequence[str],
                 ament: Sequence[str] = ()) -> str:
    """The folder of ``package``: given (``packages``), in ``search_path`` (``ROS_PACKAGE_PATH``), or in
    the ament index of the ``ament`` prefixes.

    Raises:
        PackageNotFoundError: In none of them.
    """
    if package in packages:
        return packages[package]
    found = _in_search_path(package, search_path) or _in_ament_index(package, ament)
    if found is None:
        places = ["the package paths given"]
        places.append("ROS_PACKAGE_PATH" if search_path else "ROS_PACKAGE_PATH (not set)")
        if ament:
            places.append("the ament index of AMENT_PREFIX_PATH")
        raise PackageNotFoundError(package, ", ".join(places))
    return found


@contextmanager
def trusted_find(substitution: Any, packages: Mapping[str, str], search_path: Sequence[str],
                 ament: Sequence[str]) -> Iterator[None]:
    """Real xacro's ``$(find PKG)`` (and ``find`` in ``$(eval ...)``) resolved by :func:`find_package`
    while the block runs; xacro's own hook is restored after it.

    Args:
        substitution: The ``xacro.substitution_args`` module.
        packages: Package name → folder.
        search_path: ``ROS_PACKAGE_PATH`` folders.
        ament: ``AMENT_PREFIX_PATH`` prefixes.
    """
    original: Callable[[str], str] = substitution._eval_find
    table = getattr(substitution, "_eval_dict", {})

    def find(package: str) -> str:
        return find_package(package, packages, search_path, ament)

    substitution._eval_find = find
    had = table.get("find")
    if "find" in table:
        table["find"] = find
    try:
        yield
    finally:
        substitution._eval_find = original
        if had is not None:
            table["find"] = had
