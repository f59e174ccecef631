"""Actuators as devices (issue 24): thrusters at a hull point, dead time and bandwidth in the loop,
force and rate limits and end stops in a saturated time-domain run; each against a closed form,
python-control or the linear simulation it must reduce to."""

from __future__ import annotations

import math

import numpy as np
import pytest

from semisub.config import load_config
from semisub.dynamics.lti import DiscreteSystem
from semisub.errors import ConfigError, ModelError
from semisub.simulate.devices import (Actuator, device_block, end_stop, in_series, saturated_run,
                                      thruster_column)
from semisub.simulate.discrete import simulate_lti, zoh

from .test_experiment import SITE, TINY

DT = 0.02
DOFS6 = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def test_a_lagged_and_delayed_actuator_delivers_the_exact_mean_force_of_each_sample():
    """A step command through ⌈τ/T⌉ samples of delay and a first-order lag: the force held over each
    sample is the continuous lag's exact mean over that sample, 1 − (e^{−ωt₀} − e^{−ω(t₀+T)})/(ωT)."""
    w, tau = 2.0, 0.05  # 0.05 s is 2.5 samples: three whole samples
    a = Actuator("x", np.array([1.0, 0.0]), bandwidth=w, dead_time=tau)
    assert a.delay_samples(DT) == 3 and Actuator("y", np.ones(1), dead_time=0.04).delay_samples(DT) == 2
    blk = device_block((a,), 2, DT)
    k = np.arange(300)
    u = np.zeros((2, k.size))
    u[0] = 1.0
    _, y = simulate_lti(blk, u, np.zeros(blk.a.shape[0]))
    t0 = (k - 3) * DT
    exact = np.where(k >= 3, 1 - (np.exp(-w * np.maximum(t0, 0)) - np.exp(-w * (t0 + DT))) / (w * DT), 0.0)
    assert np.abs(y[0] - exact).max() < 1e-12
    assert np.abs(y[1]).max() == 0.0  # the other DOF has no actuator: nothing arrives there


def test_ideal_actuators_have_no_block_and_the_series_is_python_controls():
    """No dynamics, no block; a controller in series with the devices has the frequency response of
    python-control's series connection of the two."""
    import control

    assert device_block((Actuator("x", np.array([1.0])),), 1, DT) is None
    rng = np.random.default_rng(3)
    first = DiscreteSystem(np.diag([0.5, -0.3, 0.8]), rng.standard_normal((3, 2)), rng.standard_normal((2, 3)),
                           rng.standard_normal((2, 2)), DT)
    acts = (Actuator("a", np.array([1.0, 0.0]), bandwidth=5.0, dead_time=0.04),
            Actuator("b", np.array([0.3, 1.0]), bandwidth=1.0))
    then = device_block(acts, 2, DT)
    ours = in_series(first, then)
    ref = control.series(control.ss(first.a, first.b, first.c, first.d, DT), control.ss(then.a, then.b, then.c, then.d, DT))
    for w in (0.1, 1.0, 10.0):
        z = np.exp(1j * w * DT)
        h = ours.c @ np.linalg.solve(z * np.eye(ours.a.shape[0]) - ours.a, ours.b) + ours.d
        assert np.abs(h - ref(z)).max() < 1e-10 * max(1.0, np.abs(h).max())


def test_a_thrusters_generalised_force_is_r_cross_d():
    col = thruster_column("t1", (10.0, 5.0, -20.0), (0.0, 0.0, 1.0), DOFS6)
    np.testing.assert_allclose(col, [0, 0, 1, 5.0, -10.0, 0])  # r × ẑ = (y, −x, 0)
    col = thruster_column("t1", (0.0, 0.0, -20.0), (1.0, 0.0, 0.0), ("surge", "pitch", "q1"))
    np.testing.assert_allclose(col, [1.0, -20.0, 0.0])  # r × x̂ = (0, z, 0)
    with pytest.raises(ModelError, match="moves none of the platform's DOFs"):
        thruster_column("t2", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), ("surge", "pitch"))


