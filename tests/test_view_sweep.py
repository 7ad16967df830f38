"""The page's sweep chart: every marker inside the count axis, axes with units, samples selectable."""

from __future__ import annotations

import re

import numpy as np
import pytest

import urdf_ext
from mechscrew.analysis.sweep import sweep
from mechscrew.view.sweep import MAX_DRAWN_SAMPLES, sweep_panel

from .conftest import MODELS

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def parallelogram():  # noqa: ANN201
    """The parallelogram driven half a turn: its constraint singularity (C_N 4) is crossed."""
    model = urdf_ext.load(MODELS / "parallelogram.urdf")
    return model, sweep(model, {"O": np.linspace(0.0, 3.14, 40)})


def test_every_marker_lies_inside_the_count_axis(parallelogram) -> None:  # noqa: ANN001
    """The highest count drawn (C_N at the singular pose, above the generic C_N) and the sample
    dots under the axis are strictly inside the axis's range, with room for a marker's size."""
    model, swept = parallelogram
    panel = sweep_panel(model, swept, 1.0)
    singular = [float(v) for tr in swept.transitions for v in tr.singular.values()]
    highest = max([*singular, float(np.max(swept.redundant_constraints))])
    assert highest > float(np.max(swept.redundant_constraints))  # the singular pose has one more C_N
    low, high = panel.counts
    assert panel.markers[1] == highest
    assert low + 0.3 < panel.markers[0] and panel.markers[1] < high - 0.3


def test_axes_name_their_units(parallelogram) -> None:  # noqa: ANN001
    model, swept = parallelogram
    svg = sweep_panel(model, swept, 1.0).svg
    texts = re.findall(r"<text[^>]*>([^<]*)</text>", svg)
    assert "O [rad]" in texts
    assert any(t.startswith("count [") for t in texts)


def test_each_closed_sample_is_selectable(parallelogram) -> None:  # noqa: ANN001
    """One element per closed sample with its number, a tooltip naming its counts; one per transition part."""
    model, swept = parallelogram
    panel = sweep_panel(model, swept, 1.0)
    samples = [int(k) for k in re.findall(r'class="sample" data-sample="(\d+)"', panel.svg)]
    assert samples == list(np.flatnonzero(swept.closed))[:MAX_DRAWN_SAMPLES] and panel.samples == len(samples)
    assert f"C_N {int(swept.redundant_constraints[7])}" in panel.svg.split('data-sample="7"')[1][:200]
    assert set(re.findall(r'class="transition" data-transition="(\d+)"', panel.svg)) == {
        str(j) for j in range(len(swept.transitions))}
