"""Members by the Morison equation and their stochastically linearised drag (issue 25), against
closed forms (MacCamy–Fuchs in long waves, Borgman's √(8/π)σ, hydrostatics of a cylinder),
Monte Carlo, and the quadratic drag itself in the time domain."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import special

from semisub.errors import HydrodynamicsError
from semisub.hydro.coefficients import TabulatedHydrodynamics
from semisub.hydro.morison import (Member, MorisonModel, equivalent_drag, fluid_pressure, fluid_velocity,
                                   rigid_transform, wavenumber)

RHO, G = 1025.0, 9.81


def test_a_slender_cylinder_feels_the_maccamy_fuchs_force_in_long_waves():
    """Strip theory with C_a = 1 (C_M = 2) on a bottom-mounted cylinder of radius a is MacCamy &
    Fuchs' exact force ``4ρg tanh(kh) / (k² H₁'(ka))`` as ka → 0: within (ka)² in magnitude, and in
    semisub's convention (the complex conjugate of e^{−iωt}'s) leading the wave by 90°."""
    h, a = 30.0, 0.5
    m = MorisonModel((Member((0, 0, -h), (0, 0, 2.0), 2 * a, added_mass=1.0, potential=False, strip=0.05),), RHO, G, h)
    for w in (0.3, 0.6, 1.0):
        k = wavenumber(w, h, G)[0]
        exact = np.conj(4 * RHO * G * np.tanh(k * h) / (k**2 * special.h1vp(1, k * a)))
        f = m.inertia_excitation(w)[0, 0]
        assert abs(f - exact) / abs(exact) < 2 * (k * a) ** 2 + 2e-4
        assert np.angle(f, deg=True) == pytest.approx(90.0, abs=1e-9)


def test_the_kinematics_satisfy_the_linear_wave_relations():
    """Dispersion ω² = gk tanh kh; at the surface w = iωη and p = ρgη; on the sea bed w = 0; deep
    water the limit of finite depth."""
    w, h = np.array([0.2, 0.8, 2.0]), 50.0
    k = wavenumber(w, h, G)
    np.testing.assert_allclose(G * k * np.tanh(k * h), w**2, rtol=1e-12)
    pts = np.array([[3.0, 0.0, 0.0], [3.0, 0.0, -h]])
    u = fluid_velocity(w, pts, h, G)
    eta = np.exp(-1j * k * 3.0)
    np.testing.assert_allclose(u[:, 0, 2], 1j * w * eta, rtol=1e-12)
    np.testing.assert_allclose(u[:, 1, 2], 0.0, atol=1e-12)
    np.testing.assert_allclose(fluid_pressure(w, pts[:1], h, G)[:, 0], eta, rtol=1e-12)
    deep = fluid_velocity(w[1:], np.array([[0.0, 0.0, -10.0]]), np.inf, G)
    np.testing.assert_allclose(fluid_velocity(w[1:], np.array([[0.0, 0.0, -10.0]]), 5000.0, G), deep, rtol=1e-10)


def test_the_equivalent_drag_has_the_closed_forms_and_matches_monte_carlo():
    """1-D: Borgman's √(8/π)σ along, E|v| across; isotropic: (3/2)√(π/2)σ; any covariance: the
    Monte Carlo mean of |v|I + vvᵀ/|v| (4·10⁶ samples, 0.3 %); rotation-equivariant."""
    b = equivalent_drag(np.array([[[4.0, 0.0], [0.0, 0.0]]]))[0]
    np.testing.assert_allclose(b, [[np.sqrt(8 / np.pi) * 2.0, 0.0], [0.0, np.sqrt(2 / np.pi) * 2.0]], rtol=1e-12)
    iso = equivalent_drag(np.array([[[2.25, 0.0], [0.0, 2.25]]]))[0]
    np.testing.assert_allclose(iso, 1.5 * np.sqrt(np.pi / 2) * 1.5 * np.eye(2), rtol=1e-6)
    cov = np.array([[2.0, 0.7], [0.7, 0.5]])
    v = np.random.default_rng(7).standard_normal((4_000_000, 2)) @ np.linalg.cholesky(cov).T
    sp = np.linalg.norm(v, axis=1)
    mc = (sp[:, None, None] * np.eye(2) + v[:, :, None] * v[:, None, :] / sp[:, None, None]).mean(axis=0)
    got = equivalent_drag(cov[None])[0]
    np.testing.assert_allclose(got, mc, rtol=3e-3, atol=3e-3 * np.abs(mc).max())
    r = np.array([[np.cos(0.4), -np.sin(0.4)], [np.sin(0.4), np.cos(0.4)]])
    np.testing.assert_allclose(equivalent_drag((r @ cov @ r.T)[None])[0], r @ got @ r.T, rtol=1e-10, atol=1e-12)
    assert np.all(equivalent_drag(np.zeros((1, 2, 2))) == 0)


def test_the_rigid_transform_is_the_velocity_and_its_transpose_the_generalised_force():
    r = np.array([[1.0, -2.0, 3.0]])
    t = rigid_transform(r)[0]
    theta, v = np.array([0.1, -0.3, 0.2]), np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(t @ np.r_[v, theta], v + np.cross(theta, r[0]), rtol=1e-14)
    f = np.array([5.0, -1.0, 2.0])
    np.testing.assert_allclose(t.T @ f, np.r_[f, np.cross(r[0], f)], rtol=1e-14)


def test_the_strip_hydrostatics_and_added_mass_are_the_cylinders():
    """A vertical strip-theory cylinder of radius R and draft d at x₀ through the surface:
    K33 = ρgπR², K35 = −ρgπR²x₀, K55 = ρgπR²(x₀² − d²/2) (the waterplane a point area; its own
    second moment πR⁴/4 is left out); its submerged volume 3 m below O shifts K55 by ρgV·3.
    A horizontal pontoon along x: added mass ρC_aV across (sway, heave), none along (surge)."""
    r, d, x0 = 0.6, 12.0, 20.0
    mem = Member((x0, 0, -d), (x0, 0, 4.0), 2 * r, potential=False, added_mass=1.0)
    k = MorisonModel((mem,), RHO, G, 200.0).hydrostatic_stiffness
    a = np.pi * r**2
    assert k[2, 2] == pytest.approx(RHO * G * a, rel=1e-12)
    assert k[2, 4] == pytest.approx(-RHO * G * a * x0, rel=1e-12)
    assert k[4, 4] == pytest.approx(RHO * G * a * (x0**2 - d**2 / 2), rel=1e-12)
    k3 = MorisonModel((mem,), RHO, G, 200.0, origin=(0.0, 0.0, 3.0)).hydrostatic_stiffness
    assert k3[4, 4] - k[4, 4] == pytest.approx(-RHO * G * a * d * 3.0, rel=1e-12)
    pont = Member((-10, 0, -17.0), (10, 0, -17.0), 1.6, potential=False, added_mass=1.0, strip=0.5)
    ma = MorisonModel((pont,), RHO, G, 200.0).added_mass
    vol = np.pi * 0.8**2 * 20
    np.testing.assert_allclose(np.diag(ma)[:3], [0.0, RHO * vol, RHO * vol], rtol=1e-12, atol=1e-6)
    # pitch about O: only the heave velocity −θx is across the axis, the surge θz along it: ρV⟨x²⟩
    strips_x = -10 + 0.5 * (np.arange(40) + 0.5)
    assert ma[4, 4] == pytest.approx(RHO * vol * np.mean(strips_x**2), rel=1e-12)


def test_only_the_wetted_part_is_cut_into_strips():
    """A brace through the surface: wetted length |z_a|/|e_z|, strips no longer than asked; a member
    in the potential-flow model adds drag but no inertia, buoyancy or waterplane."""
    brace = Member((0, 0, -16.0), (12.0, 0, 8.0), 1.6, drag=0.63, potential=False, strip=1.0)
    st = MorisonModel((brace,), RHO, G, 200.0).strips
    e_z = 24.0 / np.hypot(12.0, 24.0)
    assert st.length.sum() == pytest.approx(16.0 / e_z, rel=1e-12)
    assert st.length.max() <= 1.0 and np.all(st.position[:, 2] < 0)
    col = MorisonModel((Member((0, 0, -20.0), (0, 0, 10.0), 6.5, drag=0.56),), RHO, G, 200.0)
    assert not np.any(col.hydrostatic_stiffness) and not np.any(col.added_mass)
    assert not np.any(col.inertia_excitation(np.array([0.5])))


def _spar(cd_end: float = 6.0):
    """A heave-only spar of diameter 10 m and draft 30 m, strip theory, a heave plate under it."""
    from semisub.structure.beam import assemble_beam
    from semisub.structure.platform import Platform

    mem = Member((0, 0, -30.0), (0, 0, 5.0), 10.0, drag=0.0, end_drag=(cd_end, 0.0), potential=False)
    model = MorisonModel((mem,), RHO, G, 300.0)
    vol = np.pi * 25 * 30
    w = np.linspace(0.1, 2.0, 40)
    z6 = np.zeros((w.size, 6, 6))
    base = TabulatedHydrodynamics(w, z6, z6, np.zeros((w.size, 6), complex), np.zeros((6, 6)), source="file")
    platform = Platform(RHO * vol, 1e10, 1e10, 1e10, dofs=("heave",))
    beam = assemble_beam(2, 1.0, 1.0, 1e-3, 0.0)
    return model, base, platform, beam


def _sea(n: int = 120):
    from semisub.sea import Jonswap, equal_frequency_partition

    part = equal_frequency_partition(Jonswap(4.0, 12.0, 3.3), n, 0.25, 1.6)
    return part.centres, part.amplitudes


def test_the_linearised_drag_is_a_fixed_point_of_the_response():
    """Recomputed from the response it gives, the equivalent drag is the one returned (1e-3), and
    it is Borgman's √(8/π) c σ of the heave plate's relative speed."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.loads import linearise_members

    model, base, platform, beam = _spar()
    freqs, amps = _sea()
    h = linearise_members(platform, beam, base, model, freqs, amps)
    assert h.iterations > 1
    vel = np.zeros((freqs.size, 6), complex)
    for i, w in enumerate(freqs):
        eom = equations_of_motion(platform, beam, h, float(w))
        x = np.linalg.solve(eom.stiffness - w**2 * eom.mass + 1j * w * eom.damping, eom.excitation)
        vel[i, 2] = 1j * w * x[0]
    again = model.drag_coefficients(amps, *model.relative_velocity(freqs, vel))
    np.testing.assert_allclose(again.end, h.linearisation.end, rtol=1e-3)
    c = 0.5 * RHO * 6.0 * np.pi * 25
    assert h.viscous_damping[2, 2] == pytest.approx(np.sqrt(8 / np.pi) * c * again.end_rms[0], rel=1e-3)


