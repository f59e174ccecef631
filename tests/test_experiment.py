"""One experiment for evaluate and sweep (issue 23): the same strategy in the same sea state gives
the same numbers from both commands, an unstable loop has no statistics, and the plant reads its
data once."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from semisub.config import load_config
from semisub.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "examples" / "site.toml"
# site.toml's own [sea] is the scatter diagram's bin (Hs 3 m, Tp 9 s, JONSWAP γ 3.3, standard):
# the evaluation's sea state and the sweep's case are then one and the same sea
TINY = ['hydrodynamics.source="fitted"', "evaluation.truth_frequency_range=[0.15, 0.8]",  # no BEM solve
        "evaluation.truth_components=60", "evaluation.radiation_order=8", "evaluation.shaping_resonators=8",
        "evaluation.duration=20", "evaluation.effort_points=0", "evaluation.segments=[1, 2, 3, 4]",
        "sweep.hs=[3.0]", "sweep.tp=[9.0]", "sweep.probability=[[1.0]]"]


LOADS = ['platform.members=[{name="leg", end_a=[30.0, 0.0, -59.0], end_b=[30.0, 0.0, 5.0], diameter=6.0, '
         'drag_coefficient=1.0}]',
         "wind.mean_speed=5.0", "wind.rotor_diameter=2.0", "wind.thrust_coefficient=0.5", "wind.turbulence_intensity=0.15",
         "platform.static_load=[0, 0, 0, 0, 3e7, 0]"]
"""A drag member, a small rotor in a wind and a static pitch moment (issue 25): the evaluation and
the sweep see the same members' linearisation and the rotor's damping; the report gets its loads
sections."""


@pytest.fixture(scope="module")
def tiny():
    return load_config(SITE, TINY + LOADS)


@pytest.fixture(scope="module")
def evaluated(tiny):
    from semisub.evaluate import evaluate

    return evaluate(tiny)


@pytest.mark.parametrize("strategy", ["single_segment", "all_segments", "whole_sea", "lqg", "h2"])
def test_evaluate_and_sweep_give_the_same_numbers(tiny, evaluated, strategy):
    """Each strategy's exact RMS of every performance quantity, from `evaluate` and from a sweep case
    of the same sea state, to 1e-10 (they were two diverging copies before)."""
    from semisub.sweep import run_case

    case = run_case(json.dumps(tiny.model_dump(mode="json"), sort_keys=True),
                    dict(hs=3.0, tp=9.0, strategy=strategy, seed=1, time_domain=False))
    fd = evaluated.metrics["strategies"][strategy]["frequency_domain"]
    assert case["stability_margin"] == pytest.approx(fd["stability_margin"], rel=1e-12)
    if fd["stability_margin"] <= 0:  # unstable in both (site.toml's single segment at effort 1): no numbers
        assert all(case["rms"][q] is None and v is None for q, v in fd["performance"].items())
        return
    for q, v in fd["performance"].items():
        assert case["rms"][q] == pytest.approx(v, rel=1e-10), q
    assert case["rms"]["force_pitch"] == pytest.approx(fd["force_rms"]["pitch"], rel=1e-10)


def test_the_fixed_design_in_its_own_sea_is_the_whole_sea_design(tiny):
    from semisub.sweep import run_case

    cfg_json = json.dumps(tiny.model_dump(mode="json"), sort_keys=True)
    a, b = (run_case(cfg_json, dict(hs=3.0, tp=9.0, strategy=s, seed=1, time_domain=False))
            for s in ("whole_sea", "whole_sea_fixed"))
    assert a["rms"] == b["rms"]


def test_an_unstable_loop_has_no_statistics(tiny):
    """One rule (docs/validation.md): positive velocity feedback on the pitch destabilises the loop;
    its margin is reported, every RMS, maximum and DEL is None."""
    from semisub.evaluate import frequency_record
    from semisub.experiment import Experiment
    from semisub.plant import Plant
    from semisub.simulate.discrete import DiscreteSystem
    from semisub.sweep import _frequency_case

    exp = Experiment(Plant(tiny))
    state = exp.sea_state()
    ell, n = len(exp.truth.sensors), exp.n
    d = np.zeros((n, ell))
    d[exp.names.index("pitch"), exp.truth.sensors.index("pitch")] = 1e11  # F_ψ = +k ψ̇: negative damping
    push = DiscreteSystem(np.zeros((1, 1)), np.zeros((1, ell)), np.zeros((n, 1)), d, exp.cfg.evaluation.time_step)
    st = exp.statistics(state, push)
    assert st.stability_margin < 0 and not st.stable and st.covariance is None
    rec = frequency_record(exp, state, st)
    assert all(v is None for v in rec["rms"].values()) and rec["power_mean"] is None
    case = _frequency_case(exp, state, st, push)
    assert all(v is None for v in case["rms"].values()) and case["tower_base_del"] is None
    assert case["loads"] is None  # the wind's load has no statistics through an unstable loop either
    assert all(v is None for v in case["expected_maximum"].values())


def test_the_plant_reads_its_data_once_and_builds_each_model_once(tiny, monkeypatch):
    from semisub import plant as plant_module
    from semisub.experiment import Experiment

    calls = []
    real = plant_module.build_hydrodynamics
    monkeypatch.setattr(plant_module, "build_hydrodynamics", lambda *a, **k: calls.append(1) or real(*a, **k))
    p = plant_module.Plant(tiny)
    exp = Experiment(p)
    for hs, tp in ((2.0, 8.0), (3.0, 9.0), (4.0, 11.0)):
        exp.sea_state(p.sea_state(hs, tp, 3.3))
    assert len(calls) == 1
    assert p.model(2, omega=0.4) is p.model(2, omega=0.4) and p.model(2) is not p.model(3)


def test_a_report_with_unstable_strategies_says_unstable(evaluated, tmp_path):
    """site.toml's single-segment and all-segment IMSC are unstable on its truth plant at effort 1:
    the report, the figures and the summary say so instead of printing numbers of a loop with no
    steady state (they were `nan` or a traceback)."""
    from semisub.results.evaluation_report import evaluation_figures, render_evaluation_report

    st = evaluated.metrics["strategies"]
    assert st["single_segment"]["stability_margin"] < 0 and st["single_segment"]["h2_cost"] is None
    assert evaluated.metrics["equal_effort"]["force_rms"] is None
    figs = evaluation_figures(evaluated, tmp_path / "figures")
    report = render_evaluation_report(evaluated, [p.name for p in figs])
    row = next(ln for ln in report.splitlines() if ln.startswith("| single-segment IMSC"))
    import re

    assert "unstable" in row and not re.search(r"\bnan\b", report.lower()) and "None" not in report
    assert "no strategy is compared at equal effort" in report


def test_the_evaluation_numbers_are_typed_variables_of_evaluation_nc(evaluated, tmp_path):
    """statistics_dataset: summary.json's numbers over (strategy, quantity, effort point) with units,
    read back from the NetCDF as written; an unstable loop's are NaN (said in each variable's comment)."""
    import xarray as xr

    from semisub.fileio import write_netcdf_atomic
    from semisub.results.dataset import dataset_encoding
    from semisub.results.evaluation_report import evaluation_dataset

    ds = evaluation_dataset(evaluated, "{}")
    path = write_netcdf_atomic(ds, tmp_path / "evaluation.nc", dataset_encoding(ds))
    st = evaluated.metrics["strategies"]
    with xr.open_dataset(path, engine="h5netcdf") as back:
        for name in ("rms", "rms_reduction", "stability_margin", "force_rms", "tradeoff_rms", "equal_effort_rms"):
            assert back[name].attrs["units"] and back[name].attrs["long_name"], name
        for s, r in st.items():
            for q, v in r["frequency_domain"]["performance"].items():
                got = float(back["rms"].sel(strategy=s, quantity=q))
                assert (np.isnan(got) and v is None) or got == pytest.approx(v, rel=1e-12), (s, q)
            assert float(back["stability_margin"].sel(strategy=s)) == r["stability_margin"]
        assert np.isnan(back["h2_cost"].sel(strategy="single_segment"))
        assert "pitch: rad" in back["rms"].attrs["units"]


def _with(evaluated, **values):
    """The evaluation with some of its typed numbers replaced (``var=(selection, value)`` pairs)."""
    import dataclasses

    ds = evaluated.statistics.copy(deep=True)
    for var, changes in values.items():
        for sel, v in changes:
            ds[var].loc[sel] = v
    return dataclasses.replace(evaluated, statistics=ds)


def test_a_comparing_sentence_follows_the_numbers_it_compares(evaluated):
    """The findings' all-segment sentence says "above" with the phase-lag explanation only when the
    all-segment RMS is higher than the single segment's, and "below" without it otherwise; the
    time-domain sentence says "within their own spread" only when every ratio is within 3 spreads,
    and that ratios all on one side of 1 are one shared draw's."""
    from semisub.results.evaluation_report import _findings, _time_sentence

    ds = evaluated.statistics
    q = "pitch"
    reached = [("single_segment", 1.0), ("all_segments", 1.0), ("whole_sea", 1.0), ("h2", 1.0)]
    base = dict(equal_effort_scale=[({"strategy": s}, v) for s, v in reached],
                equal_effort_above_bound=[({"strategy": s}, 0.2) for s, _ in reached])
    worse = _with(evaluated, **base, equal_effort_rms=[({"strategy": "single_segment", "quantity": q}, 0.010),
                                                         ({"strategy": "all_segments", "quantity": q}, 0.012)])
    better = _with(evaluated, **base, equal_effort_rms=[({"strategy": "single_segment", "quantity": q}, 0.010),
                                                          ({"strategy": "all_segments", "quantity": q}, 0.008)])
    line = [ln for ln in _findings(worse) if "summed all-segment" in ln][0]
    assert "20.0 % above the single segment's 0.01" in line and "phase lag" in line
    line = [ln for ln in _findings(better) if "summed all-segment" in ln][0]
    assert "20.0 % below the single segment's 0.01" in line and "phase lag" not in line

    td = ds["rms_time_domain"].where(np.isfinite(ds["rms"]))
    sign = np.where(np.arange(ds["rms"].size).reshape(ds["rms"].shape) % 2, 1.0, -1.0)  # on both sides of 1
    near = _with(evaluated, rms_time_domain=[({}, ds["rms"].values * (1 + 0.5 * sign * ds["rms_record_spread"].values))])
    far = _with(evaluated, rms_time_domain=[({}, ds["rms"].values * (1 + 5 * sign * ds["rms_record_spread"].values))])
    assert td.notnull().any()
    assert "within their own spread" in _time_sentence(near) and "0.5 standard deviations" in _time_sentence(near)
    assert "more than the record's spread explains" in _time_sentence(far)
    # issue 45: every ratio above 1 (each within its spread) comes from one shared draw of the sea and
    # the noise: said as one draw's departure, not a bias (a newcomer's rerun at the sea's period gave 1.000)
    above = _with(evaluated, rms_time_domain=[({}, ds["rms"].values * (1 + 0.5 * ds["rms_record_spread"].values))])
    said = _time_sentence(above)
    assert "one draw's departure" in said and "all above 1 here" in said and "systematically" not in said