def test_two_thrusters_spanning_surge_and_pitch_realise_the_same_imsc_as_those_forces():
    """Thrusters at z = ∓20 m span what forces on surge and pitch span: the least-squares IMSC forces
    on the DOFs are the same to round-off."""
    from semisub.design import design_gains
    from semisub.plant import Plant

    base = TINY + ['control.modes=[{mode = "surge", closed_loop_ratio = 1.455178}, {mode = "pitch", '
                   'real_part_shift = -0.0845319}]', "observer.targets=[]"]
    dofs = load_config(SITE, base + ['control.actuators=["surge", "pitch"]'])
    thr = load_config(SITE, base + ["control.thrusters=[{position = [0.0, 0.0, -20.0]}, {position = [0.0, 0.0, 20.0]}]"])
    assert thr.case_settings().control.actuators == ("t1", "t2")
    ga = design_gains(Plant(dofs).model()).physical_gain
    gb = design_gains(Plant(thr).model()).physical_gain
    assert np.abs(ga - gb).max() < 1e-9 * np.abs(ga).max()


def _plant(m: float, k: float, c: float):
    """One DOF (velocity, displacement) at T, force input."""
    a = np.array([[-c / m, -k / m], [1.0, 0.0]])
    phi, gam = zoh(a, DT)
    return DiscreteSystem(phi, gam @ np.array([[1.0 / m], [0.0]]), np.eye(2), np.zeros((2, 1)), DT)


def test_without_limits_the_saturated_run_is_the_linear_loop():
    """No limit reached, no stop: the sample-by-sample run equals the linear closed loop simulated by
    ``simulate_lti`` (round trip through two independent implementations)."""
    from semisub.experiment import truth_loop

    truth = _plant(2.0, 8.0, 0.1)
    ctrl = DiscreteSystem(np.array([[0.9]]), np.array([[0.05]]), np.array([[-3.0]]), np.array([[-1.0]]), DT)
    c_meas = np.array([[1.0, 0.0]])
    rng = np.random.default_rng(1)
    wave, noise = rng.standard_normal((1, 2000)), 0.01 * rng.standard_normal((1, 2000))
    act = (Actuator("f", np.array([1.0]), force_limit=1e9, rate_limit=1e12),)
    run = saturated_run(truth, c_meas, ctrl, act, (), wave, noise, np.array([0.1, 0.0]))
    cl = truth_loop(truth, ctrl, c_meas)
    _, y = simulate_lti(cl, np.vstack([wave, noise]), np.array([0.1, 0.0, 0.0]))
    np.testing.assert_allclose(run.states, y[:2], atol=1e-12)
    np.testing.assert_allclose(run.force, y[2:], atol=1e-12)
    assert run.force_events[0] == 0 and run.rate_events[0] == 0


def test_the_limits_hold_and_are_counted():
    truth = _plant(2.0, 8.0, 0.1)
    ctrl = DiscreteSystem(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[-50.0]]), DT)
    t = np.arange(3000) * DT
    wave = (20.0 * np.sin(2.0 * t))[None, :]
    act = (Actuator("f", np.array([1.0]), force_limit=5.0, rate_limit=100.0),)
    run = saturated_run(truth, np.array([[1.0, 0.0]]), ctrl, act, (), wave, np.zeros((1, t.size)), np.zeros(2))
    u = run.actuator_force[0]
    assert np.abs(u).max() <= 5.0 + 1e-12
    assert np.abs(np.diff(u)).max() <= 100.0 * DT + 1e-12
    assert run.force_limited[0] > 0.1 and run.force_events[0] >= 2 * (t[-1] * 2.0 / (2 * math.pi)) - 2


def test_an_end_stop_holds_a_pushed_mass_at_the_limit_plus_its_buffer_compliance():
    """A free mass pushed by a constant force against its stop comes to rest at L + F/k_stop."""
    m, force, limit = 5.0, 3.0, 0.2
    truth = _plant(m, 0.0, 0.5)
    stop = end_stop("d1", 0, limit, m, DT)
    assert stop.stiffness == pytest.approx(m * (0.2 * math.pi / DT) ** 2)
    k = 20000
    run = saturated_run(truth, np.zeros((0, 2)), None, (), (stop,), np.full((1, k), force), np.zeros((0, k)),
                        np.zeros(2))
    assert run.states[1, -1] == pytest.approx(limit + force / stop.stiffness, rel=1e-6)
    assert run.stop_events[0] >= 1 and run.stop_fraction[0] > 0.5


