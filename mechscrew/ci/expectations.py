"""Expectations: the results a check is held to, and the fields that do not meet them.

An expectation names a field of the report contract (``mechscrew.report/1``) and the
value it must have. It comes from a ``<mechscrew:expect>`` element of the file, from
``check --expect``, from a ``[tool.mechscrew]`` table or from
:func:`mechscrew.testing.assert_constraint`; all of them take the same names:

- the integer fields of the report: ``lambda``, ``links``, ``joints``, ``loops``,
  ``gross_freedom``, ``gross_constraint``, ``gruebler_mobility``, ``motion_rank``,
  ``action_rank``, ``net_freedom``, ``redundant_constraints``, ``idle``, ``mobility``;
- the booleans ``singular`` and ``ambiguous``;
- ``generic.<field>`` (or ``generic_<field>``, the file's spelling) for the counts at
  generic poses nearby, so that a file saved at a singular pose can gate on its
  generic result;
- the short aliases ``redundant`` and ``C_N`` (redundant_constraints), ``F_N``
  (net_freedom) and ``gruebler`` (gruebler_mobility).

A file may declare one ``<mechscrew:expect>`` per screw-system order: the ones whose
``lambda`` is the analysed order (or that give none) are checked; ``note`` is free text.
Expectations given explicitly replace the file's for the same field.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from mechscrew.analysis.check import Analysis
from mechscrew.exceptions import ExpectationError
from mechscrew.io.text import escape_controls
from mechscrew.report import check as report
from urdf_ext import ClosedLoopModel, DescriptionError

__all__ = ["ALIASES", "BOOLEAN_FIELDS", "FILE", "INTEGER_FIELDS", "CheckResult", "Expected", "Unmet", "check",
           "declared", "field_name", "normalise", "parse"]

#: Integer fields of the report, in its order.
INTEGER_FIELDS = ("lambda", "links", "joints", "loops", "gross_freedom", "gross_constraint", "gruebler_mobility",
                  "motion_rank", "action_rank", "net_freedom", "redundant_constraints", "idle", "mobility")
#: Boolean fields of the report.
BOOLEAN_FIELDS = ("singular", "ambiguous")
#: Short names accepted for report fields.
ALIASES = {"redundant": "redundant_constraints", "C_N": "redundant_constraints", "F_N": "net_freedom",
           "gruebler": "gruebler_mobility"}
#: Origin of the expectations read from the file.
FILE = "<mechscrew:expect> in the file"
_GENERIC = tuple(f for f in INTEGER_FIELDS if f != "lambda")
_ORDER = {name: i for i, name in enumerate(
    INTEGER_FIELDS + BOOLEAN_FIELDS + tuple(f"generic.{f}" for f in _GENERIC))}
_NAMES_HELP = ("use a report field (" + ", ".join(INTEGER_FIELDS + BOOLEAN_FIELDS)
               + "), generic.<field>, or redundant, C_N, F_N, gruebler")


def field_name(name: str) -> str | None:
    """The report field ``name`` stands for (``redundant`` → ``redundant_constraints``,
    ``generic_net_freedom`` → ``generic.net_freedom``), or ``None`` when it names none."""
    name = name.strip()
    for prefix in ("generic.", "generic_"):
        if name.startswith(prefix):
            inner = ALIASES.get(name[len(prefix):], name[len(prefix):])
            return f"generic.{inner}" if inner in _GENERIC else None
    name = ALIASES.get(name, name)
    return name if name in INTEGER_FIELDS or name in BOOLEAN_FIELDS else None


def _value(field: str, value: object) -> int | bool | None:
    """``value`` as the kind of ``field`` (integer or boolean), or ``None`` when it is not one."""
    if field in BOOLEAN_FIELDS:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.strip().lower() in ("true", "false", "yes", "no", "1", "0"):
            return value.strip().lower() in ("true", "yes", "1")
        return None
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        try:
            return int(value.strip())
        except ValueError:
            return None
    return None


@dataclass(frozen=True)
class Expected:
    """One expectation: a report field, its value and where it was given."""

    field: str
    value: int | bool
    origin: str


@dataclass(frozen=True)
class Unmet:
    """A field whose value is not the expected one."""

    field: str
    actual: int | bool
    expected: int | bool
    origin: str

    def line(self) -> str:
        """``redundant_constraints is 3, expected 0 (--expect)``."""
        return f"{self.field} is {_show(self.actual)}, expected {_show(self.expected)} ({self.origin})"


def _show(value: int | bool) -> str:
    return str(value).lower() if isinstance(value, bool) else str(value)


def normalise(values: Mapping[str, object], origin: str) -> dict[str, int | bool]:
    """Field → value with the names resolved and the values checked.

    ``values`` may nest the generic fields (``{"generic": {"net_freedom": 3}}``, as a
    TOML table writes ``generic.net_freedom = 3``).

    Raises:
        ExpectationError: An unknown field, or a value that is not an integer (a
            boolean for ``singular`` and ``ambiguous``).
    """
    out: dict[str, int | bool] = {}
    for key, value in values.items():
        if key == "generic" and isinstance(value, Mapping):
            inner = normalise({f"generic.{k}": v for k, v in value.items()}, origin)
            out.update(inner)
            continue
        name = field_name(str(key))
        if name is None:
            raise ExpectationError(origin, escape_controls(str(key)), "is not a field of the report", _NAMES_HELP)
        checked = _value(name, value)
        if checked is None:
            kind = "true or false" if name in BOOLEAN_FIELDS else "an integer"
            raise ExpectationError(origin, f"{name}={escape_controls(str(value))}", f"expected {kind}",
                                   f"give {name} as {kind}")
        out[name] = checked
    return out


def parse(text: str | None, origin: str = "expect") -> dict[str, int | bool]:
    """``FIELD=VALUE,...`` (the ``--expect`` syntax) as field → value.

    Raises:
        ExpectationError: An item without ``=``, an unknown field or a bad value.
    """
    if not text:
        return {}
    pairs: dict[str, object] = {}
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ExpectationError(origin, escape_controls(item), "expected FIELD=VALUE",
                                   "write for example redundant_constraints=0,mobility=1", hint="expect.example")
        if key.strip() in pairs:
            raise ExpectationError(origin, escape_controls(key.strip()), "is given twice",
                                   "give each field once")
        pairs[key.strip()] = value
    return normalise(pairs, origin)


def declared(model: ClosedLoopModel, order: int) -> dict[str, int | bool]:
    """The expectations a file declares for the analysis at order ``order`` (λ).

    Raises:
        urdf_ext.DescriptionError: A declared value is not an integer (or a boolean).
    """
    out: dict[str, int | bool] = {}
    for element in model.expectations:
        given = {k: v for k, v in element.items() if k not in ("lambda", "note")}
        if "lambda" in element:
            lam = _value("lambda", element["lambda"])
            if lam not in (6, 3):
                raise DescriptionError(model.source, "<mechscrew:expect>", f"lambda={element['lambda']!r} is not "
                                       "6 or 3", 'write lambda="6" (spatial) or lambda="3" (planar)')
            if lam != order:
                continue
        try:
            out.update(normalise(given, "<mechscrew:expect>"))
        except ExpectationError as err:
            raise DescriptionError(model.source, "<mechscrew:expect>", f"{err.field} is not a value of that "
                                   "field", "write the integer (true or false for singular) the report gives") \
                from err
    return out


@dataclass(frozen=True)
class CheckResult:
    """An analysis held to its expectations.

    Attributes:
        name: The model as the user named it (path, bundled model or robot).
        analysis: The analysis.
        expected: Every expectation checked, in the report's field order.
        unmet: The ones not met.
    """

    name: str
    analysis: Analysis
    expected: tuple[Expected, ...]
    unmet: tuple[Unmet, ...]

    @property
    def met(self) -> bool:
        """Whether every expectation holds."""
        return not self.unmet

    def unmet_lines(self) -> list[str]:
        """One line per unmet field, naming the model: ``four_bar.urdf: redundant_constraints is 3, ...``."""
        return [escape_controls(f"{self.name}: {u.line()}") for u in self.unmet]

    def failure_text(self) -> str:
        """The unmet fields first, then the text report (verdict, counts, redundancies)."""
        head = [f"{self.name}: expectation not met"] + [f"  {u.line()}" for u in self.unmet]
        return "\n".join(escape_controls(line) for line in head) + "\n\n" + report.to_text(self.analysis)


def _actual(data: Mapping[str, Any], field: str) -> int | bool:
    value = data["generic"][field[len("generic."):]] if field.startswith("generic.") else data[field]
    return bool(value) if field in BOOLEAN_FIELDS else int(value)


def check(
    name: str,
    analysis: Analysis,
    model: ClosedLoopModel | None = None,
    given: Mapping[str, int | bool] | None = None,
    origin: str = "expect",
    file_expectations: bool = True,
) -> CheckResult:
    """Hold ``analysis`` to the expectations of its file and to ``given``.

    Args:
        name: The model as the user named it.
        analysis: Its analysis.
        model: The model analysed, whose ``<mechscrew:expect>`` are checked (none when ``None``).
        given: Normalised expectations (:func:`normalise`); they replace the file's for the
            same field.
        origin: Where ``given`` came from, named in the unmet lines.
        file_expectations: Check the file's ``<mechscrew:expect>`` (``--no-expect`` turns it off).

    Raises:
        urdf_ext.DescriptionError: The file declares a value of the wrong kind.
    """
    order = analysis.local.counts.order
    expected: dict[str, Expected] = {}
    if model is not None and file_expectations:
        expected.update({k: Expected(k, v, FILE) for k, v in declared(model, order).items()})
    expected.update({k: Expected(k, v, origin) for k, v in (given or {}).items()})
    ordered = tuple(sorted(expected.values(), key=lambda e: _ORDER[e.field]))
    data = report.to_dict(analysis)
    unmet = tuple(Unmet(e.field, actual, e.value, e.origin) for e in ordered
                  if (actual := _actual(data, e.field)) != e.value)
    return CheckResult(name, analysis, ordered, unmet)