def test_the_report_has_the_members_and_the_loads_beside_the_waves(tiny, evaluated):
    """Issue 25 on the report: the members' linearised damping with the quadratic-drag check (the
    uncontrolled loop within 5 % of its linearisation), and the wind's rotor and load split, each
    number the dataset's."""
    from semisub.results.evaluation_report import render_evaluation_report

    text = render_evaluation_report(evaluated)
    ds = evaluated.statistics
    assert "## Members: viscous drag" in text and "## Loads beside the waves" in text
    q = ds["quadratic_drag_rms_ratio"].sel(strategy="uncontrolled")
    assert np.all(np.abs(q.values - 1) < 0.05)
    r = evaluated.metrics["loads"]["wind"]["rotor"]
    assert f"mean thrust {r['mean_thrust']:.4g} N" in text
    w = float(ds["load_rms"].sel(load="wind", strategy="uncontrolled", quantity="pitch"))
    assert np.isfinite(w) and w > 0 and "| uncontrolled | pitch [rad] | " in text
    assert "viscous_damping" in ds and ds["viscous_damping"].attrs["units"]
    lf = evaluated.metrics["loads_force_model"]
    assert (f"model the fluctuating part of the wind load: {lf['resonators']} resonators" in text
            and "its cost (column below) includes them" in text)
    assert "Time domain with the waves and every load together" in text
    # the static pitch moment: its mean pitch M_y / K₅₅ in the dataset and the report, no RMS
    from semisub.dynamics.eom import equations_of_motion
    from semisub.plant import Plant

    p = Plant(tiny)
    k55 = equations_of_motion(p.platform, p.beam, p.hydro, 0.5).stiffness[1, 1]
    mean = float(ds["load_mean"].sel(load="static", strategy="uncontrolled", quantity="pitch"))
    assert mean == pytest.approx(3e7 / k55, rel=1e-6)
    assert float(ds["load_rms"].sel(load="static", strategy="uncontrolled", quantity="pitch")) == 0.0
    assert "static RMS | static mean" in text and f"{mean:.4g}" in text
    # the wind's mean thrust on the unmoored surge: said to drift, no mean; the static moment has one
    loads = evaluated.metrics["loads"]
    assert loads["wind"]["drifting"] == ["surge"] and loads["static"]["drifting"] == []
    assert "wind's mean acts on surge, which has no restoring" in text
    assert loads["static"]["beyond_linear"] == {} and "beyond the 10°" not in text
    # a mean tilt beyond the linear range is said with its value
    import copy
    import dataclasses

    metrics = copy.deepcopy(evaluated.metrics)
    metrics["loads"]["static"]["beyond_linear"] = {"pitch": 0.5}
    tilted = render_evaluation_report(dataclasses.replace(evaluated, metrics=metrics))
    assert "The mean pitch under static, 0.5 rad (28.6°), is beyond the 10° within which" in tilted


