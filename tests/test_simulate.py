"""Section 4.5 discrete time and the Section 5.3 simulation, against scipy/python-control."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest
from scipy import linalg, signal

from semisub import load_config, segment_model
from semisub.design import design_segment
from semisub.errors import SimulationError
from semisub.run import simulate_segment
from semisub.scenario import measurement_noise_rms, scenario_forces
from semisub.simulate import DiscreteSystem, euler, open_loop_system, simulate_lti, zoh

from .conftest import EXAMPLE


def test_zoh_matches_cont2discrete_and_handles_a_zero_eigenvalue():
    a = np.array([[-0.00047, 0.212], [-0.212, -0.00047]])
    phi, gam = zoh(a, 0.05)
    ref = signal.cont2discrete((a, np.eye(2), np.eye(2), np.zeros((2, 2))), 0.05, method="zoh")
    assert np.allclose(phi, ref[0]) and np.allclose(gam, ref[1])
    assert np.allclose(gam, (phi - np.eye(2)) @ linalg.inv(a))  # Eq. 4.65b
    phi0, gam0 = zoh(np.array([[0.0, 0.1], [0.0, -0.04]]), 0.5)  # singular: no inverse needed
    ref0 = signal.cont2discrete((np.array([[0.0, 0.1], [0.0, -0.04]]), np.eye(2), np.eye(2), np.zeros((2, 2))), 0.5)
    assert np.allclose(gam0, ref0[1])


def test_euler_form_and_its_refusal():
    phi, gam = euler(np.array([[-0.04]]), 0.01)
    assert phi[0, 0] == pytest.approx(1 - 0.04 * 0.01) and gam[0, 0] == 0.01  # Eq. 4.64a
    assert euler(np.array([[0.0]]), 10.0)[0][0, 0] == 1.0  # λ = 0: exact, accepted
    with pytest.raises(SimulationError, match=r"\|1 \+ λT\|"):
        euler(np.array([[-30.0]]), 0.1)
    with pytest.raises(SimulationError, match="time_step"):
        zoh(np.eye(1), 0.0)


@pytest.mark.parametrize("seed", [0, 1])
def test_modal_simulator_equals_dlsim(seed):
    rng = np.random.default_rng(seed)
    n = 12
    a = rng.standard_normal((n, n))
    a *= 0.995 / np.abs(linalg.eigvals(a)).max()
    b, c = rng.standard_normal((n, 3)), rng.standard_normal((2, n))
    d = rng.standard_normal((2, 3))
    u = rng.standard_normal((3, 500))
    x0 = rng.standard_normal(n)
    sys = DiscreteSystem(a, b, c, d, 0.1)
    xs, ys = simulate_lti(sys, u, x0)
    _, yr, xr = signal.dlsim((a, b, c, d, 0.1), u.T, x0=x0)
    assert np.allclose(ys, yr.T, rtol=1e-9, atol=1e-9 * np.abs(yr).max())
    assert np.allclose(xs, xr.T, rtol=1e-9, atol=1e-9 * np.abs(xr).max())
    xl, yl = simulate_lti(sys, u, x0, method="loop")
    assert np.allclose(yl, ys, atol=1e-9 * np.abs(yr).max())


@pytest.fixture(scope="module")
def short_design():
    cfg = load_config(EXAMPLE, ["simulation.duration=30"])
    m = segment_model(cfg)
    nr = measurement_noise_rms(m)
    return design_segment(m, nr), nr


def test_closed_loop_trajectory_equals_python_control(short_design):
    design, nr = short_design
    res = simulate_segment(design, noise_rms=nr)
    sys = design.closed_loop(0.01, "exact")
    noise = res.forces.unit_noise * nr[:, None]
    u = np.vstack([res.forces.actual, res.forces.estimated, noise])
    ref = ct.forced_response(ct.ss(sys.a, sys.b, sys.c, sys.d, 0.01), T=res.forces.t, U=u).outputs
    n = design.model.eom.n_dof
    got = np.vstack([res.displacement["controlled"], res.velocity["controlled"]])
    want = np.vstack([ref[n:2 * n], ref[:n]])
    scale = np.abs(want).max(axis=1, keepdims=True)
    assert np.all(np.abs(got - want) <= 1e-9 * scale)


def test_steady_state_matches_the_frequency_response():
    # No unmodelled force and no noise: the observer tracks, and after the transients the
    # controlled plant answers the estimated sinusoid through the physical closed loop.
    cfg = load_config(EXAMPLE, ["simulation.duration=600", "scenario.unmodelled=none",
                                "observer.noise_fraction=0"])
    m = segment_model(cfg)
    d = design_segment(m, np.zeros(10))
    res = simulate_segment(d, noise_rms=np.zeros(10))
    n = m.eom.n_dof
    ss = m.state_space
    w = m.omega
    full = np.zeros((2 * n, 2 * n))
    full[:n] = d.imsc.physical_gain
    a_cl = ss.a + linalg.solve_triangular(ss.cholesky, full, lower=True)
    force = np.zeros(2 * n, complex)
    force[:n] = m.eom.excitation * m.amplitude
    resp = ss.to_physical(linalg.solve(1j * w * np.eye(2 * n) - a_cl, linalg.solve_triangular(ss.cholesky, force, lower=True)))
    tail = res.forces.t > 450
    for k, name in ((1, "pitch"), (2, "q1")):
        amp_sim = 0.5 * np.ptp(res.displacement["controlled"][k][tail])
        assert amp_sim == pytest.approx(abs(resp[n + k]), rel=0.01), name


def test_same_draws_for_both_runs_and_reproducible(short_design):
    design, nr = short_design
    a = simulate_segment(design, noise_rms=nr)
    b = simulate_segment(design, noise_rms=nr)
    assert np.array_equal(a.displacement["controlled"], b.displacement["controlled"])
    assert a.forces.random_phase == b.forces.random_phase
    # Same draws: the scenario drawn afresh from the seed is the one both runs used, and the
    # uncontrolled record is the open-loop plant driven by exactly that force.
    m = design.model
    fresh = scenario_forces(m, len(design.observer.sensors))
    assert np.array_equal(fresh.actual, a.forces.actual) and np.array_equal(fresh.unit_noise, a.forces.unit_noise)
    _, y = simulate_lti(open_loop_system(m.basis, design.observer.c_star, 0.01), fresh.actual, method="loop")
    n = m.eom.n_dof
    scale = np.abs(y[n:2 * n]).max(axis=1, keepdims=True)
    assert np.all(np.abs(a.displacement["uncontrolled"] - y[n:2 * n]) <= 1e-9 * scale)


def test_band_random_unmodelled_force_has_the_requested_rms(short_design):
    design, _ = short_design
    f = simulate_segment(design, noise_rms=np.zeros(10)).forces
    n_rms = np.sqrt(np.mean((f.actual - f.estimated) ** 2, axis=1))[:2]
    e_rms = np.sqrt(np.mean(f.estimated**2, axis=1))[:2]
    assert n_rms / e_rms == pytest.approx([0.25, 0.25], rel=0.05)
    seg = design.model.partition.segment(2)
    assert np.all((f.band_frequencies > seg[0]) & (f.band_frequencies < seg[1]))


def test_sampling_interval_beyond_nyquist_is_refused():
    cfg = load_config(EXAMPLE, ["simulation.time_step=0.1"])
    m = segment_model(cfg)
    d = design_segment(m)
    with pytest.raises(SimulationError, match="Nyquist"):
        simulate_segment(d, noise_rms=np.zeros(10))


@pytest.mark.parametrize("unmodelled, tol", [("none", 2e-3), ("band_random", 3e-2)])
def test_the_noise_rule_is_the_simulated_steady_state(example_config, unmodelled, tol):
    """The measurement-noise level's clean RMS (issue 23: from the frequency domain, nothing
    simulated) against the modal plant simulated by simulate_lti from its periodic state under the
    same sinusoids for 3000 s: the cross terms of the band's components average out over the record."""
    from semisub.scenario import scenario_components, sensor_names, sensor_signal_rms
    from semisub.observer import measurement_matrix
    from semisub.simulate.frequency import periodic_state

    cfg = load_config(EXAMPLE, [f'scenario.unmodelled="{unmodelled}"'])
    m = segment_model(cfg)
    dt, t = 0.05, np.arange(0.0, 3000.0, 0.05)
    c_star = measurement_matrix(m.eom.dof_names, sensor_names(m)) @ m.basis.p
    ol = open_loop_system(m.basis, c_star, dt)
    sys = DiscreteSystem(ol.a, ol.b, c_star, np.zeros((c_star.shape[0], m.eom.n_dof)), dt)
    omega, phasors = scenario_components(m)
    u = np.real(phasors.T @ np.exp(1j * np.outer(omega, t)))
    _, y = simulate_lti(sys, u, periodic_state(sys, omega, phasors))
    simulated = np.sqrt(np.mean(y**2, axis=1))
    model = segment_model(load_config(EXAMPLE, [f'scenario.unmodelled="{unmodelled}"',
                                                "simulation.time_step=0.05"]))
    assert np.allclose(sensor_signal_rms(model), simulated, rtol=tol)


