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

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

import math
from typing import Any

from ..errors import DesignError
from ..modal import ModalBasis, Mode
from .riccati import (
    pair_gain,
    pair_weight_for_target,
    real_mode_riccati,
    real_mode_weight_for_eigenvalue,
)


MODE_SETTINGS = ("weight", "closed_loop_eigenvalue", "target_real_part", "target_damping_ratio")
"""The four ways to set a controlled mode's weight; exactly one is given per mode."""


def mode_settings_error(label: str, values: Any) -> str | None:
    """The one-line reason a controlled mode's settings are invalid, or None.

    ``values`` has the attributes of :data:`MODE_SETTINGS` (a :class:`ModeRequest` or a
    configuration entry).
    """
    given = [k for k in MODE_SETTINGS if getattr(values, k) is not None]
    if len(given) != 1:
        return (f"control mode {label}: give exactly one of {', '.join(MODE_SETTINGS)} "
                f"(got {', '.join(given) or 'none'})")
    w = values.weight
    if w is not None and (not math.isfinite(w) or w <= 0):
        return f"control mode {label}: weight = {w!r} is not allowed: must be > 0"
    return None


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


def design_mode(basis: ModalBasis, req: ModeRequest) -> ModeDesign:
    """Weight, Riccati solution, gain block and closed-loop eigenvalue of one mode.

    A real mode's weight R* comes from its closed-loop eigenvalue through Eq. (4.48) (or is
    given) and its gain from Eq. (4.49a); a complex mode's R22 from a real-part or damping
    target (or given) and its gain from the pair Riccati equation, Eq. (4.49b).

    Parameters
    ----------
    basis : ModalBasis
    req : ModeRequest

    Returns
    -------
    ModeDesign
        Without a partner; :func:`design_imsc` adds Eq. (4.26b)'s.
    """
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
        return ModeDesign(mode, r, np.array([[k]]), np.array([[g]]), complex(alpha + g))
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
    return ModeDesign(mode, r, k, g, complex(ev[np.argmax(ev.imag)]))


def modal_gain_matrix(basis: ModalBasis, requests: list[ModeRequest],
                      dof_names: tuple[str, ...] = ()) -> tuple[NDArray[np.float64], tuple[ModeDesign, ...]]:
    """G of Eqs. (4.28)–(4.32) with the dependent controls of Eq. (4.26b).

    Returns
    -------
    gain : (2N, 2N)  modal gain matrix.
    designs : tuple of ModeDesign  one per request, with its partner where it has one.

    Parameters
    ----------
    basis : ModalBasis
    requests : list of ModeRequest
    dof_names : tuple of str  for messages.
    """
    labels = [r.label for r in requests]
    dup = {x for x in labels if labels.count(x) > 1}
    if dup:
        raise DesignError(f"control mode {sorted(dup)[0]} is listed twice")
    resolved = [design_mode(basis, r) for r in requests]
    controlled = {d.mode.index for d in resolved}
    n2 = basis.x.shape[0]
    g = np.zeros((n2, n2))
    designs = []
    for d in resolved:
        cols = d.mode.columns
        g[cols, cols] = d.gain
        if d.mode.kind == "real":
            found = _find_partner(basis, d.mode, controlled, dof_names)
            if found is not None:
                partner, ratio = found
                g[partner.columns.start, cols.start] = ratio * d.gain[0, 0]
                d = replace(d, partner=partner, partner_ratio=ratio)
        designs.append(d)
    partners = [d.partner.index for d in designs if d.partner is not None]
    if len(partners) != len(set(partners)):
        raise DesignError(
            "two controlled real modes need the same partner for Eq. (4.26b): control fewer "
            "real modes of that rigid displacement"
        )
    return g, tuple(designs)


def actuator_force_gain(basis: ModalBasis, g: NDArray, cholesky: NDArray, actuator_dofs: tuple[str, ...],
                        dof_names: tuple[str, ...]) -> NDArray[np.float64]:
    """Force per state x (N × 2N) realising the modal control G (Eq. 4.51).

    With no actuator set: the velocity rows of ``L X G Yᵀ``.  With named actuators: the
    least-squares fit ``f = (Q_vCᵀ B_a)⁺ Z_C`` of the controlled modal forces.

    Parameters
    ----------
    basis : ModalBasis
    g : (2N, 2N)  modal gain matrix G.
    cholesky : (2N, 2N)  L.
    actuator_dofs : tuple of str  empty: every DOF.
    dof_names : tuple of str

    Returns
    -------
    (N, 2N)
    """
    n = basis.n_dof
    if not actuator_dofs:
        return cholesky[:n, :n] @ (basis.x @ g @ basis.y.T)[:n]
    unknown = [d for d in actuator_dofs if d not in dof_names]
    if unknown:
        raise DesignError(
            f"actuator DOF {unknown[0]!r} is not in the model: its DOFs are {', '.join(dof_names)}"
        )
    idx = [dof_names.index(d) for d in actuator_dofs]
    b_a = np.zeros((n, len(idx)))
    b_a[idx, range(len(idx))] = 1.0
    q_v = basis.q[:n]  # modal force of a physical force F: Z = Q_vᵀ F (Eq. 4.11b)
    cc = [c for c in range(g.shape[0]) if np.any(g[c] != 0)]
    fit = linalg.pinv(q_v[:, cc].T @ b_a)
    return b_a @ (fit @ g[cc] @ basis.y.T)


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

    Returns
    -------
    ImscDesign
    """
    n2 = a.shape[0]
    n = n2 // 2
    g, designs = modal_gain_matrix(basis, requests, dof_names)
    x, y = basis.x, basis.y
    s = np.zeros((n2, n2))
    s[:n, :n] = np.eye(n)
    xg = x @ g
    resid = float(np.linalg.norm(y.T @ (np.eye(n2) - s) @ xg) / max(np.linalg.norm(g), 1e-300))
    force_gain = actuator_force_gain(basis, g, cholesky, actuator_dofs, dof_names)
    full = np.zeros((n2, n2))
    full[:n] = force_gain
    applied_input = linalg.solve_triangular(cholesky, full, lower=True)
    return ImscDesign(
        gain=g,
        modes=designs,
        physical_gain=force_gain,
        applied="actuators" if actuator_dofs else "eq_4_51",
        actuator_dofs=tuple(actuator_dofs) if actuator_dofs else tuple(dof_names),
        closed_loop_design=basis.match_eigenvalues(linalg.eigvals(a + xg @ y.T)),
        closed_loop_realised=basis.match_eigenvalues(linalg.eigvals(a + s @ xg @ y.T)),
        closed_loop_applied=basis.match_eigenvalues(linalg.eigvals(a + applied_input)),
        displacement_residual=resid,
        modal_applied_gain=y.T @ applied_input @ x,
    )