def test_a_sweep_carries_the_loads_and_their_del_with_the_waves(tiny, evaluated, tmp_path):
    """A sweep of a configuration with a rotor in wind: a case's loads' RMS is the evaluation's wind
    RMS through the same loop (1e-8), the RMS with the waves is √(waves² + wind²), the DEL of both
    exceeds the waves' alone; the site dataset and report carry the DEL with the loads."""
    from semisub.results.sweep_report import render_sweep_report, sweep_dataset, sweep_summary
    from semisub.sweep import run_case, run_sweep

    short = tiny.model_copy(update={"sweep": tiny.sweep.model_copy(update={"time_domain_duration": 120.0})})
    case = run_case(json.dumps(short.model_dump(mode="json"), sort_keys=True),
                    dict(hs=3.0, tp=9.0, strategy="lqg", seed=1, time_domain=True))
    ld = case["loads"]
    # the time-domain check with the loads too: the same record plus the wind, whose DEL exceeds the
    # waves' record's, and the frequency domain's DEL of both beside it in the report
    tdl = case["time_domain"]["with_loads"]
    assert tdl["tower_base_del_rainflow"] > case["time_domain"]["tower_base_del_rainflow"]
    assert 0.5 < tdl["std"]["pitch"] / np.hypot(case["rms"]["pitch"], ld["rms"]["pitch"]) < 2.0
    assert ld["names"] == ["wind", "static"] and ld["tower_base_del"] > case["tower_base_del"]
    w = case["rms"]["pitch"]
    assert ld["rms_with_waves"]["pitch"] == pytest.approx(np.hypot(w, ld["rms"]["pitch"]), rel=1e-12)
    ref = float(evaluated.statistics["load_rms"].sel(load="wind", strategy="lqg", quantity="pitch"))
    assert ld["rms"]["pitch"] == pytest.approx(ref, rel=1e-8)
    cfg = short.model_copy(update={"sweep": short.sweep.model_copy(update={"strategies": ("lqg",),
                                                                           "time_domain": ((3.0, 9.0),), "workers": 1})})
    run = run_sweep(cfg, tmp_path)
    ds = sweep_dataset(run, "{}", cfg.sweep.wohler_exponent)
    assert float(ds["site_tower_base_del_with_loads"].sel(strategy="uncontrolled")) > float(ds["site_tower_base_del"].sel(strategy="uncontrolled"))
    assert ds["rms_with_loads"].attrs["units"] and "wind" in ds["rms_loads"].attrs["long_name"]
    text = render_sweep_report(ds, sweep_summary(run, ds), cfg.sweep.wohler_exponent, cfg.sweep.duration)
    assert "With the loads beside them (wind" in text
    assert "with the loads |" in text and np.isfinite(ds["tower_base_del_rainflow_with_loads"].sel(strategy="lqg")).any()
    # the mean: the wind's thrust on the unmoored surge leaves none, and the report says so; a finite
    # one is given as its range over the sea states, from the dataset's numbers
    from semisub.results.sweep_report import _mean_lines

    assert np.all(np.isnan(ds["mean_loads"].sel(strategy="uncontrolled")))
    assert "No mean for" in text and "drifts under it" in text
    finite = ds.copy(deep=True)
    finite["mean_loads"].loc[{"strategy": "uncontrolled", "quantity": "pitch"}] = 0.0125
    line = " ".join(_mean_lines(finite))
    assert "Uncontrolled mean response to those loads over the sea states: " in line and "0.0125 rad" in line


