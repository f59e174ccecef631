"""The Cummins-equation truth plant against the frequency-domain equations and the spectrum."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("capytaine")

from semisub import load_config  # noqa: E402
from semisub.pipeline import build_beam, build_hydrodynamics, build_platform  # noqa: E402
from semisub.sea import bretschneider, equal_frequency_partition  # noqa: E402
from semisub.simulate import DiscreteSystem, simulate_lti, zoh  # noqa: E402
from semisub.truth import build_truth_plant  # noqa: E402
from semisub.truth.cummins import wave_forces  # noqa: E402

from .conftest import EXAMPLE, SHARED_BEM6  # noqa: E402


@pytest.fixture(scope="module")
def truth(bem6_cache):
    cfg = load_config(EXAMPLE, SHARED_BEM6 + [f'hydrodynamics.bem_cache_dir="{bem6_cache}"'])  # the run's shared solve
    h = build_hydrodynamics(cfg.hydrodynamics, cfg.platform)
    plant = build_truth_plant(build_platform(cfg), build_beam(cfg), h, order=16)
    return cfg, h, plant


def test_radiation_fit_quality(truth):
    _, _, plant = truth
    r = plant.radiation
    assert r.r2_kernel > 0.99 and r.r2_damping > 0.99
    # M∞ below the added mass at low frequency for surge (the curve decreases towards M∞)
    assert 0 < r.m_inf[0, 0] < r.added_mass[0][0, 0]
    assert np.max(np.linalg.eigvals(plant.a).real) <= 1e-9


@pytest.mark.parametrize("omega", [0.2, 0.32, 0.5, 1.0])
def test_steady_state_equals_frequency_domain_response(truth, omega):
    _, h, plant = truth
    ss = plant.frequency_response(omega)
    exact = plant.exact_frequency_response(h, [0, 4], omega)
    # The beam tip's response to a surge force (2, 0) is the small difference of the platform's
    # surge and pitch accelerations acting on the beam: 300× smaller than the surge response and
    # through a zero near 0.3 rad/s, so the fit's error shows enlarged there (0.8–1.4 % at 0.5 rad/s
    # over fit orders 16 and 20, with and without the BEM lid; the other entries within 0.8 % at order 16).
    for (i, j), tol in (((0, 0), 0.01), ((1, 1), 0.01), ((1, 0), 0.01), ((2, 0), 0.02)):
        assert abs(ss[i, j]) == pytest.approx(abs(exact[i, j]), rel=tol), (i, j)


def test_time_simulation_stays_on_the_steady_state_orbit(truth):
    # Started on the exact steady state of a pitch moment at ω, the simulated plant must stay on it.
    _, _, plant = truth
    w, dt = 0.5, 0.05
    n = plant.n_dof
    xs = np.linalg.solve(1j * w * np.eye(plant.a.shape[0]) - plant.a, plant.b[:, 1])
    t = np.arange(0.0, 300.0, dt)
    # force sin(ωt) = Im(e^{iωt}): state Im(x_s e^{iωt}); ZOH of a sampled sine lags by ωdt/2
    f = np.zeros((n, t.size))
    f[1] = np.sin(w * (t + dt / 2))
    phi, gam = zoh(plant.a, dt)
    gam = gam @ plant.b
    x0 = np.imag(xs)
    states, _ = simulate_lti(DiscreteSystem(phi, gam, np.eye(plant.a.shape[0]), np.zeros((plant.a.shape[0], n)), dt), f, x0)
    tail = t > 250
    amp = 0.5 * np.ptp(states[n + 1][tail])
    assert amp == pytest.approx(abs(xs[n + 1]), rel=0.01)


def test_uncontrolled_variance_equals_the_spectral_integral(truth):
    _, h, plant = truth
    n = plant.n_dof
    spec = bretschneider(4.0, convention="standard")
    part = equal_frequency_partition(spec, 300, 0.25, 1.6)
    rng = np.random.default_rng(11)
    dt = 0.1
    t = np.arange(0.0, 4000.0, dt)
    f = wave_forces(h, [0, 4], n, part.centres, part.amplitudes, rng.uniform(0, 2 * np.pi, 300), t)
    phi, gam = zoh(plant.a, dt)
    gam = gam @ plant.b
    c = np.zeros((1, plant.a.shape[0]))
    c[0, 0] = 1.0  # surge velocity
    _, y = simulate_lti(DiscreteSystem(phi, gam, c, np.zeros((1, n)), dt), f)
    keep = t > 1000.0
    var = float(np.var(y[0, keep]))
    # Σ |H_v(ω_k) X(ω_k)|² a_k²/2 and the integral ∫ |H_v X|² S dω
    def hv(w):
        resp = plant.frequency_response(w)[:, :2] @ np.asarray(h.excitation(w))[[0, 4]]
        return abs(1j * w * resp[0]) ** 2
    discrete = sum(hv(w) * a**2 / 2 for w, a in zip(part.centres, part.amplitudes))
    ws = np.linspace(0.25, 1.6, 2000)
    integral = np.trapezoid([hv(w) * s for w, s in zip(ws, spec.density(ws))], ws)
    assert var == pytest.approx(discrete, rel=0.05)
    assert discrete == pytest.approx(integral, rel=0.03)


def test_convolution_form_agrees_with_the_state_space_fit(truth):
    from semisub.truth.cummins import simulate_convolution

    _, h, plant = truth
    n = plant.n_dof
    spec = bretschneider(4.0, convention="standard")
    part = equal_frequency_partition(spec, 100, 0.2, 1.5)
    dt = 0.05
    t = np.arange(0.0, 300.0, dt)
    f = wave_forces(h, [0, 4], n, part.centres, part.amplitudes, np.random.default_rng(1).uniform(0, 2 * np.pi, 100), t)
    u, _ = simulate_convolution(plant, f, dt)
    phi, gam = zoh(plant.a, dt)
    x, _ = simulate_lti(DiscreteSystem(phi, gam @ plant.b, np.eye(plant.a.shape[0]), np.zeros((plant.a.shape[0], n)), dt), f)
    for k in (0, 1):  # surge, pitch: the radiation memory matters there
        rel = np.sqrt(np.mean((x[n + k] - u[k]) ** 2)) / np.sqrt(np.mean(x[n + k] ** 2))
        assert rel < 0.03, k
    # the beam tip: same RMS (Newmark's period error shifts the phase of its free vibration)
    assert np.sqrt(np.mean(u[2] ** 2)) == pytest.approx(np.sqrt(np.mean(x[n + 2] ** 2)), rel=0.02)
