r"""Independent Modal-Space Control (Section 4.3, Eqs. 4.18–4.52).

Each controlled mode gets its own gain from its own Riccati equation (Eqs. 4.33–4.49); the
modal gain matrix G is block diagonal up to the dependent controls of Eq. (4.26b):

* a controlled **real** mode r contributing to a rigid displacement takes ``Z_r = G_r z_r``
  (Eq. 4.49a); its **partner**, an uncontrolled real mode of the same displacement, takes the
  dependent control ``Z_p = −(P31[d, p])⁻¹ P31[d, r] Z_r`` (Eq. 4.26b) that cancels the
  displacement row d of the physical control (Eq. 4.22).  Only half of the real modes of one
  rigid displacement can therefore be controlled (Eq. 4.27);
* a controlled **complex** mode takes ``Z_r = G_r z_r`` with ``R_r = diag(∞, R22)`` (Eq. 4.49b),
  which actuates the second modal component only; with the phase convention of
  :mod:`semisub.modal.decomposition` that component touches the velocity rows only.

The physical control force follows from Eq. (4.51): ``X_c* = L Y⁻ᵀ Z = L X Z``.  Its
displacement half must vanish (Eq. 2.40e); the *modal design* closed loop
``A + X G Yᵀ`` (Eq. 4.30) assumes it does, the *realisable* closed loop ``A + S X G Yᵀ``
(S keeps the velocity rows) is what a force can actually do.  With a named actuator set the
forces are the least-squares fit of the controlled modal forces, ``f = (Q_vCᵀ B_a)⁺ Z_C``, and
the spillover into the residual modes shows in the eigenvalues of ``A + L⁻¹[B_a K_a; 0]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..config import mode_settings_error
from ..errors import DesignError
from ..modal import ModalBasis, Mode
from .riccati import (
    pair_gain,
    pair_weight_for_target,
    real_mode_riccati,
    real_mode_weight_for_eigenvalue,
)


@dataclass(frozen=True)
class ModeRequest:
    """What the configuration asks for one mode (exactly one target or weight)."""

    mode_class: str
    number: int
    weight: float | None = None
    closed_loop_eigenvalue: float | None = None
    target_real_part: float | None = None
    target_damping_ratio: float | None = None

    @property
    def label(self) -> str:
        return f"{self.mode_class} {self.number}"


@dataclass(frozen=True)
class ModeDesign:
    """The design of one controlled mode."""

    mode: Mode
    weight: float
    riccati: NDArray[np.float64]
    gain: NDArray[np.float64]
    closed_loop: complex
    partner: Mode | None = None
    partner_ratio: float | None = None


@dataclass(frozen=True)
class ImscDesign:
    """The whole IMSC design of one segment.

    Attributes
    ----------
    gain : (2N, 2N)  modal gain matrix G (Eqs. 4.28–4.32, with Eq. 4.26b's dependent rows).
    modes : tuple of ModeDesign
    physical_gain : (N, 2N)  force per state x (x = Lᵀx*): ``F = K_F x`` actually applied.
    applied : str  ``"eq_4_51"`` (velocity rows of L X G Yᵀ) or ``"actuators"``.
    actuator_dofs : tuple of str
    closed_loop_design, closed_loop_realised, closed_loop_applied : (2N,) complex
        Eigenvalues of A + XGYᵀ, A + SXGYᵀ, and with the applied forces.
    displacement_residual : float
        ‖Yᵀ(I − S)XG‖_F/‖G‖_F: how much of the modal control Eq. (4.51) puts on the
        displacement rows (zero in an exact IMSC design).
    """

    gain: NDArray[np.float64]
    modes: tuple[ModeDesign, ...]
    physical_gain: NDArray[np.float64]
    applied: str
    actuator_dofs: tuple[str, ...]
    closed_loop_design: NDArray[np.complex128]
    closed_loop_realised: NDArray[np.complex128]
    closed_loop_applied: NDArray[np.complex128]
    displacement_residual: float
    modal_applied_gain: NDArray[np.float64] = field(repr=False)

    @property
    def controlled_columns(self) -> list[int]:
        """Modal coordinates that carry a control (controlled modes and their partners)."""
        return sorted({int(i) for i in np.flatnonzero(np.any(self.gain != 0, axis=1))})


def _dominant_displacement_row(basis: ModalBasis, col: int) -> int:
    n, nr = basis.n_dof, basis.n_rigid
    return int(np.argmax(np.abs(basis.p[n : n + nr, col])))


def _find_partner(basis: ModalBasis, mode: Mode, controlled: set[int],
                  dof_names: tuple[str, ...]) -> tuple[Mode, float] | None:
    """Uncontrolled real rigid mode sharing mode's rigid displacement, for Eq. (4.26b)."""
    if mode.mode_class != "rigid":
        return None
    n = basis.n_dof
    col = mode.columns.start
    d = _dominant_displacement_row(basis, col)
    p31 = basis.p[n + d]
    scale = np.abs(basis.p[n : n + basis.n_rigid, basis.rigid_columns]).max()
    if abs(p31[col]) < 1e-9 * scale:
        return None  # the mode puts nothing on any displacement row
    sharing = [m for m in basis.modes
               if m.kind == "real" and m.mode_class == "rigid" and m.index != mode.index
               and _dominant_displacement_row(basis, m.columns.start) == d
               and abs(p31[m.columns.start]) > 1e-9 * scale]
    free = [m for m in sharing if m.index not in controlled]
    if sharing and not free:
        names = ", ".join([mode.label] + [m.label for m in sharing])
        raise DesignError(
            f"control of {names} is not allowed: they are real modes of the same rigid "
            f"displacement ({dof_names[d] if d < len(dof_names) else d + 1}), and by Eqs. "
            "(4.26)–(4.27) only half of them can be controlled; leave one uncontrolled to take "
            "the dependent control of Eq. (4.26b)"
        )
    if not free:
        return None
    partner = max(free, key=lambda m: abs(p31[m.columns.start]))
    ratio = -p31[col] / p31[partner.columns.start]
    return partner, float(ratio)


def design_mode(basis: ModalBasis, req: ModeRequest) -> tuple[Mode, float, NDArray, NDArray, complex]:
    """Weight, Riccati solution, gain block and closed-loop eigenvalue for one mode."""
    mode = basis.mode(req.mode_class, req.number)
    problem = mode_settings_error(req.label, req)
    if problem:
        raise DesignError(problem)
    if mode.kind == "real":
        alpha = mode.eigenvalue.real
        if req.target_real_part is not None or req.target_damping_ratio is not None:
            raise DesignError(
                f"control mode {req.label} is real: use closed_loop_eigenvalue or weight (R*)"
            )
        r = req.weight if req.weight is not None else real_mode_weight_for_eigenvalue(alpha, req.closed_loop_eigenvalue)  # type: ignore[arg-type]
        k, g = real_mode_riccati(alpha, r)
        return mode, r, np.array([[k]]), np.array([[g]]), complex(alpha + g)
    if req.closed_loop_eigenvalue is not None:
        raise DesignError(
            f"control mode {req.label} is complex: use weight (R22), target_real_part or "
            "target_damping_ratio"
        )
    block = mode.block
    if req.weight is not None:
        r = req.weight
    else:
        r = pair_weight_for_target(block, req.target_real_part, req.target_damping_ratio)
    k, g = pair_gain(block, r)
    ev = linalg.eigvals(block + g)
    return mode, r, k, g, complex(ev[np.argmax(ev.imag)])


def design_imsc(
    basis: ModalBasis,
    a: NDArray,
    cholesky: NDArray,
    requests: list[ModeRequest],
    actuator_dofs: tuple[str, ...] = (),
    dof_names: tuple[str, ...] = (),
) -> ImscDesign:
    """The IMSC design (Eqs. 4.28–4.52) for the requested modes.

    Parameters
    ----------
    basis : ModalBasis
    a : (2N, 2N)  state matrix A.
    cholesky : (2N, 2N)  L.
    requests : list of ModeRequest
    actuator_dofs : tuple of str
        DOFs carrying actuators; empty means every DOF (Eq. 4.51 on the velocity rows).
    dof_names : tuple of str
        Names of the N DOFs (to resolve ``actuator_dofs``).
    """
    n2 = a.shape[0]
    n = n2 // 2
    labels = [r.label for r in requests]
    dup = {x for x in labels if labels.count(x) > 1}
    if dup:
        raise DesignError(f"control mode {sorted(dup)[0]} is listed twice")
    resolved = [design_mode(basis, r) for r in requests]
    controlled = {m.index for m, *_ in resolved}
    g = np.zeros((n2, n2))
    designs = []
    for mode, r, k, gb, cl in resolved:
        cols = mode.columns
        g[cols, cols] = gb
        partner = None
        ratio = None
        if mode.kind == "real":
            found = _find_partner(basis, mode, controlled, dof_names)
            if found is not None:
                partner, ratio = found
                g[partner.columns.start, cols.start] = ratio * gb[0, 0]
        designs.append(ModeDesign(mode, r, k, gb, cl, partner, ratio))
    # Partners may not be double-booked.
    partners = [d.partner.index for d in designs if d.partner is not None]
    if len(partners) != len(set(partners)):
        raise DesignError(
            "two controlled real modes need the same partner for Eq. (4.26b): control fewer "
            "real modes of that rigid displacement"
        )
    x, y = basis.x, basis.y
    s = np.zeros((n2, n2))
    s[:n, :n] = np.eye(n)
    xg = x @ g
    design_cl = a + xg @ y.T
    realised_cl = a + s @ xg @ y.T
    resid = float(np.linalg.norm(y.T @ (np.eye(n2) - s) @ xg) / max(np.linalg.norm(g), 1e-300))
    l11 = cholesky[:n, :n]
    if actuator_dofs:
        unknown = [d for d in actuator_dofs if d not in dof_names]
        if unknown:
            raise DesignError(
                f"control.actuators contains {unknown[0]!r}: the model's DOFs are {', '.join(dof_names)}"
            )
        idx = [dof_names.index(d) for d in actuator_dofs]
        b_a = np.zeros((n, len(idx)))
        b_a[idx, range(len(idx))] = 1.0
        q_v = basis.q[:n]  # modal force of a physical force F: Z = Q_vᵀ F (Eq. 4.11b)
        cc = [c for c in range(n2) if np.any(g[c] != 0)]
        fit = linalg.pinv(q_v[:, cc].T @ b_a)
        k_act = fit @ g[cc] @ y.T  # actuator forces per state x
        force_gain = b_a @ k_act
        applied = "actuators"
    else:
        force_gain = l11 @ (xg @ y.T)[:n]  # velocity rows of L X G Yᵀ
        applied = "eq_4_51"
    full = np.zeros((n2, n2))
    full[:n] = force_gain
    applied_cl = a + linalg.solve_triangular(cholesky, full, lower=True)
    modal_applied = y.T @ linalg.solve_triangular(cholesky, full, lower=True) @ x
    return ImscDesign(
        gain=g,
        modes=tuple(designs),
        physical_gain=force_gain,
        applied=applied,
        actuator_dofs=tuple(actuator_dofs) if actuator_dofs else tuple(dof_names),
        closed_loop_design=basis.match_eigenvalues(linalg.eigvals(design_cl)),
        closed_loop_realised=basis.match_eigenvalues(linalg.eigvals(realised_cl)),
        closed_loop_applied=basis.match_eigenvalues(linalg.eigvals(applied_cl)),
        displacement_residual=resid,
        modal_applied_gain=modal_applied,
    )
