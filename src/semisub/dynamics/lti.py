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
        one Schur form of ``a`` balanced (:func:`loop_form`: a triangular solve per frequency, not a
        factorisation; the balancing keeps the digits of a loop whose states span many decades)."""
        form = loop_form(self.a)
        omega = np.atleast_1d(np.asarray(omega, float))
        ub = np.broadcast_to(form.u.conj().T @ form.inputs(self.b), (omega.size,) + self.b.shape)  # a view
        return form.outputs(self.c) @ form.u @ form.resolve(np.exp(1j * omega * self.dt), ub) + self.d


@dataclass(frozen=True)
class LoopForm:
    """One real Schur form of a discrete loop's balanced state matrix,
    ``D⁻¹ A D = Z T Zᵀ`` with ``D = diag(scale)`` (:func:`scipy.linalg.matrix_balance`), its stable
    eigenvalues (``|z| < 1 − tol``) first, and the complex Schur form ``D⁻¹ A D = U T_c Uᴴ`` made
    from it (:func:`scipy.linalg.rsf2csf`): what the wave response
    (:func:`semisub.simulate.frequency.sinusoid_response`), the noise covariance
    (:func:`semisub.simulate.frequency.noise_covariance`) and :meth:`DiscreteSystem.frequency_response`
    of the loop need, from one O(n³) decomposition.

    The balancing is what makes them accurate: a truth loop's states span metres, radians,
    radiation states and controller states whose entries differ by ten decades (‖A‖ ≈ 4e5 where the
    balanced matrix has 26), and the Lyapunov solution of a loop with a lightly damped mode
    (|z| = 1 − 2e-6) lost up to all its digits without it (issue 40: a reported noise variance of the
    whole-sea IMSC's loop off by a factor 1e4; with it, every solver agrees to 1e-8)."""

    t: NDArray
    z: NDArray
    stable: int
    """k: the leading k × k block of ``t`` holds the stable eigenvalues."""
    t_complex: NDArray
    u: NDArray
    tol: float
    scale: NDArray
    """The diagonal of D: ``b`` enters the form as ``D⁻¹ b``, ``c`` as ``c D``."""

    @property
    def eigenvalues(self) -> NDArray[np.complex128]:
        """The eigenvalues of A (the diagonal of the complex Schur form)."""
        return np.diag(self.t_complex).copy()

    def inputs(self, b: NDArray) -> NDArray:
        """``D⁻¹ b``: an input matrix in the balanced coordinates."""
        return np.asarray(b) / self.scale[:, None]

    def outputs(self, c: NDArray) -> NDArray:
        """``c D``: an output matrix in the balanced coordinates."""
        return np.asarray(c) * self.scale[None, :]

    def resolve(self, z: NDArray, rhs: NDArray) -> NDArray[np.complex128]:
        """``(z_k I − T_c)⁻¹ rhs_k`` for each ``z_k`` (K,), ``rhs`` (K, n, m): one triangular solve per
        z, the shifted matrix made once and its diagonal set per z."""
        n = self.t_complex.shape[0]
        shifted = -self.t_complex
        diag, where = np.diag(self.t_complex).copy(), np.diag_indices(n)
        out = np.empty((len(z), n, rhs.shape[2]), complex)
        for k, zk in enumerate(z):
            shifted[where] = zk - diag
            out[k] = linalg.solve_triangular(shifted, rhs[k], check_finite=False)
        return out


def loop_form(a: NDArray, tol: float = 1e-9) -> LoopForm:
    """The :class:`LoopForm` of ``a``: eigenvalues with ``|z| > 1 − tol`` count as marginal and are
    ordered last."""
    limit = (1.0 - tol) ** 2
    ab, scale = linalg.matrix_balance(np.asarray(a, float), permute=False, separate=True)
    t, z, k = linalg.schur(ab, output="real", sort=lambda re, im: re * re + im * im < limit)
    tc, u = linalg.rsf2csf(t, z)
    return LoopForm(t, z, int(k), tc, u, tol, np.asarray(scale[0], float))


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
