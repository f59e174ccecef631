"""Controller and observer design of one segment (Sections 4.3–4.4): the one entry point.

:func:`design_segment` is what ``semisub design``, ``semisub run`` and the library call alike:
the model carries its :class:`~semisub.settings.CaseSettings`, and the measurement-noise level
the observer is weighted with is computed from the same scenario the run simulates, so the
design is the same bit for bit whichever way it is asked for.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .control import ImscDesign, design_imsc
from .control.imsc import ModeRequest
from .control.multisegment import SegmentController
from .errors import DesignError, SemisubError, keyed
from .modal import Mode
from .observer import ObserverDesign, ObserverOptions, design_observer
from .pipeline import SegmentModel
from .settings import dof_name_problems
from .simulate import DiscreteSystem, closed_loop_system, observer_transition


@dataclass(frozen=True)
class SegmentDesign:
    """A segment's plant model with its IMSC gains and modal observer.

    Attributes
    ----------
    model : SegmentModel
    imsc : ImscDesign
    observer : ObserverDesign
    noise_rms : (ℓ,) [sensor units]
        the measurement-noise RMS the design assumed.
    """

    model: SegmentModel
    imsc: ImscDesign
    observer: ObserverDesign
    noise_rms: NDArray[np.float64]

    @property
    def observer_gain_model(self) -> np.ndarray:
        """The modal control the observer assumes (G_a or G, ``ObserverSettings.control_model``)."""
        if self.model.settings.observer.control_model == "applied":
            return self.imsc.modal_applied_gain
        return self.imsc.gain

    @property
    def controlled_modes(self) -> list[Mode]:
        """Modes with a designed gain (not the dependent partners)."""
        return [d.mode for d in self.imsc.modes]

    @property
    def fast_eigenvalues(self) -> list[complex]:
        """Controlled closed-loop and observer target eigenvalues (for the sampling check)."""
        ctrl = [d.closed_loop for d in self.imsc.modes]
        obs = list(self.observer.targets) if self.observer.targets is not None else []
        return ctrl + obs

    def observer_transition(self, dt: float, integrator: str = "exact") -> tuple[NDArray, NDArray]:
        """``(Φ*, Γ*)`` of Eq. (4.64) (:func:`semisub.simulate.observer_transition`)."""
        with keyed(time_step="simulation.time_step"):
            return observer_transition(self.model.basis, self.observer_gain_model, self.imsc.gain, dt, integrator)

    def segment_controller(self, dt: float, integrator: str = "exact") -> SegmentController:
        """This segment's observer and gains as one piece of the whole-sea controller."""
        return SegmentController(self.model.segment, self.observer_transition(dt, integrator),
                                 self.observer.mu, self.observer.c_star,
                                 self.imsc.physical_gain @ self.model.basis.x, self.observer.sensors)

    def controller(self, dt: float, integrator: str = "exact") -> DiscreteSystem:
        """The modal observer and IMSC forces as one discrete controller (Eqs. 4.58, 4.64):
        ``ẑ(k+1) = (Φ* − Γ*μC*) ẑ + Γ*μ w + Γ* Q_vᵀ F_e``, ``F_c = K_F X ẑ``; inputs ``[w; F_e]``
        (the measured velocities, the force the observer is told of on every DOF), output the
        commanded force on the model's DOFs.  What `semisub run` steps and `semisub export` hands on."""
        sc = self.segment_controller(dt, integrator)
        phi, gam = sc.transition
        n = self.model.eom.n_dof
        b = np.hstack([gam @ sc.mu, gam @ self.model.basis.q[:n].T])
        return DiscreteSystem(phi - gam @ sc.mu @ sc.c_star, b, sc.force_gain, np.zeros((n, b.shape[1])), dt)

    def closed_loop(self, dt: float, integrator: str = "exact") -> DiscreteSystem:
        """The discrete plant + observer + IMSC loop (:func:`semisub.simulate.closed_loop_system`)."""
        return closed_loop_system(
            self.model.basis, g_applied=self.imsc.modal_applied_gain, force_gain=self.imsc.physical_gain,
            mu=self.observer.mu, c_star=self.observer.c_star,
            transition=self.observer_transition(dt, integrator), dt=dt)


def _mode(model: SegmentModel, label: str) -> Mode:
    return model.basis.find(label)


