"""Wind on a rotor (issue 25): the spectra against their closed forms, the thrust and its
aerodynamic damping against ρ_a A C_T U, the damping a tower mode gains against first-order
perturbation theory, and the mean thrust's static response against K⁻¹F."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from semisub.config import load_config
from semisub.errors import ConfigError
from semisub.sea.wind import RotorThrust, froya, kaimal, kaimal_length, power_law, turbulence_components

from .test_experiment import SITE, TINY

WIND = ["wind.mean_speed=11.4", "wind.reference_height=90.0", "wind.rotor_diameter=126.0",
        "wind.thrust_coefficient=0.75", "wind.turbulence_intensity=0.17", "wind.hub_above_top=2.4"]


def test_kaimals_spectrum_carries_its_variance_and_both_fall_as_the_inertial_subrange():
    """∫S dω = σ² (IEC 61400-1's Kaimal); at high frequency both Kaimal and Frøya fall as ω^(−5/3)."""
    sigma, u, z = 1.9, 11.4, 90.0
    var = integrate.quad(lambda w: kaimal(w, u, sigma, z), 0, np.inf, limit=400)[0]
    assert var == pytest.approx(sigma**2, rel=1e-6)
    assert kaimal_length(90.0) == pytest.approx(340.2) and kaimal_length(30.0) == pytest.approx(170.1)
    w = np.array([200.0, 400.0])
    for s in (kaimal(w, u, sigma, z), froya(w, 10.0, z)):
        assert np.log(s[1] / s[0]) / np.log(2.0) == pytest.approx(-5 / 3, rel=0.01)


def test_froya_at_10_m_in_a_10_m_per_s_wind_is_norsoks_expression():
    """NORSOK N-003 Eq. (A.12) at z = 10 m, U₀ = 10 m/s: S(f) = 320 / (1 + (172 f)^0.468)^(5/(3·0.468))."""
    f = np.array([0.001, 0.01, 0.1])
    expected = 320.0 / (1 + (172 * f) ** 0.468) ** (5 / (3 * 0.468))
    np.testing.assert_allclose(froya(2 * np.pi * f, 10.0, 10.0) * 2 * np.pi, expected, rtol=1e-12)


def test_sinusoids_carry_the_spectrum():
    w = np.geomspace(0.001, 20.0, 4000)
    s = kaimal(w, 11.4, 1.9, 90.0)
    amp = turbulence_components(s, w)
    var = integrate.quad(lambda x: kaimal(x, 11.4, 1.9, 90.0), w[0], w[-1], limit=400)[0]
    assert np.sum(amp**2) / 2 == pytest.approx(var, rel=2e-3)


def test_thrust_and_its_derivative_are_the_momentum_theory_ones():
    t = RotorThrust.from_coefficient(126.0, 0.75, 11.4, 1.225)
    area = np.pi * 63.0**2
    assert t.mean_thrust == pytest.approx(0.5 * 1.225 * area * 0.75 * 11.4**2, rel=1e-12)
    assert t.derivative == pytest.approx(1.225 * area * 0.75 * 11.4, rel=1e-12)
    assert RotorThrust.from_coefficient(126.0, 0.75, 11.4, 1.225, derivative=-2e4).derivative == -2e4
    parked = RotorThrust.from_coefficient(126.0, 0.05, 40.0, 1.225)
    assert parked.derivative == pytest.approx(1.225 * area * 0.05 * 40.0, rel=1e-12)
    assert power_law(90.0, 11.4, 90.0, 0.14) == pytest.approx(11.4)
    assert power_law(10.0, 11.4, 90.0, 0.14) == pytest.approx(11.4 * (1 / 9) ** 0.14)


def _tower_mode_damping(cfg):
    """(ω, ζ) of the first elastic mode, and its undamped shape and M, C, ω² for perturbation theory."""
    from scipy import linalg

    from semisub.dynamics.eom import equations_of_motion
    from semisub.plant import Plant

    p = Plant(cfg)
    m = p.model()
    ev = complex(m.basis.find("elastic 1").eigenvalue)
    eom = equations_of_motion(p.platform, p.beam, p.hydro, m.omega)
    w2, phi = linalg.eigh(eom.stiffness, eom.mass)
    k = int(np.argmin(np.abs(np.sqrt(np.maximum(w2, 0)) - abs(ev))))
    return abs(ev), -ev.real / abs(ev), phi[:, k], eom, np.sqrt(w2[k])


def test_the_rotors_damping_raises_the_tower_modes_damping_as_perturbation_theory_says():
    """The aerodynamic damping c r rᵀ on the hub's fore-aft velocity: the first tower mode's damping
    ratio rises by φᵀCφ/(2ωφᵀMφ) of it (first order; 10 %), with r the hub's fore-aft displacement
    of the mode (surge + z_hub·pitch + u(top) + Δz·u'(top)); the eom's damping grows by exactly
    c r rᵀ."""
    from semisub.pipeline import build_rotor
    from semisub.plant import Plant

    base = load_config(SITE, TINY + ["platform.mooring_stiffness=[2e6, 0, 0, 0, 5e10, 0]",
                                     "superstructure.mass_per_length=4000.0", "superstructure.length=60.0",
                                     "superstructure.second_moment_of_area=0.3"])
    windy = load_config(SITE, TINY + ["platform.mooring_stiffness=[2e6, 0, 0, 0, 5e10, 0]",
                                      "superstructure.mass_per_length=4000.0", "superstructure.length=60.0",
                                      "superstructure.second_moment_of_area=0.3",
                                      "wind.mean_speed=8.0", "wind.reference_height=100.0", "wind.rotor_diameter=60.0",
                                      "wind.thrust_coefficient=0.3", "wind.spectrum='none'"])
    w0, z0, phi, eom0, wn = _tower_mode_damping(base)
    w1, z1, _, eom1, _ = _tower_mode_damping(windy)
    thrust, row, z_hub = build_rotor(windy, Plant(windy).beam)
    sel = [0, 4] + [6 + j for j in range(eom0.n_dof - 2)]
    r = row[sel]
    np.testing.assert_allclose(eom1.damping - eom0.damping, thrust.derivative * np.outer(r, r), rtol=1e-12,
                               atol=1e-9 * thrust.derivative)
    added = thrust.derivative * (r @ phi) ** 2 / (2 * wn * (phi @ eom0.mass @ phi))
    assert z1 - z0 == pytest.approx(added, rel=0.10)
    assert z1 > z0


def test_the_mean_thrust_tilts_the_platform_by_k_inverse_f(tmp_path):
    """The wind load's mean through the uncontrolled truth plant is the static solution of the coupled
    stiffness under T̄ at the hub (1e-6); the turbulent thrust's force RMS is dT/dU σ_u."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.experiment import Experiment
    from semisub.loads import _static
    from semisub.plant import Plant

    cfg = load_config(SITE, TINY + ["platform.mooring_stiffness=[2e6, 0, 0, 0, 5e10, 0]",
                                    "superstructure.mass_per_length=4000.0", "superstructure.length=60.0",
                                    "superstructure.second_moment_of_area=0.3", "wind.mean_speed=8.0",
                                    "wind.reference_height=100.0", "wind.rotor_diameter=60.0",
                                    "wind.thrust_coefficient=0.3", "wind.turbulence_intensity=0.1",
                                    "wind.frequency_range=[0.0001, 60.0]", "wind.components=6000"])
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    load = state.loads["wind"]
    st = exp.load_statistics(state, None, load)
    eom = equations_of_motion(exp.plant.platform, exp.plant.beam, exp.plant.hydro, 0.5)
    x = _static(eom.stiffness, load.mean, [])
    n = exp.n
    np.testing.assert_allclose(st.mean[n: 2 * n], x, rtol=1e-6, atol=1e-9 * np.abs(x).max())
    from semisub.pipeline import build_rotor

    thrust, row, _ = build_rotor(cfg, exp.plant.beam)
    surge_force = np.sqrt(np.sum(load.amplitudes[:, 0] ** 2) / 2)
    assert surge_force == pytest.approx(thrust.derivative * 0.1 * thrust.hub_speed, rel=0.01)


@pytest.mark.parametrize("override, needle", [
    (["wind.mean_speed=10.0"], "needs something for it to act on"),
    (["wind.mean_speed=10.0", "wind.rotor_diameter=126.0", 'wind.spectrum="none"'], "wind.rotor_diameter needs the rotor's thrust"),
    (["wind.mean_speed=10.0", "wind.tower_drag_coefficient=0.6", "wind.spectrum='none'", "wind.hub_above_top=2.0"],
     "not allowed without a rotor"),
    (["wind.tower_drag_coefficient=-0.5"], "wind.tower_drag_coefficient = -0.5"),
    (["wind.mean_speed=10.0", "wind.rotor_diameter=126.0", "wind.thrust_coefficient=0.7"],
     "needs wind.turbulence_intensity"),
    (["wind.mean_speed=10.0", "wind.rotor_diameter=126.0", "wind.thrust_coefficient=0.7", "wind.spectrum='froya'",
      "wind.turbulence_intensity=0.1"], "only Kaimal's spectrum reads it"),
    (["wind.mean_speed=-1.0"], "wind.mean_speed = -1.0"),
    (["wind.mean_speed=10.0", "wind.rotor_diameter=126.0", "wind.thrust_coefficient=0.7", "wind.spectrum='none'",
      "wind.frequency_range=[1.0, 0.5]"], "wind.frequency_range"),
    (["wind.spectrum='davenport'"], "wind.spectrum"),
    (["wind.mean_speed=10.0", "wind.rotor_diameter=126.0", "wind.thrust_coefficient=0.7", "wind.spectrum='none'",
      "wind.frequency_range=[1e-300, 1e300]"], "1e-5 ≤ min < max ≤ 1000"),
    (["wind.reference_height=1e-6"], "wind.reference_height = 1e-06"),
    (["wind.gust=3.0"], "unknown config key"),
])
def test_bad_wind_is_refused_naming_the_key(override, needle):
    with pytest.raises(ConfigError) as info:
        load_config(SITE, TINY + override)
    assert needle in str(info.value) and "\n" not in str(info.value), str(info.value)


def test_an_implausible_hub_speed_and_a_dry_hub_are_refused_naming_the_keys():
    from semisub.plant import Plant

    for override, needle in ((["wind.mean_speed=60.0", "wind.reference_height=1.0", "wind.shear_exponent=1.0"],
                              "at the hub"),
                             (["wind.hub_above_top=-50.0"], "puts the hub at z =")):
        cfg = load_config(SITE, TINY + ["wind.mean_speed=5.0", "wind.rotor_diameter=2.0", "wind.thrust_coefficient=0.5",
                                        "wind.turbulence_intensity=0.15"] + override)
        with pytest.raises(ConfigError, match=needle):
            Plant(cfg).model()


def test_a_negative_aerodynamic_damping_that_destabilises_is_named(tmp_path):
    """dT/dU < 0 (a rotor above rated) that makes the open loop unstable: the refusal names
    wind.thrust_derivative, not the hydrodynamic data alone; exit 2, one line."""
    import subprocess
    import sys

    args = ['hydrodynamics.source="fitted"', "wind.mean_speed=5.0", "wind.rotor_diameter=2.0",
            "wind.thrust_coefficient=0.5", "wind.turbulence_intensity=0.15", "wind.thrust_derivative=-20.0"]
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", "modes", str(SITE)] + [a for x in args for a in ("--set", x)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "wind.thrust_derivative = -20.0" in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_the_towers_drag_is_the_integral_of_its_strips():
    """A uniform tower (width D) in a power-law wind, no rotor: the mean drag force on surge is
    ½ρ_aC_D D ∫U(z)²dz over its height above the still-water level (closed form, 1e-3 with 4 strips
    per element), its moment about O ∫z ½ρ_aC_D D U² dz the pitch entry; the damping on surge is
    ρ_aC_D D ∫U dz; a section-table tower's diameters are read from the table."""
    from semisub.pipeline import build_beam, build_wind, reference_point

    over = ["wind.mean_speed=20.0", "wind.reference_height=10.0", "wind.shear_exponent=0.14",
            "wind.tower_drag_coefficient=0.6", "wind.spectrum='none'", "superstructure.elements=20"]
    cfg = load_config(SITE, TINY + over)
    beam = build_beam(cfg)
    wl = build_wind(cfg, beam)
    s = cfg.superstructure
    z0 = reference_point(cfg.platform)[2] + beam.mount_height
    lo, hi = max(z0, 0.0), z0 + beam.length
    a = 0.14
    c = 1.225 * 0.6 * s.section_width
    u2 = lambda z: (20.0 * (z / 10.0) ** a) ** 2  # noqa: E731
    f = 0.5 * c * integrate.quad(u2, lo, hi)[0]
    m = 0.5 * c * integrate.quad(lambda z: u2(z) * (z - reference_point(cfg.platform)[2]), lo, hi)[0]
    damp = c * integrate.quad(lambda z: np.sqrt(u2(z)), lo, hi)[0]
    assert wl.mean[0] == pytest.approx(f, rel=1e-3)
    assert wl.mean[4] == pytest.approx(m, rel=1e-3)
    assert wl.damping[0, 0] == pytest.approx(damp, rel=1e-3)
    from pathlib import Path

    fw = load_config(Path(__file__).resolve().parents[1] / "examples" / "floating_wind.toml",
                     ["wind.mean_speed=11.4", "wind.reference_height=90.0", "wind.tower_drag_coefficient=0.5",
                      "wind.spectrum='none'"])
    wl2 = build_wind(fw, build_beam(fw))
    # the OC4 tower from 10 m to 87.6 m, diameter 6.5 → 3.87 m linear, U = 11.4 (z/90)^0.14
    zz = np.linspace(10.0, 87.6, 4001)
    d = 6.5 + (3.87 - 6.5) * (zz - 10.0) / 77.6
    ref = 0.5 * 1.225 * 0.5 * np.trapezoid(d * (11.4 * (zz / 90.0) ** 0.14) ** 2, zz)
    assert wl2.mean[0] == pytest.approx(ref, rel=1e-3)


def test_the_old_hub_height_key_is_refused_naming_its_new_name():
    """Issue 45: ``wind.hub_height`` read as the hub's height (above the water) but held the height
    above the superstructure's top; it is renamed ``wind.hub_above_top`` and the old name refused in
    one line that names the new one (never silently dropped or reinterpreted)."""
    with pytest.raises(ConfigError, match=r"wind.hub_height = 2.4 is renamed wind.hub_above_top"):
        load_config(SITE, TINY + [w for w in WIND if "hub" not in w] + ["wind.hub_height=2.4"])


@pytest.mark.parametrize("theta", [30.0, 90.0, 180.0, -135.0])
def test_a_wind_at_an_angle_acts_by_its_fore_aft_part(theta):
    """Issue 41: ``wind.direction`` (OpenFAST's PropagationDir), the rotor facing the wind: the fore-aft
    mean force and turbulent force per unit speed are cos θ × the aligned wind's, the aerodynamic
    damping cos² θ × (a fore-aft velocity changes the wind along it by cos θ, the force along the wind
    projects by cos θ again); a wind toward −x pushes the platform to −x, and at 90° nothing is left
    in the fore-aft plane."""
    from semisub.pipeline import build_beam, build_wind

    over = TINY + ["wind.mean_speed=12.0", "wind.rotor_diameter=20.0", "wind.thrust_coefficient=0.7",
                   "wind.turbulence_intensity=0.15", "wind.tower_drag_coefficient=0.6"]
    aligned = build_wind(load_config(SITE, over), build_beam(load_config(SITE, over)))
    cfg = load_config(SITE, over + [f"wind.direction={theta}"])
    at = build_wind(cfg, build_beam(cfg))
    c = np.cos(np.radians(theta))
    np.testing.assert_allclose(at.mean, c * aligned.mean, rtol=1e-12, atol=1e-9 * np.abs(aligned.mean).max())
    np.testing.assert_allclose(at.per_speed, c * aligned.per_speed, rtol=1e-12, atol=1e-9 * np.abs(aligned.per_speed).max())
    np.testing.assert_allclose(at.damping, c**2 * aligned.damping, rtol=1e-12, atol=1e-9 * np.abs(aligned.damping).max())
    assert (at.mean[0] < 0) == (abs(theta) > 90)
