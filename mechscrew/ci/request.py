"""One check, as the command line and the pytest plugin ask for it: the model, how to read it, what it must meet.

:class:`ModelOptions` is how a model is read and posed (xacro arguments, contacts, root joint,
package folders, λ, configuration overrides, closure), the options every command that loads a
model shares; :func:`load_model` reads a model with them. :class:`CheckRequest` adds the
expectations and the analysis thresholds; :func:`run` loads, analyses and checks it.
``mechscrew check`` builds a request from its arguments, the pytest plugin from a
``[tool.mechscrew]`` entry (:meth:`mechscrew.ci.project_config.Entry.request`).

The errors carry fields (the option's value, the joint, its limits) and no command-line flag:
the command line words them with its flags.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from mechscrew.exceptions import MechscrewError

if TYPE_CHECKING:
    import urdf_ext
    from mechscrew.analysis.check import Analysis
    from mechscrew.analysis.tolerance import DesignTolerance
    from mechscrew.ci.expectations import CheckResult
    from mechscrew.io.names import Naming
    from mechscrew.utils import Tolerances
    from urdf_ext import ClosedLoopModel

__all__ = ["CheckRequest", "CheckRun", "ClosureOutsideLimitsError", "ModelOptions", "OutsideLimit",
           "ToleranceTextError", "analysed", "load_model", "parse_tolerance", "run"]


@dataclass(frozen=True)
class ModelOptions:
    """How a model is read and posed: the options of every command that loads one.

    Attributes:
        xacro_args: xacro arguments (name → value).
        contacts: Sidecar TOML of contacts, loops and actuated joints (a bundled name too).
        floating: Free-flyer root; ``None``: the file, or example-robot-data for a robot by name.
        package_paths: Package name → folder (resolved) for ``$(find NAME)`` and ``package://``.
        trust_xacro: Run full xacro (a file the user trusts).
        model_name: The model of an SDFormat world of several.
        order: λ, 6 (spatial) or 3 (planar).
        q: Configuration overrides, joint → value [rad or m].
        close: Solve loop closure from the file's pose; ``None``: the command's default.
    """

    xacro_args: Mapping[str, str] = field(default_factory=dict)
    contacts: str | None = None
    floating: bool | None = None
    package_paths: Mapping[str, str] = field(default_factory=dict)
    trust_xacro: bool = False
    model_name: str | None = None
    order: int = 6
    q: Mapping[str, float] = field(default_factory=dict)
    close: bool | None = None

    def policy(self) -> urdf_ext.InputPolicy:
        """xacro trust and package folders, as :func:`urdf_ext.load` takes them."""
        import urdf_ext

        return urdf_ext.InputPolicy(trust_xacro=self.trust_xacro, package_paths=dict(self.package_paths))


def load_model(model: str, options: ModelOptions, naming: Naming | None = None) -> ClosedLoopModel:
    """Read ``model`` (a path, bundled model or robot name) as ``options`` say (:func:`mechscrew.load`;
    ``naming``: how the caller names files to the user)."""
    from mechscrew.io.registry import load

    return load(model, contacts=options.contacts, floating=options.floating, policy=options.policy(),
                model_name=options.model_name, naming=naming, **options.xacro_args)


class ToleranceTextError(MechscrewError):
    """A design tolerance written ``ANGLE[,LENGTH]`` that is not one.

    Attributes:
        text: As written.
        problem: What is wrong with it.
    """

    def __init__(self, text: str, problem: str) -> None:
        self.text = text
        self.problem = problem
        super().__init__(f"tolerance {text}: {problem}")


def parse_tolerance(text: str) -> DesignTolerance:
    """``ANGLE[,LENGTH]`` [rad, m] as a design tolerance.

    Raises:
        ToleranceTextError: Not one or two finite numbers, or a value the tolerance refuses.
    """
    from mechscrew.analysis.tolerance import DesignTolerance

    expected = "expected ANGLE[,LENGTH], numbers [rad, m]"
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError as err:
        raise ToleranceTextError(text, expected) from err
    if len(values) not in (1, 2) or not all(math.isfinite(v) for v in values):
        raise ToleranceTextError(text, expected)
    try:
        return DesignTolerance(values[0], values[1] if len(values) == 2 else None)
    except ValueError as err:
        raise ToleranceTextError(text, str(err)) from err


def _default_thresholds() -> Tolerances:
    from mechscrew.utils import DEFAULT

    return DEFAULT


@dataclass(frozen=True)
class CheckRequest:
    """One model to check.

    Attributes:
        model: A path, a bundled model or a robot name.
        options: How to read and pose it.
        expect: Normalised expectations (field → value), checked with the file's.
        file_expect: Check the file's ``<mechscrew:expect>`` too.
        actuated: Actuated joints, or ``None`` for those the file declares.
        tolerance: Design tolerance [rad, m], or ``None``.
        thresholds: Rank thresholds.
        name: The model's name in the result (default: ``model``).
        origin: Where ``expect`` came from, named in the unmet lines.
    """

    model: str
    options: ModelOptions = field(default_factory=ModelOptions)
    expect: Mapping[str, int | bool] = field(default_factory=dict)
    file_expect: bool = True
    actuated: tuple[str, ...] | None = None
    tolerance: DesignTolerance | None = None
    thresholds: Tolerances = field(default_factory=_default_thresholds)
    name: str | None = None
    origin: str = "expect"


@dataclass(frozen=True)
class OutsideLimit:
    """A configuration override outside its joint's limits in the file.

    Attributes:
        joint: The joint.
        value: The value given [rad or m].
        lower: Its lower limit [rad or m].
        upper: Its upper limit [rad or m].
    """

    joint: str
    value: float
    lower: float
    upper: float

    def __str__(self) -> str:
        return (f"{self.joint}={self.value:g} is outside the joint's limits [{self.lower:g}, {self.upper:g}] "
                "[rad or m] in the file")


class ClosureOutsideLimitsError(MechscrewError):
    """The loops do not close holding an override that lies outside its joint's limits.

    Attributes:
        error: The closure error.
        outside: The first override outside its limits.
    """

    def __init__(self, error: MechscrewError, outside: OutsideLimit) -> None:
        self.error = error
        self.outside = outside
        super().__init__(f"{error} (note: {outside})")


@dataclass(frozen=True)
class CheckRun:
    """A request's outcome.

    Attributes:
        model: The model read.
        result: Its analysis and the expectations it meets or not.
        outside: The overrides outside their joints' limits (warnings).
    """

    model: ClosedLoopModel
    result: CheckResult
    outside: tuple[OutsideLimit, ...] = ()


def analysed(request: CheckRequest,
             naming: Naming | None = None) -> tuple[ClosedLoopModel, Analysis, tuple[OutsideLimit, ...]]:
    """Load the request's model and analyse it at its pose (no expectations; ``naming``: how the
    caller names files to the user).

    Raises:
        ClosureOutsideLimitsError: The loops do not close and an override is outside its limits.
        MechscrewError: The analysis refuses the model or the options.
        urdf_ext.UrdfExtError: The model cannot be read.
    """
    from mechscrew import kinematics
    from mechscrew.analysis.check import analyse
    from mechscrew.exceptions import ClosureError

    options = request.options
    model = load_model(request.model, options, naming)
    q = dict(options.q)
    outside = tuple(OutsideLimit(joint, value, lower, upper)
                    for joint, value, lower, upper in kinematics.outside_limits(model, q))
    try:
        analysis = analyse(model, q or None, order=options.order, close_reference=bool(options.close),
                           actuated=None if request.actuated is None else list(request.actuated),
                           thresholds=request.thresholds, tolerance=request.tolerance)
    except ClosureError as err:
        if not outside:
            raise
        raise ClosureOutsideLimitsError(err, outside[0]) from err
    return model, analysis, outside


def run(request: CheckRequest, naming: Naming | None = None) -> CheckRun:
    """Load, analyse and check the request's model; nothing is printed (``naming``: how the caller
    names files to the user).

    Raises:
        ClosureOutsideLimitsError: The loops do not close and an override is outside its limits.
        MechscrewError: The analysis refuses the model or the options.
        urdf_ext.UrdfExtError: The model cannot be read, or declares a bad expectation.
    """
    from mechscrew.ci import expectations

    model, analysis, outside = analysed(request, naming)
    result = expectations.check(request.name or request.model, analysis, model, request.expect, request.origin,
                                request.file_expect)
    return CheckRun(model, result, outside)