def test_the_scenario_components_are_the_scenario_definition(example_model):
    """scenario_components: the estimated force D h at Ω first, then the band, whose RMS per DOF is
    unmodelled_fraction × |D_j| h/√2 (what scenario_forces scales its band to, module docstring);
    and each component's modal response equals the general Schur solve (sinusoid_response)."""
    from semisub.scenario import _block_solve, scenario_components, sensor_names
    from semisub.observer import measurement_matrix
    from semisub.simulate.frequency import sinusoid_response

    m = example_model
    omega, phasors = scenario_components(m)
    d = np.asarray(m.eom.excitation)
    assert omega[0] == m.omega and np.allclose(phasors[0], d * m.amplitude, rtol=1e-15)
    band = np.sqrt(np.sum(np.abs(phasors[1:]) ** 2, axis=0) / 2)
    frac = m.settings.scenario.unmodelled_fraction
    assert np.allclose(band, frac * np.abs(d) * m.amplitude / np.sqrt(2), rtol=1e-12)
    c_star = measurement_matrix(m.eom.dof_names, sensor_names(m)) @ m.basis.p
    ol = open_loop_system(m.basis, c_star, 0.01)
    sys = DiscreteSystem(ol.a, ol.b, c_star, np.zeros((c_star.shape[0], m.eom.n_dof)), 0.01)
    fast = (c_star @ _block_solve(sys.a, sys.b @ phasors.T, np.exp(1j * omega * 0.01))).T
    assert np.allclose(fast, sinusoid_response(sys, omega, phasors), rtol=1e-9, atol=1e-12 * np.abs(fast).max())
    # the continuous modal response against the general complex solve of (iωI − Λ) x = Qᵀ U
    n = m.eom.n_dof
    cont = _block_solve(m.basis.lam, m.basis.q[:n].T @ phasors.T, 1j * omega)
    ref = np.stack([np.linalg.solve(1j * w * np.eye(m.basis.lam.shape[0]) - m.basis.lam, m.basis.q[:n].T @ u)
                    for w, u in zip(omega, phasors)], axis=1)
    assert np.allclose(cont, ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("duration", [40.0, 300.0, 2000.0])
def test_the_record_spread_is_the_spread_of_random_phase_records(duration):
    """record_rms_spread against a Monte Carlo of the same sum of sinusoids: 4000 phase draws, each
    record's RMS from a time grid of 25 points per shortest period; the spread agrees within the Monte
    Carlo's own error (and a record as long as the sea's period, 2π/Δω, has almost none)."""
    from semisub.simulate.frequency import record_rms_spread

    rng = np.random.default_rng(3)
    w = np.linspace(0.3, 1.2, 25)
    c = np.exp(-((w - 0.6) / 0.15) ** 2) + 0.05
    t = np.linspace(0.0, duration, int(duration * 4.8) + 1)
    draws = 2000
    phases = rng.uniform(0, 2 * np.pi, (draws, w.size))
    # x(t) = Re(Σ c e^{iθ} e^{iωt}): one matrix product for every draw
    x = np.real((c * np.exp(1j * phases)) @ np.exp(1j * np.outer(w, t)))
    rms = np.sqrt(np.trapezoid(x**2, t, axis=1) / duration)
    exact = np.sqrt(0.5 * np.sum(c**2))
    mc = np.std(rms / exact)
    predicted = record_rms_spread(c, w, duration)
    assert predicted == pytest.approx(mc, rel=0.08)  # MC error of a std over 2000 draws ≈ 1.6 %, plus first order
    period = 2 * np.pi / (w[1] - w[0])
    assert record_rms_spread(c, w, period) < 0.02 * record_rms_spread(c, w, 40.0)


def test_the_static_state_of_a_loop_with_an_integrator_holds_the_free_position_at_zero():
    """Two masses on a damper between them, the second on a spring to the ground, the first free
    (its position an integrator), sampled by scipy's zero-order hold: a constant force F on the
    sprung mass displaces it by F/k (closed form) and leaves the free one wherever it is (pinned, at
    zero); unpinned, the state is still a steady state with x₂ = F/k; a force on the free mass has
    no static state; a slow mode beside the integrator does not hide the static state; with a spring
    on both the solve is the direct (I − A)⁻¹ B u."""
    from scipy.signal import cont2discrete

    from semisub.simulate.discrete import DiscreteSystem
    from semisub.simulate.frequency import static_state

    m1, m2, c, k = 2.0, 3.0, 0.7, 5.0
    # state [x1, x2, v1, v2]; the damper between the masses, the spring from mass 2 to the ground
    a = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                  [0, 0, -c / m1, c / m1], [0, -k / m2, c / m2, -c / m2]], float)
    b = np.array([[0, 0], [0, 0], [1 / m1, 0], [0, 1 / m2]])
    ad, bd, *_ = cont2discrete((a, b, np.eye(4), np.zeros((4, 2))), 0.1, method="zoh")
    sys = DiscreteSystem(ad, bd, np.eye(4), np.zeros((4, 2)), 0.1)
    f = 4.0
    x = static_state(sys, np.array([0.0, f]), pinned=[0])
    np.testing.assert_allclose(x, [0.0, f / k, 0.0, 0.0], atol=1e-9)
    # unpinned, still a steady state of the loop
    y = static_state(sys, np.array([0.0, f]))
    np.testing.assert_allclose(ad @ y + bd @ [0.0, f], y, atol=1e-9)
    assert y[1] == pytest.approx(f / k, rel=1e-9) and abs(y[2]) + abs(y[3]) < 1e-9
    assert static_state(sys, np.array([1.0, 0.0])) is None
    # a slow mode beside the integrator (mass 1 held only by dampers of 1e-9 N·s/m to the ground and
    # to mass 2, itself damped: its velocity's eigenvalue 1 − 1e-10, as a tower's wind damping gives
    # an unmoored surge) is solved as a mode, not taken for a second integrator
    slow = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                     [0, 0, -2e-9 / m1, 1e-9 / m1], [0, -k / m2, 1e-9 / m2, -(c + 1e-9) / m2]], float)
    ad2, bd2, *_ = cont2discrete((slow, b, np.eye(4), np.zeros((4, 2))), 0.1, method="zoh")
    assert 0 < 1 - np.sort(np.abs(np.linalg.eigvals(ad2)))[-2] < 1e-9
    np.testing.assert_allclose(static_state(DiscreteSystem(ad2, bd2, np.eye(4), np.zeros((4, 2)), 0.1),
                                            np.array([0.0, f]), pinned=[0]), [0.0, f / k, 0.0, 0.0], atol=1e-7)
    # moored: a spring on mass 1 too makes I − A invertible, and the solve is the direct one
    a[2, 0] = -k / m1
    ad, bd, *_ = cont2discrete((a, b, np.eye(4), np.zeros((4, 2))), 0.1, method="zoh")
    sys = DiscreteSystem(ad, bd, np.eye(4), np.zeros((4, 2)), 0.1)
    u = np.array([1.0, f])
    np.testing.assert_allclose(static_state(sys, u), np.linalg.solve(np.eye(4) - ad, bd @ u), rtol=1e-12)
    np.testing.assert_allclose(static_state(sys, u)[:2], [1.0 / k, f / k], rtol=1e-9)