def _linearised_and_time_domain(model, platform, beam, h, freqs, amps, column: int, seed: int, drags):
    """For a one-DOF platform: the linearised frequency-domain RMS of its displacement, and the RMS of
    the time-domain records (after 600 s) of the same linear plant stepped with each of ``drags``
    (None: the linear plant itself; ``"quadratic"``: the members' quadratic drag), the wave force of
    ``h``'s excitation on ``column`` with random phases (``seed``)."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.dynamics.lti import DiscreteSystem, zoh
    from semisub.simulate.devices import saturated_run
    from semisub.simulate.drag import QuadraticDrag

    sig2 = 0.0
    for w, a in zip(freqs, amps):
        eom = equations_of_motion(platform, beam, h, float(w))
        x = np.linalg.solve(eom.stiffness - w**2 * eom.mass + 1j * w * eom.damping, eom.excitation)
        sig2 += 0.5 * a**2 * abs(x[0]) ** 2
    eom = equations_of_motion(platform, beam, h, 1.0)  # M, C, K constant in ω here
    n = eom.n_dof
    minv = np.linalg.inv(eom.mass)
    a_c = np.block([[-minv @ eom.damping, -minv @ eom.stiffness], [np.eye(n), np.zeros((n, n))]])
    dt = 0.2
    phi, gam = zoh(a_c, dt)
    sysd = DiscreteSystem(phi, gam @ np.vstack([minv, np.zeros((n, n))]), np.eye(2 * n), np.zeros((2 * n, n)), dt)
    t = np.arange(0.0, 2.5 * 3600.0, dt)
    phases = np.random.default_rng(seed).uniform(0, 2 * np.pi, freqs.size)
    exc = np.array([h.excitation(w) for w in freqs])[:, column]
    wave = np.zeros((n, t.size))
    wave[0] = (exc[:, None] * (amps * np.exp(1j * phases))[:, None] * np.exp(1j * np.outer(freqs, t))).imag.sum(0)
    keep = t >= 600.0
    out = []
    for drag in drags:
        quad = None if drag is None else QuadraticDrag(model, h.linearisation, platform.indices, freqs, amps, phases, t)
        run = saturated_run(sysd, np.zeros((0, 2 * n)), None, (), (), wave, np.zeros((0, t.size)), np.zeros(2 * n),
                            drag=quad)
        x = run.states[n, keep]
        out.append(float(np.sqrt(np.mean((x - x.mean()) ** 2))))
    return float(np.sqrt(sig2)), out


def test_the_quadratic_drag_in_the_time_domain_agrees_with_its_linearisation():
    """The spar's heave at resonance in the band (ω_n ≈ 0.57 rad/s), damped by the heave plate's
    drag alone: the RMS of the time-domain run with the quadratic drag itself within 5 % of the
    linearised frequency domain, and the linear run (no correction) within 1 % (the sampling)."""
    from semisub.loads import linearise_members

    model, base, platform, beam = _spar()
    freqs, amps = _sea()
    h = linearise_members(platform, beam, base, model, freqs, amps)
    fd, (linear, quadratic) = _linearised_and_time_domain(model, platform, beam, h, freqs, amps, 2, 3,
                                                          (None, "quadratic"))
    assert linear == pytest.approx(fd, rel=0.01)
    assert quadratic == pytest.approx(fd, rel=0.05)


OK_MEMBER = 'name="p1", end_a=[-10.0, 0.0, -17.0], end_b=[10.0, 0.0, -17.0], diameter=1.6, drag_coefficient=0.63'


@pytest.mark.parametrize("members, needle", [
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[0.0, 0.0, -5.0], diameter=1.0}]', "a member needs a length"),
    ('[{name="a", end_a=[0.0, 0.0, 1.0], end_b=[5.0, 0.0, 2.0], diameter=1.0, drag_coefficient=1.0}]',
     "nothing of it is wetted"),
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1.0, drag_coefficient=1.0, '
     'potential_flow=true, added_mass_coefficient=1.0}]', "with potential_flow = true"),
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1.0, potential_flow=true}]',
     "adds nothing"),
    (f'[{{{OK_MEMBER}}}, {{{OK_MEMBER}}}]', "name 'p1' twice"),
    ('[{name="a", end_a=[0.0, 0.0, nan], end_b=[5.0, 0.0, -5.0], diameter=1.0}]', "platform.members[1].end_a"),
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1.0, drag_coefficient=-1.0}]',
     "drag_coefficient = -1.0 is not allowed"),
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1e6}]', "diameter = 1000000.0"),
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1.0, cd=1.0}]', "unknown config key"),
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1.0, end_drag_coefficients=[1.0, 2.0, 3.0]}]',
     "end_drag_coefficients"),
    ('[{name="a", end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1.0, end_drag_coefficients=[-1.0, 0.0]}]',
     "end_drag_coefficients = [-1.0, 0.0]"),
    ('[{name="a", end_a=[0.0, 0.0], end_b=[5.0, 0.0, -5.0], diameter=1.0}]', "end_a"),
    ('[{end_a=[0.0, 0.0, -5.0], end_b=[5.0, 0.0, -5.0], diameter=1.0, drag_coefficient=1.0}, '
     '{end_a=[5.0, 0.0, -5.0], end_b=[0.0, 0.0, -5.0], diameter=1.0, drag_coefficient=0.5}]', "its drag would count twice"),
    ('[{name="a", end_a=[0.0, 0.0, -60.0], end_b=[0.0, 0.0, 5.0], diameter=1.0, drag_coefficient=1.0, '
     'strip_length=1e-3}]', "strips, more than 20000"),
    ('[{name="a", end_a=[-5000.0, 0.0, -50.0], end_b=[5000.0, 0.0, -50.0], diameter=6.0, drag_coefficient=1.0}]',
     "at most 1000 m"),
    ('[{name="a", end_a=[0.0, 0.0, -1e-6], end_b=[60.0, 0.0, -1e-6], diameter=6.0, drag_coefficient=1.0}]',
     "reaches above the still-water level"),
    ('[{name="a", end_a=[0.0, 0.0, -1.0], end_b=[60.0, 0.0, 1.0], diameter=1.0, drag_coefficient=1.0}]',
     "within 60° of the vertical"),
    ('[{name="a", end_a=[0.0, 0.0, -10.0], end_b=[0.0, 0.0, 5.0], diameter=200.0, drag_coefficient=1.0}]',
     "strip theory needs a slender member"),
    ('[{name="a", end_a=[30.0, 0.0, -59.0], end_b=[30.0, 0.0, 5.0], diameter=6.0, potential_flow=true, '
     'end_drag_coefficients=[0.0, 9.6]}]', "that end is dry"),
])
def test_bad_members_are_refused_naming_the_key(members, needle):
    from semisub.config import load_config
    from semisub.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        load_config(CHAPTER5, [f"platform.members={members}"])
    assert needle in str(info.value) and "\n" not in str(info.value), str(info.value)


CHAPTER5 = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples" / "chapter5.toml"


def test_a_member_below_the_sea_bed_is_refused_in_one_line_by_the_cli(tmp_path):
    """The depth is the hydrodynamics' (water_depth 200 m): a pontoon at −250 m is refused with exit 2."""
    import subprocess
    import sys

    m = '[{name="deep", end_a=[0.0, 0.0, -250.0], end_b=[5.0, 0.0, -250.0], diameter=1.0, drag_coefficient=1.0}]'
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", "modes", str(CHAPTER5), "--set",
                           f"platform.members={m}", "--set", "hydrodynamics.water_depth=200.0"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "platform.members[1] 'deep' reaches z = -250 m, below the sea bed" in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_members_change_the_model_and_an_empty_table_is_none():
    """A strip-theory pontoon adds its added mass to the design model's mass matrix (ρC_aV in
    heave-like directions; here surge and pitch of the Chapter 5 platform), and its drag to the
    damping; ``members = []`` is the model without."""
    from semisub.config import load_config
    from semisub.plant import Plant

    bare = Plant(load_config(CHAPTER5)).model()
    cfg = load_config(CHAPTER5, [f"platform.members=[{{{OK_MEMBER.replace('-17.0', '-60.0')}}}]".replace(
        "[-10.0, 0.0", "[0.0, -10.0").replace("[10.0, 0.0", "[0.0, 10.0")])
    with_m = Plant(cfg).model()
    vol = np.pi * 0.8**2 * 20
    # a pontoon along y at x = 0: surge across its axis (ρC_aV), pitch about O at its depth below O
    assert with_m.eom.mass[0, 0] - bare.eom.mass[0, 0] == pytest.approx(RHO * vol, rel=1e-9)
    assert with_m.eom.damping[0, 0] > bare.eom.damping[0, 0]


