"""The figure checklist (issue 16) on every figure `semisub run` draws, in-process; the same
checklist runs on the figures of `evaluate`, `hydro` and `sweep` inside their own test runs
(tests/_figcheck.py)."""

from __future__ import annotations

import pytest

from semisub import load_config, segment_model
from semisub.design import design_segment
from semisub.run import simulate_segment

from ._figcheck import figure_problems
from .conftest import EXAMPLE


@pytest.fixture(scope="module")
def figures(tmp_path_factory, monkeypatch_module):
    import semisub.results.plots as plots
    from semisub.commands import write_figures

    drawn = []
    monkeypatch_module.setattr(plots, "write_figure_atomic", lambda fig, path, **k: drawn.append((fig, path)) or path)
    cfg = load_config(EXAMPLE, ["simulation.duration=5"])
    result = simulate_segment(design_segment(segment_model(cfg)))
    # the fitted curves and, dashed beside them, a second source (here the fitted curves again
    # with another phase: the BEM is checked in test_cli_run's run)
    other = segment_model(load_config(EXAMPLE, ["hydrodynamics.surge_phase=30"])).hydro
    write_figures(result, tmp_path_factory.mktemp("figs"), other)
    return drawn


@pytest.fixture(scope="module")
def monkeypatch_module():
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


def test_every_run_figure_passes_the_checklist(figures):
    assert len(figures) > 20
    assert {p.name for _, p in figures} >= {"fig_5_6_pitch_damping.png", "added_mass_pitch.png", "fig_3_2_partition.png"}
    for fig, path in figures:
        assert figure_problems(fig) == [], path.name


def test_the_checklist_finds_what_it_checks():
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    ax.plot([0.1, 1.0], [1.0, 2.0], label="data")
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("damping")
    ax.legend(loc="upper left")
    found = " ".join(figure_problems(fig))
    assert "y label without a unit" in found and "legend overlaps" in found and "frequency axis" in found


def test_what_the_run_draws_beside_the_model_s_coefficients(tmp_path):
    """hydrodynamics.bem_comparison: "auto" never solves (an empty cache gives none, and says how
    to get it), "off" gives none, the BEM source gets the fitted curves only for the Table 5.1
    hull they describe."""
    pytest.importorskip("capytaine")
    from semisub.pipeline import comparison_hydrodynamics

    cache = f'hydrodynamics.bem_cache_dir="{tmp_path}"'
    other, note = comparison_hydrodynamics(load_config(EXAMPLE, ['hydrodynamics.bem_comparison="auto"', cache]))
    assert other is None and "semisub hydro" in note and list(tmp_path.iterdir()) == []
    other, note = comparison_hydrodynamics(load_config(EXAMPLE, ['hydrodynamics.bem_comparison="off"']))
    assert other is None and "off" in note
    other, note = comparison_hydrodynamics(load_config(EXAMPLE, ["hydrodynamics.source=bem", cache]))
    assert other is not None and other.source == "fitted" and "Table 5.1 hull" in note
    cols = 'platform.columns=[{x = 0.0, y = 0.0, upper_diameter = 20.0, upper_draft = 20.0}]'
    other, note = comparison_hydrodynamics(load_config(EXAMPLE, ["hydrodynamics.source=bem", cols, cache]))
    assert other is None and "BEM alone" in note and "not this one" in note
