r"""Hand the design on: the plant and the controller as named LTI systems (issue 14).

Everything is in physical signals, so that the systems close on each other (and on a simulator's
plant) without any of this package's coordinates:

* **plant** (continuous): the design model of Eq. (2.37) in the physical state
  ``x* = [u̇; u]`` (Eq. 2.39): ``ẋ* = 𝓜⁻¹(−𝒦 x* + [F_c + F_e; 0])``; inputs the control force on
  every DOF and the wave force on every rigid DOF; outputs the sensors' velocities, then every
  DOF's displacement.  ``plant_discrete`` is its exact zero-order hold at T (Eq. 4.65).
* **controller** (discrete, at T): the modal observer of Eq. (4.64) and the IMSC gains as one
  system, ``ẑ(k+1) = (Φ* − Γ*μC*) ẑ + Γ*μ w + Γ* Q_vᵀ F̂_e``, ``F = K_F X ẑ``; inputs the measured
  velocities w and the force estimates F̂_e (the wave force on each rigid DOF), outputs the
  control force on every DOF.  It is the controller `semisub run` simulates, matrix for matrix.
* **controller_continuous**: the same observer and gains in continuous time (Eq. 4.53 with the
  applied forces); closed on the continuous plant it has exactly the design's controlled
  closed-loop and observer eigenvalues (Eq. 4.60), which are stored in the gains.
* **gains**: each controlled mode's weight, Riccati solution, gain block and closed-loop
  eigenvalue (Eqs. 4.33–4.49), and the observer's eigenvalues.
* **radiation**: the truth plant's state-space radiation memory per DOF pair, in the layout of
  WEC-Sim's BEMIO (``ss_A[i, j]``, ``ss_B``, ``ss_C``, ``ss_D``, order ``ss_O``), with M∞.

The reference eigenvalues of the discrete closed loop that `semisub run` simulates are stored
with them, so that a user can check the exported pieces close to the same loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from .conventions import dof_unit, force_unit, velocity_unit
from .design import SegmentDesign
from .dynamics.eom import unmoored_dofs
from .dynamics.lti import zoh


@dataclass(frozen=True)
class NamedSystem:
    """``ẋ = Ax + Bu`` (``dt`` None) or ``x(k+1) = Ax + Bu`` (``dt`` [s]), ``y = Cx + Du``, every
    signal named and with its unit."""

    name: str
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    d: NDArray[np.float64]
    dt: float | None
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    state_units: tuple[str, ...]
    input_units: tuple[str, ...]
    output_units: tuple[str, ...]
    description: str = ""

    def to_control(self):
        """A python-control ``StateSpace`` with the same signal names (``control.feedback``,
        ``control.interconnect`` work on it directly)."""
        import control

        args = (self.a, self.b, self.c, self.d) + (() if self.dt is None else (self.dt,))
        return control.ss(*args, inputs=list(self.inputs), outputs=list(self.outputs), states=list(self.states),
                          name=self.name)

    def as_dict(self) -> dict[str, Any]:
        """Plain arrays and lists (the layout of the .mat and .json files)."""
        return {"A": self.a, "B": self.b, "C": self.c, "D": self.d, "dt": 0.0 if self.dt is None else self.dt,
                "states": list(self.states), "inputs": list(self.inputs), "outputs": list(self.outputs),
                "state_units": list(self.state_units), "input_units": list(self.input_units),
                "output_units": list(self.output_units), "description": self.description}


@dataclass(frozen=True)
class LoopStability:
    """:meth:`Export.stability`.

    Attributes
    ----------
    stable : bool
        no eigenvalue grows: Re(s) < 1e-6 (|z| < 1 + 1e-6) apart from the integrators.
    asymptotic : bool
        every eigenvalue but the integrators decays (margin > 0, none neutral).
    margin : float [1/s]
        −max Re(s) (−log max|z| / T) over the eigenvalues but the integrators; 0
        when the least stable is neutral (within 1e-6 of the boundary: its sign is round-off).
    integrators : int
        eigenvalues at s = 0 from the unmoored DOFs and their estimates.
    neutral : int
        eigenvalues on the stability boundary within 1e-6 (undamped, uncontrolled modes).
    unmoored : tuple of str
        the DOFs nothing restores.
    """

    stable: bool
    asymptotic: bool
    margin: float
    integrators: int
    neutral: int
    unmoored: tuple[str, ...]


TOL = 1e-6
"""How close to the stability boundary an eigenvalue counts as on it (|z| − 1, or Re(s) in 1/s)."""


@dataclass(frozen=True)
class Export:
    """Everything :func:`export_design` hands on."""

    plant: NamedSystem
    plant_discrete: NamedSystem
    controller: NamedSystem
    controller_continuous: NamedSystem
    gains: dict[str, Any]
    closed_loop_eigenvalues: NDArray[np.complex128]
    time_step: float
    radiation: dict[str, Any] | None = None
    attrs: dict[str, Any] = field(default_factory=dict)
    controller_commands: NamedSystem | None = None
    """The controller with each actuator's command as output (thrusters, a damper's stroke actuator,
    forces on DOFs): ``u = B⁺ F``, the allocation ``B`` (generalised force per newton) in ``gains``."""

    def systems(self) -> dict[str, NamedSystem]:
        """The named systems by name."""
        out = (self.plant, self.plant_discrete, self.controller, self.controller_continuous, self.controller_commands)
        return {s.name: s for s in out if s is not None}

    def to_control(self) -> dict[str, Any]:
        """python-control ``StateSpace`` objects of the plant and the controller (continuous and discrete).

        The controller's output **is** the control force, added to the plant's input ``control
        force <dof>``: the loop is closed with positive feedback, ``control.feedback(P, K, sign=+1)``
        on the measured-velocity and control-force channels (python-control's default ``sign=-1``
        reverses every gain and gives an unstable loop), or by signal names with :meth:`closed_loop`.
        """
        return {k: s.to_control() for k, s in self.systems().items()}

    def closed_loop(self, discrete: bool = True):
        """The plant and the controller joined by their signal names with ``control.interconnect``
        (positive feedback: the controller's output is the force itself).

        Inputs: the wave force on each rigid DOF and the controller's ``estimated wave force``
        inputs (the dissertation's observer takes an estimate of the wave force, Eq. 4.53; connect
        them to the wave force, or to your estimator, or leave them at zero); outputs: every DOF's
        displacement, the measured velocities and the control forces.  Nothing is left unconnected,
        so python-control warns of nothing.

        Parameters
        ----------
        discrete : bool
            the discrete plant and controller at ``time_step`` (True) or the continuous pair.

        Returns
        -------
        control.StateSpace
        """
        import control

        sys_ = self.to_control()
        plant, ctrl = (sys_["plant_discrete"], sys_["controller"]) if discrete else \
            (sys_["plant"], sys_["controller_continuous"])
        inputs = [i for i in plant.input_labels if i.startswith("wave force")] + \
                 [i for i in ctrl.input_labels if i.startswith("estimated wave force")]
        outputs = ([o for o in plant.output_labels if o.endswith("displacement")]
                   + [o for o in plant.output_labels if o.startswith("measured")] + list(ctrl.output_labels))
        return control.interconnect([plant, ctrl], inplist=inputs, outlist=outputs, inputs=inputs,
                                    outputs=outputs, name="closed loop")

    def stability(self, loop=None) -> "LoopStability":
        """Whether the loop (default: :meth:`closed_loop`) is stable, with the unmoored DOFs said.

        An unmoored DOF (no hydrostatic or mooring stiffness, ``unmoored`` in ``attrs``) has no
        restoring force: its displacement integrates its velocity, and velocity sensors cannot
        correct the observer's estimate of it, so the loop has an eigenvalue at z = 1 (s = 0) for
        the DOF and one for its estimate, whatever the controller does.  The pair is defective, so
        rounding moves it by about √ε ≈ 1e-8 either way, and a naive ``max |z| < 1`` says
        "unstable".  The check here sets those (at most two per unmoored DOF, within 1e-6 of
        z = 1) apart and judges the rest; an undamped mode that no actuator damps (the Chapter 5
        beam has no structural damping) stays on the unit circle and is counted as ``neutral``.
        """
        loop = self.closed_loop() if loop is None else loop
        dt = loop.dt if loop.dt not in (None, 0, True) else None
        ev = np.linalg.eigvals(np.asarray(loop.A))
        unmoored = self.unmoored
        k = 2 * len(unmoored)
        at_rest = np.abs(ev - 1) if dt else np.abs(ev)
        integrators = [i for i in np.argsort(at_rest)[:k] if at_rest[i] < TOL]
        rest = np.delete(ev, integrators)
        rate = np.log(np.abs(rest)) / dt if dt else rest.real  # Re(s) of each eigenvalue
        margin = -float(np.max(rate)) if rest.size else np.inf
        neutral = int(np.count_nonzero(np.abs(rate * (dt or 1.0)) < TOL))
        if abs(margin) * (dt or 1.0) < TOL:
            margin = 0.0  # on the boundary (a neutral mode): its round-off is no margin either way
        return LoopStability(margin > -TOL / (dt or 1.0), margin > 0 and neutral == 0, margin, len(integrators),
                             neutral, unmoored)

    @property
    def unmoored(self) -> tuple[str, ...]:
        """The DOFs nothing restores (``attrs["unmoored"]``, comma-separated)."""
        return tuple(x for x in str(self.attrs.get("unmoored", "")).split(",") if x)


def _plant(design: SegmentDesign) -> NamedSystem:
    m = design.model
    eom = m.eom
    names = eom.dof_names
    n, nr = eom.n_dof, eom.n_rigid
    ss = m.state_space
    a = ss.to_physical(ss.a @ ss.cholesky.T)  # L⁻ᵀ A Lᵀ
    minv = linalg.inv(eom.mass)
    b_f = np.vstack([minv, np.zeros((n, n))])
    b = np.hstack([b_f, b_f[:, :nr]])
    sensors = design.observer.sensors
    c = np.vstack([np.eye(2 * n)[[names.index(s) for s in sensors]], np.eye(2 * n)[n:]])
    d = np.zeros((c.shape[0], b.shape[1]))
    states = tuple(f"{dof} velocity" for dof in names) + tuple(f"{dof} displacement" for dof in names)
    s_units = tuple(velocity_unit(dof) for dof in names) + tuple(dof_unit(dof) for dof in names)
    inputs = tuple(f"control force {dof}" for dof in names) + tuple(f"wave force {dof}" for dof in names[:nr])
    i_units = tuple(force_unit(dof) for dof in names) + tuple(force_unit(dof) for dof in names[:nr])
    outputs = tuple(f"measured {s} velocity" for s in sensors) + tuple(f"{dof} displacement" for dof in names)
    o_units = tuple(velocity_unit(s) for s in sensors) + tuple(dof_unit(dof) for dof in names)
    return NamedSystem("plant", a, b, c, d, None, states, inputs, outputs, s_units, i_units, o_units,
                       f"design model of segment {m.segment} at Ω = {m.omega:.6g} rad/s (Eq. 2.37), physical "
                       "state [u̇; u]; outputs: measured velocities (noise-free), displacements")


def _controller_signals(design: SegmentDesign):
    """States, inputs and outputs (with units) of the controller, continuous or discrete."""
    m = design.model
    names, nr = m.eom.dof_names, m.eom.n_rigid
    sensors = design.observer.sensors
    states = tuple(f"z{k + 1} ({mode.label})" for mode in m.basis.modes for k in range(mode.columns.start, mode.columns.stop))
    inputs = tuple(f"measured {s} velocity" for s in sensors) + tuple(f"estimated wave force {dof}" for dof in names[:nr])
    i_units = tuple(velocity_unit(s) for s in sensors) + tuple(force_unit(dof) for dof in names[:nr])
    outputs = tuple(f"control force {dof}" for dof in names)
    o_units = tuple(force_unit(dof) for dof in names)
    return states, inputs, outputs, ("modal",) * len(states), i_units, o_units


def _controller(design: SegmentDesign, dt: float, integrator: str) -> NamedSystem:
    m = design.model
    k = design.controller(dt, integrator)
    keep = len(design.observer.sensors) + m.eom.n_rigid  # the measurements, the wave force on the rigid DOFs
    return NamedSystem("controller", k.a, k.b[:, :keep], k.c, k.d[:, :keep], dt, *_controller_signals(design),
                       f"modal observer (Eq. 4.64, {integrator}) and IMSC gains (Eq. 4.51) at T = {dt} s; "
                       "the measurement of step k acts from step k + 1")


def _allocation(design: SegmentDesign) -> tuple[tuple, NDArray]:
    """The actuators the forces go through and their columns ``B`` (N × m): generalised force on the
    model's DOFs per newton of each (:func:`semisub.design.actuator_set`)."""
    from .design import actuator_set
    from .simulate.devices import input_matrix

    acts = actuator_set(design.model)
    return acts, input_matrix(acts, design.model.eom.n_dof)


def _controller_commands(ctrl: NamedSystem, acts: tuple, b: NDArray) -> NamedSystem:
    """``ctrl`` with the actuators' commands ``u = B⁺ F`` as outputs (the IMSC's forces lie in B's
    range, so ``B u = F`` exactly)."""
    p = np.linalg.pinv(b)
    names = tuple(f"command {a.name}" for a in acts)
    units = tuple(force_unit(a.name) if a.kind == "force" else "N" for a in acts)
    return NamedSystem("controller_commands", ctrl.a, ctrl.b, p @ ctrl.c, p @ ctrl.d, ctrl.dt, ctrl.states, ctrl.inputs,
                       names, ctrl.state_units, ctrl.input_units, units,
                       ctrl.description + "; outputs: each actuator's command u = B⁺ F (gains.allocation: B, the "
                       "generalised force per newton of each)")


def _controller_continuous(design: SegmentDesign) -> NamedSystem:
    """Eq. (4.53) with the applied forces: ``dẑ/dt = (Λ + Q_vᵀK_F X − μC*)ẑ + μ w + Q_vᵀ F̂_e``,
    ``F = K_F X ẑ``.  Closed on the continuous plant, its eigenvalues are the design's controlled
    closed loop (Λ + G_a) and observer (Λ − μC*) eigenvalues: the separation of Eq. (4.60)."""
    m = design.model
    n, nr = m.eom.n_dof, m.eom.n_rigid
    basis, obs = m.basis, design.observer
    q_v = basis.q[:n]
    force_z = design.imsc.physical_gain @ basis.x
    a = basis.lam + q_v.T @ force_z - obs.mu @ obs.c_star
    b = np.hstack([obs.mu, q_v.T[:, :nr]])
    return NamedSystem("controller_continuous", a, b, force_z, np.zeros((n, b.shape[1])), None,
                       *_controller_signals(design),
                       "modal observer (Eq. 4.53) and IMSC gains (Eq. 4.51), continuous: closed on `plant` its "
                       "eigenvalues are the design's closed-loop and observer eigenvalues (Eq. 4.60)")


def _gains(design: SegmentDesign) -> dict[str, Any]:
    rows = []
    for d in design.imsc.modes:
        rows.append({"mode": d.mode.label, "kind": d.mode.kind,
                     "open_loop": [d.mode.eigenvalue.real, d.mode.eigenvalue.imag],
                     "closed_loop": [d.closed_loop.real, d.closed_loop.imag], "weight": d.weight,
                     "riccati": np.asarray(d.riccati).tolist(), "gain": np.asarray(d.gain).tolist(),
                     "partner": d.partner.label if d.partner is not None else None,
                     "partner_ratio": d.partner_ratio})
    ev = design.observer.observer_eigenvalues
    cl = design.imsc.closed_loop_applied
    return {"modes": rows, "observer_eigenvalues": [[float(z.real), float(z.imag)] for z in ev],
            "closed_loop_eigenvalues": [[float(z.real), float(z.imag)] for z in cl],
            "observer_gain": design.observer.mu.tolist(), "physical_gain": design.imsc.physical_gain.tolist(),
            "actuators": list(design.imsc.actuator_dofs), "sensors": list(design.observer.sensors)}


def radiation_bemio(truth) -> dict[str, Any]:
    """The truth plant's radiation memory per DOF pair in BEMIO's layout (arrays padded to the
    largest order): ``ss_A (nr, nr, o, o)``, ``ss_B (nr, nr, o)``, ``ss_C (nr, nr, o)``,
    ``ss_D (nr, nr)``, ``ss_O (nr, nr)`` and ``M_inf (nr, nr)``; F_rad,i = −Σ_j C_ij ξ_ij,
    ξ̇_ij = A_ij ξ_ij + B_ij u̇_j."""
    rad = truth.radiation
    nr = truth.n_rigid
    pairs = rad.pairs
    o = max((p[2].shape[0] for p in pairs), default=0)
    ss_a = np.zeros((nr, nr, o, o))
    ss_b = np.zeros((nr, nr, o))
    ss_c = np.zeros((nr, nr, o))
    ss_o = np.zeros((nr, nr), int)
    for i, j, a_, b_, c_ in pairs:
        k = a_.shape[0]
        ss_a[i, j, :k, :k] = a_
        ss_b[i, j, :k] = b_[:, 0]
        ss_c[i, j, :k] = c_[0]
        ss_o[i, j] = k
    return {"ss_A": ss_a, "ss_B": ss_b, "ss_C": ss_c, "ss_D": np.zeros((nr, nr)), "ss_O": ss_o,
            "M_inf": rad.m_inf, "dofs": list(truth.dof_names[:nr]),
            "r2_kernel": rad.r2_kernel, "r2_damping": rad.r2_damping}


def export_design(design: SegmentDesign, dt: float, integrator: str = "exact", truth=None) -> Export:
    """The plant, its discretisation, the controller, the gains and (with ``truth``) the
    radiation memory of ``design`` (module docstring).

    Parameters
    ----------
    design : SegmentDesign
    dt : float [s]
        sampling interval of the controller and the discrete plant.
    integrator : {"exact", "euler"}
        the observer's transition (Eq. 4.64).
    truth : TruthPlant or None
        the Cummins plant whose radiation memory is exported.

    Returns
    -------
    Export
    """
    plant = _plant(design)
    phi, gam = zoh(plant.a, dt)
    pd = NamedSystem("plant_discrete", phi, gam @ plant.b, plant.c, plant.d, dt, plant.states, plant.inputs,
                     plant.outputs, plant.state_units, plant.input_units, plant.output_units,
                     plant.description + f"; zero-order hold at T = {dt} s (Eq. 4.65)")
    ctrl = _controller(design, dt, integrator)
    ref = np.sort_complex(linalg.eigvals(design.closed_loop(dt, integrator).a))
    m = design.model
    acts, b = _allocation(design)
    gains = _gains(design)
    gains["allocation"] = {"actuators": [a.name for a in acts], "kinds": [a.kind for a in acts],
                           "dofs": list(m.eom.dof_names), "columns": b.tolist(),
                           "description": "B[dof][actuator]: generalised force on each DOF per newton of each "
                                          "actuator; the control force F = B u"}
    return Export(plant, pd, ctrl, _controller_continuous(design), gains, ref, float(dt),
                  radiation_bemio(truth) if truth is not None else None,
                  {"segment": m.segment, "omega_rad_per_s": m.omega, "integrator": integrator,
                   "unmoored": ",".join(_unmoored(design))},  # a string: NetCDF and MATLAB attributes
                  _controller_commands(ctrl, acts, b))


def _unmoored(design: SegmentDesign) -> tuple[str, ...]:
    """The rigid DOFs nothing restores (:func:`unmoored_dofs`)."""
    eom = design.model.eom
    return tuple(eom.dof_names[j] for j in unmoored_dofs(eom.stiffness, eom.n_rigid))
