"""The tapered tower, its tip body and gravity (issue 13) against closed forms.

References: the clamped-free beam with a tip mass and rotary inertia (the boundary-value
problem's 4×4 determinant, solved here independently), Euler's buckling load of a cantilever
under a tip load (π²EI/4L²), Greenhill's self-weight buckling (q L³ = 7.837 EI), the exact
integral of a tube's mass, and the closed-form element matrices of Eqs. (5.8)–(5.17).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import linalg, optimize

from semisub.structure.beam import TipBody, TowerProfile, assemble_beam, assemble_tower
from semisub.structure.rigid import rigid_body_mass, shift_matrix


def _frequencies(beam, count=3):
    return np.sqrt(linalg.eigh(beam.stiffness, beam.mass, eigvals_only=True)[:count])


def _tip_mass_roots(L, ei, rho, m, j, count):
    """Roots ω of the clamped-free beam with a tip mass m and rotary inertia j: W = A cos βz + B sin βz
    + C cosh βz + D sinh βz, W(0) = W'(0) = 0, EI W''(L) = ω² j W'(L), EI W'''(L) = −ω² m W(L)."""

    def det(b):
        w2 = ei * b**4 / rho
        c, s, ch, sh = np.cos(b * L), np.sin(b * L), np.cosh(b * L), np.sinh(b * L)
        w = np.array([c, s, ch, sh])
        w1 = b * np.array([-s, c, sh, ch])
        w2_ = b**2 * np.array([-c, -s, ch, sh])
        w3 = b**3 * np.array([s, -c, sh, ch])
        rows = [[1, 0, 1, 0], [0, 1, 0, 1], ei * w2_ - w2 * j * w1, ei * w3 + w2 * m * w]
        return linalg.det(np.array(rows, float)) / ch**2

    grid = np.linspace(0.05, 12.0, 6000) / L
    vals = [det(b) for b in grid]
    roots = [optimize.brentq(det, a, b, xtol=1e-14) for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]) if fa * fb < 0]
    return np.sqrt(ei / rho) * np.array(roots[:count]) ** 2


@pytest.mark.parametrize("m_ratio, j_ratio", [(0.0, 0.0), (1.0, 0.0), (1.0, 0.05)])
def test_cantilever_with_tip_mass_and_rotary_inertia_matches_the_closed_form(m_ratio, j_ratio):
    L, ei, rho = 20.0, 3.0e9, 500.0
    m, j = m_ratio * rho * L, j_ratio * rho * L**3
    exact = _tip_mass_roots(L, ei, rho, m, j, 3)
    for build in (lambda: assemble_beam(40, L, ei, rho, 0.0, tip=TipBody(m, (0.0, 0.0), (0.0, j, 0.0))),
                  lambda: assemble_tower(TowerProfile.uniform(L, ei, rho), 40, 0.0, tip=TipBody(m, (0.0, 0.0), (0.0, j, 0.0)))):
        assert np.allclose(_frequencies(build()), exact, rtol=2e-5)


def _full_mass(beam):
    n = beam.mass.shape[0]
    out = np.zeros((6 + n, 6 + n))
    out[:6, :6] = beam.rigid_mass
    out[:6, 6:] = beam.coupling
    out[6:, :6] = beam.coupling.T
    out[6:, 6:] = beam.mass
    return out


def test_offset_tip_body_is_its_rigid_body_matrix_carried_by_the_top_node():
    """The tip body adds Tᵀ M_top T to the whole (rigid + beam) mass matrix, where M_top is its 6×6
    rigid-body matrix about the tower top (offset centre of mass, Eq. 2.11a) and T carries the
    platform's rigid motion to the top (a rigid shift) plus the top node's u and θ."""
    tip = TipBody(3.5e5, (-0.4, 2.0), (1e7, 2.4e7, 1.5e7))
    a = assemble_beam(6, 80.0, 5e11, 4000.0, 10.0, tip=tip)
    b = assemble_beam(6, 80.0, 5e11, 4000.0, 10.0)
    n = a.mass.shape[0]
    t = np.zeros((6, 6 + n))
    t[:, :6] = shift_matrix((0.0, 0.0, 90.0))  # motion of the top point from motion about O
    t[0, 6] = t[4, 7] = 1.0  # the top node's translation u and rotation θ
    m_top = rigid_body_mass(tip.mass, (tip.offset[0], 0.0, tip.offset[1]), tip.inertia)
    assert np.allclose(_full_mass(a) - _full_mass(b), t.T @ m_top @ t, rtol=1e-12, atol=1e-6)


def test_quadrature_of_uniform_properties_reproduces_the_closed_form_elements():
    tip = TipBody(1e4, (0.3, 1.0), (1e3, 2e3, 3e3))
    a = assemble_beam(7, 12.0, 2e8, 80.0, 5.0, tip=tip, gravity=9.81)
    b = assemble_tower(TowerProfile.uniform(12.0, 2e8, 80.0), 7, 5.0, tip=tip, gravity=9.81)
    for name in ("mass", "stiffness", "coupling", "rigid_mass", "gravity_coupling", "base_moment"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.allclose(x, y, rtol=1e-12, atol=1e-12 * np.abs(x).max()), name


def test_tip_load_buckling_is_eulers():
    """K − λ(−K_G/g) is singular at the critical g: P_cr = g_cr M = π² EI / (4 L²)."""
    L, ei, m_tip = 10.0, 1e7, 1e4
    b0 = assemble_beam(30, L, ei, 1e-6, 0.0, tip=TipBody(m_tip))
    bg = assemble_beam(30, L, ei, 1e-6, 0.0, tip=TipBody(m_tip), gravity=1.0)
    kg = b0.stiffness - bg.stiffness  # −K_G per unit g
    g_cr = linalg.eigh(b0.stiffness, kg, eigvals_only=True, subset_by_index=[0, 0])[0]
    assert g_cr * m_tip == pytest.approx(np.pi**2 * ei / (4 * L**2), rel=1e-5)


def test_self_weight_buckling_is_greenhills():
    L, ei, rho = 10.0, 1e7, 100.0
    b0 = assemble_tower(TowerProfile.uniform(L, ei, rho), 40, 0.0)
    bg = assemble_tower(TowerProfile.uniform(L, ei, rho), 40, 0.0, gravity=1.0)
    g_cr = linalg.eigh(b0.stiffness, b0.stiffness - bg.stiffness, eigvals_only=True, subset_by_index=[0, 0])[0]
    assert g_cr * rho * L**3 / ei == pytest.approx(7.837347, rel=1e-5)


def test_base_moment_of_a_static_tip_load_is_force_times_length():
    L, ei = 30.0, 4e9
    b = assemble_tower(TowerProfile((0.0, 10.0, L), bending_stiffness=(4e9, 3e9, 1e9), mass_per_length=(1e3,) * 3), 12, 3.0)
    f = np.zeros(b.stiffness.shape[0])
    f[0] = 1e5  # +x at the top
    q = linalg.solve(b.stiffness, f)
    assert b.base_moment @ q == pytest.approx(1e5 * L, rel=1e-10)
    assert q[0] > 0


def test_tube_mass_is_the_exact_integral_and_stations_are_nodes():
    p = TowerProfile((0.0, 30.0, 87.6), diameter=(6.0, 5.2, 3.87), thickness=(0.0351, 0.031, 0.0247),
                     youngs_modulus=210e9, density=8500.0)
    exact = 0.0
    for (za, zb), (da, db), (ta, tb) in zip(zip(p.z, p.z[1:]), zip(p.diameter, p.diameter[1:]), zip(p.thickness, p.thickness[1:])):
        # ∫ ρπ(D − t)t over a section with D, t linear: Simpson is exact for the quadratic integrand
        a0, a1 = np.pi * 8500 * (da - ta) * ta, np.pi * 8500 * (db - tb) * tb
        mid = np.pi * 8500 * ((da + db) / 2 - (ta + tb) / 2) * (ta + tb) / 2
        exact += (zb - za) * (a0 + 4 * mid + a1) / 6
    assert p.mass() == pytest.approx(exact, rel=1e-13)
    b = assemble_tower(p, 10, 0.0)
    assert b.rigid_mass[0, 0] == pytest.approx(exact, rel=1e-13)
    assert 30.0 in set(np.round(b.node_heights, 9))


@pytest.mark.parametrize("bad, needle", [
    (dict(z=(1.0, 5.0)), "first at 0"),
    (dict(z=(0.0, 5.0), diameter=(1.0, 1.0), thickness=(0.6, 0.1), youngs_modulus=2e11, density=7850.0), "half"),
    (dict(z=(0.0, 5.0), bending_stiffness=(1.0,), mass_per_length=(1.0, 1.0)), "one finite value"),
    (dict(z=(0.0, 5.0), diameter=(1.0, 1.0), thickness=(0.1, 0.1)), "youngs_modulus"),
])
def test_bad_section_tables_are_refused_by_name(bad, needle):
    from semisub.errors import ModelError

    with pytest.raises(ModelError, match=needle):
        TowerProfile(**bad)


def test_nrel_5mw_tower_example_matches_the_published_mass_and_first_fore_aft_frequency():
    """Acceptance (issue 13): TP-500-38060's tower mass 347,460 kg (1 %) and first fore-aft
    frequency 0.324 Hz with gravity (3 %), from `semisub beam examples/nrel5mw_tower.toml`."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    toml = Path(__file__).resolve().parents[1] / "examples" / "nrel5mw_tower.toml"
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", "beam", str(toml), "--json"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["tower_mass"] == pytest.approx(347_460, rel=0.01)
    assert data["gravity"] and data["tip_mass"] == 350_000
    f1 = data["rows"][-1]["frequencies_hz"][0]
    assert f1 == pytest.approx(0.324, rel=0.03)
    # gravity lowers it (the axial load's geometric stiffness), by about 1.8 % here
    off = subprocess.run([sys.executable, "-m", "semisub.cli", "beam", str(toml), "--json", "--set",
                          "superstructure.gravity=false"], capture_output=True, text=True)
    assert 0.005 < json.loads(off.stdout)["rows"][-1]["frequencies_hz"][0] / f1 - 1 < 0.05


def _stepped_roots(l1, l2, ei1, m1, ei2, m2, count):
    """Exact ω of a clamped-free beam of two uniform segments (EI₁, m₁ below the step at l₁; EI₂, m₂
    above it): W, W', EI W'' and EI W''' continuous at the step, W = W' = 0 at the base, W'' = W''' = 0
    at the tip; the 8 × 8 determinant's roots."""

    def rows(b, x):
        c, s, ch, sh = np.cos(b * x), np.sin(b * x), np.cosh(b * x), np.sinh(b * x)
        return np.array([[c, s, ch, sh], b * np.array([-s, c, sh, ch]),
                         b**2 * np.array([-c, -s, ch, sh]), b**3 * np.array([s, -c, sh, ch])])

    def det(w):
        b1, b2 = (w**2 * m1 / ei1) ** 0.25, (w**2 * m2 / ei2) ** 0.25
        a = np.zeros((8, 8))
        a[0:2, 0:4] = rows(b1, 0.0)[0:2]
        at1, at0 = rows(b1, l1), rows(b2, 0.0)
        scale = np.array([1.0, 1.0, ei1 / ei2, ei1 / ei2])[:, None]
        a[2:6, 0:4] = scale * at1
        a[2:6, 4:8] = -at0
        a[6:8, 4:8] = rows(b2, l2)[2:4]
        return linalg.det(a) / (np.cosh(b1 * l1) * np.cosh(b2 * l2))

    grid = np.linspace(0.05, 200.0, 20000)
    vals = [det(w) for w in grid]
    return np.array([optimize.brentq(det, a, b, xtol=1e-13) for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:])
                     if fa * fb < 0][:count])


