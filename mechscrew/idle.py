"""Idle freedoms: a group of links turning on its own while everything else stands still.

**Definition.** An *idle freedom* is a motion in the null space of ``M_N`` in which one
connected group G of links moves as a single rigid body (every joint inside G is still),
every link outside G is still, the ground (Pinocchio's universe: the root link, or the
world when the base floats or stands on contacts) is never in G, and G is jointed to at
least two distinct links outside G. A group jointed to one link only (a shaft in its
bearings, a stool on the floor, an end effector) moves as an *output*: its motion is
mobility. The idle count is the dimension of the span of all such motions, and
mobility = F_N − idle.

**Computation.** With everything outside G still, G's twist t must be one that each
joint on G's boundary produces on its own, so the idle motions of G are the solutions of
``s_1 T_1 x_1 = s_2 T_2 x_2 = … = s_k T_k x_k`` (``T_i`` the boundary joints' unit
twists, ``s_i = ±1`` their orientation, couplings on those freedoms holding): the
intersection of the boundary joints' twist spaces. Any such motion closes every loop,
so it lies in the null space of ``M_N``; no null space is needed to count it. Ball-jointed
groups (rods, legs between two spherical joints) have a closed form: every rotation if
the centres coincide, those about their line if they are collinear, none otherwise.

Candidate groups are every link but the ground on its own (a platform on several legs),
and every group that two joints cut off from the ground: the cylinder and piston of an
S–P–S leg, a rod between two ball joints, a humanoid's pelvis between its coaxial hip
pitches, a robot's upper body between two ball joints of its spine. Two joints do that
when they lie on exactly the same loops; joints on no loop (a tree's) do when one is
below the other, taken up to :data:`REACH` joints apart. Their number is linear in the
links for a bounded reach and loop size.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .graph import CouplingGraph
from .utils import DEFAULT, Tolerances, cross, ground_node

__all__ = ["REACH", "IdleGroup", "IdleSearch", "intersection_matrix"]

#: Joints whose every motion is a translation, and joints whose every motion is a rotation
#: about an axis through a fixed point (zero pitch): a group bounded by one of each never moves.
_TRANSLATING = frozenset({"prismatic"})
_TURNING = frozenset({"revolute", "continuous", "spherical", "universal"})

#: Bridge pairs (joints on no loop) are tried up to this many tree joints apart.
REACH = 8


@dataclass(frozen=True)
class IdleGroup:
    """A candidate group of links and the joints on its boundary.

    Attributes:
        nodes: Node positions of the links in the group (empty for a group between two tree
            joints, read with :meth:`IdleSearch.links` when it is reported).
        edges: Edge positions of the boundary joints.
        signs: +1 where the group is the joint's successor (head), −1 where it is the predecessor.
        spans: Freedom indices of each boundary joint (taking part in the search).
        balls: Every boundary joint is a whole ball joint (closed form applies).
        between: (top, below) for a group between two tree joints: the links below ``top``
            and not below ``below``.
    """

    nodes: tuple[int, ...]
    edges: tuple[int, ...]
    signs: tuple[float, ...]
    spans: tuple[np.ndarray, ...]
    balls: bool
    between: tuple[int, int] | None = None

    @property
    def freedoms(self) -> np.ndarray:
        """All freedom indices of the boundary joints."""
        return np.concatenate(self.spans)


def intersection_matrix(spans: Sequence[np.ndarray]) -> np.ndarray:
    """(N, λ(k − 1), Σ f_i) matrix of ``T_1 x_1 = T_2 x_2 = … = T_k x_k`` for stacked joint spaces.

    Its nullity is the dimension of the intersection of the k joints' twist spaces (plus
    the joints' own dependent freedoms, when a joint is at a singular pose).
    """
    n, order = spans[0].shape[0], spans[0].shape[1]
    widths = [s.shape[2] for s in spans]
    matrix = np.zeros((n, order * (len(spans) - 1), sum(widths)))
    offset = widths[0]
    for r, other in enumerate(spans[1:]):
        rows = slice(r * order, (r + 1) * order)
        matrix[:, rows, :widths[0]] = spans[0]
        matrix[:, rows, offset:offset + other.shape[2]] = -other
        offset += other.shape[2]
    return matrix


@dataclass(frozen=True)
class _Cut:
    """A group cut off from the ground by exactly two joints."""

    edges: tuple[int, int]
    signs: tuple[float, float]
    outside: tuple[int, int]
    nodes: tuple[int, ...] = ()
    between: tuple[int, int] | None = None


class _Tree:
    """The spanning tree in pre-order: the links below any link are one run of :attr:`order`."""

    def __init__(self, graph: CouplingGraph, ground: int) -> None:
        n_nodes = len(graph.nodes)
        children: list[list[int]] = [[] for _ in range(n_nodes)]
        for e in range(graph.n_tree):
            children[int(graph.edges[e, 0])].append(int(graph.edges[e, 1]))
        self.order: list[int] = []
        self.first = np.zeros(n_nodes, dtype=int)
        self.last = np.zeros(n_nodes, dtype=int)
        self.depth = np.zeros(n_nodes, dtype=int)
        self.parent = np.full(n_nodes, -1, dtype=int)
        for e in range(graph.n_tree):
            self.parent[int(graph.edges[e, 1])] = int(graph.edges[e, 0])
        stack: list[tuple[int, bool]] = [(ground, False)]
        while stack:
            node, done = stack.pop()
            if done:
                self.last[node] = len(self.order)
                continue
            self.first[node] = len(self.order)
            self.order.append(node)
            stack.append((node, True))
            for child in reversed(children[node]):
                self.depth[child] = self.depth[node] + 1
                stack.append((child, False))

    def below(self, top: int, node: int) -> bool:
        """Whether ``node`` is ``top`` or a link below it."""
        return bool(self.first[top] <= self.first[node] < self.last[top])

    def distance(self, x: int, y: int, reach: int) -> int | None:
        """Tree joints between links ``x`` and ``y``, or None when more than ``reach``."""
        if abs(int(self.depth[x]) - int(self.depth[y])) > reach:
            return None
        steps = 0
        while x != y:
            if self.depth[x] >= self.depth[y]:
                x = int(self.parent[x])
            else:
                y = int(self.parent[y])
            steps += 1
            if steps > reach:
                return None
        return steps

    def union(self, x: int, y: int) -> tuple[int, ...]:
        """Links below ``x`` or below ``y`` (neither below the other)."""
        f, last = self.first, self.last
        return tuple(sorted(self.order[f[x]:last[x]] + self.order[f[y]:last[y]]))

    def between(self, top: int, below: int) -> tuple[int, ...]:
        """Links below ``top`` (itself included) and not below ``below``."""
        f, last = self.first, self.last
        return tuple(sorted(self.order[f[top]:f[below]] + self.order[last[below]:last[top]]))


def _cut_groups(graph: CouplingGraph, ground: int, reach: int, tree: _Tree) -> list[_Cut]:
    """Groups of links cut off from the ground by exactly two joints.

    Two joints that lie on exactly the same loops (equal columns of the circuit matrix,
    up to sign) cut the graph in two; the side without the ground is a group. Two joints
    on no loop (bridges), one below the other in the tree, cut off the links between them.
    Each side is read from the tree's pre-order runs, never searched. Pairs are taken up to
    ``reach`` tree joints apart, so their number is linear in the joints.
    """
    n_tree = graph.n_tree
    support = np.abs(graph.circuit) > 0
    classes: dict[tuple[int, ...], list[int]] = {}
    bridges = []
    for e in range(len(graph.edge_names)):
        tail, head = int(graph.edges[e, 0]), int(graph.edges[e, 1])
        if tail == head:
            continue
        key = tuple(np.flatnonzero(support[:, e]).tolist())
        if key:
            classes.setdefault(key, []).append(e)
        else:
            bridges.append(e)
    out: list[_Cut] = []

    def cut(e1: int, e2: int, members: set[int], nodes: tuple[int, ...] = (),
            between: tuple[int, int] | None = None) -> _Cut:
        signs, outside = [], []
        for e in (e1, e2):
            tail, head = int(graph.edges[e, 0]), int(graph.edges[e, 1])
            inside_head = head in members if members else e == e1
            signs.append(1.0 if inside_head else -1.0)
            outside.append(tail if inside_head else head)
        return _Cut((e1, e2), (signs[0], signs[1]), (outside[0], outside[1]), nodes, between)

    for members in classes.values():
        trees = [e for e in members if e < n_tree]
        chords = [e for e in members if e >= n_tree]
        for i, a in enumerate(trees):
            x = int(graph.edges[a, 1])
            for b in trees[i + 1:]:
                y = int(graph.edges[b, 1])
                if tree.distance(x, y, reach) is None:
                    continue
                if tree.below(x, y):  # a above b: the links between them
                    out.append(cut(a, b, set(), between=(x, y)))
                elif tree.below(y, x):
                    out.append(cut(b, a, set(), between=(y, x)))
                else:  # side by side: both trees below, joined by the loops' chords
                    members_ = set(tree.union(x, y))
                    out.append(cut(a, b, members_, tree.union(x, y)))
            for c in chords:  # a chord and a tree joint of its loop: the tree below the joint
                tail, head = int(graph.edges[c, 0]), int(graph.edges[c, 1])
                inside = head if tree.below(x, head) else tail
                if tree.distance(x, inside, reach) is None:
                    continue
                subtree = tree.order[tree.first[x]:tree.last[x]]
                out.append(cut(a, c, set(subtree), tuple(sorted(subtree))))
    parent_edge = {int(graph.edges[e, 1]): e for e in range(n_tree)}
    is_bridge = np.zeros(len(graph.edge_names), dtype=bool)
    is_bridge[bridges] = True
    for b in bridges:
        if b >= n_tree:
            continue
        below = int(graph.edges[b, 1])
        node, steps = int(graph.edges[b, 0]), 0
        while node != ground and steps < reach:
            a = parent_edge[node]
            steps += 1
            if is_bridge[a]:
                # The group holds a's head (top) and b's tail: sign +1 on a, −1 on b.
                out.append(cut(a, b, set(), between=(int(graph.edges[a, 1]), below)))
            node = int(graph.edges[a, 0])
    return out


class IdleSearch:
    """The idle freedoms of one model, counted on stacks of poses.

    Args:
        graph: Coupling graph.
        freedom_edge: (F,) edge of each freedom.
        couplings: (c, F) coupling equations.
        joint_kinds: Kind of each edge (``spherical`` marks ball joints).
        locked: Freedoms held still (an actuation test); they take part in no motion.
        tol: Thresholds.
        order: λ (a joint with λ freedoms constrains nothing).
    """

    def __init__(self, graph: CouplingGraph, freedom_edge: np.ndarray, couplings: np.ndarray,
                 joint_kinds: Sequence[str], locked: Sequence[int] | np.ndarray = (),
                 tol: Tolerances = DEFAULT, order: int = 6) -> None:
        self.tol = tol
        self.n_free = int(freedom_edge.size)
        self.couplings = couplings
        held = np.zeros(self.n_free, dtype=bool)
        held[np.asarray(locked, dtype=int)] = True
        by_edge = {int(e): np.flatnonzero(freedom_edge == e) for e in range(len(graph.edge_names))}
        ground = ground_node()
        around: dict[int, list[int]] = {v: [] for v in range(len(graph.nodes))}
        for e, (tail, head) in enumerate(graph.edges):
            tail, head = int(tail), int(head)
            if tail == head:
                continue
            around[tail].append(e)
            around[head].append(e)
        self._tree = _Tree(graph, ground)
        # Candidates: (boundary, signs, outside links, nodes, between), one per boundary.
        candidates: dict[tuple[int, ...], tuple[tuple[int, ...], tuple[float, ...], set[int], tuple[int, ...],
                                                 tuple[int, int] | None]] = {}
        for v in range(len(graph.nodes)):
            if v == ground:
                continue
            boundary = tuple(sorted({e for e in around[v] if int(graph.edges[e, 0]) != int(graph.edges[e, 1])}))
            signs = tuple(1.0 if int(graph.edges[e, 1]) == v else -1.0 for e in boundary)
            outside = {int(graph.edges[e, 0]) if int(graph.edges[e, 1]) == v else int(graph.edges[e, 1])
                       for e in boundary if by_edge[e].size < order}
            candidates.setdefault(boundary, (boundary, signs, outside, (v,), None))
        for c in _cut_groups(graph, ground, REACH, self._tree):
            outside = {o for e, o in zip(c.edges, c.outside, strict=True) if by_edge[e].size < order}
            candidates.setdefault(tuple(sorted(c.edges)), (c.edges, c.signs, outside, c.nodes, c.between))
        groups = []
        for boundary, signs, outside, nodes, between in candidates.values():
            # A free joint (a floating base's) constrains nothing: the world it reaches is not a
            # link the group is jointed to, so a torso between it and one hip is an output.
            if len(outside) < 2:
                continue  # jointed to one link only: an output, not idle
            spans = tuple(by_edge[e][~held[by_edge[e]]] for e in boundary)
            if any(span.size == 0 for span in spans):
                continue  # a boundary joint that cannot move holds the group
            kinds = {joint_kinds[e] for e in boundary}
            if kinds & _TRANSLATING and kinds & _TURNING:
                continue  # a pure translation is never a rotation: the intersection is {0} at every pose
            balls = all(joint_kinds[e] == "spherical" and span.size == 3 == by_edge[e].size
                        for e, span in zip(boundary, spans, strict=True))
            if balls and couplings.shape[0] and np.any(couplings[:, np.concatenate(spans)]):
                balls = False
            groups.append(IdleGroup(tuple(nodes), tuple(boundary), tuple(signs), spans, balls, between))
        self.groups: tuple[IdleGroup, ...] = tuple(groups)
        # Groups of the same shape are decided in one batched SVD.
        shapes: dict[tuple[int, ...], list[int]] = {}
        for i, group in enumerate(self.groups):
            if not group.balls:
                shapes.setdefault(tuple(span.size for span in group.spans), []).append(i)
        self._shapes = shapes
        self._balls = [i for i, g in enumerate(self.groups) if g.balls]
        # The ball joints on any ball group's boundary, each once (a rod's ball is on several groups),
        # and the ball groups by boundary size: (groups, (m, k) positions in the joints).
        joints: dict[tuple[int, ...], int] = {}
        by_size: dict[int, list[int]] = {}
        for i in self._balls:
            for span in self.groups[i].spans:
                joints.setdefault(tuple(int(f) for f in span), len(joints))
            by_size.setdefault(len(self.groups[i].spans), []).append(i)
        self._ball_spans = np.array(list(joints), dtype=int).reshape(-1, 3)  # (J, 3) freedoms of each ball
        self._ball_groups = [(np.array(members, dtype=int), np.array(
            [[joints[tuple(int(f) for f in span)] for span in self.groups[i].spans] for i in members], dtype=int))
            for members in by_size.values()]
        self._coupled = [self._coupling_rows(g) for g in self.groups]
        # Groups bounded by one-freedom joints only (and no coupling) are decided on their unit
        # twists: the freedoms they take, and each such group's (k,) positions among them.
        self._line_shapes = {widths for widths, members in shapes.items() if all(w == 1 for w in widths)
                             and not any(self._coupled[i].shape[0] for i in members)}
        on_lines = sorted({int(span[0]) for widths in self._line_shapes for i in shapes[widths]
                           for span in self.groups[i].spans})
        where = {f: k for k, f in enumerate(on_lines)}
        self._line_freedoms = np.array(on_lines, dtype=int)
        self._line_index = {widths: np.array([[where[int(span[0])] for span in self.groups[i].spans]
                                              for i in shapes[widths]], dtype=int).reshape(len(shapes[widths]), -1)
                            for widths in self._line_shapes}
        # Which freedoms each group moves: two moving groups that share one may share motions.
        sizes = [g.freedoms.size for g in self.groups]
        self._member_group = np.repeat(np.arange(len(self.groups)), sizes).astype(int)
        self._member_freedom = np.concatenate([g.freedoms for g in self.groups]).astype(int) \
            if self.groups else np.zeros(0, dtype=int)

    def links(self, group: IdleGroup) -> tuple[int, ...]:
        """Node positions of the links of a group."""
        if group.nodes or group.between is None:
            return group.nodes
        return self._tree.between(*group.between)

    def _coupling_rows(self, group: IdleGroup) -> np.ndarray:
        """Coupling equations restricted to the group's boundary freedoms (the others are still)."""
        if not self.couplings.shape[0]:
            return np.zeros((0, group.freedoms.size))
        rows = self.couplings[:, group.freedoms]
        return rows[np.any(rows != 0, axis=1)]

    def _matrices(self, twists: np.ndarray, members: list[int]) -> np.ndarray:
        """(N, m, rows, cols) intersection matrices (signed, couplings appended) of same-shape groups."""
        n, m = twists.shape[0], len(members)
        # Every group's boundary joints gathered at once: (N·m, λ, w_j) per joint position.
        parts = []
        for j in range(len(self.groups[members[0]].spans)):
            index = np.stack([self.groups[i].spans[j] for i in members])  # (m, w_j)
            signs = np.array([self.groups[i].signs[j] for i in members])
            part = np.moveaxis(twists[:, :, index], 1, 2) * signs[None, :, None, None]  # (N, m, λ, w_j)
            parts.append(part.reshape(n * m, *part.shape[2:]))
        matrix = intersection_matrix(parts)
        matrix = matrix.reshape(n, m, *matrix.shape[1:])
        extra = max(self._coupled[i].shape[0] for i in members)
        if extra:  # coupling rows on the boundary freedoms, zero rows where a group has fewer
            rows = np.zeros((n, m, extra, matrix.shape[3]))
            for c, i in enumerate(members):
                coupled = self._coupled[i]
                rows[:, c, :coupled.shape[0]] = coupled
            matrix = np.concatenate([matrix, rows], axis=2)
        return matrix

    def nullities(self, twists: np.ndarray, tol: Tolerances | None = None) -> np.ndarray:
        """(N, groups) dimension of each group's idle motions, on scaled twists (N, λ, F)."""
        tol = tol or self.tol
        n = twists.shape[0]
        out = np.zeros((n, len(self.groups)), dtype=int)
        if not self.groups:
            return out
        # Each group's rank is decided against the size of its own joints' twists, so that
        # links elsewhere in the model change no decision.
        if self._ball_groups:
            centres, valid_joint = _ball_centres(twists, self._ball_spans)
            for balls, joints in self._ball_groups:
                out[:, balls] = _common_rotations(centres[:, joints], tol.joint)
                held = np.all(valid_joint[:, joints], axis=2)  # (N, m) the closed form holds
                for i, valid in zip(balls.tolist(), held.T, strict=True):
                    if valid.all():
                        continue
                    # a folded ball at gimbal lock: the intersection, less its own dependence
                    poses = np.flatnonzero(~valid)
                    matrix = self._matrices(twists[poses], [i])[:, 0]
                    own = sum(span.size - np.linalg.matrix_rank(twists[poses][:, :, span], tol=tol.joint)
                              for span in self.groups[i].spans)
                    out[poses, i] = matrix.shape[2] - np.linalg.matrix_rank(matrix, tol=tol.joint) - own
        if self._line_shapes:
            lines = np.swapaxes(twists[:, :, self._line_freedoms], 1, 2)  # (N, U, λ)
            norms = np.linalg.norm(lines, axis=-1)
            units = lines / np.maximum(norms, 1e-300)[..., None]
        for widths, members in self._shapes.items():
            if widths in self._line_shapes:
                out[:, members] = _coaxial(units, norms, self._line_index[widths], tol.rank)
                continue
            matrices = self._matrices(twists, members)  # (N, m, rows, w)
            threshold = tol.rank * np.maximum(np.linalg.norm(matrices, axis=2).max(axis=2), 1e-300)  # (N, m)
            width = sum(widths)
            columns = np.asarray(members)
            if width <= matrices.shape[2]:
                # Cheap certificate first: σ_min² ≥ det(MᵀM) / ‖M‖_F^(2(w − 1)). A group whose bound
                # is clearly above the threshold shares no motion (nearly every group, nearly always).
                gram = np.swapaxes(matrices, -1, -2) @ matrices
                bound = np.linalg.det(gram) / np.maximum(np.einsum("nmww->nm", gram), 1e-300) ** (width - 1)
                pose, group = np.nonzero(bound <= (1e3 * threshold) ** 2)
            else:  # more freedoms than λ: the joints always share a motion
                pose, group = np.nonzero(np.ones(matrices.shape[:2], dtype=bool))
            if pose.size:
                sigma = np.linalg.svd(matrices[pose, group], compute_uv=False)  # (k, min(rows, w))
                out[pose, columns[group]] = width - (sigma > threshold[pose, group][:, None]).sum(axis=1)
        return out

    def counts(self, twists: np.ndarray, tol: Tolerances | None = None) -> np.ndarray:
        """(N,) idle freedoms: the dimension of the span of every group's idle motions."""
        nullity = self.nullities(twists, tol)
        total = nullity.sum(axis=1)
        # Groups that share a boundary freedom may share motions ({a}, {b} and {a, b} on
        # three coaxial joints): where two such groups both move, take the span's rank.
        active = nullity > 0
        clash = np.zeros(len(total), dtype=bool)
        several = np.flatnonzero(active.sum(axis=1) > 1)
        if several.size:
            for start in range(0, several.size, 256):  # bounded memory: 256 poses × F at a time
                rows = several[start:start + 256]
                holders = np.zeros((rows.size, self.n_free), dtype=np.int32)
                np.add.at(holders, (np.arange(rows.size)[:, None], self._member_freedom[None, :]),
                          active[rows][:, self._member_group].astype(np.int32))
                clash[rows] = np.any(holders > 1, axis=1)
        for k in np.flatnonzero(clash):
            total[k] = self.basis(twists[k], nullity[k]).shape[1]
        return total

    def motions(self, twists: np.ndarray, nullity: np.ndarray | None = None
                ) -> list[tuple[IdleGroup, np.ndarray, np.ndarray]]:
        """Each moving group with an orthonormal basis (F, d) of its idle motions and their
        twists (λ, d), at one pose (scaled twists (λ, F))."""
        if nullity is None:
            nullity = self.nullities(twists[None])[0]
        out = []
        for i in np.flatnonzero(nullity > 0):
            g = self.groups[int(i)]
            matrix = self._matrices(twists[None], [int(i)])[0, 0]
            _, _, vt = np.linalg.svd(matrix)
            basis = vt[matrix.shape[1] - int(nullity[i]):].T  # (Σ f, d)
            full = np.zeros((self.n_free, basis.shape[1]))
            full[g.freedoms] = basis
            first = g.spans[0]
            body = g.signs[0] * twists[:, first] @ basis[:first.size]
            keep = np.linalg.norm(body, axis=0) > 1e-9
            if np.any(keep):
                out.append((g, full[:, keep], body[:, keep]))
        return out

    def basis(self, twists: np.ndarray, nullity: np.ndarray | None = None,
              found: list[tuple[IdleGroup, np.ndarray, np.ndarray]] | None = None) -> np.ndarray:
        """Orthonormal basis (F, idle) of the span of all idle motions at one pose (of ``found``,
        the groups' motions, when they are already known)."""
        found = self.motions(twists, nullity) if found is None else found
        if not found:
            return np.zeros((self.n_free, 0))
        stacked = np.hstack([m for _, m, _ in found])
        u, sigma, _ = np.linalg.svd(stacked, full_matrices=False)
        return u[:, : int(np.sum(sigma > 1e-6 * sigma[0]))]


