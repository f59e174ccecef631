"""Shared fixtures: the Chapter 5 example and small helpers."""

from __future__ import annotations

import os

# One BLAS thread, as `make test` sets, before numpy is imported: threaded reductions change the
# last digits of eigenvalues and Lyapunov solutions of the (non-normal) closed loops by ~1e-7
# between two runs of the same computation, and the tests that compare two paths (evaluate against
# sweep to 1e-10) compare the paths, not the thread scheduling.
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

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
