r"""A rational model of the sea's wave force: a shaping filter driven by white noise.

The long-crested sea of Eq. (3.15) puts on the rigid DOFs a force whose one-sided cross-spectral
density is fully coherent,

.. math:: S_F(\omega) = X(\omega)\,X(\omega)^H\,S_\eta(\omega),

with X the excitation per unit wave amplitude and S_η the wave spectrum (Eqs. 3.1–3.3).  An
optimal (H2, LQG) controller or an observer that *models* this force needs it as the output of a
finite-dimensional linear system driven by white noise.  The filter here is a bank of M
second-order resonators, one per frequency ω_j spread over the band that holds the force's
energy, each driven by its own unit white noise w_j and made of two identical second-order
sections in series (so that each resonator's skirt falls as ω⁻⁸ and the steep low-frequency
flank of a wind-sea spectrum is not filled in):

.. math::
   \ddot r_j + 2\zeta_j\omega_j\dot r_j + \omega_j^2 r_j = w_j,\quad
   \ddot s_j + 2\zeta_j\omega_j\dot s_j + \omega_j^2 s_j = \omega_j^2 r_j,\qquad
   F = \sum_j g_j\left(\mathrm{Re}\,X(\omega_j)\,s_j + \frac{\mathrm{Im}\,X(\omega_j)}{\omega_j}\,\dot s_j\right)

so that near ω_j the force is X(ω_j) times a narrow-band process (the cross-DOF phase of the
excitation is kept, and with it the coherence).  The half-power bandwidths equal the spacing of
the centres, and the gains g_j² ≥ 0 are the non-negative least-squares fit of the summed auto-spectra
(each DOF scaled by its own variance) to S_F on the sea's frequency grid.  The quality is reported
as each DOF's variance ratio and the R² of its spectral density.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg, optimize

from ..errors import ModelError


@dataclass(frozen=True)
class ShapingFilter:
    """``ṡ = A s + B w``, ``F = C s`` with E[w(t)wᵀ(τ)] = I δ(t − τ) (continuous, unit intensity).

    Attributes
    ----------
    a : (4M, 4M)
    b : (4M, M)
    c : (n, 4M)
    centres : (M,) [rad/s]
        resonator frequencies ω_j
    damping : (M,)
        ζ_j.
    variance_ratio : (n,)
        fitted/true force variance per DOF.
    r2 : (n,)
        R² of each DOF's fitted spectral density on the sea grid.
    """

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    centres: NDArray[np.float64]
    damping: NDArray[np.float64]
    variance_ratio: NDArray[np.float64]
    r2: NDArray[np.float64]

    @property
    def order(self) -> int:
        """Number of states."""
        return self.a.shape[0]

    def driving(self, a: NDArray, b: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """A plant ``ẋ = a x + b f`` with this filter's force added on its first ``n`` inputs (n the
        rows of C: the rigid DOFs for the waves' model, every DOF with the loads'):
        ``(A, B_u, B_w)`` of the state ``[x; s]``, control input f and the filter's white noise w."""
        nx, ns = a.shape[0], self.order
        big = np.zeros((nx + ns, nx + ns))
        big[:nx, :nx] = a
        big[:nx, nx:] = b[:, : self.c.shape[0]] @ self.c
        big[nx:, nx:] = self.a
        b_u = np.vstack([b, np.zeros((ns, b.shape[1]))])
        b_w = np.vstack([np.zeros((nx, self.b.shape[1])), self.b])
        return big, b_u, b_w

    def response(self, omega: NDArray) -> NDArray[np.complex128]:
        """``C (iωI − A)⁻¹ B`` (F, n, M)."""
        eye = np.eye(self.order)
        return np.array([self.c @ linalg.solve(1j * w * eye - self.a, self.b) for w in np.atleast_1d(omega)])

    def density(self, omega: NDArray) -> NDArray[np.complex128]:
        """One-sided cross-spectral density of F (F, n, n): H Hᴴ/π for unit-intensity noise."""
        h = self.response(omega)
        return np.einsum("fim,fjm->fij", h, h.conj()) / np.pi


def _resonator_columns(omega: NDArray, centres: NDArray, zeta: NDArray) -> NDArray:
    """|ω_j²/(ω_j² − ω² + 2iζ_jω_jω)²|²/π on the grid (F, M): w_j → s_j of the two sections."""
    den = centres[None, :] ** 2 - omega[:, None] ** 2 + 2j * zeta[None, :] * centres[None, :] * omega[:, None]
    return centres[None, :] ** 4 / (np.pi * np.abs(den) ** 4)