def _coaxial(units: np.ndarray, norms: np.ndarray, index: np.ndarray, rank_tol: float) -> np.ndarray:
    """(N, m) idle count of groups bounded by one-freedom joints only: 1 where all their twists
    lie on one screw (coaxial revolutes), 0 otherwise. ``‖u_i ∓ u_1‖`` of the unit twists is
    the angle between them, accurate to rounding (1 − cos would square it).

    Args:
        units: (N, U, λ) unit twists of the freedoms the groups take.
        norms: (N, U) their sizes before normalising.
        index: (m, k) positions in ``units`` of each group's k boundary freedoms.
        rank_tol: Relative rank threshold.
    """
    first = units[:, index[:, 0]][:, :, None, :]  # (N, m, 1, λ)
    others = units[:, index[:, 1:]]  # (N, m, k − 1, λ)
    sizes = norms[:, index]  # (N, m, k)
    shortest = np.maximum(sizes.min(axis=2), 1e-300)
    largest = sizes.max(axis=2)
    # ‖u_i ∓ u_1‖² = 2 − 2 |u_i · u_1| for unit twists: a lower bound of the angle, less a margin
    # for rounding, that clears the test below by a factor 2 decides "not on one screw" (nearly
    # every group, nearly always); only the rest, and groups with a zero twist, take the accurate form.
    dots = np.abs(np.einsum("nmkl,nmol->nmk", others, first))
    lower = np.sqrt(np.maximum(2.0 - 2.0 * dots - 1e-12, 0.0)).max(axis=2)  # (N, m)
    near = np.flatnonzero(((lower * shortest <= 2.0 * np.sqrt(2.0) * rank_tol * largest)
                           | (sizes.min(axis=2) <= 0.0)).reshape(-1))
    out = np.zeros(largest.shape, dtype=int)
    if near.size:
        pose, group = np.unravel_index(near, largest.shape)
        a, b = first[pose, group], others[pose, group]  # (c, 1, λ), (c, k − 1, λ)
        sign = np.sign(np.sum(b * a, axis=-1, keepdims=True))
        apart = np.linalg.norm(b - np.where(sign == 0, 1.0, sign) * a, axis=-1).max(axis=1)  # (c,)
        # [t_1, −t_2] has σ_min ≈ ‖t‖ · angle / √2: the angle that the rank threshold (relative to
        # the group's largest twist) allows.
        out[pose, group] = apart * shortest[pose, group] <= np.sqrt(2.0) * rank_tol * largest[pose, group]
    return out


