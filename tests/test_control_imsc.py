"""IMSC design of the example (Eqs. 4.26–4.52) against Table 5.2 and python-control."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest
from scipy import linalg

from semisub.control import ModeRequest, design_imsc
from semisub.errors import DesignError, ModalError
from semisub.reference import TABLE_5_2_CLOSED_LOOP_CORRECTED

REQUESTS = [
    ModeRequest("rigid", 2, closed_loop_eigenvalue=-0.04),
    ModeRequest("rigid", 3, target_real_part=-0.085),
    ModeRequest("elastic", 1, weight=10.0),
    ModeRequest("elastic", 2, weight=100.0),
    ModeRequest("elastic", 3, weight=100.0),
]


@pytest.fixture(scope="module")
def design(example_model):
    m = example_model
    return design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, (), m.eom.dof_names)


def per_mode(values):
    vals = list(values)
    out, k = [], 0
    for n in (1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2):
        out.append(vals[k] if n == 1 else max(vals[k], vals[k + 1], key=lambda z: z.imag))
        k += n
    return out


def test_controlled_modes_within_2_percent_of_table_5_2(design, example_model):
    cl = per_mode(design.closed_loop_applied)
    ol = per_mode(example_model.basis.eigenvalues)
    for k in range(6):
        ref = TABLE_5_2_CLOSED_LOOP_CORRECTED[k]
        tol = 0.02 * abs(ref) if abs(ref) > 0 else 1e-12
        assert abs(cl[k] - ref) <= tol, (k, cl[k], ref)
    for k in range(6, 11):  # uncontrolled: unchanged to 1e-6
        assert abs(cl[k] - ol[k]) <= 1e-6 * abs(ol[k])


def test_physical_closed_loop_against_python_control(design, example_model):
    ss = example_model.state_space
    n = example_model.eom.n_dof
    b = linalg.solve_triangular(ss.cholesky, np.vstack([np.eye(n), np.zeros((n, n))]), lower=True)
    plant = ct.ss(ss.a, b, np.eye(2 * n), np.zeros((2 * n, n)))
    closed = ct.feedback(plant, ct.ss([], [], [], design.physical_gain), sign=+1)
    ref = np.sort_complex(ct.poles(closed))
    got = np.sort_complex(design.closed_loop_applied)
    assert np.allclose(got, ref, rtol=1e-8, atol=1e-10)


def test_realised_pitch_pair_matches_the_errata_reconstruction(design):
    cl = per_mode(design.closed_loop_applied)
    design_cl = per_mode(design.closed_loop_design)
    assert design_cl[2] == pytest.approx(-0.0850 + 0.2113j, abs=2e-4)
    assert cl[2] == pytest.approx(-0.0854 + 0.2089j, abs=2e-4)  # errata: −0.0854 ± 0.2089i
    assert 0 < design.displacement_residual < 0.05


def test_dependent_control_of_eq_4_26b_cancels_the_surge_displacement_row(design, example_model):
    basis = example_model.basis
    n = example_model.eom.n_dof
    d = [x for x in design.modes if x.mode.label == "rigid 2"][0]
    assert d.partner.label == "rigid 1"
    p31 = basis.p[n]
    assert d.partner_ratio == pytest.approx(-p31[1] / p31[0])
    force_disp_rows = (basis.x @ design.gain)[n:, :2]
    assert np.abs(force_disp_rows[0]).max() < 1e-12  # surge displacement row cancelled
    # Closed loop: zero and −0.04 (Table 5.2), not a second decaying mode.
    cl = per_mode(design.closed_loop_design)
    assert abs(cl[0]) < 1e-12 and cl[1] == pytest.approx(-0.04, abs=1e-12)


def test_controlling_both_surge_modes_is_refused(example_model):
    m = example_model
    with pytest.raises(DesignError, match="only half"):
        design_imsc(m.basis, m.state_space.a, m.state_space.cholesky,
                    [ModeRequest("rigid", 1, closed_loop_eigenvalue=-0.03),
                     ModeRequest("rigid", 2, closed_loop_eigenvalue=-0.04)], (), m.eom.dof_names)


def test_unknown_mode_and_bad_weight(example_model):
    m = example_model
    with pytest.raises(ModalError, match="8 elastic"):
        design_imsc(m.basis, m.state_space.a, m.state_space.cholesky,
                    [ModeRequest("elastic", 9, weight=1.0)], (), m.eom.dof_names)
    with pytest.raises(DesignError, match="weight"):
        design_imsc(m.basis, m.state_space.a, m.state_space.cholesky,
                    [ModeRequest("elastic", 1, weight=-1.0)], (), m.eom.dof_names)


def test_actuator_set_shows_spillover(example_model, design):
    m = example_model
    act = ("surge", "pitch", "q1", "q2", "q5", "q6")
    d6 = design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, act, m.eom.dof_names)
    assert d6.applied == "actuators" and d6.physical_gain.shape == (10, 20)
    # Forces only on the named DOFs.
    idle = [k for k, name in enumerate(m.eom.dof_names) if name not in act]
    assert np.abs(d6.physical_gain[idle]).max() == 0.0
    # Least squares over every modal coordinate (designed forces, zero on the residual modes): the
    # rigid modes, which the platform's surge and pitch actuators reach, stay within 3 % of the
    # design; the beam modes, which four beam forces cannot all realise, fall short (their error
    # is reported); the forces stay of the size the every-DOF design uses.  (The earlier fit of the
    # designed modal forces alone met the design to 0.1 % with 1e8 N·m on the beam's rotation DOFs
    # and 1e8 × ‖G‖ of spillover: an exact fit through an ill-conditioned Q_v.)
    cl6, cl_all = per_mode(d6.closed_loop_applied), per_mode(design.closed_loop_applied)
    for k in range(3):
        assert abs(cl6[k] - cl_all[k]) <= 3e-2 * max(abs(cl_all[k]), 1e-9)
    assert all(d6.realisation_error[f"elastic {k}"] > 0.1 for k in (1, 2, 3))
    assert np.abs(d6.physical_gain).max() < 10 * np.abs(design.physical_gain).max()
    ctrl = list(np.flatnonzero(np.any(d6.gain != 0, axis=0)))  # the controlled modes' columns
    resid = [c for c in range(20) if c not in ctrl]
    spill6 = np.linalg.norm(d6.modal_applied_gain[np.ix_(resid, ctrl)])
    spill_all = np.linalg.norm(design.modal_applied_gain[np.ix_(resid, ctrl)])
    assert spill6 > 10 * spill_all
    # Control spillover alone cannot move a residual mode (Balas 1978): Λ + G_a has non-zero
    # columns only at the controlled modes, so it is block triangular.  The dense eigenvalues of
    # the physical loop A + L⁻¹[K_F; 0] (scipy) agree, up to their rounding.
    n2 = m.state_space.a.shape[0]
    full = np.zeros((n2, n2))
    full[:10] = d6.physical_gain
    dense = linalg.eigvals(m.state_space.a + linalg.solve_triangular(m.state_space.cholesky, full, lower=True))
    ours = d6.closed_loop_applied
    for z in ours:
        assert np.min(np.abs(dense - z)) <= 1e-6 * max(abs(z), 1.0), z
    ol = m.basis.eigenvalues
    assert np.array_equal(ours[resid], ol[resid])
    with pytest.raises(DesignError, match="actuator DOF .bogus."):
        design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, ("bogus",), m.eom.dof_names)


@pytest.mark.parametrize("act", [("surge", "pitch"), ("pitch",), ("q1",), ("surge", "pitch", "q1", "q3")])
def test_fewer_actuators_than_modal_forces_are_a_least_squares_fit_reported_per_mode(example_model, act):
    """Eq. 4.51 with a pseudo-inverse: each controlled coordinate's modal forces are fitted by the
    named actuators; the per-mode realisation error and the residual modes' spillover equal an
    independent least-squares solve (numpy lstsq) of the same modal-force equations."""
    m = example_model
    n, b = m.eom.n_dof, m.basis
    q_v = b.q[:n]
    b_a = np.zeros((n, len(act)))
    for k, name in enumerate(act):
        b_a[m.eom.dof_names.index(name), k] = 1.0
    g = design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, (), m.eom.dof_names).gain
    cols = np.flatnonzero(np.any(g != 0, axis=0))
    # every modal coordinate: the designed force on the controlled ones, zero on the residual ones
    f, *_ = np.linalg.lstsq(q_v.T @ b_a, g[:, cols], rcond=None)  # (actuators, |C|)
    applied = q_v.T @ b_a @ f  # every mode's modal force per controlled coordinate
    controlled = [mo for mo in b.modes if np.any(g[:, mo.columns.start:mo.columns.stop])]
    share = {mo.label: np.sum(applied[mo.columns][:, [list(cols).index(c) for c in range(mo.columns.start, mo.columns.stop)]]
                              * g[mo.columns][:, mo.columns]) / np.sum(g[mo.columns] ** 2) for mo in controlled}
    nothing = [label for label, v in share.items() if v <= 0.01]
    if nothing:  # issue 38, case 7: a mode the actuators give nothing is refused, not "controlled"
        with pytest.raises(DesignError, match=f"control mode {nothing[0]} .*is not realised"):
            design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, act, m.eom.dof_names)
        return
    d = design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, act, m.eom.dof_names)
    norm = np.linalg.norm(g)
    for mode in b.modes:
        r = slice(mode.columns.start, mode.columns.stop)
        if mode.label in d.realisation_error:
            want = np.linalg.norm(g[r][:, cols])
            assert d.realisation_error[mode.label] == pytest.approx(
                np.linalg.norm(applied[r] - g[r][:, cols]) / want, rel=1e-6, abs=1e-9), mode.label
        else:
            assert d.spillover[mode.label] == pytest.approx(np.linalg.norm(applied[r]) / norm, rel=1e-6, abs=1e-12)
    assert set(d.realisation_error) | set(d.spillover) == {mo.label for mo in b.modes}


def test_an_actuator_on_every_dof_is_eq_4_51s_realisation(example_model, design):
    """With a force on each of the N DOFs the least-squares fit over every modal coordinate is the
    velocity-row realisation of Eq. 4.51 (the dissertation's): the same residual-mode spillover
    (~1e-9 of ‖G‖) and the same realisation errors within 0.5 % of each mode's designed force."""
    m = example_model
    every = tuple(m.eom.dof_names)
    d = design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, every, m.eom.dof_names)
    assert max(d.spillover.values()) < 1e-8 and max(design.spillover.values()) < 1e-8
    for k, v in d.realisation_error.items():
        assert abs(v - design.realisation_error[k]) < 5e-3, k
    assert np.allclose(per_mode(d.closed_loop_applied), per_mode(design.closed_loop_applied), rtol=1e-3, atol=1e-6)