def test_the_drag_about_a_loops_own_response_is_its_fixed_point(tiny):
    """Experiment.self_consistent_drag under the LQG: recomputed from the loop it returns, the drag is
    the one returned (2e-3), and the loop rebuilt with it has the statistics returned (1e-12).  (It
    differs from the plant's linearisation even uncontrolled: the fitted source's added mass and
    damping are not a causal pair, and the truth plant's radiation memory makes them one.)"""
    from semisub.experiment import Experiment, controller, loop_statistics
    from semisub.plant import Plant

    exp = Experiment(Plant(tiny))
    state = exp.sea_state()
    h = exp.plant.hydro
    ctrl = controller(exp, state, "lqg")
    st, lin, steps = exp.self_consistent_drag(state, ctrl)
    truth, sea = exp.with_drag(state, lin)
    again = loop_statistics(truth, sea, ctrl, exp.reported_rows)
    assert again.rms(exp.row(0)) == pytest.approx(st.rms(exp.row(0)), rel=1e-12)
    vel = np.zeros((state.freqs.size, 6), complex)
    amps = np.where(state.amps > 0, state.amps, 1.0)[:, None]
    vel[:, exp.plant.platform.indices] = np.where(state.amps[:, None] > 0, again.response[:, : exp.n_rigid] / amps, 0)
    new = h.model.drag_coefficients(state.amps, *h.model.relative_velocity(state.freqs, vel))
    np.testing.assert_allclose(new.strip, lin.strip, rtol=2e-3, atol=2e-3 * np.abs(lin.strip).max())


def test_the_h2_bound_designed_for_the_loads_costs_least_with_them(tiny, evaluated):
    """The H2 bound that models the wind's turbulence beside the waves (``evaluation.loads_in_design``,
    the default) has, on the truth plant with waves and wind, a lower cost of its own weighting than
    the bound designed for the waves alone, and the least of every strategy in ``evaluate``; its
    tower-top velocity from the wind is below the waves-only bound's."""
    from semisub.evaluate import h2_cost
    from semisub.experiment import Experiment, controller, h2_weighting
    from semisub.plant import Plant

    def cost_and_wind(exp, state, ctrl):
        z, f = h2_weighting(exp, state)
        st = exp.statistics(state, ctrl)
        waves = {"stability_margin": st.stability_margin,
                 "performance": {q: st.rms(exp.row(r)) for q, r in exp.performance},
                 "force_rms": {d: st.rms(exp.row(exp.nx + k)) for k, d in enumerate(exp.names)}}
        ls = exp.load_statistics(state, ctrl, state.loads["wind"])
        wind = {"rms": {q: ls.rms(exp.row(r)) for q, r in exp.performance},
                "force_rms": {d: ls.rms(exp.row(exp.nx + k)) for k, d in enumerate(exp.names)}}
        return h2_cost(waves, z, f, exp.cfg.evaluation.h2_control_weight, [wind]), wind["rms"]["q1_velocity"]

    exp = Experiment(Plant(tiny))
    state = exp.sea_state()
    assert [ld.name for ld in state.design_loads] == ["wind"]
    blind_cfg = tiny.model_copy(update={"evaluation": tiny.evaluation.model_copy(update={"loads_in_design": False})})
    blind = Experiment(Plant(blind_cfg))
    blind_ctrl = controller(blind, blind.sea_state(), "h2")
    aware, aware_wind = cost_and_wind(exp, state, controller(exp, state, "h2"))
    other, other_wind = cost_and_wind(exp, state, blind_ctrl)
    assert aware < other and aware_wind < 0.5 * other_wind
    costs = {s: r["h2_cost"] for s, r in evaluated.metrics["strategies"].items() if r["h2_cost"] is not None}
    assert evaluated.metrics["h2_weighting"]["loads"] == ["wind"]
    assert costs["h2"] == pytest.approx(aware, rel=1e-9) and costs["h2"] == min(costs.values())
    lf = evaluated.metrics["loads_force_model"]
    assert lf["loads"] == ["wind"] and all(0 < v <= 1 for v in lf["variance_ratio"].values())