def test_the_drag_about_a_current_matches_monte_carlo_and_the_steady_limits():
    """With a mean relative velocity μ: E[|V|I + VVᵀ/|V|] and E[|V|V] within 0.5 % and 1 % of Monte
    Carlo (3·10⁶ samples); the axial closed forms against quadrature of the normal density (1e-8);
    a steady current alone: the force c|U|U and the damping c(|U|I + UUᵀ/|U|) exactly."""
    from scipy import integrate, stats

    from semisub.hydro.morison import axial_drag_with_mean, equivalent_drag_with_mean

    rng = np.random.default_rng(2)
    for mu, cov in ((np.array([0.5, 0.0]), np.array([[1.0, 0.2], [0.2, 0.4]])),
                    (np.array([2.0, 1.0]), np.array([[0.3, 0.1], [0.1, 0.2]]))):
        v = mu + rng.standard_normal((3_000_000, 2)) @ np.linalg.cholesky(cov).T
        sp = np.linalg.norm(v, axis=1)
        mc = (sp[:, None, None] * np.eye(2) + v[:, :, None] * v[:, None, :] / sp[:, None, None]).mean(axis=0)
        b, f = equivalent_drag_with_mean(mu[None], cov[None])
        assert np.abs(b[0] - mc).max() < 5e-3 * np.abs(mc).max()
        assert np.abs(f[0] - (sp[:, None] * v).mean(axis=0)).max() < 1e-2 * np.abs(f[0]).max()
    for mu, sg in ((0.3, 1.0), (-1.0, 0.5), (2.0, 0.1)):
        pdf = stats.norm(mu, sg).pdf
        lo, hi = mu - 12 * sg, mu + 12 * sg
        cut = [0.0] if lo < 0 < hi else None
        e2 = 2 * integrate.quad(lambda x: abs(x) * pdf(x), lo, hi, points=cut, epsabs=1e-13, epsrel=1e-12)[0]
        evv = integrate.quad(lambda x: abs(x) * x * pdf(x), lo, hi, points=cut, epsabs=1e-13, epsrel=1e-12)[0]
        b, f = axial_drag_with_mean(np.array([mu]), np.array([sg]))
        assert b[0] == pytest.approx(e2, rel=1e-8) and f[0] == pytest.approx(evv, rel=1e-8)
    u = np.array([[0.6, -0.8]])
    b, f = equivalent_drag_with_mean(u, np.zeros((1, 2, 2)))
    np.testing.assert_allclose(f[0], 1.0 * u[0], rtol=1e-12)
    np.testing.assert_allclose(b[0], np.eye(2) + np.outer(u[0], u[0]), rtol=1e-12)


