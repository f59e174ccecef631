r"""Discrete-time solution (Section 4.5, Eqs. 4.61–4.65) and a fast LTI simulator.

For a modal block with matrix Λ_r (or Λ*_r = Λ_r + G_r when controlled) and inputs held over
each sampling interval T (zero-order hold):

.. math:: z(k+1) = \Phi z(k) + \Gamma u(k), \qquad \Phi = e^{\Lambda T},\quad
          \Gamma = \int_0^T e^{\Lambda t}\,dt = (\Phi - I)\Lambda^{-1}     \qquad (4.64c–d, 4.65)

computed through the exponential of ``[[Λ, I], [0, 0]] T`` so that a singular Λ (the unmoored
surge's zero eigenvalue) needs no inverse.  The dissertation's Euler form for real modes,
``z(k+1) = (1 + λT) z(k) + T u(k)`` (Eqs. 4.64a–b), is available and refused when it would be
unstable or marginal for a decaying mode (``|1 + λT| ≥ 1`` with λ ≠ 0; λ = 0 is exact).

:func:`simulate_lti` runs ``s(k+1) = A_d s(k) + B_d u(k)`` with known inputs by diagonalising
``A_d = V D V⁻¹``: the modal coordinates ``η = V⁻¹ s`` are independent first-order recursions
``η_j(k+1) = d_j η_j(k) + (V⁻¹B_d u)_j(k)``, each run by ``scipy.signal.lfilter`` over the whole
record (compiled code, no Python loop over time).  Complex-conjugate pairs are run once.  One
step of iterative refinement follows: the residual ``r(k) = A s(k) + B u(k) − s(k+1)`` of the
computed record (one matrix product over all k) drives the correction ``δ(k+1) = A δ(k) + r(k)``,
solved the same way; this removes the ~cond(V)·ε error of the eigenvector transformation and
makes the result agree with the plain recursion (``scipy.signal.dlsim``) to ~1e-13.  When V is
ill-conditioned the simulator falls back to the plain recursion.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import linalg, signal

from ..dynamics.lti import DiscreteSystem, check_time_step, zoh  # noqa: F401  (zoh: Eq. 4.65)
from ..errors import SimulationError

EIGENVECTOR_CONDITION_LIMIT = 1e8


def euler(a: NDArray, t: float, labels: list[str] | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(I + aT, T I)``: Eqs. (4.64a–b) for a block of real modes.

    Parameters
    ----------
    a : (n, n)
        the block's matrix (Λ_r + G_r).
    t : float [s]
        sampling interval T.
    labels : list of str or None
        the modes, for the message.

    Returns
    -------
    (Φ, Γ)

    Raises
    ------
    SimulationError
        If an eigenvalue λ ≠ 0 of ``a`` has ``|1 + λT| ≥ 1``.
    """
    tt = check_time_step(t)
    n = a.shape[0]
    phi = np.eye(n) + tt * a
    for lam in linalg.eigvals(a):
        if abs(lam) > 1e-14 and abs(1 + lam * tt) >= 1.0:
            name = f" ({', '.join(labels)})" if labels else ""
            raise SimulationError(
                f"time_step = {tt!r} s is not allowed with integrator = 'euler'{name}: "
                f"|1 + λT| = {abs(1 + lam * tt):.6g} >= 1 for λ = {lam.real:.6g}{lam.imag:+.6g}i "
                f"(need T < {2 * -lam.real / abs(lam) ** 2:.6g} s, or integrator = 'exact')"
            )
    return phi, tt * np.eye(n)


def _loop(a: NDArray, bu: NDArray, s0: NDArray) -> NDArray:
    steps = bu.shape[1]
    out = np.empty((a.shape[0], steps))
    s = s0.astype(float).copy()
    for k in range(steps):
        out[:, k] = s
        s = a @ s + bu[:, k]
    return out


def _modal_states(w: NDArray, v: NDArray, vinv_all: NDArray, bu: NDArray, s0: NDArray) -> NDArray:
    n = w.size
    # One representative per conjugate pair: s = Σ_real v_j η_j + Σ_pairs 2 Re(v_j η_j).
    rep = [j for j in range(n) if w[j].imag >= 0]
    weight = np.where(w[rep].imag > 0, 2.0, 1.0)
    vinv = vinv_all[rep]
    # Real GEMMs on the split parts: a complex × real product would cast bu to complex.
    eta_in = (vinv.real @ bu) + 1j * (vinv.imag @ bu)
    eta0 = vinv @ s0
    eta = np.empty((len(rep), bu.shape[1]), dtype=complex)
    for k, j in enumerate(rep):
        # η(k) = d η(k−1) + b(k−1): lfilter with b = [0, 1], a = [1, −d]; zi = η(0).
        eta[k], _ = signal.lfilter([0.0, 1.0], [1.0, -w[j]], eta_in[k], zi=np.array([eta0[k]]))
    vw = v[:, rep] * weight[None, :]
    return vw.real @ eta.real - vw.imag @ eta.imag


def simulate_lti(sys: DiscreteSystem, u: NDArray, s0: NDArray | None = None,
                 method: str = "modal") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Run the discrete system over the input record ``u`` (m × K).

    Returns ``(states (n × K), outputs (p × K))`` with ``states[:, 0] = s0``.
    ``method = "modal"`` diagonalises and refines (see module docstring), ``"loop"`` is the
    plain recursion.

    Parameters
    ----------
    sys : DiscreteSystem
    u : (m, K)
        input record.
    s0 : (n,) or None
        initial state (zero).
    method : {"modal", "loop"}

    Returns
    -------
    states : (n, K)
    outputs : (p, K)
    """
    n = sys.a.shape[0]
    s0 = np.zeros(n) if s0 is None else np.asarray(s0, float)
    bu = sys.b @ u
    if method not in ("modal", "loop"):
        raise SimulationError(f"simulate method = {method!r} is not allowed: use 'modal' or 'loop'")
    if method == "modal":
        w, v = linalg.eig(sys.a)
        if np.linalg.cond(v) > EIGENVECTOR_CONDITION_LIMIT:
            method = "loop"
    if method == "loop":
        states = _loop(sys.a, bu, s0)
    else:
        vinv = np.linalg.inv(v)
        states = _modal_states(w, v, vinv, bu, s0)
        resid = np.zeros_like(states)
        resid[:, :-1] = sys.a @ states[:, :-1] + bu[:, :-1] - states[:, 1:]
        states = states + _modal_states(w, v, vinv, resid, np.zeros(n))
        states[:, 0] = s0
    outputs = sys.c @ states + sys.d @ u
    return states, outputs
