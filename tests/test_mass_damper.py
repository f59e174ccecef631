"""Mass dampers on the superstructure (issue 24): a mass on a spring and dashpot whose stroke is a
DOF of the model, checked against closed forms (a tuned damper on a one-mode structure, Den
Hartog's optimum), against the point mass it becomes when its spring is stiff (the tip body's
independent assembly, with gravity and on the platform), and its configuration's hostile input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import linalg

from semisub.config import load_config
from semisub.errors import ConfigError, ModelError
from semisub.structure.beam import MassDamper, TipBody, assemble_beam

from .conftest import EXAMPLE

L, EI, RHO = 10.0, 1.79e5, 39.3


def _first_mode(b):
    w2, phi = linalg.eigh(b.stiffness, b.mass)
    v = phi[:, 0] / phi[0, 0]  # unit tip displacement (q1 is the tip's)
    return float(np.sqrt(w2[0])), float(v @ b.mass @ v)


def _frequencies(b) -> np.ndarray:
    return np.sqrt(linalg.eigh(b.stiffness, b.mass, eigvals_only=True))


@pytest.mark.parametrize("mu", [0.005, 0.02, 0.05])
def test_a_tuned_damper_splits_the_mode_as_the_two_dof_closed_form(mu):
    """Undamped, tuned to the cantilever's first mode (modal mass M₁ at the tip, ω₁): the model's two
    lowest frequencies are the 2-DOF system's, mass [[M₁ + m, m], [m, m]], stiffness diag(M₁ω₁², mω₁²)
    in (tip, stroke), i.e. (ω/ω₁)² = 1 + μ/2 ± √(μ + μ²/4); within 0.2 % (the higher modes)."""
    base = assemble_beam(16, L, EI, RHO, 0.0)
    w1, m1 = _first_mode(base)
    md = mu * m1
    b = assemble_beam(16, L, EI, RHO, 0.0, dampers=(MassDamper(md, L, md * w1**2),))
    got = _frequencies(b)[:2]
    closed = w1 * np.sqrt(1 + mu / 2 + np.array([-1, 1]) * np.sqrt(mu + mu**2 / 4))
    assert got == pytest.approx(closed, rel=2e-3)
    m2 = np.array([[m1 + md, md], [md, md]])
    k2 = np.diag([m1 * w1**2, md * w1**2])
    assert got == pytest.approx(np.sqrt(linalg.eigh(k2, m2, eigvals_only=True)), rel=2e-3)
    assert b.dof_names[-1] == "d1" and b.n_beam == 32


def test_den_hartogs_optimum_gives_his_peak():
    """Den Hartog's damper (tuning 1/(1+μ), ζ = √(3μ/(8(1+μ)³))) on an undamped structure: the tip's
    response to a tip force peaks at √(1 + 2/μ) times the first mode's static compliance 1/(M₁ω₁²)
    (Den Hartog, Mechanical Vibrations, 1956, §3.3), within 3 % (his optimum is for one mode)."""
    base = assemble_beam(16, L, EI, RHO, 0.0)
    w1, m1 = _first_mode(base)
    mu = 0.02
    md = mu * m1
    wd, zeta = w1 / (1 + mu), np.sqrt(3 * mu / (8 * (1 + mu) ** 3))
    b = assemble_beam(16, L, EI, RHO, 0.0, dampers=(MassDamper(md, L, md * wd**2, 2 * zeta * md * wd),))
    c = np.zeros_like(b.mass)
    c[-1, -1] = 2 * zeta * md * wd
    f = np.zeros(b.mass.shape[0])
    f[0] = 1.0  # a unit force on the tip's translation (q1)
    w = np.linspace(0.7 * w1, 1.3 * w1, 4001)
    amp = [abs(np.linalg.solve(b.stiffness - x**2 * b.mass + 1j * x * c, f)[0]) for x in w]
    assert np.max(amp) * m1 * w1**2 == pytest.approx(np.sqrt(1 + 2 / mu), rel=0.03)
    assert b.damping is not None and b.damping[-1, -1] == pytest.approx(2 * zeta * md * wd)


@pytest.mark.parametrize("gravity", [None, 9.81])
def test_a_stiff_damper_is_the_point_mass_it_carries(gravity):
    """With a spring 1e8 × stiffer than the beam's first mode needs, the damper's mass moves with the
    top: the beam's frequencies (all but the damper's own), its rigid-body matrix, couplings and
    weight terms equal those of the same mass as a tip body (assembled independently), to 1e-5."""
    md = 40.0
    stiff = MassDamper(md, L, md * (1e4 * 2.37) ** 2)
    a = assemble_beam(8, L, EI, RHO, 1.0, tip=TipBody(50.0), dampers=(stiff,), gravity=gravity)
    b = assemble_beam(8, L, EI, RHO, 1.0, tip=TipBody(50.0 + md), gravity=gravity)
    assert _frequencies(a)[:6] == pytest.approx(_frequencies(b)[:6], rel=1e-5)
    assert np.allclose(a.rigid_mass, b.rigid_mass, rtol=1e-12, atol=1e-9)
    assert np.allclose(a.coupling[:, :16], b.coupling, rtol=1e-12, atol=1e-9)
    if gravity:
        assert np.allclose(a.rigid_gravity, b.rigid_gravity, rtol=1e-12)
        assert np.allclose(a.gravity_coupling[:, :16], b.gravity_coupling, rtol=1e-12, atol=1e-9)


def test_a_damper_on_the_platform_model_is_a_mode_of_its_own_and_an_actuator(tmp_path):
    """Through the configuration: the stroke is a DOF (d1) of the segment model, the modes count one
    pair more, the damper at mid-height splits no mode it is not tuned to, and an actuator on d1
    alone (an active mass damper) designs with its realisation reported."""
    from semisub.design import design_segment
    from semisub.plant import segment_model

    damper = 'superstructure.mass_dampers=[{mass = 50.0, frequency = 0.3776, damping_ratio = 0.05}]'
    plain = segment_model(load_config(EXAMPLE))
    model = segment_model(load_config(EXAMPLE, [damper]))
    assert model.eom.dof_names[-1] == "d1" and model.eom.n_dof == plain.eom.n_dof + 1
    assert len(model.basis.modes) == len(plain.basis.modes) + 1
    cfg = load_config(EXAMPLE, [damper, 'control.actuators=["d1"]',
                                'control.modes=[{mode = "elastic 1", added_damping_ratio = 0.05}]',
                                'observer.targets=[]'])
    d = design_segment(segment_model(cfg))
    assert d.imsc.actuator_dofs == ("d1",) and set(d.imsc.realisation_error) >= {"elastic 1"}
    n = d.model.eom.n_dof
    assert np.count_nonzero(np.abs(d.imsc.physical_gain).sum(axis=1)) == 1  # only d1 pushes
    assert np.abs(d.imsc.physical_gain[n - 1]).max() > 0


@pytest.mark.parametrize("entry, words", [
    ("{mass = 20.0}", "exactly one of frequency [Hz] and stiffness [N/m] (got neither)"),
    ("{mass = 20.0, frequency = 0.4, stiffness = 1e3}", "(got both)"),
    ("{mass = 20.0, frequency = 0.4, damping = 1.0, damping_ratio = 0.1}", "at most one of damping_ratio and damping"),
    ("{mass = 20.0, frequency = 0.4, height = 11.0}", "height = 11.0 is not allowed: within 0 … 10 m"),
    ("{mass = -1.0, frequency = 0.4}", "mass"),
    ("{mass = 1e12, frequency = 0.4}", "mass"),
    ("{mass = 20.0, frequency = 0.4, name = \"q3\"}", "use d1, d2"),
    ("{mass = 20.0, frequency = 0.4, stroke_limit = 0.0}", "stroke_limit"),
    ("{mass = 20.0, frequency = 0.4, spring = 3.0}", "unknown config key"),
])
def test_hostile_mass_dampers_are_refused_in_one_line(entry, words):
    with pytest.raises(ConfigError) as err:
        load_config(EXAMPLE, [f"superstructure.mass_dampers=[{entry}]"])
    assert words in str(err.value) and "\n" not in str(err.value)


def test_two_dampers_by_one_name_and_an_actuator_on_a_missing_stroke_are_refused():
    two = "superstructure.mass_dampers=[{mass = 5.0, frequency = 0.4}, {mass = 5.0, frequency = 2.0, name = \"d1\"}]"
    with pytest.raises(ConfigError, match="name 'd1' twice"):
        load_config(EXAMPLE, [two])
    with pytest.raises(ConfigError, match="control.actuators names 'd2'"):
        load_config(EXAMPLE, ["superstructure.mass_dampers=[{mass = 5.0, frequency = 0.4}]", 'control.actuators=["d2"]'])
    ok = load_config(EXAMPLE, ["superstructure.mass_dampers=[{mass = 5.0, frequency = 0.4}, {mass = 5.0, frequency = 2.0}]"])
    assert ok.superstructure.damper_names() == ("d1", "d2")
    with pytest.raises(ModelError, match="height"):
        assemble_beam(4, L, EI, RHO, 0.0, dampers=(MassDamper(1.0, 12.0, 1.0),))


@pytest.mark.parametrize("band, rel", [((0.5, 6.0), 0.15), ((2.0, 3.0), None)])
def test_the_exceedance_probability_is_the_monte_carlo_frequency(band, rel):
    """Rice's Poisson crossings against 1500 random-phase records of a Gaussian sum: for a broad band
    the fraction whose |x| reaches 3σ within T agrees within 15 %; for a narrow band the crossings
    come in clumps (one envelope excursion, several crossings), so Rice overstates it: an upper bound."""
    from semisub.simulate.fatigue import exceedance_probability

    rng = np.random.default_rng(11)
    w = np.linspace(*band, 120)
    c = np.full(w.size, 0.1)
    m0, m2 = 0.5 * np.sum(c**2), 0.5 * np.sum(c**2 * w**2)
    t = np.arange(0.0, 60.0, 0.05)
    hits = 0
    for _ in range(3):
        ph = rng.uniform(0, 2 * np.pi, (500, w.size))
        x = np.real((c * np.exp(1j * ph)) @ np.exp(1j * np.outer(w, t)))
        hits += int(np.sum(np.max(np.abs(x), axis=1) >= 3 * np.sqrt(m0)))
    p = exceedance_probability(m0, m2, 3 * np.sqrt(m0), 60.0)
    if rel is None:
        assert hits / 1500 < p
    else:
        assert hits / 1500 == pytest.approx(p, rel=rel)
    assert exceedance_probability(m0, m2, 0.0, 1e-9) == pytest.approx(0.0, abs=1e-6)
    assert exceedance_probability(m0, m2, 10 * np.sqrt(m0), 3600.0) < 1e-15


def test_evaluate_reports_the_dampers_stroke_against_its_limit(tmp_path):
    """A tuned damper on the site example's tower: evaluate's dataset holds each strategy's RMS
    stroke (the frequency-domain RMS of d1), its 3-hour expected maximum (Davenport from the
    stroke's and its velocity's RMS) and the probability of reaching ±limit, and the report's
    table says which strategies would reach the end stop, from those numbers."""
    from semisub.evaluate import evaluate
    from semisub.results.evaluation_report import render_evaluation_report
    from semisub.simulate.fatigue import expected_maximum

    from .test_experiment import SITE, TINY

    # 20 kg, 5 % of the 10 m beam's mass, tuned near its first mode (0.378 Hz)
    cfg = load_config(SITE, TINY + ['superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, '
                                    'damping_ratio = 0.08, stroke_limit = 0.05}]'])
    e = evaluate(cfg)
    ds = e.statistics
    assert list(ds.damper.values) == ["d1"] and ds["stroke_rms"].attrs["units"] == "m"
    for s in ds.strategy.values:
        fd = e.metrics["strategies"][str(s)]["frequency_domain"]
        sd, sv = fd["rms"]["d1"], fd["rms_velocity"]["d1"]
        if sd is None:
            assert np.isnan(ds["stroke_rms"].sel(strategy=s, damper="d1"))
            continue
        assert float(ds["stroke_rms"].sel(strategy=s, damper="d1")) == pytest.approx(sd, rel=1e-12)
        assert float(ds["stroke_maximum"].sel(strategy=s, damper="d1")) == pytest.approx(
            expected_maximum(sd**2, sv**2, 3 * 3600.0), rel=1e-12)
    report = render_evaluation_report(e)
    table = report.split("## Mass damper d1", 1)[1].split("\n## ", 1)[0]
    over = [s for s in ds.strategy.values if float(ds["stroke_maximum"].sel(strategy=s, damper="d1")) > 0.05]
    assert ("beyond the ±0.05 m stroke" in table) == bool(over)
    # the sweep's case of the same sea state reports the same stroke (one experiment)
    import json

    from semisub.sweep import run_case

    case = run_case(json.dumps(cfg.model_dump(mode="json"), sort_keys=True),
                    dict(hs=3.0, tp=9.0, strategy="whole_sea", seed=1, time_domain=False))
    fd = e.metrics["strategies"]["whole_sea"]["frequency_domain"]
    if fd["rms"]["d1"] is not None:
        assert case["rms"]["stroke_d1"] == pytest.approx(fd["rms"]["d1"], rel=1e-9)
        assert case["rms"]["force_d1"] == pytest.approx(fd["force_rms"]["d1"], rel=1e-9)
    # the passive damper alone against the plant without it, from the two RMS in the dataset
    a = float(ds["rms"].sel(strategy="uncontrolled", quantity="q1"))
    b = float(ds["rms_without_dampers"].sel(quantity="q1"))
    assert f"q1 (tower top) {100 * (a / b - 1):+.1f} %".replace("-", "−") in table


def test_den_hartog_on_the_coupled_model_and_its_equal_peaks():
    """`tune_damper` on Chapter 5's model: its platform barely moves at the beam's first mode, so the
    mode and modal mass at the tip are the clamped cantilever's (0.1 %, 0.5 %); the damper it returns,
    put into the configuration, gives the tip two response peaks of equal height (Den Hartog's fixed
    points, within 10 %) at √(1 + 2/μ) of the mode's static compliance (within 8 %)."""
    import tomllib

    from semisub.plant import segment_model
    from semisub.tmd import tune_damper

    cfg = load_config(EXAMPLE)
    t = tune_damper(cfg, 10.0)
    w1, m1 = _first_mode(assemble_beam(cfg.superstructure.elements, L, cfg.superstructure.bending_stiffness,
                                       cfg.superstructure.mass_per_length, 0.0))
    assert t.natural_frequency == pytest.approx(w1, rel=1e-3) and t.modal_mass == pytest.approx(m1, rel=5e-3)
    entry = tomllib.loads(t.toml(10.0, L))["superstructure"]["mass_dampers"][0]
    assert entry["frequency"] == pytest.approx(t.frequency / (2 * np.pi), rel=1e-5)
    model = segment_model(load_config(EXAMPLE, ["superstructure.mass_dampers=[{mass = %r, frequency = %r, "
                                                "damping_ratio = %r}]" % (10.0, entry["frequency"],
                                                                          entry["damping_ratio"])]))
    eom = model.eom
    tip = eom.dof_names.index("q1")
    f = np.zeros(eom.n_dof)
    f[tip] = 1.0
    w = np.linspace(0.6 * w1, 1.4 * w1, 6001)
    amp = np.array([abs(np.linalg.solve(eom.stiffness - x**2 * eom.mass + 1j * x * eom.damping, f)[tip]) for x in w])
    below, above = amp[w < t.natural_frequency].max(), amp[w >= t.natural_frequency].max()
    assert below == pytest.approx(above, rel=0.10)
    assert max(below, above) * t.modal_mass * t.natural_frequency**2 == pytest.approx(np.sqrt(1 + 2 / t.mass_ratio),
                                                                                      rel=0.08)