@pytest.mark.parametrize("gap", [1e-3, 1e-6])
def test_a_table_with_a_step_is_meshed_by_the_beam_not_by_the_table(gap):
    """Issue 38, case 6: a change of section written as two stations a millimetre (or a micron) apart,
    as WISDEM and RAFT write them, became an element of that length: 0 Hz, then frequencies that jumped
    with the element count.  The step lies inside an element, integrated piecewise exactly; the
    frequencies converge from above (a Ritz method) to the exact stepped beam's (8 × 8 determinant)."""
    l1, l2, ei1, m1, ei2, m2 = 40.0, 47.6, 6.0e11, 5.0e3, 2.0e11, 2.5e3
    z = (0.0, l1, l1 + gap, l1 + l2)
    prof = TowerProfile(z, (ei1, ei1, ei2, ei2), (m1, m1, m2, m2))
    exact = _stepped_roots(l1, l2, ei1, m1, ei2, m2, 3)
    errors = []
    for n in (5, 10, 20, 40):
        w = _frequencies(assemble_tower(prof, n, 0.0), 3)
        errors.append((w - exact) / exact)
    errors = np.array(errors)
    assert np.all(errors > -1e-4)                       # upper bounds, to the 1 mm transition's share
    assert np.all(np.diff(errors[:, 0]) <= 1e-12)       # the first converges monotonically
    assert np.abs(errors[-1]).max() < 2e-4               # 40 elements: within 0.02 % of the exact step