_LABEL = r"(\w+(?: \d+)?)"
_PREFIXES = ((re.compile(rf"^control mode {_LABEL}: (\w+)"), r"control.modes[\1].\2"),
             (re.compile(rf"^control mode {_LABEL}: "), r"control.modes[\1]: "),
             (re.compile(rf"^observer target {_LABEL}: (\w+)"), r"observer.targets[\1].\2"),
             (re.compile(rf"^observer target {_LABEL}: "), r"observer.targets[\1]: "))


def _as_key(message: str) -> str:
    """A numerics message about a mode setting, with the configuration key in front."""
    for pattern, repl in _PREFIXES:
        new = pattern.sub(repl, message, count=1)
        if new != message:
            return new
    return message


@dataclass(frozen=True)
class ResolvedCase:
    """What the case's settings mean for one model, once checked: the sensors, and each
    observer target as an absolute eigenvalue by mode index."""

    sensors: tuple[str, ...]
    targets: dict[int, complex]


def _mode_list(model: SegmentModel) -> str:
    counts: dict[str, int] = {}
    for m in model.basis.modes:
        counts[m.mode_class] = counts.get(m.mode_class, 0) + 1
    return ", ".join(f"{c} 1–{k}" if k > 1 else f"{c} 1" for c, k in counts.items())


def _resolve_target(t, m: Mode, named: tuple, observed: set, targets: dict, problems: list) -> None:
    """One observer target into ``targets`` (by mode index), or its problem into ``problems``."""
    if named and m.index not in observed:
        problems.append(f"observer.targets names {t.label!r}, which is not observed: observer.observed is "
                        f"{', '.join(named)} (or leave it empty: the controlled and targeted modes)")
        return
    try:
        targets[m.index] = t.resolve(m)
    except SemisubError as exc:
        problems.append(_as_key(str(exc)))


def resolve_case(model: SegmentModel) -> ResolvedCase:
    """Check every mode, sensor and actuator the settings name against the model, at once.

    Labels that do not exist, settings that do not fit the mode's kind, infeasible targets
    (with the open-loop value and the feasible range), unknown DOFs and duplicates are all
    collected and refused in one :class:`~semisub.errors.DesignError`, so that one attempt
    shows every inconsistency.  Observed modes default to the controlled ones, their Eq.
    (4.26b) partners and every mode given an observer target.

    Returns
    -------
    ResolvedCase
    """
    from .control.imsc import resolve_request

    st = model.settings
    names = model.eom.dof_names
    problems: list[str] = []
    missing = f"this model has {_mode_list(model)}"

    def find(label: str, key: str) -> Mode | None:
        try:
            return _mode(model, label)
        except SemisubError:
            problems.append(f"{key} names {label!r}, which does not exist: {missing}")
            return None

    def unique(items, key: str):
        """(item, mode) for each item whose label names a mode, each mode once."""
        seen: dict[int, str] = {}
        for item in items:
            m = find(item.label, key)
            if m is None:
                continue
            if m.index in seen:
                problems.append(f"{key} lists {m.label} twice ({seen[m.index]!r}, {item.label!r})")
                continue
            seen[m.index] = item.label
            yield item, m

    for r, m in unique(st.control.requests, "control.modes"):
        try:
            resolve_request(m, r, quiet=True)  # checked here; a carried target's warning comes with the design
        except SemisubError as exc:
            problems.append(_as_key(str(exc)))
    thrusters = tuple(t.name for t in st.control.thrusters)
    for key, dofs, have in (("control.actuators", st.control.actuators, names + thrusters),
                            ("observer.sensors", st.observer.sensors, names)):
        problems += dof_name_problems(key, dofs, have)
    observed = {m.index for m in (find(label, "observer.observed") for label in st.observer.observed) if m}
    targets: dict[int, complex] = {}
    for t, m in unique(st.observer.targets, "observer.targets"):
        _resolve_target(t, m, st.observer.observed, observed, targets, problems)
    if problems:
        raise DesignError("; ".join(problems))
    return ResolvedCase(tuple(st.observer.sensors or names), targets)