@pytest.mark.parametrize("entry, words", [
    ("{position = [0.0, 0.0, -20.0], name = \"q1\"}", "use t1, t2"),
    ("{position = [0.0, 0.0]}", "position"),
    ("{position = [0.0, 0.0, 2000.0]}", "within ±1000 m"),
    ("{position = [0.0, 0.0, -20.0], direction = [0.0, 0.0, 0.0]}", "non-zero vector"),
    ("{position = [0.0, 0.0, -20.0], direction = \"up\"}", "direction"),
    ("{position = [0.0, 0.0, -20.0], bandwidth = 0.0}", "bandwidth"),
    ("{position = [0.0, 0.0, -20.0], force_limit = -1.0}", "force_limit"),
    ("{position = [0.0, 0.0, -20.0], rate_limit = 1e20}", "rate_limit"),
    ("{position = [0.0, 0.0, -20.0], dead_time = -0.1}", "dead_time"),
    ("{position = [0.0, 0.0, -20.0], thrust = 3.0}", "unknown config key"),
    ("{position = [0.0, 0.0, -20.0]}, {position = [0.0, 0.0, 20.0], name = \"t1\"}", "name 't1' twice"),
])
def test_hostile_thrusters_are_refused_in_one_line(entry, words):
    with pytest.raises(ConfigError) as err:
        load_config(SITE, TINY + [f"control.thrusters=[{entry}]"])
    assert words in str(err.value) and "\n" not in str(err.value)


def test_a_thruster_left_out_of_the_named_actuators_or_a_missing_one_is_refused():
    one = "control.thrusters=[{position = [0.0, 0.0, -20.0]}]"
    with pytest.raises(ConfigError, match=r"control.thrusters t1 is not in control.actuators"):
        load_config(SITE, TINY + [one, 'control.actuators=["pitch"]'])
    with pytest.raises(ConfigError, match="control.actuators names 't2'"):
        load_config(SITE, TINY + [one, 'control.actuators=["t1", "t2"]'])
    with pytest.raises(ConfigError, match="control.dead_time"):
        load_config(SITE, TINY + ["control.dead_time=-1"])
    with pytest.raises(ConfigError, match="force_limit"):
        load_config(SITE, TINY + ["superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, force_limit = 0.0}]"])


def test_a_thruster_on_a_dof_the_model_drops_is_refused_by_the_design():
    from semisub.design import design_gains
    from semisub.errors import DesignError
    from semisub.plant import Plant

    cfg = load_config(SITE, TINY + ["control.thrusters=[{position = [0.0, 0.0, 0.0], direction = \"heave\"}]",
                                    'control.modes=[{mode = "surge", closed_loop_ratio = 1.5}]', "observer.targets=[]"])
    with pytest.raises((DesignError, ModelError), match="control.thrusters t1 .* moves none"):
        design_gains(Plant(cfg).model())


@pytest.fixture(scope="module")
def limited():
    """The site example with two lagged thrusters for the platform, forces on the beam, a dead time,
    a 20 kg passive damper with end stops, and limits on every thruster."""
    from semisub.evaluate import evaluate

    cfg = load_config(SITE, [t for t in TINY if not t.startswith("evaluation.duration")] + [
        "evaluation.duration=120", "evaluation.effort_points=3",
        "control.thrusters=[{position = [0.0, 0.0, -20.0], bandwidth = 1.0, force_limit = 2e6, rate_limit = 5e6}, "
        "{position = [0.0, 0.0, 20.0], bandwidth = 1.0, force_limit = 2e6}]",
        'control.actuators=["t1", "t2", "q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"]', "control.dead_time=0.02",
        "superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, damping_ratio = 0.08, stroke_limit = 0.5}]"])
    return cfg, evaluate(cfg)


