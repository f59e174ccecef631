r"""The Section 5.3 scenario: one segment's estimated wave force, unmodelled forces, noisy
velocity measurements, uncontrolled against controlled, from the same random draws.

Forces on the platform DOFs (zero on the beam):

* estimated (Eq. 3.15): ``F_e,j(t) = |D_j| h sin(Ω t + ϕ_j + ρ)`` with D the excitation per unit
  wave amplitude at the segment's centre Ω, h the segment amplitude (Eq. 3.14) and ρ a random
  phase;
* actual = estimated + unmodelled N (Eq. 3.16), N by ``scenario.unmodelled``:

  - ``"band_random"`` (default): "the unmodeled forces can be regarded as random forces"
    (Section 4.1), and a wave force has energy only where the sea has: N is a random force
    band-limited to the segment ``[ω_l, ω_u]`` (K equal-energy sub-components, random phases,
    each shaped by the excitation at its own frequency), scaled so that its RMS on each DOF is
    ``unmodelled_fraction`` × the RMS of F_e;
  - ``"band_difference"``: the actual force is the segment's whole band at full energy (K
    sub-components) and ``N = F_band − F_e`` is what a single sinusoid of random phase leaves
    out (the estimate is then uncorrelated with the actual force);
  - ``"white"``: Gaussian white forces of RMS ``unmodelled_fraction·|D_j| h/√2`` (broadband:
    they also excite the residual beam modes, which have no damping);
  - ``"none"``: N = 0.

Measurements (Eq. 4.54) are the velocities of the sensor DOFs plus Gaussian white noise of RMS
``observer.noise_fraction`` × the RMS of that sensor's noise-free uncontrolled signal (or the
absolute ``observer.noise_rms``).

Closed loop, discrete time (Section 4.5), state ``s = [z; ẑ]``:

.. math::
   z(k+1) = \Phi z(k) + \Gamma\,(G_a \hat z(k) + Q_v^T F(k)), \qquad
   \hat z(k+1) = \Phi^* \hat z(k) + \Gamma^* (Q_v^T F_e(k) + \mu(w(k) - C^*\hat z(k)))

with the plant exact (``Φ = e^{ΛT}``), the observer per Eq. (4.64) (``Φ* = e^{(Λ+G)T}`` per
modal block, or Euler for real modes), ``G_a`` the modal control the applied forces realise and
``Q_v`` the velocity rows of Q (modal force of a physical force, Eq. 4.11).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg
from scipy.sparse.csgraph import connected_components

from ..design import SegmentDesign
from ..observer import measurement_matrix
from ..pipeline import SegmentModel
from ..errors import SimulationError
from ..sea.partition import frequency_with_energy_above
from .discrete import DiscreteSystem, euler, simulate_lti, zoh

Progress = Callable[[str], None]


@dataclass(frozen=True)
class ScenarioForces:
    """Time base and force records (N × K) [N, N·m]."""

    t: NDArray[np.float64]
    estimated: NDArray[np.float64]
    actual: NDArray[np.float64]
    wave_elevation: NDArray[np.float64]
    unit_noise: NDArray[np.float64]
    random_phase: float
    band_frequencies: NDArray[np.float64]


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


def _band_components(m: SegmentModel, count: int) -> tuple[NDArray, NDArray]:
    """Sub-component frequencies and amplitudes splitting segment i's energy K ways (Eq. 3.9)."""
    spec, part, i = m.spectrum, m.partition, m.segment
    k = np.arange(1, count + 1)
    if part.kind == "equal_energy":
        total = spec.total_energy
        above_hi = (part.segments - i) / part.segments
        frac = above_hi + (1.0 / part.segments) * (2 * count - 2 * k + 1) / (2 * count)
        freqs = np.asarray(frequency_with_energy_above(spec, frac), float)
        amps = np.full(count, np.sqrt(2 * total / (part.segments * count)))
    else:
        lo, hi = part.edges[i - 1], part.edges[i]
        edges = np.linspace(lo, hi, count + 1)
        e = -np.diff(np.asarray(spec.energy_above(edges), float))
        freqs = 0.5 * (edges[:-1] + edges[1:])
        amps = np.sqrt(2 * e)
    return freqs, amps