def _moored_leg(current: float):
    """A surge-only platform on a 2e5 N/m spring with one vertical drag leg (D 4 m, C_D 1.2, 25 m
    draft), in a current along x."""
    from semisub.structure.beam import assemble_beam
    from semisub.structure.platform import Platform

    mem = Member((0, 0, -25.0), (0, 0, 5.0), 4.0, drag=1.2, potential=False, added_mass=1.0)
    model = MorisonModel((mem,), RHO, G, 300.0, current=(current, 0.0, 0.0))
    w = np.linspace(0.05, 2.0, 40)
    z6 = np.zeros((w.size, 6, 6))
    k = np.zeros((6, 6))
    k[0, 0] = 2e5
    base = TabulatedHydrodynamics(w, z6, z6, np.zeros((w.size, 6), complex), k, source="file")
    return model, base, Platform(4e5, 1e10, 1e10, 1e10, dofs=("surge",)), assemble_beam(2, 1.0, 1.0, 1e-3, 0.0)


def test_a_current_adds_its_mean_drag_and_damps_the_waves_response_as_the_quadratic_drag_does():
    """The leg in Hs 4 m waves with a 0.6 m/s current: the linearised surge RMS against the time
    domain with the quadratic drag of U + v_r (7 %; 5.0 % here, the linearisation low as without a
    current; the current's mean drag F̄ taken to the statics);
    F̄ above ½ρC_DDL U|U| (the waves add to it) and the current raises the linear damping."""
    from semisub.loads import linearise_members

    freqs, amps = _sea(100)
    model, base, platform, beam = _moored_leg(0.6)
    h = linearise_members(platform, beam, base, model, freqs, amps)
    m0, b0, p0, be0 = _moored_leg(0.0)
    h0 = linearise_members(p0, be0, b0, m0, freqs, amps)
    assert h.viscous_damping[0, 0] > h0.viscous_damping[0, 0]
    steady = 0.5 * RHO * 1.2 * 4.0 * 25.0 * 0.6**2
    assert steady < h.current_force[0] < 3 * steady
    fd, (quadratic,) = _linearised_and_time_domain(model, platform, beam, h, freqs, amps, 0, 5, ("quadratic",))
    assert quadratic == pytest.approx(fd, rel=0.07)  # 5.0 % measured


