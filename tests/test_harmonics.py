"""The quadratic drag's higher harmonics in the frequency domain (semisub.hydro.harmonics), against
closed forms of the Hermite expansion and against the quadratic drag evaluated in the time domain."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import special
from scipy.signal import csd, welch

from semisub.hydro.harmonics import chaos_coefficients, harmonic_force, quadratic_drag_correlation
from semisub.hydro.morison import Member, MorisonModel
from semisub.simulate.drag import QuadraticDrag

RHO, G = 1025.0, 9.81


def _sea(n: int = 300, jitter: int | None = None):
    """A narrow sea of n components over 0.3–1.3 rad/s; ``jitter`` (a seed): each frequency moved at
    random within its bin, so that a long record's fourth moments are the ensemble's (equally spaced
    components make the record periodic, and its drag residual one realisation's, ±10 %)."""
    w = np.linspace(0.3, 1.3, n)
    dw = w[1] - w[0]
    s = np.exp(-(((w - 0.7) / 0.15) ** 2))
    if jitter is not None:
        w = w + np.random.default_rng(jitter).uniform(-0.5, 0.5, n) * dw
    return w, np.sqrt(2 * s * dw)


@pytest.mark.parametrize("mu", [0.0, 0.4, -1.3])
def test_the_hermite_coefficients_of_one_directional_drag_are_the_closed_forms(mu):
    """For v = μ + σz and f = c|v|v: A₂ = ½E[f''] = c σ² erf(μ/(σ√2)) and A₃ = (1/6)E[f'''] =
    (2/3) c σ² φ(μ/σ) (f'' = 2 sign v, f''' = 4δ(v)), by the quadrature (1e-3)."""
    sigma, c = 0.8, 3.0
    cov = np.array([[[0.0, 0.0], [0.0, sigma**2]]])  # the velocity along the second axis
    _, a2, a3 = chaos_coefficients(cov, np.array([[0.0, mu]]), np.array([c]))
    assert a2[0, 1, 1, 1] == pytest.approx(c * sigma**2 * special.erf(mu / (sigma * np.sqrt(2))), abs=1e-3 * c * sigma**2)
    phi = np.exp(-0.5 * (mu / sigma) ** 2) / np.sqrt(2 * np.pi)
    assert a3[0, 1, 1, 1, 1] == pytest.approx(2 / 3 * c * sigma**2 * phi, rel=1e-3)
    assert abs(a3[0, 0]).max() < 1e-9 and abs(a3[0, 1, 0]).max() < 1e-9  # nothing across


@pytest.mark.parametrize("rho", [-0.95, -0.3, 0.0, 0.2, 0.7, 0.99])
def test_the_closed_form_correlation_of_two_quadratic_drags_is_the_gaussian_integral(rho):
    """E[x|x| y|y|] of standard normals with correlation ρ against a 2-D Gauss–Hermite quadrature
    of the integral itself (1e-4 of E[x⁴] = 3; the integrand is C¹, the quadrature converges
    slowly but surely), and its Taylor series 8/π ρ + 4/(3π) ρ³ + O(ρ⁵) at small ρ."""
    x, wts = np.polynomial.hermite_e.hermegauss(200)
    wts = wts / wts.sum()
    z1, z2 = np.meshgrid(x, x, indexing="ij")
    a, b = z1, rho * z1 + np.sqrt(1 - rho**2) * z2
    quad = float(np.sum(np.outer(wts, wts) * np.abs(a) * a * np.abs(b) * b))
    assert float(quadratic_drag_correlation(np.array(rho))) == pytest.approx(quad, abs=3e-4)
    assert float(quadratic_drag_correlation(np.array(1.0))) == pytest.approx(3.0, rel=1e-12)
    small = 0.05
    series = 8 / np.pi * small + 4 / (3 * np.pi) * small**3
    assert float(quadratic_drag_correlation(np.array(small))) == pytest.approx(series, abs=small**5)


def _platform_drag_record(b, w, amps, vel, sig2, seed, hours=10.0):
    t = np.arange(0.0, hours * 3600.0, 0.25)
    ph = np.random.default_rng(seed).uniform(0, 2 * np.pi, w.size)
    v = (amps[:, None] * (vel[:, None] * np.exp(1j * (np.outer(w, t) + ph[:, None])))).real.sum(0)
    return -b * np.abs(v) * v + np.sqrt(8 / np.pi) * np.sqrt(sig2) * b * v


def test_the_harmonic_force_of_a_platform_drag_is_its_whole_gaussian_residual_and_the_time_domains_spectrum():
    """The platform's own quadratic drag −b|ẋ|ẋ in heave, one-directional: the harmonic force (the
    third order by the expansion, the fifth and up in closed form) has the variance of the whole
    Gaussian residual ``(3 − 8/π) b² σ⁴`` (1 %; the third order alone is 93 % of it), and its power
    in the waves' band and at three and five times it matches the residual −b|ẋ|ẋ + b_eq ẋ of a
    10 h record of the same sea (6 %: the record's own scatter, ±4 % over seeds)."""
    b = 2e6
    bq = np.zeros((6, 6))
    bq[2, 2] = b
    model = MorisonModel((), RHO, G, 200.0, quadratic_damping=tuple(map(tuple, bq)))
    w, amps = _sea(jitter=2)
    vel = np.zeros((w.size, 6), complex)
    vel[:, 2] = 1j * w * 0.8 * np.exp(1j * w)
    sig2 = float(np.sum(0.5 * amps**2 * np.abs(vel[:, 2]) ** 2))
    hf = harmonic_force(model, w, amps, vel, [2])
    assert hf.variance[0] == pytest.approx((3 - 8 / np.pi) * b**2 * sig2**2, rel=0.01)
    r = _platform_drag_record(b, w, amps, vel[:, 2], sig2, seed=1)
    f, p = welch(r, fs=4.0, nperseg=8192)
    om, df = 2 * np.pi * f, f[1] - f[0]
    for lo, hi in ((0.0, 1.45), (1.45, 2.6), (2.6, 4.5)):
        td = p[(om >= lo) & (om < hi)].sum() * df
        fd = hf.power[(hf.frequency >= lo) & (hf.frequency < hi), 0, 0].real.sum()
        assert fd == pytest.approx(td, rel=0.06), (lo, hi)


def test_two_heave_plates_fifth_order_cross_power_matches_the_time_domain():
    """Two heave plates 30 m apart along the waves (their normal velocities correlated with a lag):
    the harmonic force's heave, pitch and heave–pitch cross-power (complex: mostly the lag's
    imaginary part) against QuadraticDrag's force
    over a 10 h record (the plates' residual is exact to every order for Gaussian velocities, so
    the whole variance within 3 % and every band within 8 % of the bands' power), the platform at rest."""
    plates = tuple(Member((x, 0.0, -20.0), (x, 0.0, -14.0), 6.0, drag=0.0, end_drag=(4.8, 0.0), potential=True,
                          strip=6.0) for x in (-15.0, 15.0))
    model = MorisonModel(plates, RHO, G, 200.0)
    w, amps = _sea(240, jitter=7)
    idx = [0, 2, 4]
    zero = np.zeros((w.size, 6), complex)
    lin = model.linearise(amps, w, zero)
    hf = harmonic_force(model, w, amps, zero, idx)
    t = np.arange(0.0, 10 * 3600.0, 0.5)
    phases = np.random.default_rng(7).uniform(0, 2 * np.pi, w.size)
    quad = QuadraticDrag(model, lin, idx, w, amps, phases, t)
    rec = np.array([quad.force(k, np.zeros(3)) for k in range(t.size)]).T   # (3, K)
    assert hf.variance[1:] == pytest.approx(np.var(rec[1:], axis=1), rel=0.03)
    for lo, hi in ((0.0, 1.45), (1.45, 2.6), (2.6, 4.5)):
        for a, c in ((1, 1), (2, 2), (1, 2)):
            # the cross-power P[a, c] of E[f_a(t+τ) f_c(t)] is scipy's csd(f_c, f_a); between the
            # plates' heave and pitch it is mostly imaginary (the lag), so the complex value is checked
            fr, pxy = csd(rec[c], rec[a], fs=2.0, nperseg=rec.shape[1], window="boxcar", detrend=False)
            om = 2 * np.pi * fr
            sel, fsel = (om >= lo) & (om < hi), (hf.frequency >= lo) & (hf.frequency < hi)
            td = pxy[sel].sum() * (fr[1] - fr[0])
            fd = hf.power[fsel, a, c].sum()
            scale = np.sqrt(hf.power[fsel, a, a].real.sum() * hf.power[fsel, c, c].real.sum())
            assert abs(fd - td) <= 0.08 * scale, (lo, hi, a, c, fd, td)


def test_a_pontoons_harmonic_force_matches_its_quadratic_drag_in_the_time_domain():
    """A horizontal pontoon (its relative velocity two-dimensional across it: horizontal and
    vertical), the platform at rest: the harmonic force on surge, heave and pitch in the waves'
    band and at three times it against the spectrum of QuadraticDrag's force (the exact
    ``c|v|v − B v`` at each sample, an independent time-domain code) over a 10 h record (15 % of
    the band's power), the cross-power heave–pitch too."""
    pontoon = Member((-20.0, 0.0, -12.0), (20.0, 0.0, -12.0), 4.0, drag=1.2, potential=True, strip=2.0)
    model = MorisonModel((pontoon,), RHO, G, 200.0)
    w, amps = _sea(240, jitter=5)
    idx = [0, 2, 4]
    zero = np.zeros((w.size, 6), complex)
    lin = model.linearise(amps, w, zero)
    hf = harmonic_force(model, w, amps, zero, idx)
    t = np.arange(0.0, 10 * 3600.0, 0.5)
    phases = np.random.default_rng(5).uniform(0, 2 * np.pi, w.size)
    quad = QuadraticDrag(model, lin, idx, w, amps, phases, t)
    rec = np.array([quad.force(k, np.zeros(3)) for k in range(t.size)]).T   # (3, K)
    for lo, hi in ((0.0, 1.45), (1.45, 2.6)):
        for a, c in ((1, 1), (2, 2), (1, 2)):
            fr, pxy = csd(rec[a], rec[c], fs=2.0, nperseg=4096)
            om = 2 * np.pi * fr
            td = pxy[(om >= lo) & (om < hi)].real.sum() * (fr[1] - fr[0])
            fd = hf.power[(hf.frequency >= lo) & (hf.frequency < hi), a, c].real.sum()
            scale = np.sqrt(hf.power[(hf.frequency >= lo) & (hf.frequency < hi), a, a].real.sum()
                            * hf.power[(hf.frequency >= lo) & (hf.frequency < hi), c, c].real.sum())
            # the time domain has the fifth order and beyond besides (about 6 % of the residual,
            # in the waves' band and at 3 and 5 ×): the band's power within 15 %
            assert abs(fd - td) <= 0.15 * scale, (lo, hi, a, c, fd, td)


def test_no_drag_no_harmonics():
    """A model whose members have no drag gives no lines (and no error)."""
    col = Member((0.0, 0.0, -20.0), (0.0, 0.0, 10.0), 6.5, drag=0.0, potential=True)
    model = MorisonModel((col,), RHO, G, 200.0)
    w, amps = _sea(50)
    hf = harmonic_force(model, w, amps, np.zeros((w.size, 6), complex), [0, 2, 4])
    assert not np.any(hf.variance)
