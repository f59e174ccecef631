"""Design beyond the worked example: every segment, spectrum and Hs from examples/chapter5.toml.

The targets of the example are relative to each mode's open loop (control.modes,
observer.targets), so only sea keys change here.  With BEM hydrodynamics (coarse mesh, solved
once per session) every combination designs a stable controller and observer and runs; with
the fitted curves of Eq. 5.1–5.2 every combination either designs or is refused in one line
that names the frequency, the range and the remedy (docs/theory.md, "Where the fitted curves
hold").
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from semisub import design_segment, load_config, segment_model
from semisub.errors import ConfigError, SemisubError
from semisub.reference import TABLE_5_2_CLOSED_LOOP, TABLE_5_2_OBSERVER
from semisub.commands import run_job

from .conftest import EXAMPLE

SPECTRA = ("bretschneider", "pierson_moskowitz", "jonswap")
HEIGHTS = (2.0, 4.0, 8.0)
SEGMENTS = range(1, 7)
SHORT = ["simulation.duration=3.0"]


def sea_keys(spectrum: str, hs: float, segment: int) -> list[str]:
    keys = [f'sea.spectrum="{spectrum}"', f"sea.significant_wave_height={hs}", f"sea.segment={segment}"]
    if spectrum == "jonswap":
        keys.append(f"sea.peak_period={4.9 * np.sqrt(hs):.3f}")  # a typical steepness
    return keys


@pytest.fixture(scope="session")
def bem_keys(tmp_path_factory):
    cache = tmp_path_factory.mktemp("bem_any_sea")
    return ['hydrodynamics.source="bem"', "hydrodynamics.bem_panel_size=8.0",
            "hydrodynamics.bem_frequencies=[0.1, 2.0, 20]", f'hydrodynamics.bem_cache_dir="{cache}"']


def assert_stable_design(design) -> None:
    """Controlled modes damped in the applied closed loop; observed modes' errors decay."""
    basis = design.model.basis
    applied = np.asarray(design.imsc.closed_loop_applied)
    observer = np.asarray(design.observer.observer_eigenvalues)
    for d in design.imsc.modes:
        cols = d.mode.columns
        assert d.closed_loop.real < 0, d.mode.label
        assert np.all(applied[cols].real < 0), (d.mode.label, applied[cols])
    for m in design.observer.observed:
        if m.index in {d.mode.index for d in design.imsc.modes}:
            assert np.all(observer[m.columns].real < 0), (m.label, observer[m.columns])
    comb = design.observer.combined_eigenvalues
    assert comb.real.max() <= 1e-9 * max(1.0, np.abs(comb).max())
    assert len(basis.modes) > 0


@pytest.mark.parametrize("spectrum", SPECTRA)
def test_bem_every_segment_and_height_designs_and_runs(spectrum, bem_keys, tmp_path):
    """BEM: 6 segments × Hs {2, 4, 8} m for one spectrum; each designs stably, and `run` writes at
    the lowest and the highest segment of each height."""
    for hs in HEIGHTS:
        for seg in SEGMENTS:
            cfg = load_config(EXAMPLE, bem_keys + SHORT + sea_keys(spectrum, hs, seg))
            model = segment_model(cfg)
            assert_stable_design(design_segment(model))
            if seg not in (SEGMENTS[0], SEGMENTS[-1]):
                continue
            out = tmp_path / f"{hs}_{seg}"
            summary = run_job(cfg, out, figures=False)
            assert (out / "results.nc").is_file() and (out / "report.md").is_file()
            assert json.loads((out / "summary.json").read_text())["design"]["segment"] == seg
            assert summary["run"]["discrete_spectral_radius"] <= 1.0 + 1e-9


def test_bem_with_heave_controls_the_same_physical_modes(bem_keys):
    """Keeping heave adds a rigid pair; the example's DOF-named modes still mean surge and pitch."""
    cfg = load_config(EXAMPLE, bem_keys + SHORT + ['platform.dofs=["surge", "heave", "pitch"]'])
    design = design_segment(segment_model(cfg))
    assert_stable_design(design)
    doms = [d.mode.dominant_dof for d in design.imsc.modes]
    assert doms[:2] == ["surge", "pitch"] and design.imsc.modes[1].mode.label == "rigid 4"