def fit_shaping_filter(frequencies: NDArray, density: NDArray, excitation: NDArray,
                       resonators: int = 16, floor: float = 1e-3) -> ShapingFilter:
    """Fit the resonator bank of the module docstring to ``S_F = X Xᴴ S_η``.

    Parameters
    ----------
    frequencies : (F,) [rad/s]
        increasing grid of the sea (its components' frequencies).
    density : (F,) [m²·s/rad]
        one-sided wave spectrum S_η on that grid.
    excitation : (F, n) complex
        force per unit wave amplitude on each rigid DOF [N/m, N·m/m].
    resonators : int
        M ≥ 2.
    floor : float
        the resonators span the band where the summed auto-spectra (each DOF scaled
        by its own variance) exceed this fraction of their peak.

    Returns
    -------
    ShapingFilter

    Raises
    ------
    ModelError  a grid that is not increasing, a spectrum without energy, or M < 2.
    """
    w = np.asarray(frequencies, float)
    s_eta = np.asarray(density, float)
    x = np.asarray(excitation, complex)
    if x.ndim == 1:
        x = x[:, None]
    if resonators < 2:
        raise ModelError(f"resonators = {resonators} is not allowed: the shaping filter needs at least 2")
    if w.size < 3 or np.any(np.diff(w) <= 0):
        raise ModelError("the shaping filter needs an increasing frequency grid of at least 3 points")
    auto = np.abs(x) ** 2 * s_eta[:, None]  # (F, n) one-sided auto-spectra
    dw = np.gradient(w)
    var = auto.T @ dw
    if not np.all(var > 0):
        raise ModelError("the wave force has no energy on some DOF: nothing to fit a shaping filter to")
    scaled = (auto / var[None, :]).sum(axis=1)
    # Centres geometrically spaced over the band where the scaled spectrum exceeds
    # ``floor`` times its peak (both flanks, where a lightly damped rigid mode may sit).
    above = np.flatnonzero(scaled >= floor * scaled.max())
    lo, hi = float(w[above[0]]), float(w[above[-1]])
    centres = np.geomspace(lo, hi, resonators) if hi > lo else np.linspace(w[0], w[-1], resonators)
    spacing = np.gradient(centres)
    # half-power bandwidth of |section|⁴ is 2ζω·√(√2 − 1): make it the spacing
    zeta = np.clip(spacing / (2 * centres * np.sqrt(np.sqrt(2) - 1)), 0.005, 0.5)
    xj = np.array([np.interp(centres, w, x[:, i].real) + 1j * np.interp(centres, w, x[:, i].imag)
                   for i in range(x.shape[1])]).T  # (M, n)
    cols = _resonator_columns(w, centres, zeta)  # (F, M)
    # numerator of DOF i near ω: |Re X_j + iω Im X_j/ω_j|² (exact form of the filter's output)
    num = np.abs(xj.real[None, :, :] + 1j * (w[:, None, None] / centres[None, :, None]) * xj.imag[None, :, :]) ** 2
    design = cols[:, :, None] * num / var[None, None, :]  # (F, M, n)
    lhs = np.concatenate([design[:, :, i] * np.sqrt(dw)[:, None] for i in range(x.shape[1])])
    rhs = np.concatenate([auto[:, i] / var[i] * np.sqrt(dw) for i in range(x.shape[1])])
    g2, _ = optimize.nnls(lhs, rhs)
    m = centres.size
    a = np.zeros((4 * m, 4 * m))
    b = np.zeros((4 * m, m))
    c = np.zeros((x.shape[1], 4 * m))
    g = np.sqrt(g2)
    for j in range(m):
        k, wj, zj = 4 * j, centres[j], zeta[j]
        for s0 in (k, k + 2):  # [r, ṙ, s, ṡ]
            a[s0, s0 + 1] = 1.0
            a[s0 + 1, s0] = -wj**2
            a[s0 + 1, s0 + 1] = -2 * zj * wj
        a[k + 3, k] = wj**2
        b[k + 1, j] = 1.0
        c[:, k + 2] = g[j] * xj[j].real
        c[:, k + 3] = g[j] * xj[j].imag / wj
    fitted = np.einsum("fm,fmi->fi", cols, num * g2[None, :, None])
    ratio = (fitted.T @ dw) / var
    r2 = np.array([1 - np.sum((fitted[:, i] - auto[:, i]) ** 2) / np.sum((auto[:, i] - auto[:, i].mean()) ** 2)
                   for i in range(x.shape[1])])
    return ShapingFilter(a, b, c, centres, zeta, ratio, r2)