def test_a_stable_loop_has_its_static_state_however_ill_conditioned():
    """An asymptotically stable loop always has one steady state under a constant input. A strongly
    non-normal one (eigenvalues 0.5, a coupling of 1e13: cond(I − A) ≈ 4e26, beyond the cut that
    takes near-singular loops for integrators) got none, and `evaluate` stopped with a traceback on
    the floating examples' loads in the time domain. The closed form, by back substitution:
    x₂ = b₂/0.5, x₁ = (b₁ + 1e13 x₂)/0.5; a true integrator beside it still has none."""
    from semisub.simulate.discrete import DiscreteSystem
    from semisub.simulate.frequency import periodic_state, static_state

    a = np.array([[0.5, 1e13], [0.0, 0.5]])
    sys = DiscreteSystem(a, np.eye(2), np.eye(2), np.zeros((2, 2)), 0.1)
    x = static_state(sys, np.array([1.0, 1.0]))
    assert x is not None
    np.testing.assert_allclose(x, [(1.0 + 1e13 * 2.0) / 0.5, 2.0], rtol=1e-12)
    np.testing.assert_allclose(periodic_state(sys, np.array([0.0]), np.array([[1.0, 1.0]])), x, rtol=1e-12)
    # an integrator (eigenvalue 1) driven by the constant input: still no static state
    b = np.array([[1.0, 1e13], [0.0, 0.5]])
    assert static_state(DiscreteSystem(b, np.eye(2), np.eye(2), np.zeros((2, 2)), 0.1), np.array([1.0, 1.0])) is None