@pytest.mark.parametrize("override, needle", [
    (["current.speed=1.0"], "needs platform.members with a drag coefficient"),
    (["current.speed=-1.0"], "current.speed = -1.0"),
    (["current.speed=100.0"], "current.speed = 100.0"),
    (["current.heading=720.0"], "current.heading = 720.0"),
    (["current.profile='linear'"], "unknown config key"),
])
def test_bad_current_is_refused_naming_the_key(override, needle):
    from semisub.config import load_config
    from semisub.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        load_config(CHAPTER5, override)
    assert needle in str(info.value) and "\n" not in str(info.value), str(info.value)


def test_a_current_gives_the_platform_its_mean_offset_through_the_truth_plant():
    """A moored site platform with a drag leg in a 1 m/s current: the current is a load whose mean
    through the uncontrolled truth plant is K⁻¹F̄ (1e-6) and pushes downstream."""
    from semisub.config import load_config
    from semisub.dynamics.eom import equations_of_motion
    from semisub.experiment import Experiment
    from semisub.loads import _static
    from semisub.plant import Plant

    from .test_experiment import SITE, TINY

    leg = ('platform.members=[{name="leg", end_a=[30.0, 0.0, -59.0], end_b=[30.0, 0.0, 5.0], diameter=6.0, '
           'drag_coefficient=1.0}]')
    cfg = load_config(SITE, TINY + [leg, "current.speed=1.0", "platform.mooring_stiffness=[2e6, 0, 0, 0, 5e10, 0]"])
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    load = state.loads["current"]
    assert load.mean[0] > 0.5 * RHO * 1.0 * 6.0 * 59.0  # at least the steady drag ½ρC_D D L U²
    st = exp.load_statistics(state, None, load)
    eom = equations_of_motion(exp.plant.platform, exp.plant.beam, exp.plant.hydro, 0.5)
    x = _static(eom.stiffness, load.mean, [])
    n = exp.n
    np.testing.assert_allclose(st.mean[n: 2 * n], x, rtol=1e-6, atol=1e-9 * np.abs(x).max())
    assert x[0] > 0