@pytest.mark.parametrize("args, words", [
    (["--mass", "0"], "mass = 0.0 is not allowed"),
    (["--mass", "10", "--mode", "elastic 99"], "elastic 99"),
    (["--mass", "10", "--height", "12"], "height"),
])
def test_the_tmd_command_refuses_in_one_line(args, words):
    from typer.testing import CliRunner

    from semisub.cli import app

    res = CliRunner().invoke(app, ["tmd", str(EXAMPLE), *args])
    assert res.exit_code == 2 and words in res.output and "Traceback" not in res.output


def test_the_attachment_row_is_the_dampers_own_kinematics():
    """The tuning's displacement row at a height equals the coupling the damper's assembly puts on the
    beam DOFs there (two independent paths through the shape functions), between nodes and on one."""
    from semisub.structure.beam import attachment_row

    base = assemble_beam(5, L, EI, RHO, 0.0)
    for z in (0.0, 3.3, 4.0, 7.77, L):
        md = 2.0
        b = assemble_beam(5, L, EI, RHO, 0.0, dampers=(MassDamper(md, z, 100.0),))
        assert np.allclose((b.coupling[0, :10] - base.coupling[0]) / md, attachment_row(base, z), atol=1e-12), z


def test_the_plant_without_its_dampers_is_the_plant_never_given_them():
    """Plant.without_dampers: the same platform and hydrodynamics object, the beam of a configuration
    without dampers (matrix for matrix), and the truth plant's uncontrolled RMS of that configuration."""
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    from .test_experiment import SITE, TINY

    damped = Plant(load_config(SITE, TINY + ["superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37}]"]))
    bare, plain = damped.without_dampers(), Plant(load_config(SITE, TINY))
    assert bare.platform is damped.platform and bare.hydro is damped.hydro
    assert np.array_equal(bare.beam.mass, plain.beam.mass) and bare.beam.dof_names == plain.beam.dof_names
    a, b = Experiment(bare), Experiment(plain)
    sa, sb = a.statistics(a.sea_state(), None), b.statistics(b.sea_state(), None)
    assert np.allclose(sa.std(), sb.std(), rtol=1e-10)