def test_the_time_domain_with_the_loads_is_their_steady_state(tiny, evaluated):
    """The loads in the time domain (issue 25): the moored plant stepped from the steady state under
    the waves, the wind's mean thrust and its turbulent sinusoids is, at every sample, the sum of
    each part's steady response (the mean's static response and each phasor's, from the loop's
    transfer function) to 1e-8 of its range; on the unmoored plant the mean thrust has no static
    state and the record is started with the mean's part on the DOFs with restoring alone (the
    static pitch moment), from which the pitch does not move.  In ``evaluate`` every stable loop's
    record has the frequency domain's statistics beside it."""
    from semisub.evaluate import _draws
    from semisub.experiment import load_draws
    from semisub.experiment import Experiment
    from semisub.plant import Plant
    from semisub.simulate.discrete import simulate_lti
    from semisub.simulate.frequency import periodic_state, sinusoid_response

    moored = tiny.model_copy(update={"platform": tiny.platform.model_copy(
        update={"mooring_stiffness": (2e5, 0.0, 0.0, 0.0, 0.0, 0.0)})})
    exp = Experiment(Plant(moored))
    state = exp.sea_state()
    draws, ld = _draws(exp, state), load_draws(exp, state, exp.cfg.evaluation.seed)
    assert ld.static and np.any(ld.mean) and ld.omega.size == state.loads["wind"].frequencies.size
    sys = exp.truth.discrete
    omega, start = ld.start(state.freqs, draws.start)
    x, _ = simulate_lti(sys, draws.wave + ld.force(draws.t), periodic_state(sys, omega, start))
    static = np.linalg.solve(np.eye(sys.a.shape[0]) - sys.a, sys.b @ ld.mean)
    y = sinusoid_response(sys, np.concatenate([state.freqs, ld.omega]), np.vstack([draws.start, ld.phasors]))
    ref = static[:, None] + np.real(y.T @ np.exp(1j * np.outer(np.concatenate([state.freqs, ld.omega]), draws.t)))
    rows = [r for _, r in exp.performance]
    span = np.ptp(ref[rows], axis=1)[:, None]
    assert np.all(np.abs(x[rows] - ref[rows]) <= 1e-8 * span + 1e-14)
    free = Experiment(Plant(tiny))
    unmoored = load_draws(free, free.sea_state(), free.cfg.evaluation.seed)
    w, u0 = unmoored.start(state.freqs, draws.start)
    assert not unmoored.static and w.size == omega.size and w[-1] == 0.0
    assert u0[-1, free.names.index("surge")] == 0.0 and u0[-1, free.names.index("pitch")] == unmoored.mean[1] != 0.0
    # started from the held part's static state, the pitch under that moment alone stays put
    fsys = free.truth.discrete
    held = np.where(np.arange(free.n) == free.names.index("pitch"), unmoored.mean, 0.0)
    xs, _ = simulate_lti(fsys, np.repeat(held[:, None], 200, axis=1), periodic_state(fsys, np.zeros(1), held[None, :]))
    p = free.n + free.names.index("pitch")
    assert np.ptp(xs[p]) <= 1e-9 * abs(xs[p, 0]) and xs[p, 0] != 0.0
    td = evaluated.metrics["loads_time_domain"]
    assert td["static_start"] is False
    ds = evaluated.statistics
    for name, rec in td["strategies"].items():
        if rec is None:
            assert evaluated.metrics["strategies"][name]["stability_margin"] <= 0 or \
                evaluated.metrics["loads"]["wind"]["strategies"][name] is None
            continue
        for q, v in rec["std_ratio"].items():  # a 20 s record of 160 s waves of wind: the plumbing, not the statistics
            assert 0.5 < v < 2.0 and float(ds["loads_time_std_ratio"].sel(strategy=name, quantity=q)) == v
            assert rec["mean_frequency_domain"][q] is None  # the unmoored surge under the mean thrust


def test_a_sum_of_sinusoids_is_streamed_and_an_evaluation_too_large_for_the_machine_is_refused(monkeypatch):
    """Issue 38 (the traceback): wind.components = 100000 allocated a (components × samples) array and
    died of numpy's memory error.  The time-domain sum now goes block by block (the same force to
    round-off as the one-array formula), and an evaluation whose kept responses exceed the budget is
    refused before computing, naming the key and the most it may be."""
    import semisub.experiment as ex
    from semisub.simulate import frequency

    rng = np.random.default_rng(3)
    omega = rng.uniform(0.01, 2.0, 37)
    phasors = rng.standard_normal((37, 4)) + 1j * rng.standard_normal((37, 4))
    draws = ex.LoadDraws(np.arange(4.0), omega, phasors, True)
    t = np.linspace(0.0, 100.0, 501)
    direct = np.arange(4.0)[:, None] + np.real(phasors.T @ np.exp(1j * np.outer(omega, t)))
    monkeypatch.setattr(frequency, "STREAM_BYTES", 16 * 501 * 5)  # blocks of five sinusoids
    np.testing.assert_allclose(draws.force(t), direct, rtol=0, atol=1e-12 * np.abs(direct).max())

    cfg = load_config(SITE, TINY + ["wind.mean_speed=10", "wind.rotor_diameter=50", "wind.thrust_coefficient=0.7",
                                    "wind.turbulence_intensity=0.1", "wind.components=100000"])
    monkeypatch.setattr(ex.truth, "memory_budget", lambda: 2.0**30)  # where check_memory looks it up
    with pytest.raises(ConfigError) as info:
        ex.check_memory(cfg, 800)
    msg = str(info.value)
    per = 16.0 * 800 * ex.KEPT_LOOPS
    rest = per * 60 + 8.0 * 800 * ex.KEPT_LOOPS * cfg.evaluation.duration / cfg.evaluation.time_step
    assert msg.startswith("wind.components = 100000 is not allowed for this model") and "\n" not in msg, msg
    assert f"at most {int((2.0**30 - rest) / per)} here" in msg, msg
    ex.check_memory(load_config(SITE, TINY), 800)  # the example itself fits


