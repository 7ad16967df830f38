"""``mechscrew.assemble``: will the mechanism assemble with these tolerances?

Draws builds of the mechanism (every joint feature displaced by a normal error, see
:mod:`~mechscrew.analysis.assemble.errors`), assembles each as well as it goes (least squares
over every joint coordinate, :mod:`~mechscrew.analysis.assemble.misfit`), and reports what is
left: the misfit the parts must absorb by deformation or clearance, beside its first-order
prediction (:mod:`~mechscrew.analysis.assemble.first_order`), split onto the self-stress
states (:mod:`~mechscrew.analysis.assemble.states`) and onto the tolerances it comes from.

The builds run in blocks of :data:`~mechscrew.analysis.assemble.errors.BLOCK`, here or on Dask
workers (``workers``): each block is computed the same way wherever it runs, so the result is
the same bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from mechscrew.analysis.assemble import errors as draws
from mechscrew.analysis.assemble.chain import Chain
from mechscrew.analysis.assemble.first_order import Prediction, predict
from mechscrew.analysis.assemble.limits import MAX_SAMPLES
from mechscrew.analysis.assemble.misfit import Nominal, assemble_stack, nominal
from mechscrew.analysis.assemble.result import (
    Assembly,
    FeatureShare,
    LoopMisfit,
    Misfits,
    RedundancyShare,
    Spread,
    spread,
)
from mechscrew.analysis.assemble.states import state_basis
from mechscrew.closure.pose import close, residual_norm
from mechscrew.exceptions import ConfigurationError
from mechscrew.utils import CLOSURE_TOL, one_thread, readonly
from urdf_ext import ClosedLoopModel

__all__ = ["assemble"]


@dataclass(frozen=True)
class _Setup:
    """What every block needs: the nominal mechanisms, their splits, the errors' scale and the
    map of the first model's features onto each other's (index, rotation)."""

    chains: tuple[Chain, ...]
    splits: tuple[Nominal, ...]
    seed: int
    scale: np.ndarray
    maps: tuple[tuple[np.ndarray, np.ndarray], ...]

    def tools(self) -> _Setup:
        return self


def _run_block(setup: _Setup, job: tuple[int, int]) -> tuple[int, list[tuple[np.ndarray, np.ndarray]]]:
    """The best assemblies of one block of builds, for every model: (block, [(residual, reached)])."""
    block, count = job
    with one_thread():
        made = draws.draw(setup.seed, block, count, setup.scale)
        out = []
        for chain, split, (index, rotation) in zip(setup.chains, setup.splits, setup.maps, strict=True):
            errors = made if index.size == 0 else _mapped(made, index, rotation)
            misfit = assemble_stack(chain, split, errors)
            out.append((np.asarray(misfit.residual), np.asarray(misfit.reached)))
    return block, out


def _mapped(errors: np.ndarray, index: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """The same physical errors expressed in another model's feature frames."""
    out = np.empty((errors.shape[0], index.size, 6))
    out[..., :3] = np.einsum("kij,nkj->nki", rotation, errors[:, index, :3])
    out[..., 3:] = np.einsum("kij,nkj->nki", rotation, errors[:, index, 3:])
    return out


def _tolerance(tolerance: draws.AssemblyTolerance | float | tuple[float, float | None]) -> draws.AssemblyTolerance:
    if isinstance(tolerance, draws.AssemblyTolerance):
        return tolerance
    if isinstance(tolerance, tuple):
        return draws.AssemblyTolerance(*tolerance)
    return draws.AssemblyTolerance(tolerance)


def _pose(model: ClosedLoopModel) -> np.ndarray:
    q = np.array(model.q_ref, dtype=float)
    if model.loops and residual_norm(model, q)[0] > CLOSURE_TOL:
        q = np.array(close(model, q).q)
    return q


def _feature_map(first: Chain, other: Chain, source: str) -> tuple[np.ndarray, np.ndarray]:
    """Index of each of ``other``'s features among ``first``'s, and the rotation taking an error in the
    first's feature frame to the other's (the same physical error)."""
    keys = {(f.joint, f.body): k for k, f in enumerate(first.features)}
    mine = {f.joint for f in first.features}
    theirs = {f.joint for f in other.features}
    if not theirs <= mine or not theirs:  # the same joints, or fewer (suggest may remove a support)
        extra = sorted(theirs - mine) or sorted(mine)
        raise ConfigurationError(source, extra[0], f"is not a joint of {first.source} ({len(theirs - mine)} such)",
                                 "compare models with the same joints (the file suggest --write made)", option="--with")
    index, rotation = [], []
    for f in other.features:
        if (f.joint, f.body) not in keys:
            raise ConfigurationError(source, f.joint, f"joins {f.body} there, not in the other model",
                                     "compare models whose joints join the same links", option="--with")
        k = keys[(f.joint, f.body)]
        index.append(k)
        rotation.append(f.rotation.T @ first.features[k].rotation)
    return np.array(index, dtype=int), np.array(rotation).reshape(-1, 3, 3)