def test_equal_stroke_matches_each_strategys_stroke_to_the_passive_dampers(tmp_path):
    """evaluate's equal-stroke comparison: every strategy reached has, at its matched effort, the
    passive damper's RMS stroke (recomputed from its controller at that effort, independently of
    the matching); the report's sentence carries the table's numbers."""
    from semisub.evaluate import evaluate
    from semisub.experiment import Experiment, controller_builder
    from semisub.plant import Plant
    from semisub.results.evaluation_report import render_evaluation_report

    from .test_experiment import SITE, TINY

    cfg = load_config(SITE, TINY + ['superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, damping_ratio = 0.08}]',
                                    'control.actuators=["d1"]', 'control.modes=[{mode = "elastic 1", weight = 10.0}]',
                                    'observer.targets=[{mode = "elastic 1", added_damping_ratio = 0.1}]',
                                    'evaluation.segment_overrides=[]'])
    e = evaluate(cfg)
    ds = e.statistics
    target = float(ds.attrs["equal_stroke_rms"])
    assert target > 0 and ds.attrs["equal_stroke_damper"] == "d1"
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    k = exp.n + exp.names.index("d1")
    reached = 0
    for s in ds.strategy.values:
        sc = float(ds["equal_stroke_scale"].sel(strategy=s))
        if s == "uncontrolled" or not np.isfinite(sc):
            continue
        st = exp.statistics(state, controller_builder(exp, state, str(s))(sc))
        assert float(st.std()[k]) == pytest.approx(target, rel=2e-3), s
        reached += 1
    assert reached >= 1
    report = render_evaluation_report(e)
    assert "At the passive damper's RMS stroke" in report


