"""Chapter 3: spectra, equal-energy partition, synthesis — against closed forms and quadrature."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate, signal

from semisub.errors import SeaStateError
from semisub.sea import (
    Jonswap,
    bretschneider,
    equal_energy_partition,
    equal_frequency_partition,
    numerical_frequency_with_energy_above,
    pierson_moskowitz,
    random_phases,
    wave_elevation,
)


def quad_energy(spec, lo, hi):
    f = lambda w: float(spec.density(np.array([w]))[0])  # noqa: E731
    if np.isinf(hi):
        val, _ = integrate.quad(f, lo, np.inf, limit=500)
    else:
        val, _ = integrate.quad(f, lo, hi, limit=500)
    return val


def test_eq_3_13_centre_frequency_of_segment_2():
    # Eq. 3.13 with Hs = 4 m, M = 6, i = 2 is quoted as 0.32181 rad/s (rounded constant 0.6984).
    part = equal_energy_partition(bretschneider(4.0), 6)
    assert part.centres[1] == pytest.approx(0.32181, rel=3e-4)
    # Eq. 3.13 literally, with 690^(1/4)/7.34 in place of its rounded 0.6984:
    m, i, hs = 6, 2, 4.0
    literal = (690 ** 0.25 / 7.34) / np.sqrt(hs) * np.log(2 * m / (2 * i - 1)) ** -0.25
    assert part.centres[1] == pytest.approx(literal, rel=1e-12)
    rounded = 0.6984 / np.sqrt(hs) * np.log(2 * m / (2 * i - 1)) ** -0.25
    assert rounded == pytest.approx(0.32182, abs=1e-5)


@pytest.mark.parametrize("convention, total", [("dissertation", 16.0), ("standard", 1.0)])
def test_conventions_total_energy_by_quadrature(convention, total):
    spec = bretschneider(4.0, convention=convention)
    assert spec.total_energy == pytest.approx(total, rel=1e-12)
    assert quad_energy(spec, 0.0, np.inf) == pytest.approx(total, rel=1e-7)


@pytest.mark.parametrize("m", [1, 3, 6, 17])
def test_segments_have_equal_energy_summing_to_total(m):
    spec = bretschneider(4.0)
    part = equal_energy_partition(spec, m)
    e = [quad_energy(spec, part.edges[k], part.edges[k + 1]) for k in range(m)]
    assert np.allclose(e, spec.total_energy / m, rtol=1e-6)
    assert sum(e) == pytest.approx(spec.total_energy, rel=1e-7)
    # Each centre splits its segment's energy in half (Eq. 3.10).
    halves = [quad_energy(spec, part.edges[k], part.centres[k]) for k in range(m)]
    assert np.allclose(halves, spec.total_energy / (2 * m), rtol=1e-6)
    assert np.all(np.diff(part.centres) > 0)


def test_eq_3_14_amplitudes_in_both_conventions():
    hs, m = 4.0, 6
    diss = equal_energy_partition(bretschneider(hs, convention="dissertation"), m)
    std = equal_energy_partition(bretschneider(hs, convention="standard"), m)
    assert np.allclose(diss.amplitudes, hs / np.sqrt(m / 2))
    assert np.allclose(std.amplitudes, hs / np.sqrt(8 * m))
    assert np.allclose(diss.amplitudes / std.amplitudes, 4.0)


def test_numerical_inversion_matches_closed_form():
    spec = bretschneider(3.0, period=11.0)
    fractions = np.array([0.99, 0.8, 0.5, 0.2, 0.01])
    closed = spec.frequency_with_energy_above(fractions)
    numeric = numerical_frequency_with_energy_above(spec, fractions)
    assert np.allclose(numeric, closed, rtol=1e-9)


def test_pierson_moskowitz_and_jonswap_have_standard_m0():
    hs = 5.0
    pm = pierson_moskowitz(hs)
    assert quad_energy(pm, 0, np.inf) == pytest.approx(hs**2 / 16, rel=1e-7)
    assert pm.b == pytest.approx(3.11 / hs**2, rel=3e-3)  # the textbook constant
    js = Jonswap(hs, peak_period=10.0, peak_enhancement=3.3)
    assert quad_energy(js, 0, np.inf) == pytest.approx(hs**2 / 16, rel=1e-6)
    # γ = 1 is the two-parameter (Bretschneider/ISSC) shape with the same peak.
    j1 = Jonswap(hs, peak_period=10.0, peak_enhancement=1.0)
    w = np.linspace(0.2, 2.5, 50)
    wp = 2 * np.pi / 10.0
    ref = 5 / 16 * hs**2 * wp**4 / w**5 * np.exp(-1.25 * (wp / w) ** 4)
    assert np.allclose(j1.density(w), ref, rtol=1e-6)
    # Peak enhancement: the JONSWAP peak is higher than PM-shape's at equal m0.
    assert js.density(np.array([wp]))[0] > j1.density(np.array([wp]))[0] * 1.8


def test_jonswap_equal_energy_partition_uses_numerical_inversion():
    js = Jonswap(4.0, peak_period=9.0, peak_enhancement=2.0)
    part = equal_energy_partition(js, 5)
    e = [quad_energy(js, part.edges[k], part.edges[k + 1]) for k in range(5)]
    assert np.allclose(e, js.total_energy / 5, rtol=1e-5)


@pytest.mark.parametrize("convention", ["dissertation", "standard"])
def test_variance_of_long_synthesis_matches_spectrum_area(convention):
    spec = bretschneider(4.0, convention=convention)
    part = equal_energy_partition(spec, 40)
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 40_000.0, 0.5)
    eta = wave_elevation(t, part.centres, part.amplitudes, random_phases(40, rng))
    assert np.var(eta) == pytest.approx(spec.total_energy, rel=0.03)
    assert abs(np.mean(eta)) < 0.02 * np.sqrt(spec.total_energy)


def test_welch_round_trip_of_equal_frequency_synthesis():
    # spectrum → synthesised elevation → Welch estimate → the same spectrum (standard units).
    spec = bretschneider(4.0, period=9.0, convention="standard")
    part = equal_frequency_partition(spec, 600, 0.2, 2.0)
    rng = np.random.default_rng(3)
    dt = 0.5
    t = np.arange(0.0, 2 ** 17 * dt, dt)
    eta = wave_elevation(t, part.centres, part.amplitudes, random_phases(600, rng))
    f, pxx = signal.welch(eta, fs=1 / dt, nperseg=2048)
    w = 2 * np.pi * f
    s_est = pxx / (2 * np.pi)
    band = (w > 0.45) & (w < 1.2)
    ratio = s_est[band] / spec.density(w[band])
    assert np.median(ratio) == pytest.approx(1.0, abs=0.08)


def test_synthesis_is_reproducible_from_seed():
    p1 = random_phases(10, np.random.default_rng(42))
    p2 = random_phases(10, np.random.default_rng(42))
    assert np.array_equal(p1, p2)
    assert np.all((p1 >= 0) & (p1 < 2 * np.pi))


@pytest.mark.parametrize("hs", [0.0, -1.0, np.nan])
def test_bad_wave_height(hs):
    with pytest.raises(SeaStateError, match="significant_wave_height"):
        bretschneider(hs)


def test_bad_segments_and_segment():
    with pytest.raises(SeaStateError, match="segments"):
        equal_energy_partition(bretschneider(4.0), 0)
    part = equal_energy_partition(bretschneider(4.0), 6)
    with pytest.raises(SeaStateError, match=r"1\.\.6"):
        part.segment(7)
