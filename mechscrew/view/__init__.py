"""The HTML page of an analysis: verdict, coupling graph, 3D scene and sweep chart.

:func:`page` (in :mod:`mechscrew.view.html`) is imported on first use: the page's viewer bundle is
read only when a page is asked for.
"""

from typing import Any

__all__ = ["page"]


def __getattr__(name: str) -> Any:
    if name == "page":
        from mechscrew.view.html import page

        return page
    raise AttributeError(f"module 'mechscrew.view' has no attribute {name!r}")
