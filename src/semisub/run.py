"""Simulate one segment's design in its Section 5.3 scenario (Section 4.5).

The uncontrolled and the controlled platform are run from the same random draws
(:mod:`semisub.scenario`); the closed loop is :func:`semisub.simulate.closed_loop_system`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from .design import SegmentDesign, actuator_set, check_dead_times
from .errors import SimulationError, keyed
from .scenario import Progress, ScenarioForces, scenario_forces
from .simulate import check_sampling, open_loop_system, simulate_lti
from .simulate.devices import end_stops


@dataclass(frozen=True)
class SimulationResult:
    """Uncontrolled and controlled runs of one segment (physical quantities, time last)."""

    design: SegmentDesign
    forces: ScenarioForces
    displacement: dict[str, NDArray[np.float64]]  # "uncontrolled"/"controlled" → (N, K)
    velocity: dict[str, NDArray[np.float64]]
    estimated_displacement: NDArray[np.float64]
    estimated_velocity_states: NDArray[np.float64]
    measured: NDArray[np.float64]  # (ℓ, K) controlled run, with noise
    measured_clean: NDArray[np.float64]
    estimated_measurement: NDArray[np.float64]
    control_force: NDArray[np.float64]  # (N, K)
    noise_rms: NDArray[np.float64]
    discrete_closed_loop: NDArray[np.complex128]
    time_step: float
    actuators: tuple = ()
    """The actuators the forces went through (:class:`semisub.simulate.devices.Actuator`)."""
    actuator_force: NDArray[np.float64] | None = None
    """(m, K) [N]  each actuator's force, when their dynamics or limits were simulated."""
    at_force_limit: NDArray[np.float64] | None = None
    """(m,)  fraction of the samples each actuator spent at its force limit."""
    at_rate_limit: NDArray[np.float64] | None = None
    """(m,)  fraction at its rate limit."""

    @property
    def delivered_force(self) -> NDArray[np.float64]:
        """(m, K) [N]  each actuator's force: as stepped through its dynamics and limits, or, where
        those were ideal, its share ``B⁺ F`` of the control force."""
        if self.actuator_force is not None:
            return self.actuator_force
        b = np.column_stack([a.column for a in self.actuators])
        return np.linalg.pinv(b) @ self.control_force




GROWTH_RATE = 1e-6
"""[1/s] The growth rate ln|z|/T above which a discrete closed loop is said to be unstable (an
undamped residual mode moved by the round-off of its spillover grows at 1e-10 1/s: a doubling time
of centuries, marginal)."""

RUN_GROWTH = 0.5
"""The growth ln(|z|^K) over the run beyond which it is refused: an unstable mode grown by e^0.5
(65 %) within the record dominates what the record says (a 20 s run once reported a 92 % pitch
"reduction" of a loop growing at 0.05 1/s)."""


def _check_growth(a: NDArray, dt: float, m, steps: int) -> NDArray:
    """The discrete closed loop's eigenvalues; refuses a loop that grows by more than
    e^:data:`RUN_GROWTH` over the run, and says one that grows faster than :data:`GROWTH_RATE`
    but too slowly to show within it (the run's statistics hold for its length only)."""
    ev = linalg.eigvals(a)
    worst = ev[int(np.argmax(np.abs(ev)))]
    rate = np.log(abs(worst)) / dt
    growth = rate * dt * steps
    if RUN_GROWTH >= growth and rate > GROWTH_RATE:
        logging.getLogger(__name__).warning(
            "the discrete closed loop is unstable, slowly: |z| = %.9f at %.4g rad/s grows at %.3g 1/s (doubling in "
            "%.3g s, e^%.2g over this run): the run's numbers hold for its %.4g s, not for a longer record; the "
            "forces spill into an undamped residual mode (damp it, or add actuators)", abs(worst),
            abs(np.angle(worst)) / dt, rate, np.log(2) / rate, growth, steps * dt)
    if growth > RUN_GROWTH:
        acts = list(m.settings.control.actuators) or "all DOFs"
        delay = m.settings.control.dead_time
        raise SimulationError(
            f"the discrete closed loop is unstable: eigenvalue |z| = {abs(worst):.9f} at "
            f"{abs(np.angle(worst)) / dt:.4g} rad/s grows at {rate:.3g} 1/s (e^{growth:.3g} over the run); with "
            f"control.actuators = {acts}"
            + (f" and control.dead_time = {delay:g} s" if delay else "")
            + " the forces spill into residual modes or come too late: add actuators, control fewer modes, raise "
            "the weights" + (" or shorten the dead time" if delay else "")
        )
    return ev


