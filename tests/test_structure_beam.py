"""Section 5.2: Hermite-cubic beam elements against quadrature and Euler–Bernoulli theory."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import linalg

from semisub.errors import ModelError
from semisub.structure import (
    assemble_beam,
    cantilever_frequencies,
    element_mass,
    element_rotation_coupling,
    element_stiffness,
    element_translation_coupling,
)

GAUSS_T, GAUSS_W = np.polynomial.legendre.leggauss(8)
T01 = 0.5 * (GAUSS_T + 1.0)
W01 = 0.5 * GAUSS_W


def shapes(t, h):
    return np.array([1 - 3 * t**2 + 2 * t**3, h * (t - 2 * t**2 + t**3), 3 * t**2 - 2 * t**3, h * (-(t**2) + t**3)])


def shapes_dd(t, h):
    return np.array([-6 + 12 * t, h * (-4 + 6 * t), 6 - 12 * t, h * (-2 + 6 * t)]) / h**2


@pytest.mark.parametrize("h", [0.5, 2.5, 7.0])
def test_element_matrices_equal_gauss_quadrature(h):
    rho, ei, z0 = 39.3, 1.8e5, 46.0
    n = shapes(T01, h)
    m_ref = rho * h * np.einsum("iq,jq,q->ij", n, n, W01)
    assert np.allclose(element_mass(rho, h), m_ref, rtol=1e-13)
    d = shapes_dd(T01, h)
    k_ref = ei * h * np.einsum("iq,jq,q->ij", d, d, W01)
    assert np.allclose(element_stiffness(ei, h), k_ref, rtol=1e-12)
    assert np.allclose(element_translation_coupling(rho, h), rho * h * n @ W01, rtol=1e-13)
    z = z0 + h * T01
    assert np.allclose(element_rotation_coupling(rho, h, z0), rho * h * (n * z) @ W01, rtol=1e-13)


def test_eq_5_12_corrected_entries():
    rho, h = 2.0, 3.0
    m = element_mass(rho, h)
    # The errata: entry (3,3) is 13/35 ρh (printed 3/5), entry (4,2) is −ρh³/140 (printed ρh²).
    assert m[2, 2] == pytest.approx(13 / 35 * rho * h)
    assert m[3, 1] == pytest.approx(-rho * h**3 / 140)
    assert m[0, 0] == pytest.approx(13 / 35 * rho * h)
    assert m[1, 0] == pytest.approx(11 / 210 * rho * h**2)


def test_static_cantilever_deflections_are_nodally_exact():
    # Hermite cubics reproduce the Euler–Bernoulli static solution at the nodes.
    length, ei, rho = 10.0, 1.8e5, 39.3
    beam = assemble_beam(4, length, ei, rho, 46.0)
    tip = np.zeros(8)
    tip[0] = 1000.0  # tip load P [N]
    u = np.linalg.solve(beam.stiffness, tip)
    assert u[0] == pytest.approx(1000.0 * length**3 / (3 * ei), rel=1e-12)
    assert u[1] == pytest.approx(1000.0 * length**2 / (2 * ei), rel=1e-12)  # slope du/dz
    # Uniform load q with consistent nodal loads q∫N = (q/ρ)φ: tip qL⁴/(8EI).
    q = 50.0
    u = np.linalg.solve(beam.stiffness, q / rho * beam.translation_coupling)
    assert u[0] == pytest.approx(q * length**4 / (8 * ei), rel=1e-12)
    z = beam.node_heights
    assert np.allclose(u[0::2], q * z**2 * (6 * length**2 - 4 * length * z + z**2) / (24 * ei))


def test_coupling_vectors_integrate_the_beam_mass():
    rho, length, ze = 39.3, 10.0, 46.0
    beam = assemble_beam(6, length, 1.8e5, rho, ze)
    # φ over translations plus the (removed) base node's share gives ρL; the base share is ρh/2.
    h = length / 6
    assert beam.translation_coupling[0::2].sum() + rho * h / 2 == pytest.approx(rho * length)
    base_share_moment = rho * (ze * h / 2 + 3 * h**2 / 20)
    first_moment = rho * (ze * length + length**2 / 2)
    assert beam.rotation_coupling[0::2].sum() + base_share_moment == pytest.approx(first_moment)
    # The tip entry of φ̃ (errata on Eq. 5.16c): h(23 + 37h/20)·ρ for z_E = 46 m, 4 elements.
    b4 = assemble_beam(4, 10.0, 1.8e5, 1.0, 46.0)
    assert b4.rotation_coupling[0] == pytest.approx(2.5 * (23 + 37 * 2.5 / 20))


def test_mass_and_stiffness_are_symmetric_positive_definite():
    beam = assemble_beam(5, 10.0, 1.8e5, 39.3, 46.0)
    for mat in (beam.mass, beam.stiffness):
        assert np.allclose(mat, mat.T)
        assert linalg.eigvalsh(mat)[0] > 0


def test_cantilever_frequencies_converge_to_euler_bernoulli():
    length, ei, rho = 10.0, 1.8e5, 39.3
    exact = cantilever_frequencies(3, length, ei, rho)
    errors = []
    for n in (1, 2, 4, 8, 16):
        beam = assemble_beam(n, length, ei, rho, 0.0)
        w = np.sqrt(linalg.eigh(beam.stiffness, beam.mass, eigvals_only=True))
        k = min(3, w.size)
        rel = np.abs(w[:k] - exact[:k]) / exact[:k]
        errors.append(rel)
        assert np.all(w[:k] >= exact[:k] * (1 - 1e-12))  # Rayleigh–Ritz bounds from above
    first = [e[0] for e in errors]
    assert all(a > b for a, b in zip(first, first[1:]))  # monotone convergence
    assert errors[-1][0] < 1e-6 and errors[-1][1] < 1e-5 and errors[-1][2] < 1e-4
    # h⁴ convergence of the first frequency for the consistent cubic element.
    assert first[2] / first[3] > 10


def test_beta_l_roots():
    bl = cantilever_frequencies(5, 1.0, 1.0, 1.0) ** 0.5
    assert np.allclose(np.cos(bl) + 1 / np.cosh(bl), 0, atol=1e-9)
    assert bl[:3] == pytest.approx([1.8751, 4.6941, 7.8548], abs=1e-4)


@pytest.mark.parametrize("kwargs, key", [
    ({"elements": 0}, "elements"),
    ({"length": -1.0}, "length"),
    ({"bending_stiffness": 0.0}, "bending_stiffness"),
    ({"mass_per_length": -3.0}, "mass_per_length"),
])
def test_bad_beam_input(kwargs, key):
    args = {"elements": 4, "length": 10.0, "bending_stiffness": 1.8e5, "mass_per_length": 39.3,
            "mount_height": 46.0}
    args.update(kwargs)
    with pytest.raises(ModelError, match=key):
        assemble_beam(**args)


@pytest.mark.parametrize("model", ["modal", "rayleigh"])
def test_structural_damping_gives_the_damping_ratio(model):
    """The clamped beam with C_F: every mode (modal) or the first two (Rayleigh) decay with ζ;
    checked on the eigenvalues of the first-order system (scipy), against ζ = −Re λ/|λ|."""
    from scipy import linalg

    from semisub.structure import assemble_beam

    zeta = 0.02
    b = assemble_beam(8, 10.0, 1.718e11 * 0.1 * 0.05**3 / 12, 39.3, 46.0, damping_ratio=zeta, damping_model=model)
    n = b.mass.shape[0]
    minv = linalg.inv(b.mass)
    a = np.block([[-minv @ b.damping, -minv @ b.stiffness], [np.eye(n), np.zeros((n, n))]])
    lam = linalg.eigvals(a)
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    ratios = -lam.real / np.abs(lam)
    check = ratios if model == "modal" else ratios[:2]
    assert np.allclose(check, zeta, rtol=1e-6)
    assert np.allclose(b.damping, b.damping.T) and np.linalg.eigvalsh(b.damping).min() >= -1e-9 * np.abs(b.damping).max()
    if model == "rayleigh":
        assert np.all(ratios[2:] > zeta)  # the stiffness term over-damps the higher modes


def test_zero_damping_keeps_the_dissertation_model(example_config):
    from semisub import segment_model

    m = segment_model(example_config)
    assert m.beam.damping is None and np.all(m.eom.damping[2:, 2:] == 0)


def test_configured_structural_damping_reaches_the_elastic_modes(example_config):
    """superstructure.damping_ratio = 0.01: the coupled model's beam modes decay at about 1 %
    (the platform coupling shifts them slightly), and the example still designs."""
    from semisub import design_segment, load_config, segment_model

    from .conftest import EXAMPLE

    cfg = load_config(EXAMPLE, ["superstructure.damping_ratio=0.01", "simulation.duration=2"])
    m = segment_model(cfg)
    for k in (1, 2, 3):
        mode = m.basis.mode("elastic", k)
        assert mode.damping_ratio == pytest.approx(0.01, rel=0.05), k
    design_segment(m)
