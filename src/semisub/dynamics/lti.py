"""A discrete-time LTI system, the container every discrete stage passes on, and the exact
zero-order-hold discretisation of Eq. (4.65) every stage shares."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..errors import SimulationError


@dataclass(frozen=True)
class DiscreteSystem:
    """``s(k+1) = a s(k) + b u(k)``, ``y(k) = c s(k) + d u(k)``."""

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    d: NDArray[np.float64]
    dt: float

    def frequency_response(self, omega: NDArray) -> NDArray[np.complex128]:
        """``H(e^{iωT}) = c (zI − a)⁻¹ b + d`` at each ω [rad/s]: (len(ω), outputs, inputs), through
        one complex Schur form of ``a`` balanced (a triangular solve per frequency, not a
        factorisation; the balancing keeps the digits of a loop whose states span many decades)."""
        ab, (scale, _) = linalg.matrix_balance(np.asarray(self.a, float), permute=False, separate=True)
        t, u = linalg.schur(ab.astype(complex), output="complex")
        ub, cu = u.conj().T @ (self.b / scale[:, None]), (self.c * scale[None, :]) @ u
        shifted, diag, where = -t, np.diag(t).copy(), np.diag_indices(t.shape[0])
        out = []
        for w in np.atleast_1d(np.asarray(omega, float)):
            shifted[where] = np.exp(1j * w * self.dt) - diag
            out.append(cu @ linalg.solve_triangular(shifted, ub, check_finite=False) + self.d)
        return np.array(out).reshape(-1, self.c.shape[0], self.b.shape[1])


def check_time_step(t: float) -> float:
    """Validate the sampling interval T [s]."""
    if not np.isfinite(t) or t <= 0:
        raise SimulationError(f"time_step = {t!r} is not allowed: must be > 0 s")
    return float(t)


def zoh(a: NDArray, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(Φ, Γ)`` of Eq. (4.65): exact zero-order hold of ``ż = a z + u`` over T."""
    n = a.shape[0]
    aug = np.zeros((2 * n, 2 * n))
    aug[:n, :n] = a
    aug[:n, n:] = np.eye(n)
    e = linalg.expm(aug * check_time_step(t))
    return e[:n, :n], e[:n, n:]
