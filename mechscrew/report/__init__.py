"""Reports of every result: text, JSON contracts (``schemas/``), Markdown, CSV and pictures.

One module per result: :mod:`~mechscrew.report.check` (a check, ``mechscrew.report/1``, whose
functions this package also exports), :mod:`~mechscrew.report.sample`, :mod:`~mechscrew.report.sweep`,
:mod:`~mechscrew.report.suggest`, :mod:`~mechscrew.report.map` and :mod:`~mechscrew.report.summary`.
"""

from mechscrew.report.check import (
    SCHEMA,
    actuation_line,
    describe_axis,
    describe_idle,
    singular_differences,
    singular_line,
    to_dict,
    to_json,
    to_markdown,
    to_text,
    verdict,
)

__all__ = ["SCHEMA", "actuation_line", "describe_axis", "describe_idle", "singular_differences", "singular_line",
           "to_dict", "to_json", "to_markdown", "to_text", "verdict"]
