"""Section 5.1 fitted hydrodynamics and the tabulated interface."""

from __future__ import annotations

import numpy as np
import pytest

from semisub.errors import HydrodynamicsError
from semisub.hydro import FittedHydrodynamics, TabulatedHydrodynamics
from semisub.hydro.fitted import pitch_excitation_amplitude, surge_excitation_amplitude
from semisub.hydro.tabulated_io import read_hydrodynamics, write_hydrodynamics

SURGE, PITCH = 0, 4


def test_fitted_values_at_the_example_frequency():
    h = FittedHydrodynamics()
    w = 0.32181
    c = h.radiation_damping(w)
    assert c[SURGE, SURGE] == pytest.approx(2.78 * (w - 0.3) * 1e8)
    assert c[PITCH, PITCH] == pytest.approx(13.88 * (w - 0.3) ** 2 * 1e10)
    assert c[SURGE, PITCH] == c[PITCH, SURGE] == pytest.approx(8.5 * (w - 0.3) ** 2 * 1e9)
    m = h.added_mass(w)
    assert m[SURGE, SURGE] == 1.1e8 and m[PITCH, PITCH] == 2.63e10 and m[SURGE, PITCH] == 2.6e8
    assert np.allclose(m, m.T) and np.allclose(c, c.T)
    k = h.hydrostatic_stiffness
    assert k[PITCH, PITCH] == 3.1e9 and k[2, 2] == 8.24e6 and k[SURGE, SURGE] == 0.0


def test_below_the_knee_the_damping_is_the_haskind_damping_of_eq_5_2():
    """Eq. 5.1 holds "for ω > 0.3"; below, B = k π X Xᴴ / (8π ρ g C_g) from Eq. 5.2's excitation."""
    from scipy import optimize

    h = FittedHydrodynamics(water_depth=100.0)
    w = 0.25
    k = optimize.brentq(lambda kk: 9.81 * kk * np.tanh(kk * 100.0) - w**2, 1e-6, 1.0)
    cg = 0.5 * w / k * (1 + 2 * k * 100.0 / np.sinh(2 * k * 100.0))
    fx, mp = surge_excitation_amplitude(w), pitch_excitation_amplitude(w)
    c = h.radiation_damping(w)
    scale = k / (8 * 1025.0 * 9.81 * cg)
    assert c[SURGE, SURGE] == pytest.approx(scale * fx**2, rel=1e-9)
    assert c[PITCH, PITCH] == pytest.approx(scale * mp**2, rel=1e-9)
    assert c[SURGE, PITCH] == pytest.approx(scale * fx * mp, rel=1e-9)
    assert c[1, 1] == pytest.approx(c[SURGE, SURGE]) and c[1, 3] == pytest.approx(-c[SURGE, PITCH])
    assert np.all(np.linalg.eigvalsh(c) >= -1e-9 * np.abs(c).max())  # positive semi-definite
    # out of phase: the surge-pitch coupling follows cos(Δϕ)
    c90 = FittedHydrodynamics(pitch_phase=np.pi / 2).radiation_damping(w)
    assert abs(c90[SURGE, PITCH]) < 1e-9 * c[SURGE, PITCH]
    # above the knee Eq. 5.1 as printed (Table 5.2 unchanged)
    assert h.radiation_damping(0.30001)[SURGE, SURGE] == pytest.approx(2.78 * 1e-5 * 1e8)


def test_surge_excitation_reading_of_eq_5_2a_is_continuous_and_vanishes_for_long_waves():
    below = surge_excitation_amplitude(0.5)
    above = surge_excitation_amplitude(0.5 + 1e-9)
    assert below == pytest.approx(above, rel=2e-3)
    assert below == pytest.approx(2.50e7, rel=5e-3)
    assert surge_excitation_amplitude(1e-6) == pytest.approx(0.0, abs=1e2)
    assert pitch_excitation_amplitude(0.32181) == pytest.approx((11 * 0.32181**2 - 6 * 0.32181**3) * 1e8)


def test_phases_come_from_the_configuration():
    h = FittedHydrodynamics(surge_phase=0.3, pitch_phase=-1.0)
    x = h.excitation(0.32)
    assert np.angle(x[SURGE]) == pytest.approx(0.3)
    assert np.angle(x[PITCH]) == pytest.approx(-1.0)


def test_fitted_refuses_heave_and_out_of_range():
    h = FittedHydrodynamics()
    with pytest.raises(HydrodynamicsError, match="heave"):
        h.available(("surge", "heave"))
    with pytest.raises(HydrodynamicsError, match="outside"):
        h.added_mass(2.0)


def _table(omega):
    f = FittedHydrodynamics()
    return TabulatedHydrodynamics(
        omega=omega,
        added_mass_table=np.array([f.added_mass(w) for w in omega]),
        damping_table=np.array([f.radiation_damping(w) for w in omega]),
        excitation_table=np.array([f.excitation(w) for w in omega]),
        stiffness=f.hydrostatic_stiffness,
    )


def test_tabulated_interpolates_linearly_and_refuses_extrapolation():
    grid = np.linspace(0.31, 0.6, 30)
    tab = _table(grid)
    f = FittedHydrodynamics()
    # Surge damping is linear in ω above the knee: linear interpolation is exact.
    w = 0.4321
    assert tab.radiation_damping(w)[SURGE, SURGE] == pytest.approx(f.radiation_damping(w)[SURGE, SURGE], rel=1e-12)
    assert tab.radiation_damping(w)[PITCH, PITCH] == pytest.approx(f.radiation_damping(w)[PITCH, PITCH], rel=2e-3)
    assert np.allclose(tab.excitation(grid[5]), f.excitation(grid[5]))
    with pytest.raises(HydrodynamicsError, match="outside"):
        tab.added_mass(0.3)
    with pytest.raises(HydrodynamicsError, match="outside"):
        tab.excitation(0.61)


def test_tabulated_rejects_nan_and_bad_grids():
    grid = np.linspace(0.31, 0.6, 5)
    good = _table(grid)
    am = good.added_mass_table.copy()
    am[2, 0, 0] = np.nan
    with pytest.raises(HydrodynamicsError, match="NaN"):
        TabulatedHydrodynamics(grid, am, good.damping_table, good.excitation_table, good.stiffness)
    with pytest.raises(HydrodynamicsError, match="increasing"):
        TabulatedHydrodynamics(grid[::-1], good.added_mass_table, good.damping_table,
                               good.excitation_table, good.stiffness)
    with pytest.raises(HydrodynamicsError, match="shape"):
        TabulatedHydrodynamics(grid, good.added_mass_table[:, :5], good.damping_table,
                               good.excitation_table, good.stiffness)


def test_netcdf_round_trip_in_capytaine_conventions(tmp_path):
    grid = np.linspace(0.31, 0.6, 7)
    tab = _table(grid)
    path = write_hydrodynamics(tab, tmp_path / "hydro.nc")
    back = read_hydrodynamics(path)
    assert np.allclose(back.added_mass_table, tab.added_mass_table)
    assert np.allclose(back.damping_table, tab.damping_table)
    assert np.allclose(back.excitation_table, tab.excitation_table)
    assert np.allclose(back.stiffness, tab.stiffness)
    assert not list(tmp_path.glob(".*part"))  # no temporary left behind
    with pytest.raises(HydrodynamicsError, match="does not exist"):
        read_hydrodynamics(tmp_path / "missing.nc")
    (tmp_path / "junk.nc").write_text("not netcdf")
    with pytest.raises(HydrodynamicsError, match="not a readable"):
        read_hydrodynamics(tmp_path / "junk.nc")
