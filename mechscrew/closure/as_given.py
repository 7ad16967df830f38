"""Configurations taken as given (without closure): closed only where their loops and couplings are.

``check`` holds a pose to :data:`~mechscrew.closure.pose.CLOSURE_TOL`. ``sample`` without ``--close``
and ``sweep`` and ``map`` with ``--no-close`` analyse their configurations as given and hold
them to the same tolerance: one whose largest loop residual (scaled) or coupling error is not
below it is **open** (:func:`given_closure`). An open configuration is no pose of the
mechanism: it is not closed, keeps its residual, has no counts in the reports
(:func:`open_poses` tells it from one that could not be closed), and the reports say so in one
sentence (:func:`open_note`).
"""

from __future__ import annotations

import numpy as np

from mechscrew import kinematics
from mechscrew.closure.pose import CLOSURE_TOL
from mechscrew.utils import readonly
from urdf_ext import ClosedLoopModel

__all__ = ["given_closure", "open_note", "open_poses"]


def given_closure(model: ClosedLoopModel, qs: np.ndarray, loop_residual: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The residual of configurations taken as given, and whether each is closed.

    Args:
        model: The mechanism.
        qs: (N, nq) configurations.
        loop_residual: (N,) their largest loop-closure error (scaled) [-], as the pipeline
            computes it (:func:`mechscrew.kinematics.loop_residual`).

    Returns:
        (N,) the larger of the loop residual and the largest coupling error [-, rad or m],
        and (N,) whether it is below :data:`~mechscrew.closure.pose.CLOSURE_TOL`.
    """
    residual = np.array(loop_residual, dtype=float).reshape(-1)
    if model.couplings:
        errors = kinematics.coupling_errors(model, qs)
        np.maximum(residual, errors.max(axis=1), out=residual)
    return residual, residual < CLOSURE_TOL


def open_poses(closed: np.ndarray, residual: np.ndarray) -> np.ndarray:
    """(N,) configurations analysed as given whose loops or couplings are open: not closed, with a
    finite residual (those that could not be closed have none, and are not among them)."""
    return readonly(~np.asarray(closed, dtype=bool) & np.isfinite(residual), bool)


def open_note(is_open: np.ndarray, residual: np.ndarray, noun: str, fix: str) -> str:
    """One clause saying how many configurations are open as given, the largest residual, and the
    fix; ``""`` when none is open.

    Args:
        is_open: (N,) the open configurations (:func:`open_poses`).
        residual: (N,) their residuals [-].
        noun: What the configurations are called (plural): ``configurations``, ``samples``.
        fix: How to close them, in the words of the command's options.
    """
    mask = np.asarray(is_open, dtype=bool)
    count = int(mask.sum())
    if not count:
        return ""
    worst = float(np.max(np.asarray(residual)[mask]))
    one = count == 1
    return (f"{count} of {mask.size} {noun} {'is' if one else 'are'} not closed: {'its' if one else 'their'} "
            f"loops are open as given (largest closure residual {worst:.3g}), so {'it has' if one else 'they have'} "
            f"no counts; {fix}")
