"""Whole-spectrum evaluation on the independent truth plant (issue: all segments at once).

Four strategies on the same truth plant, the same irregular sea and the same noise draws:
uncontrolled; single-segment IMSC (the dissertation's demonstration, unfiltered measurements);
all-segment IMSC (band-pass filtered measurements, forces summed); and a centralised LQG
baseline (LQR on the full state of a design model with the same actuators, a Kalman filter with
the same sensors and noise).  For each: RMS and maximum of every DOF, RMS and peak control force
and power, response spectra, and the stability margin of the closed loop.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import linalg, signal

from .config import Config
from .control.multisegment import BandFilter, MultiSegmentController, build_controller, design_filter_bank
from .design import SegmentDesign, design_segment
from .errors import ConfigError, DesignError, keyed
from .observer import measurement_matrix
from .pipeline import REMEDY, SegmentModel, build_beam, build_hydrodynamics, build_partition, build_platform, build_spectrum, segment_model
from .scenario import noise_rms_rule
from .sea import equal_frequency_partition
from .settings import CaseSettings
from .simulate.discrete import DiscreteSystem, simulate_lti, zoh
from .truth import TruthPlant, build_truth_plant
from .truth.cummins import wave_forces

Progress = Callable[[str], None]


@dataclass(frozen=True)
class Evaluation:
    """Records and metrics of every strategy."""

    t: NDArray[np.float64]
    dof_names: tuple[str, ...]
    displacement: dict[str, NDArray]
    velocity: dict[str, NDArray]
    force: dict[str, NDArray]
    margins: dict[str, float]
    controller: MultiSegmentController
    truth: TruthPlant
    sea_frequencies: NDArray
    wave_force: NDArray
    metrics: dict[str, Any]
    designs: tuple[SegmentDesign, ...] = ()


def relative_settings(settings: CaseSettings, ref: SegmentModel) -> CaseSettings:
    """The reference segment's absolute targets re-expressed relative to its own open loop.

    A real mode's ``closed_loop_eigenvalue`` becomes a ``closed_loop_ratio`` (−0.0400/−0.0276 at
    the Chapter 5 segment), a pair's ``target_real_part`` a ``real_part_shift``, an absolute
    observer ``eigenvalue`` a ``shift``; weights, damping-ratio targets and settings that are
    already relative stay as they are.  Designed with these on another segment, each mode keeps
    its relation to its own open loop there (the rule by which ``evaluate`` carries one design
    across the segments).

    Parameters
    ----------
    settings : CaseSettings  the reference segment's.
    ref : SegmentModel  the reference segment.

    Returns
    -------
    CaseSettings
    """
    def ol(label: str) -> complex:
        return complex(ref.basis.find(label).eigenvalue)

    requests = []
    for r in settings.control.requests:
        if r.closed_loop_eigenvalue is not None and ol(r.label).real != 0:
            r = replace(r, closed_loop_eigenvalue=None, closed_loop_ratio=r.closed_loop_eigenvalue / ol(r.label).real)
        elif r.target_real_part is not None:
            r = replace(r, target_real_part=None, real_part_shift=r.target_real_part - ol(r.label).real)
        requests.append(r)
    targets = []
    for t in settings.observer.targets:
        if t.eigenvalue is not None:
            t = replace(t, eigenvalue=None, shift=complex(t.eigenvalue) - ol(t.label))
        targets.append(t)
    return replace(settings, control=replace(settings.control, requests=tuple(requests)),
                   observer=replace(settings.observer, targets=tuple(targets)))


def _truth_sea(cfg: Config, hydro, partition) -> tuple[NDArray, NDArray]:
    ev = cfg.evaluation
    lo, hi = ev.truth_frequency_range
    hlo, hhi = hydro.frequency_range
    if lo < hlo or hi > hhi:
        raise ConfigError(
            f"evaluation.truth_frequency_range = [{lo}, {hi}] is not allowed: it must lie within "
            f"the {hydro.source} hydrodynamic data [{hlo:.4g}, {hhi:.4g}] rad/s: narrow it, or use "
            f"{REMEDY.get(hydro.source, 'hydrodynamics covering it')} as examples/whole_spectrum.toml does"
        )
    spec = build_spectrum(cfg.sea)
    fine = equal_frequency_partition(spec, ev.truth_components, lo, hi)
    widths = [b - a for a, b in zip(partition.edges[:-1], partition.edges[1:]) if np.isfinite(b) and a > 0]
    dw = (hi - lo) / ev.truth_components
    if widths and dw > min(widths):
        raise ConfigError(
            f"evaluation.truth_components = {ev.truth_components} is not allowed: its spacing "
            f"{dw:.4g} rad/s is coarser than the narrowest segment ({min(widths):.4g} rad/s); "
            "the truth grid must resolve the partition"
        )
    return fine.centres, fine.amplitudes


def _closed_loop(truth_d: DiscreteSystem, ctrl: DiscreteSystem, c_meas: NDArray) -> DiscreteSystem:
    """Truth + controller, inputs ``[F_wave; v]``, outputs ``[x_truth; F]``."""
    nx, nc = truth_d.a.shape[0], ctrl.a.shape[0]
    n = truth_d.b.shape[1]
    ell = c_meas.shape[0]
    a = np.block([[truth_d.a + truth_d.b @ ctrl.d @ c_meas, truth_d.b @ ctrl.c],
                  [ctrl.b @ c_meas, ctrl.a]])
    b = np.block([[truth_d.b, truth_d.b @ ctrl.d], [np.zeros((nc, n)), ctrl.b]])
    c = np.block([[np.eye(nx), np.zeros((nx, nc))], [ctrl.d @ c_meas, ctrl.c]])
    d = np.block([[np.zeros((nx, n)), np.zeros((nx, ell))], [np.zeros((n, n)), ctrl.d]])
    return DiscreteSystem(a, b, c, d, truth_d.dt)


def _margin(a: NDArray, dt: float) -> tuple[float, float]:
    """Smallest distance from instability, −max Re(log λ)/T (λ = 1 exactly left out), and the
    frequency [rad/s] of the least stable eigenvalue."""
    ev = linalg.eigvals(a)
    ev = ev[np.abs(ev - 1.0) > 1e-9]
    if not ev.size:
        return float("inf"), 0.0
    k = int(np.argmax(np.abs(ev)))
    return float(-np.log(np.abs(ev[k])) / dt), float(abs(np.angle(ev[k])) / dt)


def lqg_controller(model: SegmentModel, sensors: tuple[str, ...], noise_rms: NDArray, dt: float,
                   r_weight: float, force_variance: NDArray, period: float) -> DiscreteSystem:
    """Centralised discrete LQG on the design model at Ω, with the same actuators (every DOF's
    force) and sensors: LQR with Q = I·T in x = Lᵀx*, R = r I·T (``solve_discrete_are``) and a
    predictor Kalman filter with force noise on the platform DOFs (the waves' variance over one
    peak period) and the sensors' noise variance.  Designed in discrete time at T, so it is
    stable on its design model whatever its bandwidth.

    Parameters
    ----------
    model : SegmentModel  the design model.
    sensors : tuple of str  measured velocities.
    noise_rms : (ℓ,)  measurement-noise RMS per sensor.
    dt : float [s]  sampling interval.
    r_weight : float  the control weight r of R = r M⁻¹ T.
    force_variance : (N,)  wave-force variance per DOF [N², (N·m)²].
    period : float [s]  the correlation time the force noise is spread over.

    Returns
    -------
    DiscreteSystem  inputs w (ℓ), outputs F (N).
    """
    ss = model.state_space
    n = model.eom.n_dof
    b = linalg.solve_triangular(ss.cholesky, np.vstack([np.eye(n), np.zeros((n, n))]), lower=True)
    x_of = linalg.solve_triangular(ss.cholesky, np.eye(2 * n), trans="T", lower=True)
    c = measurement_matrix(model.eom.dof_names, sensors) @ x_of
    phi, gam = zoh(ss.a, dt)
    bd = gam @ b
    q = np.eye(2 * n) * dt
    # Effort weighted by the accelerations it causes, R = r M⁻¹: a newton on the 393 kg beam
    # costs what it does to the beam, not what it would do to the 1.1e8 kg platform.
    r = r_weight * linalg.inv(model.eom.mass) * dt
    r = 0.5 * (r + r.T)
    p = linalg.solve_discrete_are(phi, bd, q, r)
    k = linalg.solve(r + bd.T @ p @ bd, bd.T @ p @ phi)
    nr = model.eom.n_rigid
    w = np.zeros((n, n))
    w[:nr, :nr] = np.diag(np.maximum(force_variance[:nr], 1.0) * period / dt)
    qn = bd @ w @ bd.T
    qn = 0.5 * (qn + qn.T) + 1e-12 * np.abs(qn).max() * np.eye(2 * n)
    v = np.diag(np.maximum(noise_rms, 1e-12) ** 2)
    # Velocity sensors cannot see an unmoored DOF's position (eigenvalue 1 of Φ): a virtual,
    # infinitely noisy position measurement makes the Riccati equation solvable; its gain
    # column is negligible and dropped (that position stays unobserved, as it physically is).
    free = [j for j in range(nr) if model.eom.stiffness[j, j] == 0]
    c_aug = np.vstack([c] + [x_of[n + j][None, :] for j in free])
    big = 1e6 * max(float(np.abs(np.diag(v)).max()), 1e-30)
    v_aug = linalg.block_diag(v, *[np.array([[big]]) for _ in free])
    pk = linalg.solve_discrete_are(phi.T, c_aug.T, qn, v_aug)
    l_full = phi @ pk @ c_aug.T @ linalg.inv(c_aug @ pk @ c_aug.T + v_aug)
    l = l_full[:, : c.shape[0]]
    # x̂(k+1) = (Φ − B_d K − L C) x̂ + L w,  F = −K x̂   (x̂ in x = Lᵀx* coordinates)
    return DiscreteSystem(phi - bd @ k - l @ c, l, -k, np.zeros((n, len(sensors))), dt)


def _controlled_segments(cfg: Config, partition) -> tuple[list[int], int]:
    """The segments ``evaluate`` controls and the single-segment strategy's segment."""
    ev = cfg.evaluation
    segs = list(ev.segments) or list(range(1, partition.segments + 1))
    if len(set(segs)) != len(segs):
        raise ConfigError(f"evaluation.segments = {segs} lists a segment twice (overlapping bands)")
    for s in segs:
        if not 1 <= s <= partition.segments:
            raise ConfigError(f"evaluation.segments contains {s}: segments are 1..{partition.segments}")
    single = ev.single_segment or cfg.sea.segment
    if single not in segs:
        raise ConfigError(f"evaluation.single_segment = {single} is not among evaluation.segments {segs}")
    for o in ev.segment_overrides:
        if o.segment not in segs:
            raise ConfigError(f"evaluation.segment_overrides names segment {o.segment}, which is not controlled ({segs})")
    return segs, single