def test_a_controlled_mode_without_an_observer_gain_is_said(caplog):
    """A controlled mode with no observer target has no measurement gain: on the truth plant, with
    no wave-force estimate, its estimate and control stay zero. The design says so on the log."""
    import logging

    from semisub.design import design_segment
    from semisub.plant import segment_model

    sets = ['control.modes=[{mode = "elastic 1", weight = 10.0}]', "observer.targets=[]"]
    with caplog.at_level(logging.WARNING, logger="semisub.design"):
        d = design_segment(segment_model(load_config(EXAMPLE, sets)))
    assert any("elastic 1 is controlled but has no measurement gain" in r.getMessage() for r in caplog.records)
    m = d.model.basis.find("elastic 1")
    assert not np.any(d.observer.mu[m.columns.start : m.columns.stop])
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="semisub.design"):
        design_segment(segment_model(load_config(EXAMPLE)))
    assert not [r for r in caplog.records if "measurement gain" in r.getMessage()]


SOFT = ["superstructure.youngs_modulus=7.6e9", "superstructure.damping_ratio=0.01",
        "evaluation.truth_frequency_range=[0.15, 1.9]", "evaluation.truth_components=60"]
"""Chapter 5 with its beam softened until the first mode (0.50 rad/s) lies in the wave band, and
1 % structural damping (an undamped beam has no steady state on the truth plant); on the shared
6 m BEM (the fitted curves of Section 5.1 are not causal, so their Cummins plant is not theirs:
26 % apart here, where the BEM's agree to 0.1 %)."""