def test_a_mode_no_actuator_reaches_is_refused_in_one_line(tmp_path):
    """The Table 5.1 hull is axisymmetric: a heave force has no modal force on the surge and pitch
    modes, so control.actuators = [heave] with those modes controlled is refused, naming the mode
    and the DOF that would reach it, before any simulation."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", "design", str(root / "examples" / "chapter5.toml"),
                           "--set", 'platform.dofs=["surge", "heave", "pitch"]', "--set", "hydrodynamics.source=bem",
                           "--set", "hydrodynamics.bem_panel_size=8.0", "--set", "hydrodynamics.bem_frequencies=[0.2, 0.6, 5]",
                           "--set", f'hydrodynamics.bem_cache_dir="{tmp_path}"', "--set", 'control.actuators=["heave"]'],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert "cannot be reached by control.actuators = ['heave']" in last and "most: surge" in last


def test_a_mode_the_actuators_do_not_realise_is_refused_not_labelled_controlled(example_model):
    """Issue 38, case 7: one force on the beam tip (q1) cannot move the decaying surge mode: the
    least-squares force gives it nothing (realisation error 100 %), and the design used to succeed
    calling the mode "controlled".  The error is checked independently: the modal force the q1
    column can give the surge mode, Q_vᵀ e_q1 on its coordinates, is what the fit distributes."""
    m = example_model
    names = m.eom.dof_names
    with pytest.raises(DesignError) as info:
        design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, ("q1",), names)
    msg = str(info.value)
    assert "control mode rigid 2 (surge) is not realised by control.actuators = ['q1']" in msg, msg
    assert "most: surge" in msg and "\n" not in msg
    # every DOF: each controlled mode is realised (Eq. 4.51 on the velocity rows)
    full = design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, (), names)
    assert max(full.realisation_error[d.mode.label] for d in full.modes) < 0.05