def _ball_centres(twists: np.ndarray, spans: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centre (N, J, 3) of each of J ball joints (lengths scaled), from its three twists, and
    whether its three axes are independent there (N, J) (a ball folded from three revolutes may
    be at gimbal lock, where the closed form does not hold).

    Args:
        twists: (N, λ, F) scaled twists.
        spans: (J, 3) the freedoms of each ball joint.
    """
    omega = np.moveaxis(twists[:, :3][:, :, spans], 1, 2)  # (N, J, 3, 3): axes through the centre, by column
    v = np.moveaxis(twists[:, 3:][:, :, spans], 1, 2)
    axes = [omega[..., i] for i in range(3)]
    valid = np.abs(np.sum(axes[0] * cross(axes[1], axes[2]), axis=-1)) > 1e-6  # |det ω| > 0
    # The centre is where two of the axis lines meet (v_i = c × ω_i); take the pair of axes
    # farthest from parallel, so a ball folded from revolutes near gimbal lock still works.
    crosses = np.stack([cross(axes[i], axes[j]) for i, j in ((0, 1), (0, 2), (1, 2))], axis=2)  # (N, J, 3, 3)
    best = np.argmax(np.linalg.norm(crosses, axis=3), axis=2)  # (N, J)
    pose, joint = np.indices(best.shape)
    first, second = np.array([0, 0, 1])[best], np.array([1, 2, 2])[best]
    d1, d2 = omega[pose, joint, :, first], omega[pose, joint, :, second]  # (N, J, 3)
    a1 = cross(d1, v[pose, joint, :, first]) / np.sum(d1 * d1, axis=-1)[..., None]
    a2 = cross(d2, v[pose, joint, :, second]) / np.sum(d2 * d2, axis=-1)[..., None]
    n12 = crosses[pose, joint, best]
    t = np.sum(cross(a2 - a1, d2) * n12, axis=-1) / np.maximum(np.sum(n12 * n12, axis=-1), 1e-300)
    return a1 + t[..., None] * d1, valid


def _common_rotations(points: np.ndarray, tol: float) -> np.ndarray:
    """(N, m) dimension of the rotations common to the k ball joints of each of m groups, their
    centres (N, m, k, 3) given: every rotation if the centres coincide, those about their line if
    they are collinear, none otherwise (``tol``: the scaled distance that is zero)."""
    offsets = points[:, :, 1:] - points[:, :, :1]
    lengths = np.linalg.norm(offsets, axis=3)  # (N, m, k − 1)
    far = np.argmax(lengths, axis=2)
    reach = np.take_along_axis(lengths, far[..., None], axis=2)[..., 0]
    direction = np.take_along_axis(offsets, far[..., None, None], axis=2)[:, :, 0] / \
        np.maximum(reach, 1e-300)[..., None]
    off_line = np.linalg.norm(cross(offsets, direction[:, :, None, :]), axis=3).max(axis=2)
    return np.where(reach <= tol, 3, np.where(off_line <= tol, 1, 0)).astype(int)