@pytest.fixture(scope="module")
def soft(bem6_cache):
    from .conftest import SHARED_BEM6

    return load_config(EXAMPLE, SOFT + SHARED_BEM6 + [f'hydrodynamics.bem_cache_dir="{bem6_cache}"'])


def test_the_base_moment_in_the_sea_is_the_truth_plants(soft):
    """`tmd.base_moment_rms` (the hydrodynamics at each component's frequency, solved directly)
    against the Cummins truth plant's exact steady state (radiation memory fitted by a state space).
    On the equal bins both missed the platform's pitch resonance (0.235 rad/s, half-width 1.7e-4
    1/s) and agreed to 0.06 %; each now refines its grid around it (issue 45) and both give the
    continuous sea's moment, 13.4–13.9 kN·m against 9.25 on the bins: 4 % apart, the fitted
    radiation memory shifting the resonance by 0.2 % on the steep flank of the sea (S ∝ ω^14 there).
    On one grid (the experiment's) the two agree to 4 %, and each refinement changes the moment
    by more than 40 %."""
    from semisub.experiment import Experiment
    from semisub.plant import Plant
    from semisub.tmd import base_moment_rms, truth_grid

    exp = Experiment(Plant(soft))
    state = exp.sea_state()
    truth = state.uncontrolled.rms(exp.base_row)
    plant = Plant(soft)
    assert state.refined and truth_grid(plant)[0].size > soft.evaluation.truth_components
    assert base_moment_rms(plant) == pytest.approx(truth, rel=0.05)
    assert base_moment_rms(plant, (), state.freqs, state.amps) == pytest.approx(truth, rel=0.05)
    from semisub.experiment import truth_sea

    assert base_moment_rms(plant, (), *truth_sea(soft, plant.hydro, plant.spectrum, plant.partition)) < 0.7 * truth