def test_the_devices_enter_the_loop_and_the_record_agrees_with_the_exact_statistics(limited):
    """Every stable loop with the devices' delay and lag: the linear time-domain record's RMS is the
    exact frequency-domain RMS within 4 of the record's own spread (two computations of one loop)."""
    _, e = limited
    ds = e.statistics
    assert list(ds.actuator.values)[:2] == ["t1", "t2"] and list(ds.actuator_kind.values)[:2] == ["thruster"] * 2
    assert float(ds["actuator_dead_time"].sel(actuator="t1")) == pytest.approx(0.02)
    checked = 0
    for s in ds.strategy.values:
        no_stats = not np.all(np.isfinite(ds["rms"].sel(strategy=s)))  # unstable, or ill-conditioned (next test)
        if not float(ds["stability_margin"].sel(strategy=s)) > 0 or s == "uncontrolled" or no_stats:
            continue
        ratio = ds["rms_time_domain"].sel(strategy=s) / ds["rms"].sel(strategy=s)
        spread = ds["rms_record_spread"].sel(strategy=s)
        assert np.all(np.abs(ratio - 1) <= 4 * spread + 0.02), str(s)
        checked += 1
    assert checked >= 1


def test_the_saturated_run_reduces_to_the_linear_one_where_nothing_is_reached(limited):
    """With no limit and no end stop reached, the uncontrolled plant's limited record is the linear
    one (ratio 1 to 1e-9: the waves' lead-in ends in the record's own periodic start) and a
    controlled one is within 10 % (the lead-in has its own sensor noise); one that reaches them is
    counted, and the report's sentence names exactly those."""
    from semisub.results.evaluation_report import render_evaluation_report

    _, e = limited
    ds = e.statistics
    sat = e.metrics["saturated"]["strategies"]
    quiet, loud = [], []
    for s, r in sat.items():
        if r is None:
            continue
        if r.get("diverged"):
            loud.append(s)
            continue
        reached = any(a["at_force_limit"] > 0 or a["at_rate_limit"] > 0 for a in r["actuators"].values()) or any(
            st["impacts_per_hour"] > 0 for st in r["end_stops"].values())
        (loud if reached else quiet).append(s)
        if not reached and s == "uncontrolled":  # no noise: the lead-in ends in the record's own start
            assert all(abs(v - 1) < 1e-9 for v in r["rms_ratio"].values()), s
        elif not reached:  # the lead-in's own noise leaves a different start: within the record's scatter
            assert all(abs(v - 1) < 0.1 for v in r["rms_ratio"].values()), s
        for a, rec in r["actuators"].items():
            lim = e.metrics["actuators"][a]["force_limit"]
            if lim:
                assert rec["force_maximum"] <= lim * (1 + 1e-12)
    assert quiet  # the uncontrolled plant at least
    report = render_evaluation_report(e)
    section = report.split("## Actuators", 1)[1].split("\n## ", 1)[0]
    from semisub.results.evaluation_report import LABELS

    line = [x for x in section.splitlines() if x.startswith("Limits reached") or x.startswith("No strategy")][0]
    for s in loud:
        assert LABELS[s] in line
    for s in quiet:
        assert LABELS[s] not in line
    assert "saturated_energy_per_hour" in ds and ds["saturated_energy_per_hour"].attrs["units"] == "J"


def test_the_thrusters_force_is_what_the_sweep_reports(limited):
    import json

    from semisub.sweep import run_case

    cfg, e = limited
    case = run_case(json.dumps(cfg.model_dump(mode="json"), sort_keys=True),
                    dict(hs=3.0, tp=9.0, strategy="lqg", seed=1, time_domain=False))
    rms = float(e.statistics["actuator_force_rms"].sel(strategy="lqg", actuator="t1"))
    if np.isfinite(rms):
        assert case["rms"]["actuator_t1"] == pytest.approx(rms, rel=1e-9)