def test_the_grid_resolution_bound_is_what_a_sum_of_sinusoids_does_to_a_resonance():
    """Issue 38, cases 4–5: a lightly damped oscillator (ω_n = 0.36 rad/s, ζ = 0.2 %: the OC4 heave
    without drag) driven by a white spectrum sampled by equal components, the components' variance
    against the exact integral over offsets of the grid: it ranges over [tanh x, coth x] (x = πσ/Δ,
    Poisson's summation); :func:`grid_resolution` gives coth x − 1 for the displacement the resonance
    carries, nothing for a second, well damped oscillator the same input drives alone, and a grid at
    :func:`resolving_spacing` is resolved (None) to the tolerance it promises."""
    from scipy import linalg

    from semisub.dynamics.lti import DiscreteSystem
    from semisub.simulate.discrete import zoh
    from semisub.simulate.frequency import GRID_TOLERANCE, grid_resolution, resolving_spacing, sinusoid_response

    wn, zeta, dt = 0.36, 0.002, 0.05
    osc = lambda w, z: np.array([[-2 * z * w, -w**2], [1.0, 0.0]])  # noqa: E731  [velocity; displacement]
    a = linalg.block_diag(osc(wn, zeta), osc(0.5, 0.3))
    phi, gam = zoh(a, dt)

    def system(drive):
        return DiscreteSystem(phi, gam @ np.array(drive, float).reshape(4, 1), np.eye(4), np.zeros((4, 1)), dt)

    sigma = zeta * wn
    lo, hi = 0.1, 0.8

    def variance(sys, spacing, offset):
        w = np.arange(lo + offset * spacing, hi, spacing)
        y = sinusoid_response(sys, w, np.ones((w.size, 1)))
        return w, np.sum(np.abs(y) ** 2, axis=0) * spacing / 2  # S = 1/2 per rad/s: Σ|H|²|U|²/2, |U|² = Δ

    both = system([1.0, 0.0, 1.0, 0.0])
    exact = variance(both, sigma / 40, 0.0)[1]  # 40 components per half-width: the integral to 1e-9
    gap = 3.0 * sigma
    x = np.pi * sigma / gap
    ratios = np.array([variance(system([1.0, 0, 0, 0]), gap, o)[1][1] / exact[1] for o in np.linspace(0, 1, 41)])
    assert ratios.max() == pytest.approx(1 / np.tanh(x), rel=0.02)   # the resonance dominates
    assert ratios.min() == pytest.approx(np.tanh(x), rel=0.05)
    ev = np.linalg.eigvals(phi)
    rows = np.eye(4)[[1, 3]]  # the two displacements
    w, var = variance(both, gap, 0.5)
    err, wr, s, d = grid_resolution(both, ev, w, np.sqrt(gap) * np.ones((w.size, 1)), rows, var[[1, 3]])
    assert (wr, s, d) == (pytest.approx(wn * np.sqrt(1 - zeta**2), rel=1e-6), pytest.approx(sigma, rel=1e-6),
                          pytest.approx(gap, rel=1e-9))
    assert 0.5 * (1 / np.tanh(x) - 1) <= err <= 1 / np.tanh(x) - 1
    other = system([0.0, 0.0, 1.0, 0.0])  # the input drives the damped oscillator only
    w, var = variance(other, gap, 0.5)
    assert grid_resolution(other, ev, w, np.sqrt(gap) * np.ones((w.size, 1)), rows, var[[1, 3]]) is None
    fine = resolving_spacing(sigma)
    w, var = variance(both, 0.99 * fine, 0.5)
    assert grid_resolution(both, ev, w, np.sqrt(0.99 * fine) * np.ones((w.size, 1)), rows, var[[1, 3]]) is None
    worst = max(abs(variance(system([1.0, 0, 0, 0]), fine, o)[1][1] / exact[1] - 1) for o in np.linspace(0, 1, 21))
    assert worst <= 1.05 * GRID_TOLERANCE  # resolved to the tolerance it promises


