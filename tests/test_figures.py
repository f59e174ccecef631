"""The figure checklist (issue 16): every axis labelled with its unit, every legend outside the
data, on every figure `semisub run` draws."""

from __future__ import annotations

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from semisub import load_config, segment_model
from semisub.design import design_segment
from semisub.run import simulate_segment

from .conftest import EXAMPLE


@pytest.fixture(scope="module")
def figures(tmp_path_factory, monkeypatch_module):
    import semisub.results.plots as plots
    from semisub.results.job import write_figures

    drawn = []
    monkeypatch_module.setattr(plots, "write_figure_atomic", lambda fig, path, **k: drawn.append((fig, path)) or path)
    cfg = load_config(EXAMPLE, ["simulation.duration=5"])
    result = simulate_segment(design_segment(segment_model(cfg)))
    write_figures(result, tmp_path_factory.mktemp("figs"))
    return drawn


@pytest.fixture(scope="module")
def monkeypatch_module():
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


def test_every_axis_has_a_label_with_its_unit(figures):
    assert len(figures) > 20
    for fig, path in figures:
        for ax in fig.axes:
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                assert label and "[" in label and "]" in label, (path.name, label)


def test_every_legend_is_outside_the_data(figures):
    for fig, path in figures:
        FigureCanvasAgg(fig)
        renderer = fig.canvas.get_renderer()
        fig.tight_layout()
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            box, area = legend.get_window_extent(renderer), ax.get_window_extent(renderer)
            assert box.y1 <= area.y0 + 1.0, f"{path.name}: the legend overlaps the axes"
