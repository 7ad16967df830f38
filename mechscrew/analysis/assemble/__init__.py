"""Will it assemble? The misfit of a mechanism's builds under manufacturing tolerances.

:func:`assemble` draws builds (every joint feature displaced by a normal error), assembles each
by least squares over every joint coordinate, and reports the misfit left, its first-order
prediction, its split onto the self-stress states and onto the tolerances.
"""

from mechscrew.analysis.assemble.errors import MAX_SAMPLES, AssemblyTolerance, read_tolerances
from mechscrew.analysis.assemble.result import Assembly, FeatureShare, LoopMisfit, Misfits, RedundancyShare, Spread
from mechscrew.analysis.assemble.run import assemble

__all__ = ["MAX_SAMPLES", "Assembly", "AssemblyTolerance", "FeatureShare", "LoopMisfit", "Misfits",
           "RedundancyShare", "Spread", "assemble", "read_tolerances"]
