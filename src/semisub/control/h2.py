r"""Discrete LQG pieces: the optimal regulator, the predictor Kalman filter and their compensator.

For a plant sampled at T with zero-order hold,

.. math::
   s(k+1) = \Phi s(k) + \Gamma u(k) + w_d(k),\quad y(k) = C s(k) + v(k),\quad
   E[w_d w_d^T] = Q_d,\ E[v v^T] = V,

the H2-optimal strictly proper controller (the measurement of step k acts from step k + 1, as
every controller of this package does) is the certainty-equivalent combination of

* the regulator ``u = −K ŝ`` minimising ``E[zᵀQ_z z + uᵀR u]`` with ``z = C_z s``:
  ``K = (R + ΓᵀPΓ)⁻¹ΓᵀPΦ``, P from the discrete algebraic Riccati equation;
* the predictor Kalman filter ``ŝ(k+1) = Φŝ + Γu + L(y − Cŝ)``,
  ``L = ΦΣCᵀ(CΣCᵀ + V)⁻¹``, Σ from the dual Riccati equation

(Kwakernaak & Sivan 1972, Ch. 6; Åström & Wittenmark 1997, Ch. 11).  With a disturbance model
that is a shaping filter of the sea's force (:mod:`semisub.sea.shaping`) inside Φ, the
compensator is the best any linear controller can do for that weighting: the bound the
modal-space controllers are measured against.

States that influence nothing (a zero column in A and in every output: the position of an
unmoored DOF, which velocity sensors cannot see and no stiffness feeds back) are removed before
either Riccati equation is solved, since neither is then solvable with them in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..dynamics.lti import DiscreteSystem, zoh
from ..errors import DesignError
from ..sea.shaping import van_loan


def inert_states(a: NDArray, *outputs: NDArray) -> list[int]:
    """States with a zero column in ``a`` and in each output matrix (they drive nothing)."""
    scale = max(float(np.abs(a).max()), 1e-300)
    out = []
    for j in range(a.shape[0]):
        if np.all(np.abs(a[:, j]) <= 1e-14 * scale) and all(np.all(c[:, j] == 0) for c in outputs):
            out.append(j)
    return out


def _detectable(phi: NDArray, q: NDArray, tol: float = 1e-9) -> NDArray:
    """``q`` with a weight of 1e-9 of its largest along each marginal mode of Φ it does not see.

    A mode on the unit circle that the weighting ignores (an unmoored DOF's velocity at zero
    frequency, where radiation damping vanishes) leaves the regulator's Riccati equation without
    a stabilising solution; the added weight along that mode's shape alone makes it solvable and
    changes nothing else."""
    z, v = linalg.eig(phi)
    scale = max(float(np.abs(np.diag(q)).max()), 1e-300)
    out = q.copy()
    for k in np.flatnonzero(np.abs(z) > 1 - tol):
        u = np.real(v[:, k]) if np.linalg.norm(np.real(v[:, k])) > 1e-12 else np.imag(v[:, k])
        u = u / np.linalg.norm(u)
        if float(u @ q @ u) <= 1e-9 * scale:
            out += 1e-9 * scale * np.outer(u, u) / max(float(np.max(np.abs(u))) ** 2, 1e-300)
    return 0.5 * (out + out.T)


def _dare(phi: NDArray, g: NDArray, q: NDArray, r: NDArray, what: str) -> NDArray:
    try:
        p = linalg.solve_discrete_are(phi, g, q, r)
    except (linalg.LinAlgError, ValueError) as exc:
        raise DesignError(f"the {what} Riccati equation has no stabilising solution ({exc})") from None
    return 0.5 * (p + p.T)


def lqr_gain(phi: NDArray, gam: NDArray, q: NDArray, r: NDArray) -> NDArray:
    """``K`` of ``u = −K s`` for the discrete regulator (module docstring)."""
    p = _dare(phi, gam, q, r, "regulator")
    return linalg.solve(r + gam.T @ p @ gam, gam.T @ p @ phi, assume_a="pos")


def kalman_predictor_gain(phi: NDArray, c: NDArray, qd: NDArray, v: NDArray,
                          unseen: NDArray | None = None) -> NDArray:
    """``L`` of the predictor ``ŝ(k+1) = Φŝ + Γu + L(y − Cŝ)`` (module docstring).

    ``unseen`` (k × n): states the sensors cannot see that have an eigenvalue 1 of Φ (an unmoored
    DOF's position under velocity sensors), which leave the Riccati equation without a solution.
    Each gets a virtual sensor with 1e6 × the largest noise variance; its gain column is dropped,
    so that position stays as unobserved as it physically is.
    """
    n, ell = phi.shape[0], c.shape[0]
    if unseen is not None and len(unseen):
        big = 1e6 * max(float(np.abs(np.diag(v)).max()), 1e-30)
        c = np.vstack([c, unseen])
        v = linalg.block_diag(v, big * np.eye(len(unseen)))
    qd = 0.5 * (qd + qd.T) + 1e-12 * max(float(np.abs(qd).max()), 1e-300) * np.eye(n)
    sig = _dare(phi.T, c.T, qd, v, "Kalman filter")
    return (phi @ sig @ c.T @ linalg.inv(c @ sig @ c.T + v))[:, :ell]


def compensator(phi: NDArray, gam: NDArray, c: NDArray, k_gain: NDArray, l_gain: NDArray,
                dt: float) -> DiscreteSystem:
    """``ŝ(k+1) = (Φ − ΓK − LC)ŝ + L y``, ``u = −K ŝ``: inputs y, outputs u."""
    return DiscreteSystem(phi - gam @ k_gain - l_gain @ c, l_gain, -k_gain,
                          np.zeros((k_gain.shape[0], c.shape[0])), dt)


@dataclass(frozen=True)
class H2Problem:
    """A continuous plant with a white-noise disturbance, sampled measurements and a weighting.

    ``ṡ = A s + B_u u + B_w w`` (E[w wᵀ] = I δ), ``y(k) = C_y s(k) + v(k)`` (E[v vᵀ] = V),
    cost ``E[zᵀQ_z z + uᵀR u]`` with ``z = C_z s``.
    """

    a: NDArray
    b_u: NDArray
    b_w: NDArray
    c_y: NDArray
    v: NDArray
    c_z: NDArray
    q_z: NDArray
    r: NDArray


class H2Synthesis:
    """The discrete H2-optimal compensators of one problem over a scale of its control weight
    (``R → scale · R``): the sampling, the process noise, the weighting and the Kalman predictor do
    not depend on R and are made once; each :meth:`controller` solves the regulator's Riccati
    equation alone (half the work of :func:`h2_controller`, the same numbers).

    Parameters
    ----------
    p : H2Problem
    dt : float
        [s] The sampling interval T.
    """

    def __init__(self, p: H2Problem, dt: float) -> None:
        n = p.a.shape[0]
        drop = inert_states(p.a, p.c_y, p.c_z)
        keep = [j for j in range(n) if j not in drop]
        # Measurements scaled by √diag V before the Kalman filter's Riccati equation (and, in
        # controller, the inputs by √diag R before the regulator's; the weights and forces span
        # twenty decades).
        sy = np.sqrt(np.diag(p.v))
        a = p.a[np.ix_(keep, keep)]
        cy = p.c_y[:, keep] / sy[:, None]
        cz = p.c_z[:, keep]
        self.p, self.dt = p, dt
        self.phi, self.gam = zoh(a, dt)
        self.b_u = p.b_u[keep]
        _, qd = van_loan(a, p.b_w[keep], dt)
        q = cz.T @ p.q_z @ cz * dt
        self.q = _detectable(self.phi, 0.5 * (q + q.T))
        self.c_y = cy * sy[:, None]
        self.ell = kalman_predictor_gain(self.phi, cy, qd, (p.v / sy[:, None] / sy[None, :])) / sy[None, :]

    def controller(self, scale: float = 1.0) -> DiscreteSystem:
        """The compensator at control weight ``scale`` × R (inputs y, outputs u); its state is that
        of the kept states."""
        r = self.p.r * scale
        su = 1.0 / np.sqrt(np.diag(r))
        gu = self.gam @ (self.b_u * su[None, :])
        k = lqr_gain(self.phi, gu, self.q, (su[:, None] * r * su[None, :]) * self.dt)
        # back to physical inputs
        return compensator(self.phi, gu / su[None, :], self.c_y, k * su[:, None], self.ell, self.dt)


def h2_controller(p: H2Problem, dt: float) -> DiscreteSystem:
    """The discrete H2-optimal compensator of ``p`` at T = ``dt`` (module docstring).

    The weights are applied per unit time (Q_z T, R T); the process noise is the Van Loan
    discretisation of B_w; inert states are removed and given zero gain.

    Returns
    -------
    DiscreteSystem
        inputs y (measurements), outputs u; its state is that of the kept states.
    """
    return H2Synthesis(p, dt).controller()
