"""semisub.loads (issue 25): the slow-drift algebra against Newman's integral, and the mean offset
against the Cummins truth plant's static response."""

from __future__ import annotations

import numpy as np
import pytest

from semisub.config import load_config
from semisub.loads import _static, drift_in_sea

from .test_experiment import SITE, TINY


def test_a_constant_drift_coefficient_gives_newmans_integral():
    """T constant: 8T²∫∫S(ω)S(ω+μ)dω dμ = 4T²m₀², the discrete pairs' 2T²Σ_{i<j}a_i²a_j² less the
    diagonal Σa⁴; the mean force T Σa² = 2T m₀; the spectrum integrates to the variance."""
    w = np.linspace(0.2, 2.0, 400)
    dw = w[1] - w[0]
    s = np.exp(-((w - 0.7) / 0.15) ** 2)  # any smooth spectrum [m²·s/rad]
    a = np.sqrt(2 * s * dw)
    m0 = float(np.sum(s) * dw)
    t = 3.0e4
    mean, rms, mu, spec = drift_in_sea(w, a, np.array([0.1, 3.0]), np.array([[t], [t]]))
    assert mean[0] == pytest.approx(2 * t * m0, rel=1e-12)
    assert rms[0] ** 2 == pytest.approx(4 * t**2 * m0**2 - t**2 * np.sum(a**4), rel=1e-12)
    assert rms[0] ** 2 == pytest.approx(4 * t**2 * m0**2, rel=0.015)  # the left-out diagonal: 1.2 % here
    assert np.sum(spec[:, 0]) * (mu[1] - mu[0]) == pytest.approx(rms[0] ** 2, rel=1e-12)


def test_the_mean_offset_is_the_truth_plants_static_response():
    """A moored version of the site example: K⁻¹F of the coupled stiffness (with the
    superstructure's weight) equals the Cummins truth plant's DC response −C A⁻¹ B F to 1e-6."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    cfg = load_config(SITE, TINY + ["platform.mooring_stiffness=[2e5, 0, 0, 0, 5e9, 0]", "superstructure.gravity=true"])
    exp = Experiment(Plant(cfg))
    t = exp.truth
    n = exp.n
    f = np.zeros(n)
    f[exp.names.index("surge")] = 1.0e5
    dc = -np.linalg.solve(t.a, t.b @ f)[n : 2 * n]
    eom = equations_of_motion(exp.plant.platform, exp.plant.beam, exp.plant.hydro, 0.5)
    ours = _static(eom.stiffness, f, [])
    assert np.abs(ours - dc).max() <= 1e-6 * np.abs(dc).max()


def test_the_slow_drift_through_the_truth_plant_is_the_coupled_models(bem6_cache):
    """A moored Table 5.1 hull with a drag member: the Cummins truth plant's response to Newman's
    slow-drift force (its principal components per bin of the difference frequency) against the
    frequency-domain coupled model solved bin by bin (coefficients at the bin's frequency, clipped to
    the BEM grid): surge RMS within 2 %; the mean under the mean drift force is K⁻¹F̄ (1e-6)."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    from .conftest import SHARED_BEM6

    member = ('platform.members=[{name="leg", end_a=[30.0, 0.0, -59.0], end_b=[30.0, 0.0, 5.0], diameter=6.0, '
              'drag_coefficient=1.0}]')
    cfg = load_config(SITE, TINY + SHARED_BEM6 + [f'hydrodynamics.bem_cache_dir="{bem6_cache}"',
                                                  "platform.mooring_stiffness=[2e6, 0, 0, 0, 5e10, 0]", member])
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    d, wd = exp.load_statistics(state, None, state.loads["wave_drift"]), state.drift
    n = exp.n
    np.testing.assert_allclose(d.mean[n: 2 * n], wd.offset, rtol=1e-6, atol=1e-9 * np.abs(wd.offset).max())
    mu, amp = wd.slow_components(exp.names)
    p = exp.plant
    lo, hi = p.hydro.frequency_range
    var = 0.0
    for w, a in zip(mu, amp):
        eom = equations_of_motion(p.platform, p.beam, p.hydro, float(np.clip(w, lo, hi)))
        var += 0.5 * abs(np.linalg.solve(eom.stiffness - w**2 * eom.mass + 1j * w * eom.damping, a)[0]) ** 2
    assert d.rms(exp.row(n)) == pytest.approx(np.sqrt(var), rel=0.02)
    # the force's principal components carry its variance
    assert np.sum(amp[:, 0] ** 2) / 2 == pytest.approx(wd.slow_force_rms[0] ** 2, rel=1e-9)


