"""Issue 45, a newcomer's findings on what the evaluation report says: each sentence that compares is
generated from the numbers it compares, so changing one number changes it (small Datasets of the
report's own variables, built here; the report's functions read nothing else)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import xarray as xr

from semisub.results import evaluation_report as er

STRATEGIES = ["uncontrolled", "single_segment", "whole_sea", "lqg", "h2"]


def _ds(margins=None, force=None, ws_surge=5.57e4, power=(2.0e4, 3.6e4)):
    margins = margins or {"uncontrolled": 2.25e-3, "single_segment": 2.0e-3, "whole_sea": 1.2e-4, "lqg": 1.5e-5,
                          "h2": 1.2e-4}
    s = STRATEGIES
    ds = xr.Dataset(
        {"stability_margin": ("strategy", [margins[k] for k in s]),
         "equal_effort_scale": ("strategy", [np.nan, 1.0, 1.45, 2.0, 0.1]),
         "equal_effort_force_rms": (("strategy", "rigid_dof"),
                                    [[0, 0], [1.1e4, 1.8e6], [ws_surge, 1.8e6], [2e4, 1.8e6], [1e5, 1.8e6]]),
         "equal_effort_power_mean": ("strategy", [0.0, power[0], power[1], 3e4, 1e5]),
         "force_rms": (("strategy", "dof"), force or [[0, 0], [1e4, 1.8e6], [5e4, 1.82e6], [2e4, 1.7e6],
                                                      [1e5, 3.97e7]]),
         "rms_reduction": (("strategy", "quantity"), [[0, 0], [-0.02, -0.03], [0.004, 0.003], [0.001, 0.002],
                                                      [0.54, 0.685]])},
        coords={"strategy": s, "rigid_dof": ["surge", "pitch"], "dof": ["surge", "pitch"],
                "quantity": ["heave", "pitch"]},
        attrs={"equal_effort_dof": "pitch"})
    return ds


def test_loops_with_less_margin_than_the_uncontrolled_plant_are_named_from_the_margins():
    text = er._margin_sentence(_ds())
    assert "whole-sea IMSC (0.00012 1/s, 18.7 × smaller)" in text and "centralised LQG (1.5e-05 1/s, 150 × smaller)" in text
    assert "single-segment IMSC" not in text  # 2.0e-3 against 2.25e-3: not below half
    calm = _ds(margins={"uncontrolled": 2.25e-3, "single_segment": 2e-3, "whole_sea": 3e-3, "lqg": 2e-3, "h2": 3e-3})
    assert er._margin_sentence(calm) == ""


def test_what_equal_effort_leaves_unmatched_is_said_with_its_ratio():
    text = er._unmatched_effort(_ds(), "whole_sea", "single_segment")
    assert "Only the pitch moment is matched" in text
    assert "5.06 × the RMS surge force (5.57e+04 against 1.1e+04 N)" in text and "1.8 × the mean power" in text
    assert er._unmatched_effort(_ds(ws_surge=1.2e4, power=(2e4, 2.5e4)), "whole_sea", "single_segment") == ""


def test_the_bound_is_set_beside_the_same_quantity_and_its_effort():
    ds = _ds()
    e = SimpleNamespace(statistics=ds, dof_names=("surge", "pitch"))
    head = er._headline(e)[0]
    # the best implementable change is the whole-sea IMSC's 0.4 % heave: the bound's heave beside it
    assert "whole-sea IMSC, heave); the H2 bound, on ideal forces, takes 54.0 % off the heave" in head
    assert "spending 21.8 × the whole-sea IMSC's RMS pitch moment" in head
    ds2 = ds.copy(deep=True)
    ds2["force_rms"].loc[dict(strategy="h2", dof="pitch")] = 1.82e6
    assert "spending 1 × the whole-sea IMSC's" in er._headline(SimpleNamespace(statistics=ds2, dof_names=("surge", "pitch")))[0]


def test_strategies_above_the_uncontrolled_h2_cost_are_said():
    assert "single-segment IMSC is above the uncontrolled plant's 4" in er._above_uncontrolled(
        {"uncontrolled": 4.0, "single_segment": 6.8, "h2": 0.87})
    assert er._above_uncontrolled({"uncontrolled": 4.0, "single_segment": 3.9, "h2": 0.87}) == ""


def _time_case(ratios):
    s = ["uncontrolled", "single_segment", "whole_sea"]
    rms = np.ones((3, 2))
    ds = xr.Dataset({"rms": (("strategy", "quantity"), rms),
                     "rms_time_domain": (("strategy", "quantity"), np.asarray(ratios, float).reshape(3, 2)),
                     "rms_record_spread": (("strategy", "quantity"), np.full((3, 2), 0.08))},
                    coords={"strategy": s, "quantity": ["heave", "pitch"]})
    return SimpleNamespace(statistics=ds, metrics={"statistics_window": {"length": 300.0, "difference_period": 1077.0}})


def test_ratios_on_one_side_of_one_are_one_shared_draw_not_a_bias():
    """All six ratios above 1 came from one draw of the sea's phases: the sentence says so, and no
    longer calls it a systematic departure; ratios on both sides say nothing about a shared draw."""
    one_side = er._time_sentence(_time_case([1.06, 1.1, 1.2, 1.15, 1.1, 1.19]))
    assert "one draw's departure, not 6 independent ones" in one_side and "systematic" not in one_side
    assert "a record of the sea's period (1077 s, `evaluation.duration`) narrows it" in one_side
    both = er._time_sentence(_time_case([0.96, 1.04, 1.01, 0.99, 1.02, 0.97]))
    assert "one draw" not in both and "within their own spread" in both


def test_the_grid_words_and_unresolved_loops_come_from_the_grid_metrics():
    g = {"equal_bins": 300, "components": 367, "refined": [{"omega": 0.2365, "half_width": 1.6e-4, "added": 67}],
         "unresolved": {"lqg": {"error": 1.2, "low": 0.6, "omega": 0.9, "half_width": 1e-5, "spacing": 5.8e-3,
                                "resolving_count": 90000}}}
    assert "300 equal bins" in er._grid_words(g) and "0.2365 rad/s (half-width 0.00016 1/s, +67)" in er._grid_words(g)
    assert er._grid_words({**g, "refined": []}) == ""
    lines = er._unresolved_lines(SimpleNamespace(metrics={"truth_grid": g}))
    assert len(lines) == 1 and "centralised LQG's resonance at 0.9 rad/s" in lines[0]
    assert "−60 % to +120 %" in lines[0] and "≥ 90000" in lines[0]
