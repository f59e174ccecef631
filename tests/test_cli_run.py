"""`semisub design` and `semisub run`: acceptance, outputs, atomicity and bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from semisub.reference import TABLE_5_2_CLOSED_LOOP_CORRECTED, TABLE_5_2_OBSERVER

from ._figcheck import checked_cli, read_log
from ._markdown import table_problems
from .conftest import EXAMPLE, NO_BEM, ROOT


def run(*args):
    return subprocess.run([sys.executable, "-m", "semisub.cli", *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def design_json():
    proc = run("design", str(EXAMPLE), "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_design_json_acceptance(design_json):
    d = design_json
    for key in ("open_loop", "closed_loop", "observer"):
        vals = [complex(*p) for p in d[key]]
        assert len(vals) == 20
        keys = [(round(abs(z.imag), 12), z.real) for z in vals]
        assert keys == sorted(keys)
    for k, row in enumerate(d["modes"]):
        cl, ol, ob = complex(*row["closed_loop"]), complex(*row["open_loop"]), complex(*row["observer"])
        if row["role"] in ("controlled", "partner"):
            ref = TABLE_5_2_CLOSED_LOOP_CORRECTED[k]
            assert abs(cl - ref) <= 0.02 * max(abs(ref), 1e-9) + 1e-12, row["mode"]
        else:
            assert abs(cl - ol) <= 1e-6 * abs(ol), row["mode"]
        if row["observed"] and row["mode"] != "rigid 1":
            assert abs(ob - TABLE_5_2_OBSERVER[k]) <= 1e-6 * abs(TABLE_5_2_OBSERVER[k]), row["mode"]
    assert d["G_C"]["matrix"] and d["mu"]["matrix"]
    # Undamped residual beam modes sit on the imaginary axis; spillover of the realised forces
    # moves two of them by ~1e-10 1/s (growth time ~50 years), which the margin reports as is.
    assert d["combined_stability_margin"] > -1e-8


COARSE_BEM = ["hydrodynamics.bem_panel_size=10.0", "hydrodynamics.bem_frequencies=[0.1, 2.0, 8]"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """The example's run, its BEM comparison on a coarse mesh, every figure checked as written."""
    base = tmp_path_factory.mktemp("run")
    out = base / "ch5"
    sets = COARSE_BEM + [f'hydrodynamics.bem_cache_dir="{base / "bem"}"']
    proc = subprocess.run(checked_cli(base / "figures.log") + ["run", str(EXAMPLE), "--out", str(out)]
                          + [a for kv in sets for a in ("--set", kv)], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    (base / "stdout.txt").write_text(proc.stdout)
    return out


def test_every_run_figure_passes_the_checklist_and_has_the_bem_beside_the_fitted_curves(run_dir):
    checked = read_log(run_dir.parent / "figures.log")
    assert set(checked) == {p.name for p in (run_dir / "figures").iterdir()}
    assert {n: p for n, p in checked.items() if p} == {}
    report = (run_dir / "report.md").read_text()
    assert "BEM (Capytaine, 10 m panels" in report and "dashed beside the fitted curves" in report
    for name in ("fig_5_3_surge_damping", "fig_5_6_pitch_damping", "fig_5_7_surge_excitation", "added_mass_pitch"):
        assert f"`figures/{name}.png`" in report, name
    import re

    named = set(re.findall(r"`figures/([^`]+\.png)`", report))
    assert named == set(checked)  # the report names every figure written, and only those


def test_run_writes_every_output(run_dir):
    assert {p.name for p in run_dir.iterdir()} == {"results.nc", "figures", "summary.json", "report.md", ".semisub"}
    figs = {p.name for p in (run_dir / "figures").iterdir()}
    for n in range(10, 28):
        assert any(f.startswith(f"fig_5_{n}_") for f in figs), n
    for n in (3, 5, 6, 7, 8):
        assert any(f.startswith(f"fig_5_{n}_") for f in figs), n
    assert "fig_3_2_partition.png" in figs
    # estimates only at the DOFs the response figures show (not one figure per beam node)
    assert {f for f in figs if f.startswith("estimate_")} == {
        f"estimate_{d}_velocity.png" for d in ("surge", "pitch", "q1", "q2", "q5", "q6")}
    assert not [p for p in run_dir.parent.iterdir() if p.name.startswith(".")]


def test_summary_reductions_and_claims(run_dir):
    s = json.loads((run_dir / "summary.json").read_text())
    q = s["run"]["quantities"]
    assert len(q) == 12
    for row in q:
        assert {"rms_uncontrolled", "rms_controlled", "rms_reduction"} <= row.keys()
        assert row["rms_reduction"] == pytest.approx(1 - row["rms_controlled"] / row["rms_uncontrolled"])
    est = s["run"]["velocity_estimates"]
    assert len(est) == 10 and all("estimate_error" in e for e in est)
    claims = s["run"]["claims"]
    assert claims["dissertation_rms_reduction"] == 0.5 and claims["dissertation_velocity_estimate_error"] == 0.1
    report = (run_dir / "report.md").read_text()
    assert "about 50 %" in report and "around 10 %" in report and "Table 5.2" in report


def test_dataset_has_units_long_names_and_provenance(run_dir):
    with xr.open_dataset(run_dir / "results.nc", engine="h5netcdf") as ds:
        for name, var in ds.variables.items():
            assert "units" in var.attrs and "long_name" in var.attrs, name
        assert ds["displacement"].attrs["units"].startswith("surge: m; pitch: rad")
        assert str(ds["velocity_unit"].sel(dof="pitch").values) == "rad/s"
        assert str(ds["force_unit"].sel(dof="pitch").values) == "N·m"
        assert ds.sizes["time"] == 12001 and list(ds["case"].values) == ["uncontrolled", "controlled"]
        cfg = json.loads(ds.attrs["config_json"])
        assert cfg["sea"]["segment"] == 2 and "semisub_version" in ds.attrs
        # responses in single precision rounded to 14 bits: RMS within 3e-5 of the summary's
        rms = float(np.sqrt((ds["displacement"].sel(case="controlled", dof="pitch").astype(float) ** 2).mean()))
        s = json.loads((run_dir / "summary.json").read_text())
        pitch = [x for x in s["run"]["quantities"] if x["quantity"] == "pitch"][0]
        assert rms == pytest.approx(pitch["rms_controlled"], rel=3e-5)
    assert (run_dir / "results.nc").stat().st_size <= 3_000_000  # the demo's 120 s, compressed


def test_interrupted_run_leaves_no_partial_files(tmp_path, monkeypatch):
    import semisub.commands as runmod
    from semisub import load_config

    def boom(*_a, **_k):
        raise KeyboardInterrupt

    monkeypatch.setattr(runmod, "write_figures", boom)
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        runmod.run_job(load_config(EXAMPLE, ["simulation.duration=5", NO_BEM]), out)
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("override, needle", [
    ('control.modes=[{mode = "elastic 9", weight = 1.0}]', "elastic 9"),
    ('control.modes=[{mode = "elastic 1", weight = -1.0}]', "weight"),
    ('control.modes=[{mode = "rigid 1", closed_loop_eigenvalue = -0.03}, {mode = "rigid 2", closed_loop_eigenvalue = -0.04}]', "only half"),
    ('observer.targets=[{mode = "elastic 1", eigenvalue = [0.2, 2.0]}]', "needs Re < 0"),
    ('observer.targets=[{mode = "rigid 1", eigenvalue = [-0.01, 0.0]}]', "unobservable"),
    ("simulation.time_step=0", "simulation.time_step"),
    ("simulation.time_step=-0.01", "simulation.time_step"),
    ("simulation.time_step=0.2", "Nyquist"),
    ("simulation.integrator=euler", None),
    ('observer.sensors=["surge", "q99"]', "q99"),
    ('control.actuators=["surge", "spin"]', "spin"),
])
def test_bad_design_and_run_input_exits_2(override, needle, tmp_path):
    cmd = "design" if "time_step" not in override and "integrator" not in override else "run"
    args = [cmd, str(EXAMPLE), "--set", override]
    if cmd == "run":
        args += ["--out", str(tmp_path / "o")]
    if needle is None:
        # Euler with T = 0.01 s is allowed for the real modes here (|1 + λT| < 1): it must run.
        proc = run(*args, "--set", "simulation.duration=2", "--no-figures")
        assert proc.returncode == 0, proc.stderr
        return
    proc = run(*args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert lines and needle in lines[-1] and "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()


def test_euler_integrator_refused_when_unstable(tmp_path):
    # The observer's real surge mode at −0.04 needs T < 2/0.04 = 50 s; with T = 0.05 s it runs;
    # the refusal needs a faster real mode: a real target of −50 1/s with T = 0.05 gives |1 − 2.5| > 1.
    proc = run("run", str(EXAMPLE), "--out", str(tmp_path / "o"), "--set", "simulation.integrator=euler",
               "--set", "simulation.time_step=0.05", "--set", "simulation.duration=2",
               "--set", 'control.modes=[{mode = "rigid 2", closed_loop_eigenvalue = -50.0}]',
               "--set", "observer.targets=[]")
    assert proc.returncode == 2 and "euler" in proc.stderr and "|1 + λT|" in proc.stderr


def test_output_folder_is_replaced_as_a_whole_or_not_at_all(tmp_path):
    """Issue 11.2: a read-only entry inside the old folder does not leave a mix of old and new;
    issue 11.3: staging left by a killed run is removed by the next; files get normal permissions."""
    import os

    from semisub import load_config
    from semisub.commands import run_job

    out = tmp_path / "out"
    cfg = load_config(EXAMPLE, ["simulation.duration=1"])
    run_job(cfg, out, figures=False)
    (out / "report.md").unlink()
    locked = out / "report.md"
    locked.mkdir()
    (locked / "inner").write_text("old")
    locked.chmod(0o500)
    stale = tmp_path / ".out.999999.abc.part"  # a killed run's staging (pid not running)
    stale.mkdir()
    try:
        run_job(cfg, out, figures=False)
    finally:
        for p in tmp_path.rglob("*"):
            if p.is_dir():
                p.chmod(0o700)
    assert (out / "report.md").is_file() and (out / "results.nc").is_file()
    assert not stale.exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
    mask = os.umask(0)
    os.umask(mask)
    assert (out / "summary.json").stat().st_mode & 0o777 == 0o666 & ~mask


@pytest.mark.parametrize("make, needle", [
    (lambda p: p.write_text("x"), "is not a folder"),
    (lambda p: (p.parent.chmod(0o500)), "is not writable"),
])
def test_unwritable_output_is_refused_before_computing(tmp_path, make, needle):
    import os

    if os.geteuid() == 0 and "writable" in needle:
        pytest.skip("root writes anywhere")
    base = tmp_path / "base"
    base.mkdir()
    out = base / "o"
    make(out)
    try:
        proc = run("run", str(EXAMPLE), "--out", str(out), "--set", "simulation.duration=1")
    finally:
        base.chmod(0o700)
    assert proc.returncode == 2 and needle in proc.stderr and "Traceback" not in proc.stderr
    assert "model and design" not in proc.stderr  # refused before the computation started


def test_sigterm_is_handled_like_ctrl_c(tmp_path):
    """Issue 11.3: SIGTERM during a run keeps the old output and leaves no staging behind."""
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "semisub.cli", "run", str(EXAMPLE), "--out", str(out),
                             "--set", "simulation.duration=600", "--set", NO_BEM], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    time.sleep(6.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_reports_parse_to_their_tables_and_the_readme_matches_the_run(run_dir):
    import re

    assert table_problems((run_dir / "report.md").read_text()) == []
    # no two prose lines in a row (Markdown would merge them into one paragraph: issue 27 item 10)
    lines = (run_dir / "report.md").read_text().splitlines()
    prose = [bool(ln.strip()) and not ln.lstrip().startswith(("|", "-", "#", "*", "!", "`")) for ln in lines]
    assert [lines[k] for k in range(1, len(lines)) if prose[k] and prose[k - 1]] == []
    readme = (ROOT / "README.md").read_text()
    # every figure the README lists for the demo exists after the run
    listed = re.search(r"\(Figs\. ([0-9.,–; ]+);", readme).group(1)
    figs = {p.name for p in (run_dir / "figures").iterdir()}
    for item in (x.strip() for x in listed.split(",")):
        lo, _, hi = item.partition("–")
        ch, first = lo.split(".")
        last = hi.split(".")[1] if hi else first
        for k in range(int(first), int(last) + 1):
            assert any(f.startswith(f"fig_{ch}_{k}_") for f in figs), f"Fig. {ch}.{k}"
    # every PNG the README names under the demo's folder is one the run wrote
    for name in re.findall(r"out/chapter5/figures/([A-Za-z0-9_]+\.png)", readme):
        assert name in figs, name
    # the README's numbers are the run's
    claims = json.loads((run_dir / "summary.json").read_text())["run"]["claims"]
    mean = float(re.search(r"controlled responses ([0-9.]+) % smaller on average", readme).group(1))
    assert mean == pytest.approx(100 * claims["mean_rms_reduction"], abs=0.05)
    q = {x["quantity"]: x for x in json.loads((run_dir / "summary.json").read_text())["run"]["quantities"]}
    pitch = float(re.search(r"\(pitch ([0-9]+) %", readme).group(1))
    assert pitch == pytest.approx(100 * q["pitch"]["rms_reduction"], abs=0.5)
    # the velocity-estimate errors: the README's range holds every sensor's, and its mean is the run's
    lo, hi, m = map(float, re.search(r"velocity-estimate errors ([0-9]+)–([0-9]+) % \(mean\s+([0-9.]+) %",
                                     readme).groups())
    errors = [100 * v["estimate_error"] for v in json.loads((run_dir / "summary.json").read_text())["run"]["velocity_estimates"]]
    assert round(min(errors)) == lo and round(max(errors)) == hi
    assert m == pytest.approx(100 * claims["mean_velocity_estimate_error"], abs=0.05)


def test_a_folder_semisub_did_not_write_is_not_replaced(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    proc = run("run", str(EXAMPLE), "--out", str(mine), "--no-figures", "--set", "simulation.duration=5")
    assert proc.returncode == 2 and "did not write" in proc.stderr.strip().splitlines()[-1]
    assert (mine / "notes.txt").read_text() == "keep me" and "Traceback" not in proc.stderr
    out = tmp_path / "out"
    assert run("run", str(EXAMPLE), "--out", str(out), "--no-figures", "--set", "simulation.duration=5").returncode == 0
    again = run("run", str(EXAMPLE), "--out", str(out), "--no-figures", "--set", "simulation.duration=5")
    assert again.returncode == 0 and f"replacing {out}" in again.stderr and (out / ".semisub").is_file()


def test_run_without_out_writes_beside_its_configuration_name_and_says_the_dissertation_only_for_its_case(tmp_path,
                                                                                                        run_dir):
    """Issue 27: `semisub run CONFIG` without --out wrote out/chapter5 (the demo's output) for any
    configuration; it writes out/<the configuration's name>.  The "(dissertation: about 50 %)"
    remark follows only the dissertation's own run (segment 2 of the Hs 4 m sea, Section 5.3's 120 s
    from rest with its noise and unmodelled forces): not another segment, and not a 5 s run of the
    same case (a newcomer's finding: its 21.8 % was set beside the dissertation's "about 50 %")."""
    import json
    import shutil

    cfg = tmp_path / "my_platform.toml"
    shutil.copy(EXAMPLE, cfg)
    assert "dissertation: about 50 %" in (run_dir.parent / "stdout.txt").read_text()  # the example as it is
    args = ["--no-figures", "--set", 'hydrodynamics.bem_comparison="off"']
    own = subprocess.run([sys.executable, "-m", "semisub.cli", "run", str(cfg), *args, "--set", "simulation.duration=5"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert own.returncode == 0, own.stderr
    assert (tmp_path / "out" / "my_platform" / "summary.json").is_file() and not (tmp_path / "out" / "chapter5").exists()
    other = subprocess.run([sys.executable, "-m", "semisub.cli", "run", str(cfg), "--out", str(tmp_path / "o3"),
                            *args, "--set", "sea.segment=3", "--set", "simulation.duration=5"],
                           capture_output=True, text=True, cwd=tmp_path)
    assert other.returncode == 0, other.stderr
    for proc, folder in ((own, tmp_path / "out" / "my_platform"), (other, tmp_path / "o3")):
        assert "mean RMS reduction" in proc.stdout and "dissertation" not in proc.stdout
        claims = json.loads((folder / "summary.json").read_text())["run"]["claims"]
        assert claims["dissertation_case"] is False
    own_claims = json.loads((tmp_path / "out" / "my_platform" / "summary.json").read_text())["run"]["claims"]
    assert own_claims["dissertation_model"] is True  # the 5 s run: Table 5.2's eigenvalues still compare
    report = (tmp_path / "out" / "my_platform" / "report.md").read_text()
    assert "not its Section 5.3 run" in report and "against the dissertation's about 50 %" not in report


def test_the_readme_beam_command_runs_on_the_chapter5_example():
    """Issue 27: `semisub beam CONFIG --elements 1,2,4,8` refused the README's own command; one element
    has two frequencies, so its third is shown as '—' and said."""
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", "beam", str(EXAMPLE), "--elements", "1,2,4,8"],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert "Euler–Bernoulli" in proc.stdout and "n elements give 2n frequencies" in proc.stdout
    bad = subprocess.run([sys.executable, "-m", "semisub.cli", "beam", str(EXAMPLE), "--elements", "1,2", "--count", "5"],
                         capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and "--count 5 is not allowed: within 1..4" in bad.stderr


def test_submodules_are_attributes_after_import_semisub():
    proc = subprocess.run([sys.executable, "-c", "import semisub; print(semisub.export.export_design.__name__)"],
                          capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == "export_design", proc.stderr


def test_the_dissertations_numbers_follow_only_its_own_coefficients(example_model):
    """Issue 27: the whole-spectrum run (the Chapter 5 sea and segment on the BEM) was reported as "the
    dissertation's Chapter 5 case: every number is set beside the dissertation's". Its case needs the
    dissertation's own (fitted) coefficients too."""
    from dataclasses import replace

    from semisub.design import design_segment
    from semisub.hydro import TabulatedHydrodynamics
    from semisub.results.report import is_dissertation_case

    d = design_segment(example_model)
    assert is_dissertation_case(d)
    f = example_model.hydro
    grid = np.linspace(0.2, 0.8, 7)
    tab = TabulatedHydrodynamics(grid, np.array([f.added_mass(w) for w in grid]),
                                 np.array([f.radiation_damping(w) for w in grid]),
                                 np.array([f.excitation(w) for w in grid]), f.hydrostatic_stiffness)
    assert not is_dissertation_case(replace(d, model=replace(d.model, hydro=tab)))


def test_a_run_that_controls_nothing_says_so(tmp_path):
    """`run` of a configuration without control.modes (examples/nrel5mw_tower.toml, made for `beam`)
    says on stdout and in the report that nothing is controlled, instead of an empty gains table
    beside 0.0 % (issue 27 item 9)."""
    cfg = ROOT / "examples" / "nrel5mw_tower.toml"
    proc = run("run", str(cfg), "--out", str(tmp_path / "r"), "--no-figures", "--set", "simulation.duration=10",
               "--set", "superstructure.elements=4")
    assert proc.returncode == 0, proc.stderr
    assert "nothing is controlled: control.modes is empty" in proc.stdout
    report = (tmp_path / "r" / "report.md").read_text()
    gains = report.split("## Gains", 1)[1].split("\n## ", 1)[0]
    assert "**Nothing is controlled**" in gains and "| mode | weight" not in gains
    assert report.count("**Nothing is controlled**") == 2  # under the header, and for the gains
    assert table_problems(report) == []


@pytest.mark.parametrize("args", [
    ["modes", "examples/chapter5.toml"], ["spectrum", "examples/chapter5.toml"], ["design", "examples/chapter5.toml"],
    ["beam", "examples/chapter5.toml", "--elements", "1,2,4,8"], ["beam", "examples/nrel5mw_tower.toml"],
    ["modes", "examples/chapter5.toml", "--set", "sea.segment=5", "--set", "superstructure.elements=8"],
])
def test_terminal_output_fits_80_columns_and_keeps_every_value(args):
    """No line of a command's terminal output is wider than 80 columns (they were 113–140) and no
    value is cut: every eigenvalue of --json appears whole in the table."""
    import os

    env = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", *args], capture_output=True, text=True, cwd=ROOT, env=env)
    assert proc.returncode == 0, proc.stderr
    wide = [ln for ln in proc.stdout.splitlines() if len(ln) > 80]
    assert wide == []
    assert "…" not in proc.stdout
    if args[0] == "modes":
        data = json.loads(subprocess.run([sys.executable, "-m", "semisub.cli", *args, "--json"], capture_output=True,
                                         text=True, cwd=ROOT, env=env).stdout)
        for r in data["modes"]:
            re_, im_ = r["eigenvalue"]
            text = f"{re_:.4f}" if abs(im_) < 1e-12 else f"{re_:.4f}±{abs(im_):.4f}i"
            assert text in proc.stdout, text


def test_the_run_reports_mode_sentences_follow_their_numbers(example_model, monkeypatch):
    """Each controlled mode's regime sentence carries its own steady-state reduction, and the
    superlative goes to the mode with the largest: change the numbers, the sentence changes."""
    from semisub.design import design_segment
    from semisub.results import report

    d = design_segment(example_model)
    text = " ".join(report._mode_physics(d))
    true = {f["mode"]: f["steady_state_reduction"] for f in report.steady_state_factors(d)}
    for mode, v in true.items():
        assert f"{mode} " in text and f"at most {100 * v:.1f} % at Ω" in text
    best = max(true, key=true.get)
    assert f"{best} (Ω/ω_n" in text and "the largest of the controlled modes" in text.split(best, 1)[1].split(")")[0]

    other = min(true, key=true.get)
    real = report.steady_state_factors

    def swapped(design):
        rows = real(design)
        for r in rows:
            r["steady_state_reduction"] = {best: 0.001, other: 0.9}.get(r["mode"], r["steady_state_reduction"])
        return rows

    monkeypatch.setattr(report, "steady_state_factors", swapped)
    text = " ".join(report._mode_physics(d))
    assert "at most 90.0 % at Ω" in text and "at most 0.1 % at Ω" in text
    assert "the largest of the controlled modes" not in text.split(best, 1)[1].split(")")[0]


def test_run_says_which_loads_beside_the_waves_it_does_not_simulate(tmp_path, monkeypatch):
    """`semisub run` is the dissertation's first-order waves: a configuration with a static load, a
    wind or a current gets one stderr line naming them and where they are simulated (evaluate,
    sweep); stdout stays the run's own; without such loads nothing is said."""
    import semisub.commands as job
    from typer.testing import CliRunner

    from semisub.cli import app, unsimulated_loads

    def fake(cfg, out_dir, step, figures=True):  # the run itself is tested above; here only what is said
        return {"run": {"claims": {"mean_rms_reduction": 0.1, "mean_velocity_estimate_error": 0.1}},
                "design": {"gains": [1.0]}}

    monkeypatch.setattr(job, "run_job", fake)
    runner = CliRunner()
    res = runner.invoke(app, ["run", str(EXAMPLE), "--out", str(tmp_path / "a"), "--set",
                              "platform.static_load=[0, 0, 0, 0, 3e7, 0]", "--set", "current.speed=0.5",
                              "--set", 'platform.members=[{name="leg", end_a=[30.0, 0.0, -59.0], end_b=[30.0, 0.0, 5.0], '
                              'diameter=6.0, drag_coefficient=1.0}]'])
    assert res.exit_code == 0, res.output
    line = [ln for ln in res.stderr.splitlines() if "not simulated by run" in ln]
    assert len(line) == 1 and "platform.static_load, [current]" in line[0] and "semisub evaluate" in line[0]
    assert "not simulated" not in res.stdout
    res = runner.invoke(app, ["run", str(EXAMPLE), "--out", str(tmp_path / "b")])
    assert res.exit_code == 0 and "not simulated" not in res.stderr
    from semisub.config import load_config

    assert unsimulated_loads(load_config(EXAMPLE, ["wind.mean_speed=10.0", "wind.rotor_diameter=20.0",
                                                  "wind.thrust_coefficient=0.5", 'wind.spectrum="none"'])) == ["[wind]'s thrust and turbulence"]


def test_modes_and_design_compare_with_table_5_2_only_on_its_case():
    """Issue 45, item 4: `modes` and `design` set segment 5 beside Table 5.2 ("755 %"), a case the
    table does not describe; `run` already kept the dissertation's columns to its case.  Now all three
    follow one rule (`is_dissertation_model`): segment 2 of the example is compared, segment 5 is not."""
    from semisub import load_config, segment_model
    from semisub.design import design_segment
    from semisub.results.summary import design_summary
    from semisub.results.tables import modes_summary

    for segment, compared in ((2, True), (5, False)):
        cfg = load_config(ROOT / "examples" / "chapter5.toml",
                          ['hydrodynamics.bem_comparison="off"', f"sea.segment={segment}"])
        m = segment_model(cfg)
        assert any("dissertation" in r for r in modes_summary(m)["modes"]) is compared
        assert any("dissertation" in r for r in design_summary(design_segment(m))["modes"]) is compared


def test_a_reduction_beyond_its_modes_bound_at_omega_is_explained_from_the_numbers(example_model):
    """Issue 45, item 6: the demo report put "at most 22.1 %" for the pitch mode beside a 44.8 % pitch
    reduction without the bound's premise.  The sentence is generated from the two numbers it compares:
    present (with both) when the RMS fell more than the bound, absent when it did not."""
    from semisub.design import design_segment
    from semisub.results.report import _beyond_the_bound, steady_state_factors

    d = design_segment(example_model)
    bound = {f["mode"]: f["steady_state_reduction"] for f in steady_state_factors(d)}["rigid 3"]
    rows = lambda red: {"quantities": [{"dof": "pitch", "kind": "displacement", "rms_reduction": red}]}  # noqa: E731
    said = " ".join(_beyond_the_bound(d, rows(bound + 0.2)))
    assert f"pitch's RMS fell {100 * (bound + 0.2):.1f} %, more than rigid 3's {100 * bound:.1f} % at Ω" in said
    assert "0.212 rad/s" in said and "[0.3018, 0.341] rad/s" in said
    assert _beyond_the_bound(d, rows(bound)) == []


def test_a_long_stage_says_where_it_is_and_a_busy_machine_gets_fewer_blas_threads(monkeypatch, capsys):
    """Issue 45, item 1: one evaluate stage ran 824 s without a word, and two BLAS threads on a machine at
    load 6 ran every stage 7–8× slower.  Inside a stage, "stage: what (k of n)" lines reach stderr
    (piped; at most one per SUB_STEP_SECONDS); the threads are the cores less the load (at least one),
    said, and an explicit OMP_NUM_THREADS is kept."""
    import semisub.cli as cli

    monkeypatch.setattr(cli, "SUB_STEP_SECONDS", 0.0)
    with cli._step_progress("semisub evaluate", ["trade-off curves", "equal effort"]) as step:
        step("trade-off curves")
        step("trade-off curves: whole_sea (3 of 5, 11 effort points)")
        step("not a stage: ignored")
        step("equal effort")
    text = capsys.readouterr().err
    assert "semisub evaluate: trade-off curves: whole_sea (3 of 5, 11 effort points) (" in text
    assert "not a stage" not in text and "semisub evaluate: trade-off curves done" in text

    for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        monkeypatch.delenv(v, raising=False)
    monkeypatch.setattr(cli.os, "cpu_count", lambda: 2)
    monkeypatch.setattr(cli.os, "getloadavg", lambda: (5.8, 5.0, 4.0))
    from threadpoolctl import threadpool_info

    with cli._blas_threads("semisub evaluate"):
        inside = [p["num_threads"] for p in threadpool_info()]
    assert inside and all(n == 1 for n in inside)
    assert "semisub evaluate: 1 BLAS thread on 2 cores (the machine's load is 5.8)" in capsys.readouterr().err
    monkeypatch.setattr(cli.os, "getloadavg", lambda: (0.1, 0.1, 0.1))
    with cli._blas_threads("semisub evaluate"):
        pass
    assert capsys.readouterr().err == ""  # a quiet machine: its cores, nothing said
    monkeypatch.setenv("OMP_NUM_THREADS", "2")
    monkeypatch.setattr(cli.os, "getloadavg", lambda: (5.8, 5.0, 4.0))
    with cli._blas_threads("semisub evaluate"):
        pass
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("given, needle", [
    ("lqg,foo", "evaluation.strategies[2] = 'foo' is not allowed"),
    ("h2,h2", "evaluation.strategies ['h2', 'h2'] lists an entry twice"),
    ("without_dampers", "evaluation.strategies[1] = 'without_dampers' is not allowed"),
])
def test_evaluate_refuses_a_strategy_it_cannot_run_in_one_line(given, needle, tmp_path):
    """``evaluate --strategies``: a mistyped, repeated or not evaluated name is one line naming the key,
    exit 2, before anything is computed or written."""
    proc = run("evaluate", str(ROOT / "examples" / "site.toml"), "--strategies", given, "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and needle in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("given, needle", [
    ("0", "evaluation.workers = 0 is not allowed: input should be greater than or equal to 1"),
    ("300", "evaluation.workers = 300 is not allowed: input should be less than or equal to 256"),
])
def test_evaluate_refuses_an_impossible_number_of_workers_in_one_line(given, needle, tmp_path):
    """``evaluate --workers``: none or absurdly many is one line naming the key, exit 2, before anything
    is computed or written."""
    proc = run("evaluate", str(ROOT / "examples" / "site.toml"), "--workers", given, "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and needle in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr
    assert not (tmp_path / "o").exists()