def test_a_loops_statistics_answer_by_quantity_name():
    """Issue 45, item 8: ``Experiment.statistics(...).rms("pitch")`` was a raw numpy type error; it is
    the RMS of the row Experiment.row gives, and an unknown name is refused listing the known ones."""
    import semisub.experiment as ex
    from semisub.plant import Plant

    exp = ex.Experiment(Plant(load_config(SITE, TINY)))
    state = exp.sea_state()
    for ctrl in (None, ex.controller(exp, state, "lqg")):
        st = exp.statistics(state, ctrl, "lqg")
        pitch = dict(exp.performance)["pitch"]
        assert st.rms("pitch") == st.rms(exp.row(pitch))
        assert st.rms("force_pitch") == st.rms(exp.row(exp.nx + exp.names.index("pitch")))
        with pytest.raises(ValueError, match="quantity 'yaw' is not one of this loop's: surge, pitch, q1, .*surge_wave_frequency, .*tower_base_moment"):
            st.rms("yaw")


def test_the_findings_open_with_what_the_default_efforts_do(evaluated):
    """Issue 45, item 5: the report's findings opened with "at least as good as the single-segment
    IMSC" where that strategy made three responses worse and the H2 bound cut the moment 83 %.  The
    first finding is now the default-effort changes, from the numbers: a strategy that raises a
    response says so, one that changes nothing says that, the H2 bound's cut beside the best."""
    from semisub.results.evaluation_report import _findings

    ds = evaluated.statistics
    qs = [str(q) for q in ds.quantity.values]
    worse = _with(evaluated, rms_reduction=[({"strategy": "single_segment", "quantity": q}, -0.02) for q in qs])
    first = _findings(worse)[0]
    assert first.startswith("- **At the default efforts**: single-segment IMSC raises ") and "2.0 %" in first, first
    flat = _with(evaluated, rms_reduction=[({"strategy": "single_segment", "quantity": q}, 0.001) for q in qs],
                 tower_base_moment_rms_reduction=[({"strategy": "single_segment"}, 0.001)])
    assert "single-segment IMSC changes no RMS by more than 0.5 %" in _findings(flat)[0]
    assert "the H2 bound, on ideal forces, takes" in _findings(flat)[0]


def test_the_report_says_which_way_the_effort_scale_goes(evaluated):
    """Issue 45, item 11: "effort scale" had no stated direction, and the whole-sea IMSC's default (not 1)
    was unexplained."""
    from semisub.results.evaluation_report import render_evaluation_report

    text = render_evaluation_report(evaluated)
    assert "**above 1 is less effort**" in text and "except the whole-sea IMSC" in text
    scale = float(evaluated.statistics["effort_scale"].sel(strategy="whole_sea"))
    assert f"| whole-sea IMSC | {scale:.4g} |" in text  # the scale the sentence explains is the table's


def test_a_rerun_of_evaluate_reuses_the_finished_work_and_gives_the_same_numbers(tmp_path, monkeypatch):
    """Issue 45, item 1: an evaluate killed after 40 min kept nothing.  Each strategy's trade-off curve
    and equal-effort match is kept as it finishes (keyed by the configuration, its data files and the
    code); a rerun reads them instead of computing them (shown by making the computation fail) and its
    numbers are the first run's, to the last digit; a changed configuration computes afresh."""
    import json

    import semisub.evaluate as ev_mod
    from semisub.evaluate import evaluate
    from semisub.fileio import strict_json

    monkeypatch.setenv("SEMISUB_EVALUATE_CACHE", str(tmp_path / "kept"))
    cfg = load_config(SITE, [t for t in TINY if not t.startswith("evaluation.effort_points")] +
                      ["evaluation.effort_points=3", "evaluation.workers=1"])  # the patches below reach this process
    first = evaluate(cfg)
    pieces = sorted(p.name for p in next((tmp_path / "kept").iterdir()).iterdir())
    assert [p for p in pieces if p.startswith("tradeoff_")] == [f"tradeoff_{k}.json" for k in sorted(
        first.metrics["tradeoff"])]

    def boom(*_a, **_k):
        raise AssertionError("recomputed")

    monkeypatch.setattr(ev_mod, "_tradeoff", boom)
    monkeypatch.setattr(ev_mod, "match_effort", boom)
    again = evaluate(cfg)
    for key in ("tradeoff", "equal_effort"):
        assert json.dumps(strict_json(again.metrics[key]), sort_keys=True) == \
            json.dumps(strict_json(first.metrics[key]), sort_keys=True)
    changed = load_config(SITE, [t for t in TINY if not t.startswith("evaluation.effort_points")] +
                          ["evaluation.effort_points=3", "evaluation.workers=1", "control.modes[pitch].weight=50"])
    with pytest.raises(AssertionError, match="recomputed"):
        evaluate(changed)