def test_the_optimised_damper_beats_den_hartog_and_a_grid_around_it(soft):
    """On the softened Chapter 5 beam the damper matters (Den Hartog's halves the RMS tower-base
    moment on the refined truth grid: 13,956 → 7,440 N·m, the optimum 7,414); the optimiser's point is no worse than Den Hartog's, off the search range's edges, and a
    5 × 5 grid of ±3 % in frequency and ±20 % in damping around it finds nothing 0.1 % lower."""
    from semisub.plant import Plant
    from semisub.structure.beam import MassDamper
    from semisub.tmd import base_moment_rms, optimise_damper, truth_grid

    cfg = soft
    o = optimise_damper(cfg, 10.0)
    assert o.rms_den_hartog < 0.6 * o.rms_without and o.rms <= o.rms_den_hartog and not o.at_bound
    p = Plant(cfg)
    w, a = truth_grid(p)
    best = min(base_moment_rms(p, (MassDamper(10.0, L, 10.0 * (o.frequency * f) ** 2,
                                                2 * o.damping_ratio * z * 10.0 * o.frequency * f),), w, a)
               for f in np.linspace(0.97, 1.03, 5) for z in np.linspace(0.8, 1.2, 5))
    assert best >= o.rms * (1 - 1e-3)


def test_a_passive_damper_stays_passive_under_the_default_actuators():
    """control.actuators = [] means forces on every DOF, but not between a damper's mass and the
    structure: its stroke gets no force unless named (the review found the stroke actuated)."""
    from semisub.design import design_segment
    from semisub.plant import segment_model

    d = design_segment(segment_model(load_config(EXAMPLE, ["superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37}]"])))
    assert "d1" not in d.imsc.actuator_dofs and len(d.imsc.actuator_dofs) == d.model.eom.n_dof - 1
    assert not np.any(d.imsc.physical_gain[d.model.eom.dof_names.index("d1")])
    active = design_segment(segment_model(load_config(EXAMPLE, ["superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37}]",
                                                                'control.actuators=["surge", "pitch", "d1"]'])))
    assert active.imsc.actuator_dofs == ("surge", "pitch", "d1")


