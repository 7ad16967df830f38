"""Self-stress states: the redundant constraints, where they act and which joints carry them.

Each state is a vector of the left null space of ``M_N``, read on the action side: a
null vector of ``A_N`` (the joints' constraint wrenches placed by the cutset matrix),
brought to reduced form so that each state is relieved at one joint (its pivot) and
named by the Poinsot axis of the wrench it carries there.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mechscrew.davies.decompose import Block, Decomposition
from mechscrew.davies.graph import CouplingGraph
from mechscrew.davies.network import ActionNetwork
from mechscrew.davies.rank import null_space
from mechscrew.davies.result import Redundancy
from mechscrew.davies.screws import ScrewAxis, screw_axis
from mechscrew.utils import PART, ROUNDING, TINY, UNIT_RANK, UNIT_ZERO
from urdf_ext import ClosedLoopModel

__all__ = ["FAR", "physical_wrench", "pivoted_basis", "readable_axis", "self_stresses"]

#: A basis column whose entries on the ordered rows are all below this is used up [-].
_EXHAUSTED = 1e-12
#: A self-stress adds to those chosen when the rank with it rises at this fraction of the largest entry [-].
_INDEPENDENT = 1e-7
#: A self-stress carries an edge's load when its norm on the edge's constraints exceeds this [-].
_CARRIES = 1e-8

#: A wrench whose moment about the mechanism's centre exceeds FAR × L × its force is shown as the
#: couple it nearly is (a huge pitch, or a force far away) [-].
FAR = 100.0
#: Relative rank threshold of the null spaces of one loop's columns.
_LOCAL_RANK = 1e-8


def _rref_basis(null: np.ndarray, order: np.ndarray, tol: float = UNIT_RANK) -> tuple[np.ndarray, list[int]]:
    """Reduced basis of a null space: each column has 1 at its own pivot row, 0 at the others.

    Rows are searched for pivots in the sequence ``order``.
    """
    basis = null.copy()
    pivots: list[int] = []
    for row in order:
        if len(pivots) == basis.shape[1]:
            break
        free = [c for c in range(basis.shape[1]) if c >= len(pivots)]
        values = basis[row, free]
        if values.size == 0 or np.max(np.abs(values)) <= tol:
            continue
        _pivot(basis, len(pivots), int(row), free[int(np.argmax(np.abs(values)))])
        pivots.append(row)
    return basis, pivots


def _pivot(basis: np.ndarray, k: int, row: int, c: int) -> None:
    """One step of the reduced form, in place: column ``c`` moved to ``k``, scaled to 1 at ``row``,
    and cleared from every other column at ``row``."""
    basis[:, [k, c]] = basis[:, [c, k]]
    basis[:, k] /= basis[row, k]
    for other in range(basis.shape[1]):
        if other != k:
            basis[:, other] -= basis[row, other] * basis[:, k]


def pivoted_basis(null: np.ndarray, order: Sequence[int] | np.ndarray, share: float = 0.1
                  ) -> tuple[np.ndarray, list[int]]:
    """Reduced basis of a null space with well-conditioned pivots, and the pivot rows.

    As :func:`_rref_basis`, each column gets 1 at its own pivot row and 0 at the others'.
    The pivot is the first row of ``order`` whose entry is at least ``share`` of the
    largest entry left (so that no state is scaled up by a tiny pivot: near-degenerate
    geometry would turn it into a huge, unreadable wrench).
    """
    basis = null.copy()
    pivots: list[int] = []
    k = 0
    while k < basis.shape[1]:
        free = basis[:, k:]
        overall = float(np.abs(free[order]).max(initial=0.0))
        if overall <= _EXHAUSTED:
            break
        chosen = None
        for row in order:
            values = np.abs(free[row])
            if float(values.max()) >= share * overall:
                chosen = (int(row), k + int(np.argmax(values)))
                break
        assert chosen is not None
        row, c = chosen
        _pivot(basis, k, row, c)
        pivots.append(row)
        k += 1
    return basis, pivots


def _canonical(wrenches: np.ndarray, owners: np.ndarray) -> np.ndarray:
    """Per joint, rotate the constraint basis to reduced row form (axis-aligned where possible)."""
    out = wrenches.copy()
    for e in np.unique(owners):
        cols = np.flatnonzero(owners == e)
        block, _ = _rref_basis(wrenches[:, cols].copy(), np.arange(wrenches.shape[0]))
        if block.shape[1] == len(cols):
            out[:, cols] = block / np.linalg.norm(block, axis=0)
    return out


def physical_wrench(w: np.ndarray, order: int, basis: np.ndarray | None, length: float,
                    origin: np.ndarray | None = None) -> np.ndarray:
    """Scaled wrench (λ; moment about ``origin``, divided by ``length``) to a physical spatial
    wrench [f; m] with the moment about the world origin [N, N·m]."""
    if order == 3:
        assert basis is not None
        normal, u, w_dir = basis[0, :3], basis[1, 3:], basis[2, 3:]
        force = w[0] * u + w[1] * w_dir
        moment = w[2] * normal * length
    else:
        force, moment = w[:3], w[3:] * length
    if origin is not None:
        moment = moment + np.cross(origin, force)
    return np.concatenate([force, moment])


def readable_axis(phys: np.ndarray, length: float, centre: np.ndarray | None) -> tuple[str, ScrewAxis]:
    """Kind and axis of a physical wrench [f; m at the world origin], as a designer reads it.

    The axis point is the point of the axis nearest the mechanism's ``centre``; a wrench
    whose moment about the centre is more than :data:`FAR` × L × its force (a huge
    pitch, or a force far away) is the couple it nearly is; a pitch below 1e-9 L is a force.
    """
    force, moment = phys[:3], phys[3:]
    c = np.zeros(3) if centre is None else np.asarray(centre, dtype=float)
    about = moment - np.cross(c, force)  # moment about the centre
    f = float(np.linalg.norm(force))
    if f <= 0.0 or float(np.linalg.norm(about)) > FAR * length * f:
        axis = screw_axis(np.zeros(3), about)
        return "couple", axis
    pitch = float(force @ about) / f ** 2
    point = c + np.cross(force, about) / f ** 2
    if abs(pitch) < UNIT_ZERO * length:
        pitch = 0.0
    axis = screw_axis(force, np.cross(point, force) + pitch * force)
    return ("force" if pitch == 0.0 else "wrench"), ScrewAxis(axis.direction, _point(point), axis.pitch)


def _point(p: np.ndarray) -> tuple[float, float, float]:
    return tuple(0.0 if abs(float(x)) < ROUNDING else round(float(x), 12) for x in p)  # type: ignore[return-value]


def _localised(graph: CouplingGraph, block: Block, matrix: np.ndarray, cols: np.ndarray, owners: np.ndarray,
               stresses: np.ndarray, search: np.ndarray) -> list[np.ndarray]:
    """A basis of a block's self-stresses, localised: states carried by the joints of one loop
    first (fewest joints first), each group in reduced form (one state per joint constraint
    direction, relieved at its own pivot), then the rest of the space, reduced in turn."""
    c_n = stresses.shape[1]
    candidates: list[tuple[int, np.ndarray]] = []
    for loop in block.loops:
        edges = np.flatnonzero(graph.circuit[loop] != 0)
        local = np.flatnonzero(np.isin(owners[cols], edges))
        if local.size == 0 or local.size == cols.size:
            continue
        sub = matrix[:, local]
        _, sigma, vt = np.linalg.svd(sub)
        rank = int(np.sum(sigma > _LOCAL_RANK * max(float(sigma.max(initial=0.0)), TINY)))
        null = vt[rank:].T
        if null.shape[1] == 0:
            continue
        full = np.zeros((owners.size, null.shape[1]))
        full[cols[local]] = null
        reduced, _ = pivoted_basis(full, search[np.isin(owners[search], edges)])
        candidates.append((int(edges.size), reduced))
    chosen: list[np.ndarray] = []
    for _, group in sorted(candidates, key=lambda item: item[0]):
        for k in range(group.shape[1]):
            trial = np.column_stack([*chosen, group[:, k]])
            rank = np.linalg.matrix_rank(trial, tol=_INDEPENDENT * np.abs(trial).max())
            if len(chosen) < c_n and rank == trial.shape[1]:
                chosen.append(group[:, k] / np.abs(group[:, k]).max())
    if len(chosen) < c_n:
        rest = stresses.copy()
        if chosen:
            q, _ = np.linalg.qr(np.column_stack(chosen))
            rest -= q @ (q.T @ rest)
        u, sigma, _ = np.linalg.svd(rest, full_matrices=False)
        rest = u[:, : c_n - len(chosen)]
        reduced, _ = pivoted_basis(rest, search)
        chosen += [reduced[:, k] for k in range(reduced.shape[1])]
    return chosen


def self_stresses(
    model: ClosedLoopModel,
    graph: CouplingGraph,
    an: ActionNetwork,
    blocks: Decomposition,
    redundant: list[int],
    order: int,
    basis: np.ndarray | None,
    length: float,
    centres: np.ndarray,
    frames: np.ndarray,
    origin: np.ndarray | None = None,
) -> tuple[Redundancy, ...]:
    """One :class:`Redundancy` per redundant constraint, block by block of ``M_N``.

    Args:
        model: The mechanism.
        graph: Its coupling graph.
        an: The action network at the pose.
        blocks: Blocks of ``M_N`` (loops sharing freedoms), ``redundant`` the C_N of each;
            ``an`` holds the matching blocks of ``A_N``, in the same order.
        order: λ.
        basis: Planar projection (3, 6) when ``order == 3``.
        length: Characteristic length the wrenches are scaled by [m].
        centres: (E, 3) a point of each joint [m].
        frames: (L, 4, 4) each loop's predecessor frame [m].
        origin: Point the scaled wrenches' moments refer to [m] (default the world origin).
    """
    # Self-stress states from the null space of A_N, in reduced form. The rank above is
    # decided on orthonormal per-joint bases (better conditioned); the states are read on
    # axis-aligned ones, so the null space is taken again on that second matrix.
    owners = an.constraint_edge
    if all(c_n <= 0 for c_n in redundant):
        return ()
    # Axis-aligned wrenches only where a block carries a self-stress.
    needed = np.zeros(an.A_D.shape[1], dtype=bool)
    for action_block, block_c_n in zip(an.blocks, redundant, strict=True):
        if block_c_n > 0:
            cols = np.asarray(action_block.columns)
            needed[cols[cols < an.A_D.shape[1]]] = True
    wrenches = np.array(an.A_D)
    wrenches[:, needed] = _canonical(an.A_D[:, needed], owners[: an.A_D.shape[1]][needed])
    n_wrench = wrenches.shape[1]
    redundancies: list[Redundancy] = []
    for b, (block, action_block, block_c_n) in enumerate(zip(blocks.blocks, an.blocks, redundant, strict=True)):
        if block_c_n <= 0:
            continue
        # The block's self-stresses live on its own joints' constraints and couplings: the
        # block of A_N, with the joints' wrenches in their axis-aligned form.
        cols = np.asarray(action_block.columns)
        constraint = cols[cols < n_wrench]
        weights = graph.cut_weights(action_block.tree_edges, owners[constraint])
        matrix = np.hstack([
            (weights[:, None, :] * wrenches[:, constraint][None, :, :]).reshape(-1, constraint.size),
            action_block.matrix[:, constraint.size:],
        ])
        stresses = np.zeros((owners.size, block_c_n))
        stresses[cols] = null_space(matrix, cols.size - block_c_n)
        search = np.concatenate([
            cols[owners[cols] >= graph.n_tree], cols[(owners[cols] < graph.n_tree) & (owners[cols] >= 0)],
            cols[owners[cols] < 0],
        ])
        for state in _localised(graph, block, matrix, cols, owners, stresses, search):
            # Its pivot: the joint, first in the search order, that it loads most (reduced form).
            loads = np.abs(state[search])
            pivot = int(search[int(np.argmax(loads >= 0.1 * loads.max()))])
            carried = []
            for e in block.edges:
                e_cols = np.flatnonzero(owners == e)
                if e_cols.size and np.linalg.norm(state[e_cols]) > _CARRIES:
                    carried.append(graph.edge_names[e])
            e_pivot = int(owners[pivot])
            p_cols = np.flatnonzero(owners == e_pivot) if e_pivot >= 0 else np.array([], dtype=int)
            w = wrenches[:, p_cols] @ state[p_cols] if p_cols.size else np.zeros(order)
            phys = physical_wrench(w, order, basis, length, origin)
            kind, axis = readable_axis(phys, length, origin)
            name = graph.edge_names[e_pivot] if e_pivot >= 0 else model.couplings[pivot - n_wrench].name
            text = _contact_text(model, graph, centres, frames, state, owners, wrenches, order, basis, length, origin)
            redundancies.append(Redundancy(name, tuple(carried), kind, axis, text, b))

    return tuple(redundancies)


def _contact_text(
    model: ClosedLoopModel,
    graph: CouplingGraph,
    centres: np.ndarray,
    frames: np.ndarray,
    state: np.ndarray,
    owners: np.ndarray,
    wrenches: np.ndarray,
    order: int,
    basis: np.ndarray | None,
    length: float,
    origin: np.ndarray | None,
) -> str:
    """The contact forces a self-stress state sets against each other, in words."""
    parts = []
    for k, loop in enumerate(model.loops):
        if loop.role != "contact":
            continue
        cols = np.flatnonzero(owners == graph.n_tree + k)
        if not cols.size or np.linalg.norm(state[cols]) < _CARRIES:
            continue
        phys = physical_wrench(wrenches[:, cols] @ state[cols], order, basis, length, origin)
        force, moment = phys[:3], phys[3:]
        point = centres[graph.n_tree + k]
        normal = frames[k][:3, 2]
        moment_at = moment - np.cross(point, force)
        f_n = abs(float(force @ normal))
        f_t = float(np.linalg.norm(force - (force @ normal) * normal))
        m_c = float(np.linalg.norm(moment_at)) / length
        big = max(f_n, f_t, m_c)
        what = [label for label, value in (("normal force", f_n), ("tangential force", f_t), ("moment", m_c))
                if value > PART * big]
        parts.append(f"contact {loop.name} {' + '.join(what)}")
    return " ↔ ".join(parts)
