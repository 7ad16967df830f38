"""Will it assemble? The misfit of a mechanism's builds under manufacturing tolerances.

:func:`assemble` draws builds (every joint feature displaced by a normal error), assembles each
by least squares over every joint coordinate, and reports the misfit left, its first-order
prediction, its split onto the self-stress states and onto the tolerances. The names are
imported on first use, so that ``mechscrew --help`` does not load the analysis.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from mechscrew.analysis.assemble.limits import MAX_SAMPLES

if TYPE_CHECKING:
    from mechscrew.analysis.assemble.errors import AssemblyTolerance, read_tolerances
    from mechscrew.analysis.assemble.result import (
        Assembly,
        FeatureShare,
        LoopMisfit,
        Misfits,
        RedundancyShare,
        Spread,
    )
    from mechscrew.analysis.assemble.run import assemble

__all__ = ["MAX_SAMPLES", "Assembly", "AssemblyTolerance", "FeatureShare", "LoopMisfit", "Misfits",
           "RedundancyShare", "Spread", "assemble", "read_tolerances"]

_HOMES = {"AssemblyTolerance": "errors", "read_tolerances": "errors", "Assembly": "result",
          "FeatureShare": "result", "LoopMisfit": "result", "Misfits": "result", "RedundancyShare": "result",
          "Spread": "result", "assemble": "run"}


def __getattr__(name: str) -> Any:
    if name in _HOMES:
        return getattr(importlib.import_module(f"mechscrew.analysis.assemble.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'mechscrew.analysis.assemble' has no attribute {name!r}")