def _segment_models(cfg: Config, segs: list[int], single: int) -> list[SegmentModel]:
    """One model per segment: explicit overrides, else the single segment's rules transferred."""
    from .config import apply_overrides, config_from_dict

    ref = segment_model(cfg, single)
    overrides: dict[int, list[str]] = {}
    for o in cfg.evaluation.segment_overrides:
        overrides.setdefault(o.segment, []).extend(o.set)
    models = []
    for s in segs:
        if s in overrides:
            try:
                cfg_s = config_from_dict(apply_overrides(cfg.model_dump(mode="json"), overrides[s],
                                                          source="evaluation.segment_overrides.set"))
            except ConfigError as exc:
                raise ConfigError(f"evaluation.segment_overrides (segment {s}): {exc}") from None
            models.append(segment_model(cfg_s, s))
            continue
        m0 = segment_model(cfg, s)
        models.append(m0 if s == single else replace(m0, settings=relative_settings(ref.settings, ref)))
    return models


def _measurement_matrix(truth: TruthPlant, sensors: tuple[str, ...]) -> NDArray:
    c_meas = np.zeros((len(sensors), truth.a.shape[0]))
    for k, s in enumerate(sensors):
        c_meas[k, truth.dof_names.index(s)] = 1.0
    return c_meas


