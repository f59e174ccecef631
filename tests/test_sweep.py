"""Scatter-diagram sweeps (issue 15): spectral fatigue and extremes against rainflow counting and
closed forms, and the sweep's execution: local pool against a Dask LocalCluster, an interrupted
run resumed without recomputing, a changed configuration recomputing only what it changes.

References: the ``rainflow`` package (ASTM E1049-85) on simulated Gaussian records; the
narrow-band (Rayleigh) damage-equivalent load and expected maximum in closed form.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

from semisub.simulate.fatigue import dirlik_del, expected_maximum, rainflow_del, spectral_moments

from ._figcheck import checked_cli, read_log

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "examples" / "site.toml"


def _record(w, s, duration, dt, seed):
    """A Gaussian record of random phases (frequencies jittered within their bins: not periodic)."""
    rng = np.random.default_rng(seed)
    dw = w[1] - w[0]
    amp = np.sqrt(2 * s * dw)
    wj = w + rng.uniform(-0.5, 0.5, w.size) * dw
    ph = rng.uniform(0, 2 * np.pi, w.size)
    t = np.arange(0, duration, dt)
    x = np.concatenate([np.cos(np.outer(t[k : k + 20000], wj) + ph) @ amp for k in range(0, t.size, 20000)])
    return amp, x


def test_dirlik_agrees_with_rainflow_on_a_broadband_gaussian_record():
    w = np.linspace(0.2, 3.0, 300)
    s = np.exp(-0.5 * ((w - 0.6) / 0.08) ** 2) + 0.4 * np.exp(-0.5 * ((w - 2.2) / 0.1) ** 2)
    T, dt = 3 * 3600.0, 0.1
    records = [_record(w, s, T, dt, seed) for seed in (3, 4)]
    mom = spectral_moments(w, records[0][0])
    assert mom[0] == pytest.approx(np.var(records[0][1]), rel=0.05)
    for m in (3.0, 4.0, 5.0):
        counted = np.mean([rainflow_del(x, m, T) for _, x in records])
        assert dirlik_del(mom, m, T, T) == pytest.approx(counted, rel=0.04)


def test_dirlik_of_a_narrow_band_process_is_the_rayleigh_closed_form():
    """Ranges 2A with A Rayleigh(σ): E[S^m] = (2√2 σ)^m Γ(1 + m/2), ν₀T cycles."""
    w = np.linspace(0.99, 1.01, 201)
    s = np.exp(-0.5 * ((w - 1.0) / 0.002) ** 2)
    amp = np.sqrt(2 * s * (w[1] - w[0]))
    mom = spectral_moments(w, amp)
    m, T = 4.0, 3600.0
    sigma = math.sqrt(mom[0])
    cycles = math.sqrt(mom[2] / mom[0]) / (2 * math.pi) * T
    exact = (cycles * (2 * math.sqrt(2) * sigma) ** m * math.gamma(1 + m / 2) / T) ** (1 / m)
    assert dirlik_del(mom, m, T, T) == pytest.approx(exact, rel=1e-3)


def test_expected_maximum_is_the_mean_largest_of_n_rayleigh_peaks():
    """Davenport's asymptote against the exact E[max] = ∫(1 − (1 − e^{−x²/2σ²})^N) dx."""
    sigma, nu0, T = 2.0, 0.1, 10800.0
    n = nu0 * T
    exact = integrate.quad(lambda x: 1 - (1 - math.exp(-x**2 / (2 * sigma**2))) ** n, 0, 20 * sigma, limit=200)[0]
    m0, m2 = sigma**2, (2 * math.pi * nu0) ** 2 * sigma**2
    assert expected_maximum(m0, m2, T) == pytest.approx(exact, rel=0.02)