# -- the platform's own quadratic drag (platform.quadratic_damping, HydroDyn's AddBQuad) ------------

def test_the_platforms_quadratic_drag_linearises_to_the_least_squares_fit_of_correlated_velocities():
    """B_eq = B_q diag(√(8/π) σ_j) (Stein's lemma) against an independent least-squares fit of
    ``−B_q |ẋ| ẋ`` on 400 000 samples of the same correlated Gaussian velocities, off-diagonal
    terms of B_q included (1 %: the sampling)."""
    bq = np.zeros((6, 6))
    bq[0, 0], bq[2, 2], bq[4, 4], bq[0, 4], bq[4, 0] = 3e5, 2e6, 4e9, 1e7, 5e6
    model = MorisonModel((), RHO, G, 200.0, quadratic_damping=tuple(map(tuple, bq)))
    rng = np.random.default_rng(7)
    freqs, amps = np.linspace(0.3, 1.2, 8), rng.uniform(0.2, 1.0, 8)
    vel = (rng.standard_normal((8, 6)) + 1j * rng.standard_normal((8, 6))) * np.array([0.3, 0, 0.2, 0, 0.01, 0])
    lin = model.linearise(amps, freqs, vel)
    cov = np.einsum("c,ca,cb->ab", 0.5 * amps**2, vel, vel.conj()).real
    keep = [0, 2, 4]
    x = np.zeros((400_000, 6))
    x[:, keep] = rng.multivariate_normal(np.zeros(3), cov[np.ix_(keep, keep)], 400_000)
    f = -(np.abs(x) * x) @ bq.T
    fit = -np.linalg.lstsq(x[:, keep], f, rcond=None)[0].T  # f ≈ −B x
    np.testing.assert_allclose(lin.rigid[:, keep], fit, rtol=0.01, atol=0.01 * np.abs(fit).max())
    assert lin.rigid_rms[keep] == pytest.approx(np.sqrt(np.diag(cov)[keep]), rel=1e-12)
    np.testing.assert_allclose(model.damping(lin), lin.rigid, rtol=1e-12)  # no members: the platform's alone


def _quadratic_spar(b33: float = 6.0 * 0.5 * RHO * np.pi * 25):
    """The spar of :func:`_spar` with no heave plate, its heave damped by ``platform.quadratic_damping``
    B₃₃ alone (by default the plate's ½ρC_D A of C_D 6 on the spar's own velocity)."""
    from semisub.structure.beam import assemble_beam
    from semisub.structure.platform import Platform

    bq = np.zeros((6, 6))
    bq[2, 2] = b33
    mem = Member((0, 0, -30.0), (0, 0, 5.0), 10.0, drag=0.0, potential=False)
    model = MorisonModel((mem,), RHO, G, 300.0, quadratic_damping=tuple(map(tuple, bq)))
    vol = np.pi * 25 * 30
    w = np.linspace(0.1, 2.0, 40)
    z6 = np.zeros((w.size, 6, 6))
    base = TabulatedHydrodynamics(w, z6, z6, np.zeros((w.size, 6), complex), np.zeros((6, 6)), source="file")
    return model, base, Platform(RHO * vol, 1e10, 1e10, 1e10, dofs=("heave",)), assemble_beam(2, 1.0, 1.0, 1e-3, 0.0)


