"""Assertions for hand-written tests: ``assert_constraint(model, redundant_constraints=0, ...)``.

A failed assertion reads like a failed ``mechscrew check``: the unmet fields first, each
with its value, the expected one and where that came from, then the text report (the
verdict, the counts and the redundancies)::

    from mechscrew.testing import assert_constraint

    def test_gripper_is_self_aligning():
        assert_constraint("robots/gripper.urdf", redundant_constraints=0, mobility=1, idle=0)

The pytest plugin's ``mechscrew_check`` fixture is a :class:`Checker`: the same
assertion, with relative paths taken from the repository's configuration folder.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import urdf_ext
from mechscrew.analysis.check import Analysis, analyse
from mechscrew.ci.expectations import CheckResult, check, normalise
from mechscrew.io.registry import load
from mechscrew.utils import DEFAULT, Tolerances, renamed
from urdf_ext import ClosedLoopModel

__all__ = ["Checker", "ExpectationNotMetError", "assert_constraint"]


class ExpectationNotMetError(AssertionError):
    """A model does not meet its expectations; the message is the check's failure text.

    Attributes:
        result: The check (its analysis, the expectations and the unmet ones).
    """

    def __init__(self, result: CheckResult) -> None:
        self.result = result
        super().__init__(result.failure_text())


@renamed(tol="thresholds")
def assert_constraint(
    model_or_path: ClosedLoopModel | str | Path,
    *,
    mobility: int | None = None,
    redundant_constraints: int | None = None,
    idle: int | None = None,
    net_freedom: int | None = None,
    singular: bool | None = None,
    generic: Mapping[str, int] | None = None,
    expect: Mapping[str, int | bool] | None = None,
    q: Mapping[str, float] | None = None,
    order: int = 6,
    contacts: str | Path | None = None,
    floating: bool | None = None,
    close: bool = False,
    actuated: Sequence[str] | None = None,
    file_expectations: bool = True,
    policy: urdf_ext.InputPolicy | None = None,
    thresholds: Tolerances = DEFAULT,
    name: str | None = None,
) -> Analysis:
    """Analyse a model and assert its counts.

    Args:
        model_or_path: A model, a file, a bundled model or an example-robot-data robot.
        mobility: Expected mobility (F_N − idle).
        redundant_constraints: Expected C_N.
        idle: Expected number of idle freedoms.
        net_freedom: Expected F_N.
        singular: Whether the pose is expected to be singular.
        generic: Expected counts at generic poses nearby (``{"redundant_constraints": 0}``).
        expect: Any other report fields, by the names of ``check --expect``.
        q: Joint → value overrides of the reference pose [rad or m].
        order: λ, 6 (spatial) or 3 (planar).
        contacts: Sidecar TOML file of contacts (a bare name is looked up in the bundled ones).
        floating: Free-flyer root (``None``: the file or the robot decides).
        close: Solve closure when the file's pose does not close.
        actuated: Actuated joints to check (default: the declared ones).
        file_expectations: Also check the file's ``<mechscrew:expect>`` for this λ; the
            values given here replace the file's for the same field.
        policy: xacro trust and package folders.
        thresholds: Rank thresholds.
        name: The model's name in the failure message (default: the model's own, or the
            path as given).

    Returns:
        The analysis, for further assertions.

    Raises:
        ExpectationNotMetError: A field differs (an :class:`AssertionError`, so pytest shows
            the failure text).
        ExpectationError: An unknown field in ``generic`` or ``expect``.
    """
    given: dict[str, object] = dict(expect or {})
    named = {"mobility": mobility, "redundant_constraints": redundant_constraints, "idle": idle,
             "net_freedom": net_freedom, "singular": singular}
    given.update({k: v for k, v in named.items() if v is not None})
    if generic:
        given["generic"] = dict(generic)
    expected = normalise(given, "assert_constraint")
    if isinstance(model_or_path, ClosedLoopModel):
        model = model_or_path
    else:
        model = load(model_or_path, contacts=contacts, floating=floating, policy=policy)
    if name is None:
        name = model.name if isinstance(model_or_path, ClosedLoopModel) else str(model_or_path)
    analysis = analyse(model, q, order=order, close_reference=close, thresholds=thresholds, actuated=actuated)
    result = check(name, analysis, model, expected, "assert_constraint", file_expectations)
    if not result.met:
        raise ExpectationNotMetError(result)
    return analysis


class Checker:
    """:func:`assert_constraint` with relative paths taken from a folder (the ``mechscrew_check`` fixture).

    Args:
        root: Folder of relative model and sidecar paths (the repository's configuration folder).
        policy: xacro trust and package folders used when a call gives none.
    """

    def __init__(self, root: Path, policy: urdf_ext.InputPolicy | None = None) -> None:
        self.root = Path(root)
        self.policy = policy

    def _path(self, value: str | Path) -> str | Path:
        candidate = self.root / value
        return candidate if not Path(value).is_absolute() and candidate.exists() else value

    def __call__(self, model_or_path: ClosedLoopModel | str | Path, **options: object) -> Analysis:
        """:func:`assert_constraint` on ``model_or_path``, with the same keywords."""
        if not isinstance(model_or_path, ClosedLoopModel):
            options.setdefault("name", str(model_or_path))
            model_or_path = self._path(model_or_path)
        if isinstance(options.get("contacts"), str | Path):
            options["contacts"] = self._path(options["contacts"])  # type: ignore[arg-type]
        options.setdefault("policy", self.policy)
        return assert_constraint(model_or_path, **options)  # type: ignore[arg-type]
