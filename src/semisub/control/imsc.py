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
forces are the least-squares fit of the designed modal forces over every modal coordinate
(zero on the residual modes), ``f = (Q_vᵀ B_a)⁺ G z``; what it misses is reported per mode
(:func:`realisation`: the controlled modes' realisation error, the residual modes' spillover).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..errors import DesignError
from ..modal import ModalBasis, Mode
from ..requests import MODE_SETTINGS, WEIGHT_RANGE, ModeRequest, mode_settings_error  # noqa: F401  (re-exported)
from .riccati import (
    pair_gain,
    pair_weight_for_target,
    real_mode_riccati,
    real_mode_weight_for_eigenvalue,
)


REAL_SETTINGS = ("weight", "closed_loop_eigenvalue", "closed_loop_ratio", "real_part_shift")
PAIR_SETTINGS = ("weight", "target_real_part", "real_part_shift", "target_damping_ratio", "added_damping_ratio")


def _damping_ratio(lam: complex) -> float:
    return float(-lam.real / abs(lam)) if lam != 0 else 1.0


def _pair_reach(block: NDArray) -> tuple[float, float]:
    """Most negative real part and largest damping ratio the pair's R22 range can give."""
    from .riccati import R22_RANGE, closed_loop_pair

    lam = closed_loop_pair(block, R22_RANGE[0])
    return float(lam.real), _damping_ratio(lam)


def resolve_request(mode: Mode, req: ModeRequest, quiet: bool = False) -> tuple[str, float]:
    """The absolute setting a request means for this mode, checked against its open loop.

    Relative settings become absolute ones (``closed_loop_ratio`` → ``closed_loop_eigenvalue``,
    ``real_part_shift`` → ``closed_loop_eigenvalue`` or ``target_real_part``,
    ``added_damping_ratio`` → ``target_damping_ratio``); an infeasible target is refused naming
    the mode, the setting, the open-loop value and the feasible range.

    A target carried from the design segment (``req.carried``) beyond this mode's reach is taken at
    :data:`CARRIED_REACH` of the reach and said on the log (``quiet``: not said, for a check before
    the design).

    Returns
    -------
    (name, value)
        one of ``weight``, ``closed_loop_eigenvalue``, ``target_real_part``,
    ``target_damping_ratio``.
    """
    problem = mode_settings_error(req.label, req)
    if problem:
        raise DesignError(problem)
    name, v = req.setting
    lam = complex(mode.eigenvalue)
    allowed = REAL_SETTINGS if mode.kind == "real" else PAIR_SETTINGS
    if name not in allowed:
        raise DesignError(
            f"control mode {req.label}: {name} is not allowed for a {mode.kind} mode "
            f"(open loop {_fmt(lam)} 1/s): use {', '.join(allowed)}"
        )
    head = f"control mode {req.label}: {name} = {v:.6g} is not allowed: the open-loop eigenvalue is {_fmt(lam)} 1/s"
    if mode.kind == "real":
        alpha = lam.real
        edge = -abs(alpha)
        if name == "weight":
            return name, v
        if name == "closed_loop_ratio":
            if alpha == 0:
                raise DesignError(f"{head}, so a ratio has no meaning: use closed_loop_eigenvalue < 0 or real_part_shift < 0")
            target = v * alpha
        elif name == "real_part_shift":
            target = alpha + v
        else:
            target = v
        if not target < edge:
            ratio = "closed_loop_ratio > 1" if alpha < 0 else ("closed_loop_ratio < −1" if alpha > 0 else "")
            raise DesignError(
                f"{head}; a real mode's closed loop (Eq. 4.48) must lie left of −|α| = {edge:.6g}"
                f" (closed_loop_eigenvalue < {edge:.6g}, real_part_shift < {edge - alpha:.6g}"
                f"{', ' + ratio if ratio else ''})")
        return "closed_loop_eigenvalue", float(target)
    if name == "weight":
        return name, v
    block = mode.block
    re_min, zeta_max = _pair_reach(block)
    if name in ("target_real_part", "real_part_shift"):
        target = v if name == "target_real_part" else lam.real + v
        if req.carried and target <= re_min < lam.real:
            used = lam.real + CARRIED_REACH * (re_min - lam.real)
            if not quiet:
                _say_carried(req, name, v, f"({re_min:.6g}, {lam.real:.6g}) in real part", f"real part {used:.6g}")
            return "target_real_part", float(used)
        if not re_min < target < lam.real:
            raise DesignError(
                f"{head}; with R22 in the allowed range the closed-loop real part reaches "
                f"({re_min:.6g}, {lam.real:.6g}): target_real_part within that range, "
                f"real_part_shift within ({re_min - lam.real:.6g}, 0)")
        return "target_real_part", float(target)
    zeta_ol = _damping_ratio(lam)
    target = v if name == "target_damping_ratio" else zeta_ol + v
    if req.carried and target >= zeta_max > zeta_ol:
        used = zeta_ol + CARRIED_REACH * (zeta_max - zeta_ol)
        if not quiet:
            _say_carried(req, name, v, f"({zeta_ol:.4g}, {zeta_max:.4g}) in damping ratio", f"ζ = {used:.4g}")
        return "target_damping_ratio", float(used)
    if not zeta_ol < target < zeta_max:
        raise DesignError(
            f"{head} (ζ = {zeta_ol:.6g}); the closed-loop damping ratio reaches ({zeta_ol:.6g}, "
            f"{zeta_max:.6g}): target_damping_ratio within that range, added_damping_ratio "
            f"within (0, {zeta_max - zeta_ol:.6g})")
    return "target_damping_ratio", float(target)