def test_the_platforms_quadratic_drag_is_a_fixed_point_of_the_response_and_checks_in_the_time_domain():
    """The spar heaving at resonance on the platform's own quadratic drag alone: recomputed from the
    response it gives, B_eq = √(8/π) σ_ẋ B₃₃ (1e-3); the time-domain run with the quadratic drag
    itself within 5 % of the linearised frequency domain, the linear run within 1 %."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.loads import linearise_members

    model, base, platform, beam = _quadratic_spar()
    freqs, amps = _sea()
    h = linearise_members(platform, beam, base, model, freqs, amps)
    assert h.iterations > 1
    sig2 = 0.0
    for w, a in zip(freqs, amps):
        eom = equations_of_motion(platform, beam, h, float(w))
        x = np.linalg.solve(eom.stiffness - w**2 * eom.mass + 1j * w * eom.damping, eom.excitation)
        sig2 += 0.5 * a**2 * abs(w * x[0]) ** 2
    b33 = model.quadratic[2, 2]
    assert h.viscous_damping[2, 2] == pytest.approx(np.sqrt(8 / np.pi) * b33 * np.sqrt(sig2), rel=1e-3)
    assert h.linearisation.rigid_rms[2] == pytest.approx(np.sqrt(sig2), rel=1e-3)
    fd, (linear, quadratic) = _linearised_and_time_domain(model, platform, beam, h, freqs, amps, 2, 3,
                                                          (None, "quadratic"))
    assert linear == pytest.approx(fd, rel=0.01)
    assert quadratic == pytest.approx(fd, rel=0.05)


def test_a_platform_quadratic_drag_of_the_wrong_shape_is_refused():
    with pytest.raises(HydrodynamicsError, match=r"quadratic_damping has shape \(3, 3\)"):
        MorisonModel((), RHO, G, 200.0, quadratic_damping=((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0)))


@pytest.mark.parametrize("value, needle", [
    ("[1.0, 2.0]", "platform.quadratic_damping has shape (2,)"),
    ("[0.0, 0.0, -1e5, 0.0, 0.0, 0.0]", "platform.quadratic_damping is not allowed: it is not positive semi-definite"),
    ("[0.0, 0.0, nan, 0.0, 0.0, 0.0]", "platform.quadratic_damping = nan is not allowed"),
    ('"big"', "platform.quadratic_damping"),
    ("[[1.0, 0.0], [0.0, 1.0]]", "platform.quadratic_damping has 2 rows: a 6×6 matrix needs six rows of six"),
    ("[[1,0,0,0,0,0], 1, 0, 0, 0, 0]", "platform.quadratic_damping mixes numbers and rows (entry 2 is 1)"),
    ("[[1,0,0,0,0,0],[0,1,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]]",
     "platform.quadratic_damping row 2 has 5 values"),
    ("[[true,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]]",
     "must be a number"),
])
def test_a_bad_platform_quadratic_drag_is_refused_naming_the_key(value, needle):
    from semisub.config import load_config
    from semisub.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        load_config(CHAPTER5, [f"platform.quadratic_damping={value}"])
    assert needle in str(info.value) and "\n" not in str(info.value), str(info.value)


def test_a_platform_quadratic_drag_alone_damps_the_configured_model():
    """Without members, ``platform.quadratic_damping`` on pitch gives the Chapter 5 platform a
    pitch damping, linearised in its sea: the viscous damping is B_eq's and only on pitch."""
    from semisub.config import load_config
    from semisub.plant import Plant

    cfg = load_config(CHAPTER5, ['hydrodynamics.source="fitted"',
                                 "platform.quadratic_damping=[0.0, 0.0, 0.0, 0.0, 5e10, 0.0]"])
    h = Plant(cfg).hydro
    b = h.viscous_damping
    assert b[4, 4] > 0 and np.count_nonzero(b) == 1
    assert b[4, 4] == pytest.approx(np.sqrt(8 / np.pi) * 5e10 * h.linearisation.rigid_rms[4], rel=1e-12)


def test_the_time_domain_force_of_a_platform_quadratic_drag_alone_is_its_nonlinear_remainder():
    """With no members, the time-domain correction at a velocity ẋ is exactly ``B_eq ẋ − B_q(|ẋ| ẋ)``
    on the kept DOFs (B_q coupling surge and pitch), whatever the sea (the drag is on the platform's
    own velocity)."""
    from semisub.simulate.drag import QuadraticDrag

    bq = np.zeros((6, 6))
    bq[0, 0], bq[4, 4], bq[0, 4], bq[4, 0] = 9.23e5, 1.68e10, -8.92e6, -8.92e6
    model = MorisonModel((), RHO, G, 200.0, quadratic_damping=tuple(map(tuple, bq)))
    freqs, amps = _sea(40)
    vel = np.zeros((freqs.size, 6), complex)
    vel[:, 0], vel[:, 4] = 0.3j * freqs, 0.01j * freqs
    lin = model.linearise(amps, freqs, vel)
    idx = [0, 2, 4]
    t = np.arange(0.0, 10.0, 0.1)
    quad = QuadraticDrag(model, lin, idx, freqs, amps, np.zeros(freqs.size), t)
    for k, v in ((0, np.array([0.2, -0.1, 0.01])), (57, np.array([-0.5, 0.3, -0.02]))):
        sel = np.ix_(idx, idx)
        expect = lin.rigid[sel] @ v - bq[sel] @ (np.abs(v) * v)
        np.testing.assert_allclose(quad.force(k, v), expect, rtol=1e-12)


