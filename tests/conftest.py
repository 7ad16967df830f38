"""Shared fixtures: paths of the bundled models and of the shared URDF+ corpus."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
SHARED = ROOT.parent / "shared"
URDFPLUS = SHARED / "data" / "urdfplus"


@pytest.fixture
def urdfplus_dir() -> Path:
    if not URDFPLUS.is_dir():
        pytest.skip(f"shared URDF+ corpus not found at {URDFPLUS}")
    return URDFPLUS
