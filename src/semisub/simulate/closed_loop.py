r"""The discrete closed loop of a modal plant, its modal observer and IMSC forces (Section 4.5).

State ``s = [z; ẑ]`` (plant and observer modal coordinates), inputs ``[F; F_e; v]``:

.. math::
   z(k+1) = \Phi z(k) + \Gamma\,(G_a \hat z(k) + Q_v^T F(k)), \qquad
   \hat z(k+1) = \Phi^* \hat z(k) + \Gamma^* (Q_v^T F_e(k) + \mu(w(k) - C^*\hat z(k)))

with the plant exact (``Φ = e^{ΛT}``, Eq. 4.65), the observer per Eq. (4.64) (``Φ* = e^{(Λ+G)T}``
per modal block, or Euler for real modes), ``G_a`` the modal control the applied forces realise
and ``Q_v`` the velocity rows of Q (modal force of a physical force, Eq. 4.11).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components

from ..errors import SimulationError
from ..modal import ModalBasis
from .discrete import DiscreteSystem, euler, zoh


def observer_transition(basis: ModalBasis, g_model: NDArray, g_design: NDArray, dt: float,
                        integrator: str = "exact") -> tuple[NDArray, NDArray]:
    """``(Φ*, Γ*)`` of Eq. (4.64) for the observer: ``ẑ(k+1) = Φ* ẑ(k) + Γ* u(k)``.

    Parameters
    ----------
    basis : ModalBasis
    g_model : (2N, 2N)
        the modal control the observer assumes (``Λ + g_model`` is its matrix).
    g_design : (2N, 2N)
        the IMSC modal gain G, whose blocks define Eq. (4.64)'s modal blocks.
    dt : float [s]
        sampling interval T.
    integrator : {"exact", "euler"}
        ``"exact"``: the zero-order hold of the whole matrix (Eq. 4.65).  ``"euler"``:
        Eq. (4.64a–b) on the blocks of real modes of ``Λ + G`` (a controlled real mode with its
        partner is one block), the exact hold on the complex blocks (Eq. 4.64c–d), and any
        coupling of ``g_model`` outside these blocks entering as an input.
    """
    full = basis.lam + g_model
    if integrator != "euler":
        return zoh(full, dt)
    a = basis.lam + g_design
    n2 = a.shape[0]
    pattern = (np.abs(a) > 0) | (np.abs(a.T) > 0)
    _, labels = connected_components(pattern, directed=False)
    mask = labels[:, None] == labels[None, :]
    blk = np.where(mask, full, 0.0)
    off = full - blk
    phi = np.zeros((n2, n2))
    gam = np.zeros((n2, n2))
    real_cols = {c for m in basis.modes if m.kind == "real" for c in range(m.columns.start, m.columns.stop)}
    for lab in np.unique(labels):
        cols = np.flatnonzero(labels == lab)
        sub = blk[np.ix_(cols, cols)]
        if set(cols) <= real_cols:
            names = [m.label for m in basis.modes if m.columns.start in cols]
            p, g = euler(sub, dt, names)
        else:
            p, g = zoh(sub, dt)
        phi[np.ix_(cols, cols)] = p
        gam[np.ix_(cols, cols)] = g
    return phi + gam @ off, gam


def check_sampling(eigenvalues: list[complex], dt: float) -> None:
    """Refuse a T whose Nyquist frequency π/T is below a controlled or observed eigenvalue."""
    top = max([abs(z) for z in eigenvalues] + [0.0])
    if top * dt >= np.pi:
        raise SimulationError(
            f"time_step = {dt!r} s is not allowed: the Nyquist frequency π/T = "
            f"{np.pi / dt:.4g} rad/s is below the fastest controlled/observed eigenvalue "
            f"({top:.4g} rad/s); use T < {np.pi / top:.4g} s"
        )


def closed_loop_system(basis: ModalBasis, *, g_applied: NDArray, force_gain: NDArray, mu: NDArray,
                       c_star: NDArray, transition: tuple[NDArray, NDArray], dt: float) -> DiscreteSystem:
    """The discrete plant + observer of the module docstring, inputs ``[F; F_e; v]``.

    Parameters
    ----------
    basis : ModalBasis
    g_applied : (2N, 2N)
        modal control the applied forces realise, G_a.
    force_gain : (N, 2N)
        physical force per state x (x = Lᵀx*).
    mu : (2N, ℓ)
        observer gain
    c_star : (ℓ, 2N)
        modal measurement matrix C*.
    transition : (Φ*, Γ*)
        the observer's discrete transition (:func:`observer_transition`).
    dt : float [s]

    Returns
    -------
    DiscreteSystem
        Outputs: ``x*`` (2N), ``x̂*`` (2N), measured w (ℓ), estimated ŵ (ℓ), control force (N).
    """
    n = basis.n_dof
    n2 = 2 * n
    ell = c_star.shape[0]
    q_v = basis.q[:n]  # (N, 2N)
    phi_p, gam_p = zoh(basis.lam, dt)
    phi_o, gam_o = transition
    cs = c_star
    a_d = np.block([[phi_p, gam_p @ g_applied], [gam_o @ mu @ cs, phi_o - gam_o @ mu @ cs]])
    z_n = np.zeros((n2, n))
    b_d = np.block([[gam_p @ q_v.T, z_n, np.zeros((n2, ell))],
                    [z_n, gam_o @ q_v.T, gam_o @ mu]])
    p = basis.p
    force_z = force_gain @ basis.x  # force per modal state ẑ
    zz = np.zeros((n2, n2))
    c_d = np.block([[p, zz], [zz, p], [cs, np.zeros((ell, n2))], [np.zeros((ell, n2)), cs],
                    [np.zeros((n, n2)), force_z]])
    d_d = np.zeros((c_d.shape[0], b_d.shape[1]))
    d_d[2 * n2 : 2 * n2 + ell, 2 * n :] = np.eye(ell)
    return DiscreteSystem(a_d, b_d, c_d, d_d, dt)


def open_loop_system(basis: ModalBasis, c_star: NDArray, dt: float) -> DiscreteSystem:
    """The uncontrolled modal plant: input F (N), outputs ``x*`` (2N) and the clean C*z.

    Parameters
    ----------
    basis : ModalBasis
    c_star : (ℓ, 2N)
        modal measurement matrix.
    dt : float [s]

    Returns
    -------
    DiscreteSystem
    """
    n = basis.n_dof
    phi, gam = zoh(basis.lam, dt)
    c = np.vstack([basis.p, c_star])
    return DiscreteSystem(phi, gam @ basis.q[:n].T, c, np.zeros((c.shape[0], n)), dt)
