"""The reduced Davies network: ``M_N`` with each loop's rows projected off its own loop joint's freedoms.

Its rank is that of ``M_N`` less the loop joints' own freedoms: the loop-closure constraint
Jacobian, assembled block by block (loops that share no tree freedom apart) and ranked with
each loop's private columns eliminated first (:class:`ReducedNetwork`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechscrew.davies.decompose import Block, Decomposition, decompose
from mechscrew.davies.graph import CouplingGraph
from mechscrew.davies.rank import BatchedRanks, singular_values
from mechscrew.utils import Tolerances, cross

__all__ = ["BAND", "ReducedNetwork"]


#: A singular value within this factor of the rank threshold is decided by a plain SVD.
BAND = 1e4

#: A loop's own block certified of full row rank whose smallest singular value is at least this fraction
#: of its largest takes them from the eigenvalues of its Gram matrix: relative error about k·ε·(σ_max/σ)²
#: ≤ 100·k·ε (under 1e-13 for k ≤ 4 rows), within the last bits of the SVD's; any other, from the SVD.
GRAM_EXACT = 0.1


def _values(a: np.ndarray, gram: np.ndarray) -> np.ndarray:
    """(..., r) singular values of stacked (..., r, p) blocks of full row rank (r ≤ p), descending: from
    the eigenvalues of their Gram matrices ``gram`` (A Aᵀ, (..., r, r)) where :data:`GRAM_EXACT` allows
    (:func:`~mechscrew.davies.rank.singular_values` at that ratio)."""
    r, p = a.shape[-2:]
    return singular_values(a.reshape(-1, r, p), GRAM_EXACT, gram.reshape(-1, r, r)).reshape(*a.shape[:-2], r)


def _det(gram: np.ndarray) -> np.ndarray:
    """(...,) determinants of stacked symmetric (..., r, r) matrices: by cofactors for r ≤ 3 (a
    certificate's input, where LU's per-matrix calls cost more than the products), else by LU."""
    r = gram.shape[-1]
    if r == 1:
        return gram[..., 0, 0]
    if r == 2:
        return gram[..., 0, 0] * gram[..., 1, 1] - gram[..., 0, 1] * gram[..., 0, 1]
    if r == 3:
        g = [[gram[..., i, j] for j in range(3)] for i in range(3)]
        return (g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[1][2]) - g[0][1] * (g[0][1] * g[2][2] - g[1][2] * g[0][2])
                + g[0][2] * (g[0][1] * g[1][2] - g[1][1] * g[0][2]))
    return np.linalg.det(gram)


@dataclass(frozen=True, eq=False)
class _Run:
    """Consecutive loops of a class with as many constrained rows (k) and circuit columns (m).

    Attributes:
        start: First loop position.
        stop: Last loop position + 1.
        complements: (B, L', k, 6) each loop's constrained rows.
        columns: (L', m) each loop position's circuit columns in the block.
        rows: (L', k) each loop position's rows in the block.
        weights: (B, L', m) circuit weights on those columns.
        translations: (B, L', k, 3) the constrained rows' translation part, when they have no
            rotation part (spherical loops), else None.
    """

    start: int
    stop: int
    complements: np.ndarray
    columns: np.ndarray
    rows: np.ndarray
    weights: np.ndarray
    translations: np.ndarray | None


@dataclass(frozen=True, eq=False)
class _Class:
    """Blocks of the reduced network that are copies of one another, assembled and ranked together.

    Attributes:
        blocks: (B,) positions of the blocks in the decomposition.
        columns: (B, c) twist column of each block's freedoms.
        loops: (B, L) each block's loops that have constrained rows, in row order.
        runs: The loops, in runs assembled together.
        couplings: (B, r, c) each block's coupling rows.
        n_rows: Rows of each block.
        plan: The blocks' common plan (row ranges and private columns per loop, shared columns,
            coupling rows).
    """

    blocks: np.ndarray
    columns: np.ndarray
    loops: np.ndarray
    runs: tuple[_Run, ...]
    couplings: np.ndarray
    n_rows: int
    plan: tuple[list[tuple[slice, np.ndarray]], np.ndarray, slice]


class ReducedNetwork:
    """``M_N`` with each loop's rows projected off its own loop joint's freedoms.

    ``M_N`` = [tree columns | one diagonal block of loop-joint columns per loop], so its
    rank is Σ f_loop plus the rank of the tree columns expressed in each loop's frame and
    projected onto the complement of that loop joint's freedoms: the loop-closure
    constraint Jacobian, (Σ (λ − f_loop) + couplings) × F_tree, much smaller than ``M_N``
    and assembled block by block (never as a whole), so its cost is linear in the loops.

    Args:
        graph: Coupling graph.
        freedom_edge: (F,) edge of each freedom (tree freedoms first).
        couplings: (c, F) coupling equations (they touch tree freedoms only).
        loop_local: Each loop joint's local unit twists (6, f) in its own frame, lengths scaled.
        n_tree: Number of tree freedoms.
        removed: Tree freedoms taken out (locked), if any.
    """

    def __init__(self, graph: CouplingGraph, freedom_edge: np.ndarray, couplings: np.ndarray,
                 loop_local: list[np.ndarray], n_tree: int, removed: np.ndarray | None = None) -> None:
        complements, ranks = [], []
        peak = 0.0
        for local in loop_local:
            if local.shape[1]:
                u, sigma, _ = np.linalg.svd(local, full_matrices=True)
                r = int(np.sum(sigma > 1e-9 * sigma.max()))
                peak = max(peak, float(sigma.max()))
            else:
                u, r = np.eye(6), 0
            complements.append(np.ascontiguousarray(u[:, r:].T))
            ranks.append(r)
        self.complements = tuple(complements)
        #: Rank of each loop joint's own freedoms (their columns are independent of the rest), and their sum.
        self.loop_ranks = tuple(ranks)
        self.loop_rank = int(sum(ranks))
        #: Largest singular value of the eliminated loop-joint columns: ranks are decided against it too.
        self.scale = peak
        self.columns = np.setdiff1d(np.arange(n_tree), removed if removed is not None else [])
        self.weights = graph.circuit[:, freedom_edge[self.columns]]
        self.couplings = couplings[:, self.columns]
        #: Blocks of loops that share no tree freedom, by position in ``columns``.
        self.decomposition: Decomposition = decompose(
            graph, freedom_edge[self.columns], self.couplings, 6, [c.shape[0] for c in complements])
        self._plans = [self._plan(block) for block in self.decomposition.blocks]
        self._classes = self._classes_of()
        #: Whether each pose's ranks are the same whatever other poses share its stack. A block whose
        #: legs have at most as many rows as private columns carries their left null spaces on to the
        #: shared rest only in stacks where some leg loses a rank (:meth:`_eliminated`): zero rows for
        #: every other pose, which change nothing unless the rest has other rows (couplings, loops
        #: without private columns, taller legs) whose SVD they would join.
        self.stack_independent = all(self._alone(plan) for plan in self._plans)

    def _plan(self, block: Block) -> tuple[list[tuple[slice, np.ndarray]], np.ndarray, slice]:
        """Row range and private columns of each loop of a block, the shared columns, the coupling rows.

        A column is private to a loop when its joint is on that loop only and in no coupling.
        """
        f = block.freedoms
        loops = np.array(block.loops, dtype=int)
        on = np.abs(self.weights[np.ix_(loops, f)]) > 0 if loops.size else np.zeros((0, f.size), dtype=bool)
        coupled = np.any(np.abs(self.couplings[np.ix_(np.array(block.couplings, dtype=int), f)]) > 0, axis=0) \
            if block.couplings else np.zeros(f.size, dtype=bool)
        private = (on.sum(axis=0) == 1) & ~coupled
        owner = np.argmax(on, axis=0) if loops.size else np.zeros(f.size, dtype=int)
        groups, row = [], 0
        for k, i in enumerate(loops.tolist()):
            count = self.complements[i].shape[0]
            groups.append((slice(row, row + count), np.flatnonzero(private & (owner == k))))
            row += count
        return groups, np.flatnonzero(~private), slice(row, row + len(block.couplings))

    def _classes_of(self) -> list[_Class]:
        """Blocks that are copies of one another (a chain of independent four-bars: one per loop),
        gathered so that each class is assembled and ranked in one pass over all its blocks.

        Blocks are alike when their plans are equal (the same rows, private and shared columns
        and coupling rows) and so are their loops' constrained-row counts and their couplings.
        """
        members: dict[tuple[object, ...], list[int]] = {}
        for b, (block, plan) in enumerate(zip(self.decomposition.blocks, self._plans, strict=True)):
            ranked = [i for i in block.loops if self.complements[i].shape[0]]
            groups, shared, coupling_rows = plan
            key = (block.freedoms.size, tuple(self.complements[i].shape[0] for i in ranked),
                   tuple((g.start, g.stop, tuple(private.tolist())) for g, private in groups),
                   tuple(shared.tolist()), (coupling_rows.start, coupling_rows.stop), len(block.couplings),
                   (self.weights[np.ix_(np.array(ranked, dtype=int), block.freedoms)] != 0).tobytes())
            members.setdefault(key, []).append(b)
        classes = []
        for blocks in members.values():
            first = self.decomposition.blocks[blocks[0]]
            freedoms = np.array([self.decomposition.blocks[b].freedoms for b in blocks], dtype=int)  # (B, c)
            loops = np.array([[i for i in self.decomposition.blocks[b].loops if self.complements[i].shape[0]]
                              for b in blocks], dtype=int).reshape(len(blocks), -1)  # (B, L)
            weights = self.weights[loops[:, :, None], freedoms[:, None, :]]  # (B, L, c)
            counts = [self.complements[i].shape[0] for i in loops[0].tolist()]
            # A loop's rows vanish off its circuit: each loop position's nonzero columns (alike in
            # every block of the class), so that only those are computed.
            support = [np.flatnonzero(np.any(weights[:, k] != 0, axis=0)) for k in range(loops.shape[1])]
            offsets = np.concatenate([[0], np.cumsum(counts)]).astype(int)
            runs = []
            start = 0
            for k in range(1, len(counts) + 1):  # runs of loops with as many constrained rows and circuit columns
                if k == len(counts) or (counts[k], support[k].size) != (counts[start], support[start].size):
                    stacked = np.array([[self.complements[i] for i in row] for row in loops[:, start:k].tolist()])
                    columns = np.array(support[start:k], dtype=int).reshape(k - start, -1)  # (L', m)
                    rows = offsets[start:k, None] + np.arange(counts[start])[None, :]  # (L', k) rows in the block
                    stacked = stacked.reshape(len(blocks), k - start, counts[start], 6)
                    on = weights[:, np.arange(start, k)[:, None], columns]
                    translations = np.ascontiguousarray(stacked[..., 3:]) if np.all(stacked[..., :3] == 0.0) else None
                    runs.append(_Run(start, k, stacked, columns, rows, on, translations))
                    start = k
            coupling = np.array([self.couplings[list(self.decomposition.blocks[b].couplings)][
                :, self.decomposition.blocks[b].freedoms] for b in blocks]).reshape(
                len(blocks), len(first.couplings), freedoms.shape[1])
            classes.append(_Class(np.array(blocks, dtype=int), self.columns[freedoms], loops, tuple(runs), coupling,
                                  int(offsets[-1]) + len(first.couplings), self._plans[blocks[0]]))
        return classes

    def ranks(self, twists: np.ndarray, predecessor: np.ndarray, length: float, origin: np.ndarray | None,
              tol: Tolerances) -> BatchedRanks:
        """Rank of the reduced network at each pose, by block, each loop's private columns eliminated first.

        In a block, the rows of loop i are [A_i | B_i] with A_i on the freedoms of joints on
        that loop alone (a leg of a platform) and B_i on the shared ones. The rows of A_i's
        range are independent of every other row (their pivots are in A_i's own columns), so
        rank = Σ rank A_i + rank of the rest: each B_i read on A_i's left null space, stacked
        with the coupling rows. Small SVDs of the legs replace one SVD of the whole block.
        Where a singular value of either stage falls within a factor :data:`BAND` of the
        threshold, that pose's block is ranked by one SVD of the whole block instead, so
        near-singular decisions are those of the plain SVD.
        """
        n = twists.shape[0]
        n_blocks = len(self.decomposition.blocks)
        per_block = np.zeros((n, n_blocks), dtype=int)
        smallest = np.ones((n, n_blocks))
        largest = np.zeros((n, n_blocks))
        for group, stacked in zip(self._classes, self._assembled(twists, predecessor, length, origin), strict=True):
            if stacked.size == 0:
                continue
            count = group.blocks.size
            matrix = stacked.reshape(n * count, *stacked.shape[2:])  # every block of the class, pose-major
            peak = np.maximum(np.linalg.norm(matrix, axis=1).max(axis=1), self.scale)  # (N·B,)
            peak = np.where(peak > 0, peak, 1.0)
            sigmas = self._eliminated(matrix, group.plan, tol.rank * peak)
            relative = np.concatenate(sigmas, axis=1) / peak[:, None] if sigmas else np.zeros((n * count, 0))
            near = np.any((relative > tol.rank / BAND) & (relative < tol.rank * BAND), axis=1)
            if np.any(near):
                plain = np.linalg.svd(matrix[near], compute_uv=False)
                padded = np.zeros((n * count, max(relative.shape[1], plain.shape[1])))
                padded[:, :relative.shape[1]] = relative
                padded[near] = 0.0
                padded[near, :plain.shape[1]] = plain / np.maximum(plain[:, :1], peak[near, None])
                relative = padded
            kept = relative > tol.rank
            per_block[:, group.blocks] = kept.sum(axis=1).reshape(n, count)
            smallest[:, group.blocks] = np.where(kept, relative, np.inf).min(axis=1, initial=np.inf).reshape(n, count)
            largest[:, group.blocks] = np.where(kept, 0.0, relative).max(axis=1, initial=0.0).reshape(n, count)
        small = smallest.min(axis=1, initial=1.0)
        small = np.where(np.isfinite(small), small, 1.0)
        large = largest.max(axis=1, initial=0.0)
        return BatchedRanks(per_block.sum(axis=1), small, large, large > tol.gap * small, per_block)

    @staticmethod
    def _alone(plan: tuple[list[tuple[slice, np.ndarray]], np.ndarray, slice]) -> bool:
        """Whether a block's shared rest holds nothing but its legs' carried rows (see :attr:`stack_independent`)."""
        groups, shared, coupling_rows = plan
        if not shared.size:
            return True
        return coupling_rows.stop == coupling_rows.start and all(
            rows.stop - rows.start <= private.size for rows, private in groups if rows.stop > rows.start)

    def _eliminated(self, matrix: np.ndarray, plan: tuple[list[tuple[slice, np.ndarray]], np.ndarray, slice],
                    threshold: np.ndarray) -> list[np.ndarray]:
        """Singular values of a block, loops' private columns eliminated first: (N, k) arrays."""
        groups, shared, coupling_rows = plan
        n = matrix.shape[0]
        out = []
        residual = [matrix[:, coupling_rows][:, :, shared]]
        by_shape: dict[tuple[int, int], list[int]] = {}
        for g, (rows, private) in enumerate(groups):
            by_shape.setdefault((rows.stop - rows.start, private.size), []).append(g)
        for (r, p), members in by_shape.items():
            if r == 0:
                continue
            if p == 0:
                residual += [matrix[:, groups[g][0]][:, :, shared] for g in members]
                continue
            a = np.stack([matrix[:, groups[g][0]][:, :, groups[g][1]] for g in members], axis=1)  # (N, m, r, p)
            # Where A_i has full row rank its rows pivot on its own columns and leave nothing
            # behind (a platform's legs at a generic pose); otherwise the rows of its left
            # null space carry B_i on to the shared rest. More rows than columns: always.
            u = None
            if shared.size and r > p:
                u, sigma, _ = np.linalg.svd(a, full_matrices=True)
            elif shared.size:
                # Full row rank is certified where σ_min² ≥ det(A Aᵀ) / tr(A Aᵀ)^(r − 1) clears the
                # threshold by the factor BAND; the others (a rod's spin makes a Delta's A_i lose a
                # rank at every pose) need their left singular vectors, taken from one SVD.
                gram = a @ np.swapaxes(a, -1, -2)
                bound = _det(gram) / np.maximum(np.trace(gram, axis1=-2, axis2=-1), 1e-300) ** (r - 1)
                doubtful = ~(bound > (BAND * threshold[:, None]) ** 2)  # (N, m)
                if not doubtful.any():
                    sigma = _values(a, gram)
                elif doubtful.all():  # (a Delta's legs at every pose) the same SVDs, without masked copies
                    u, sigma, _ = np.linalg.svd(a, full_matrices=True)
                else:
                    sigma, u = np.empty((n, len(members), r)), np.zeros((n, len(members), r, r))
                    sigma[~doubtful] = _values(a[~doubtful], gram[~doubtful])
                    u[doubtful], sigma[doubtful], _ = np.linalg.svd(a[doubtful], full_matrices=True)
            else:
                sigma = np.linalg.svd(a, compute_uv=False)
            kept = sigma > threshold[:, None, None]
            if shared.size and not (r <= p and kept.all()):
                assert u is not None  # every matrix not of full row rank is doubtful
                mask = np.ones((n, len(members), r))
                mask[:, :, : kept.shape[2]] = ~kept
                b_rows = np.stack([matrix[:, groups[g][0]][:, :, shared] for g in members], axis=1)
                projected = mask[..., None] * (np.swapaxes(u, -1, -2) @ b_rows)  # (N, m, r, s)
                residual.append(projected.reshape(n, len(members) * r, shared.size))
            out.append(sigma.reshape(n, -1))
        rest = np.concatenate(residual, axis=1) if shared.size else np.zeros((n, 0, 0))
        if rest.size and rest.shape[1]:
            out.append(np.linalg.svd(rest, compute_uv=False))
        return out

    def blocks(self, twists: np.ndarray, predecessor: np.ndarray, length: float,
               origin: np.ndarray | None = None) -> list[np.ndarray]:
        """The reduced network block by block, (N, rows, freedoms) each, one per block of
        :attr:`decomposition` (empty where a block has no rows or no freedoms).

        Args:
            twists: (N, 6, F) scaled twists (tree freedoms first), linear parts at ``origin``.
            predecessor: (N, L, 4, 4) world placement of each loop frame [m].
            length: Characteristic length the twists are scaled by [m].
            origin: Point the twists' linear parts refer to [m] (default the world origin).
        """
        out: list[np.ndarray] = [np.zeros((twists.shape[0], 0, 0))] * len(self.decomposition.blocks)
        for group, stacked in zip(self._classes, self._assembled(twists, predecessor, length, origin), strict=True):
            for k, b in enumerate(group.blocks.tolist()):
                out[b] = stacked[:, k]
        return out

    def _assembled(self, twists: np.ndarray, predecessor: np.ndarray, length: float,
                   origin: np.ndarray | None) -> list[np.ndarray]:
        """Each class's blocks, (N, B, rows, freedoms) (empty where they have no rows or no freedoms)."""
        n = twists.shape[0]
        out = []
        for group in self._classes:
            count, width = group.columns.shape
            if width == 0:
                out.append(np.zeros((n, count, 0, 0)))
                continue
            matrix = np.zeros((n, count, group.n_rows, width))
            # Each loop's rows: its circuit's tree twists in its frame, on its constrained directions,
            # for every run of loops with as many constrained rows and circuit columns at once.
            for run in group.runs:
                loops = group.loops[:, run.start:run.stop]
                rows = np.moveaxis(twists[:, :, group.columns[:, run.columns]], 1, 3) * \
                    run.weights[None, :, :, None, :]  # (N, B, L', 6, m)
                frames = predecessor[:, loops]  # (N, B, L', 4, 4)
                position = (frames[..., :3, 3] - (0.0 if origin is None else origin)) / length
                rt = np.swapaxes(frames[..., :3, :3], -1, -2)
                v = rt @ (rows[..., 3:, :] - cross(position[..., None], rows[..., :3, :], axis=-2))
                if run.translations is not None:  # constrained rows on translations only (spherical loops)
                    ranked = run.translations @ v
                else:
                    ranked = run.complements @ np.concatenate([rt @ rows[..., :3, :], v], axis=-2)
                matrix[:, :, run.rows[:, :, None], run.columns[:, None, :]] = ranked  # (N, B, L', k, m)
            if group.couplings.shape[1]:
                matrix[:, :, group.n_rows - group.couplings.shape[1]:] = group.couplings
            out.append(matrix)
        return out