def _strategy_controllers(cfg: Config, part, segs: list[int], single: int, designs: list[SegmentDesign],
                          dt: float) -> tuple[MultiSegmentController, MultiSegmentController, list[BandFilter]]:
    """The summed all-segment controller (band-filtered) and the unfiltered single-segment one."""
    ev = cfg.evaluation
    edges = [(s, float(part.edges[s - 1]), float(part.edges[s])) for s in segs]
    if len(segs) == 1 and part.segments == 1:
        edges = [(segs[0], 0.0, float("inf"))]
    with keyed(filter_type="evaluation.filter_type", filter_order="evaluation.filter_order",
               time_step="evaluation.time_step"):
        filters = design_filter_bank(edges, dt, ev.filter_type, ev.filter_order)
    integ = cfg.simulation.integrator
    allseg = build_controller([d.segment_controller(dt, integ) for d in designs], filters, dt)
    k_single = segs.index(single)
    single_ctrl = build_controller([designs[k_single].segment_controller(dt, integ)],
                                   [BandFilter(single, 0.0, float("inf"), "allpass", None)], dt)
    return allseg, single_ctrl, filters


def _run_strategies(truth_d: DiscreteSystem, controllers: dict[str, DiscreteSystem], c_meas: NDArray,
                    u: NDArray, n: int, duration: float, say: Progress):
    """Simulate each controller closed on the truth plant; a fast-growing loop is only reported."""
    disp, vel, force, margins, worst = {}, {}, {}, {}, {}
    nx = truth_d.a.shape[0]
    steps = u.shape[1]
    for name, ctrl in controllers.items():
        say(name.replace("_", " "))
        cl = _closed_loop(truth_d, ctrl, c_meas)
        margins[name], worst[name] = _margin(cl.a, truth_d.dt)
        if margins[name] * duration < -5.0:
            # A closed loop that grows by more than e⁵ over the run is reported, not simulated;
            # a slower growth (undamped residual modes, growth times of days) is simulated and
            # its margin reported as it is.
            for rec in (disp, vel, force):
                rec[name] = np.full((n, steps), np.nan)
            continue
        _, y = simulate_lti(cl, u)
        disp[name], vel[name], force[name] = y[n : 2 * n], y[:n], y[nx : nx + n]
    return disp, vel, force, margins, worst