def test_the_damper_example_is_the_floating_wind_example_with_a_damper():
    """examples/floating_wind_damper.toml repeats floating_wind.toml's turbine: every section but the
    damper, the control and the observer is the same, so the two stay one turbine."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "examples"
    a = load_config(root / "floating_wind.toml").model_dump(mode="json")
    b = load_config(root / "floating_wind_damper.toml").model_dump(mode="json")
    dampers = b["superstructure"].pop("mass_dampers")
    a["superstructure"].pop("mass_dampers")
    assert len(dampers) == 1 and dampers[0]["mass"] == 20000.0 and dampers[0]["stroke_limit"] == 2.0
    for key in ("control", "observer"):
        a.pop(key), b.pop(key)
    assert a == b


def test_the_operating_example_is_the_floating_wind_example_in_wind():
    """examples/floating_wind_operating.toml is floating_wind.toml with [wind] (the NREL 5-MW at rated):
    every other section the same; its rated thrust ½ρAC_TU² is the published ~800 kN (within 2 %)."""
    from pathlib import Path

    from semisub.pipeline import build_beam, build_rotor

    root = Path(__file__).resolve().parents[1] / "examples"
    a = load_config(root / "floating_wind.toml").model_dump(mode="json")
    cfg = load_config(root / "floating_wind_operating.toml")
    b = cfg.model_dump(mode="json")
    assert b.pop("wind")["mean_speed"] == 11.4 and a.pop("wind")["mean_speed"] == 0.0
    assert a == b
    thrust, _, z_hub = build_rotor(cfg, build_beam(cfg))
    assert z_hub == pytest.approx(90.0, abs=1e-6) and thrust.hub_speed == pytest.approx(11.4)
    assert thrust.mean_thrust == pytest.approx(8.0e5, rel=0.02)


def test_the_sweeps_plant_without_dampers_is_the_plant_never_given_them():
    """sweep.strategies = ["without_dampers"]: the case is the uncontrolled plant of the configuration
    without the damper, loaded on its own (1e-12); its damper quantities are None; naming it without
    a damper is refused at load."""
    import json

    from semisub.sweep import run_case

    damper = "superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, damping_ratio = 0.08}]"
    cfg = load_config(SITE, TINY + [damper, 'sweep.strategies=["without_dampers", "whole_sea"]'])
    plain = load_config(SITE, TINY)
    case = dict(hs=3.0, tp=9.0, strategy="without_dampers", seed=1, time_domain=False)
    got = run_case(json.dumps(cfg.model_dump(mode="json"), sort_keys=True), case)
    ref = run_case(json.dumps(plain.model_dump(mode="json"), sort_keys=True), {**case, "strategy": "uncontrolled"})
    for q, v in ref["rms"].items():
        assert got["rms"][q] == pytest.approx(v, rel=1e-12, abs=1e-300), q
    assert got["rms"]["stroke_d1"] is None and got["tower_base_del"] == pytest.approx(ref["tower_base_del"], rel=1e-12)
    with pytest.raises(ConfigError, match="superstructure.mass_dampers is empty"):
        load_config(SITE, TINY + ['sweep.strategies=["without_dampers"]'])


def test_the_stroke_trade_off_figure_passes_the_checklist(limited):
    """The tower-base moment against the damper's stroke: labelled with units, legend outside, the
    passive damper's point (uncontrolled) at its own stroke and moment."""
    from semisub.results.evaluation_report import plot_tradeoff_stroke

    from ._figcheck import figure_problems

    _, e = limited
    fig = plot_tradeoff_stroke(e, "d1")
    assert figure_problems(fig) == []
    ds = e.statistics
    star = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "*"][0]
    assert float(star.get_xdata()[0]) == pytest.approx(float(ds["stroke_rms"].sel(strategy="uncontrolled", damper="d1")))
    assert float(star.get_ydata()[0]) == pytest.approx(float(ds["tower_base_moment_rms"].sel(strategy="uncontrolled")))