def _random_loop(n: int, seed: int, marginal: bool = False):
    """A random stable discrete loop of n states (with one marginal integrator ahead of it)."""
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, n))
    a = 0.98 * a / np.max(np.abs(linalg.eigvals(a)))
    if marginal:
        a = linalg.block_diag([[1.0]], a)
        a[0, 1:] = 0.05
    m = a.shape[0]
    return DiscreteSystem(a, rng.standard_normal((m, 3)), rng.standard_normal((4, m)), rng.standard_normal((4, 3)), 0.05)


@pytest.mark.parametrize("n", [3, 40, 240])
def test_one_schur_form_gives_the_loops_eigenvalues_waves_and_noise(n):
    """Issue 40: a loop's statistics from one real Schur form (semisub.simulate.frequency.loop_form)
    equal scipy's separate solvers: the eigenvalues (``eigvals``), the resolvent (a dense solve per
    frequency), the Stein equation P = T P Tᵀ + Q on the Schur form (``solve_discrete_lyapunov``)
    and the noise covariance over the stable subspace (the Lyapunov equation of the stable part,
    solved after scipy's own block-diagonalisation, here written out with ``solve_sylvester``)."""
    from semisub.simulate.frequency import loop_form, noise_covariance, schur_stein, sinusoid_response

    sys = _random_loop(n, n, marginal=True)
    form = loop_form(sys.a)
    ev = linalg.eigvals(sys.a)
    assert max(np.min(np.abs(ev - z)) for z in form.eigenvalues) < 1e-12
    assert form.stable == n  # the integrator (|z| = 1) is last
    omega = np.linspace(0.1, 3.0, 7)
    u = np.random.default_rng(1).standard_normal((7, 3)) + 0j
    direct = np.array([sys.c @ np.linalg.solve(np.exp(1j * w * sys.dt) * np.eye(n + 1) - sys.a, sys.b @ uk)
                       + sys.d @ uk for w, uk in zip(omega, u)])
    assert np.allclose(sinusoid_response(sys, omega, u, form), direct, rtol=1e-10, atol=1e-12 * np.abs(direct).max())
    q = np.random.default_rng(2).standard_normal((n, n))
    q = q @ q.T
    t11 = form.t[:n, :n]
    p = schur_stein(t11, q)
    assert np.allclose(p, linalg.solve_discrete_lyapunov(t11, q), rtol=1e-10, atol=1e-12 * np.abs(p).max())
    sig = np.diag([1.0, 2.0, 0.5])
    t, z = form.t, form.z
    x = linalg.solve_sylvester(t[:n, :n], -t[n:, n:], -t[:n, n:])
    zb = z.T @ (sys.b / form.scale[:, None])  # the form is of the balanced loop, D⁻¹ A D
    b1 = zb[:n] - x @ zb[n:]
    c1 = (sys.c * form.scale[None, :] @ z)[:, :n]
    ref = c1 @ linalg.solve_discrete_lyapunov(t[:n, :n], b1 @ sig @ b1.T) @ c1.T + sys.d @ sig @ sys.d.T
    assert np.allclose(noise_covariance(sys, sig, form=form), ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
    assert np.allclose(noise_covariance(sys, sig), noise_covariance(sys, sig, form=form), rtol=1e-13, atol=0)


def test_a_discrete_systems_frequency_response_is_python_controls():
    """``DiscreteSystem.frequency_response`` (one Schur form) against python-control's evaluation of
    the same system at e^{iωT}, every output and input."""
    sys = _random_loop(30, 5)
    omega = np.array([0.05, 0.7, 2.0, 9.0])
    ref = ct.ss(sys.a, sys.b, sys.c, sys.d, sys.dt)(np.exp(1j * omega * sys.dt))  # (outputs, inputs, ω)
    assert np.allclose(sys.frequency_response(omega), np.moveaxis(ref, -1, 0), rtol=1e-10, atol=1e-12)


def test_a_loops_statistics_do_not_depend_on_the_units_of_its_states():
    """Issue 40: the output covariance under noise, the response to a sinusoid and the steady
    periodic state are invariant to a change of the states' units (a diagonal similarity of ten decades, as a truth loop's metres,
    radiation states and controller states have), also with a lightly damped mode (|z| = 1 − 1e-5).
    Without balancing, the Lyapunov solution of such a loop lost all its digits (a noise variance
    of the whole-sea IMSC's loop off by 1e4); the reference is the well-scaled loop's."""
    from semisub.simulate.frequency import noise_covariance, sinusoid_response

    rng = np.random.default_rng(11)
    n = 60
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    r = np.exp(-np.concatenate([[1e-5], rng.uniform(1e-3, 0.2, n // 2 - 1)]))
    th = rng.uniform(0.01, 2.5, n // 2)
    blocks = [rk * np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]]) for rk, t in zip(r, th)]
    a = q @ (linalg.block_diag(*blocks) + np.triu(0.3 * rng.standard_normal((n, n)), 2)) @ q.T
    b, c = rng.standard_normal((n, 2)), rng.standard_normal((3, n))
    well = DiscreteSystem(a, b, c, np.zeros((3, 2)), 0.05)
    sig = np.diag([1.0, 0.3])
    ref = c @ linalg.solve_discrete_lyapunov(a, b @ sig @ b.T) @ c.T
    d = np.logspace(-5, 5, n)[rng.permutation(n)]
    scaled = DiscreteSystem(a * (1 / d)[:, None] * d[None, :], b / d[:, None], c * d[None, :], well.d, 0.05)
    assert np.allclose(noise_covariance(scaled, sig), ref, rtol=1e-7, atol=1e-9 * np.abs(ref).max())
    omega, u = np.array([0.3, 1.7]), np.ones((2, 2), complex)
    assert np.allclose(sinusoid_response(scaled, omega, u), sinusoid_response(well, omega, u), rtol=1e-8)
    assert np.allclose(scaled.frequency_response(omega), well.frequency_response(omega), rtol=1e-8)
    # the steady periodic state a time-domain run starts from (unbalanced, some states were off by 3×)
    from semisub.simulate.frequency import periodic_state

    u = rng.standard_normal((2, 2)) + 1j * rng.standard_normal((2, 2))
    ref = periodic_state(well, omega, u)
    assert np.allclose(d * periodic_state(scaled, omega, u), ref, rtol=1e-9, atol=0)


@pytest.mark.parametrize("m, n", [(7, 5), (65, 64), (200, 130), (131, 270)])
def test_the_recursive_triangular_sylvester_solver_is_lapacks_and_scipys(m, n):
    """Issue 40: the blocked recursion (``triangular_sylvester``, ``triangular_lyapunov``) solves
    A X + X Bᵀ = C on real Schur forms with 2 × 2 blocks everywhere, including where the recursion
    would cut one (orders above the 64 of its leaves), equal to scipy's ``solve_sylvester`` (its own
    Schur forms and dtrsyl) and, for the Lyapunov case, ``solve_continuous_lyapunov``."""
    from semisub.simulate.frequency import triangular_lyapunov, triangular_sylvester

    rng = np.random.default_rng(m + n)

    def schur_form(k):
        t, _ = linalg.schur(rng.standard_normal((k, k)) - 4.0 * np.eye(k))  # complex pairs: 2 × 2 blocks
        return t

    a, b, c = schur_form(m), schur_form(n), rng.standard_normal((m, n))
    assert np.count_nonzero(np.diag(a, -1)) > m // 4  # many 2 × 2 blocks
    x = triangular_sylvester(a, b, c)
    ref = linalg.solve_sylvester(a, b.T, c)
    assert np.allclose(x, ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
    q = c @ c.T
    xl = triangular_lyapunov(a, q)
    refl = linalg.solve_continuous_lyapunov(a, q)
    assert np.allclose(xl, refl, rtol=1e-10, atol=1e-12 * np.abs(refl).max())
    assert np.allclose(xl, xl.T, rtol=0, atol=1e-12 * np.abs(refl).max())


def test_the_recursive_lyapunov_solver_keeps_lapacks_residual_on_an_ill_conditioned_loop():
    """Issue 40: on a lightly damped, non-normal Schur form (continuous eigenvalues to −1e-6 ± i ω,
    ‖X‖/‖C‖ ~ 1e9, as the bilinear map of a 926-state segment-bank loop gives) the recursion's
    residual of A X + X Aᵀ = C stays that of LAPACK's dtrsyl on the whole (within 3×); with the
    diagonal blocks left unsymmetrised it was 1e5 times larger."""
    from semisub.simulate.frequency import _dtrsyl, triangular_lyapunov

    rng = np.random.default_rng(3)
    n = 300
    re, im = -np.geomspace(1e-6, 1e-1, n // 2), rng.uniform(0.1, 3, n // 2)
    a = linalg.block_diag(*[np.array([[r, w], [-w, r]]) for r, w in zip(re, im)])
    a = a + 0.02 * np.triu(rng.standard_normal((n, n)), 2)
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    t, _ = linalg.schur(q @ a @ q.T)
    b = rng.standard_normal((n, 3))
    c = -b @ b.T

    def residual(x):
        return np.abs(t @ x + x @ t.T - c).max() / np.abs(c).max()

    x = triangular_lyapunov(t, c)
    assert np.abs(x).max() > 1e8 * np.abs(c).max()  # ill-conditioned indeed
    assert residual(x) < 3 * residual(_dtrsyl(t, t, c))
    assert np.array_equal(x, x.T)
