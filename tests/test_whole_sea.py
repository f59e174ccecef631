"""Whole-sea control (issue 12): the sea's force model, the frequency-domain statistics, the H2
pieces, and the evaluation's strategies on a coarse truth plant.

References: quadrature and Lyapunov equations (scipy), python-control's ``dlqr``/``dlqe``, the
time recursion (``scipy.signal.dlsim``), Monte-Carlo sampling, and the optimality of the H2
compensator against perturbed ones.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate, linalg, signal

from semisub.control.h2 import H2Problem, h2_controller, kalman_predictor_gain, lqr_gain
from semisub.dynamics.lti import DiscreteSystem, zoh
from semisub.sea.shaping import combined, fit_line_force_model, fit_shaping_filter, van_loan
from semisub.simulate.frequency import (mean_abs_product, noise_covariance, periodic_state,
                                        sinusoid_covariance, sinusoid_response)

from ._figcheck import checked_cli, read_log

ROOT = Path(__file__).resolve().parents[1]
WHOLE = ROOT / "examples" / "whole_spectrum.toml"


def _stable_system(rng, n=6, m=2, p=3, dt=0.1) -> DiscreteSystem:
    a = rng.standard_normal((n, n))
    a = a / (1.2 * np.max(np.abs(linalg.eigvals(a))))
    return DiscreteSystem(a, rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m)), dt)


def test_van_loan_matches_quadrature():
    rng = np.random.default_rng(1)
    a = rng.standard_normal((4, 4)) - 3 * np.eye(4)
    b = rng.standard_normal((4, 2))
    dt = 0.3
    phi, qd = van_loan(a, b, dt)
    ref, _ = integrate.quad_vec(lambda t: linalg.expm(a * t) @ b @ b.T @ linalg.expm(a.T * t), 0, dt, epsabs=1e-13)
    assert np.allclose(phi, linalg.expm(a * dt), atol=1e-12)
    assert np.allclose(qd, ref, rtol=1e-9, atol=1e-12)


def _sea(n_dof=2):
    """A Bretschneider-like wave spectrum and a smooth, phase-varying excitation on two DOFs."""
    w = np.linspace(0.15, 1.9, 400)
    wp = 0.45
    s = 5 / 16 * 4.0**2 * wp**4 / w**5 * np.exp(-1.25 * (wp / w) ** 4)
    x = np.column_stack([(1e6 + 3e5j * w) * np.exp(-0.5 * w), (4e7 - 2e7j * w) / (1 + w**2)])[:, :n_dof]
    return w, s, x


def test_shaping_filter_reproduces_the_force_spectrum():
    w, s, x = _sea()
    f = fit_shaping_filter(w, s, x, resonators=16)
    # the convention: one-sided density H Hᴴ/π integrates to the covariance of the continuous
    # system under unit white noise (continuous Lyapunov equation, an independent computation)
    p = linalg.solve_continuous_lyapunov(f.a, -f.b @ f.b.T)
    grid = np.concatenate([np.linspace(1e-3, 3.0, 6000), np.geomspace(3.0, 60.0, 800)[1:]])
    dens = f.density(grid)
    var_freq = integrate.trapezoid(dens[:, 0, 0].real, grid)
    assert var_freq == pytest.approx((f.c @ p @ f.c.T)[0, 0], rel=2e-3)
    # the fit: each DOF's variance within 3 %, its spectral density R² > 0.98, and the DOFs'
    # coherence (1 for the true, fully coherent long-crested force) above 0.9 near the peak
    true_var = integrate.trapezoid(np.abs(x) ** 2 * s[:, None], w, axis=0)
    fit_var = np.diag(f.c @ p @ f.c.T)
    assert np.allclose(fit_var / true_var, 1.0, atol=0.03)
    assert np.all(f.r2 > 0.98)
    band = (w > 0.35) & (w < 0.8)
    d = f.density(w[band])
    coh = np.abs(d[:, 0, 1]) ** 2 / (d[:, 0, 0].real * d[:, 1, 1].real)
    assert coh.min() > 0.9


def test_shaping_filter_refuses_bad_input():
    from semisub.errors import ModelError

    w, s, x = _sea()
    with pytest.raises(ModelError, match="resonators"):
        fit_shaping_filter(w, s, x, resonators=1)
    with pytest.raises(ModelError, match="no energy"):
        fit_shaping_filter(w, 0 * s, x)
    with pytest.raises(ModelError, match="increasing"):
        fit_shaping_filter(w[::-1], s, x)


def _lines(rng, q=400):
    """Independent sinusoids of a rank-2 load on 3 DOFs: a Kaimal-like decay of one direction and a
    second, differently directed component beside it, on a log grid 0.01–5 rad/s."""
    mu = np.geomspace(0.01, 5.0, q)
    amp = np.zeros((2 * q, 3))
    one = np.sqrt(2 * 1e6 * mu / (1 + 50 * mu) ** (5 / 3) * np.gradient(mu))
    amp[:q] = one[:, None] * np.array([1.0, 40.0, 0.0])
    amp[q:] = 0.3 * one[:, None] * rng.standard_normal(3)
    return np.concatenate([mu, mu]), amp


def test_the_loads_force_model_carries_the_lines_covariance_exactly():
    """The loads' resonator bank (one resonator per principal component of each band): its steady
    covariance (continuous Lyapunov equation of the whole bank, an independent computation) is the
    lines' Σ a aᵀ/2, cross-DOF terms and all, to 1e-9; with a lower limit the kept variance is the
    lines' above it; the variance per band has R² > 0.8 at 16 centres (the resonators' skirts
    spill into their neighbours: the price of the exact covariance); beside the waves' model
    (``combined``) the two covariances add."""
    mu, amp = _lines(np.random.default_rng(3))
    f = fit_line_force_model(mu, amp, resonators=16, floor=1e-12)
    p = linalg.solve_continuous_lyapunov(f.a, -f.b @ f.b.T)
    true = amp.T @ amp / 2
    assert np.allclose(f.c @ p @ f.c.T, true, rtol=1e-9, atol=1e-9 * np.abs(true).max())
    assert np.allclose(f.variance_ratio, 1.0, atol=1e-9) and np.all(f.r2 > 0.8)
    assert f.centres.size > 16  # rank 2: more than one resonator per band
    cut = fit_line_force_model(mu, amp, resonators=16, lowest=0.1, floor=1e-12)
    above = np.sum(amp[mu > 0.1] ** 2, axis=0) / 2
    assert np.allclose(cut.variance_ratio, above / np.diag(true), rtol=1e-9)
    assert cut.centres.min() > 0.1
    w, s, x = _sea()
    waves = fit_shaping_filter(w, s, x, resonators=8)
    both = combined(waves, f)
    pb = linalg.solve_continuous_lyapunov(both.a, -both.b @ both.b.T)
    pw = linalg.solve_continuous_lyapunov(waves.a, -waves.b @ waves.b.T)
    expect = true.copy()
    expect[:2, :2] += waves.c @ pw @ waves.c.T
    assert np.allclose(both.c @ pb @ both.c.T, expect, rtol=1e-8, atol=1e-9 * np.abs(expect).max())


def test_the_loads_force_model_refuses_what_it_cannot_model():
    from semisub.errors import ModelError

    mu, amp = _lines(np.random.default_rng(4), q=20)
    with pytest.raises(ModelError, match="resonators"):
        fit_line_force_model(mu, amp, resonators=0)
    with pytest.raises(ModelError, match="no fluctuating force"):
        fit_line_force_model(mu, 0 * amp)
    with pytest.raises(ModelError, match="above 10 rad/s"):
        fit_line_force_model(mu, amp, lowest=10.0)
    one = fit_line_force_model(np.array([0.5]), np.array([[1.0, 2.0]]), resonators=8)  # a single line
    assert one.centres.tolist() == [0.5]
    assert np.allclose(one.variance_ratio, 1.0)


def test_sinusoid_response_and_periodic_state_match_the_recursion():
    rng = np.random.default_rng(2)
    sys_ = _stable_system(rng)
    omega = np.array([0.4, 1.1, 2.3])
    u_ph = rng.standard_normal((3, 2)) + 1j * rng.standard_normal((3, 2))
    k = np.arange(400)
    u = np.real(np.einsum("cm,ck->km", u_ph, np.exp(1j * np.outer(omega, k * sys_.dt))))
    s0 = periodic_state(sys_, omega, u_ph)
    _, y, _ = signal.dlsim((sys_.a, sys_.b, sys_.c, sys_.d, sys_.dt), u, x0=s0)
    yk = sinusoid_response(sys_, omega, u_ph)
    y_ref = np.real(np.einsum("cp,ck->kp", yk, np.exp(1j * np.outer(omega, k * sys_.dt))))
    assert np.allclose(y, y_ref, atol=1e-10 * np.abs(y_ref).max())  # started there: no transient
    # over a record of whole periods of every difference frequency, the covariance is Σ Re(Y Yᴴ)/2
    cov = sinusoid_covariance(yk)
    assert np.all(np.diag(cov) > 0) and np.allclose(cov, cov.T)


def test_noise_covariance_matches_lyapunov_and_leaves_the_drift_out():
    rng = np.random.default_rng(3)
    s1 = _stable_system(rng, n=5, m=2, p=2)
    sig = np.diag([0.3, 2.0])
    p = linalg.solve_discrete_lyapunov(s1.a, s1.b @ sig @ s1.b.T)
    ref = s1.c @ p @ s1.c.T + s1.d @ sig @ s1.d.T
    assert np.allclose(noise_covariance(s1, sig), ref, rtol=1e-10)
    # an integrator driven by the stable states (a drift, |z| = 1): the stable outputs keep
    # their covariance, the drift is left out
    a = np.block([[s1.a, np.zeros((5, 1))], [rng.standard_normal((1, 5)), np.ones((1, 1))]])
    b = np.vstack([s1.b, rng.standard_normal((1, 2))])
    c = np.hstack([s1.c, np.zeros((2, 1))])
    s2 = DiscreteSystem(a, b, c, s1.d, s1.dt)
    assert np.allclose(noise_covariance(s2, sig), ref, rtol=1e-8)


def test_mean_abs_product_matches_sampling():
    rng = np.random.default_rng(4)
    cov = np.array([[2.0, 1.2], [1.2, 1.5]])
    x = rng.multivariate_normal([0, 0], cov, size=400000)
    mc = np.mean(np.abs(x[:, 0] * x[:, 1]))
    assert mean_abs_product(cov, np.array([0]), np.array([1]))[0] == pytest.approx(mc, rel=0.01)


def _two_mass(dt=0.05):
    """A two-mass oscillator with a force actuator on each mass and a disturbance on the first."""
    m = np.diag([2.0, 1.0])
    k = np.array([[30.0, -10.0], [-10.0, 10.0]])
    c = 0.01 * k
    mi = linalg.inv(m)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-mi @ k, -mi @ c]])
    b = np.vstack([np.zeros((2, 2)), mi])
    return a, b, dt


def test_lqr_and_kalman_gains_match_python_control():
    control = pytest.importorskip("control")
    a, b, dt = _two_mass()
    phi, gam = zoh(a, dt)
    gd = gam @ b
    q, r = np.diag([10.0, 1.0, 0.1, 0.1]), np.diag([0.01, 0.02])
    k_ref, _, _ = control.dlqr(phi, gd, q, r)
    assert np.allclose(lqr_gain(phi, gd, q, r), k_ref, rtol=1e-8)
    c = np.array([[0, 0, 1.0, 0], [0, 0, 0, 1.0]])
    qd = gd @ np.diag([1.0, 0.5]) @ gd.T
    v = np.diag([1e-4, 2e-4])
    l_ref, p_ref, _ = control.dlqe(phi, np.eye(4), c, qd, v)
    # python-control's dlqe returns the filtered-estimate gain P Cᵀ(CPCᵀ + V)⁻¹; the predictor's
    # gain of this package is Φ times it (same Riccati solution P)
    ours = kalman_predictor_gain(phi, c, qd, v)
    assert np.allclose(ours, phi @ p_ref @ c.T @ linalg.inv(c @ p_ref @ c.T + v), rtol=1e-6)
    assert np.allclose(ours, phi @ l_ref, rtol=1e-6) or np.allclose(ours, l_ref, rtol=1e-6)


def _h2_cost(p: H2Problem, ctrl: DiscreteSystem, dt: float) -> float:
    """E[zᵀQz + uᵀRu] of the discrete loop, by the discrete Lyapunov equation."""
    phi, gam = zoh(p.a, dt)
    _, qd = van_loan(p.a, p.b_w, dt)
    bu = gam @ p.b_u
    n, nc = p.a.shape[0], ctrl.a.shape[0]
    acl = np.block([[phi, bu @ ctrl.c], [ctrl.b @ p.c_y, ctrl.a]])
    w = linalg.block_diag(qd, ctrl.b @ p.v @ ctrl.b.T)
    sig = linalg.solve_discrete_lyapunov(acl, w)
    cz = np.hstack([p.c_z, np.zeros((p.c_z.shape[0], nc))])
    cu = np.hstack([np.zeros((ctrl.c.shape[0], n)), ctrl.c])
    return float(np.trace(p.q_z @ cz @ sig @ cz.T) + np.trace(p.r @ cu @ sig @ cu.T))


@pytest.mark.parametrize("scale", [1.0, 0.02, 30.0])
def test_h2_controller_beats_every_perturbed_controller(scale):
    """The H2 compensator's cost is the least among compensators with perturbed gains; at other
    control weights (``scale`` × R) through :class:`H2Synthesis`, which makes the Kalman filter once
    for every weight (issue 40), as well."""
    from dataclasses import replace

    from semisub.control.h2 import H2Synthesis

    a, b, dt = _two_mass()
    p0 = H2Problem(a=a, b_u=b, b_w=b[:, :1] * 3.0, c_y=np.array([[0, 0, 1.0, 0], [0, 0, 0, 1.0]]),
                   v=np.diag([1e-3, 1e-3]), c_z=np.eye(4)[:2], q_z=np.diag([1.0, 4.0]), r=np.diag([0.05, 0.05]))
    p = replace(p0, r=p0.r * scale)
    ctrl = H2Synthesis(p0, dt).controller(scale) if scale != 1.0 else h2_controller(p, dt)
    assert np.max(np.abs(linalg.eigvals(np.block([[zoh(a, dt)[0], zoh(a, dt)[1] @ b @ ctrl.c],
                                                   [ctrl.b @ p.c_y, ctrl.a]])))) < 1
    j0 = _h2_cost(p, ctrl, dt)
    rng = np.random.default_rng(5)
    # rebuild the compensator from perturbed gains: A_c = Φ − ΓK − LC with K = −C_c, L = B_c
    phi, gam = zoh(a, dt)
    gu = gam @ b
    k, l_ = -ctrl.c, ctrl.b
    for _ in range(6):
        kp = k * (1 + 0.15 * rng.standard_normal(k.shape))
        lp = l_ * (1 + 0.15 * rng.standard_normal(l_.shape))
        alt = DiscreteSystem(phi - gu @ kp - lp @ p.c_y, lp, -kp, ctrl.d, dt)
        acl = np.block([[phi, gu @ alt.c], [alt.b @ p.c_y, alt.a]])
        if np.max(np.abs(linalg.eigvals(acl))) < 1:
            assert _h2_cost(p, alt, dt) >= j0 * (1 - 1e-9)


# --- the evaluation on a coarse truth plant -------------------------------------------------------

COARSE = ["hydrodynamics.bem_panel_size=6.0", "evaluation.truth_components=45", "evaluation.truth_refinement=false",
          # 45 components (spacing 0.0389 rad/s, finer than the narrowest segment, 0.0393) over
          # 0.15–1.9 rad/s; 2π/Δω = 161.57 s: a record of whole difference periods (equal bins, not
          # refined around the pitch resonance: the record then equals the frequency domain exactly)
          "evaluation.duration=161.57", "evaluation.effort_points=2", "evaluation.effort_range=[0.3, 3.0]",
          "evaluation.shaping_resonators=10", "evaluation.radiation_order=10"]


@pytest.fixture(scope="module")
def whole_sea(tmp_path_factory, bem6_cache):
    pytest.importorskip("capytaine")
    out = tmp_path_factory.mktemp("ws") / "out"
    cache = bem6_cache  # the 6 m BEM the sweep's fixture shares
    args = [a for kv in COARSE + [f'hydrodynamics.bem_cache_dir="{cache}"'] for a in ("--set", kv)]
    proc = subprocess.run(checked_cli(out.parent / "figures.log") + ["evaluate", str(WHOLE), "--out", str(out), *args],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    return out, json.loads((out / "summary.json").read_text())


def test_every_controlled_loop_is_stable_on_the_damped_truth_plant(whole_sea):
    _, m = whole_sea
    assert m["structural_damping_ratio"] == 0.01
    for s, r in m["strategies"].items():
        assert {"stability_margin", "time_domain", "frequency_domain", "time_to_frequency_ratio"} <= r.keys()
        assert {"rms", "rms_reduction", "force_rms", "max"} <= r["time_domain"].keys()
        if s != "uncontrolled":
            assert r["stability_margin"] > 0, s


def test_frequency_domain_agrees_with_time_domain(whole_sea):
    _, m = whole_sea
    for s, r in m["strategies"].items():
        for q, ratio in r["time_to_frequency_ratio"].items():
            assert ratio == pytest.approx(1.0, abs=0.05), (s, q)


def test_h2_bound_has_the_least_cost_and_the_whole_sea_beats_the_summed_scheme(whole_sea):
    _, m = whole_sea
    st = m["strategies"]
    assert set(st) == {"uncontrolled", "single_segment", "all_segments", "whole_sea", "lqg", "h2"}
    assert all(st["h2"]["h2_cost"] <= r["h2_cost"] for r in st.values())
    eq = m["equal_effort"]
    ref = eq["force_rms"]
    for s, r in eq["strategies"].items():
        if r is not None:
            assert r["force_rms"][eq["dof"]] == pytest.approx(ref, rel=1e-3), s
    # the whole-sea default spends the single segment's pitch moment
    assert st["whole_sea"]["frequency_domain"]["force_rms"]["pitch"] == pytest.approx(ref, rel=1e-3)
    ws, allseg = eq["strategies"]["whole_sea"]["performance"], eq["strategies"]["all_segments"]["performance"]
    assert ws["pitch"] < allseg["pitch"]


def test_evaluation_outputs_have_the_curves_and_figures(whole_sea):
    import xarray as xr

    out, m = whole_sea
    assert {p.name for p in out.iterdir()} == {"evaluation.nc", "figures", "summary.json", "report.md", ".semisub"}
    figs = {p.name for p in (out / "figures").iterdir()}
    assert {"psd_surge.png", "psd_pitch.png", "filter_bank.png", "rms_reductions.png",
            "controller_frequency_response.png"} <= figs
    checked = read_log(out.parent / "figures.log")  # the figure checklist, on every figure written
    assert set(checked) == figs and {n: p for n, p in checked.items() if p} == {}
    report = (out / "report.md").read_text()
    import re

    named = set(re.findall(r"`(figures/[^`]+\.png)`", report))
    assert named == {f"figures/{f}" for f in figs}  # the report names every figure, and only those
    assert m["radiation_fit"]["r2_kernel"] > 0.99 and m["radiation_fit"]["r2_damping"] > 0.99
    assert len(m["filters"]) == 6
    for r in m["strategies"].values():
        assert {"rms", "max", "force_rms", "force_peak", "power_mean", "stable"} <= r["time_domain"].keys()
        assert {"rms", "force_rms", "power_mean", "performance", "rms_reduction"} <= r["frequency_domain"].keys()
    for q in m["strategies"]["uncontrolled"]["frequency_domain"]["performance"]:
        assert f"tradeoff_{q}.png" in figs
        for c in m["tradeoff"].values():
            assert len(c["performance"][q]) == len(c["effort_scale"])
    with xr.open_dataset(out / "evaluation.nc", engine="h5netcdf") as ds:
        assert list(ds["strategy"].values) == list(m["strategies"])
        for name, var in ds.variables.items():
            assert "units" in var.attrs and "long_name" in var.attrs, name
        assert ds["displacement"].dims == ("strategy", "dof", "time") and ds.attrs["Conventions"].startswith("CF")
        assert ds["control_force"].attrs["units"].startswith("surge: N; pitch: N·m")
        assert ds["wave_frequency_displacement"].attrs["units"] == "surge: m"
    report = (out / "report.md").read_text()
    assert "At equal effort" in report and "H2 bound" in report and "How to read this report" in report
    assert "What the numbers say" in report and "phase lag" in report
    from ._markdown import table_problems

    assert table_problems(report) == []


def test_tower_base_moment_on_the_truth_plant(whole_sea):
    """The tower-base bending moment of every strategy: exact (frequency domain) against its
    time-domain run (5 %), and that run's value recomputed here from the beam displacements in
    evaluation.nc and the beam's own clamp-reaction row (`BeamModel.base_moment`)."""
    import xarray as xr

    from semisub import load_config
    from semisub.pipeline import build_beam

    out, m = whole_sea
    cfg = load_config(WHOLE, COARSE)
    row = build_beam(cfg).base_moment
    start = m["statistics_window"]["warmup"]
    with xr.open_dataset(out / "evaluation.nc", engine="h5netcdf") as ds:
        beam_dofs = [str(d) for d in ds["dof"].values if str(d).startswith("q")]
        for s, r in m["strategies"].items():
            tb = r["tower_base_moment"]
            assert tb["rms_time_domain"] == pytest.approx(tb["rms"], rel=0.05), s
            q = ds["displacement"].sel(strategy=s, dof=beam_dofs).where(ds["time"] >= start - 1e-9, drop=True)
            series = row @ q.values.astype(float)
            assert np.sqrt(np.mean(series**2)) == pytest.approx(tb["rms_time_domain"], rel=2e-3), s
    assert m["strategies"]["whole_sea"]["tower_base_moment"]["rms_reduction"] > 0