def scenario_forces(m: SegmentModel, n_sensors: int) -> ScenarioForces:
    """All random draws of the scenario, from ``sea.seed`` in a fixed order."""
    cfg = m.config
    sim = cfg.simulation
    sc = cfg.scenario
    t = np.arange(0.0, sim.duration + 0.5 * sim.time_step, sim.time_step)
    rng = np.random.default_rng(cfg.sea.seed)
    rho = float(rng.uniform(0, 2 * np.pi))
    n = m.eom.n_dof
    d = m.eom.excitation
    h = m.amplitude
    est = (np.abs(d)[:, None] * h) * np.sin(m.omega * t[None, :] + np.angle(d)[:, None] + rho)
    eta = h * np.sin(m.omega * t + rho)
    band_w = np.array([m.omega])
    rigid = list(range(m.eom.n_rigid))
    if sc.unmodelled in ("band_random", "band_difference"):
        band_w, band_h = _band_components(m, sc.band_components)
        phases = rng.uniform(0, 2 * np.pi, size=band_w.size)
        band = np.zeros((n, t.size))
        band_eta = np.zeros(t.size)
        for wk, hk, pk in zip(band_w, band_h, phases):
            xk = np.asarray(m.hydro.excitation(wk))[m.platform.indices]
            band[rigid] += (np.abs(xk)[:, None] * hk) * np.sin(wk * t[None, :] + np.angle(xk)[:, None] + pk)
            band_eta += hk * np.sin(wk * t + pk)
        if sc.unmodelled == "band_difference":
            actual, eta = band, band_eta
        else:
            rms_band = np.sqrt(np.mean(band**2, axis=1))
            rms_est = np.abs(d) * h / np.sqrt(2.0)
            scale = np.divide(sc.unmodelled_fraction * rms_est, rms_band,
                              out=np.zeros(n), where=rms_band > 0)
            actual = est + band * scale[:, None]
    elif sc.unmodelled == "white":
        white = rng.standard_normal((n, t.size)) * (sc.unmodelled_fraction * np.abs(d) * h / np.sqrt(2.0))[:, None]
        actual = est + white
    else:
        actual = est.copy()
    unit_noise = rng.standard_normal((n_sensors, t.size))
    return ScenarioForces(t, est, actual, eta, unit_noise, rho, band_w)


def observer_transition(design: SegmentDesign, dt: float, integrator: str) -> tuple[NDArray, NDArray]:
    """``(Φ*, Γ*)`` of Eq. (4.64) for the observer: ``ẑ(k+1) = Φ* ẑ(k) + Γ* u(k)``.

    The observer's matrix is ``Λ + G_m`` with G_m the modal control it assumes (the applied
    G_a by default, ``observer.control_model``).  ``"exact"``: the zero-order hold of the whole
    matrix (Eq. 4.65).  ``"euler"``: Eq. (4.64a–b) on the blocks of real modes of ``Λ + G``
    (a controlled real mode with its partner is one block), the exact hold on the complex
    blocks (Eq. 4.64c–d), and any coupling of ``G_m`` outside these blocks entering as an input.
    """
    basis = design.model.basis
    g_m = design.observer_gain_model
    full = basis.lam + g_m
    if integrator != "euler":
        return zoh(full, dt)
    a = basis.lam + design.imsc.gain
    n2 = a.shape[0]
    pattern = (np.abs(a) > 0) | (np.abs(a.T) > 0)
    _, labels = connected_components(pattern, directed=False)
    mask = labels[:, None] == labels[None, :]
    blk = np.where(mask, full, 0.0)
    off = full - blk
    phi = np.zeros((n2, n2))
    gam = np.zeros((n2, n2))
    real_cols = {c for m in basis.modes if m.kind == "real" for c in range(m.columns.start, m.columns.stop)}
    for lab in np.unique(labels):
        cols = np.flatnonzero(labels == lab)
        sub = blk[np.ix_(cols, cols)]
        if set(cols) <= real_cols:
            names = [m.label for m in basis.modes if m.columns.start in cols]
            p, g = euler(sub, dt, names)
        else:
            p, g = zoh(sub, dt)
        phi[np.ix_(cols, cols)] = p
        gam[np.ix_(cols, cols)] = g
    return phi + gam @ off, gam


def check_sampling(design: SegmentDesign, dt: float) -> None:
    """Refuse a T whose Nyquist frequency π/T is below a controlled or observed mode."""
    ctrl = [d.closed_loop for d in design.imsc.modes]
    obs = list(design.observer.targets) if design.observer.targets is not None else []
    top = max([abs(z) for z in ctrl + obs] + [0.0])
    if top * dt >= np.pi:
        raise SimulationError(
            f"simulation.time_step = {dt!r} s is not allowed: the Nyquist frequency π/T = "
            f"{np.pi / dt:.4g} rad/s is below the fastest controlled/observed eigenvalue "
            f"({top:.4g} rad/s); use T < {np.pi / top:.4g} s"
        )


def closed_loop_system(design: SegmentDesign, dt: float, integrator: str) -> DiscreteSystem:
    """The discrete plant + observer of the module docstring, inputs ``[F; F_e; v]``.

    Outputs: ``x*`` (2N), ``x̂*`` (2N), measured w (ℓ), estimated ŵ (ℓ), control force (N).
    """
    m = design.model
    basis = m.basis
    n = m.eom.n_dof
    n2 = 2 * n
    obs = design.observer
    ell = obs.c.shape[0]
    q_v = basis.q[:n]  # (N, 2N)
    phi_p, gam_p = zoh(basis.lam, dt)
    phi_o, gam_o = observer_transition(design, dt, integrator)
    g_a = design.imsc.modal_applied_gain
    mu, cs = obs.mu, obs.c_star
    a_d = np.block([[phi_p, gam_p @ g_a], [gam_o @ mu @ cs, phi_o - gam_o @ mu @ cs]])
    z_n = np.zeros((n2, n))
    b_d = np.block([[gam_p @ q_v.T, z_n, np.zeros((n2, ell))],
                    [z_n, gam_o @ q_v.T, gam_o @ mu]])
    p = basis.p
    force_z = design.imsc.physical_gain @ basis.x  # force per modal state ẑ
    zz = np.zeros((n2, n2))
    c_d = np.block([[p, zz], [zz, p], [cs, np.zeros((ell, n2))], [np.zeros((ell, n2)), cs],
                    [np.zeros((n, n2)), force_z]])
    d_d = np.zeros((c_d.shape[0], b_d.shape[1]))
    d_d[2 * n2 : 2 * n2 + ell, 2 * n :] = np.eye(ell)
    return DiscreteSystem(a_d, b_d, c_d, d_d, dt)