def test_an_absurd_platform_quadratic_drag_is_refused_naming_its_key():
    """1e300 and 1e-320 N·s²/m² on surge (beyond any hull's; the second a denormal that stalls the
    fixed point) and a skew B_q whose symmetric part passes but which feeds energy in: refused when
    the configuration loads, in one line naming platform.quadratic_damping."""
    from semisub.config import load_config
    from semisub.errors import ConfigError

    skew = "[[1e6,0,0,0,5e9,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[-5e9,0,0,0,1e10,0],[0,0,0,0,0,0]]"
    for value, needle in (("[1e300, 0.0, 0.0, 0.0, 0.0, 0.0]", "within [1e-06, 1e+14]"),
                          ("[1e-320, 0.0, 0.0, 0.0, 0.0, 0.0]", "within [1e-06, 1e+14]"),
                          (skew, "not symmetric")):
        with pytest.raises(ConfigError) as info:
            load_config(CHAPTER5, ['hydrodynamics.source="fitted"', f"platform.quadratic_damping={value}"])
        msg = str(info.value)
        assert msg.startswith("platform.quadratic_damping") and needle in msg and "\n" not in msg, msg


def _pair_matrix(b11: float, b55: float, b15: float, b51: float) -> str:
    rows = [[0.0] * 6 for _ in range(6)]
    rows[0][0], rows[4][4], rows[0][4], rows[4][0] = b11, b55, b15, b51
    return "[" + ", ".join("[" + ", ".join(f"{v:g}" for v in r) + "]" for r in rows) + "]"


@pytest.mark.parametrize("key", ["platform.quadratic_damping", "platform.mooring_stiffness"])
def test_an_asymmetry_is_judged_on_its_own_pairs_scale_not_the_largest_entry(key):
    """Issue 38, case 3: surge–pitch entries 10 % of √(B₁₁B₅₅) apart (1e8 against 1e9) were 1e-4 of the
    largest entry (1e12, pitch's, in other units) and passed; on the pair's own scale they are refused.
    The same coupling, symmetric, loads; an entry that makes the matrix indefinite only once scaled by
    its diagonal (|B₁₅| > √(B₁₁B₅₅)) is refused as not positive semi-definite."""
    from semisub.config import load_config
    from semisub.errors import ConfigError

    base = ['hydrodynamics.source="fitted"']
    with pytest.raises(ConfigError) as info:
        load_config(CHAPTER5, base + [f"{key}={_pair_matrix(1e6, 1e12, 2e8, 1e8)}"])
    msg = str(info.value)
    assert msg.startswith(key) and "not symmetric (surge–pitch =" in msg and "\n" not in msg, msg
    load_config(CHAPTER5, base + [f"{key}={_pair_matrix(1e6, 1e12, 2e8, 2e8)}"])
    with pytest.raises(ConfigError, match="not positive semi-definite"):  # 1.1e9 > √(1e6 · 1e12) = 1e9
        load_config(CHAPTER5, base + [f"{key}={_pair_matrix(1e6, 1e12, 1.1e9, 1.1e9)}"])


@pytest.mark.parametrize("key", ["platform.quadratic_damping", "platform.added_damping"])
def test_a_damping_on_a_dof_the_model_does_not_keep_is_refused_not_dropped(key):
    """Issue 38, case 3: the Chapter 5 model keeps surge and pitch; a damping on heave (or coupling
    heave to pitch) would be dropped without a word.  Refused naming the entry, its DOFs and the rule."""
    from semisub.config import load_config
    from semisub.errors import ConfigError

    coupled = [[0.0] * 6 for _ in range(6)]
    coupled[2][2], coupled[4][4], coupled[2][4], coupled[4][2] = 1e6, 1e10, 1e3, 1e3
    text = "[" + ", ".join("[" + ", ".join(f"{v:g}" for v in r) + "]" for r in coupled) + "]"
    for value, entry in (("[0.0, 0.0, 1e6, 0.0, 0.0, 0.0]", " heave–heave entry = 1e+06"),
                         (text, " heave–heave entry = 1e+06")):
        with pytest.raises(ConfigError) as info:
            load_config(CHAPTER5, ['hydrodynamics.source="fitted"', f"{key}={value}"])
        msg = str(info.value)
        assert msg.startswith(key + entry) and "does not keep heave" in msg and "\n" not in msg, msg


@pytest.mark.parametrize("key", ["platform.mooring_stiffness", "platform.added_damping"])
def test_an_implausibly_large_platform_matrix_is_refused_as_such(key):
    """Issue 38 (unclear): mooring_stiffness = [1e30, …] was answered with the advice for a zero
    stiffness (an unmoored DOF); it is refused for its size, naming the bound."""
    from semisub.config import load_config
    from semisub.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        load_config(CHAPTER5, ['hydrodynamics.source="fitted"', f"{key}=[1e30, 0.0, 0.0, 0.0, 0.0, 0.0]"])
    msg = str(info.value)
    assert msg.startswith(f"{key} has an entry of magnitude 1e+30") and "at most 1e+13" in msg, msg
