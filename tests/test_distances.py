"""First-order distances of M_N's singular values, for stacks of poses (mechscrew.analysis.distances)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mechscrew
import urdf_ext
from mechscrew import kinematics
from mechscrew.analysis import distances
from mechscrew.analysis.pipeline import pipeline_for
from mechscrew.analysis.tolerance import DesignTolerance

MODELS = Path(__file__).resolve().parent.parent / "models"


def _moved(spatial: np.ndarray, freedoms: np.ndarray, centre: np.ndarray, change: np.ndarray) -> np.ndarray:
    """The spatial twists with some freedoms' joint turned by change[:3] about its centre, then
    shifted by change[3:] (all at the centroid, lengths / L)."""
    rotation = Rotation.from_rotvec(change[:3]).as_matrix()
    out = np.array(spatial)
    omega = rotation @ out[0, :3, freedoms].T
    shift = centre + change[3:] - rotation @ centre
    out[0, :3, freedoms] = omega.T
    out[0, 3:, freedoms] = (rotation @ out[0, 3:, freedoms].T + np.cross(shift[:, None], omega, axis=0)).T
    return out


def test_the_nearest_kept_distance_is_sigma_over_its_finite_difference_gradient() -> None:
    """Independently of the solve: for a full-rank block (one equation), the least change of one
    joint that zeroes σ_min is σ_min / |∂σ_min/∂ξ_e|, the gradient taken by central differences
    of the SVD of the rebuilt block, minimised over the joints. 3-UPU poses near the base plane."""
    model = urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")
    grid = {"UA0_r0": np.array([-0.04, 0.005, 0.02]), "P0": np.array([0.05])}
    qs = np.asarray(mechscrew.workspace_map(model, grid).q)
    pipeline = pipeline_for(model)
    js = kinematics.screws(model, qs, centres=True)
    ranks = np.asarray(pipeline.evaluate(js).motion.blocks)
    assert np.all(ranks[:, 0] == 12)  # R = k = 12: the nearest kept decision has one equation
    kept, _, _ = distances.stack_distances(pipeline, js, ranks, DesignTolerance(0.3))
    block = pipeline.decomposition.blocks[0]
    step = 1e-6
    for k in range(len(js)):
        spatial = pipeline.spatial(js.twists[k:k + 1])
        sigma = np.linalg.svd(distances.block_rows(pipeline, spatial, 0)[0][0], compute_uv=False)[-1]
        best = np.inf
        for edge in np.unique(pipeline.freedom_edge[block.freedoms]):
            on = block.freedoms[pipeline.freedom_edge[block.freedoms] == edge]
            centre = (js.centres[k, edge] - pipeline.centre) / pipeline.length  # centres are by edge
            gradient = np.zeros(6)
            for c in range(6):
                change = np.zeros(6)
                change[c] = step
                up, down = (np.linalg.svd(distances.block_rows(pipeline, _moved(spatial, on, centre, sign * change),
                                                               0)[0][0], compute_uv=False)[-1] for sign in (1, -1))
                gradient[c] = (up - down) / (2 * step)
            best = min(best, sigma / np.linalg.norm(gradient))
        assert np.isclose(kept[k], best, rtol=1e-4), (k, kept[k], best)


@pytest.mark.parametrize("name", ["tsai_3upu_base_plane", "tsai_3upu", "hooke_skew"])
def test_stack_distances_from_the_pipelines_spectra_are_those_decomposed_afresh(name: str) -> None:
    """M_N ranked whole (universal loop joints: no reduced network): the SVD the ranks were decided
    on serves the distances, with the same answers (to rounding) as decomposing the blocks again."""
    model = urdf_ext.load(Path(__file__).resolve().parent.parent / "models" / f"{name}.urdf")
    rng = np.random.default_rng(11)
    qs = np.stack([mechscrew.close(model, kinematics.perturb(model, model.q_ref, rng, 0.05)).q for _ in range(6)])
    pipeline = pipeline_for(model)
    js = kinematics.screws(model, qs, centres=True)
    plain, kept = pipeline.evaluate(js), pipeline.evaluate(js, spectra=True)
    assert pipeline.reduced is None and len(kept.spectra) == len(pipeline.decomposition.blocks)
    assert plain.spectra == () and np.array_equal(plain.motion.blocks, kept.motion.blocks)
    assert np.allclose(plain.margin, kept.margin, rtol=1e-9, atol=0)
    for tolerance in (DesignTolerance(), DesignTolerance(0.05)):
        again = distances.stack_distances(pipeline, js, np.asarray(kept.motion.blocks), tolerance)
        shared = distances.stack_distances(pipeline, js, np.asarray(kept.motion.blocks), tolerance, kept.spectra)
        for a, b in zip(again, shared, strict=True):
            assert np.array_equal(np.isfinite(a), np.isfinite(b))
            assert np.allclose(a[np.isfinite(a)], b[np.isfinite(b)], rtol=1e-7, atol=1e-12)


def test_a_reduced_network_keeps_no_spectra() -> None:
    model = urdf_ext.load(Path(__file__).resolve().parent.parent / "models" / "four_bar.urdf")
    pipeline = pipeline_for(model)
    assert pipeline.reduced is not None and pipeline.evaluate(model.q_ref[None], spectra=True).spectra == ()