def _norms(chain: Chain, residual: np.ndarray, reached: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each build's translation [m] and rotation [rad] misfit norms (NaN where not reached), and
    per loop (N, L, 2)."""
    blocks = residual.reshape(residual.shape[0], chain.n_loops, 6)
    per_loop = np.stack([np.linalg.norm(blocks[..., 3:], axis=-1) * chain.length,
                         np.linalg.norm(blocks[..., :3], axis=-1)], axis=-1)
    lengths = np.sqrt(np.sum(per_loop[..., 0] ** 2, axis=1))
    angles = np.sqrt(np.sum(per_loop[..., 1] ** 2, axis=1))
    lengths[~reached] = np.nan
    angles[~reached] = np.nan
    return lengths, angles, per_loop


@dataclass(frozen=True)
class _Asked:
    """What every model's summary is asked for: the seed, the resolved tolerance and clearance."""

    seed: int
    tolerance: tuple[float, float]
    clearance: tuple[float, float] | None


def _summary(model: ClosedLoopModel, chain: Chain, split: Nominal, scale: np.ndarray,
             outcome: tuple[np.ndarray, np.ndarray], asked: _Asked) -> Assembly:
    """One model's result from its builds' residuals and whether each was reached."""
    residual, reached = outcome
    seed, tolerance, clearance = asked.seed, asked.tolerance, asked.clearance
    lengths, angles, per_loop = _norms(chain, residual, reached)
    good = residual[reached]
    prediction = predict(chain.feature_jacobian(), split.stresses, scale, chain.length)
    frames = chain.loop_frames()
    loops = []
    for i, name in enumerate(chain.loop_names):
        world = good[:, 6 * i + 3:6 * i + 6] @ frames[i, :3, :3].T
        moment = world.T @ world
        direction = np.linalg.eigh(moment)[1][:, -1] if np.any(moment) else np.zeros(3)
        direction = direction * (1.0 if direction[np.argmax(np.abs(direction))] >= 0 else -1.0)
        loops.append(LoopMisfit(name, Misfits(spread(per_loop[reached, i, 0]), spread(per_loop[reached, i, 1])),
                                tuple(float(round(x, 12)) + 0.0 for x in direction)))  # type: ignore[arg-type]
    assembled = None
    if clearance is not None:
        fits = np.all((per_loop[..., 0] <= clearance[0]) & (per_loop[..., 1] <= clearance[1]), axis=1) & reached
        assembled = float(np.mean(fits)) if fits.size else 0.0
    lengths_r, angles_r = readonly(lengths), readonly(angles)
    return Assembly(
        model=model.name, source=model.source, samples=int(residual.shape[0]), seed=int(seed),
        tolerance=tolerance, length=float(chain.length), redundant_constraints=int(split.stresses.shape[1]),
        reached=int(np.sum(reached)), misfit=Misfits(spread(lengths[reached]), spread(angles[reached])),
        first_order=_predicted(prediction), loops=tuple(loops),
        per_redundancy=_per_redundancy(model, chain, split, good), sensitivity=_sensitivity(chain, prediction),
        clearance=clearance, assembled_fraction=assembled, lengths=lengths_r, angles=angles_r,
        first_order_weights=(prediction.length_weights, prediction.angle_weights))


def _predicted(prediction: Prediction) -> Misfits:
    return Misfits(Spread(*prediction.length, None), Spread(*prediction.angle, None))


def _per_redundancy(model: ClosedLoopModel, chain: Chain, split: Nominal, good: np.ndarray
                    ) -> tuple[RedundancyShare, ...]:
    names = {j: tj.name for tj in model.tree_joints for j in tj.joints}
    basis = state_basis(chain, split.stresses, names)
    if basis.vectors.shape[1] == 0:
        return ()
    c = basis.coefficients(good)  # (N, C_N)
    energy = np.sum(c**2, axis=0)
    total = float(energy.sum())
    out = []
    for k in range(basis.vectors.shape[1]):
        part = c[:, k, None] * basis.vectors[:, k][None, :]  # (N, 6L)
        blocks = part.reshape(part.shape[0], -1, 6)
        length = np.sqrt(np.sum(blocks[..., 3:] ** 2, axis=(1, 2))) * chain.length
        angle = np.sqrt(np.sum(blocks[..., :3] ** 2, axis=(1, 2)))
        out.append(RedundancyShare(basis.pivots[k], basis.joints[k], basis.kinds[k], basis.axes[k],
                                   float(energy[k] / total) if total > 0 else 0.0,
                                   float(np.percentile(length, 95)) if length.size else 0.0,
                                   float(np.percentile(angle, 95)) if angle.size else 0.0))
    return tuple(sorted(out, key=lambda r: -r.share))


def _sensitivity(chain: Chain, prediction: Prediction) -> tuple[FeatureShare, ...]:
    total = float(prediction.contributions.sum())
    out = []
    for k, feature in enumerate(chain.features):
        for kind, part in (("angle", prediction.contributions[k, :3]), ("length", prediction.contributions[k, 3:])):
            share = float(part.sum()) / total if total > 0 else 0.0
            out.append(FeatureShare(feature.joint, feature.side, feature.body, kind, share))
    return tuple(sorted(out, key=lambda s: -s.share))


def assemble(
    model: ClosedLoopModel,
    tolerance: draws.AssemblyTolerance | float | tuple[float, float | None],
    samples: int = 1000,
    seed: int = 0,
    *,
    clearance: float | tuple[float, float | None] | None = None,
    compare: ClosedLoopModel | None = None,
    workers: int = 0,
    on_step: Callable[[int, int], None] | None = None,
) -> Assembly:
    """Will it assemble? The misfit of builds of ``model`` under manufacturing tolerances.

    Args:
        model: The mechanism, at its reference pose (closed first if it does not close).
        tolerance: Standard deviations of every joint feature's error: an
            :class:`~mechscrew.analysis.assemble.errors.AssemblyTolerance`, an angle [rad], or
            (angle [rad], length [m] or ``None``: angle × the characteristic length).
        samples: Builds to draw (1 to 10,000,000).
        seed: Seed of the draws (the same seed, the same builds).
        clearance: A joint clearance (length [m], angle [rad]; the angle defaults to the length
            divided by the characteristic length): the fraction of builds whose every loop's
            misfit fits within it is reported.
        compare: Another model with the same joints, or some of them (the file ``suggest --write``
            made, which may remove a support): the same builds (the same physical feature errors)
            are assembled on it too.
        workers: Dask worker processes (0: this process); the numbers are the same bit for bit.
        on_step: Called as ``on_step(done, total)`` after each block of builds.

    Raises:
        ValueError: A negative or non-finite tolerance or clearance, or a bad sample count.
        ConfigurationError: An unsupported joint, or ``compare`` with other joints.
    """
    tol = _tolerance(tolerance)
    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= MAX_SAMPLES:
        raise ValueError(f"samples {samples!r} must be a whole number from 1 to {MAX_SAMPLES:,}")
    models = [model] + ([compare] if compare is not None else [])
    chains = tuple(Chain(m, _pose(m)) for m in models)
    first = chains[0]
    scale = draws.sigmas(tol, first.length, [f.joint for f in first.features])
    maps = [(np.zeros(0, dtype=int), np.zeros((0, 3, 3)))]
    for other in chains[1:]:
        maps.append(_feature_map(first, other, compare.source if compare is not None else model.source))
    resolved_clearance = _clearance(clearance, first.length)
    with one_thread():
        splits = tuple(nominal(chain) for chain in chains)
    setup = _Setup(chains, splits, int(seed), readonly(scale), tuple(maps))
    residuals = [np.empty((samples, 6 * chain.n_loops)) for chain in chains]
    reached = [np.empty(samples, dtype=bool) for _ in chains]
    jobs = [(b, min(draws.BLOCK, samples - b * draws.BLOCK)) for b in range(math.ceil(samples / draws.BLOCK))]
    done = 0
    for block, results in _blocks(setup, jobs, workers, model.source):
        start = block * draws.BLOCK
        for k, (residual, ok) in enumerate(results):
            residuals[k][start:start + residual.shape[0]] = residual
            reached[k][start:start + residual.shape[0]] = ok
        done += results[0][0].shape[0]
        if on_step is not None:
            on_step(done, samples)
    angle, length = tol.resolved(first.length)
    summaries = []
    for k, (m, chain) in enumerate(zip(models, chains, strict=True)):
        own_scale = scale if k == 0 else scale[maps[k][0]]
        summaries.append(_summary(m, chain, splits[k], own_scale, (residuals[k], reached[k]),
                                  _Asked(int(seed), (angle, length), resolved_clearance)))
    return summaries[0] if len(summaries) == 1 else replace(summaries[0], compared=summaries[1])


def _clearance(clearance: float | tuple[float, float | None] | None, size: float) -> tuple[float, float] | None:
    if clearance is None:
        return None
    length, angle = (clearance, None) if not isinstance(clearance, tuple) else clearance
    for value, what in ((length, "clearance length [m]"), (angle, "clearance angle [rad]")):
        if value is not None:
            draws.nonnegative(value, what)
    return float(length), float(angle) if angle is not None else float(length) / size


def _blocks(setup: _Setup, jobs: Sequence[tuple[int, int]], workers: int, source: str
            ) -> Iterable[tuple[int, list[tuple[np.ndarray, np.ndarray]]]]:
    """The blocks' results, here (in order) or on a LocalCluster of ``workers`` (as they complete)."""
    if not workers:
        return (_run_block(setup, job) for job in jobs)
    from mechscrew.analysis.map import cluster as dask_cluster

    cluster = dask_cluster.Cluster(source, workers, None, setup=setup)
    try:
        return list(dask_cluster.run_chunks(cluster, _run_block, iter(jobs)))
    finally:
        cluster.close()
