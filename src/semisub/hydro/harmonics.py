r"""The quadratic drag's higher harmonics in the frequency domain: what no linearisation has.

The stochastic linearisation of :mod:`semisub.hydro.morison` keeps the part of a drag force
``f(v) = c |v| v`` that is linear in the Gaussian relative velocity v.  What it leaves out is
uncorrelated with v at every time lag, and for a lightly damped mode that a controller suppresses
(the tower's, under the H2 bound) it can be what remains: ``|v| v`` of waves at 0.5–1 rad/s has
lines at two and three times those frequencies.

**The Wiener–Hermite (chaos) expansion.**  Whitened, ``v = μ + L z`` with z standard normal
(``Σ = L Lᵀ`` the velocity's covariance, μ a current's mean), a force expands in orthogonal
Hermite terms, ``f = Σ_n (1/n!) Σ E[∂ⁿf/∂z_i…] :z_i…:`` (Wick products; Gaussian integration by
parts gives ``E[∂ⁿf] = E[f He_{i…}(z)]``).  The first term is the linearisation; this module adds

.. math:: f_2 = \tfrac12 E[f\,(z_i z_j − δ_{ij})]\,:z_i z_j:, \qquad
          f_3 = \tfrac16 E[f\,(z_i z_j z_k − δ_{ij} z_k − δ_{ik} z_j − δ_{jk} z_i)]\,:z_i z_j z_k:

(f₂ is zero without a mean; for one direction and no mean ``f₃ = (√(2/π)/3) c σ² He₃(z)``, whose
variance ``4/(3π) c² σ⁴`` is 93 % of the residual's ``(3 − 8/π) c² σ⁴``).  The expectations are
Gauss–Hermite quadratures (the integrands are smooth enough: ``|v| v`` is C¹).  The fifth order
and up of the one-directional elements without a mean (ends, ``B_q``) is added in closed form
(:func:`one_directional_tail`); for strips and pairs with a strip it is left out.

**In a sea of sinusoids.**  With ``z(t) = Σ_m Re(Z_m e^{iθ_m})`` over the sea's components
(coarse-grained to ``components`` groups, a quadrature of the spectra's convolutions), the Gaussian
spectrum of a Wick product of three is ``3! Σ A A* (S * S * S)``: each ordered triple of signed
components (``½Z e^{iθ}`` or ``½Z* e^{−iθ}``) gives a line at ``Ω = ±ω₁ ± ω₂ ± ω₃`` of power
``3! |A·Y₁Y₂Y₃|²`` (of two, ``2! |A·Y₁Y₂|²``).  These are the Gaussian limit's weights, which the
literal sum of a few fixed sinusoids falls short of by O(1/components).  Summed over every
strip, end and the platform's own quadratic drag (each mapped onto the rigid DOFs), the lines are
binned by frequency into the force's cross-power ``S_b`` (nr × nr, variance per bin), which
:meth:`semisub.experiment.Experiment.drag_harmonics` puts through the loop.  Beyond the text.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .morison import MorisonModel

_GH_N = 40
_X, _W = np.polynomial.hermite_e.hermegauss(_GH_N)
_W = _W / _W.sum()
# the 2-D standard-normal quadrature: points (P, 2), weights (P,)
_Z = np.stack(np.meshgrid(_X, _X, indexing="ij"), axis=-1).reshape(-1, 2)
_WZ = np.outer(_W, _W).ravel()
_E2 = np.eye(2)


@dataclass(frozen=True)
class DragElements:
    """Every quadratic-drag element of a hull as a 2-vector velocity (one-directional ones have a
    zero second component): per element its velocity per unit amplitude at each frequency
    (C, L, 2) complex, its mean (L, 2), its drag constant c (L,) of ``c |v| v``, its map onto the
    kept rigid DOFs (L, nr, 2) and whether it is one-directional by construction (L,) bool (an end
    or the platform's own drag; a strip is not)."""

    velocity: NDArray
    mean: NDArray
    coefficient: NDArray
    force_map: NDArray
    one_directional: NDArray


def drag_elements(model: MorisonModel, omega: NDArray, rigid_velocity: NDArray, idx: list[int]) -> DragElements:
    """The strips (across their axis), the ends (along their normal) and the platform's own quadratic
    drag (each DOF with a column of ``B_q``) of ``model``, their relative velocities for the platform's
    rigid velocity ``rigid_velocity`` (C, 6) per unit amplitude at ``omega`` [rad/s]."""
    st = model.strips
    w = np.atleast_1d(np.asarray(omega, float))
    vel = np.asarray(rigid_velocity, complex).reshape(w.size, 6)
    across, along = model.relative_velocity(w, vel)
    mu_s, mu_e = model.current_velocity()
    sm, em = model._drag_maps
    parts_v, parts_mu, parts_c, parts_m, parts_1 = [], [], [], [], []
    if across.shape[1]:
        parts_1.append(np.zeros(across.shape[1], bool))
        parts_v.append(across)
        parts_mu.append(mu_s)
        parts_c.append(0.5 * model.rho * st.drag * st.diameter * st.length)
        parts_m.append(np.swapaxes(sm[:, :, idx], 1, 2))                       # (S, nr, 2)
    if along.shape[1]:
        e = along.shape[1]
        parts_1.append(np.ones(e, bool))
        parts_v.append(np.stack([along, np.zeros_like(along)], axis=-1))
        parts_mu.append(np.stack([mu_e, np.zeros(e)], axis=-1))
        parts_c.append(0.5 * model.rho * st.end_drag * st.end_area)
        parts_m.append(np.stack([em[:, idx], np.zeros((e, len(idx)))], axis=-1))
    bq = model.quadratic
    cols = [j for j in idx if np.any(bq[:, j])]
    if cols:  # −B_q[:, j] |ẋ_j| ẋ_j on the platform's own velocity
        v = vel[:, cols]
        parts_1.append(np.ones(len(cols), bool))
        parts_v.append(np.stack([v, np.zeros_like(v)], axis=-1))
        parts_mu.append(np.zeros((len(cols), 2)))
        parts_c.append(np.ones(len(cols)))
        parts_m.append(np.stack([-bq[np.ix_(idx, cols)].T, np.zeros((len(cols), len(idx)))], axis=-1))
    if not parts_v:
        nr = len(idx)
        return DragElements(np.zeros((w.size, 0, 2), complex), np.zeros((0, 2)), np.zeros(0), np.zeros((0, nr, 2)),
                            np.zeros(0, bool))
    return DragElements(np.concatenate(parts_v, axis=1), np.concatenate(parts_mu), np.concatenate(parts_c),
                        np.concatenate(parts_m), np.concatenate(parts_1))


def chaos_coefficients(cov: NDArray, mean: NDArray, c: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """For elements of velocity covariance ``cov`` (L, 2, 2) and mean ``mean`` (L, 2), the whitening
    ``W`` (L, 2, 2) (``z = W (v − μ)``, zero rows for a degenerate direction) and the second- and
    third-order Hermite coefficients of ``c |v| v`` (module docstring): A₂ (L, 2, 2, 2) ``[p, i, j]``
    and A₃ (L, 2, 2, 2, 2) ``[p, i, j, k]``."""
    cov = 0.5 * (cov + np.swapaxes(cov, 1, 2))
    lam, q = np.linalg.eigh(cov)
    big = lam > 1e-12 * np.maximum(lam.max(axis=1, keepdims=True), 1e-300)
    s = np.sqrt(np.where(big, lam, 0.0))
    ell = q * s[:, None, :]                                                    # v − μ = L z
    w = np.swapaxes(q, 1, 2) * np.divide(1.0, s, out=np.zeros_like(s), where=big)[:, :, None]
    v = mean[:, None, :] + np.einsum("lij,pj->lpi", ell, _Z)                   # (L, P, 2)
    f = c[:, None, None] * np.linalg.norm(v, axis=2, keepdims=True) * v        # (L, P, 2)
    z = _Z
    he2 = z[:, :, None] * z[:, None, :] - _E2[None]                            # (P, 2, 2)
    zzz = z[:, :, None, None] * z[:, None, :, None] * z[:, None, None, :]
    he3 = zzz - (_E2[None, :, :, None] * z[:, None, None, :] + _E2[None, :, None, :] * z[:, None, :, None]
                 + _E2[None, None, :, :] * z[:, :, None, None])
    a2 = 0.5 * np.einsum("p,lpa,pij->laij", _WZ, f, he2)
    a3 = np.einsum("p,lpa,pijk->laijk", _WZ, f, he3) / 6.0
    return w, a2, a3


def coarse_sea(omega: NDArray, amps: NDArray, groups: int) -> tuple[NDArray, NDArray, NDArray]:
    """The sea's components in ``groups`` contiguous groups of equal count: each group's
    amplitude-weighted frequency, its amplitude ``√Σa²`` (the same variance) and the index of its
    component nearest that frequency (whose phasors stand for the group's)."""
    omega, amps = np.asarray(omega, float), np.asarray(amps, float)
    on = np.flatnonzero(amps > 0)
    if on.size <= groups:
        return omega[on], amps[on], on
    w_out, a_out, i_out = [], [], []
    for part in np.array_split(on, groups):
        a2 = amps[part] ** 2
        wm = float(np.sum(a2 * omega[part]) / np.sum(a2))
        w_out.append(wm), a_out.append(float(np.sqrt(a2.sum())))
        i_out.append(int(part[np.argmin(np.abs(omega[part] - wm))]))
    return np.array(w_out), np.array(a_out), np.array(i_out)


@dataclass(frozen=True)
class HarmonicForce:
    """The drag's force lines beyond its linearisation on the kept rigid DOFs (the second and third
    orders, and the one-directional elements' fifth and up), binned: the bins'
    frequencies (B,) [rad/s] and cross-powers (B, nr, nr) complex (variance per bin) [N², N²·m, N²·m²]."""

    frequency: NDArray
    power: NDArray

    @property
    def variance(self) -> NDArray:
        """(nr,) the force's variance on each kept rigid DOF."""
        return np.real(np.einsum("bii->i", self.power)) if self.power.size else np.zeros(self.power.shape[1:2])


def harmonic_force(model: MorisonModel, omega: NDArray, amps: NDArray, rigid_velocity: NDArray, idx: list[int], *,
                   components: int = 48, resolution: float = 0.005) -> HarmonicForce:
    """The second- and third-order (Wiener–Hermite) part of ``model``'s quadratic drag, and the
    fifth order and up of its one-directional elements (:func:`one_directional_tail`), on the kept
    rigid DOFs ``idx`` in the sea of component amplitudes ``amps`` [m] at ``omega`` [rad/s], the
    platform moving with ``rigid_velocity`` (C, 6) per unit amplitude (module docstring): the sea
    coarse-grained to ``components`` groups, the lines binned to ``resolution`` [rad/s]."""
    omega, amps = np.asarray(omega, float), np.asarray(amps, float)
    vel = np.asarray(rigid_velocity, complex).reshape(omega.size, 6)
    nr = len(idx)
    el = drag_elements(model, omega, vel, idx)
    if not el.coefficient.size or not np.any(amps > 0):
        return HarmonicForce(np.zeros(0), np.zeros((0, nr, nr), complex))
    # the covariance from every component, the lines from the coarse groups
    cov = np.einsum("c,cli,clj->lij", 0.5 * amps**2, el.velocity, el.velocity.conj()).real
    w_white, a2, a3 = chaos_coefficients(cov, el.mean, el.coefficient)
    a2m = np.einsum("lap,lpij->laij", el.force_map, a2)                        # (L, nr, 2, 2)
    a3m = np.einsum("lap,lpijk->laijk", el.force_map, a3)                      # (L, nr, 2, 2, 2)
    wg, ag, ig = coarse_sea(omega, amps, components)
    zc = np.einsum("lij,mlj->mli", w_white, el.velocity[ig]) * ag[:, None, None]   # (M, L, 2)
    m = wg.size
    y = np.concatenate([0.5 * zc, 0.5 * zc.conj()], axis=0)                    # (2M, L, 2): +, − entries
    freq = np.concatenate([wg, -wg])
    comp = np.concatenate([np.arange(m), np.arange(m)])
    sign = np.concatenate([np.ones(m), -np.ones(m)])
    lines_w, lines_g, lines_p = [], [], []
    two_m = 2 * m
    for e1 in range(two_m):
        rest = np.arange(e1, two_m)
        # the pairs (e1 ≤ e2): the second order, 2! per ordering
        g2 = np.einsum("laij,li,elj->ea", a2m, y[e1], y[rest])                 # (n, nr)
        om2 = freq[e1] + freq[rest]
        keep = om2 > 0.5 * resolution
        lines_w.append(om2[keep]), lines_g.append(g2[keep])
        lines_p.append(2.0 * np.where(rest == e1, 1.0, 2.0)[keep])
        # the triples (e1 ≤ e2 ≤ e3): the third order, 3! per ordering
        q = np.einsum("laijk,li,elj->eakl", a3m, y[e1], y[rest])               # (n2, nr, 2, L)
        yr = y[rest]                                                           # (n3, L, 2)
        g3 = (q.reshape(rest.size * nr, -1) @ np.swapaxes(yr, 1, 2).reshape(rest.size, -1).T)  # (n2·nr, n3)
        g3 = np.swapaxes(g3.reshape(rest.size, nr, rest.size), 1, 2)           # (n2, n3, nr)
        i2, i3 = np.triu_indices(rest.size)
        e2, e3 = rest[i2], rest[i3]
        orderings = np.where((e1 == e2) & (e2 == e3), 1.0, np.where((e1 == e2) | (e2 == e3), 3.0, 6.0))
        om3 = freq[e1] + freq[e2] + freq[e3]
        keep = om3 > 0.5 * resolution
        lines_w.append(om3[keep]), lines_g.append(g3[i2, i3][keep]), lines_p.append(6.0 * orderings[keep])
    w_all, g_all, p_all = np.concatenate(lines_w), np.concatenate(lines_g), np.concatenate(lines_p)
    # each ordering of a line at Ω > 0 and its conjugate at −Ω: 2 × n! × orderings × G Gᴴ
    p_lines = (2.0 * p_all)[:, None, None] * g_all[:, :, None] * g_all[:, None, :].conj()
    # the one-directional elements' fifth order and up, in closed form
    tail_w, tail_p = one_directional_tail(el, omega, amps, cov, resolution=resolution)
    w_all, p_lines = np.concatenate([w_all, tail_w]), np.concatenate([p_lines, tail_p])
    if not w_all.size:
        return HarmonicForce(np.zeros(0), np.zeros((0, nr, nr), complex))
    b = np.rint(w_all / resolution).astype(np.int64)
    uniq, inv = np.unique(b, return_inverse=True)
    power = np.zeros((uniq.size, nr, nr), complex)
    np.add.at(power, inv, p_lines)
    return HarmonicForce(uniq * resolution, power)


def quadratic_drag_correlation(rho: NDArray) -> NDArray:
    r"""``E[x|x| y|y|]`` of standard normal x, y with correlation ρ (the closed form of the Gaussian
    integral; its Hermite series is ``Σ c_n² n! ρⁿ``, ``8/π ρ + 4/(3π) ρ³ + …``):

    .. math:: \frac{2}{\pi}\left[(1 + 2ρ^2)\arcsin ρ + 3ρ\sqrt{1 − ρ^2}\right]"""
    rho = np.clip(rho, -1.0, 1.0)
    return 2.0 / np.pi * ((1.0 + 2.0 * rho**2) * np.arcsin(rho) + 3.0 * rho * np.sqrt(1.0 - rho**2))


def one_directional_tail(el: DragElements, omega: NDArray, amps: NDArray, cov: NDArray, *,
                         resolution: float = 0.005, orders: int = 7) -> tuple[NDArray, NDArray]:
    r"""The fifth order and up of the one-directional, mean-free elements (the ends' normal drag and
    the platform's own ``B_q``), which the third-order expansion leaves out (7 % of one element's
    residual variance, at 1, 3 and 5 × the wave frequencies; for a heave plate under a loop that
    suppresses the tower, most of what the tower sees at 3–6 rad/s): exact for Gaussian velocities.

    For two such elements a, b of velocities ``v_a, v_b`` (σ_a, σ_b) with the lag correlation
    ``ρ_ab(τ) = E[v_a(t+τ) v_b(t)]/(σ_a σ_b)`` from the sea's components,

    .. math:: E[f_a(t+τ) f_b(t)]_{≥5} = c_a c_b σ_a^2 σ_b^2 \left[g(ρ_{ab}) − \tfrac{8}{π}ρ_{ab}
              − \tfrac{4}{3π}ρ_{ab}^3\right]

    (g of :func:`quadratic_drag_correlation`, less its first- and third-order terms), mapped onto
    the rigid DOFs and Fourier transformed on a lag grid of ``π/(orders·ω_max)`` out to
    ``π/max(Δω, resolution)`` (half the sea's period, or lines as fine as the bins; ρ⁵ has died out
    long before).  Returns the lines' frequencies (J,) [rad/s]
    and their cross-powers (J, nr, nr) complex, variance per line, as the expansion's.  Strips (two
    directions across them) and pairs with a strip stay at the third order."""
    nr = el.force_map.shape[1]
    one = np.flatnonzero(el.one_directional & (np.abs(el.mean).max(axis=1) == 0.0) & (cov[:, 0, 0] > 0.0))
    on = np.flatnonzero(amps > 0)
    if not one.size or on.size < 2:
        return np.zeros(0), np.zeros((0, nr, nr), complex)
    w, a = omega[on], amps[on]
    vel = el.velocity[on][:, one, 0]                                             # (C, E)
    sig = np.sqrt(cov[one, 0, 0])
    fmap = el.force_map[one, :, 0]                                               # (E, nr)
    amp = el.coefficient[one] * sig**2                                           # c σ²
    dtau = np.pi / (orders * float(w.max()))
    spacing = float(np.median(np.diff(np.sort(w))))
    n = 2 * int(np.ceil(np.pi / max(spacing, resolution) / dtau))
    k = np.arange(n)
    tau = dtau * np.where(k < n // 2, k, k - n)
    # ρ_ab(τ) = Σ_c ½a² Re(V_a V_b* e^{iωτ}) / (σ_a σ_b), in blocks of lags
    cross = (0.5 * a**2)[:, None, None] * vel[:, :, None] * vel[:, None, :].conj()  # (C, E, E)
    cross = (cross / (sig[:, None] * sig[None, :])).reshape(w.size, -1)
    e = one.size
    r_f = np.empty((n, nr, nr))
    for s0 in range(0, n, 1024):
        ph = np.exp(1j * np.outer(tau[s0:s0 + 1024], w))                        # (K, C)
        rho = (ph @ cross).real.reshape(-1, e, e)
        tail = quadratic_drag_correlation(rho) - 8.0 / np.pi * rho - 4.0 / (3.0 * np.pi) * rho**3
        r_f[s0:s0 + 1024] = np.einsum("ap,kab,bq->kpq", fmap * amp[:, None], tail, fmap * amp[:, None])
    spec = dtau / (2.0 * np.pi) * np.fft.fft(r_f, axis=0)                       # S(Ω_j), two-sided
    d_omega = 2.0 * np.pi / (n * dtau)
    j = np.arange(1, n // 2)
    return j * d_omega, 2.0 * d_omega * spec[j]