def fit_line_force_model(frequencies: NDArray, amplitudes: NDArray, resonators: int = 16,
                         floor: float = 1e-3, lowest: float = 0.0) -> ShapingFilter:
    r"""A resonator bank (module docstring) for a force given as independent sinusoids: the loads
    beside the first-order waves (wind turbulence, Newman's slow drift; each sinusoid a real
    amplitude vector a_q at μ_q, one phase common to its DOFs, so a cross-spectrum
    :math:`S(\omega) = \sum_q a_q a_q^T/2\;\delta(\omega - \mu_q)` of any rank).

    The centres are geometrically spaced over the band holding all but ``floor`` of the (each DOF
    scaled by its own variance) variance, each sinusoid is given to the nearest centre in
    log-frequency, and each centre's covariance :math:`C_j = \sum_{q\in j} a_q a_q^T/2` is
    realised exactly by one resonator per principal component of :math:`D^{-1} C_j D^{-1}`
    (D the DOFs' RMS; components below ``floor`` of the band's largest dropped), its output
    :math:`\sqrt{\lambda_k}\,D v_k` times the resonator's unit-variance output: the variance and
    the cross-DOF covariance of every band are the lines', and only how a band's variance spreads
    over its width is the resonators'.

    Parameters
    ----------
    frequencies : (Q,) [rad/s]
        the sinusoids' frequencies (> 0).
    amplitudes : (Q, n)
        their real force amplitudes [N, N·m].
    resonators : int
        M ≥ 1 centres.
    floor : float
        the variance fraction left out of the band and of each band's components.
    lowest : float [rad/s]
        sinusoids below it are left out (quasi-static to the loop: a resonator
        there would put a pole of that slowness into every compensator built on the model); their
        share shows in ``variance_ratio``.

    Returns
    -------
    ShapingFilter
        with ``c`` (n, 4R) for the R ≥ M resonators, ``variance_ratio`` per DOF (fitted over
    the lines') and ``r2`` per DOF: the R² of the fitted variance per band (the filter's density
    integrated between the centres' log-midpoints) against the lines'.

    Raises
    ------
    ModelError  no sinusoid with a positive frequency and variance, or M < 1.
    """
    mu = np.asarray(frequencies, float)
    amp = np.asarray(amplitudes, float).reshape(mu.size, -1)
    if resonators < 1:
        raise ModelError(f"resonators = {resonators} is not allowed: the loads' force model needs at least 1")
    var = np.sum(amp**2, axis=0) / 2  # the lines' own variance, all of it
    keep = (mu > max(lowest, 0.0)) & np.any(amp != 0, axis=1)
    mu, amp = mu[keep], amp[keep]
    if mu.size == 0 or not np.any(amp):
        raise ModelError(f"the loads have no fluctuating force above {lowest:.3g} rad/s: nothing to fit a force model to")
    modelled = np.sum(amp**2, axis=0) / 2
    dofs = modelled > 0
    d = np.where(dofs, np.sqrt(np.where(dofs, modelled, 1.0)), 0.0)
    power = np.sum((amp[:, dofs] / d[dofs]) ** 2, axis=1) / 2  # scaled variance per sinusoid
    order = np.argsort(mu)
    cum = np.cumsum(power[order]) / power.sum()
    lo = float(mu[order][np.searchsorted(cum, 0.5 * floor)])
    hi = float(mu[order][min(np.searchsorted(cum, 1 - 0.5 * floor), mu.size - 1)])
    m = resonators if hi > lo * (1 + 1e-9) else 1
    centres = np.geomspace(lo, hi, m) if m > 1 else np.array([np.sqrt(lo * hi)])
    ratio_step = (hi / lo) ** (1 / (m - 1)) if m > 1 else 1.25
    band = np.argmin(np.abs(np.log(mu)[:, None] - np.log(centres)[None, :]), axis=1)
    # half-power bandwidth of |section|⁴ = 2ζω·√(√2 − 1): the centres' spacing (as for the waves)
    zeta_band = float(np.clip((ratio_step - 1 / ratio_step) / (4 * np.sqrt(np.sqrt(2) - 1)), 0.005, 0.5))
    cols, wj, zj = [], [], []
    n = amp.shape[1]
    for j in range(m):
        a_j = amp[band == j]
        if a_j.size == 0:
            continue
        s_j = (a_j[:, dofs] / d[dofs]).T @ (a_j[:, dofs] / d[dofs]) / 2
        lam, vec = np.linalg.eigh(0.5 * (s_j + s_j.T))
        for k in np.flatnonzero(lam > floor * max(float(lam.max()), 1e-300)):
            col = np.zeros(n)
            col[dofs] = np.sqrt(lam[k]) * d[dofs] * vec[:, k]
            cols.append(col)
            wj.append(centres[j])
            zj.append(zeta_band)
    wj_a, zj_a = np.array(wj), np.array(zj)
    r = wj_a.size
    a = np.zeros((4 * r, 4 * r))
    b = np.zeros((4 * r, r))
    c = np.zeros((n, 4 * r))
    for j in range(r):
        k, w0, z0 = 4 * j, wj_a[j], zj_a[j]
        for s0 in (k, k + 2):  # [r, ṙ, s, ṡ] as in fit_shaping_filter
            a[s0, s0 + 1] = 1.0
            a[s0 + 1, s0] = -w0**2
            a[s0 + 1, s0 + 1] = -2 * z0 * w0
        a[k + 3, k] = w0**2
        b[k + 1, j] = 1.0
        blk = a[k : k + 4, k : k + 4]
        p = linalg.solve_continuous_lyapunov(blk, -np.outer(b[k : k + 4, j], b[k : k + 4, j]))
        c[:, k + 2] = cols[j] / np.sqrt(p[2, 2])  # the output of a unit-variance s_j
    fitted = np.sum(np.array(cols) ** 2, axis=0)  # the resonators independent
    ratio = np.where(var > 0, fitted / np.where(var > 0, var, 1.0), 1.0)
    # R² of the variance per band: the filter's density integrated over each band (log-midpoints)
    edges = np.concatenate([[0.0], np.sqrt(centres[1:] * centres[:-1]), [np.inf]])
    grid = np.geomspace(lo / 20, hi * 20, 4000)
    dens = _resonator_columns(grid, wj_a, zj_a) @ (c[:, 2::4].T ** 2)  # (G, n): one-sided, per rad/s
    dens = np.maximum(dens, 0.0)
    dens *= fitted / np.maximum(np.trapezoid(dens, grid, axis=0), 1e-300)  # the tails outside the grid
    r2 = np.ones(n)
    for i in np.flatnonzero(dofs):
        true = np.array([np.sum(amp[band == j, i] ** 2) / 2 for j in range(m)])
        got = np.array([np.trapezoid(np.where((grid >= edges[j]) & (grid < edges[j + 1]), dens[:, i], 0.0), grid)
                        for j in range(m)])
        ss = np.sum((true - true.mean()) ** 2)
        r2[i] = 1 - np.sum((got - true) ** 2) / ss if ss > 0 else 1.0
    return ShapingFilter(a, b, c, wj_a, zj_a, ratio, r2)


