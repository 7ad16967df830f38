"""Exceptions raised by the analysis.

Every error carries the offending values so a front end can print one line.
"""

from __future__ import annotations

__all__ = [
    "ClosureError",
    "ConfigurationError",
    "ExpectationError",
    "IdentityError",
    "MechscrewError",
    "ModelNotFoundError",
    "ModelSizeError",
    "OutputError",
    "PlanarityError",
    "TrajectoryError",
]


class MechscrewError(Exception):
    """Base class of every error raised by :mod:`mechscrew`."""


class ModelNotFoundError(MechscrewError):
    """A model name is neither a file, a bundled model nor a known robot."""

    def __init__(self, name: str, known: list[str]) -> None:
        self.name = name
        self.known = known
        shown = ", ".join(known[:12]) + (", ..." if len(known) > 12 else "")
        super().__init__(f"{name}: no such file or model; give a file path or one of: {shown}")


class ModelSizeError(MechscrewError):
    """A model is too big for the analysis to hold in bounded memory.

    Attributes:
        source: File the model was read from.
    """

    def __init__(self, source: str, problem: str, fix: str) -> None:
        self.source = source
        super().__init__(f"{source}: {problem}; {fix}")


class ConfigurationError(MechscrewError):
    """A configuration names an unknown joint or gives a bad value."""

    def __init__(self, source: str, joint: str, problem: str, fix: str, option: str = "--q") -> None:
        self.source = source
        self.joint = joint
        super().__init__(f"{source}: {option} {joint}: {problem}; {fix}")


class ClosureError(MechscrewError):
    """A loop cannot be closed from the given configuration.

    Attributes:
        loop: Name of the loop (or coupling) with the largest residual.
        residual: Its residual norm after the last iteration (scaled, [-]).
    """

    def __init__(self, source: str, loop: str, residual: float, fix: str) -> None:
        self.source = source
        self.loop = loop
        self.residual = residual
        super().__init__(f"{source}: loop {loop!r} does not close (residual {residual:.3g}); {fix}")


class PlanarityError(MechscrewError):
    """A planar analysis (λ = 3) was asked for a mechanism that is not planar."""

    def __init__(self, source: str, joint: str, problem: str) -> None:
        self.source = source
        self.joint = joint
        super().__init__(f"{source}: joint {joint!r} {problem}; analyse it with --lambda 6")


class ExpectationError(MechscrewError):
    """An expectation names an unknown field or gives a value of the wrong kind.

    Attributes:
        origin: Where it was given (``--expect``, ``assert_constraint``, a configuration file).
        field: The field as it was written.
        problem: What is wrong with it.
        fix: What to write instead.
    """

    def __init__(self, origin: str, field: str, problem: str, fix: str) -> None:
        self.origin = origin
        self.field = field
        self.problem = problem
        self.fix = fix
        super().__init__(f"{origin} {field}: {problem}; {fix}")


class IdentityError(MechscrewError):
    """The motion and action sides disagree on C_N: a bug in mechscrew, never a result."""


class TrajectoryError(MechscrewError):
    """A trajectory file or a drive specification is malformed.

    Attributes:
        source: File (or option) at fault.
        line: Line number in the file, when known.
    """

    def __init__(self, source: str, line: int | None, problem: str, fix: str) -> None:
        self.source = source
        self.line = line
        where = f"{source}:{line}" if line else source
        super().__init__(f"{where}: {problem}; {fix}")


class OutputError(MechscrewError):
    """A file mechscrew was asked to write is refused (outside the folder, a link, exists).

    Attributes:
        path: The file at fault.
    """

    def __init__(self, path: str, problem: str, fix: str) -> None:
        self.path = path
        super().__init__(f"{path}: {problem}; {fix}")
