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
    a : (4M, 4M); b : (4M, M); c : (n, 4M)
    centres : (M,) [rad/s]  resonator frequencies ω_j; damping : (M,)  ζ_j.
    variance_ratio : (n,)  fitted/true force variance per DOF.
    r2 : (n,)  R² of each DOF's fitted spectral density on the sea grid.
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

    def driving(self, a: NDArray, b: NDArray, n_rigid: int) -> tuple[NDArray, NDArray, NDArray]:
        """A plant ``ẋ = a x + b f`` with this filter's force added on its first ``n_rigid`` inputs:
        ``(A, B_u, B_w)`` of the state ``[x; s]``, control input f and the filter's white noise w."""
        nx, ns = a.shape[0], self.order
        big = np.zeros((nx + ns, nx + ns))
        big[:nx, :nx] = a
        big[:nx, nx:] = b[:, :n_rigid] @ self.c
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
    frequencies : (F,) [rad/s]  increasing grid of the sea (its components' frequencies).
    density : (F,) [m²·s/rad]  one-sided wave spectrum S_η on that grid.
    excitation : (F, n) complex  force per unit wave amplitude on each rigid DOF [N/m, N·m/m].
    resonators : int  M ≥ 2.
    floor : float  the resonators span the band where the summed auto-spectra (each DOF scaled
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