def combined(waves: ShapingFilter, loads: ShapingFilter) -> ShapingFilter:
    """The waves' model (on the first rows of the DOFs: the rigid ones) and the loads' (on every DOF)
    as one filter of independent noises: block-diagonal states, the forces summed."""
    n = max(waves.c.shape[0], loads.c.shape[0])
    nw, nl = waves.order, loads.order
    a = linalg.block_diag(waves.a, loads.a)
    b = linalg.block_diag(waves.b, loads.b)
    c = np.zeros((n, nw + nl))
    c[: waves.c.shape[0], :nw] = waves.c
    c[: loads.c.shape[0], nw:] = loads.c
    return ShapingFilter(a, b, c, np.concatenate([waves.centres, loads.centres]),
                         np.concatenate([waves.damping, loads.damping]), loads.variance_ratio, loads.r2)
    # (the quality fields are the loads' model's; the waves' own are on ``waves``)


def van_loan(a: NDArray, b: NDArray, dt: float) -> tuple[NDArray, NDArray]:
    """``Φ = e^{AT}`` and ``Q_d = ∫₀ᵀ e^{Aτ} B Bᵀ e^{Aᵀτ} dτ`` (Van Loan 1978): the discrete
    equivalent of a continuous system driven by unit-intensity white noise through B."""
    n = a.shape[0]
    big = np.zeros((2 * n, 2 * n))
    big[:n, :n] = -a
    big[:n, n:] = b @ b.T
    big[n:, n:] = a.T
    e = linalg.expm(big * dt)
    phi = e[n:, n:].T
    qd = phi @ e[:n, n:]
    return phi, 0.5 * (qd + qd.T)
