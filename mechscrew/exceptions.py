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
    "PatternError",
    "PlanarityError",
    "TrajectoryError",
]


class MechscrewError(Exception):
    """Base class of every error raised by :mod:`mechscrew`.

    Attributes:
        hint: Which fix the error proposes, for a front end that words it in its own terms (the
            command line: :data:`mechscrew.cli.hints.FIXES`); ``""`` when its text is the same.
    """

    hint: str = ""


class ModelNotFoundError(MechscrewError):
    """A model name is neither a file, a bundled model nor a known robot (or names a folder).

    Attributes:
        name: The name as given.
        known: The bundled models and installed robots.
        close: The known names closest to ``name`` ("did you mean"), best first.
        folder: Whether ``name`` is a folder (``files`` then lists the model files in it).
    """

    #: The file types :func:`mechscrew.load` reads.
    FILE_TYPES = ".urdf (URDF+), .xacro/.urdf.xacro, .sdf (SDFormat), .xml/.mjcf (MJCF)"

    def __init__(self, name: str, known: list[str], folder: bool = False, files: list[str] | None = None) -> None:
        import difflib

        self.name = name
        self.known = known
        self.folder = folder
        self.close = difflib.get_close_matches(name, known, n=3, cutoff=0.6)
        if not self.close:
            lowered = name.lower()
            self.close = [k for k in known if lowered and (lowered in k.lower() or k.lower() in lowered)][:3]
        if folder:
            listed = ", ".join((files or [])[:8]) + (", ..." if len(files or []) > 8 else "")
            inside = f"; it holds {listed}" if listed else "; it holds none"
            super().__init__(f"{name}: is a folder, not a model file; give a file: {self.FILE_TYPES}{inside}")
            return
        hint = f"did you mean {' or '.join(self.close)}? " if self.close else ""
        super().__init__(f"{name}: no such file, bundled model or robot; {hint}give a file path, a bundled model "
                         f"(mechscrew models) or an example-robot-data robot (mechscrew robots)")


class ModelSizeError(MechscrewError):
    """A model is too big for the analysis to hold in bounded memory.

    Attributes:
        source: File the model was read from.
    """

    def __init__(self, source: str, problem: str, fix: str) -> None:
        self.source = source
        super().__init__(f"{source}: {problem}; {fix}")


class PatternError(MechscrewError):
    """A glob pattern that matches too much.

    Attributes:
        pattern: The pattern.
        problem: What it does.
        fix: What to do instead.
    """

    def __init__(self, pattern: str, problem: str, fix: str) -> None:
        self.pattern = pattern
        self.problem = problem
        self.fix = fix
        super().__init__(f"{pattern}: {problem}; {fix}")


class ConfigurationError(MechscrewError):
    """A configuration names an unknown joint or gives a bad value.

    Attributes:
        source: The model (or file) at fault.
        joint: The joint (or value) at fault; the option itself when the option is at fault.
        option: Where it was given, named once: the library's parameter (``q``, the default;
            the command line words it as its flag, ``--q``), or an option of the command line.
        problem: What is wrong.
        fix: What to do instead.
    """

    def __init__(self, source: str, joint: str, problem: str, fix: str, option: str = "q", hint: str = "") -> None:
        self.source = source
        self.hint = hint
        self.joint = joint
        self.option = option
        self.problem = problem
        self.fix = fix
        subject = option if joint in ("", option) else f"{option} {joint}"
        super().__init__(f"{source}: {subject}: {problem}; {fix}")


class ClosureError(MechscrewError):
    """A loop cannot be closed from the given configuration.

    Attributes:
        source: The model.
        loop: Name of the loop (or coupling) with the largest residual.
        residual: Its residual norm after the last iteration (scaled, [-]).
        fix: What to do, in the library's terms.
        cause: :attr:`AT_REFERENCE` (the file's pose does not close and no closure was asked
            for), :attr:`SOLVE` (the solver did not close it), or empty.
    """

    #: The file's reference pose does not close, and closure was not asked for.
    AT_REFERENCE = "reference"
    #: The closure solver did not reach a closed configuration.
    SOLVE = "solve"

    def __init__(self, source: str, loop: str, residual: float, fix: str, cause: str = "") -> None:
        self.source = source
        self.loop = loop
        self.residual = residual
        self.fix = fix
        self.cause = cause
        super().__init__(f"{source}: loop {loop!r} does not close (residual {residual:.3g}); {fix}")


class PlanarityError(MechscrewError):
    """A planar analysis (λ = 3) was asked for a mechanism that is not planar.

    Attributes:
        source: The model.
        joint: The joint that leaves the plane.
        problem: How.
        fix: What to do, in the library's terms (analyse it at λ = 6).
    """

    def __init__(self, source: str, joint: str, problem: str) -> None:
        self.source = source
        self.joint = joint
        self.problem = problem
        self.fix = "analyse it at λ = 6"
        super().__init__(f"{source}: joint {joint!r} {problem}; {self.fix}")


class ExpectationError(MechscrewError):
    """An expectation names an unknown field or gives a value of the wrong kind.

    Attributes:
        origin: Where it was given (``--expect``, ``assert_constraint``, a configuration file).
        field: The field as it was written.
        problem: What is wrong with it.
        fix: What to write instead.
    """

    def __init__(self, origin: str, field: str, problem: str, fix: str, hint: str = "") -> None:
        self.hint = hint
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
        problem: What is wrong.
        fix: What to do instead.
    """

    def __init__(self, source: str, line: int | None, problem: str, fix: str, hint: str = "") -> None:
        self.source = source
        self.line = line
        self.problem = problem
        self.fix = fix
        self.hint = hint
        where = f"{source}:{line}" if line else source
        super().__init__(f"{where}: {problem}; {fix}")


class OutputError(MechscrewError):
    """A file mechscrew was asked to write is refused (outside the folder, a link, exists).

    Attributes:
        path: The file at fault.
        problem: What is wrong with it.
        fix: What to do instead.
    """

    def __init__(self, path: str, problem: str, fix: str, hint: str = "") -> None:
        self.path = path
        self.problem = problem
        self.fix = fix
        self.hint = hint
        super().__init__(f"{path}: {problem}; {fix}")