@pytest.mark.parametrize("segment", SEGMENTS)
def test_fitted_all_six_segments_at_4m_design_and_run(segment, tmp_path):
    """Only sea.segment changed: each of the six segments of the Hs = 4 m sea designs and runs."""
    cfg = load_config(EXAMPLE, SHORT + [f"sea.segment={segment}"])
    design = design_segment(segment_model(cfg))
    assert_stable_design(design)
    run_job(cfg, tmp_path / "out", figures=False)
    assert (tmp_path / "out" / "results.nc").is_file()


def test_fitted_segment_2_still_gives_table_5_2():
    """The relative targets of chapter5.toml reproduce Table 5.2's absolute ones at segment 2
    (to the table's four decimals)."""
    design = design_segment(segment_model(load_config(EXAMPLE, SHORT)))
    closed = [d.closed_loop for d in design.imsc.modes]
    assert [round(z.real, 4) for z in closed] == [round(z.real, 4) for z in TABLE_5_2_CLOSED_LOOP[1:6]]
    targets = design.observer.targets
    wanted = [z for z in TABLE_5_2_OBSERVER[1:6]]
    placed = sorted((t for t in targets if t.imag >= 0 and t != 0), key=lambda z: abs(z.imag))
    assert np.allclose(sorted(wanted, key=lambda z: abs(z.imag)), placed, atol=5e-5)


def test_fitted_every_other_combination_designs_or_says_why():
    """Every (spectrum, Hs, segment) with the fitted curves designs, or is refused in one line
    that names the segment's frequency, the fits' range and the remedy."""
    refused = 0
    for spectrum in SPECTRA:
        for hs in HEIGHTS:
            for seg in SEGMENTS:
                try:
                    design = design_segment(segment_model(load_config(EXAMPLE, SHORT + sea_keys(spectrum, hs, seg))))
                except ConfigError as exc:
                    msg = str(exc)
                    assert "\n" not in msg
                    assert f"sea.segment = {seg}" in msg and "rad/s" in msg, msg
                    assert "[1e-06, 0.834]" in msg and "hydrodynamics.source = 'bem'" in msg, msg
                    refused += 1
                    continue
                assert_stable_design(design)
    # Bretschneider at Hs ≥ 4 m lies wholly within the fits; the short seas do not.
    assert 0 < refused < 54


def test_infeasible_absolute_target_names_mode_key_open_loop_and_range():
    cfg = load_config(EXAMPLE, SHORT + ["sea.segment=5"])
    raw = cfg.model_dump(mode="json")
    raw["control"]["modes"][0] = {"mode": "rigid 2", "closed_loop_eigenvalue": -0.04}
    raw["observer"]["targets"][1] = {"mode": "rigid 3", "eigenvalue": [0.01, 0.06]}
    from semisub.config import config_from_dict

    with pytest.raises(SemisubError) as err:
        design_segment(segment_model(config_from_dict(raw)))
    msg = str(err.value)
    assert "\n" not in msg
    # both problems in one message, each with its key, the open loop and what is allowed
    assert "control.modes[rigid 2].closed_loop_eigenvalue = -0.04 is not allowed" in msg
    assert "open-loop eigenvalue is -0." in msg and "closed_loop_ratio > 1" in msg
    assert "observer.targets[rigid 3].eigenvalue" in msg and "Re < 0" in msg


def test_every_inconsistency_is_listed_at_once():
    """One element: elastic 3 does not exist, named by a control mode and an observer target;
    bogus sensors and actuators are refused when loading. Each failure lists all its problems."""
    with pytest.raises(ConfigError) as err:
        load_config(EXAMPLE, SHORT + ["superstructure.elements=1", 'observer.sensors=["surge", "q9"]',
                                      'control.actuators=["bogus"]'])
    assert "observer.sensors names 'q9'" in str(err.value) and "control.actuators names 'bogus'" in str(err.value)
    cfg = load_config(EXAMPLE, SHORT + ["superstructure.elements=1"])
    with pytest.raises(SemisubError) as err:
        design_segment(segment_model(cfg))
    msg = str(err.value)
    for needle in ("control.modes names 'elastic 3'", "observer.targets names 'elastic 3'", "elastic 1–2"):
        assert needle in msg, (needle, msg)
    assert "\n" not in msg