def _controller_metrics(allseg: MultiSegmentController, single_ctrl: MultiSegmentController,
                        filters: list[BandFilter], models: list[SegmentModel], names: tuple[str, ...],
                        sensors: tuple[str, ...], dt: float) -> dict[str, Any]:
    """Filter phase lags, controller eigenvalues and frequency responses for the report."""
    rigid = names[: models[0].eom.n_rigid]
    out: dict[str, Any] = {}
    out["filters"] = [{"segment": f.segment, "lower": f.lower, "upper": f.upper if np.isfinite(f.upper) else None,
                       "type": f.btype,
                       "phase_lag_at_centre_deg": float(-np.degrees(np.angle(f.response(np.array([m.omega]), dt)[0]))),
                       "gain_at_centre": float(abs(f.response(np.array([m.omega]), dt)[0]))}
                      for f, m in zip(filters, models)]
    zc = allseg.eigenvalues
    out["controller_eigenvalues_max_abs"] = float(np.max(np.abs(zc)))
    lam = np.log(zc.astype(complex)) / dt
    slow = lam[np.argsort(-lam.real)][:12]
    out["controller_states"] = int(zc.size)
    out["controller_least_damped"] = [[float(x.real), float(abs(x.imag))] for x in slow]
    wr = np.array([0.1, 0.2, 0.24, 0.3, 0.32, 0.36, 0.4, 0.5, 0.64, 1.0, 2.4])
    fr_all = allseg.frequency_response(wr)
    fr_one = single_ctrl.frequency_response(wr)
    si = {s_: k for k, s_ in enumerate(sensors)}
    out["controller_frequency_response"] = {
        "omega": wr.tolist(),
        **{f"{lab}_{dof}": [float(abs(fr[i, names.index(dof), si[dof]])) for i in range(wr.size)]
           for lab, fr in (("all_segments", fr_all), ("single_segment", fr_one))
           for dof in rigid if dof in si},
    }
    return out