# -- the net static load at rest (platform.static_load) ---------------------------------------------

def test_a_static_load_tilts_the_platform_by_its_stiffness_and_bends_the_tower_by_the_tip_moment():
    """platform.static_load through the uncontrolled truth plant, a moored site platform with a
    tip body 2 m upwind of the tower top (the superstructure's weight terms off): the mean is K⁻¹F
    of the coupled stiffness (1e-6); the platform's pitch is M_y / K₅₅ and its surge F_x / K₁₁ (the
    rigid and elastic stiffness blocks are apart); the tower-base moment is the tip body's weight
    moment m g x_tip alone (the cantilever under a tip moment, which Hermite elements give exactly),
    whatever the net M_y; the time-domain draws carry the same mean."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.experiment import Experiment, load_draws
    from semisub.plant import Plant

    m_tip, x_tip, f = 2.0e5, -2.0, [1.0e5, 0.0, 0.0, 0.0, 3.0e7, 0.0]
    cfg = load_config(SITE, TINY + ["platform.mooring_stiffness=[2e5, 0, 0, 0, 5e9, 0]",
                                    f"superstructure.tip_mass={m_tip}", f"superstructure.tip_offset=[{x_tip}, 1.5]",
                                    f"platform.static_load={f}"])
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    load = state.loads["static"]
    assert load.frequencies.size == 0 and "platform.static_load" in load.long_name
    st = exp.load_statistics(state, None, load)
    n = exp.n
    eom = equations_of_motion(exp.plant.platform, exp.plant.beam, exp.plant.hydro, 0.5)
    x = _static(eom.stiffness, load.mean, [])
    np.testing.assert_allclose(st.mean[n: 2 * n], x, rtol=1e-6, atol=1e-9 * np.abs(x).max())
    k = eom.stiffness
    assert k[0, 1] == 0.0 and not np.any(k[:2, 2:])
    assert st.mean[n + 1] == pytest.approx(f[4] / k[1, 1], rel=1e-6)  # pitch
    assert st.mean[n] == pytest.approx(f[0] / k[0, 0], rel=1e-6)  # surge
    g = cfg.hydrodynamics.gravity
    assert st.mean_of(exp.base_row) == pytest.approx(m_tip * g * x_tip, rel=1e-6)
    np.testing.assert_allclose(load_draws(exp, state, 1).mean, load.mean, rtol=1e-12)


def test_an_unmoored_dof_under_a_static_load_has_no_mean_and_none_is_no_load():
    """The Chapter 5 platform floats free in surge: a static surge force has no static response (the
    mean is None, as for the drift); a zero static load is no load at all."""
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    exp = Experiment(Plant(load_config(SITE, TINY + ["platform.static_load=[1e5, 0, 0, 0, 0, 0]"])))
    state = exp.sea_state()
    assert exp.load_statistics(state, None, state.loads["static"]).mean is None
    exp = Experiment(Plant(load_config(SITE, TINY + ["platform.static_load=[0, 0, 0, 0, 0, 0]"])))
    assert "static" not in exp.sea_state().loads


@pytest.mark.parametrize("value, needle", [
    ("[1.0, 2.0]", "platform.static_load = [1.0, 2.0] is not allowed: give 6 values (it has 2)"),
    ("[0, 0, 0, 0, 0, 0, 0]", "give 6 values (it has 7)"),
    ("[0, 0, nan, 0, 0, 0]", "platform.static_load = nan is not allowed: must be finite"),
    ("[0, 0, 0, 0, inf, 0]", "platform.static_load = inf is not allowed: must be finite"),
    ("[2e12, 0, 0, 0, 0, 0]", "platform.static_load surge = 2000000000000.0 N is not allowed: a finite load of magnitude at most 1e+12"),
    ("[true, 0, 0, 0, 0, 0]", "must be a number"),
    ('["a", 0, 0, 0, 0, 0]', "platform.static_load = [\"a\", 0, 0, 0, 0, 0] is not allowed: must be a number, and 'a' is none"),
    ('["1e5", 0, 0, 0, 0, 0]', "must be a number, not text"),
    ("[0, 0, 1e6, 0, 0, 0]", "platform.static_load heave = 1e+06 N is not allowed: platform.dofs"),
    ("[0, 0, 0, 0, 0, -5e5]", "platform.static_load yaw = -500000 N·m is not allowed: platform.dofs"),
])
def test_a_bad_static_load_is_refused_naming_the_key(value, needle):
    """Damaged, implausible and dropped static loads in one line: the wrong count, nan, inf, a load
    beyond 1e12, a boolean or text, a load on a DOF the model does not keep (it would vanish)."""
    from semisub.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        load_config(SITE, TINY + [f"platform.static_load={value}"])
    msg = str(info.value)
    assert needle in msg and "\n" not in msg, msg


def test_a_slow_mode_beside_a_free_dof_does_not_hide_a_static_pitch():
    """The hostile round's case: the unmoored site platform with the wind's drag on its tower, which
    damps the free surge's velocity so slightly (an eigenvalue within 1e-9 of the integrator's)
    that a Schur split took it for a second integrator and lost the static state.  The static pitch
    moment's mean pitch is M_y / K₅₅ (1e-6: no surge–pitch stiffness), uncontrolled and through
    every stable loop the evaluation builds."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    cfg = load_config(SITE, TINY + ["platform.static_load=[0, 0, 0, 0, 3e7, 0]", "wind.mean_speed=20.0",
                                    "wind.tower_drag_coefficient=0.6", 'wind.spectrum="none"'])
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    eom = equations_of_motion(exp.plant.platform, exp.plant.beam, exp.plant.hydro, 0.5)
    assert eom.stiffness[0, 1] == 0.0
    st = exp.load_statistics(state, None, state.loads["static"])
    assert st.mean is not None
    assert st.mean[exp.n + 1] == pytest.approx(3e7 / eom.stiffness[1, 1], rel=1e-6)
    assert st.mean[exp.n] == 0.0 or abs(st.mean[exp.n]) < 1e-9  # the free surge held at zero