@pytest.mark.parametrize("observer", ["mixed", "force_model", "modal"])
def test_whole_sea_observer_choice_builds_the_stated_compensator(observer, example_model):
    """evaluation.whole_sea_observer: "force_model" is exactly the Kalman predictor of the sea's
    force model closed by the owners' gains (checked against that predictor's recursion written
    out here, ŝ⁺ = Φŝ + ΓF + L(y − Cŝ), F = Kŝ, on a random measurement sequence), "modal" the
    modal observer alone (its 2N states), "mixed" both."""
    from semisub.design import design_segment
    from semisub.errors import DesignError
    from semisub.strategies import whole_sea_imsc

    m = example_model  # the Chapter 5 segment: a drift mode (surge), the pitch pair, beam modes
    w = np.linspace(0.2, 0.8, 40)
    s = 5 / 16 * 4.0**2 * 0.45**4 / w**5 * np.exp(-1.25 * (0.45 / w) ** 4)
    x = np.array([m.hydro.excitation(v)[[0, 4]] for v in w])
    shaping = fit_shaping_filter(w, s, x, resonators=6)
    d0 = design_segment(m)
    dt = 0.05
    ws = whole_sea_imsc(m, lambda label: m, shaping, d0.noise_rms, None, dt, observer)
    ctrl = ws.controller(1.0)
    n2 = 2 * m.eom.n_dof
    if observer == "force_model":
        fm = ws.force_observer
        assert not np.any(ws.force_gain(1.0, "modal"))
        k = np.zeros((m.eom.n_dof, fm.phi.shape[0]))
        k[:, :n2] = ws.force_gain(1.0, "force_model")
        y = np.random.default_rng(3).standard_normal((fm.c.shape[0], 200)) * d0.noise_rms[:, None]
        s_hat, forces = np.zeros(fm.phi.shape[0]), []
        for yk in y.T:
            f = k @ s_hat
            forces.append(f)
            s_hat = fm.phi @ s_hat + fm.gamma @ f + fm.gain @ (yk - fm.c @ s_hat)
        _, out_, _ = signal.dlsim((ctrl.a, ctrl.b, ctrl.c, ctrl.d, dt), y.T)
        np.testing.assert_allclose(out_, np.array(forces), rtol=1e-9, atol=1e-9 * np.abs(forces).max())
    elif observer == "modal":
        assert ctrl.a.shape == (n2, n2) and not np.any(ws.force_gain(1.0, "force_model"))
    else:
        assert ctrl.a.shape[0] == n2 + ws.force_observer.phi.shape[0]
        assert np.any(ws.force_gain(1.0, "force_model")) and np.any(ws.force_gain(1.0, "modal"))
    with pytest.raises(DesignError, match="observer"):
        whole_sea_imsc(m, lambda label: m, shaping, d0.noise_rms, None, dt, "kalman")