def _observed_modes(model: SegmentModel, imsc: ImscDesign, case: ResolvedCase) -> list[Mode]:
    """The configured observed modes, or the controlled modes, their partners and the targeted modes."""
    if model.settings.observer.observed:
        return [_mode(model, lab) for lab in model.settings.observer.observed]
    seen: dict[int, Mode] = {}
    for d in imsc.modes:
        seen[d.mode.index] = d.mode
        if d.partner is not None:
            seen[d.partner.index] = d.partner
    for index in case.targets:
        seen[index] = model.basis.modes[index]
    return [seen[k] for k in sorted(seen)]


def _kalman_noise(model: SegmentModel, noise_rms: NDArray | None, n_sensors: int) -> tuple[NDArray, NDArray]:
    """Modal process noise W and measurement noise V of the Kalman observer.

    Force noise on the platform DOFs (where the waves act), scaled by (|D_j| h)²; measurement
    noise of the sensors' RMS, as a discrete-time intensity over T.
    """
    oc = model.settings.observer
    n = model.eom.n_dof
    q_v = model.basis.q[:n]
    w_phys = np.zeros((n, n))
    nr = model.eom.n_rigid
    amp = np.abs(model.eom.excitation[:nr]) * model.amplitude
    amp = np.where(amp > 0, amp, max(amp.max(), 1.0))
    w_phys[:nr, :nr] = np.diag(oc.process_noise_intensity * amp**2)
    rms = np.ones(n_sensors) if noise_rms is None else np.asarray(noise_rms, float)
    dt = model.settings.simulation.time_step
    v = np.diag(np.maximum(rms, 1e-12 * max(rms.max(), 1e-30)) ** 2 * dt)
    return q_v.T @ w_phys @ q_v, v


def actuators_of(model: SegmentModel) -> tuple[str, ...]:
    """The actuated DOFs: ``control.actuators``, or with none named every DOF (Eq. 4.51's velocity
    rows, ``()``), except that a mass damper stays passive unless its stroke is named: with dampers
    on the model the default is every DOF but their strokes (fitted in least squares)."""
    named = tuple(model.settings.control.actuators)
    if named or not model.beam.dampers:
        return named
    strokes = {d.name for d in model.beam.dampers}
    return tuple(d for d in model.eom.dof_names if d not in strokes)


def actuator_set(model: SegmentModel) -> tuple:
    """The actuators (:class:`semisub.simulate.devices.Actuator`) of :func:`actuators_of`, in order:
    a force on a DOF (ideal), a mass damper's stroke (its force limit), a thruster (its column on
    the platform's DOFs, bandwidth and limits); each with ``control.dead_time`` (a thruster's
    own added)."""
    from .simulate.devices import Actuator, thruster_column

    from .conventions import RIGID_DOFS

    ctl = model.settings.control
    names = model.eom.dof_names
    thrusters = {t.name: t for t in ctl.thrusters}
    dampers = {d.name: d for d in model.beam.dampers}
    acting = actuators_of(model) or names
    out = []
    for name in acting:
        if name in thrusters:
            t = thrusters[name]
            with keyed(**{f"thruster {name}": f"control.thrusters {name}"}):
                col = thruster_column(name, t.position, t.direction, names)
            full = thruster_column(name, t.position, t.direction, RIGID_DOFS)
            lost = [d for d, v in zip(RIGID_DOFS, full) if abs(v) > 1e-12 * max(1.0, np.abs(full).max())
                    and d not in names]
            if lost:
                logging.getLogger(__name__).warning("thruster %s also pushes on %s, which the model does not keep (platform.dofs): that part "
                            "of its force is left out", name, ", ".join(lost))
            out.append(Actuator(name, col, "thruster", t.bandwidth, ctl.dead_time + t.dead_time, t.force_limit,
                                t.rate_limit))
            continue
        col = np.zeros(len(names))
        col[names.index(name)] = 1.0
        d = dampers.get(name)
        out.append(Actuator(name, col, "mass_damper" if d else "force", None, ctl.dead_time,
                            d.force_limit if d else None))
    idle = [d.name for d in model.beam.dampers if d.force_limit is not None and d.name not in acting]
    if idle:
        logging.getLogger(__name__).warning("mass damper %s has a force_limit but is passive (its stroke is not in control.actuators): the "
                    "limit is not used", ", ".join(idle))
    return tuple(out)


POOR_REALISATION = 0.25
"""A controlled mode realised with a misfit above this share of its designed modal force is said."""

