"""Issue: the whole spectrum — filter bank, summed controller, truth-plant evaluation."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import linalg, signal

from semisub import load_config, segment_model
from semisub.control.multisegment import BandFilter, build_controller, design_filter_bank, sos_state_space
from semisub.design import design_segment
from semisub.errors import DesignError

from .conftest import EXAMPLE

WHOLE = Path(__file__).resolve().parents[1] / "examples" / "whole_spectrum.toml"


def test_sos_state_space_matches_sosfilt():
    sos = signal.butter(2, [0.3 / (2 * np.pi), 0.34 / (2 * np.pi)], btype="bandpass", fs=50.0, output="sos")
    a, b, c, d = sos_state_space(sos)
    x = np.random.default_rng(0).standard_normal(3000)
    s = np.zeros(a.shape[0])
    y = np.empty_like(x)
    for k, xk in enumerate(x):
        y[k] = (c @ s + d[:, 0] * xk)[0]
        s = a @ s + b[:, 0] * xk
    assert np.allclose(y, signal.sosfilt(sos, x), atol=1e-10 * np.abs(y).max())


def test_filter_bank_edges_and_refusals():
    edges = [(1, 0.0, 0.30), (2, 0.30, 0.34), (3, 0.34, np.inf)]
    bank = design_filter_bank(edges, 0.02, "butter", 2)
    assert [f.btype for f in bank] == ["lowpass", "bandpass", "highpass"]
    g = bank[1].response(np.array([0.32, 0.1, 1.0]), 0.02)
    assert abs(g[0]) == pytest.approx(1.0, abs=0.02) and abs(g[1]) < 0.05 and abs(g[2]) < 0.05
    with pytest.raises(DesignError, match="overlap"):
        design_filter_bank([(1, 0.0, 0.32), (2, 0.30, 0.34)], 0.02)
    with pytest.raises(DesignError, match="empty"):
        design_filter_bank([(2, 0.30, 0.30)], 0.02)
    with pytest.raises(DesignError, match="orders 1..8"):
        design_filter_bank(edges, 0.02, "butter", 0)
    with pytest.raises(DesignError, match="Nyquist"):
        design_filter_bank([(2, 100.0, 200.0)], 0.02, "butter", 2)


def test_single_segment_controller_is_the_single_segment_design(example_model):
    # The multi-segment controller with one segment and no filter, closed on the design plant,
    # has the same eigenvalues as the issue-3 closed loop (plant + observer).
    cfg = load_config(EXAMPLE)
    m = segment_model(cfg)
    d = design_segment(m, np.full(10, 1e-3), np.ones(10))
    dt = cfg.simulation.time_step
    ref = d.closed_loop(dt, "exact")
    ctrl = build_controller([d.segment_controller(dt)], [BandFilter(2, 0.0, np.inf, "allpass", None)], dt).system
    # design plant in modal coordinates, force input through Q_vᵀ, velocity measurement C*
    from semisub.simulate import zoh

    basis = m.basis
    n = m.eom.n_dof
    phi, gam = zoh(basis.lam, dt)
    bp = gam @ basis.q[:n].T
    cp = d.observer.c_star
    a = np.block([[phi + bp @ ctrl.d @ cp, bp @ ctrl.c], [ctrl.b @ cp, ctrl.a]])
    ev1 = np.sort_complex(linalg.eigvals(a))
    ev2 = np.sort_complex(linalg.eigvals(ref.a))
    assert np.allclose(ev1, ev2, atol=1e-10)


@pytest.fixture(scope="module")
def bem8(tmp_path_factory):
    """One BEM cache (8 m panels) for the tests of this module: solved once."""
    return tmp_path_factory.mktemp("bem8")


def run(*args):
    return subprocess.run([sys.executable, "-m", "semisub.cli", *args], capture_output=True, text=True)


@pytest.mark.parametrize("override, needle", [
    ("evaluation.segments=[2, 2]", "twice"),
    ("evaluation.segments=[9]", "segments are 1..6"),
    ("evaluation.filter_order=0", "filter_order"),
    ("evaluation.filter_order=12", "filter_order"),
    ("evaluation.truth_components=10", "coarser than the narrowest segment"),
    ("evaluation.truth_frequency_range=[0.01, 5.0]", "truth_frequency_range"),
    ('evaluation.segment_overrides=[{segment = 9, set = []}]', "segment_overrides"),
    ("evaluation.whole_sea_frequency=5.0", "whole_sea_frequency"),
    ("evaluation.effort_range=[1.0, 0.1]", "effort_range"),
    ("evaluation.effort_points=1", "effort_points"),
    ("evaluation.warmup=10.0", "warmup"),
])
def test_bad_evaluation_input_exits_2(override, needle, tmp_path, bem8):
    pytest.importorskip("capytaine")
    proc = run("evaluate", str(WHOLE), "--out", str(tmp_path / "o"), "--set", override,
               "--set", "hydrodynamics.bem_panel_size=8.0", "--set", f'hydrodynamics.bem_cache_dir="{bem8}"',
               "--set", "evaluation.duration=5")
    assert proc.returncode == 2, proc.stderr
    assert needle in proc.stderr.strip().splitlines()[-1] and "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()


def test_segment_override_replaces_the_carried_rules(bem8):
    pytest.importorskip("capytaine")
    from semisub import design_segment
    from semisub.experiment import segment_models
    from semisub.plant import Plant

    # The segment models and designs `evaluate` builds (its truth plant and runs are not needed here).
    base = ["hydrodynamics.bem_panel_size=8.0", f'hydrodynamics.bem_cache_dir="{bem8}"',
            "evaluation.duration=5", "evaluation.segments=[2, 3]"]
    cfg = load_config(WHOLE, base + ['evaluation.segment_overrides=[{segment = 3, set = ["control.modes=[{mode = \\"elastic 1\\", weight = 3.0}]", "observer.targets=[]"]}]'])
    designs = [design_segment(m) for m in segment_models(Plant(cfg), [2, 3], 2)]
    d3 = designs[1]
    assert [x.mode.label for x in d3.imsc.modes] == ["elastic 1"] and d3.imsc.modes[0].weight == 3.0
    assert [x.mode.label for x in designs[0].imsc.modes][0] == "rigid 2"


def test_a_setting_carried_to_a_segment_where_it_cannot_hold_is_taken_at_its_reach_and_said(caplog):
    """Issue 45, item 10: a relative setting valid at the design segment was refused at another
    ("segment 4: control.modes[surge].real_part_shift … is not allowed"), so what the importer writes
    did not run at every segment evaluate designs.  A pitch shift of −0.235 1/s is within the design
    segment's reach (−0.2358) and beyond segments 4–6's: there it is taken at 95 % of the reach, with
    one warning each naming the segment; at the design segment the setting stays as configured, and
    as configured it is still refused where it cannot hold."""
    import logging

    from semisub.config import load_config
    from semisub.design import design_gains
    from semisub.errors import DesignError
    from semisub.experiment import segment_models
    from semisub.plant import Plant

    from .conftest import ROOT

    cfg = load_config(ROOT / "examples" / "whole_spectrum.toml",
                      ['control.modes=[{mode = "pitch", real_part_shift = -0.235}]', "observer.targets=[]"])
    plant = Plant(cfg)
    single = cfg.evaluation.single_segment or cfg.sea.segment
    with caplog.at_level(logging.WARNING):
        models = segment_models(plant, list(range(1, 7)), single)
        cl = {m.segment: design_gains(m).modes[0].closed_loop for m in models}
    said = [r.getMessage() for r in caplog.records if "carried from the design segment" in r.getMessage()]
    assert [m.split(" (")[0] for m in said] == ["segment 4", "segment 5", "segment 6"], said
    for m in models:
        ol = m.basis.find("pitch").eigenvalue
        if m.segment in (4, 5, 6):
            assert -0.235 < cl[m.segment].real - ol.real < 0  # less than asked: the reach
        else:
            assert cl[m.segment].real - ol.real == pytest.approx(-0.235, rel=1e-6)
    with pytest.raises(DesignError, match="real_part_shift = -0.235 is not allowed"):
        design_gains(plant.model(6))  # the setting itself, not carried, at a segment it cannot hold