def test_the_dampers_authority_is_its_inertial_force_at_the_sea_peak_times_its_height(limited):
    """m ω_p² (L/4) z over the uncontrolled RMS tower-base moment, ω_p the truth sea's component
    nearest the JONSWAP peak 2π/Tp (within one component spacing)."""
    cfg, e = limited
    auth = e.metrics["mass_dampers"]["d1"]["authority"]
    wp = 2 * np.pi / cfg.sea.peak_period
    lo, hi = cfg.evaluation.truth_frequency_range
    assert abs(auth["omega_peak"] - wp) <= (hi - lo) / cfg.evaluation.truth_components
    z = cfg.superstructure.length
    assert auth["base_moment_rms"] == pytest.approx(20.0 * auth["omega_peak"] ** 2 * 0.5 / 4 * z, rel=1e-12)
    base = float(e.statistics["tower_base_moment_rms"].sel(strategy="uncontrolled"))
    assert auth["fraction_of_base_moment"] == pytest.approx(auth["base_moment_rms"] / base, rel=1e-12)
    from semisub.results.evaluation_report import render_evaluation_report

    report = render_evaluation_report(e)
    assert f"{100 * auth['fraction_of_base_moment']:.3g} % of the uncontrolled RMS tower-base moment" in report


def test_an_ill_conditioned_loop_has_no_statistics_rather_than_wrong_ones(limited, caplog, monkeypatch):
    """A reported statistic whose noise variance comes out negative beyond 5 % of its variance (a
    1 s dead time on ten actuators gave −200 %, clamped to an RMS of 0) is refused; a loop with one
    has no statistics (not stable: no RMS anywhere), said on the log."""
    import logging

    import semisub.experiment as ex
    from semisub.errors import DesignError
    from semisub.experiment.sea_state import check_positive
    from semisub.plant import Plant

    check_positive(np.array([-0.04, 1.0]), np.array([1.0, 1.0]), 10)  # round-off: kept
    with pytest.raises(DesignError, match="not positive"):
        check_positive(np.array([-4.5e-5, 1.0]), np.array([2.2e-5, 1.0]), 78)
    cfg, _ = limited
    exp = ex.Experiment(Plant(cfg))
    state = exp.sea_state()
    ctrl = ex.controller(exp, state, "lqg")
    good = exp.statistics(state, ctrl)
    assert good.stable and good.covariance is not None
    seen = {}

    def refuse(noise, waves, states, remedy):
        seen["rows"], seen["remedy"] = noise.size, remedy
        raise DesignError(f"the steady-state covariance of this loop is not positive (test); {remedy}")

    monkeypatch.setattr(ex.sea_state, "check_positive", refuse)
    with caplog.at_level(logging.WARNING, logger="semisub.experiment"):
        st = exp.statistics(state, ctrl, "lqg")
    assert st.stability_margin == good.stability_margin and st.covariance is None and not st.stable
    assert seen["rows"] == exp.reported_rows.shape[0]  # the reported statistics are the ones checked
    # issue 38 (unclear): the warning names the strategy, and the dead time only where one is configured
    msg = next(r.getMessage() for r in caplog.records if "no statistics" in r.getMessage())
    assert msg.startswith("strategy lqg: ") and "control.dead_time (its delay lines are" in msg, msg
    cfg0 = load_config(SITE, TINY + ["evaluation.duration=120"])
    exp0 = ex.Experiment(Plant(cfg0))
    st0 = exp0.sea_state()
    exp0.statistics(st0, ex.controller(exp0, st0, "lqg"), "lqg")
    assert "dead_time" not in seen["remedy"] and "control.actuators" in seen["remedy"]


