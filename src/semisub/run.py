"""Simulate one segment's design in its Section 5.3 scenario (Section 4.5).

The uncontrolled and the controlled platform are run from the same random draws
(:mod:`semisub.scenario`); the closed loop is :func:`semisub.simulate.closed_loop_system`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from .design import SegmentDesign
from .errors import SimulationError, keyed
from .scenario import Progress, ScenarioForces, scenario_forces
from .simulate import check_sampling, open_loop_system, simulate_lti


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




def _check_growth(cl, m, steps: int) -> NDArray:
    """The discrete closed loop's eigenvalues; refuses a loop that grows by more than e⁵ over the run."""
    ev = linalg.eigvals(cl.a)
    worst = ev[int(np.argmax(np.abs(ev)))]
    growth = np.log(abs(worst)) * steps
    if growth > 5.0:
        raise SimulationError(
            f"the discrete closed loop is unstable: eigenvalue |z| = {abs(worst):.9f} at "
            f"{abs(np.angle(worst)) / cl.dt:.4g} rad/s grows by e^{growth:.3g} over the run; with "
            f"control.actuators = {list(m.settings.control.actuators) or 'all DOFs'} the forces spill into "
            "residual modes: add actuators, control fewer modes or raise the weights"
        )
    return ev


def simulate_segment(design: SegmentDesign, progress: Progress | None = None,
                     method: str = "modal", noise_rms: NDArray | None = None) -> SimulationResult:
    """Run the scenario uncontrolled and controlled (same draws) and collect the results.

    Parameters
    ----------
    design : SegmentDesign
    progress : callable or None  called with the name of each stage as it starts.
    method : {"modal", "loop"}  the LTI simulator (:func:`semisub.simulate.simulate_lti`).
    noise_rms : (ℓ,) or None  measurement-noise RMS per sensor; None: the design's.

    Returns
    -------
    SimulationResult
    """
    say = progress or (lambda _msg: None)
    m = design.model
    sim = m.settings.simulation
    dt = sim.time_step
    with keyed(time_step="simulation.time_step"):
        check_sampling(design.fast_eigenvalues, dt)
    ell = design.observer.c.shape[0]
    n = m.eom.n_dof
    n2 = 2 * n
    say("drawing the scenario")
    forces = scenario_forces(m, ell)
    say("simulating the uncontrolled platform")
    _, y_ol = simulate_lti(open_loop_system(m.basis, design.observer.c_star, dt), forces.actual, method=method)
    x_ol = y_ol[:n2]
    if noise_rms is None:
        noise_rms = design.noise_rms
    noise = forces.unit_noise * np.asarray(noise_rms)[:, None]
    say("simulating the controlled platform")
    cl = design.closed_loop(dt, sim.integrator)
    eigenvalues = _check_growth(cl, m, forces.t.size)
    u = np.vstack([forces.actual, forces.estimated, noise])
    _, y = simulate_lti(cl, u, method=method)
    x_cl = y[:n2]
    xh = y[n2 : 2 * n2]
    w = y[2 * n2 : 2 * n2 + ell]
    wh = y[2 * n2 + ell : 2 * n2 + 2 * ell]
    fc = y[2 * n2 + 2 * ell :]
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
    )
