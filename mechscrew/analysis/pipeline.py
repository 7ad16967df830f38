"""The one analysis pipeline: stacks of poses in, Davies counts out.

:class:`Pipeline` holds everything that depends on the model alone (coupling graph,
coupling equations, block structure of ``M_N``, the reduced network, the idle groups,
the actuated freedoms, the plane of motion), made once. :meth:`Pipeline.evaluate` runs a
stack of N configurations through it; :meth:`Pipeline.pose` is the same evaluation at
one configuration (N = 1) plus the named details a report needs: idle motions, locked
freedoms, independent inputs, self-stress states. ``check``, ``sample``, ``sweep``,
``suggest`` and the actuation check all go through it.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from functools import cached_property, lru_cache

import numpy as np

from mechscrew import kinematics
from mechscrew.analysis.chunks import EVALUATION_CHUNK, joined, runs
from mechscrew.analysis.generic import generic_configurations
from mechscrew.analysis.plane import plane_basis
from mechscrew.analysis.results import StackResult
from mechscrew.davies.decompose import Block, Decomposition, decompose
from mechscrew.davies.graph import CouplingGraph, coupling_graph
from mechscrew.davies.idle import IdleSearch
from mechscrew.davies.inputs import independent_inputs
from mechscrew.davies.network import action, motion_stack
from mechscrew.davies.rank import BatchedRanks, Rank, Spectrum, rank_blocks_batched, rank_matrices, spectra_batched
from mechscrew.davies.reduced import ReducedNetwork
from mechscrew.davies.result import Counts, IdleFreedom, PoseResult
from mechscrew.davies.screws import screw_axis
from mechscrew.davies.stresses import self_stresses
from mechscrew.exceptions import IdentityError, ModelSizeError, PlanarityError
from mechscrew.utils import (
    CLOSURE_TOL,
    DEFAULT,
    OUT_OF_PLANE,
    RANK_TIE,
    SPAN_RANK,
    TINY,
    TRANSLATION,
    UNIT_ZERO,
    Tolerances,
    cross,
    ground_node,
    readonly,
    renamed,
)
from urdf_ext import ClosedLoopModel

__all__ = ["EVALUATION_CHUNK", "MAX_BLOCK_BYTES", "Pipeline", "StackResult", "pipeline_for"]

#: Largest block of a network assembled densely [bytes]: loops that share joints are one
#: block (a chain of independent loops is many small ones, a plain tree none).
MAX_BLOCK_BYTES = 512 * 2**20


@renamed(tol="thresholds")
@lru_cache(maxsize=32)
def pipeline_for(model: ClosedLoopModel, order: int = 6, thresholds: Tolerances = DEFAULT,
                 actuated: tuple[int, ...] = ()) -> Pipeline:
    """The pipeline of a model, made once per (model, λ, thresholds, actuated freedoms):
    models are immutable, so ``check``, ``sample`` and ``sweep`` calls on one model share it."""
    return Pipeline(model, order, thresholds, actuated)


class Pipeline:
    """The Davies analysis of one model, set up once and run on stacks of configurations.

    Args:
        model: The mechanism.
        order: λ, 6 (spatial) or 3 (planar).
        thresholds: Rank thresholds.
        actuated: Freedom indices locked for the actuation test (none by default).

    Raises:
        PlanarityError: ``order == 3`` for a mechanism whose joints do not share a plane.
    """

    @renamed(tol="thresholds")
    def __init__(self, model: ClosedLoopModel, order: int = 6, thresholds: Tolerances = DEFAULT,
                 actuated: Sequence[int] = ()) -> None:
        if order not in (3, 6):
            raise ValueError(f"order must be 6 or 3, not {order}")
        self.model, self.order, self.thresholds = model, order, thresholds
        self.graph: CouplingGraph = coupling_graph(model)
        probe = kinematics.screws(model, model.q_ref)
        self.freedom_edge: np.ndarray = probe.freedom_edge
        self.names: tuple[str, ...] = probe.freedom_names
        self.length: float = probe.length
        self.centre: np.ndarray = kinematics.characteristic_centre(model)
        # Translation freedoms (no rotation at the reference pose) are ranked with unit
        # columns: their rates are lengths per second, whose size depends on the units.
        translational = np.linalg.norm(probe.twists[0, :3], axis=0) < TRANSLATION
        self.column_scale = readonly(np.where(translational, self.length, 1.0))
        self.n_free = int(self.freedom_edge.size)
        self.n_tree = int(np.sum(self.freedom_edge < self.graph.n_tree))
        self.tree_columns = kinematics.tree_columns(model)
        self.couplings = readonly(kinematics.coupling_matrix(model) * self.column_scale[None, :])
        self.kinds = tuple(tj.kind for tj in model.tree_joints) + tuple(lp.kind for lp in model.loops)
        self.actuated = readonly(np.array(sorted(set(actuated)), dtype=int), int)
        self.unlocked = readonly(np.setdiff1d(np.arange(self.n_free), self.actuated), int)
        self.basis: np.ndarray | None = None
        if order == 3:
            spatial = self.spatial(probe.twists)[0]
            self.basis = plane_basis(model, spatial, self.names)
            self.scaled(probe)  # every freedom in that plane, or PlanarityError
        # Idle candidates now; their structure is decided on first use (:attr:`idle`), or near
        # another pose (:meth:`idle_near`, which ``check`` uses: no closure near the reference then).
        errors = kinematics.loop_errors(model, probe)
        self._reference = self.scaled(probe) if not errors.size or float(errors.max()) < CLOSURE_TOL else None
        self._idle_base = IdleSearch(self.graph, self.freedom_edge, self.couplings, self.kinds, (), thresholds, order,
                                     decide=False)
        self._idle_locked_base = IdleSearch(self.graph, self.freedom_edge, self.couplings, self.kinds,
                                            self.actuated, thresholds, order, decide=False) \
            if self.actuated.size else None
        self.decomposition: Decomposition = decompose(self.graph, self.freedom_edge, self.couplings, order)
        self.locked_decomposition: Decomposition = decompose(
            self.graph, self.freedom_edge[self.unlocked], self.couplings[:, self.unlocked], order) \
            if self.actuated.size else self.decomposition
        # The reduced network needs every loop freedom free (they are eliminated exactly).
        self.reduced: ReducedNetwork | None = None
        self.reduced_locked: ReducedNetwork | None = None
        # (A universal loop joint's second axis turns with its successor, so its constrained rows
        # are not fixed in the loop frame: such models rank M_N itself.)
        if order == 6 and model.loops and not np.any(self.actuated >= self.n_tree) and \
                all(loop.kind != "universal" for loop in model.loops):
            local = []
            for loop in model.loops:
                scaled = np.array(loop.local_freedoms, dtype=float)
                scaled[3:] /= self.length
                scaled[:, np.linalg.norm(scaled[:3], axis=0) < TRANSLATION] *= self.length
                local.append(scaled)
            self.reduced = ReducedNetwork(self.graph, self.freedom_edge, self.couplings, local, self.n_tree)
            self.reduced_locked = ReducedNetwork(self.graph, self.freedom_edge, self.couplings, local, self.n_tree,
                                                 self.actuated) if self.actuated.size else self.reduced
        for reduced, full in ((self.reduced, self.decomposition), (self.reduced_locked, self.locked_decomposition)):
            if reduced is not None and [(b.loops, b.couplings) for b in reduced.decomposition.blocks] != [
                    (b.loops, b.couplings) for b in full.blocks]:
                raise AssertionError("reduced and full blocks of M_N differ")  # a bug, never bad input
        neighbours_ground = {e for e, (t, h) in enumerate(self.graph.edges) if ground_node() in (int(t), int(h))}
        weights = []
        for f, name in enumerate(self.names):
            w = 1.0
            if model.independent.get(name.split(":")[0], False) or model.independent.get(name, False):
                w = 1e3
            elif int(self.freedom_edge[f]) in neighbours_ground:
                w = 10.0
            weights.append(w)
        self.preference = readonly(np.array(weights))

    # -- idle search -----------------------------------------------------------------------
    @property
    def tol(self) -> Tolerances:
        """Former name of :attr:`thresholds` (deprecated)."""
        warnings.warn("Pipeline.tol is deprecated: use Pipeline.thresholds", DeprecationWarning, stacklevel=2)
        return self.thresholds

    @cached_property
    def idle(self) -> IdleSearch:
        """The idle search decided at generic configurations near the model's reference pose."""
        return self._idle_base.decided(self._generic_twists, self._reference)

    @cached_property
    def idle_locked(self) -> IdleSearch:
        """The same with the actuated freedoms held still (:attr:`idle` when none is)."""
        if self._idle_locked_base is None:
            return self.idle
        return self._idle_locked_base.decided(self._generic_twists, self._reference)

    def _generic_twists(self) -> np.ndarray:
        """(K, λ, F) scaled twists at the generic configurations near the reference pose."""
        return self.scaled(kinematics.screws(self.model, generic_configurations(self.model)))

    def idle_near(self, q: np.ndarray, nearby: np.ndarray) -> IdleSearch:
        """The idle search with rules (d) and (e) decided near the closed configuration ``q`` (nq,),
        at the closed configurations ``nearby`` (K, nq) around it (a pose on another assembly
        branch than the reference's has its own structure)."""
        return self._idle_base.decided(self.scaled(kinematics.screws(self.model, nearby)),
                                       self.scaled(kinematics.screws(self.model, q)))

    # -- twists ---------------------------------------------------------------------------
    def spatial(self, twists: np.ndarray) -> np.ndarray:
        """(N, 6, F) twists at the model's centroid, lengths divided by its size, translation columns
        unit: the ranked twists before any projection onto a plane."""
        out = np.array(twists, dtype=float)
        out[:, 3:] += cross(out[:, :3], self.centre[None, :, None], axis=1)
        out[:, 3:] /= self.length
        out *= self.column_scale[None, None, :]
        return out

    def scaled(self, js: kinematics.JointScrews) -> np.ndarray:
        """(N, λ, F) twists with lengths divided by the characteristic length (planar: projected).

        Raises:
            PlanarityError: A freedom leaves the plane of motion (λ = 3).
        """
        spatial = self.spatial(js.twists)
        if self.basis is None:
            return spatial
        normal = self.basis[0, :3]
        off = np.linalg.norm(spatial[:, :3] - normal[None, :, None] * np.einsum("i,nif->nf", normal,
                                                                                 spatial[:, :3])[:, None, :], axis=1)
        off += np.abs(np.einsum("i,nif->nf", normal, spatial[:, 3:]))
        bad = off > OUT_OF_PLANE * np.maximum(np.linalg.norm(spatial, axis=1), TINY)
        if np.any(bad):
            f = int(np.flatnonzero(bad.any(axis=0))[0])
            raise PlanarityError(
                self.model.source, self.names[f],
                f"moves out of the plane with normal ({normal[0]:.3g}, {normal[1]:.3g}, {normal[2]:.3g})",
            )
        return np.einsum("ij,njf->nif", self.basis, spatial)

    # -- stacks ---------------------------------------------------------------------------
    def _motion_ranks(self, js: kinematics.JointScrews, twists: np.ndarray, locked: bool,
                      thresholds: Tolerances | None = None) -> BatchedRanks:
        """Rank of ``M_N`` (actuated freedoms removed when ``locked``) at each configuration,
        with the rank of each block of the full ``M_N``."""
        return self._motion_spectra(js, twists, locked, thresholds or self.thresholds, False)[0]

    def _motion_spectra(self, js: kinematics.JointScrews, twists: np.ndarray, locked: bool, thresholds: Tolerances,
                        spectra: bool) -> tuple[BatchedRanks, tuple[Spectrum | None, ...]]:
        """:meth:`_motion_ranks`, with each block's SVD when ``spectra`` and ``M_N`` is ranked whole."""
        reduced = self.reduced_locked if locked else self.reduced
        if reduced is not None:
            ranks = reduced.ranks(twists, js.predecessor_frames, self.length, self.centre, thresholds)
            offsets = np.array([sum(reduced.loop_ranks[i] for i in block.loops)
                                for block in reduced.decomposition.blocks], dtype=int)
            return BatchedRanks(ranks.rank + reduced.loop_rank, ranks.smallest_kept, ranks.largest_dropped,
                                ranks.ambiguous, ranks.blocks + offsets[None, :]), ()
        columns = self.unlocked if locked else np.arange(self.n_free)
        m_n = motion_stack(self.graph, twists[:, :, columns], self.freedom_edge[columns],
                           self.couplings[:, columns])
        decomposition = self.locked_decomposition if locked else self.decomposition
        if spectra:
            return spectra_batched(m_n, decomposition, thresholds)
        return rank_blocks_batched(m_n, decomposition, thresholds), ()

    @renamed(tol="thresholds")
    def evaluate(self, qs: np.ndarray | kinematics.JointScrews, thresholds: Tolerances | None = None, *,
                 spectra: bool = False, idle_search: IdleSearch | None = None) -> StackResult:
        """Counts at each configuration of an (N, nq) stack (or of screws already taken).

        Args:
            qs: Configurations, or their screws.
            thresholds: Thresholds for this call (default: the pipeline's).
            spectra: Keep the SVD of each block of ``M_N`` (``StackResult.spectra``, for
                :func:`mechscrew.analysis.near.stack_distances`), where ``M_N`` is ranked whole.
            idle_search: The idle search to count with (default :attr:`idle`, decided near the model's
                reference pose; :meth:`idle_near` decides it near another).
        """
        stack = qs if isinstance(qs, kinematics.JointScrews) else np.atleast_2d(np.asarray(qs, dtype=float))
        n = len(stack)
        if n > EVALUATION_CHUNK and not spectra and all(
                reduced is None or reduced.stack_independent for reduced in (self.reduced, self.reduced_locked)):
            # Near-equal runs of at most EVALUATION_CHUNK poses, each pose's counts those of the whole stack.
            return joined([self.evaluate(stack.select(slice(a, b)) if isinstance(stack, kinematics.JointScrews)
                                         else stack[a:b], thresholds, idle_search=idle_search)
                           for a, b in runs(n, EVALUATION_CHUNK)])
        js = stack if isinstance(stack, kinematics.JointScrews) else kinematics.screws(self.model, stack)
        twists = self.scaled(js)
        return self._evaluate(js, twists, thresholds or self.thresholds, spectra, idle_search)

    def _evaluate(self, js: kinematics.JointScrews, twists: np.ndarray, thresholds: Tolerances | None = None,
                  spectra: bool = False, search: IdleSearch | None = None) -> StackResult:
        thresholds = thresholds or self.thresholds
        motion_ranks, kept = self._motion_spectra(js, twists, False, thresholds, spectra)
        net = self.n_free - motion_ranks.rank
        redundant = self.order * self.graph.n_loops + self.couplings.shape[0] - motion_ranks.rank
        idle = (search or self.idle).counts(twists, thresholds)
        if self.actuated.size:
            locked = self._motion_ranks(js, twists, True, thresholds)
            idle_locked = self.idle_locked.counts(twists, thresholds)
            remaining = self.unlocked.size - locked.rank - idle_locked
        else:
            locked, remaining = motion_ranks, net - idle
        residual = kinematics.loop_residual(self.model, js)
        return StackResult(
            motion=motion_ranks, net_freedom=net, redundant_constraints=redundant, idle=idle,
            locked_remaining=remaining, locked_rank=locked.rank, margin=motion_ranks.smallest_kept,
            locked_margin=locked.smallest_kept,
            residual=residual, ambiguous=motion_ranks.ambiguous | locked.ambiguous, spectra=kept,
        )

    def tree_velocity(self, rates: np.ndarray) -> np.ndarray:
        """Tree velocity (nv,) of freedom rates (F,): the loop joints' rates are dropped."""
        _, nv = kinematics.sizes(self.model)
        out = np.zeros(nv)
        out[self.tree_columns] = rates[: self.n_tree]
        return out

    # -- one pose -------------------------------------------------------------------------
    @renamed(tol="thresholds")
    def null_space(self, q: np.ndarray, locked: bool = False, thresholds: Tolerances | None = None) -> np.ndarray:
        """Orthonormal basis (F, d) of the null space of ``M_N`` at one configuration, in the
        joints' own rates [rad/s or m/s], its rank decided as :meth:`evaluate` decides it
        (actuated freedoms locked when ``locked``)."""
        js = kinematics.screws(self.model, q)
        rates = self._null_space(js, self.scaled(js), locked, thresholds or self.thresholds)
        rates = rates * self.column_scale[:, None]
        return np.linalg.qr(rates)[0] if rates.size else rates  # orthonormal, in the joints' own rates

    def _block_null_spaces(self, js: kinematics.JointScrews, twists: np.ndarray, locked: bool, thresholds: Tolerances,
                           ranks: BatchedRanks | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
        """The null space of ``M_N`` at one pose, block by block: (freedom indices, orthonormal
        basis) of each block, with each block's rank as :meth:`evaluate` decides it (``ranks``,
        when already decided)."""
        ranks = ranks if ranks is not None else self._motion_ranks(js, twists, locked, thresholds)
        columns = self.unlocked if locked else np.arange(self.n_free)
        decomposition = self.locked_decomposition if locked else self.decomposition
        t = twists[0][:, columns]
        edges, couplings = self.freedom_edge[columns], self.couplings[:, columns]
        out = []
        for b, block in enumerate(decomposition.blocks):
            sub = _block_rows(self.graph, t, edges, couplings, block, self.order)
            r = int(ranks.blocks[0, b])
            vt = np.linalg.svd(sub)[2] if sub.size else np.eye(block.freedoms.size)
            out.append((columns[block.freedoms], np.ascontiguousarray(vt[r:].T)))
        return out

    def _null_space(self, js: kinematics.JointScrews, twists: np.ndarray, locked: bool, thresholds: Tolerances
                    ) -> np.ndarray:
        blocks = self._block_null_spaces(js, twists, locked, thresholds)
        columns = self.unlocked if locked else np.arange(self.n_free)
        decomposition = self.locked_decomposition if locked else self.decomposition
        free = columns[decomposition.free]
        width = sum(basis.shape[1] for _, basis in blocks) + free.size
        out = np.zeros((self.n_free, width))
        c = 0
        for freedoms, basis in blocks:
            out[freedoms, c:c + basis.shape[1]] = basis
            c += basis.shape[1]
        out[free, np.arange(c, width)] = 1.0
        return out

    def pose(self, q: np.ndarray, idle_search: IdleSearch | None = None) -> PoseResult:
        """The analysis at one closed configuration, with every named result (``idle_search``: the
        idle search to use, as in :meth:`evaluate`).

        Raises:
            IdentityError: Motion and action sides disagree (a bug).
        """
        search = idle_search or self.idle
        js = kinematics.screws(self.model, q, centres=True)
        twists = self.scaled(js)
        stack = self._evaluate(js, twists, search=search)
        t = twists[0]
        graph, order = self.graph, self.order
        self._check_block_sizes()
        an = action(graph, t, self.freedom_edge, self.couplings,
                    [(b.edges, b.couplings) for b in self.decomposition.blocks])
        # Joints alone in their cutsets have orthonormal (independent) constraint columns.
        ranked = rank_matrices([b.matrix[None] for b in an.blocks], 1, self.thresholds, 1.0 if an.alone else 0.0)
        action_margin = ranked.at(0)
        a_rank = Rank(action_margin.rank + an.alone, action_margin.smallest_kept, action_margin.largest_dropped,
                      action_margin.ambiguous)
        m = int(stack.motion.rank[0])
        c_n = int(stack.redundant_constraints[0])
        c_n_action = an.n_columns - a_rank.rank
        margin: Rank = stack.motion.at(0)
        if c_n != c_n_action:
            # Two different matrices decide one rank: where a singular value sits within RANK_TIE of
            # the threshold on either side, they may fall on either side of it (a numerical tie,
            # reported as ambiguous with the motion side's counts); anywhere else it is a bug.
            smallest = min(margin.smallest_kept, action_margin.smallest_kept)
            largest = max(margin.largest_dropped, action_margin.largest_dropped)
            if smallest >= RANK_TIE * self.thresholds.rank and largest <= self.thresholds.rank / RANK_TIE:
                raise IdentityError(
                    f"{self.model.source}: C_N from the motion side ({c_n}) differs from the action side ({c_n_action})"
                )
            a_rank = Rank(an.n_columns - c_n, a_rank.smallest_kept, a_rank.largest_dropped, True)
            margin = Rank(margin.rank, margin.smallest_kept, margin.largest_dropped, True)
        null_blocks = self._block_null_spaces(js, twists, False, self.thresholds, stack.motion)
        idle_found = search.motions(t)
        idle_basis = search.basis(t, found=idle_found)
        idle_count = int(stack.idle[0])
        idle = []
        kept: list[np.ndarray] = []
        for group, basis, body in idle_found:
            for k in range(basis.shape[1]):
                u = basis[:, k]
                # Overlapping groups ({a}, {b}, {a, b} on coaxial joints) can repeat a motion:
                # name only those that add to the span, as many as the idle count.
                trial = np.column_stack([*kept, u])
                if np.linalg.matrix_rank(trial, tol=SPAN_RANK) < trial.shape[1]:
                    continue
                kept.append(u)
                spatial = self.basis.T @ body[:, k] if self.basis is not None else body[:, k]
                # One sign for the axis: the largest component of ω (of v for a translation) positive.
                part = spatial[:3] if np.linalg.norm(spatial[:3]) > UNIT_ZERO else spatial[3:]
                if part[int(np.argmax(np.abs(part)))] < 0:
                    spatial, u = -spatial, -u
                omega = spatial[:3]
                axis = screw_axis(omega, spatial[3:] * self.length - np.cross(omega, self.centre))
                on = np.flatnonzero(np.abs(u) > self.thresholds.support * np.abs(u).max())
                involved = tuple(self.names[f] for f in on)
                idle.append(IdleFreedom("+".join(graph.node_names[v] for v in search.links(group)), involved, axis))
        locked = tuple(self.names[int(f)] for freedoms, basis in null_blocks
                       for f, norm in zip(freedoms, np.linalg.norm(basis, axis=1), strict=True) if norm < UNIT_ZERO)
        inputs = independent_inputs(null_blocks, self.decomposition.free, idle_basis, np.asarray(self.preference),
                                    self.names)
        blocks_c_n = [order * len(b.loops) + len(b.couplings) - int(stack.motion.blocks[0, i])
                      for i, b in enumerate(self.decomposition.blocks)]
        redundancies = self_stresses(self.model, graph, an, self.decomposition, blocks_c_n, order, self.basis,
                                     self.length, js.centres[0], js.predecessor_frames[0], self.centre)
        n_edges = len(graph.edge_names)
        per_edge = np.bincount(self.freedom_edge, minlength=n_edges)
        n_c, n_links = self.couplings.shape[0], len(graph.nodes)
        counts = Counts(
            order=order, links=n_links, joints=n_edges, loops=graph.n_loops, gross_freedom=self.n_free,
            gross_constraint=int(np.sum(order - per_edge)) + n_c,
            gruebler_mobility=order * (n_links - n_edges - 1) + self.n_free - n_c,
            motion_rank=m, action_rank=a_rank.rank, net_freedom=int(stack.net_freedom[0]),
            redundant_constraints=c_n, idle=idle_count, mobility=int(stack.mobility[0]),
        )
        return PoseResult(counts, tuple(idle), locked, inputs, tuple(redundancies), margin, a_rank)

    def _check_block_sizes(self) -> None:
        """Refuse, before assembling it, a block of ``A_N`` larger than :data:`MAX_BLOCK_BYTES`.

        Raises:
            ModelSizeError: The largest block of loops sharing joints is too big.
        """
        per_edge = np.bincount(self.freedom_edge, minlength=len(self.graph.edge_names))
        for block in self.decomposition.blocks:
            rows = self.order * int(np.sum(block.edges < self.graph.n_tree))
            columns = int(np.sum(self.order - per_edge[block.edges])) + len(block.couplings)
            if 8 * rows * columns > MAX_BLOCK_BYTES:
                raise ModelSizeError(
                    self.model.source,
                    f"{len(block.loops)} loops share joints in one block of {block.edges.size} joints, whose action "
                    f"network is {rows} × {columns} ({8 * rows * columns / 2**30:.1f} GB); at most "
                    f"{MAX_BLOCK_BYTES / 2**30:.1f} GB is assembled",
                    "analyse a smaller model, or a part of it",
                )


def _block_rows(graph: CouplingGraph, twists: np.ndarray, freedom_edge: np.ndarray, couplings: np.ndarray,
                block: Block, order: int) -> np.ndarray:
    """One block of ``M_N`` (its loops' and couplings' rows, its freedoms' columns), assembled alone."""
    t = twists[:, block.freedoms]
    weights = graph.circuit[np.ix_(np.array(block.loops, dtype=int), freedom_edge[block.freedoms])]  # (l_b, f_b)
    rows = (weights[:, None, :] * t[None, :, :]).reshape(len(block.loops) * order, block.freedoms.size)
    if block.couplings:
        rows = np.vstack([rows, couplings[np.ix_(np.array(block.couplings, dtype=int), block.freedoms)]])
    return rows