def test_review_findings_stay_fixed(caplog):
    """The hostile review's findings: a thruster's force has its unit (the sweep crashed on it), a
    long dead time on many actuators is refused in one line before any statistics, directions of
    1e-300 and 1e200 are directions, the part of a thruster's push the model drops is said, and a
    passive damper's force limit is said to be unused."""
    import logging

    from semisub.conventions import quantity_unit
    from semisub.design import actuator_set
    from semisub.errors import DesignError
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    assert quantity_unit("actuator_t1") == "N" and quantity_unit("force_pitch") == "N·m"
    with pytest.raises(DesignError) as err:
        Experiment(Plant(load_config(SITE, TINY + ["control.dead_time=1"])))
    assert "control.dead_time = 1 s is not allowed here" in str(err.value) and "\n" not in str(err.value)
    for v in ("1e-300", "1e200"):
        cfg = load_config(SITE, TINY + [f"control.thrusters=[{{position = [0.0, 0.0, -20.0], direction = [{v}, 0.0, 0.0]}}]",
                                        'control.actuators=["t1", "q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"]'])
        assert cfg.control.thrusters[0].unit_direction() == (1.0, 0.0, 0.0)
    cfg = load_config(SITE, TINY + ["control.thrusters=[{position = [30.0, 0.0, -20.0], direction = \"heave\"}]",
                                    'control.actuators=["t1", "surge", "q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"]',
                                    "superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, force_limit = 1e3}]"])
    with caplog.at_level(logging.WARNING, logger="semisub.design"):
        acts = actuator_set(Plant(cfg).model())
    t1 = [a for a in acts if a.name == "t1"][0]
    assert t1.column[list(Plant(cfg).model().eom.dof_names).index("pitch")] == pytest.approx(-30.0)
    text = " ".join(r.getMessage() for r in caplog.records)
    assert "thruster t1 also pushes on heave" in text and "mass damper d1 has a force_limit but is passive" in text


def test_the_trade_off_curves_carry_each_actuators_peak_force(limited):
    """Along each curve the 3-hour expected maximum force is Davenport's from that point's RMS
    (≥ the RMS, at most 6 × it for 3 hours of a band-limited force)."""
    _, e = limited
    ds = e.statistics
    rms, peak = ds["tradeoff_actuator_force_rms"], ds["tradeoff_actuator_force_maximum"]
    assert peak.attrs["units"] == "N"
    ok = np.isfinite(rms.values) & (rms.values > 0)
    assert ok.any()
    ratio = peak.values[ok] / rms.values[ok]
    assert np.all(ratio >= 1.0) and np.all(ratio <= 6.0)


RUN = ['hydrodynamics.bem_comparison="off"', "simulation.duration=20",  # thrusters move the platform's modes
       'control.modes=[{mode = "surge", closed_loop_eigenvalue = -0.04}, {mode = "pitch", weight = 66.7}]']
PAIR = "control.thrusters=[{{position = [0.0, 0.0, -20.0]{a}}}, {{position = [0.0, 0.0, 20.0]{b}}}]"


def _run_design(extra):
    from semisub.design import design_segment
    from semisub.plant import segment_model

    cfg = load_config(ROOT_EXAMPLE, RUN + extra)
    return design_segment(segment_model(cfg))


ROOT_EXAMPLE = SITE.parent / "chapter5.toml"


def test_semisub_run_steps_ideal_actuators_exactly_as_its_linear_loop():
    """Issue 38, case 2: the sample-by-sample run `semisub run` uses for actuators with dynamics or
    limits reduces, with ideal ones, to the one discrete LTI closed loop (Section 4.5) to round-off."""
    from semisub.design import actuator_set
    from semisub.run import _device_run, simulate_segment
    from semisub.scenario import scenario_forces

    d = _run_design([PAIR.format(a="", b="")])
    m = d.model
    lin = simulate_segment(d)
    assert lin.actuator_force is None  # ideal thrusters: the LTI path
    forces = scenario_forces(m, d.observer.c.shape[0])
    noise = forces.unit_noise * d.noise_rms[:, None]
    run, _ = _device_run(d, forces, noise, actuator_set(m), (), 0.01, "exact")
    n = m.eom.n_dof
    x = m.basis.p @ run.states
    scale = np.abs(lin.displacement["controlled"]).max()
    assert np.abs(x[n:] - lin.displacement["controlled"]).max() < 1e-10 * scale
    assert np.abs(run.force - lin.control_force).max() < 1e-10 * np.abs(lin.control_force).max()


