"""Seeded mutation fuzzer for mechscrew's command line.

Every bundled model (``models/*.urdf``, ``models/dialects/*``, ``models/contacts/*.toml``,
``tests/data/*``) and a few generated trajectories are mutated (byte flips, truncation,
element and attribute mutation with special values, deep nesting, huge repetition) and
fed to :func:`mechscrew.cli.main.main` in-process. Each outcome is classified as a clean
exit 0, 1 or 2 (with exactly one line on stderr) or as unclean (traceback, several
lines, leaked C-level output, another exit code, a hang).

Run ``python -m tests.fuzz --budget 10000`` for the long run; the test suite runs a
few hundred cases (``--fuzz-budget N`` or ``MECHSCREW_FUZZ_BUDGET`` change that).
"""