def evaluate(cfg: Config, progress: Progress | None = None) -> Evaluation:
    """Run the four strategies on the truth plant.

    Parameters
    ----------
    cfg : Config  the whole configuration (its ``[evaluation]`` section in particular).
    progress : callable or None  called with the name of each stage as it starts.

    Returns
    -------
    Evaluation
    """
    say = progress or (lambda _m: None)
    ev = cfg.evaluation
    dt = ev.time_step
    say("segment designs")
    part = build_partition(cfg.sea, build_spectrum(cfg.sea))
    segs, single = _controlled_segments(cfg, part)
    hydro = build_hydrodynamics(cfg.hydrodynamics, cfg.platform)
    freqs, amps = _truth_sea(cfg, hydro, part)  # checked before any design is computed
    models = _segment_models(cfg, segs, single)
    say("truth plant")
    platform, beam = build_platform(cfg.platform), build_beam(cfg.superstructure)
    with keyed(order="evaluation.radiation_order"):
        truth = build_truth_plant(platform, beam, hydro, order=ev.radiation_order)
    n = truth.n_dof
    rng = np.random.default_rng(ev.seed)
    t = np.arange(0.0, ev.duration + 0.5 * dt, dt)
    fwave = wave_forces(hydro, platform.indices, n, freqs, amps, rng.uniform(0, 2 * np.pi, freqs.size), t)
    sensors = tuple(cfg.observer.sensors or truth.dof_names)
    c_meas = _measurement_matrix(truth, sensors)
    phi, gam = zoh(truth.a, dt)
    truth_d = DiscreteSystem(phi, gam @ truth.b, np.eye(truth.a.shape[0]), np.zeros((truth.a.shape[0], n)), dt)
    say("uncontrolled")
    states_u, _ = simulate_lti(truth_d, fwave)
    clean_rms = np.sqrt(np.mean((c_meas @ states_u) ** 2, axis=1))
    noise_rms = noise_rms_rule(cfg.observer.noise_rms, cfg.observer.noise_fraction, sensors, clean_rms)
    noise = rng.standard_normal((len(sensors), t.size)) * noise_rms[:, None]
    say("segment designs")
    designs = []
    for s, m in zip(segs, models):
        try:
            designs.append(design_segment(m, noise_rms, clean_rms))
        except DesignError as exc:
            raise DesignError(f"segment {s} (Ω = {m.omega:.4g} rad/s): {exc}") from None
    allseg, single_ctrl, filters = _strategy_controllers(cfg, part, segs, single, designs, dt)
    k_single = segs.index(single)
    lqg = lqg_controller(models[k_single], sensors, noise_rms, dt, ev.lqr_control_weight, np.var(fwave, axis=1),
                         2 * np.pi / max(models[k_single].omega, 1e-6))
    controllers = {"single_segment": single_ctrl.system, "all_segments": allseg.system, "lqg": lqg}
    disp, vel, force, margins, worst = _run_strategies(truth_d, controllers, c_meas, np.vstack([fwave, noise]),
                                                       n, ev.duration, say)
    disp = {"uncontrolled": states_u[n : 2 * n], **disp}
    vel = {"uncontrolled": states_u[:n], **vel}
    force = {"uncontrolled": np.zeros((n, t.size)), **force}
    margins["uncontrolled"], worst["uncontrolled"] = _margin(truth_d.a, dt)
    margins = {"uncontrolled": margins.pop("uncontrolled"), **margins}
    say("metrics")
    metrics = _metrics(t, truth.dof_names, disp, vel, force, margins, dt)
    metrics["radiation_fit"] = {"order": truth.radiation.order, "r2_kernel": truth.radiation.r2_kernel,
                                "r2_damping": truth.radiation.r2_damping,
                                "r2_added_mass": truth.radiation.r2_added_mass}
    metrics.update(_controller_metrics(allseg, single_ctrl, filters, models, truth.dof_names, sensors, dt))
    metrics["least_stable_frequency"] = {"uncontrolled": worst.pop("uncontrolled"), **worst}
    metrics["segments"] = segs
    metrics["single_segment"] = single
    return Evaluation(t, truth.dof_names, disp, vel, force, margins, allseg, truth, freqs, fwave, metrics,
                      tuple(designs))


def _metrics(t, names, disp, vel, force, margins, dt) -> dict[str, Any]:
    out: dict[str, Any] = {"strategies": {}}
    base = disp["uncontrolled"]
    for s in disp:
        d, v, f = disp[s], vel[s], force[s]
        rms = np.sqrt(np.mean(d**2, axis=1))
        rec = {
            "stable": bool(np.all(np.isfinite(d))),
            "stability_margin": margins[s],
            "rms": {nm: float(x) for nm, x in zip(names, rms)},
            "max": {nm: float(x) for nm, x in zip(names, np.max(np.abs(d), axis=1))},
            "rms_velocity": {nm: float(x) for nm, x in zip(names, np.sqrt(np.mean(v**2, axis=1)))},
            "rms_reduction": {nm: float(1 - x / y) if y > 0 else None
                              for nm, x, y in zip(names, rms, np.sqrt(np.mean(base**2, axis=1)))},
            "force_rms": {nm: float(x) for nm, x in zip(names, np.sqrt(np.mean(f**2, axis=1)))},
            "force_peak": {nm: float(x) for nm, x in zip(names, np.max(np.abs(f), axis=1))},
            "power_mean": float(np.mean(np.sum(np.abs(f * v), axis=0))),
            "power_peak": float(np.max(np.sum(np.abs(f * v), axis=0))),
        }
        out["strategies"][s] = rec
    return out