def _needs_devices(actuators: tuple, stops: tuple) -> bool:
    """Whether the run must step the actuators' dynamics and limits (else one LTI system)."""
    return bool(stops) or any(not a.ideal or a.force_limit is not None or a.rate_limit is not None
                              for a in actuators)


def _device_run(design: SegmentDesign, forces: ScenarioForces, noise: NDArray, actuators: tuple,
                stops: tuple, dt: float, integrator: str):
    """The controlled run stepped sample by sample through the actuators' dead time, bandwidth,
    force and rate limits and the dampers' end stops (:func:`semisub.simulate.devices.saturated_run`),
    the modal plant exact (Eq. 4.65).  Returns the run and the linear loop's discrete eigenvalues
    (the devices' delay and lag in it, the limits not)."""
    from .simulate import DiscreteSystem
    from .simulate.devices import device_block, in_series, saturated_run
    from .simulate.discrete import zoh

    b = design.model.basis
    n = b.n_dof
    n2 = 2 * n
    phi, gam = zoh(b.lam, dt)
    plant = DiscreteSystem(phi, gam @ b.q[:n].T, b.p, np.zeros((n2, n)), dt)
    ctrl = in_series(design.controller(dt, integrator), device_block(actuators, n, dt))
    cs = design.observer.c_star
    ell = cs.shape[0]
    # the linear loop (limits apart): plant state z, controller state s, force F = C_c s + D_c w
    dc = ctrl.d[:, :ell]
    a_lin = np.block([[phi + plant.b @ dc @ cs, plant.b @ ctrl.c], [ctrl.b[:, :ell] @ cs, ctrl.a]])
    with np.errstate(all="ignore"):
        run = saturated_run(plant, cs, ctrl, actuators, stops, forces.actual, noise, np.zeros(n2),
                            known=forces.estimated, physical=b.p, record_controller=True)
    return run, a_lin


def _limited_loop(design: SegmentDesign, forces, noise: NDArray, actuators, stops):
    """The controlled run stepped through the actuators' dynamics and limits and the end stops
    (:func:`_device_run`): the closed loop's eigenvalues, the records ``(x, x̂, w, ŵ, F)`` and the
    actuators' forces and time at their limits; each limit reached and each end-stop impact said."""
    m = design.model
    dt = m.settings.simulation.time_step
    n2 = 2 * m.eom.n_dof
    run, a_lin = _device_run(design, forces, noise, actuators, stops, dt, m.settings.simulation.integrator)
    eigenvalues = _check_growth(a_lin, dt, m, forces.t.size)
    z, zh = run.states, run.controller_states[:n2]
    b, cs = m.basis, design.observer.c_star
    records = (b.p @ z, b.p @ zh, cs @ z + noise, cs @ zh, run.force)  # the force the actuators delivered
    log = logging.getLogger(__name__)
    for j, a in enumerate(actuators):
        said = [f"at its {what} limit ({lim:g} {unit}) {100 * frac:.1f} % of the run"
                for what, lim, unit, frac in (("force", a.force_limit, "N", run.force_limited[j]),
                                              ("rate", a.rate_limit, "N/s", run.rate_limited[j]))
                if lim is not None and frac > 0]
        if said:
            log.warning("actuator %s was %s; the forces reported are those it delivered", a.name, " and ".join(said))
    for i, st in enumerate(stops):
        if run.stop_events[i]:
            log.warning("mass damper %s hit its end stops (± %g m) %d times", st.name, st.limit, int(run.stop_events[i]))
    return eigenvalues, records, dict(actuator_force=run.actuator_force, at_force_limit=run.force_limited,
                                      at_rate_limit=run.rate_limited)


