"""The bounds of an assembly assessment, importable without the analysis (for the command line's help)."""

#: Most samples of one assessment [-].
MAX_SAMPLES = 10_000_000