def test_finished_work_round_trips_exactly_and_is_keyed_by_what_made_it(tmp_path, monkeypatch):
    """The kept pieces (FinishedWork): numbers, NaN, None and nesting back as written, numpy values as
    Python's; a damaged piece is recomputed (None), not trusted; another configuration another folder;
    ``off`` keeps nothing."""
    import math

    from semisub.evaluate import FinishedWork

    monkeypatch.setenv("SEMISUB_EVALUATE_CACHE", str(tmp_path))
    cfg = load_config(SITE, TINY)
    kept = FinishedWork(cfg)
    obj = {"a": [1.0, None, float("nan"), np.float64(0.1) + np.float64(0.2)], "b": {"c": np.arange(3)}}
    kept.put("piece", obj)
    back = FinishedWork(cfg).get("piece")
    assert back["a"][0] == 1.0 and back["a"][1] is None and math.isnan(back["a"][2])
    assert back["a"][3] == 0.1 + 0.2 and back["b"]["c"] == [0, 1, 2]
    (kept.folder / "piece.json").write_text("{damaged")
    assert FinishedWork(cfg).get("piece") is None
    other = FinishedWork(load_config(SITE, TINY + ["control.modes[pitch].weight=50"]))
    assert other.folder != kept.folder and other.get("piece") is None
    monkeypatch.setenv("SEMISUB_EVALUATE_CACHE", "off")
    off = FinishedWork(cfg)
    off.put("x", {"a": 1})
    assert off.folder is None and off.get("x") is None


@pytest.mark.parametrize("strategy", ["uncontrolled", "lqg", "h2"])
def test_the_expected_maxima_are_one_measurement_for_evaluate_and_sweep(tiny, evaluated, strategy):
    """Issue 39: one record per loop (semisub.experiment.records.measure).  The sweep took the waves' m₀ and m₂
    alone and evaluate its own formulas per quantity; now a DOF's expected maximum over
    sweep.duration in a sweep case is Davenport's closed form of evaluate's RMS of that DOF and of
    its velocity (m₀ = σ², m₂ = σ_v², ν₀ = √(m₂/m₀)/2π), written out here."""
    from semisub.sweep import run_case

    case = run_case(json.dumps(tiny.model_dump(mode="json"), sort_keys=True),
                    dict(hs=3.0, tp=9.0, strategy=strategy, seed=1, time_domain=False))
    fd = evaluated.metrics["strategies"][strategy]["frequency_domain"]
    if fd["stability_margin"] <= 0:
        pytest.skip("unstable on the truth plant: no statistics")
    t = tiny.sweep.duration
    for q in ("pitch", "q1"):
        s, sv = fd["rms"][q], fd["rms_velocity"][q]
        x = np.sqrt(2 * np.log(sv / s / (2 * np.pi) * t))
        assert case["expected_maximum"][q] == pytest.approx(s * (x + 0.5772156649 / x), rel=1e-9)


def test_the_statistics_duration_is_one_setting_and_the_dataset_says_it(tiny, evaluated):
    """Issue 39: `evaluate` took its maxima over a hard-coded 3 h and the sweep over sweep.duration.
    Both take StatisticsSettings.duration now: a record over 1 h is Davenport's closed form over
    1 h, and the dataset's long names say the duration its numbers are over."""
    from dataclasses import replace

    from semisub.conventions import duration_words
    from semisub.experiment import Experiment, controller
    from semisub.plant import Plant
    from semisub.experiment.records import measure

    assert [duration_words(t) for t in (10800, 3600, 5400, 1200, 90)] == [
        "3 hours", "1 hour", "1.5 hours", "20 minutes", "90 s"]
    ds = evaluated.statistics
    assert ds.attrs["statistics_duration"] == tiny.sweep.duration == 10800
    assert "in 3 hours" in ds["actuator_force_maximum"].attrs["long_name"]
    exp = Experiment(Plant(tiny))
    state = exp.sea_state()
    st = exp.statistics(state, controller(exp, state, "lqg"))
    hour = measure(exp, state, st, replace(exp.statistics_settings, duration=3600.0))
    s, sv = hour.rms["pitch"], hour.rms["pitch_velocity"]
    x = np.sqrt(2 * np.log(sv / s / (2 * np.pi) * 3600.0))
    assert hour.maximum["pitch"] == pytest.approx(s * (x + 0.5772156649 / x), rel=1e-9)
    assert hour.maximum["pitch"] < measure(exp, state, st, exp.statistics_settings).maximum["pitch"]


def test_a_loop_record_round_trips_through_json_and_refuses_another_shape(tiny):
    """Issue 39: the records are what evaluate keeps between runs (FinishedWork), so they must come
    back equal from JSON (NaN and None kept), and anything else be refused, not half-read."""
    from semisub.experiment import Experiment, controller
    from semisub.plant import Plant
    from semisub.experiment.records import LoopRecord, measure

    exp = Experiment(Plant(tiny))
    state = exp.sea_state()
    rec = measure(exp, state, exp.statistics(state, controller(exp, state, "lqg")), exp.statistics_settings, 60.0)
    assert LoopRecord.from_json(json.loads(json.dumps(rec.to_json()))) == rec
    data = rec.to_json()
    for bad in ({k: v for k, v in data.items() if k != "rms"}, {**data, "extra": 1}, {**data, "rms": [1.0]},
                {**data, "maximum": {"pitch": "big"}}, [1, 2], None):
        with pytest.raises(ValueError, match="not a loop record"):
            LoopRecord.from_json(bad)