def test_scatter_csv_reads_the_same_diagram(tmp_path):
    from semisub.config import load_config
    from semisub.sweep import scatter_diagram

    cfg = load_config(SITE)
    sc = scatter_diagram(cfg)
    lines = ["hs,tp,probability"] + [f"{h},{t},{p}" for h, t, p in sc.states()]
    (tmp_path / "site.csv").write_text("\n".join(lines) + "\n")
    other = scatter_diagram(load_config(SITE, ["sweep.hs=[]", "sweep.tp=[]", "sweep.probability=[]",
                                               f'sweep.scatter_file="{tmp_path / "site.csv"}"']))
    assert np.allclose(other.hs, sc.hs) and np.allclose(other.tp, sc.tp)
    assert np.allclose(other.probability, sc.probability)
    assert sc.most_probable() == (3.0, 9.0) and other.weights.sum() == pytest.approx(1.0)


TINY = ["hydrodynamics.bem_panel_size=6.0", "evaluation.truth_components=60", "evaluation.radiation_order=10",
        "evaluation.shaping_resonators=8", "sweep.hs=[1.35, 3.0]", "sweep.tp=[9.0, 12.0]",
        "sweep.probability=[[0.3, 0.1], [0.4, 0.2]]", 'sweep.strategies=["whole_sea"]', "sweep.seeds=[1, 2]",
        "sweep.time_domain=[[3.0, 9.0]]", "sweep.workers=2"]
DISTINCT = 2 * 2 + 3 * 2  # the time-domain state per strategy and seed; the other three per strategy


