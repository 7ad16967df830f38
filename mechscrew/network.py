"""Davies motion and action networks, assembled from joint screws and the graph.

Motion side: ``M_D`` (λ × F) holds one unit twist per freedom; ``M_N`` (λl × F) places
them by the circuit matrix B, and coupling equations add one row each.
Action side: ``A_D`` (λ × C) holds one unit wrench per joint constraint; ``A_N`` (λk × C)
places them by the cutset matrix Q, and each coupling adds one column (the generalized
force it transmits between its two joints).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .graph import CouplingGraph
from .screws import reciprocal_basis, reciprocity

__all__ = ["ActionNetwork", "MotionNetwork", "action", "constraint_wrenches", "motion"]


@dataclass(frozen=True)
class MotionNetwork:
    """Motion side.

    Attributes:
        M_D: (λ, F) unit twists, one column per freedom.
        M_N: (λl + couplings, F) network matrix.
        freedom_edge: (F,) edge position of each freedom.
    """

    M_D: np.ndarray
    M_N: np.ndarray
    freedom_edge: np.ndarray


@dataclass(frozen=True)
class ActionNetwork:
    """Action side.

    Attributes:
        A_D: (λ, C) unit constraint wrenches, one column per constraint.
        A_N: (λk, C + couplings) network matrix.
        constraint_edge: (C,) edge position of each constraint (−1 for coupling columns).
    """

    A_D: np.ndarray
    A_N: np.ndarray
    constraint_edge: np.ndarray


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


def motion(
    graph: CouplingGraph, twists: np.ndarray, freedom_edge: np.ndarray, couplings: np.ndarray
) -> MotionNetwork:
    """Assemble ``M_N``.

    Args:
        graph: Coupling graph.
        twists: (λ, F) unit twists (scaled units).
        freedom_edge: (F,) edge position of each freedom.
        couplings: (c, F) coupling equations on the freedom rates.
    """
    weights = graph.circuit[:, freedom_edge]  # (l, F)
    blocks = weights[:, None, :] * twists[None, :, :]  # (l, λ, F)
    order, n_free = twists.shape
    m_n = np.vstack([blocks.reshape(weights.shape[0] * order, n_free), couplings.reshape(couplings.shape[0], n_free)])
    return MotionNetwork(
        _readonly(np.array(twists)), _readonly(m_n), _readonly(np.array(freedom_edge))
    )


def constraint_wrenches(
    twists: np.ndarray, freedom_edge: np.ndarray, n_edges: int
) -> tuple[np.ndarray, np.ndarray]:
    """Unit constraint wrenches of every joint: the reciprocal of its freedoms.

    Returns:
        (λ, C) wrenches and (C,) the edge position of each.
    """
    order = twists.shape[0]
    columns, owners = [], []
    for e in range(n_edges):
        basis = reciprocal_basis(twists[:, freedom_edge == e], order)
        columns.append(basis)
        owners.extend([e] * basis.shape[1])
    wrenches = np.hstack(columns) if columns else np.zeros((order, 0))
    return wrenches, np.array(owners, dtype=int)


def action(
    graph: CouplingGraph,
    twists: np.ndarray,
    freedom_edge: np.ndarray,
    couplings: np.ndarray,
) -> ActionNetwork:
    """Assemble ``A_N`` from the same twists the motion side uses.

    Args:
        graph: Coupling graph.
        twists: (λ, F) unit twists (scaled units).
        freedom_edge: (F,) edge position of each freedom.
        couplings: (c, F) coupling equations on the freedom rates.
    """
    order = twists.shape[0]
    wrenches, owners = constraint_wrenches(twists, freedom_edge, len(graph.edge_names))
    weights = graph.cutset[:, owners]  # (k, C)
    a_n = (weights[:, None, :] * wrenches[None, :, :]).reshape(weights.shape[0] * order, wrenches.shape[1])
    if couplings.shape[0]:
        # Generalized force of each freedom as a wrench: G with twistᵀ P G = I per joint.
        p = reciprocity(order)
        forces = np.zeros((order, twists.shape[1]))
        for f in np.flatnonzero(np.any(couplings != 0.0, axis=0)):
            joint = np.flatnonzero(freedom_edge == freedom_edge[f])
            g = np.linalg.pinv(twists[:, joint].T @ p)
            forces[:, f] = g[:, list(joint).index(f)]
        per_cut = graph.cutset[:, freedom_edge]  # (k, F)
        columns = np.einsum("kf,lf,cf->klc", per_cut, forces, couplings).reshape(-1, couplings.shape[0])
        a_n = np.hstack([a_n, columns])
        owners = np.concatenate([owners, -np.ones(couplings.shape[0], dtype=int)])
    return ActionNetwork(_readonly(wrenches), _readonly(a_n), _readonly(owners))
