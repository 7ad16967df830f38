"""Modules imported on first use: Pinocchio and networkx cost 0.1–0.2 s each to import,
which a ``--help`` or a refused file should not pay."""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["lazy_module"]


class _LazyModule:
    """Stands for a module until an attribute is read, then becomes a copy of its namespace."""

    def __init__(self, name: str) -> None:
        self.__dict__["_lazy_name"] = name

    def __getattr__(self, attribute: str) -> Any:
        module = importlib.import_module(self.__dict__["_lazy_name"])
        self.__dict__.update(vars(module))  # later reads are plain attribute reads
        return getattr(module, attribute)


def lazy_module(name: str) -> Any:
    """A stand-in for ``import name`` that imports on the first attribute read."""
    return _LazyModule(name)
