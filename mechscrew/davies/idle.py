"""Idle freedoms: a group of links turning on its own while everything else stands still.

**Definition** (DESIGN.md, "Davies as implemented"). An *idle freedom* is a motion in the
null space of ``M_N`` in which

- (a) one connected group G of links moves as a single rigid body (every joint inside G is
  still) and every link outside G is still;
- (b) the ground is never in G;
- (c) G is jointed to at least two distinct links outside it, each of which reaches the
  ground without passing through G (:mod:`mechscrew.davies.idle_groups`: parts hanging from G
  alone move with it, so an open tree has no idle freedom);
- (d) it is structural: G has such a motion at generic configurations near the pose, not
  only at the pose (a straight arm's roll joints lined up are a singularity of the pose);
- (e) it is a spin: a rotation of G about one line, never a translation or a screw
  motion (a plate lifted along two parallel quills, a spindle screwing through two nuts
  of equal lead: those are output motion, mobility).

The idle count is the dimension of the span of all such motions; mobility = F_N − idle.

**Computation.** With everything outside G still, G's twist t must be one that each
joint on G's boundary produces on its own: the solutions of
``s_1 T_1 x_1 = s_2 T_2 x_2 = … = s_k T_k x_k`` (``T_i`` the boundary joints' unit twists,
``s_i = ±1`` their orientation, couplings on those freedoms holding), the intersection of
the boundary joints' twist spaces. Any such motion closes every loop, so it lies in the
null space of ``M_N``. Ball-jointed groups have a closed form: every rotation if the
centres coincide, those about their line if they are collinear, none otherwise.

Rules (d) and (e) are decided once per search, at generic configurations (given by the
pipeline, :func:`mechscrew.analysis.generic.generic_configurations`): each group's *structural*
dimension is the smallest, over those configurations, of the dimension of the span of the
spins among its motions (:func:`spin_basis`). Only groups with a structural motion are
searched at the poses asked for, and each counts at most its structural dimension there:
what a pose adds is its singularity, seen in its F_N beside the generic one.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from mechscrew.davies.common_motion import (
    ball_centres,
    coaxial,
    common_rotations,
    independent_axes,
    intersection_matrix,
)
from mechscrew.davies.graph import CouplingGraph
from mechscrew.davies.idle_groups import Candidate, candidate_groups
from mechscrew.davies.spin import spin_basis
from mechscrew.utils import DEFAULT, Tolerances

__all__ = ["IdleGroup", "IdleSearch"]

#: Joints whose every motion is a translation, and joints whose every motion is a rotation
#: about an axis through a fixed point (zero pitch): a group bounded by one of each never moves.
_TRANSLATING = frozenset({"prismatic"})
_TURNING = frozenset({"revolute", "continuous", "spherical", "universal"})


@dataclass(frozen=True)
class IdleGroup:
    """A group of links tried for idle freedoms and the joints on its boundary.

    Attributes:
        nodes: Node positions of the links in the group (parts hanging from it included).
        edges: Edge positions of the boundary joints.
        signs: +1 where the group is the joint's successor (head), −1 where it is the predecessor.
        spans: Freedom indices of each boundary joint (taking part in the search).
        balls: Every boundary joint is a whole ball joint (closed form applies).
        structural: Dimension of its spins at generic configurations (−1: not decided).
        outside: (edge, link) of the boundary joints that join it to links outside it.
    """

    nodes: tuple[int, ...]
    edges: tuple[int, ...]
    signs: tuple[float, ...]
    spans: tuple[np.ndarray, ...]
    balls: bool
    structural: int = -1
    outside: tuple[tuple[int, int], ...] = ()

    @property
    def freedoms(self) -> np.ndarray:
        """All freedom indices of the boundary joints."""
        return np.concatenate(self.spans)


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
        generic: (K, λ, F) scaled twists at generic configurations, where rules (d) and (e)
            are decided, or a function that gives them (called only when some group shares a
            motion at ``reference``: an open tree needs none); ``None`` decides them at each
            pose asked for (no pose is then singular for the idle count).
        reference: (1, λ, F) scaled twists at a closed configuration near the generic ones: a
            group whose joints share no motion there shares none near it (the dimension of an
            intersection only drops nearby), so it is dropped before the costlier tests.
        decide: ``False`` leaves every candidate undecided (no rule (c), (d) or (e) yet): a base
            that :meth:`decided` copies, near one pose or another, sharing the candidates.

    Attributes:
        candidates: Every group tried (rules (a), (b) and the bodies of (c)).
        groups: The groups searched at the poses asked for: with ``generic``, those held by the
            ground on two sides (rule c) with a structural spin; without, every candidate held.
    """

    def __init__(self, graph: CouplingGraph, freedom_edge: np.ndarray, couplings: np.ndarray,
                 joint_kinds: Sequence[str], locked: Sequence[int] | np.ndarray = (),
                 tol: Tolerances = DEFAULT, order: int = 6,
                 generic: np.ndarray | Callable[[], np.ndarray] | None = None,
                 reference: np.ndarray | None = None, decide: bool = True) -> None:
        self.tol = tol
        self.order = order
        self.n_free = int(freedom_edge.size)
        self.couplings = couplings
        held = np.zeros(self.n_free, dtype=bool)
        held[np.asarray(locked, dtype=int)] = True
        by_edge = {int(e): np.flatnonzero(freedom_edge == e) for e in range(len(graph.edge_names))}
        sizes = np.array([by_edge[e].size for e in range(len(graph.edge_names))], dtype=int)
        found, self._reach = candidate_groups(graph, sizes, order)
        groups = []
        for candidate in found:
            group = self._group(candidate, by_edge, held, joint_kinds, couplings)
            if group is not None:
                groups.append(group)
        self.candidates: tuple[IdleGroup, ...] = tuple(groups)
        self._held: dict[int, bool] = {}  # rule (c) of each candidate, by position, once decided
        if decide:
            self._decide(generic, reference)
        else:
            self._index(self.candidates)

    def decided(self, generic: np.ndarray | Callable[[], np.ndarray], reference: np.ndarray | None = None
                ) -> IdleSearch:
        """The same search with rules (d) and (e) decided at other generic configurations (those
        near the pose analysed, rather than near the model's reference pose)."""
        out = copy.copy(self)
        out._decide(generic, reference)
        return out

    def _decide(self, generic: np.ndarray | Callable[[], np.ndarray] | None, reference: np.ndarray | None) -> None:
        """Set :attr:`groups`: the candidates that may share a motion at ``reference``, held by the
        ground on two sides, with a structural spin at ``generic``."""
        self._index(self.candidates)
        keep = list(range(len(self.candidates)))
        if reference is not None and keep:
            nullity = self.nullities(reference, capped=False)[0]
            keep = [i for i in keep if nullity[i] > 0]
        keep = [i for i in keep if self._is_held(i)]
        self._index(tuple(self.candidates[i] for i in keep))
        if generic is not None and self.groups:
            structural = self.structural(generic() if callable(generic) else generic)
            self._index(tuple(replace(g, structural=int(d)) for g, d in zip(self.groups, structural, strict=True)
                              if d > 0))

    def _is_held(self, i: int) -> bool:
        """Rule (c) for candidate ``i``: two distinct bodies outside it reach the ground avoiding it."""
        if i not in self._held:
            g = self.candidates[i]
            self._held[i] = self._reach.held_bodies(set(g.nodes), g.outside) >= 2
        return self._held[i]

    @staticmethod
    def _group(candidate: Candidate, by_edge: dict[int, np.ndarray], held: np.ndarray,
               joint_kinds: Sequence[str], couplings: np.ndarray) -> IdleGroup | None:
        """The group to search for a candidate, or None when no pose can move it."""
        spans = tuple(by_edge[e][~held[by_edge[e]]] for e in candidate.edges)
        if any(span.size == 0 for span in spans):
            return None  # a boundary joint that cannot move holds the group
        kinds = {joint_kinds[e] for e in candidate.edges}
        if kinds & _TRANSLATING and kinds & _TURNING:
            return None  # a pure translation is never a rotation: the intersection is {0} at every pose
        if kinds <= _TRANSLATING:
            return None  # only translations: never a spin (rule e)
        balls = all(joint_kinds[e] == "spherical" and span.size == 3 == by_edge[e].size
                    for e, span in zip(candidate.edges, spans, strict=True))
        if balls and couplings.shape[0] and np.any(couplings[:, np.concatenate(spans)]):
            balls = False
        return IdleGroup(candidate.nodes, candidate.edges, candidate.signs, spans, balls,
                         outside=candidate.outside)

    def _index(self, groups: tuple[IdleGroup, ...]) -> None:
        """Set the groups searched, and the batched layouts their decisions use."""
        self.groups: tuple[IdleGroup, ...] = groups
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
        self._pairs_capped = all(len(self.groups[i].spans) == 2 and self.groups[i].structural == 1
                                 for i in self._balls)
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
        # Each group counts at most its structural spins; undecided groups are decided pose by pose.
        self._caps = np.array([g.structural if g.structural >= 0 else self.order for g in self.groups], dtype=int)
        self._local = any(g.structural < 0 for g in self.groups)

    def structural(self, generic: np.ndarray) -> np.ndarray:
        """(groups,) dimension of each searched group's spins at the generic configurations
        (K, λ, F): the smallest over them (rules d and e)."""
        nullity = self.nullities(generic, capped=False)
        out = np.full(len(self.groups), self.order, dtype=int)
        for i in range(len(self.groups)):
            for k in range(generic.shape[0]):
                if out[i] == 0:
                    break
                spins = self._spins(generic[k], i, int(nullity[k, i]))[1] if nullity[k, i] else 0
                out[i] = min(out[i], spins)
        return out

    def _spins(self, twists: np.ndarray, i: int, nullity: int) -> tuple[np.ndarray, int]:
        """Group ``i``'s motions at one pose (scaled twists (λ, F)) whose twist is a spin: a basis
        (Σ f, s) of their boundary freedoms' rates, and s."""
        group = self.groups[i]
        matrix = self._matrices(twists[None], [i])[0, 0]
        _, _, vt = np.linalg.svd(matrix)
        basis = vt[matrix.shape[1] - nullity:].T  # (Σ f, d)
        first = group.spans[0]
        body = group.signs[0] * twists[:, first] @ basis[:first.size]  # (λ, d)
        spins = spin_basis(body, self.order, self.tol.pitch)
        if spins.shape[1] == 0:
            return np.zeros((basis.shape[0], 0)), 0
        # The rates that give those twists: least squares on the motions (body = B·c).
        coefficients, *_ = np.linalg.lstsq(body, spins, rcond=None)
        rates = np.linalg.qr(basis @ coefficients)[0]
        return rates, int(spins.shape[1])

    def links(self, group: IdleGroup) -> tuple[int, ...]:
        """Node positions of the links of a group (parts hanging from it included)."""
        return group.nodes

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

    def nullities(self, twists: np.ndarray, tol: Tolerances | None = None, capped: bool = True) -> np.ndarray:
        """(N, groups) dimension of each group's motions with everything else still, on scaled
        twists (N, λ, F): at most its structural spins when ``capped``, the whole intersection
        (translations and screws included) when not."""
        tol = tol or self.tol
        n = twists.shape[0]
        out = np.zeros((n, len(self.groups)), dtype=int)
        if not self.groups:
            return out
        # Each group's rank is decided against the size of its own joints' twists, so that
        # links elsewhere in the model change no decision.
        if self._ball_groups:
            # Capped, a pair of balls with one structural spin counts it wherever both balls' axes are
            # independent (centres apart: about their line; together: every rotation, capped to one),
            # so the centres are needed only for uncapped counts.
            lean = capped and self._pairs_capped and bool(np.isfinite(twists).all())
            centres, valid_joint = (None, independent_axes(twists, self._ball_spans)) if lean else \
                ball_centres(twists, self._ball_spans)
            for balls, joints in self._ball_groups:
                out[:, balls] = 1 if centres is None else common_rotations(centres[:, joints], tol.joint)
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
                out[:, members] = coaxial(units, norms, self._line_index[widths], tol.rank)
                continue
            matrices = self._matrices(twists, members)  # (N, m, rows, w)
            threshold = tol.rank * np.maximum(np.linalg.norm(matrices, axis=2).max(axis=2), 1e-300)  # (N, m)
            width = sum(widths)
            columns = np.asarray(members)
            if width <= matrices.shape[2]:
                # Cheap certificate first: σ_min² ≥ det(MᵀM) / ‖M‖_F^(2(w − 1)). A group whose bound
                # is clearly above the threshold shares no motion (nearly every group, nearly always).
                # In logarithms: ‖M‖_F^(2(w − 1)) overflows for a group of many joints.
                gram = np.swapaxes(matrices, -1, -2) @ matrices
                sign, logdet = np.linalg.slogdet(gram)
                log_bound = logdet - (width - 1) * np.log(np.maximum(np.einsum("nmww->nm", gram), 1e-300))
                pose, group = np.nonzero((sign <= 0) | (log_bound <= 2.0 * np.log(1e3 * threshold)))
            else:  # more freedoms than λ: the joints always share a motion
                pose, group = np.nonzero(np.ones(matrices.shape[:2], dtype=bool))
            if pose.size:
                sigma = np.linalg.svd(matrices[pose, group], compute_uv=False)  # (k, min(rows, w))
                out[pose, columns[group]] = width - (sigma > threshold[pose, group][:, None]).sum(axis=1)
        return np.minimum(out, self._caps[None, :]) if capped else out

    def counts(self, twists: np.ndarray, tol: Tolerances | None = None) -> np.ndarray:
        """(N,) idle freedoms: the dimension of the span of every group's idle motions."""
        raw: np.ndarray | None = None
        if self._local:  # rule (e) at each pose: the spins among the motions
            raw = self.nullities(twists, tol, capped=False)
            nullity = np.minimum(raw, self._caps[None, :])
            for k, i in zip(*np.nonzero(nullity), strict=True):
                nullity[k, i] = min(self._spins(twists[k], int(i), int(raw[k, i]))[1], int(self._caps[i]))
        else:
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
        for k in np.flatnonzero(clash):  # (the uncapped nullities, pose by pose: each pose's are its own)
            exact = raw[k] if raw is not None else self.nullities(twists[k:k + 1], tol, capped=False)[0]
            total[k] = self.basis(twists[k], exact).shape[1]
        return total

    def motions(self, twists: np.ndarray, nullity: np.ndarray | None = None
                ) -> list[tuple[IdleGroup, np.ndarray, np.ndarray]]:
        """Each moving group with an orthonormal basis (F, d) of its idle motions (its spins, at
        most its structural count) and their twists (λ, d), at one pose (scaled twists (λ, F);
        ``nullity``: the groups' uncapped nullities there, when already known)."""
        if nullity is None:
            nullity = self.nullities(twists[None], capped=False)[0]
        out = []
        for i in np.flatnonzero(nullity > 0):
            g = self.groups[int(i)]
            rates, spins = self._spins(twists, int(i), int(nullity[i]))
            rates = rates[:, : min(spins, int(self._caps[i]))]
            if rates.shape[1] == 0:
                continue
            full = np.zeros((self.n_free, rates.shape[1]))
            full[g.freedoms] = rates
            first = g.spans[0]
            body = g.signs[0] * twists[:, first] @ rates[:first.size]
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

