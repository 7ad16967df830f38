"""The legend printed under a check's table (``explain``): every symbol and term of the report in words.

The short form of the README's glossary (its section Glossary), one line a term.
"""

from __future__ import annotations

from mechscrew.io.text import escape_markdown

__all__ = ["LEGEND", "legend_lines"]

#: (term, meaning) in the order the report shows them.
LEGEND: tuple[tuple[str, str], ...] = (
    ("λ", "order of the screw system: 6 for spatial motion, 3 for planar"),
    ("links n, joints j, loops l", "bodies (the ground included), joints, independent closed loops (l = j − n + 1)"),
    ("gross freedom F", "sum of the joints' freedoms"),
    ("gross constraint C", "sum of what the joints block: λ less each joint's freedoms"),
    ("Grübler M", "the counting formula's mobility, λ(n − 1) − C: blind to geometry (parallel pins, coaxial bearings)"),
    ("motion rank m", "independent loop-closure conditions on the joint rates (rank of the motion matrix)"),
    ("action rank a", "independent joint loads the loops can carry (rank of the action matrix)"),
    ("net freedom F_N", "F − m: independent motions, idle spins included"),
    ("redundant C_N", "C − a: redundant constraints, each a self-stress state (a load the joints carry with no "
                      "load applied), set by manufacturing error"),
    ("idle", "idle freedoms: a link turning alone about its own axis (a rod between two ball joints), moving "
             "nothing else"),
    ("mobility", "F_N − idle: the motions that move the mechanism"),
    ("MinCD", "minimal constraint design: C_N = 0, assembles and moves without forcing whatever the errors"),
    ("RedCD", "redundant constraint design: C_N > 0, the joints must be made to the tolerances the self-stress "
              "states name, or it binds"),
    ("force, couple, wrench", "a self-stress state's load: a force along a line, a pure moment about a direction, "
                              "or a force with a moment along it (pitch [m/rad])"),
    ("singular pose", "a pose whose counts differ from the poses a little way off"),
)


def legend_lines(markdown: bool) -> list[str]:
    """The legend: a blank line, a heading, a line per term (a Markdown list when ``markdown``)."""
    if markdown:
        return ["", "**Legend**", ""] + [f"- {escape_markdown(term)}: {escape_markdown(meaning)}"
                                         for term, meaning in LEGEND]
    return ["", "Legend:"] + [f"  {term}: {meaning}" for term, meaning in LEGEND]