def _cli(out: Path, cache: Path, *extra: str, figure_log: Path | None = None) -> subprocess.Popen:
    args = [a for kv in TINY + [f'hydrodynamics.bem_cache_dir="{cache}"', *extra] for a in ("--set", kv)]
    cli = checked_cli(figure_log) if figure_log else [sys.executable, "-m", "semisub.cli"]
    return subprocess.Popen([*cli, "sweep", str(SITE), "--out", str(out), *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory, bem6_cache):
    pytest.importorskip("capytaine")
    cache = bem6_cache  # the 6 m BEM the whole-sea fixture shares
    out = tmp_path_factory.mktemp("sweep") / "whole"
    proc = _cli(out, cache, "sweep.workers=1", figure_log=out.parent / "figures.log")
    _, err = proc.communicate(timeout=900)
    assert proc.returncode == 0, err
    return out, cache


def _dataset(out: Path):
    import xarray as xr

    with xr.open_dataset(out / "sweep.nc", engine="h5netcdf") as ds:
        return ds.load()


def test_sweep_outputs_dataset_report_and_figures(uninterrupted):
    out, _ = uninterrupted
    ds = _dataset(out)
    assert ds["rms"].dims == ("hs", "tp", "strategy", "seed", "quantity")
    assert list(ds["strategy"].values) == ["uncontrolled", "whole_sea"]
    for name, var in ds.variables.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    summary = json.loads((out / "summary.json").read_text())
    # 16 cases; outside the time-domain state the seeds share one exact frequency-domain computation
    assert summary["cases"] == 16 and summary["computed"] == DISTINCT and summary["reused"] == 0
    assert {"reduction_pitch.png", "reduction_del_tower_base.png"} <= {p.name for p in (out / "figures").iterdir()}
    report = (out / "report.md").read_text()
    assert "How to read this report" in report and "Site totals" in report
    assert "`whole_sea` (the whole-sea IMSC" in report and "adaptive" not in report  # the strategies run
    import re

    named = re.findall(r"`(figures/[^`]+\.png)`", report)
    assert named and all((out / f).is_file() for f in named)
    checked = read_log(out.parent / "figures.log")  # the figure checklist, on every figure written
    assert set(checked) == {p.name for p in (out / "figures").iterdir()}
    assert {n: p for n, p in checked.items() if p} == {}
    from ._markdown import table_problems

    assert table_problems(report) == []
    # frequency domain and time domain agree on the checked sea state (one difference period)
    checks = summary["time_domain_checks"]
    assert len(checks) == 4
    for c in checks:
        for q, r in c["time_to_frequency"].items():
            if r is not None:
                assert r == pytest.approx(1.0, abs=0.05), (c["strategy"], q)
        assert c["tower_base_del_rainflow"] / c["tower_base_del"] == pytest.approx(1.0, abs=0.1)
    # the seeds change only the time domain: frequency-domain RMS is seed-independent
    assert np.allclose(ds["rms"].isel(seed=0), ds["rms"].isel(seed=1), equal_nan=True)
    # one sign convention in both tables: a change −x % is x % smaller, from the dataset's reductions
    per_state = report.split("## Per sea state", 1)[1].split("\n## ", 1)[0]
    r = float(ds["rms_reduction"].sel(strategy="whole_sea", quantity="pitch").isel(hs=0, tp=0).mean())
    want = f"{-100 * r:+.1f} %".replace("-", "−")
    assert want in per_state and "(−22 % is 22 % smaller" in per_state


@pytest.mark.parametrize("values, limit", [([4.0, 12.0, -3.0], 15.0), ([0.2, -0.4], 5.0), ([60.0, -99.0], 100.0),
                                           ([np.nan, 7.5], 10.0), ([np.nan], 5.0)])
def test_the_heat_maps_colour_scale_follows_the_values(values, limit):
    from semisub.results.sweep_report import colour_limit

    assert colour_limit(values) == limit


def test_an_interrupted_sweep_resumes_without_recomputing(uninterrupted, tmp_path):
    whole, cache = uninterrupted
    out = tmp_path / "resumed"
    proc = _cli(out, cache, "sweep.workers=1")
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and len(list((out / "cases").glob("*.json")) if (out / "cases").is_dir() else []) < 5:
        time.sleep(0.2)
    os.kill(proc.pid, signal.SIGKILL)  # a killed process: no chance to clean up
    proc.wait()
    before = {p.name: p.read_bytes() for p in (out / "cases").glob("*.json")}
    assert 5 <= len(before) < DISTINCT and not list((out / "cases").glob("*.tmp*"))
    again = _cli(out, cache, "sweep.workers=2")  # the rest on the local process pool
    _, err = again.communicate(timeout=900)
    assert again.returncode == 0, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reused"] == len(before) and summary["computed"] == DISTINCT - len(before)
    for name, data in before.items():  # the finished cases were not rewritten
        assert (out / "cases" / name).read_bytes() == data
    a, b = _dataset(whole), _dataset(out)
    for v in ("rms", "expected_maximum", "tower_base_del", "rms_time_domain", "tower_base_del_rainflow"):
        assert np.array_equal(a[v].values, b[v].values, equal_nan=True), v  # identical, pool or not


def test_a_changed_control_weight_recomputes_only_the_controlled_cases(uninterrupted, tmp_path):
    import shutil

    whole, cache = uninterrupted
    out = tmp_path / "changed"
    shutil.copytree(whole, out)
    proc = _cli(out, cache, "sweep.workers=1", "evaluation.whole_sea_effort=0.2")
    _, err = proc.communicate(timeout=900)
    assert proc.returncode == 0, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reused"] == 5 and summary["computed"] == 5  # the uncontrolled cases are kept


def test_local_pool_and_dask_cluster_give_identical_numbers(uninterrupted, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    from semisub.config import load_config
    from semisub.sweep import run_sweep

    whole, cache = uninterrupted
    cfg = load_config(SITE, TINY + [f'hydrodynamics.bem_cache_dir="{cache}"'])
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        dask_run = run_sweep(cfg, tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert dask_run.computed == DISTINCT
    # the reference ran in one process; the interrupted test's rerun on the local pool (2 workers)
    ref = {c.key: json.loads((whole / "cases" / f"{c.key}.json").read_text())["result"] for c in dask_run.cases}
    for key, r in dask_run.results.items():
        other = ref[key]
        assert r["rms"] == other["rms"] and r["tower_base_del"] == other["tower_base_del"]  # to the last bit
        assert r.get("time_domain", {}).get("rms") == other.get("time_domain", {}).get("rms")


def test_bad_sweep_input_is_one_line(tmp_path):
    for override, needle in (("sweep.probability=[[0.3, 0.1]]", "sweep.probability"),
                             ("sweep.time_domain=[[9.9, 9.0]]", "sweep.time_domain"),
                             ('sweep.strategies=["nope"]', "sweep.strategies")):
        proc = subprocess.run([sys.executable, "-m", "semisub.cli", "sweep", str(SITE), "--out", str(tmp_path / "o"),
                               "--set", override], capture_output=True, text=True)
        assert proc.returncode == 2 and needle in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr


def test_a_killed_worker_is_one_line_and_the_sweep_resumes(uninterrupted, tmp_path):
    """A worker process killed mid-sweep: one line, exit 2, the finished cases kept for the rerun."""
    whole, cache = uninterrupted
    out = tmp_path / "worker"
    proc = _cli(out, cache, "sweep.workers=2")
    deadline = time.monotonic() + 600
    killed = False
    while time.monotonic() < deadline and not killed:
        time.sleep(0.2)
        done = len(list((out / "cases").glob("*.json"))) if (out / "cases").is_dir() else 0
        if done >= 2:
            kids = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()
            workers = [k for k in kids if "spawn_main" in Path(f"/proc/{k}/cmdline").read_text(errors="ignore")]
            if workers:
                os.kill(int(workers[0]), signal.SIGKILL)
                killed = True
    _, err = proc.communicate(timeout=600)
    assert killed
    assert proc.returncode == 2 and "worker process died" in err and "Traceback" not in err, err
    kept = len(list((out / "cases").glob("*.json")))
    again = _cli(out, cache, "sweep.workers=2")
    _, err = again.communicate(timeout=900)
    assert again.returncode == 0, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reused"] == kept and summary["computed"] == DISTINCT - kept


def test_an_unreachable_scheduler_is_one_line(uninterrupted, tmp_path):
    _, cache = uninterrupted
    args = [a for kv in TINY + [f'hydrodynamics.bem_cache_dir="{cache}"', "sweep.seeds=[3]", "sweep.scheduler_timeout=1"]
            for a in ("--set", kv)]
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", "sweep", str(SITE), "--out", str(tmp_path / "o"),
                           "--scheduler", "tcp://127.0.0.1:9", *args], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "--scheduler 'tcp://127.0.0.1:9' cannot be reached" in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_a_hand_edited_case_file_is_recomputed_not_reused(uninterrupted, tmp_path):
    """Issue 22: a number changed by hand in cases/*.json was used ("0 computed, 8 reused")."""
    import shutil

    from semisub.config import load_config
    from semisub.sweep import run_sweep

    whole, cache = uninterrupted
    out = tmp_path / "edited"
    shutil.copytree(whole, out)
    victim = sorted((out / "cases").glob("*.json"))[0]
    rec = json.loads(victim.read_text())
    q = next(k for k, v in rec["result"]["rms"].items() if v)
    original = rec["result"]["rms"][q]
    rec["result"]["rms"][q] = 4 * original
    victim.write_text(json.dumps(rec))
    cfg = load_config(SITE, TINY + [f'hydrodynamics.bem_cache_dir="{cache}"', "sweep.workers=1"])
    run = run_sweep(cfg, out)
    assert run.computed == 1 and run.reused == DISTINCT - 1
    assert run.results[victim.stem]["rms"][q] == original


def test_spectral_moments_of_several_quantities_are_each_ones():
    """The (C, Q) form (every quantity of a loop at once, semisub.experiment.records.measure) gives each
    column's moments as the (C,) form does, and m₀ is Parseval's mean square of the sinusoids."""
    rng = np.random.default_rng(3)
    w = 0.05 * np.arange(4, 44)  # whole multiples of 0.05 rad/s: the record below is one common period
    y = rng.standard_normal((40, 5)) + 1j * rng.standard_normal((40, 5))
    both = spectral_moments(w, y)
    for q in range(5):
        one = spectral_moments(w, y[:, q])
        assert all(both[k][q] == pytest.approx(one[k], rel=1e-14) for k in one)
    t = np.linspace(0, 2 * np.pi / 0.05, 20001)[:-1]
    x = np.real(y[:, 0, None] * np.exp(1j * w[:, None] * t)).sum(axis=0)
    assert both[0][0] == pytest.approx(np.mean(x**2), rel=1e-9)