def test_a_kept_piece_of_another_shape_is_recomputed(tmp_path, monkeypatch):
    """A kept trade-off curve that is valid JSON but not a list of records (damaged, or another
    program's) is computed again, and the numbers are the first run's."""
    import semisub.evaluate as ev_mod
    from semisub.evaluate import evaluate

    monkeypatch.setenv("SEMISUB_EVALUATE_CACHE", str(tmp_path / "kept"))
    cfg = load_config(SITE, [t for t in TINY if not t.startswith("evaluation.effort_points")] +
                      ["evaluation.effort_points=2"])
    first = evaluate(cfg)
    folder = next((tmp_path / "kept").iterdir())
    (folder / "tradeoff_lqg.json").write_text('{"effort_scale": [1.0]}')
    (folder / "tradeoff_h2.json").write_text('[[1.0, {"rms": {}}]]')
    calls = []
    real = ev_mod._tradeoff
    monkeypatch.setattr(ev_mod, "_tradeoff", lambda *a: calls.append(1) or real(*a))
    again = evaluate(cfg)
    assert len(calls) == 2
    np.testing.assert_array_equal(again.statistics["tradeoff_rms"].values, first.statistics["tradeoff_rms"].values)


def test_evaluate_runs_the_strategies_it_is_told_with_the_same_numbers(tiny, evaluated, tmp_path):
    """Issue 40: ``evaluation.strategies`` (``--strategies``) chooses what ``evaluate`` runs beside
    the uncontrolled reference; a chosen strategy's numbers are those of the run of every strategy
    (to 1e-12), and the uncontrolled response alone is a run of its own whose report says so."""
    from semisub.evaluate import evaluate
    from semisub.results.evaluation_report import render_evaluation_report

    some = evaluate(tiny.model_copy(update={"evaluation": tiny.evaluation.model_copy(
        update={"strategies": ("lqg", "h2")})}))
    assert list(some.statistics.strategy.values) == ["uncontrolled", "lqg", "h2"]
    for s in some.statistics.strategy.values:
        for v in ("rms", "stability_margin", "tower_base_del", "force_rms"):
            assert np.allclose(some.statistics[v].sel(strategy=s), evaluated.statistics[v].sel(strategy=s),
                               rtol=1e-12, atol=0, equal_nan=True), (s, v)
    alone = evaluate(load_config(SITE, TINY + LOADS + ["evaluation.strategies=[]"]))
    assert list(alone.statistics.strategy.values) == ["uncontrolled"] and alone.controller is None
    assert np.allclose(alone.statistics["rms"].sel(strategy="uncontrolled"),
                       evaluated.statistics["rms"].sel(strategy="uncontrolled"), rtol=1e-12)
    text = render_evaluation_report(alone)
    assert "Only the uncontrolled response was run" in text and "At equal effort" not in text
    assert "whole-sea IMSC" not in text.split("## What the numbers say")[1]


def test_a_sweep_of_the_uncontrolled_response_alone_reports_its_values(tiny, evaluated, tmp_path):
    """Issue 40: ``sweep.strategies = []`` runs the uncontrolled response alone: its numbers are the
    evaluation's of the same sea (1e-10), the report gives them per sea state (no change against
    itself) and the heat maps map the values."""
    from semisub.results.sweep_report import render_sweep_report, sweep_dataset, sweep_figures, sweep_summary
    from semisub.sweep import run_sweep

    cfg = tiny.model_copy(update={"sweep": tiny.sweep.model_copy(update={"strategies": (), "time_domain": (),
                                                                         "workers": 1})})
    run = run_sweep(cfg, tmp_path / "cases")
    ds = sweep_dataset(run, "{}", cfg.sweep.wohler_exponent)
    assert list(ds.strategy.values) == ["uncontrolled"]
    pitch = float(ds["rms"].sel(hs=3.0, tp=9.0, strategy="uncontrolled", quantity="pitch").mean())
    assert pitch == pytest.approx(float(evaluated.statistics["rms"].sel(strategy="uncontrolled", quantity="pitch")),
                                  rel=1e-10)
    text = render_sweep_report(ds, sweep_summary(run, ds), cfg.sweep.wohler_exponent, cfg.sweep.duration)
    row = next(line for line in text.splitlines() if line.startswith("| 3 | 9 |"))
    assert f"| {pitch:.4g} |" in row and "change against uncontrolled" not in text
    written = sweep_figures(ds, tmp_path / "figures")
    assert [p.name for p in written][-1] == "del_tower_base.png" and all(p.stat().st_size > 0 for p in written)


def test_matching_an_effort_from_a_curves_points_measures_none_of_them_again():
    """Issue 40: ``match_effort`` brackets from the trade-off curve's (scale, RMS) points without
    measuring them again, and lands where the closed form does: RMS force ``c sᵖ`` reaches the target
    at ``s = (target / c)^(1/p)``; a point that failed (None) is not a bracket end."""
    from semisub.experiment import match_effort

    c, p, index, target = 3.0, 0.7, 2, 1.5
    calls: list[float] = []

    class Stats:
        stable = True

        def __init__(self, s):
            self.s = s

        def std(self):
            v = np.zeros(4)
            v[index] = c * self.s**p
            return v

    def stats_at(s):
        calls.append(s)
        return Stats(s)

    curve = [(s, c * s**p) for s in (0.01, 0.1, 1.0)] + [(10.0, None), (100.0, c * 100.0**p)]
    scale, st = match_effort(stats_at, index, target, curve)
    assert scale == pytest.approx((target / c) ** (1 / p), rel=2e-4)
    assert st.std()[index] == pytest.approx(target, rel=1e-4)
    assert not set(calls) & {s for s, _ in curve}  # the curve's points are not measured again
    assert all(0.1 < s < 1.0 for s in calls)
    fresh = match_effort(stats_at, index, target)  # no curve: decades from 1e-4
    assert fresh[0] == pytest.approx(scale, rel=2e-4)
    assert match_effort(stats_at, index, target, [(0.01, c * 0.01**p), (10.0, None)]) is None  # no stable bracket

