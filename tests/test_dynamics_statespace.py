"""Eqs. 2.37–2.45: coupled mass matrix, state space, and the rigid-body eigenvalues by hand."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import linalg

from semisub.dynamics import equations_of_motion, state_space
from semisub.errors import HydrodynamicsError, ModelError
from semisub.hydro import FittedHydrodynamics, TabulatedHydrodynamics
from semisub.structure import Platform, assemble_beam

OMEGA = 0.32181


def test_mass_matrix_symmetric_positive_definite(example_model):
    eom = example_model.eom
    for mat in (eom.mass, eom.structural_mass):
        assert np.allclose(mat, mat.T, rtol=0, atol=0)
        assert linalg.eigvalsh(mat)[0] > 0
    # Surge row of M* against Eq. (5.16a): φ = [ρh/2, ρh²/12, ρh, 0, ρh, 0, ρh, 0] (tip first;
    # the rotation sign is this code's du/dz convention, docs/conventions.md), and m itself.
    rho, h = 39.3, 10.0 / 4
    row = eom.structural_mass[0, eom.n_rigid:]
    assert np.allclose(row[0::2], [rho * h / 2, rho * h, rho * h, rho * h], rtol=1e-12)
    assert abs(row[1]) == pytest.approx(rho * h**2 / 12, rel=1e-12)
    assert np.allclose(row[3::2], 0, atol=1e-9 * rho * h**2)
    assert eom.structural_mass[0, 0] == 1.1e8


def test_cholesky_factor_and_state_matrix(example_model):
    ss = example_model.state_space
    l = ss.cholesky
    assert np.allclose(l @ l.T, ss.big_mass, rtol=1e-14, atol=1e-14 * np.abs(ss.big_mass).max())
    assert np.allclose(np.triu(l, 1), 0)
    # A = −L⁻¹𝒦L⁻ᵀ has the eigenvalues of the generalised problem −𝒦x = λ𝓜x (Eq. 2.39).
    ref = linalg.eigvals(-ss.big_stiffness, ss.big_mass)
    got = linalg.eigvals(ss.a)
    key = lambda z: (round(z.imag, 6), round(z.real, 9))  # noqa: E731
    # QZ on the badly scaled pencil loses ~1e-9·|λ|max in the real parts.
    assert np.allclose(sorted(got, key=key), sorted(ref, key=key), rtol=1e-9, atol=1e-9 * 700)
    # And those of the quadratic problem (λ²M + λC + K)φ = 0 in companion form.
    eom = example_model.eom
    n = eom.n_dof
    comp = np.block([[np.zeros((n, n)), np.eye(n)],
                     [-linalg.solve(eom.mass, eom.stiffness), -linalg.solve(eom.mass, eom.damping)]])
    ref2 = linalg.eigvals(comp)
    assert np.allclose(sorted(got, key=key), sorted(ref2, key=key), rtol=1e-8, atol=1e-9)


def test_rigid_body_eigenvalues_by_hand(example_model):
    # Table 5.1 and Eq. 5.1 at Ω = Ω₂, by hand (uncoupled):
    w = example_model.omega
    m = 1.1e8 + 1.1e8
    c_xx = 2.78 * (w - 0.3) * 1e8
    j = 4.3e10 + 2.63e10
    c_pp = 13.88 * (w - 0.3) ** 2 * 1e10
    k_pp = 3.1e9
    surge = -c_xx / m
    sigma = c_pp / (2 * j)
    pitch = complex(-sigma, np.sqrt(k_pp / j - sigma**2))
    modes = example_model.basis.modes
    assert abs(modes[0].eigenvalue) < 1e-12
    # The surge–pitch added-mass coupling (2.6e8) shifts these by ~m_xψ²/(m J) = 0.44 %.
    assert modes[1].eigenvalue.real == pytest.approx(surge, rel=0.01)
    assert modes[2].eigenvalue.imag == pytest.approx(pitch.imag, rel=0.01)
    assert modes[2].eigenvalue.real == pytest.approx(pitch.real, rel=0.02)
    # Coupled 2-DOF rigid model: det(λ²M + λC + K) = 0 exactly, against the full model.
    mm = np.array([[m, 2.6e8], [2.6e8, j]])
    cc = np.array([[c_xx, 8.5 * (w - 0.3) ** 2 * 1e9], [8.5 * (w - 0.3) ** 2 * 1e9, c_pp]])
    kk = np.array([[0, 0], [0, k_pp]])
    comp = np.block([[np.zeros((2, 2)), np.eye(2)], [-linalg.solve(mm, kk), -linalg.solve(mm, cc)]])
    rig = sorted(linalg.eigvals(comp), key=lambda z: (abs(z.imag), z.real))
    # The 393 kg beam changes these by ~1e-6 relative.
    assert modes[1].eigenvalue == pytest.approx(rig[0] if abs(rig[0]) > 1e-9 else rig[1], rel=1e-4)
    assert modes[2].eigenvalue == pytest.approx([z for z in rig if z.imag > 0][0], rel=1e-4)


def test_not_positive_definite_mass_is_refused():
    f = FittedHydrodynamics()
    grid = np.array([0.31, 0.4])
    am = np.array([f.added_mass(w) for w in grid])
    am[:, 0, 0] = -5e8  # negative surge added mass beyond the structural mass
    tab = TabulatedHydrodynamics(grid, am, np.array([f.radiation_damping(w) for w in grid]),
                                 np.array([f.excitation(w) for w in grid]), f.hydrostatic_stiffness)
    eom = equations_of_motion(Platform(1.1e8, 4.3e10, 4.3e10, 2.6e10), assemble_beam(4, 10, 1.8e5, 39.3, 46), tab, 0.35)
    with pytest.raises(ModelError, match="not positive definite"):
        state_space(eom)


def test_kept_dofs_are_named_and_other_rigid_dofs_can_be_added():
    beam = assemble_beam(4, 10, 1.8e5, 39.3, 46)
    four = Platform(1.1e8, 4.3e10, 4.3e10, 2.6e10, ("surge", "sway", "roll", "pitch"))
    eom = equations_of_motion(four, beam, FittedHydrodynamics(), OMEGA)
    assert eom.dof_names[:4] == ("surge", "sway", "roll", "pitch")
    assert eom.n_dof == 12
    # Sway–roll mirror surge–pitch: same eigenvalues of the rigid sub-blocks.
    assert eom.mass[1, 1] == eom.mass[0, 0] - 0.0 and eom.damping[1, 1] == eom.damping[0, 0]
    with pytest.raises(HydrodynamicsError, match="heave"):
        equations_of_motion(Platform(1.1e8, 4.3e10, 4.3e10, 2.6e10, ("surge", "heave")), beam,
                            FittedHydrodynamics(), OMEGA)


def test_asymmetric_tabulated_added_mass_is_refused_beyond_reciprocity_tolerance():
    f = FittedHydrodynamics()
    grid = np.array([0.31, 0.4])
    am = np.array([f.added_mass(w) for w in grid])
    damp = np.array([f.radiation_damping(w) for w in grid])
    exc = np.array([f.excitation(w) for w in grid])
    beam = assemble_beam(4, 10, 1.8e5, 39.3, 46)
    plat = Platform(1.1e8, 4.3e10, 4.3e10, 2.6e10)
    small = am.copy()
    small[:, 0, 4] *= 1.001  # 1e-3 of 2.6e8: a coarse BEM's reciprocity defect, accepted
    eom = equations_of_motion(plat, beam, TabulatedHydrodynamics(grid, small, damp, exc, f.hydrostatic_stiffness), 0.35)
    assert np.allclose(eom.mass, eom.mass.T)
    big = am.copy()
    big[:, 0, 4] *= 3.0  # 5.2e8 against 2.6e8 across the diagonal
    with pytest.raises(ModelError, match="not symmetric"):
        equations_of_motion(plat, beam, TabulatedHydrodynamics(grid, big, damp, exc, f.hydrostatic_stiffness), 0.35)


@pytest.mark.parametrize("change, needle", [
    (lambda am, c, k: c.__setitem__((slice(None), 0, 0), -c[:, 0, 0] - 1e6), "not positive semi-definite"),
    (lambda am, c, k: k.__setitem__((4, 0), 5e8), "hydrostatic_stiffness .* not symmetric: entry \\(surge, pitch\\) = 0 against \\(pitch, surge\\) = 5e\\+08"),
    (lambda am, c, k: am.__setitem__((slice(None), 0, 0), 1e300), "added_mass .* entry \\(surge, surge\\) = 1e\\+300"),
])
def test_unphysical_hydrodynamic_data_are_refused_naming_the_entry(example_model, change, needle):
    """Issue 11.5: one rule set for every matrix (symmetry, semi-definite damping, magnitude)."""
    from semisub.dynamics import equations_of_motion
    from semisub.errors import ModelError
    from semisub.hydro import FittedHydrodynamics, TabulatedHydrodynamics

    fit = FittedHydrodynamics()
    grid = np.array([0.31, 0.32, 0.33])
    am = np.array([fit.added_mass(w) for w in grid])
    c = np.array([fit.radiation_damping(w) for w in grid])
    k = fit.hydrostatic_stiffness.copy()
    x = np.array([fit.excitation(w) for w in grid])
    change(am, c, k)
    h = TabulatedHydrodynamics(grid, am, c, x, k)
    with pytest.raises(ModelError, match=needle):
        equations_of_motion(example_model.platform, example_model.beam, h, 0.32)


def test_a_bem_damping_that_feeds_energy_in_is_blamed_on_the_discretisation(example_model):
    """Issue 38 (unclear): `semisub tmd` on a coarse BEM was refused as "radiation_damping … not
    positive semi-definite" with the advice for a negative physical damping; from a BEM the cause is
    the mesh or the grid, and the refusal says which keys refine them."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.errors import ModelError

    m = example_model

    class Bem:  # the example's coefficients, said to come from a BEM, with a damping that is not PSD
        source = "bem"

        def __getattr__(self, name):
            return getattr(m.hydro, name)

        def radiation_damping(self, omega):
            c = np.array(m.hydro.radiation_damping(omega), float)
            c[0, 0], c[4, 4] = -5e10, 1e12  # a coarse mesh's negative surge damping, 5 % of pitch's
            return c

    equations_of_motion(m.platform, m.beam, m.hydro, m.omega)  # the example's own passes
    with pytest.raises(ModelError) as info:
        equations_of_motion(m.platform, m.beam, Bem(), m.omega)
    msg = str(info.value)
    assert "radiation_damping" in msg and "not positive semi-definite" in msg and "bem_panel_size" in msg, msg
