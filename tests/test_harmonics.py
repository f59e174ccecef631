"""The quadratic drag's higher harmonics in the frequency domain (semisub.hydro.harmonics), against
closed forms of the Hermite expansion and against the quadratic drag evaluated in the time domain."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import special
from scipy.signal import csd, welch

from semisub.hydro.harmonics import chaos_coefficients, harmonic_force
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


def test_the_third_order_force_of_a_platform_drag_has_the_gaussian_variance_and_the_time_domains_spectrum():
    """The platform's own quadratic drag −b|ẋ|ẋ in heave: the harmonic force's variance is
    4/(3π) b² σ⁴ (the He₃ term's, 1 %), and its power in the waves' band and at three times it
    matches the residual −b|ẋ|ẋ + b_eq ẋ of a 10 h record of the same sea (10 %; the time domain
    has the fifth order and beyond besides, 7 % of the residual, at 1, 3 and 5 ×)."""
    b = 2e6
    bq = np.zeros((6, 6))
    bq[2, 2] = b
    model = MorisonModel((), RHO, G, 200.0, quadratic_damping=tuple(map(tuple, bq)))
    w, amps = _sea(jitter=2)
    vel = np.zeros((w.size, 6), complex)
    vel[:, 2] = 1j * w * 0.8 * np.exp(1j * w)
    sig2 = float(np.sum(0.5 * amps**2 * np.abs(vel[:, 2]) ** 2))
    hf = harmonic_force(model, w, amps, vel, [2])
    assert hf.variance[0] == pytest.approx(4 / (3 * np.pi) * b**2 * sig2**2, rel=0.01)
    t = np.arange(0.0, 36000.0, 0.25)
    ph = np.random.default_rng(1).uniform(0, 2 * np.pi, w.size)
    v = (amps[:, None] * (vel[:, 2][:, None] * np.exp(1j * (np.outer(w, t) + ph[:, None])))).real.sum(0)
    r = -b * np.abs(v) * v + np.sqrt(8 / np.pi) * np.sqrt(sig2) * b * v
    f, p = welch(r, fs=4.0, nperseg=8192)
    om, df = 2 * np.pi * f, f[1] - f[0]
    for lo, hi in ((0.0, 1.45), (1.45, 2.6)):
        td = p[(om >= lo) & (om < hi)].sum() * df
        fd = hf.power[(hf.frequency >= lo) & (hf.frequency < hi), 0, 0].real.sum()
        assert fd == pytest.approx(td, rel=0.10), (lo, hi)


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
