"""Issue 45 (a newcomer's finding): the whole-spectrum example's uncontrolled baseline was computed on
300 equal bins that do not resolve the platform's pitch resonance (half-width 1.6e-4 1/s against a
spacing of 5.8e-3 rad/s): its pitch RMS was a third of the continuous sea's, called "exact" in the
report, the warning on stderr alone.  The truth grid is now refined around every resonance of the
uncontrolled truth plant its bins do not resolve (:func:`semisub.sea.refine_partition`)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from semisub.config import load_config
from semisub.sea import bretschneider
from semisub.sea.partition import equal_frequency_partition, partition_from_edges, refine_partition

from .conftest import ROOT

WHOLE = ROOT / "examples" / "whole_spectrum.toml"


def test_refining_keeps_the_energy_and_the_bins_outside_the_window():
    spec = bretschneider(4.0, 10.0)
    base = equal_frequency_partition(spec, 300, 0.15, 1.9)
    fine = refine_partition(spec, base, 0.2365, 1.6e-4, 2.2e-4)
    assert fine.energies.sum() == pytest.approx(base.energies.sum(), rel=1e-12)
    lo, hi = 0.2365 - 50 * 1.6e-4, 0.2365 + 50 * 1.6e-4
    outside = (base.edges < lo - 0.0059) | (base.edges > hi + 0.0059)
    assert np.all(np.isin(base.edges[outside], fine.edges))
    inside = (fine.centres > lo + 0.0059) & (fine.centres < hi - 0.0059)
    assert inside.any() and np.all(np.diff(fine.edges)[inside] <= 2.2e-4 * (1 + 1e-9))
    assert np.all(np.diff(fine.edges) > 0.25 * 2.2e-4 * 0.99) or np.min(np.diff(fine.edges)) > 1e-6  # no slivers
    with pytest.raises(ValueError, match="rising"):
        partition_from_edges(spec, [0.3, 0.2])


def test_a_refined_grid_resolves_an_oscillator_a_coarse_one_misses():
    """A Lorentzian response |H|² = 1/((ω0² − ω²)² + (2σω)²) under a Bretschneider sea, σ = 1.6e-4 1/s:
    resonating at 0.55 rad/s, within the sea's energy: its variance on the refined grid against
    scipy's adaptive quadrature of the continuous integral (2.5 %, the grid tolerance and the
    window's tails); on 300 equal bins it is far off."""
    spec = bretschneider(4.0, 10.0)
    w0, sig = 0.55, 1.6e-4
    h2 = lambda w: 1.0 / ((w0**2 - w**2) ** 2 + (2 * sig * w) ** 2)  # noqa: E731
    exact = integrate.quad(lambda w: h2(w) * float(spec.density(w)), 0.15, 1.9, points=[w0], limit=2000,
                           epsrel=1e-9)[0]
    base = equal_frequency_partition(spec, 300, 0.15, 1.9)
    coarse = float(np.sum(h2(base.centres) * base.amplitudes**2 / 2))
    from semisub.simulate.frequency import resolving_spacing

    fine = refine_partition(spec, base, w0, sig, resolving_spacing(sig))
    refined = float(np.sum(h2(fine.centres) * fine.amplitudes**2 / 2))
    assert abs(coarse / exact - 1) > 0.3
    assert refined == pytest.approx(exact, rel=0.025)
    assert fine.centres.size < 500  # 300 bins and about a hundred more, not the 8141 equal ones


def test_the_whole_spectrum_baseline_is_the_continuous_seas(bem6_cache):
    """On the whole-spectrum example's truth plant, the uncontrolled pitch RMS of the refined truth
    sea against scipy's quadrature of the same loop's response over the continuous spectrum (3 %):
    the experiment's grid, not a property of the test's oscillator."""
    pytest.importorskip("capytaine")
    from semisub.experiment import Experiment
    from semisub.experiment.truth import sea_phasors
    from semisub.plant import Plant
    from semisub.simulate.frequency import loop_form, sinusoid_response

    cfg = load_config(WHOLE, ["hydrodynamics.bem_panel_size=6.0", "hydrodynamics.bem_frequencies=[0.1, 2.0, 39]",
                              f'hydrodynamics.bem_cache_dir="{bem6_cache}"', "evaluation.radiation_order=10",
                              "evaluation.shaping_resonators=10"])
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    assert state.refined and state.freqs.size > cfg.evaluation.truth_components
    wr = state.refined[0][0]
    row = exp.named_rows["pitch"][: exp.nx]
    plant = exp.plant
    form = loop_form(exp.truth.discrete.a)  # one Schur form for every frequency the quadrature asks

    def density(w: float) -> float:
        _, ph = sea_phasors(plant.hydro, plant.platform, exp.n, np.array([w]), np.array([1.0]))
        y = sinusoid_response(exp.truth.discrete, np.array([w]), ph, form=form)[0][: exp.nx]
        return float(abs(row @ y) ** 2 * plant.spectrum.density(w))
    lo, hi = cfg.evaluation.truth_frequency_range
    exact = integrate.quad(density, lo, hi, points=[wr], limit=1000, epsrel=1e-5)[0]
    assert exp.statistics(state, None).rms("pitch") ** 2 == pytest.approx(exact, rel=0.03)
