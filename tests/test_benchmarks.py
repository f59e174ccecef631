"""Every benchmark runs here at its smallest size, so that it cannot rot: each times semisub
against its baseline in the same run and checks its own numbers (trajectories against
``scipy.signal.dlsim`` and python-control, closed-loop eigenvalues against a dense eigensolve,
time domain against frequency domain) and exits non-zero when a check fails.  The timings at
these sizes mean nothing; ``make bench`` runs the real sizes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bench_env(tmp_path_factory):
    fresh = tmp_path_factory.mktemp("bench_cache")  # semisub's BEM cache: one of its own, not the user's
    # Capytaine keeps its Green-function tables (8 MB, about 40 s to compute) under the same root:
    # the benchmarks share the user's, so that only the first use on a machine pays for them
    real = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "capytaine"
    real.mkdir(parents=True, exist_ok=True)
    (fresh / "capytaine").symlink_to(real, target_is_directory=True)
    return dict(os.environ, XDG_CACHE_HOME=str(fresh))


def _bench(env, script: str, *args: str) -> str:
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), *args], capture_output=True,
                          text=True, cwd=ROOT, env=env, timeout=900)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


def test_bench_simulation_smallest(bench_env):
    out = _bench(bench_env, "bench_simulation.py", "--elements", "4", "--repeat", "1")
    assert out.rstrip().endswith("OK") and "dlsim/semisub" in out


def test_bench_design_smallest(bench_env):
    out = _bench(bench_env, "bench_design.py", "--elements", "4", "--care-max-states", "100")
    row = [ln for ln in out.splitlines() if ln.split()[:2] == ["4", "20"]]
    assert row and "CARE/default" in out


def test_bench_frequency_smallest(bench_env):
    out = _bench(bench_env, "bench_frequency.py", "--components", "60", "--smoke")
    assert "whole_sea" in out and "time/freq" in out


def test_bench_sweep_smallest(bench_env):
    out = _bench(bench_env, "bench_sweep.py", "--smoke", "--seeds", "1")
    assert "speed-up 1 -> 2 workers" in out and "ratio TD/FD" in out


def test_bench_bem_symmetry_smallest(bench_env):
    out = _bench(bench_env, "bench_bem_symmetry.py", "--smoke")
    assert out.rstrip().endswith("OK") and "full/symmetric" in out


def test_bench_harmonics_smallest(bench_env):
    out = _bench(bench_env, "bench_harmonics.py", "--smoke")
    assert out.rstrip().endswith("OK") and "time/frequency" in out


def test_bench_loop_statistics_smallest(bench_env):
    out = _bench(bench_env, "bench_loop_statistics.py", "--smoke", "--scales", "2")
    assert "ratio" in out and "controllers equal" in out


def test_bench_evaluate_smallest(bench_env):
    out = _bench(bench_env, "bench_evaluate.py", "--smoke")
    assert out.rstrip().endswith("OK") and "equal to the last digit" in out and "recursive residual" in out