def _linear_loop(design: SegmentDesign, forces, noise: NDArray, method: str):
    """The controlled run of the linear closed loop (Eqs. 4.61–4.65): its eigenvalues and the records
    ``(x, x̂, w, ŵ, F)``."""
    m = design.model
    sim = m.settings.simulation
    n2, ell = 2 * m.eom.n_dof, design.observer.c.shape[0]
    cl = design.closed_loop(sim.time_step, sim.integrator)
    eigenvalues = _check_growth(cl.a, sim.time_step, m, forces.t.size)
    _, y = simulate_lti(cl, np.vstack([forces.actual, forces.estimated, noise]), method=method)
    records = (y[:n2], y[n2 : 2 * n2], y[2 * n2 : 2 * n2 + ell], y[2 * n2 + ell : 2 * n2 + 2 * ell],
               y[2 * n2 + 2 * ell :])
    return eigenvalues, records, {}


def simulate_segment(design: SegmentDesign, progress: Progress | None = None,
                     method: str = "modal", noise_rms: NDArray | None = None) -> SimulationResult:
    """Run the scenario uncontrolled and controlled (same draws) and collect the results.

    Parameters
    ----------
    design : SegmentDesign
    progress : callable or None
        called with the name of each stage as it starts.
    method : {"modal", "loop"}
        the LTI simulator (:func:`semisub.simulate.simulate_lti`).
    noise_rms : (ℓ,) or None
        measurement-noise RMS per sensor; None: the design's.

    Returns
    -------
    SimulationResult
    """
    say = progress or (lambda _msg: None)
    m = design.model
    dt = m.settings.simulation.time_step
    with keyed(time_step="simulation.time_step"):
        check_sampling(design.fast_eigenvalues, dt)
    n = m.eom.n_dof
    say("drawing the scenario")
    forces = scenario_forces(m, design.observer.c.shape[0])
    say("simulating the uncontrolled platform")
    _, y_ol = simulate_lti(open_loop_system(m.basis, design.observer.c_star, dt), forces.actual, method=method)
    x_ol = y_ol[: 2 * n]
    noise_rms = design.noise_rms if noise_rms is None else noise_rms
    noise = forces.unit_noise * np.asarray(noise_rms)[:, None]
    actuators = actuator_set(m)
    check_dead_times(actuators, dt, "simulation.time_step")
    stops = end_stops(m.beam.dampers, m.eom.dof_names, dt)
    if _needs_devices(actuators, stops):
        say("simulating the controlled platform through its actuators' dynamics and limits")
        eigenvalues, (x_cl, xh, w, wh, fc), extra = _limited_loop(design, forces, noise, actuators, stops)
    else:
        say("simulating the controlled platform")
        eigenvalues, (x_cl, xh, w, wh, fc), extra = _linear_loop(design, forces, noise, method)
    return SimulationResult(
        design=design,
        forces=forces,
        displacement={"uncontrolled": x_ol[n:], "controlled": x_cl[n:]},
        velocity={"uncontrolled": x_ol[:n], "controlled": x_cl[:n]},
        estimated_displacement=xh[n:],
        estimated_velocity_states=xh[:n],
        measured=w,
        measured_clean=w - noise,
        estimated_measurement=wh,
        control_force=fc,
        noise_rms=np.asarray(noise_rms, float),
        discrete_closed_loop=eigenvalues,
        time_step=dt,
        actuators=actuators,
        **extra,
    )