def test_rigid_modes_named_by_their_dof_follow_the_model():
    """`mode = "pitch"` is the pitch pair with or without heave in the model (BEM: heave adds a
    pair that takes the label "rigid 3")."""
    from semisub.control import ModeRequest, design_mode

    plain = segment_model(load_config(EXAMPLE, SHORT))
    assert plain.basis.find("pitch").label == "rigid 3" and plain.basis.find("surge").label == "rigid 2"
    d = design_mode(plain.basis, ModeRequest.of("pitch", real_part_shift=-0.05))
    assert d.mode.label == "rigid 3"
    with pytest.raises(SemisubError, match="no rigid mode is dominated by heave"):
        plain.basis.find("heave")


def test_a_target_makes_its_mode_observed_and_dropping_a_controlled_mode_needs_no_second_edit():
    cfg = load_config(EXAMPLE, SHORT)
    raw = cfg.model_dump(mode="json")
    raw["control"]["modes"] = [m for m in raw["control"]["modes"] if m["mode"] != "elastic 2"]
    from semisub.config import config_from_dict

    design = design_segment(segment_model(config_from_dict(raw)))
    assert "elastic 2" in [m.label for m in design.observer.observed]
    assert "elastic 2" not in [d.mode.label for d in design.imsc.modes]


@pytest.mark.parametrize("setting, value, mode, expect", [
    ("closed_loop_ratio", 2.0, "rigid 2", lambda ol, cl: np.isclose(cl.real, 2.0 * ol.real)),
    ("real_part_shift", -0.05, "rigid 2", lambda ol, cl: np.isclose(cl.real, ol.real - 0.05)),
    ("real_part_shift", -0.05, "rigid 3", lambda ol, cl: np.isclose(cl.real, ol.real - 0.05)),
    ("added_damping_ratio", 0.1, "elastic 1",
     lambda ol, cl: np.isclose(-cl.real / abs(cl), -ol.real / abs(ol) + 0.1, atol=1e-9)),
])
def test_relative_control_settings_mean_what_they_say(setting, value, mode, expect, example_model):
    from semisub.control import ModeRequest, design_mode

    cls, num = mode.split()
    d = design_mode(example_model.basis, ModeRequest(cls, int(num), **{setting: value}))
    assert expect(complex(d.mode.eigenvalue), d.closed_loop)


def test_relative_observer_targets_mean_what_they_say(example_model):
    from semisub.observer import ObserverTarget

    pitch = example_model.basis.mode("rigid", 3)
    ol = complex(pitch.eigenvalue)
    assert ObserverTarget("rigid 3", shift=-0.01 - 0.05j).resolve(pitch) == pytest.approx(ol - 0.01 - 0.05j)
    t = ObserverTarget("rigid 3", added_damping_ratio=0.2).resolve(pitch)
    assert abs(t) == pytest.approx(abs(ol)) and -t.real / abs(t) == pytest.approx(-ol.real / abs(ol) + 0.2)
    with pytest.raises(SemisubError, match="needs Re < 0"):
        ObserverTarget("rigid 3", shift=0.01 + 0j).resolve(pitch)


def test_evaluate_on_the_chapter5_example_says_what_it_needs(tmp_path):
    """The fitted curves stop at 0.834 rad/s; the truth sea reaches 1.9: one line with the remedy."""
    from typer.testing import CliRunner

    from semisub.cli import app

    res = CliRunner().invoke(app, ["evaluate", str(EXAMPLE), "--out", str(tmp_path / "ev")])
    assert res.exit_code == 2
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and "evaluation.truth_frequency_range" in lines[0]
    assert "hydrodynamics.source = 'bem'" in lines[0] and not (tmp_path / "ev").exists()
