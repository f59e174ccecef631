"""Shared fixtures: the Chapter 5 example and small helpers."""

from __future__ import annotations

import os

# One BLAS thread, as `make test` sets, before numpy is imported: threaded reductions change the
# last digits of eigenvalues and Lyapunov solutions of the (non-normal) closed loops by ~1e-7
# between two runs of the same computation, and the tests that compare two paths (evaluate against
# sweep to 1e-10) compare the paths, not the thread scheduling.
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")
# evaluate's finished work is not kept between tests (a test that changes the code's behaviour through
# a monkeypatch must not read another's pieces); the test of that cache sets its own folder
os.environ.setdefault("SEMISUB_EVALUATE_CACHE", "off")

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

from semisub import load_config, segment_model

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "chapter5.toml"
NO_BEM = 'hydrodynamics.bem_comparison="off"'
"""The example solves Capytaine's BEM for its coefficient figures (~1 min at 4 m panels): runs
whose figures are not about that go without."""


@pytest.fixture(scope="session")
def example_config():
    return load_config(EXAMPLE)


@pytest.fixture(scope="session")
def example_model(example_config):
    return segment_model(example_config)


SHARED_BEM6 = ["hydrodynamics.source=bem", "hydrodynamics.bem_panel_size=6.0",
               "hydrodynamics.bem_frequencies=[0.1, 2.0, 39]"]
"""The Table 5.1 hull at 6 m panels over site.toml's and whole_spectrum.toml's grid: the BEM that
the sweep and whole-sea fixtures both solve."""


@pytest.fixture(scope="session")
def bem6_cache(tmp_path_factory):
    """One BEM cache of :data:`SHARED_BEM6` for the whole run, shared by the xdist workers: the first
    fixture that needs it solves it under a file lock, the others wait for it and read it (the cache
    checks its own key, so a reader never gets another problem's coefficients)."""
    import fcntl
    import logging

    logging.getLogger("capytaine").setLevel(logging.ERROR)  # its mesh-resolution advice per frequency
    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base  # the run's own folder
    cache = root / "bem6_shared"
    cache.mkdir(exist_ok=True)
    with open(root / "bem6_shared.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            from semisub.pipeline import build_hydrodynamics

            cfg = load_config(EXAMPLE, SHARED_BEM6 + [f'hydrodynamics.bem_cache_dir="{cache}"'])
            build_hydrodynamics(cfg.hydrodynamics, cfg.platform)  # solved once, then read from the cache
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return cache