def test_the_configuration_counts_a_tables_step_as_no_section():
    """A table of three spans and two steps needs three elements, not five, and meshes at its spans."""
    from pathlib import Path

    from semisub.config import load_config
    from semisub.errors import ConfigError
    from semisub.pipeline import build_beam

    tower = Path(__file__).resolve().parents[1] / "examples" / "nrel5mw_tower.toml"
    st = [(0.0, 6.0, 0.035), (30.0, 5.3, 0.035), (30.001, 5.3, 0.03), (60.0, 4.6, 0.03), (60.001, 4.6, 0.025),
          (87.6, 3.87, 0.025)]
    table = "superstructure.sections=[" + ", ".join(f"{{z = {z}, diameter = {d}, thickness = {t}}}" for z, d, t in st) + "]"
    beam = build_beam(load_config(tower, [table, "superstructure.elements=3"]))
    np.testing.assert_allclose(np.sort(beam.node_heights), [30.0, 60.0, 87.6], atol=0.0011)
    with pytest.raises(ConfigError, match="has 3 sections and needs at least one element each"):
        load_config(tower, [table, "superstructure.elements=2"])


def test_semisub_beam_refuses_a_tower_its_weight_buckles():
    """Issue 38, case 6: `semisub beam` printed f1 = 0 Hz for a tower whose 2e7 kg tip body buckles it
    (Euler: the critical factor 0.57 < 1, from the tower's own stiffness); `modes` and `design` refused."""
    from pathlib import Path

    from semisub.config import load_config
    from semisub.errors import ModelError
    from semisub.results.tables import beam_convergence

    tower = Path(__file__).resolve().parents[1] / "examples" / "nrel5mw_tower.toml"
    with pytest.raises(ModelError, match="buckles under its weight"):
        beam_convergence(load_config(tower, ["superstructure.tip_mass=2e7"]), [5, 10], 3)
    ok = beam_convergence(load_config(tower), [5, 10], 3)
    assert min(ok["rows"][0]["frequencies"]) > 1.0  # rad/s: the loaded tower's first is ~2