def test_a_mean_tilt_beyond_the_linear_range_and_a_drifting_load_are_said(caplog):
    """The hostile round's cases: a static pitch moment of 1e12 N·m tilts the site platform by M_y / K₅₅,
    hundreds of radians; a static surge force on its unmoored surge has no mean.  Each is warned
    with its value and kept in the load's record (the report's sentences, tests/test_experiment.py)."""
    import logging

    from semisub.dynamics.eom import equations_of_motion
    from semisub.evaluate import LINEAR_TILT, _load_metrics
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    exp = Experiment(Plant(load_config(SITE, TINY + ["platform.static_load=[0, 0, 0, 0, 1e12, 0]"])))
    state = exp.sea_state()
    fd = {n: {"performance": {q: (1.0 if n == "uncontrolled" else None) for q, _ in exp.performance}} for n in exp.evaluated}
    with caplog.at_level(logging.WARNING):
        out = _load_metrics(exp, state, {}, fd)
    k55 = equations_of_motion(exp.plant.platform, exp.plant.beam, exp.plant.hydro, 0.5).stiffness[1, 1]
    tilt = out["static"]["beyond_linear"]["pitch"]
    assert tilt == pytest.approx(1e12 / k55, rel=1e-6) and tilt > LINEAR_TILT
    assert "the mean pitch is" in caplog.text and "beyond the 10°" in caplog.text
    exp = Experiment(Plant(load_config(SITE, TINY + ["platform.static_load=[1e6, 0, 0, 0, 0, 0]"])))
    caplog.clear()
    with caplog.at_level(logging.WARNING):
        out = _load_metrics(exp, exp.sea_state(), {}, fd)
    assert out["static"]["drifting"] == ["surge"] and "no restoring" in caplog.text
    assert out["static"]["strategies"]["uncontrolled"]["mean"]["pitch"] is None
