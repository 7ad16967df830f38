"""Helpers shared by the SDFormat tests (tests/test_sdf.py and tests/test_sdf_worlds.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.cli.main import main

__all__ = ["LINK", "_counts", "_one_error", "_twist", "_write"]

# A unit box link: SDFormat links carry their mass (default 1 kg); kinematics ignores it.
LINK = "<link name='{name}'><pose>{pose}</pose></link>"


def _write(tmp_path: Path, text: str, name: str = "robot.sdf") -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _counts(model: urdf_ext.ClosedLoopModel) -> tuple[int, int, int, int, int]:
    """(loops, gross freedom F, net freedom F_N, redundant C_N, idle) at the file's pose."""
    c = mechscrew.analyse(model).local.counts
    return (c.loops, c.gross_freedom, c.net_freedom, c.redundant_constraints, c.idle)


def _one_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert captured.out == "" and len(lines) == 1, captured.err
    return lines[0]


def _twist(model: urdf_ext.ClosedLoopModel, freedom: str) -> np.ndarray:
    """World twist ``[ω; v]`` (at the origin) of one freedom at the reference pose."""
    js = kinematics.screws(model, model.q_ref)
    return np.asarray(js.twists[0][:, js.freedom_names.index(freedom)])