def test_semisub_run_honours_a_thrusters_force_limit_and_dead_time(caplog):
    """Issue 38, case 2: a 1 kN thruster delivers at most 1 kN in `semisub run` (it delivered 63.6 kN)
    and says how often it was at its limit; a dead time of three samples delivers the command of
    three samples before (the command recomputed from the recorded observer state, K_F X ẑ)."""
    import logging

    from semisub.design import actuator_set
    from semisub.run import _device_run, simulate_segment
    from semisub.scenario import scenario_forces

    free = simulate_segment(_run_design([PAIR.format(a="", b="")]))
    d = _run_design([PAIR.format(a=", force_limit = 1e3", b="")])
    with caplog.at_level(logging.WARNING):
        r = simulate_segment(d)
    u = r.actuator_force
    assert np.abs(free.control_force).max() > 1e4  # the unlimited design asks for far more
    assert np.abs(u[0]).max() <= 1e3 * (1 + 1e-12) and r.at_force_limit[0] > 0.1
    assert r.at_force_limit[1] == 0.0
    np.testing.assert_allclose(r.control_force, np.column_stack([a.column for a in r.actuators]) @ u, atol=1e-6)
    assert any("t1 was at its force limit (1000 N)" in rec.message for rec in caplog.records)

    d = _run_design([PAIR.format(a="", b=""), "control.dead_time=0.03"])
    m = d.model
    acts = actuator_set(m)
    assert [a.delay_samples(0.01) for a in acts] == [3, 3]
    forces = scenario_forces(m, d.observer.c.shape[0])
    run, a_lin = _device_run(d, forces, forces.unit_noise * d.noise_rms[:, None], acts, (), 0.01, "exact")
    n2 = 2 * m.eom.n_dof
    command = d.imsc.physical_gain @ m.basis.x @ run.controller_states[:n2]
    b = np.column_stack([a.column for a in acts])
    wanted = np.linalg.pinv(b) @ command
    np.testing.assert_allclose(run.actuator_force[:, 3:], wanted[:, :-3], atol=1e-9 * np.abs(wanted).max())
    assert np.abs(run.actuator_force[:, :3]).max() < 1e-9 * np.abs(wanted).max()  # nothing before the delay
    assert a_lin.shape[0] == 2 * n2 + 6  # the linear loop the growth check sees carries the delay lines
    r = simulate_segment(d)
    assert r.discrete_closed_loop.size == 2 * n2 + 6


def test_a_loop_that_grows_within_a_short_run_is_refused_and_the_actuators_are_in_the_dataset():
    """Hostile round (issue 38): a 0.99 s dead time on two thrusters makes elastic 4 grow at 0.052 1/s;
    a 20 s run passed the old e⁵-over-the-run rule and reported a 92.5 % pitch "reduction".  Refused
    now (e^1.04 over the run > e^0.5).  And results.nc carries each actuator's delivered force, its
    limits and the share of the run at them (they were in report.md only)."""
    from semisub.errors import SimulationError
    from semisub.results.dataset import run_dataset
    from semisub.results.summary import design_summary, run_summary
    from semisub.run import simulate_segment

    fast = 'control.modes=[{mode = "surge", closed_loop_eigenvalue = -0.04}, {mode = "pitch", weight = 0.01}]'
    d = _run_design([PAIR.format(a="", b=""), fast, "control.dead_time=0.99"])
    with pytest.raises(SimulationError, match=r"unstable: .* grows at 0.052\d* 1/s .*control.dead_time = 0.99 s"):
        simulate_segment(d)
    d = _run_design([PAIR.format(a=", force_limit = 1e3", b=", rate_limit = 1e3")])
    r = simulate_segment(d)
    ds = run_dataset(r, design_summary(d), run_summary(r))
    assert list(ds["actuator"].values) == ["t1", "t2"] and ds["actuator_force"].attrs["units"] == "t1: N; t2: N"
    np.testing.assert_allclose(ds["actuator_force"].values, r.actuator_force, rtol=1e-6, atol=1e-9)  # bit-rounded
    assert ds["actuator_force_limit"].values[0] == 1e3 and np.isnan(ds["actuator_force_limit"].values[1])
    assert ds["actuator_at_force_limit"].values[0] == pytest.approx(r.at_force_limit[0])
    assert ds["actuator_at_rate_limit"].values[1] > 0.5
    np.testing.assert_allclose(ds["actuator_column"].values @ r.actuator_force, r.control_force, atol=1e-6)
