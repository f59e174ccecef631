"""Section 4.2: real biorthonormal modal form on random damped systems and the example."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import linalg

from semisub.dynamics import EquationsOfMotion, state_space
from semisub.errors import ModalError
from semisub.modal import modal_basis


def random_eom(n, nr, rng, zero_stiffness_dofs=0):
    a = rng.standard_normal((n, n))
    m = a @ a.T + n * np.eye(n)
    b = rng.standard_normal((n, n))
    c = 0.05 * (b @ b.T)
    k_ = rng.standard_normal((n, n))
    k = k_ @ k_.T + np.eye(n)
    if zero_stiffness_dofs:
        # A free rigid DOF: no stiffness on it (singular K), but damping keeps A diagonalisable.
        v = np.zeros(n)
        v[0] = 1.0
        p = np.eye(n) - np.outer(v, v)
        k = p @ k @ p
    names = tuple(f"r{i}" for i in range(nr)) + tuple(f"q{i + 1}" for i in range(n - nr))
    return EquationsOfMotion(m, c, k, m, np.zeros(n, complex), names, nr, 1.0)


@pytest.mark.parametrize("seed", range(6))
def test_biorthonormality_on_random_damped_systems(seed):
    rng = np.random.default_rng(seed)
    eom = random_eom(7, 2, rng, zero_stiffness_dofs=seed % 2)
    ss = state_space(eom)
    mb = modal_basis(ss)
    a = ss.a
    i = np.eye(a.shape[0])
    scale = np.abs(a).max()
    assert np.abs(mb.y.T @ mb.x - i).max() < 1e-10
    assert np.abs(mb.y.T @ a @ mb.x - mb.lam).max() < 1e-10 * scale
    assert np.abs(mb.x @ mb.lam @ mb.y.T - a).max() < 1e-10 * scale
    # Same spectrum as a general eigen-solver.
    ref = np.sort_complex(linalg.eigvals(a))
    assert np.allclose(np.sort_complex(mb.eigenvalues), ref, atol=1e-9 * scale)
    # Each column of Y (pairs as c, −d) is a left eigenvector: Yᵀ A = Λ Yᵀ.
    assert np.abs(mb.y.T @ a - mb.lam @ mb.y.T).max() < 1e-9 * scale
    # P and Q are X and Y mapped back to x* (Eq. 4.12).
    assert np.allclose(ss.cholesky.T @ mb.p, mb.x)
    assert mb.residuals["biorthonormality"] < 1e-10


def test_example_modal_form(example_model):
    mb = example_model.basis
    assert [m.label for m in mb.modes][:4] == ["rigid 1", "rigid 2", "rigid 3", "elastic 1"]
    assert sum(m.mode_class == "elastic" for m in mb.modes) == 8
    assert mb.residuals["biorthonormality"] < 1e-12
    assert mb.residuals["reconstruction"] < 1e-12
    # The zero eigenvalue of the unmoored surge: a pure surge displacement, |x| = √2 (Table 5.4).
    z = mb.modes[0]
    assert abs(z.eigenvalue) < 1e-12
    col = mb.p[:, z.columns.start]
    assert col[example_model.eom.n_dof] == pytest.approx(np.sqrt(2.0))
    assert np.abs(np.delete(col, example_model.eom.n_dof)).max() < 1e-12
    # Eq. 4.8 blocks.
    r3 = mb.modes[2]
    blk = mb.lam[r3.columns, r3.columns]
    assert blk[0, 1] == pytest.approx(-blk[1, 0]) and blk[0, 0] == pytest.approx(blk[1, 1])


def test_phase_convention_makes_displacement_half_real(example_model):
    mb = example_model.basis
    n = example_model.eom.n_dof
    for m in mb.modes:
        if m.kind != "complex":
            continue
        a_disp = mb.x[n:, m.columns.start]
        b_disp = mb.x[n:, m.columns.start + 1]
        # Undamped beam modes: exactly real; the damped pitch pair: least-squares real.
        limit = 1e-6 if m.mode_class == "elastic" else 0.1
        assert np.linalg.norm(b_disp) <= limit * np.linalg.norm(a_disp)
        # θ = ½ arg Σφ² makes Σφ² real, i.e. a_disp ⟂ b_disp.
        assert abs(a_disp @ b_disp) <= 1e-10 * (a_disp @ a_disp)


def test_invariant_ratios_against_tables_5_4_and_5_6(example_model):
    # Table magnitudes depend on an unstated normalisation; ratios within a column do not.
    blocks = example_model.basis.p_blocks()
    p31, p41 = blocks["P31"], blocks["P41"]
    # Pitch mode (columns 3–4): surge/pitch displacement −0.073849/0.062535 (Table 5.4).
    assert p31[0, 2] / p31[1, 2] == pytest.approx(-0.073849 / 0.062535, rel=0.02)
    # Surge decay mode: tip rotation / tip translation = 4/(3L) in size (Table 5.6: −0.1333 with
    # the dissertation's opposite rotation sign).
    assert p41[1, 1] / p41[0, 1] == pytest.approx(0.33763 / 2.5322, rel=0.01)
    # and the nodal deflection profile of the quasi-static inertial load (Table 5.6 column 2).
    prof = p41[0::2, 1] / p41[0, 1]
    assert prof == pytest.approx(np.array([2.5322, 1.6914, 0.89679, 0.26706]) / 2.5322, rel=0.01)


def test_segment_below_the_damping_knee_has_a_well_conditioned_basis(example_config):
    """Ω₁ = 0.263 rad/s < 0.3: Eq. 5.1 is undefined there; the Haskind damping keeps surge damped."""
    from semisub import segment_model
    from semisub.config import config_from_dict

    raw = example_config.model_dump()
    raw["sea"]["segment"] = 1
    model = segment_model(config_from_dict(raw))
    surge = model.basis.mode("rigid", 2)
    assert surge.kind == "real" and -0.02 < surge.eigenvalue.real < -1e-4
    assert model.basis.residuals["biorthonormality"] < 1e-8


def test_jordan_block_is_refused():
    m = np.eye(2)
    c = np.zeros((2, 2))
    k = np.diag([0.0, 4.0])
    eom = EquationsOfMotion(m, c, k, m, np.zeros(2, complex), ("surge", "q1"), 1, 1.0)
    with pytest.raises(ModalError, match="defective.*surge.*mooring") as err:
        modal_basis(state_space(eom))
    assert "\n" not in str(err.value)


def test_nearly_repeated_eigenvalues_of_a_symmetric_platform(example_config):
    from semisub import segment_model
    from semisub.config import config_from_dict

    raw = example_config.model_dump()
    raw["platform"]["dofs"] = ["surge", "sway", "roll", "pitch"]
    model = segment_model(config_from_dict(raw))
    mb = model.basis
    ev = mb.eigenvalues
    # Surge/sway and pitch/roll pairs nearly coincide (only the beam tells them apart).
    rigid = [m for m in mb.modes if m.mode_class == "rigid"]
    assert len(rigid) == 6
    lam = sorted((m.eigenvalue for m in rigid if m.kind == "complex"), key=lambda z: z.imag)
    assert abs(lam[0] - lam[1]) < 1e-5
    assert mb.residuals["biorthonormality"] < 1e-9
    a = model.state_space.a
    assert np.abs(mb.x @ mb.lam @ mb.y.T - a).max() < 1e-10 * np.abs(a).max()
    assert ev.size == a.shape[0]


def test_floating_point_overflow_in_the_model_is_refused(example_config):
    """Issue 11.6, second half: a value past the configuration's bounds (here forced in without
    validation) overflows; the model refuses it instead of returning wrong modes."""
    from semisub import segment_model
    from semisub.errors import ModelError

    bad = example_config.model_copy(update={"platform": example_config.platform.model_copy(update={"mass": 1e308})})
    with pytest.raises(ModelError, match="overflowed or produced an invalid number"):
        segment_model(bad)


def test_the_condition_numbers_from_the_basis_are_lapacks():
    """Issue 40: the eigenvalue condition numbers now come from the real biorthonormal basis (Y = X⁻ᵀ,
    computed anyway) instead of a second set of eigenvectors: equal to LAPACK's 1/|lᴴr| for unit left
    and right vectors (``scipy.linalg.eig(left=True)``), real modes and pairs, to 1e-8."""
    from scipy import linalg

    from semisub import load_config, segment_model

    cfg = load_config(Path(__file__).resolve().parents[1] / "examples" / "chapter5.toml", ["superstructure.elements=12"])
    basis = segment_model(cfg).basis
    w, vl, vr = linalg.eig(segment_model(cfg).state_space.a, left=True, right=True)
    s = np.abs(np.einsum("ij,ij->j", vl.conj(), vr)) / (np.linalg.norm(vl, axis=0) * np.linalg.norm(vr, axis=0))
    for m in basis.modes:
        k = int(np.argmin(np.abs(w - m.eigenvalue)))
        assert m.condition == pytest.approx(1.0 / s[k], rel=1e-8), m.label