MAX_DELAY_STATES = 200
"""Most delay-line states the actuators' dead times may add to a loop (⌈τ/T⌉ per actuator, summed):
beyond it the exact steady-state statistics lose accuracy (a 520-state loop gave negative
variances) and cost minutes per loop."""


def check_dead_times(actuators: tuple, dt: float, key: str = "evaluation.time_step") -> None:
    """Refuse dead times whose delay lines exceed :data:`MAX_DELAY_STATES`; say when one is rounded
    up to whole samples of ``dt``."""
    total = sum(a.delay_samples(dt) for a in actuators)
    if total > MAX_DELAY_STATES:
        worst = max(actuators, key=lambda a: a.delay_samples(dt))
        raise DesignError(
            f"control.dead_time = {worst.dead_time:g} s is not allowed here: ⌈τ/T⌉ = {worst.delay_samples(dt)} samples "
            f"of {key} = {dt:g} s on {sum(1 for a in actuators if a.dead_time > 0)} actuator(s) is {total} delay "
            f"states, more than {MAX_DELAY_STATES}: shorten it, name fewer actuators in control.actuators, or lengthen "
            f"{key}")
    rounded = sorted({(a.dead_time, a.delay_samples(dt) * dt) for a in actuators
                      if a.dead_time > 0 and abs(a.delay_samples(dt) * dt - a.dead_time) > 1e-9})
    for tau, real in rounded:
        logging.getLogger(__name__).info("a dead time of %g s is realised as %g s (whole samples of %s = %g s)", tau, real, key, dt)


def design_gains(model: SegmentModel, scale: float = 1.0, *, checked: bool = False,
                 base: ImscDesign | None = None) -> ImscDesign:
    """The IMSC gains alone (Eqs. 4.28–4.52) for ``model``'s controlled modes.

    Parameters
    ----------
    model : SegmentModel
    scale : float
        every mode's weight (R* or R22) multiplied by it: the one effort scalar of a
        trade-off sweep (> 1: less effort).  1 keeps the settings as they are.
    checked : bool
        the settings were already checked by :func:`resolve_case`.
    base : ImscDesign or None
        the unscaled design, if already computed (its weights are scaled).

    Returns
    -------
    ImscDesign
    """
    st = model.settings
    if not checked:
        resolve_case(model)
    requests = list(st.control.requests)
    if scale != 1.0:
        base = base if base is not None else design_gains(model, checked=True)
        requests = [ModeRequest.of(d.mode.label, weight=d.weight * scale) for d in base.modes]
    ss = model.state_space
    with keyed(**{"actuator DOF": "control.actuators: DOF"}):
        names = actuators_of(model)
        columns = None
        if model.settings.control.thrusters and names:
            from .simulate.devices import input_matrix
            columns = input_matrix(actuator_set(model), model.eom.n_dof)
        return design_imsc(model.basis, ss.a, ss.cholesky, requests, names, model.eom.dof_names, columns)


def _say_poor_realisation(model: SegmentModel, imsc) -> None:
    """One warning where the forces realise a mode's designed modal force (Eq. 4.51) only with a misfit
    beyond :data:`POOR_REALISATION`."""
    poor = {d.mode.label: imsc.realisation_error.get(d.mode.label, 0.0) for d in imsc.modes}
    poor = {k: v for k, v in poor.items() if v > POOR_REALISATION}
    if poor:
        logging.getLogger(__name__).warning(
            "segment %d: the forces (%s) realise %s only with a misfit of %s of the designed modal force (Eq. 4.51): "
            "their closed loop is the realised one `semisub design` tabulates, not the design's", model.segment,
            "every DOF's velocity row" if imsc.applied == "eq_4_51" else ", ".join(imsc.actuator_dofs),
            ", ".join(poor), ", ".join(f"{100 * v:.1f} %" for v in poor.values()))


def _say_blind_modes(imsc, obs) -> None:
    """One warning for the controlled modes the observer gives no measurement gain."""
    blind = [d.mode.label for d in imsc.modes
             if not np.any(obs.mu[d.mode.columns.start : d.mode.columns.stop])]
    if blind:
        logging.getLogger(__name__).warning(
            "observer: %s %s controlled but %s no measurement gain (no observer.targets entry): %s "
            "estimate follows the model and the wave-force estimate only, so where none is given "
            "(evaluate's and sweep's truth plant) %s control is zero; give %s observer target",
            ", ".join(blind), "is" if len(blind) == 1 else "are", "has" if len(blind) == 1 else "have",
            "its" if len(blind) == 1 else "their", "its" if len(blind) == 1 else "their",
            "it an" if len(blind) == 1 else "them")


