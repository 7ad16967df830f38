"""The spins among rigid-body twists: rotations about one line, the only idle motions (rule (e) of
:mod:`mechscrew.davies.idle`)."""

from __future__ import annotations

import numpy as np

from mechscrew.utils import TINY

__all__ = ["spin_basis"]


def spin_basis(body: np.ndarray, order: int, threshold: float) -> np.ndarray:
    """Orthonormal basis (λ, s) of the span of the spins in a space of rigid-body twists.

    A spin is a twist with a rotation and no pitch (ω ≠ 0, ω·v = 0): a rotation about one line.
    In the plane (λ = 3: ω_z, v_x, v_y) every twist that rotates is one, about a point. In space
    the spins of the space S are the zeros, off the translations, of the Klein form
    K(t, t) = 2 ω·v restricted to S: their span is the radical of K when K is semidefinite, the
    sum of K's two zero hyperplanes that rotate when it is indefinite of rank 2 (a cylindrical
    pair's {turn, slide along}: the turn), and S when it is indefinite of higher rank.

    Args:
        body: (λ, d) twists spanning S, scaled (lengths divided by the model's size).
        order: λ, 6 or 3.
        threshold: Relative threshold of a zero singular value and of a zero pitch.
    """
    if body.size == 0:
        return np.zeros((order, 0))
    u, sigma, _ = np.linalg.svd(body, full_matrices=False)
    basis = u[:, : int(np.sum(sigma > threshold * max(float(sigma[0]), TINY)))]  # orthonormal basis of S
    rot = 1 if order == 3 else 3

    def rotates(b: np.ndarray) -> bool:
        return bool(b.size and np.linalg.norm(b[:rot], axis=0).max() > threshold)

    if basis.shape[1] == 0 or not rotates(basis):
        return np.zeros((order, 0))  # translations only
    if order == 3:
        return basis
    w, v = basis[:3], basis[3:]
    klein = w.T @ v + v.T @ w  # (d, d)
    values, vectors = np.linalg.eigh(klein)
    zero = np.abs(values) <= threshold
    positive, negative = values > threshold, values < -threshold
    if positive.any() and negative.any():
        if int(positive.sum() + negative.sum()) >= 3:
            return basis  # an indefinite form of rank 3 or more: its cone of lines spans the space
        # Rank 2: K(x, x) = e₁(q₁·x)² + e₂(q₂·x)² vanishes on two hyperplanes, (√e₁ q₁ ∓ √−e₂ q₂)·x = 0;
        # each holds spins unless it holds translations only (a cylindrical pair's slide).
        e1, q1 = float(values[positive][0]), vectors[:, positive][:, 0]
        e2, q2 = float(values[negative][0]), vectors[:, negative][:, 0]
        parts = []
        for sign in (1.0, -1.0):
            normal = np.sqrt(e1) * q1 - sign * np.sqrt(-e2) * q2
            plane = basis @ np.linalg.svd(normal[None, :])[2][1:].T  # (λ, d − 1)
            if rotates(plane):
                parts.append(plane)
        if not parts:
            return np.zeros((order, 0))
        u, sigma, _ = np.linalg.svd(np.hstack(parts), full_matrices=False)
        return u[:, : int(np.sum(sigma > threshold * float(sigma[0])))]
    radical = basis @ vectors[:, zero]
    return radical if rotates(radical) else np.zeros((order, 0))
