"""Section 4.3 modal Riccati equations against scipy's CARE solver and closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import linalg

from semisub.control import (
    pair_gain,
    pair_weight_for_target,
    potter_riccati,
    real_mode_riccati,
    real_mode_weight_for_eigenvalue,
    undamped_pair_riccati,
)
from semisub.control.riccati import B_PAIR, closed_loop_pair
from semisub.errors import DesignError


@pytest.mark.parametrize("alpha, r", [(-0.0275, 1184.26), (0.0, 3.0), (0.2, 0.5), (-2.0, 10.0)])
def test_scalar_riccati_matches_care_and_eq_4_48(alpha, r):
    k, g = real_mode_riccati(alpha, r)
    ref = linalg.solve_continuous_are(np.array([[alpha]]), np.array([[1.0]]), np.array([[1.0]]), np.array([[r]]))
    assert k == pytest.approx(ref[0, 0], rel=1e-10)
    assert g == pytest.approx(-k / r, rel=1e-12)  # Eq. 4.36a
    assert alpha + g == pytest.approx(-np.sqrt(alpha**2 + 1 / r), rel=1e-12)  # Eq. 4.48


def test_errata_example_of_eq_4_48():
    # Open loop −0.0270 → closed loop −0.0400: 1/R* = 0.04² − 0.027², G = −0.013.
    r = real_mode_weight_for_eigenvalue(-0.027, -0.04)
    assert 1 / r == pytest.approx(0.04**2 - 0.027**2)
    assert real_mode_riccati(-0.027, r)[1] == pytest.approx(-0.013, abs=1e-12)


@pytest.mark.parametrize("omega, r22", [(2.4084, 10.0), (14.8747, 100.0), (41.3667, 100.0), (0.3, 2.0)])
def test_eq_4_43_closed_form_matches_care(omega, r22):
    blk = np.array([[0.0, omega], [-omega, 0.0]])
    ref = linalg.solve_continuous_are(blk, B_PAIR, np.eye(2), np.array([[r22]]))
    got = undamped_pair_riccati(omega, r22)
    assert np.allclose(got, ref, rtol=1e-6, atol=1e-9 * np.abs(ref).max())
    # and the residual of Eq. 4.41 at steady state
    res = blk.T @ got + got @ blk - got @ B_PAIR @ B_PAIR.T @ got / r22 + np.eye(2)
    assert np.abs(res).max() < 1e-6 * np.abs(got).max()


@pytest.mark.parametrize("alpha, omega, r22", [(-0.00047, 0.21197, 66.7), (-0.05, 3.0, 1.0), (0.01, 1.0, 5.0)])
def test_potter_matches_care_and_closed_loop_block(alpha, omega, r22):
    blk = np.array([[alpha, omega], [-omega, alpha]])
    ref = linalg.solve_continuous_are(blk, B_PAIR, np.eye(2), np.array([[r22]]))
    k = potter_riccati(blk, B_PAIR, np.eye(2), np.array([[r22]]))
    assert np.allclose(k, ref, rtol=1e-9, atol=1e-12)
    k2, g = pair_gain(blk, r22)
    assert np.allclose(k2, ref, rtol=1e-9)
    # Eq. 4.49b: only the second row, and the closed loop is A − B R⁻¹ Bᵀ K.
    assert np.all(g[0] == 0)
    cl = linalg.eigvals(blk - B_PAIR @ B_PAIR.T @ ref / r22)
    assert np.allclose(np.sort_complex(linalg.eigvals(blk + g)), np.sort_complex(cl))
    assert np.all(cl.real < 0)


def test_closed_loop_real_parts_of_table_5_2():
    # For ω²R22 ≫ 1 the closed-loop real part is about −1/√(2 R22) (errata).
    for omega, r22, table in ((2.4084, 10.0, -0.2234), (14.8747, 100.0, -0.0707), (41.3667, 100.0, -0.0707)):
        lam = closed_loop_pair(np.array([[0.0, omega], [-omega, 0.0]]), r22)
        assert lam.real == pytest.approx(table, abs=3e-4)
        assert lam.imag == pytest.approx(omega, rel=2e-3)


def test_r22_solved_for_a_target():
    pitch = np.array([[-0.00047, 0.2120], [-0.2120, -0.00047]])
    r = pair_weight_for_target(pitch, target_real_part=-0.0850)
    assert r == pytest.approx(66.7, rel=0.01)  # errata: R22 ≈ 66.7
    lam = closed_loop_pair(pitch, r)
    assert lam.real == pytest.approx(-0.0850, abs=1e-10)
    assert lam.imag == pytest.approx(0.2114, abs=2e-4)
    r2 = pair_weight_for_target(pitch, target_damping_ratio=0.3)
    lam2 = closed_loop_pair(pitch, r2)
    assert -lam2.real / abs(lam2) == pytest.approx(0.3, abs=1e-9)


def test_bad_requests_are_refused():
    with pytest.raises(DesignError, match="must be > 0"):
        real_mode_riccati(-0.01, -1.0)
    with pytest.raises(DesignError, match="< 0"):
        real_mode_weight_for_eigenvalue(-0.0275, 0.01)
    with pytest.raises(DesignError, match="−|α|"):
        real_mode_weight_for_eigenvalue(-0.0275, -0.01)
    pitch = np.array([[-0.00047, 0.2120], [-0.2120, -0.00047]])
    with pytest.raises(DesignError, match="cannot be reached"):
        pair_weight_for_target(pitch, target_real_part=0.01)
