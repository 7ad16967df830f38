"""The Davies analysis at one configuration: ranks, idle and locked freedoms, self-stresses."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import qr

from urdf_ext import ClosedLoopModel
from urdf_ext._joint_types import orthonormal_pair

from . import kinematics
from .decompose import decompose, rank_blocks
from .exceptions import IdentityError, PlanarityError
from .graph import CouplingGraph, coupling_graph
from .network import action, motion
from .rank import DEFAULT_GAP_TOL, DEFAULT_RANK_TOL, Rank, null_space, rank
from .screws import ScrewAxis, screw_axis

__all__ = ["Counts", "IdleFreedom", "PoseResult", "Redundancy", "analyse_pose", "idle_motions", "scaled_twists"]


@dataclass(frozen=True)
class Counts:
    """The integers of a Davies analysis (names follow the report contract)."""

    order: int
    links: int
    joints: int
    loops: int
    gross_freedom: int
    gross_constraint: int
    gruebler_mobility: int
    motion_rank: int
    action_rank: int
    net_freedom: int
    redundant_constraints: int
    idle: int
    mobility: int


@dataclass(frozen=True)
class IdleFreedom:
    """A freedom that moves one body only (a rod spinning between two ball joints).

    The body must join at least two other bodies: a body that hangs from a single
    neighbour (a shaft in its bearings, an end effector) moving alone is an output.

    Attributes:
        link: The body that moves.
        freedoms: Freedoms taking part in the motion.
        axis: Screw axis of the body's motion (direction, point [m], pitch [m/rad]).
    """

    link: str
    freedoms: tuple[str, ...]
    axis: ScrewAxis


@dataclass(frozen=True)
class Redundancy:
    """One self-stress state: a redundant constraint.

    Attributes:
        joint: Joint whose constraint it relieves (where a freedom would remove it).
        joints: Joints that carry the self-stress.
        kind: ``force``, ``couple`` or ``wrench`` (force with a pitch).
        axis: Poinsot axis of the wrench carried at ``joint`` [m, m/rad].
        description: For self-stresses through ground contacts, the contact forces
            that the model cannot determine ("contact FL normal force ↔ contact HR
            normal force"); empty otherwise.
    """

    joint: str
    joints: tuple[str, ...]
    kind: str
    axis: ScrewAxis
    description: str = ""


@dataclass(frozen=True)
class PoseResult:
    """Result of the analysis at one configuration."""

    counts: Counts
    idle_freedoms: tuple[IdleFreedom, ...]
    locked_freedoms: tuple[str, ...]
    independent_freedoms: tuple[str, ...]
    redundancies: tuple[Redundancy, ...]
    motion_margin: Rank
    action_margin: Rank

    @property
    def ambiguous(self) -> bool:
        """Whether either rank decision has too small a margin to trust."""
        return self.motion_margin.ambiguous or self.action_margin.ambiguous


def _planar_basis(model: ClosedLoopModel, twists: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """(3, 6) projection of spatial twists onto the plane's motions; raises if not planar."""
    omegas = twists[:3]
    norms = np.linalg.norm(omegas, axis=0)
    normal: np.ndarray | None = None
    if np.any(norms > 1e-9):
        first = int(np.argmax(norms > 1e-9))
        normal = omegas[:, first] / norms[first]
    else:
        vs = twists[3:]
        for a in range(vs.shape[1]):
            for b in range(a + 1, vs.shape[1]):
                cross = np.cross(vs[:, a], vs[:, b])
                if np.linalg.norm(cross) > 1e-6:
                    normal = cross / np.linalg.norm(cross)
                    break
            if normal is not None:
                break
    if normal is None:
        raise PlanarityError(model.source, names[0] if names else "-", "does not define a plane of motion")
    u, w = orthonormal_pair(normal)
    for f in range(twists.shape[1]):
        t = twists[:, f]
        off_plane = np.linalg.norm(t[:3] - (t[:3] @ normal) * normal) + abs(t[3:] @ normal)
        if off_plane > 1e-7 * max(float(np.linalg.norm(t)), 1e-300):
            raise PlanarityError(
                model.source, names[f],
                f"moves out of the plane with normal ({normal[0]:.3g}, {normal[1]:.3g}, {normal[2]:.3g})",
            )
    basis = np.zeros((3, 6))
    basis[0, :3] = normal
    basis[1, 3:] = u
    basis[2, 3:] = w
    return basis


def scaled_twists(
    model: ClosedLoopModel, q: np.ndarray, order: int
) -> tuple[kinematics.JointScrews, np.ndarray, np.ndarray | None]:
    """Joint screws at ``q``, their (λ, F) twists with lengths divided by the model's
    characteristic length, and the planar projection (3, 6) when ``order == 3``.

    Raises:
        PlanarityError: ``order == 3`` for a mechanism that is not planar.
    """
    js = kinematics.screws(model, q)
    spatial = js.twists.copy()
    spatial[3:] /= js.length
    if order == 3:
        basis = _planar_basis(model, spatial, js.freedom_names)
        return js, basis @ spatial, basis
    return js, spatial, None


def _rref_basis(null: np.ndarray, order: np.ndarray, tol: float = 1e-9) -> tuple[np.ndarray, list[int]]:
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
        c = free[int(np.argmax(np.abs(values)))]
        k = len(pivots)
        basis[:, [k, c]] = basis[:, [c, k]]
        basis[:, k] /= basis[row, k]
        for other in range(basis.shape[1]):
            if other != k:
                basis[:, other] -= basis[row, other] * basis[:, k]
        pivots.append(row)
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


def _physical_wrench(w: np.ndarray, order: int, basis: np.ndarray | None, length: float) -> np.ndarray:
    """Scaled wrench (λ) to a physical spatial wrench [f; m] at the origin."""
    if order == 3:
        assert basis is not None
        normal, u, w_dir = basis[0, :3], basis[1, 3:], basis[2, 3:]
        force = w[0] * u + w[1] * w_dir
        moment = w[2] * normal * length
        return np.concatenate([force, moment])
    return np.concatenate([w[:3], w[3:] * length])


def analyse_pose(
    model: ClosedLoopModel,
    q: np.ndarray,
    order: int = 6,
    graph: CouplingGraph | None = None,
    rank_tol: float = DEFAULT_RANK_TOL,
    gap_tol: float = DEFAULT_GAP_TOL,
) -> PoseResult:
    """Davies analysis of a closed configuration.

    Args:
        model: The mechanism.
        q: A closed configuration.
        order: λ, 6 (spatial) or 3 (planar).
        graph: The coupling graph, when already built.
        rank_tol: Relative singular-value threshold.
        gap_tol: Largest dropped / smallest kept ratio beyond which a rank is ambiguous.

    Raises:
        PlanarityError: ``order == 3`` for a mechanism that is not planar.
        IdentityError: Motion and action sides disagree (a bug).
    """
    graph = graph or coupling_graph(model)
    js, twists, basis = scaled_twists(model, q, order)
    length = js.length
    couplings = kinematics.coupling_matrix(model)
    mn = motion(graph, twists, js.freedom_edge, couplings)
    an = action(graph, twists, js.freedom_edge, couplings)
    blocks = decompose(graph, js.freedom_edge, couplings, order)
    m_rank, motions, block_ranks = rank_blocks(mn.M_N, blocks, rank_tol, gap_tol)  # motions: null space of M_N
    a_rank = rank(an.A_N, rank_tol, gap_tol)
    n_free, n_edges = twists.shape[1], len(graph.edge_names)
    n_c, loops = couplings.shape[0], graph.n_loops
    c_n = order * loops + n_c - m_rank.rank
    c_n_action = an.A_N.shape[1] - a_rank.rank
    if c_n != c_n_action:
        raise IdentityError(
            f"{model.source}: C_N from the motion side ({c_n}) differs from the action side ({c_n_action})"
        )
    f_n = n_free - m_rank.rank
    per_edge = np.bincount(js.freedom_edge, minlength=n_edges)
    gross_c = int(np.sum(order - per_edge)) + n_c
    n_links = len(graph.nodes)

    idle, idle_count = idle_motions(graph, model, twists, js, motions, order, basis, length, rank_tol)
    row_norms = np.linalg.norm(motions, axis=1) if motions.size else np.zeros(n_free)
    locked = tuple(js.freedom_names[f] for f in range(n_free) if row_norms[f] < 1e-9)
    independent = _independent(model, js.freedom_names, motions)

    # Self-stress states from the null space of A_N, in reduced form. The rank above is
    # decided on orthonormal per-joint bases (better conditioned); the states are read on
    # axis-aligned ones, so the null space is taken again on that second matrix.
    wrenches = _canonical(an.A_D, an.constraint_edge[: an.A_D.shape[1]])
    weights = graph.cutset[:, an.constraint_edge[: an.A_D.shape[1]]]
    a_n = np.hstack([
        (weights[:, None, :] * wrenches[None, :, :]).reshape(weights.shape[0] * order, wrenches.shape[1]),
        an.A_N[:, wrenches.shape[1]:],
    ])
    owners = an.constraint_edge
    n_wrench = wrenches.shape[1]
    redundancies = []
    for block, block_rank in zip(blocks.blocks, block_ranks, strict=True):
        block_c_n = order * len(block.loops) + len(block.couplings) - block_rank
        if block_c_n == 0:
            continue
        # The block's self-stresses live on its own joints' constraints and couplings.
        cols = np.concatenate([np.flatnonzero(np.isin(owners[:n_wrench], block.edges)),
                               n_wrench + np.array(block.couplings, dtype=int)])
        stresses = np.zeros((a_n.shape[1], block_c_n))
        stresses[cols] = null_space(a_n[:, cols], cols.size - block_c_n)
        search = np.concatenate([
            cols[owners[cols] >= graph.n_tree], cols[(owners[cols] < graph.n_tree) & (owners[cols] >= 0)],
            cols[owners[cols] < 0],
        ])
        reduced, pivots = _rref_basis(stresses, search)
        for s, pivot in enumerate(pivots):
            state = reduced[:, s]
            carried = []
            for e in block.edges:
                e_cols = np.flatnonzero(owners == e)
                if e_cols.size and np.linalg.norm(state[e_cols]) > 1e-8:
                    carried.append(graph.edge_names[e])
            e_pivot = int(owners[pivot])
            p_cols = np.flatnonzero(owners == e_pivot) if e_pivot >= 0 else np.array([], dtype=int)
            w = wrenches[:, p_cols] @ state[p_cols] if p_cols.size else np.zeros(order)
            phys = _physical_wrench(w, order, basis, length)
            axis = screw_axis(phys[:3], phys[3:])
            kind = "couple" if axis.point is None else ("force" if abs(axis.pitch) < 1e-9 else "wrench")
            name = graph.edge_names[e_pivot] if e_pivot >= 0 else model.couplings[pivot - n_wrench].name
            text = _contact_text(model, graph, js, state, owners, wrenches, order, basis, length)
            redundancies.append(Redundancy(name, tuple(carried), kind, axis, text))

    counts = Counts(
        order=order, links=n_links, joints=n_edges, loops=loops, gross_freedom=n_free,
        gross_constraint=gross_c, gruebler_mobility=order * (n_links - n_edges - 1) + n_free - n_c,
        motion_rank=m_rank.rank, action_rank=a_rank.rank, net_freedom=f_n,
        redundant_constraints=c_n, idle=idle_count, mobility=f_n - idle_count,
    )
    return PoseResult(counts, idle, locked, independent, tuple(redundancies), m_rank, a_rank)


def _contact_text(
    model: ClosedLoopModel,
    graph: CouplingGraph,
    js: kinematics.JointScrews,
    state: np.ndarray,
    owners: np.ndarray,
    wrenches: np.ndarray,
    order: int,
    basis: np.ndarray | None,
    length: float,
) -> str:
    """The contact forces a self-stress state sets against each other, in words."""
    parts = []
    for k, loop in enumerate(model.loops):
        if loop.role != "contact":
            continue
        cols = np.flatnonzero(owners == graph.n_tree + k)
        if not cols.size or np.linalg.norm(state[cols]) < 1e-8:
            continue
        phys = _physical_wrench(wrenches[:, cols] @ state[cols], order, basis, length)
        force, moment = phys[:3], phys[3:]
        point = js.centres[graph.n_tree + k]
        normal = js.frames[k][:3, 2] if js.frames else np.array([0.0, 0.0, 1.0])
        moment_at = moment - np.cross(point, force)
        f_n = abs(float(force @ normal))
        f_t = float(np.linalg.norm(force - (force @ normal) * normal))
        m_c = float(np.linalg.norm(moment_at)) / length
        big = max(f_n, f_t, m_c)
        what = [label for label, value in (("normal force", f_n), ("tangential force", f_t), ("moment", m_c))
                if value > 1e-6 * big]
        parts.append(f"contact {loop.name} {' + '.join(what)}")
    return " ↔ ".join(parts)


def _node_velocity_maps(graph: CouplingGraph, twists: np.ndarray, freedom_edge: np.ndarray) -> np.ndarray:
    """(n, λ, F): absolute twist of each body as a function of the freedom rates."""
    n, order = len(graph.nodes), twists.shape[0]
    maps = np.zeros((n, order, twists.shape[1]))
    for node in range(1, n):
        for e in graph.tree_path(node):
            cols = freedom_edge == e
            maps[node][:, cols] += twists[:, cols]
    return maps


def idle_motions(
    graph: CouplingGraph,
    model: ClosedLoopModel,
    twists: np.ndarray,
    js: kinematics.JointScrews,
    motions: np.ndarray,
    order: int,
    basis: np.ndarray | None,
    length: float,
    tol: float,
) -> tuple[tuple[IdleFreedom, ...], int]:
    if motions.shape[1] == 0:
        return (), 0
    maps = _node_velocity_maps(graph, twists, js.freedom_edge)
    moving = np.einsum("nlf,fk->nlk", maps, motions)  # (n, λ, F_N)
    n = len(graph.nodes)
    everything = moving[1:].reshape(-1, motions.shape[1])
    internal = motions.shape[1] - rank(everything, tol).rank if everything.size else motions.shape[1]
    # Ranks below are decided against the size of the whole motion, not of the part that
    # is left: when only one body moves, the rest is numerical noise, not a motion.
    floor = tol * (float(np.linalg.norm(everything, 2)) if everything.size else 0.0)
    found: list[IdleFreedom] = []
    total = internal
    neighbours: dict[int, set[int]] = {}
    for tail, head in graph.edges:
        neighbours.setdefault(int(tail), set()).add(int(head))
        neighbours.setdefault(int(head), set()).add(int(tail))
    # With ground contacts or a floating base the ground is the world, not a link of the
    # mechanism: the robot moving rigidly over it is mobility, never an idle freedom.
    world = any(loop.role == "contact" for loop in model.loops) or any(
        tj.kind == "floating" and tj.parent == 0 for tj in model.tree_joints)
    for node in range(1 if world else 0, n):
        if len(neighbours.get(node, set()) - {node}) < 2:
            continue  # a body hanging from one neighbour moving alone is an output, not idle
        # Every other body (the ground included) stays still relative to the others.
        rest = [k for k in range(n) if k != node]
        relative = moving[rest] - moving[rest[0]][None]
        others = relative[1:].reshape(-1, motions.shape[1])
        r = int(np.sum(np.linalg.svd(others, compute_uv=False) > floor)) if others.size else 0
        alone = motions.shape[1] - r - internal
        if alone <= 0:
            continue
        total += alone
        sub = null_space(others, r) if others.size else np.eye(motions.shape[1])
        for k in range(sub.shape[1]):
            u = motions @ sub[:, k]
            body_twist = (moving[node] - moving[rest[0]]) @ sub[:, k]
            if np.linalg.norm(body_twist) < 1e-9:
                continue
            spatial = basis.T @ body_twist if order == 3 and basis is not None else body_twist
            axis = screw_axis(spatial[:3], spatial[3:] * length)
            involved = tuple(js.freedom_names[f] for f in np.flatnonzero(np.abs(u) > 1e-6 * np.abs(u).max()))
            found.append(IdleFreedom(graph.node_names[node], involved, axis))
    return tuple(found), total


def _independent(model: ClosedLoopModel, names: tuple[str, ...], motions: np.ndarray) -> tuple[str, ...]:
    """Freedoms whose rates determine every motion, declared independent joints first."""
    if motions.shape[1] == 0:
        return ()
    weights = np.array([1e3 if model.independent.get(n.split(":")[0], False) else 1.0 for n in names])
    _, _, perm = qr((motions * weights[:, None]).T, pivoting=True, mode="economic")
    chosen = sorted(perm[: motions.shape[1]])
    return tuple(names[f] for f in chosen)