def open_loop_system(model: SegmentModel, c_star: NDArray, dt: float) -> DiscreteSystem:
    """The uncontrolled plant: input F (N), outputs ``x*`` (2N) and the clean measurement C*z."""
    basis = model.basis
    n = model.eom.n_dof
    phi, gam = zoh(basis.lam, dt)
    c = np.vstack([basis.p, c_star])
    return DiscreteSystem(phi, gam @ basis.q[:n].T, c, np.zeros((c.shape[0], n)), dt)


def sensor_names(model: SegmentModel) -> tuple[str, ...]:
    """The configured sensors (default: every DOF's velocity)."""
    return tuple(model.config.observer.sensors or model.eom.dof_names)


def sensor_signal_rms(model: SegmentModel, method: str = "modal") -> NDArray[np.float64]:
    """RMS of each sensor's noise-free signal in the uncontrolled run (same draws as
    :func:`simulate_segment`)."""
    sensors = sensor_names(model)
    c_star = measurement_matrix(model.eom.dof_names, sensors) @ model.basis.p
    forces = scenario_forces(model, len(sensors))
    _, y = simulate_lti(open_loop_system(model, c_star, model.config.simulation.time_step),
                        forces.actual, method=method)
    clean = y[2 * model.eom.n_dof:]
    return np.sqrt(np.mean(clean**2, axis=1))


def noise_rms_rule(oc, sensors: tuple[str, ...], signal_rms) -> NDArray[np.float64]:
    """``observer.noise_rms`` if given (one per sensor), else ``noise_fraction`` × ``signal_rms``
    (a callable is only evaluated when needed)."""
    if oc.noise_rms:
        if len(oc.noise_rms) != len(sensors):
            raise SimulationError(
                f"observer.noise_rms has {len(oc.noise_rms)} entries but there are {len(sensors)} "
                f"sensors ({', '.join(sensors)})"
            )
        return np.asarray(oc.noise_rms, float)
    sig = signal_rms() if callable(signal_rms) else signal_rms
    return oc.noise_fraction * np.asarray(sig, float)


def measurement_noise_rms(model: SegmentModel, method: str = "modal",
                          signal_rms: NDArray | None = None) -> NDArray[np.float64]:
    """Noise RMS per sensor (:func:`noise_rms_rule`) on the design plant's noise-free
    uncontrolled signal (:func:`sensor_signal_rms`)."""
    sig = (lambda: sensor_signal_rms(model, method)) if signal_rms is None else signal_rms
    return noise_rms_rule(model.config.observer, sensor_names(model), sig)


def simulate_segment(design: SegmentDesign, progress: Progress | None = None,
                     method: str = "modal", noise_rms: NDArray | None = None) -> SimulationResult:
    """Run the scenario uncontrolled and controlled (same draws) and collect the results."""
    say = progress or (lambda _msg: None)
    m = design.model
    cfg = m.config
    dt = cfg.simulation.time_step
    check_sampling(design, dt)
    ell = design.observer.c.shape[0]
    n = m.eom.n_dof
    n2 = 2 * n
    say("drawing the scenario")
    forces = scenario_forces(m, ell)
    say("simulating the uncontrolled platform")
    _, y_ol = simulate_lti(open_loop_system(m, design.observer.c_star, dt), forces.actual, method=method)
    x_ol = y_ol[:n2]
    if noise_rms is None:
        noise_rms = measurement_noise_rms(m, method)
    noise = forces.unit_noise * np.asarray(noise_rms)[:, None]
    say("simulating the controlled platform")
    cl = closed_loop_system(design, dt, cfg.simulation.integrator)
    ev = linalg.eigvals(cl.a)
    worst = ev[int(np.argmax(np.abs(ev)))]
    growth = np.log(abs(worst)) * forces.t.size
    if growth > 5.0:
        raise SimulationError(
            f"the discrete closed loop is unstable: eigenvalue |z| = {abs(worst):.9f} at "
            f"{abs(np.angle(worst)) / dt:.4g} rad/s grows by e^{growth:.3g} over the run; with "
            f"control.actuators = {list(cfg.control.actuators) or 'all DOFs'} the forces spill into "
            "residual modes: add actuators, control fewer modes or raise the weights"
        )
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
        discrete_closed_loop=linalg.eigvals(cl.a),
        time_step=dt,
    )