ONE_THREAD_STATES = 2000
"""Up to this many states the design runs on one BLAS thread: its steps are many small products,
eigen-solves and Lyapunov equations, which a second thread only slows by its wake-ups (804 states:
0.25 s on two threads, 0.15 s on one; 1604: 1.04 and 1.02 s; ``benchmarks/bench_design.py``)."""


def design_segment(model: SegmentModel, noise_rms: NDArray | None = None,
                   signal_rms: NDArray | None = None) -> SegmentDesign:
    """IMSC gains (Eqs. 4.28–4.52) and the modal observer (Eqs. 4.53–4.60) for ``model``
    (:func:`_design_segment`, on one BLAS thread up to :data:`ONE_THREAD_STATES` states).

    Parameters
    ----------
    model : SegmentModel
    noise_rms : (ℓ,) or None
        Measurement-noise RMS per sensor (:func:`_design_segment`).
    signal_rms : (ℓ,) or None
        Each sensor's noise-free signal RMS (:func:`_design_segment`).

    Returns
    -------
    SegmentDesign
    """
    from contextlib import nullcontext

    from threadpoolctl import threadpool_limits

    small = model.state_space.a.shape[0] <= ONE_THREAD_STATES
    with threadpool_limits(limits=1) if small else nullcontext():
        return _design_segment(model, noise_rms, signal_rms)


def _design_segment(model: SegmentModel, noise_rms: NDArray | None = None,
                    signal_rms: NDArray | None = None) -> SegmentDesign:
    """IMSC gains (Eqs. 4.28–4.52) and the modal observer (Eqs. 4.53–4.60) for ``model``.

    Parameters
    ----------
    model : SegmentModel
    noise_rms : (ℓ,) or None
        Measurement-noise RMS per sensor.  None: the rule of
        :func:`semisub.scenario.measurement_noise_rms` on the model's own scenario, its sensors'
        steady-state RMS from the frequency domain (nothing is simulated).  Used by ``method = "kalman"`` and as the weights of
        ``placement = "min_noise"``.
    signal_rms : (ℓ,) or None
        Each sensor's noise-free signal RMS; weighs the sensors where ``noise_rms`` is all zero
        (noiseless sensors), so that the gain still respects their scales.

    Returns
    -------
    SegmentDesign
    """
    from .scenario import measurement_noise_rms, sensor_signal_rms

    st = model.settings
    if not st.control.requests:
        logging.getLogger(__name__).warning(
            "control.modes is empty: no mode is controlled, so the controlled response equals the uncontrolled "
            "one; list the modes to control (see `semisub modes`)")
    case = resolve_case(model)  # every inconsistency at once, before the noise simulation
    if noise_rms is None:
        if signal_rms is None:
            signal_rms = sensor_signal_rms(model)
        noise_rms = measurement_noise_rms(model, signal_rms=signal_rms)
    imsc = design_gains(model, checked=True)
    _say_poor_realisation(model, imsc)
    oc = st.observer
    sensors = case.sensors
    observed = _observed_modes(model, imsc, case)
    targets = case.targets
    weights = noise_rms
    if weights is None or not np.any(np.asarray(weights) > 0):
        weights = signal_rms
    w_modal = v = None
    if oc.method == "kalman":
        w_modal, v = _kalman_noise(model, noise_rms, len(sensors))
    options = ObserverOptions(method=oc.method, placement=oc.placement, noise_weights=weights,
                              process_noise=w_modal, noise_intensity=v)
    # The observer's control term (Eq. 4.53's G z) is the modal projection of the force the plant
    # receives: the realised G_a ("applied", exact separation) or Eq. 4.56's modal G ("modal").
    g_model = imsc.modal_applied_gain if oc.control_model == "applied" else imsc.gain
    with keyed(sensor="observer.sensors: sensor", sensors="observer.sensors"):
        obs = design_observer(model.basis, model.eom.dof_names, sensors, observed, g_model,
                              imsc.modal_applied_gain, targets=targets, options=options)
    _say_blind_modes(imsc, obs)
    return SegmentDesign(model, imsc, obs, np.asarray(noise_rms, float))