CARRIED_REACH = 0.95
"""The share of a mode's reach a carried target beyond it is taken at (:attr:`ModeRequest.carried`)."""


def _say_carried(req: ModeRequest, name: str, v: float, reach: str, used: str) -> None:
    import logging

    logging.getLogger(__name__).warning(
        "%s: control mode %s's %s = %.6g, carried from the design segment, is beyond this model's reach %s: %s "
        "(%.0f %% of the reach) is used instead", req.carried, req.label, name, v, reach, used, 100 * CARRIED_REACH)


def _fmt(lam: complex) -> str:
    return f"{lam.real:.6g}" if lam.imag == 0 else f"{lam.real:.6g} ± {abs(lam.imag):.6g}i"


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
    gain : (2N, 2N)
        modal gain matrix G (Eqs. 4.28–4.32, with Eq. 4.26b's dependent rows).
    modes : tuple of ModeDesign
    physical_gain : (N, 2N)
        force per state x (x = Lᵀx*): ``F = K_F x`` actually applied.
    applied : str
        ``"eq_4_51"`` (velocity rows of L X G Yᵀ) or ``"actuators"``.
    actuator_dofs : tuple of str
    closed_loop_design, closed_loop_realised, closed_loop_applied : (2N,) complex
        Eigenvalues of A + XGYᵀ, A + SXGYᵀ, and with the applied forces.
    displacement_residual : float
        ‖Yᵀ(I − S)XG‖_F/‖G‖_F: how much of the modal control Eq. (4.51) puts on the
        displacement rows (zero in an exact IMSC design).
    realisation_error, spillover : dict
        :func:`realisation`.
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
    realisation_error: dict[str, float] = field(default_factory=dict)
    """Per controlled mode (and partner): ‖applied − designed‖/‖designed‖ of its modal force."""
    spillover: dict[str, float] = field(default_factory=dict)
    """Per residual mode: the modal force it receives, over ‖G‖ (control spillover)."""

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
    target (or given) and its gain from the pair Riccati equation, Eq. (4.49b).  Relative
    settings are resolved against the mode's open loop first (:func:`resolve_request`).

    Parameters
    ----------
    basis : ModalBasis
    req : ModeRequest

    Returns
    -------
    ModeDesign
        Without a partner; :func:`design_imsc` adds Eq. (4.26b)'s.
    """
    mode = basis.find(req.label)
    name, v = resolve_request(mode, req)
    if mode.kind == "real":
        alpha = mode.eigenvalue.real
        r = v if name == "weight" else real_mode_weight_for_eigenvalue(alpha, v)
        k, g = real_mode_riccati(alpha, r)
        return ModeDesign(mode, r, np.array([[k]]), np.array([[g]]), complex(alpha + g))
    block = mode.block
    if name == "weight":
        r = v
    elif name == "target_real_part":
        r = pair_weight_for_target(block, target_real_part=v)
    else:
        r = pair_weight_for_target(block, target_damping_ratio=v)
    k, g = pair_gain(block, r)
    ev = linalg.eigvals(block + g)
    return ModeDesign(mode, r, k, g, complex(ev[np.argmax(ev.imag)]))


def modal_gain_matrix(basis: ModalBasis, requests: list[ModeRequest],
                      dof_names: tuple[str, ...] = ()) -> tuple[NDArray[np.float64], tuple[ModeDesign, ...]]:
    """G of Eqs. (4.28)–(4.32) with the dependent controls of Eq. (4.26b).

    Returns
    -------
    gain : (2N, 2N)
        modal gain matrix.
    designs : tuple of ModeDesign
        one per request, with its partner where it has one.

    Parameters
    ----------
    basis : ModalBasis
    requests : list of ModeRequest
    dof_names : tuple of str
        for messages.
    """
    resolved = [design_mode(basis, r) for r in requests]
    labels = [d.mode.label for d in resolved]
    dup = {x for x in labels if labels.count(x) > 1}
    if dup:
        raise DesignError(f"control mode {sorted(dup)[0]} is listed twice")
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


UNREALISED = 0.01
"""A controlled mode whose applied modal force carries at most this share of its designed one (the
projection ⟨a_r, g_r⟩/‖g_r‖² of its rows) is refused: the actuators do not control it."""

REACH_TOL = 1e-9
"""A controlled mode whose modal force from the actuators is below this fraction of the force on
every DOF cannot be reached (the design refuses it)."""


def actuator_force_gain(basis: ModalBasis, g: NDArray, cholesky: NDArray, actuator_dofs: tuple[str, ...],
                        dof_names: tuple[str, ...], columns: NDArray | None = None) -> NDArray[np.float64]:
    """Force per state x (N × 2N) realising the modal control G (Eq. 4.51).

    With no actuator set: the velocity rows of ``L X G Yᵀ``.  With named actuators: the
    least-squares fit ``f = (Q_vᵀ B_a)⁺ G z`` of the designed modal forces over every modal
    coordinate, zero on the residual modes (Eq. 4.51 with a pseudo-inverse: with fewer actuators
    than modal forces the fit is not exact, see :func:`realisation`); a controlled mode the
    actuators do not reach at all is refused.

    Parameters
    ----------
    basis : ModalBasis
    g : (2N, 2N)
        modal gain matrix G.
    cholesky : (2N, 2N)
        L.
    actuator_dofs : tuple of str
        empty: every DOF.
    dof_names : tuple of str
    columns : (N, m) or None
        each actuator's generalised force per unit force (a thruster's
        ``[d; r × d]``); None: a unit force on each named DOF.

    Returns
    -------
    (N, 2N)
    """
    n = basis.n_dof
    cols = np.flatnonzero(np.any(g != 0, axis=0))
    rows = np.flatnonzero(np.any(g != 0, axis=1))
    if not actuator_dofs:
        xg_v = basis.x[:n, rows] @ g[np.ix_(rows, cols)]  # velocity rows of (X G)[:, C]
        return cholesky[:n, :n] @ xg_v @ basis.y[:, cols].T
    if columns is not None:
        b_a = np.asarray(columns, float)
    else:
        unknown = [d for d in actuator_dofs if d not in dof_names]
        if unknown:
            raise DesignError(
                f"actuator DOF {unknown[0]!r} is not in the model: its DOFs are {', '.join(dof_names)}"
            )
        idx = [dof_names.index(d) for d in actuator_dofs]
        b_a = np.zeros((n, len(idx)))
        b_a[idx, range(len(idx))] = 1.0
    q_v = basis.q[:n]  # modal force of a physical force F: Z = Q_vᵀ F (Eq. 4.11b)
    cc = list(rows)
    controlled = set(int(c) for c in cols)
    for mode in basis.modes:
        own = [r for r in cc if mode.columns.start <= r < mode.columns.stop]
        if not own or not controlled & set(range(mode.columns.start, mode.columns.stop)):
            continue
        whole = float(np.linalg.norm(q_v[:, own]))
        reach = float(np.linalg.norm(q_v[:, own].T @ b_a))
        if whole > 0 and reach <= REACH_TOL * whole:
            best = dof_names[int(np.argmax(np.max(np.abs(q_v[:, own]), axis=1)))]
            raise DesignError(
                f"control mode {mode.label} cannot be reached by control.actuators = {list(actuator_dofs)}: "
                f"their modal force on it is {reach / whole:.1e} of what a force on every DOF gives; add an "
                f"actuator on a DOF it moves (most: {best}) or leave the mode out of control.modes"
            )
    # least squares over every modal coordinate: the designed modal forces on the controlled modes
    # and their partners, zero on the residual modes.  Fitting the designed ones alone leaves the
    # minimum-norm force free to spill into the residual modes (1e7 × ‖G‖ with a force on every DOF
    # of the Chapter 5 model, through the ill-conditioned Q_v); over every coordinate, with a force on
    # every DOF it is Eq. 4.51's velocity-row realisation (spillover 2e-9 × ‖G‖ there too).
    fit = linalg.pinv(q_v.T @ b_a)
    return b_a @ ((fit @ g[:, cols]) @ basis.y[:, cols].T)


def design_imsc(
    basis: ModalBasis,
    a: NDArray,
    cholesky: NDArray,
    requests: list[ModeRequest],
    actuator_dofs: tuple[str, ...] = (),
    dof_names: tuple[str, ...] = (),
    columns: NDArray | None = None,
) -> ImscDesign:
    """The IMSC design (Eqs. 4.28–4.52) for the requested modes.

    Parameters
    ----------
    basis : ModalBasis
    a : (2N, 2N)
        state matrix A.
    cholesky : (2N, 2N)
        L.
    requests : list of ModeRequest
    actuator_dofs : tuple of str
        DOFs carrying actuators; empty means every DOF (Eq. 4.51 on the velocity rows).
    dof_names : tuple of str
        Names of the N DOFs (to resolve ``actuator_dofs``).
    columns : (N, m) or None
        the actuators' generalised forces (:func:`actuator_force_gain`).

    Returns
    -------
    ImscDesign
    """
    n2 = a.shape[0]
    n = n2 // 2
    g, designs = modal_gain_matrix(basis, requests, dof_names)
    x, y = basis.x, basis.y
    # G has non-zero columns only at the controlled modes C (rows: C and the Eq. 4.26b
    # partners).  Every modal closed loop below is Λ + E with E non-zero in the columns C only,
    # so it is block triangular: the residual modes keep their eigenvalues, and the controlled
    # ones are those of the |C| × |C| block.  No 2N × 2N product or eigenproblem is needed.
    cols = [int(c) for c in np.flatnonzero(np.any(g != 0, axis=0))]
    rows = [int(r) for r in np.flatnonzero(np.any(g != 0, axis=1))]
    xg = x[:, rows] @ g[np.ix_(rows, cols)]  # (X G)[:, C]
    resid = float(np.linalg.norm(y[n:].T @ xg[n:]) / max(np.linalg.norm(g), 1e-300))
    force_gain = actuator_force_gain(basis, g, cholesky, actuator_dofs, dof_names, columns)
    applied = np.zeros((n2, len(cols)))
    applied[:n] = force_gain @ x[:, cols]  # K_F X is zero outside C (Yᵀ X = I)
    applied = y.T @ linalg.solve_triangular(cholesky, applied, lower=True)
    modal_applied = np.zeros((n2, n2))
    modal_applied[:, cols] = applied
    err, spill = realisation(basis, g, modal_applied, designs)
    share = {}
    for d in designs:  # the designed modal force's share the applied one carries: ⟨a_r, g_r⟩/‖g_r‖²
        r = slice(d.mode.columns.start, d.mode.columns.stop)
        want = float(np.sum(g[r] ** 2))
        share[d.mode.label] = float(np.sum(modal_applied[r] * g[r])) / want if want > 0 else 1.0
    unrealised = [d.mode for d in designs if share[d.mode.label] <= UNREALISED]
    if unrealised and actuator_dofs:
        m = unrealised[0]
        q_own = np.max(np.abs(basis.q[:n, m.columns.start:m.columns.stop]), axis=1)
        free = [k for k, d in enumerate(dof_names) if d not in actuator_dofs]
        best = (m.dominant_dof if m.dominant_dof and m.dominant_dof not in actuator_dofs else
                dof_names[max(free, key=lambda k: q_own[k])] if free else "another DOF")
        name = f"{m.label} ({m.dominant_dof})" if m.mode_class == "rigid" else m.label
        raise DesignError(
            f"control mode {name} is not realised by control.actuators = {list(actuator_dofs)}: the forces they "
            f"can apply give it {share[m.label]:.1%} of its designed modal force (realisation error "
            f"{err[m.label]:.1%}), shared with the other controlled modes; add an actuator on a DOF it moves (most: "
            f"{best}) or leave the mode out of control.modes")
    lam_cc = basis.lam[np.ix_(cols, cols)]
    block_eigs = lambda e: basis.with_block_eigenvalues(cols, lam_cc + e)  # noqa: E731
    return ImscDesign(
        gain=g,
        modes=designs,
        physical_gain=force_gain,
        applied="actuators" if actuator_dofs else "eq_4_51",
        actuator_dofs=tuple(actuator_dofs) if actuator_dofs else tuple(dof_names),
        closed_loop_design=block_eigs(g[np.ix_(cols, cols)]),                # A + X G Yᵀ
        closed_loop_realised=block_eigs((y[:n].T @ xg[:n])[cols]),          # A + S X G Yᵀ
        closed_loop_applied=block_eigs(applied[cols]),                       # A + L⁻¹[K_F; 0]
        displacement_residual=resid,
        modal_applied_gain=modal_applied,
        realisation_error=err,
        spillover=spill,
    )


def realisation(basis: ModalBasis, g: NDArray, applied: NDArray,
                designs: tuple[ModeDesign, ...]) -> tuple[dict[str, float], dict[str, float]]:
    """How well the forces realise the modal design, mode by mode.

    ``applied = Yᵀ L⁻¹ [K_F X; 0]`` is the modal force each modal coordinate receives from the
    forces actually applied, ``G`` the designed one (Eqs. 4.28–4.32, 4.26b).  For each controlled
    mode and partner the relative error of its rows, ``‖applied_r − G_r‖/‖G_r‖`` (0 when the
    forces realise it exactly); for each residual mode the force it receives although it should
    receive none, ``‖applied_s‖/‖G‖`` (the control spillover that excites it; with an observer it
    is also what observation spillover can feed back).

    Returns
    -------
    (dict, dict)
        by mode label: realisation errors, spillover.
    """
    norm = float(np.linalg.norm(g)) or 1.0
    mine = {d.mode.label for d in designs} | {d.partner.label for d in designs if d.partner is not None}
    err, spill = {}, {}
    for mode in basis.modes:
        r = slice(mode.columns.start, mode.columns.stop)
        if mode.label in mine:
            want = float(np.linalg.norm(g[r]))
            got = float(np.linalg.norm(applied[r] - g[r]))
            err[mode.label] = got / want if want > 0 else got / norm
        else:
            spill[mode.label] = float(np.linalg.norm(applied[r])) / norm
    return err, spill
