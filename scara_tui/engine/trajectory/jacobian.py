"""J⁻¹·v for a batch of SCARA Jacobians: joint rates from world rates, in closed form."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: Entries of a SCARA's Jacobian that are zero (rows x, y, z, roll; columns θ1, θ2, d3, θ4).
_OFF_BLOCK = np.array([[0, 0, 1, 1], [0, 0, 1, 1], [1, 1, 0, 1], [0, 0, 1, 0]], bool)


def solve_jacobian(jac: NDArray[np.float64], rhs: NDArray[np.float64]) -> NDArray[np.float64]:
    """J⁻¹·rhs per sample, shapes (N, 4, 4) and (N, 4).

    A SCARA's Jacobian is block-triangular — (x, y) from (θ1, θ2), z from d3 alone, roll from
    θ1, θ2, θ4 — so it is solved in closed form (a 2×2 inverse and two divisions), which is
    several times faster than a batched general solve. Least squares where J is singular (the
    checks refuse such paths, but sampling must not fail on them).
    """
    if np.any(jac[[0, -1]][:, _OFF_BLOCK]):   # not the SCARA structure: general solve
        return _general_solve(jac, rhs)
    a, b, c, d = jac[:, 0, 0], jac[:, 0, 1], jac[:, 1, 0], jac[:, 1, 1]
    det = a * d - b * c
    singular = np.abs(det) < 1e-12
    if np.any(singular):
        return _general_solve(jac, rhs)
    out = np.empty_like(rhs)
    out[:, 0] = (d * rhs[:, 0] - b * rhs[:, 1]) / det
    out[:, 1] = (a * rhs[:, 1] - c * rhs[:, 0]) / det
    out[:, 2] = rhs[:, 2] / jac[:, 2, 2]
    out[:, 3] = (rhs[:, 3] - jac[:, 3, 0] * out[:, 0] - jac[:, 3, 1] * out[:, 1]) / jac[:, 3, 3]
    return out


def _general_solve(jac: NDArray[np.float64], rhs: NDArray[np.float64]) -> NDArray[np.float64]:
    det = np.linalg.det(jac)
    singular = np.abs(det) < 1e-12
    out = np.empty_like(rhs)
    ok = ~singular
    if np.any(ok):
        out[ok] = np.linalg.solve(jac[ok], rhs[ok][:, :, None])[:, :, 0]
    if np.any(singular):
        out[singular] = np.einsum("nij,nj->ni", np.linalg.pinv(jac[singular]), rhs[singular])
    return out