def test_the_wave_drift_of_the_unmoored_hull_is_said_and_its_far_field_conserves_energy(whole_sea):
    """Issue 25: the Table 5.1 hull's mean drift pushes it downwave (surge has no restoring: no static
    offset, said in the report); the far field on the coupled model's motion conserves energy (the
    optical theorem) to 3 % where the 6 m panels resolve the waves (ω ≤ 1 rad/s, λ ≥ 62 m)."""
    out, m = whole_sea
    wd = m["wave_drift"]
    assert wd["unmoored"] == ["surge"] and wd["offset"] is None and wd["mean_force"]["surge"] > 0
    c = wd["coefficient"]
    resolved = [abs(d) for w, d in zip(c["omega"], c["energy_defect"]) if w <= 1.0]
    assert resolved and max(resolved) < 0.03
    report = (out / "report.md").read_text()
    assert "surge has no restoring: the mean force pushes the platform away" in report
    assert f"{wd['mean_force']['surge']:.4g} N in surge" in report


def test_the_resonance_search_starts_inside_the_hydrodynamic_data():
    """A pair whose natural frequency lies below the data's first frequency (the IEA 15-MW
    platform's surge, 0.046 rad/s, on WAMIT data from 0.05 rad/s) is searched from the data's edge:
    no model is asked for outside the data (found on ROSCO's UMaineSemi deck, issue 26)."""
    from types import SimpleNamespace

    from semisub.strategies import resonant_frequency

    asked = []

    def build(w):
        asked.append(w)
        mode = SimpleNamespace(kind="complex", eigenvalue=complex(-1e-3, 0.046), mode_class="rigid", damping_ratio=0.02)
        return SimpleNamespace(basis=SimpleNamespace(find=lambda label: mode, modes=[mode]))

    _, w = resonant_frequency(build, 0.046, 0.05, 5.0, label="surge")
    assert min(asked) >= 0.05 and w == 0.05
