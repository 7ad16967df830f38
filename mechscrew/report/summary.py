"""The summary of a check over many models: one verdict line each, then a table.

``mechscrew check robots/*.urdf cassie`` prints a line per model as it is analysed and a
table at the end; the exit code is the worst outcome (2 bad input > 1 expectation not
met > 0 met).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from mechscrew.ci.expectations import CheckResult
from mechscrew.io.text import escape_controls, escape_markdown, join_lines
from mechscrew.report.opening import sentence

__all__ = ["Outcome", "exit_code", "to_markdown", "to_text", "verdict_line"]


@dataclass(frozen=True)
class Outcome:
    """One model's outcome: its check, or the error that stopped it.

    Attributes:
        name: The model as the user named it.
        result: The check, ``None`` when the model could not be analysed.
        error: The one-line error in that case.
    """

    name: str
    result: CheckResult | None = None
    error: str = ""

    @property
    def code(self) -> int:
        """Exit code of this model alone: 0 met, 1 expectation not met, 2 error."""
        if self.result is None:
            return 2
        return 0 if self.result.met else 1

    @property
    def status(self) -> str:
        """``ok``, ``not met: FIELD, ...`` or ``error``."""
        if self.result is None:
            return "error"
        if self.result.met:
            return "ok"
        return "not met: " + ", ".join(u.field for u in self.result.unmet)


def exit_code(outcomes: Sequence[Outcome]) -> int:
    """The worst outcome: 2 > 1 > 0 (0 when there is none)."""
    return max((o.code for o in outcomes), default=0)


def verdict_line(outcome: Outcome) -> str:
    """``robots/arm.urdf: 6 independent motions and no redundant constraint: ...``, the report's opening
    sentence (:func:`~mechscrew.report.opening.sentence`: a singular pose says so, with the counts at
    the generic poses nearby), and the expectations not met."""
    if outcome.result is None:
        return escape_controls(f"{outcome.name}: error, not analysed")
    analysis = outcome.result.analysis
    text = f"{outcome.name}: {sentence(analysis)}"
    if not outcome.result.met:
        text += f" [expectation not met: {', '.join(u.field for u in outcome.result.unmet)}]"
    return escape_controls(text)


def _row(outcome: Outcome) -> tuple[str, ...]:
    if outcome.result is None:
        return (outcome.name, "-", "-", "-", "-", "-", outcome.status)
    a = outcome.result.analysis
    c = a.local.counts
    return (outcome.name, str(c.mobility), str(c.redundant_constraints), str(c.idle), str(c.net_freedom),
            "yes" if a.singular else "no", outcome.status)


_HEAD = ("model", "mobility", "redundant", "idle", "F_N", "singular", "result")


def _tally(outcomes: Sequence[Outcome]) -> str:
    met = sum(o.code == 0 for o in outcomes)
    unmet = sum(o.code == 1 for o in outcomes)
    errors = sum(o.code == 2 for o in outcomes)
    return (f"{len(outcomes)} models: {met} ok, {unmet} with expectations not met, "
            f"{errors} {'error' if errors == 1 else 'errors'}")


def to_text(outcomes: Sequence[Outcome]) -> str:
    """The summary table: counts and outcome per model, then the tally."""
    rows = [_HEAD] + [_row(o) for o in outcomes]
    rows = [tuple(escape_controls(cell) for cell in row) for row in rows]
    width = [max(len(row[i]) for row in rows) for i in range(len(_HEAD))]
    lines = []
    for row in rows:
        cells = [row[0].ljust(width[0])] + [row[i].rjust(width[i]) for i in range(1, 5)]
        cells += [row[5].ljust(width[5]), row[6]]
        lines.append("  ".join(cells).rstrip())
    lines.append(_tally(outcomes))
    return join_lines(lines)


def to_markdown(outcomes: Sequence[Outcome]) -> str:
    """The verdict lines as a list and the summary as a Markdown table (for CI summaries)."""
    lines = [f"- {escape_markdown(verdict_line(o))}" for o in outcomes] + ["", "| " + " | ".join(_HEAD) + " |",
                                                                           "|" + "---|" * len(_HEAD)]
    lines += ["| " + " | ".join(escape_markdown(cell) for cell in _row(o)) + " |" for o in outcomes]
    lines += ["", escape_markdown(_tally(outcomes))]
    return join_lines(lines)