@pytest.mark.parametrize("name", ["d01", "d０", "d1000", "d²"])
def test_damper_names_beyond_d1_to_d999_are_refused(name):
    with pytest.raises(ConfigError, match="use d1, d2"):
        load_config(EXAMPLE, [f'superstructure.mass_dampers=[{{mass = 5.0, frequency = 0.4, name = "{name}"}}]'])


@pytest.mark.parametrize("helps", [True, False])
def test_tmd_optimise_says_plainly_when_no_damper_of_that_mass_helps(monkeypatch, helps):
    """Issue 45, item 3: `semisub tmd … --optimise` printed a TOML block headed "optimised" for a damper
    that raised the RMS tower-base moment (1.281e7 → 1.327e7 N·m).  The words follow the two numbers:
    with the optimum above the RMS without the damper it says no damper of that mass helps and heads the
    entry as the best found, not a recommendation; below, by how much it lowers it."""
    from typer.testing import CliRunner

    import semisub.tmd as tmd
    from semisub.cli import app

    def fake(cfg, mass, height=None, mode=None):
        t = tmd.tune_damper(cfg, mass, height, mode)
        rms = 1.327e7 if not helps else 1.2e7
        return tmd.Optimum(t, t.frequency, t.damping_ratio, rms, 1.333e7, 1.281e7, 40)

    monkeypatch.setattr(tmd, "optimise_damper", fake)
    res = CliRunner().invoke(app, ["tmd", str(EXAMPLE), "--mass", "20", "--optimise", "--set",
                                   'hydrodynamics.bem_comparison="off"'])
    assert res.exit_code == 0, res.output
    if helps:
        assert "The optimum lowers it 6.3 %" in res.output and ", optimised" not in res.output
        assert "# optimised for" in res.output
    else:
        assert "No damper of 20 kg" in res.output and "1.327e+07 N·m against 1.281e+07 N·m without (+3.6 %)" in res.output
        assert "not a recommendation" in res.output and "# best found (it does not help in this sea) for" in res.output


def test_a_run_through_an_active_damper_reports_its_force_not_flat_dof_forces(tmp_path):
    """Issue 45, item 2: `semisub run` of a damper design listed seven DOFs at 0 N, drew seven flat
    control_force_*.png and left out the only actuator, d1.  The report's actuator table has d1's force
    and stroke (the dataset's numbers), the figures its force, and no flat DOF-force figure."""
    import xarray as xr

    from semisub.commands import run_job

    cfg = load_config(EXAMPLE, ['hydrodynamics.bem_comparison="off"', "simulation.duration=20",
                                "superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, damping_ratio = 0.08}]",
                                'control.actuators=["d1"]', 'control.modes=[{mode = "elastic 1", added_damping_ratio = 0.05}]',
                                'observer.targets=[{mode = "elastic 1", added_damping_ratio = 0.2}]'])
    summary = run_job(cfg, tmp_path / "r")
    acts = summary["run"]["actuators"]
    assert [a["actuator"] for a in acts] == ["d1"] and acts[0]["kind"] == "mass_damper" and acts[0]["rms"] > 0
    report = (tmp_path / "r" / "report.md").read_text()
    assert f"| d1 | mass damper | {acts[0]['rms']:.4g} N |" in report
    figs = sorted(p.name for p in (tmp_path / "r" / "figures").iterdir())
    assert "actuator_force_d1.png" in figs and not any(f.startswith("control_force_") for f in figs)
    with xr.open_dataset(tmp_path / "r" / "results.nc") as ds:
        assert list(ds["actuator"].values) == ["d1"]
        assert float(np.sqrt(np.mean(ds["actuator_force"].values ** 2))) == pytest.approx(acts[0]["rms"], rel=1e-5)
