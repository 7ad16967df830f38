"""A loop joint as Pinocchio's own constraint model (for users who close loops the Pinocchio way)."""

from __future__ import annotations

from typing import Any

import numpy as np

from mechscrew.kinematics.context import pin
from urdf_ext import ClosedLoopModel, LoopJoint

__all__ = ["anchor_constraint"]


def anchor_constraint(model: ClosedLoopModel, loop: LoopJoint, point: bool) -> Any:
    """Pinocchio's constraint model of one loop: a point anchor (translations only) or a frame anchor.

    Its rows are Pinocchio's ``[v; ω]`` of the successor frame relative to the predecessor's.
    """
    tree = model.tree

    def anchor(link: str, body: int, frame: np.ndarray) -> tuple[int, pin.SE3]:
        if link == "universe" or body == 0 and not tree.existFrame(link):
            return 0, pin.SE3(frame)
        f = tree.frames[tree.getFrameId(link, pin.FrameType.BODY)]
        return int(f.parentJoint), f.placement * pin.SE3(frame)

    j1, m1 = anchor(loop.predecessor, loop.predecessor_body, loop.predecessor_frame)
    j2, m2 = anchor(loop.successor, loop.successor_body, loop.successor_frame)
    kind = pin.PointAnchorConstraintModel if point else pin.FrameAnchorConstraintModel
    return kind(tree, j1, m1, j2, m2)
