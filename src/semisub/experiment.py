"""One truth-plant experiment, shared by ``semisub evaluate`` and ``semisub sweep``.

* :class:`Experiment` — the independent truth plant of a :class:`~semisub.plant.Plant` (Cummins
  radiation memory, wave-frequency filters on the unmoored DOFs, its zero-order hold at
  ``evaluation.time_step``), built once;
* :class:`SeaState` — what a sea state adds and every strategy in it shares, independent of any
  seed: the truth sea's components and force phasors (Eq. 3.15), the sensors' clean RMS and noise,
  the uncontrolled statistics, the sea's force model, and each strategy's design, built once;
* :data:`STRATEGIES` — the registry: each strategy written once, a function of the experiment and
  the sea state returning its controller as a function of one effort scalar, with its default
  effort;
* :func:`loop_statistics` — the exact steady-state statistics of a loop (waves and sensor noise),
  with one rule for unstable loops: a loop with a non-positive stability margin has no steady
  state, so it has no RMS (every one is None) and only its margin is reported.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from .config import Config
from .conventions import STRATEGIES as STRATEGY_NAMES
from .control.h2 import compensator, kalman_predictor_gain, lqr_gain
from .control.multisegment import BandFilter, design_filter_bank
from .design import SegmentDesign, actuator_set, check_dead_times, design_segment
from .errors import ConfigError, DesignError, ModelError, keyed
from .dynamics.eom import unmoored_dofs
from .observer import measurement_matrix
from .pipeline import REMEDY, SegmentModel, negative_damping_hint
from .plant import Plant
from .records import StatisticsSettings, base_moment_del
from .scenario import noise_rms_rule
from .sea import equal_frequency_partition
from .sea.shaping import combined, fit_line_force_model, fit_shaping_filter
from .settings import CaseSettings
from .simulate.devices import device_block, end_stops, in_series, input_matrix
from .simulate.discrete import DiscreteSystem, zoh
from .simulate import frequency
from .simulate.frequency import (grid_resolution, noise_covariance, sinusoid_covariance,
                                 sinusoid_response, static_state)
from .strategies import (WholeSeaImsc, h2_bound_controller, h2_problem, imsc_controller, performance_rows,
                         resonant_frequency, whole_sea_imsc)
from .truth import TruthPlant, build_truth_plant
from .truth.cummins import wave_forces


def relative_settings(settings: CaseSettings, ref: SegmentModel, where: str | None = None) -> CaseSettings:
    """The reference segment's absolute targets re-expressed relative to its own open loop.

    A real mode's ``closed_loop_eigenvalue`` becomes a ``closed_loop_ratio`` (−0.0400/−0.0276 at
    the Chapter 5 segment), a pair's ``target_real_part`` a ``real_part_shift``, an absolute
    observer ``eigenvalue`` a ``shift``; weights, damping-ratio targets and settings that are
    already relative stay as they are.  Designed with these on another segment, each mode keeps
    its relation to its own open loop there (the rule by which ``evaluate`` carries one design
    across the segments).

    Parameters
    ----------
    settings : CaseSettings
        the reference segment's.
    ref : SegmentModel
        the reference segment.
    where : str or None
        where the settings are carried to (``"segment 4 (Ω = 0.809 rad/s)"``): a
        carried mode target beyond that model's reach is taken at 95 % of the reach and said, not
        refused (:attr:`semisub.requests.ModeRequest.carried`; the configuration asked for it at the
        design segment, where it holds).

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
        requests.append(replace(r, carried=where) if where else r)
    targets = []
    for t in settings.observer.targets:
        if t.eigenvalue is not None:
            t = replace(t, eigenvalue=None, shift=complex(t.eigenvalue) - ol(t.label))
        targets.append(t)
    return replace(settings, control=replace(settings.control, requests=tuple(requests)),
                   observer=replace(settings.observer, targets=tuple(targets)))


def _check_truth_grid(cfg: Config, partition) -> None:
    """The truth grid resolves the partition (checked before the hydrodynamics are computed)."""
    ev = cfg.evaluation
    lo, hi = ev.truth_frequency_range
    widths = [b - a for a, b in zip(partition.edges[:-1], partition.edges[1:]) if np.isfinite(b) and a > 0]
    dw = (hi - lo) / ev.truth_components
    if widths and dw > min(widths):
        raise ConfigError(
            f"evaluation.truth_components = {ev.truth_components} is not allowed: its spacing "
            f"{dw:.4g} rad/s is coarser than the narrowest segment ({min(widths):.4g} rad/s); "
            "the truth grid must resolve the partition"
        )


def _check_truth_range(cfg: Config, source: str, hlo: float, hhi: float) -> None:
    """The truth sea and ``evaluation.whole_sea_frequency`` within the hydrodynamic data."""
    ev = cfg.evaluation
    if ev.whole_sea_frequency is not None and not hlo <= ev.whole_sea_frequency <= hhi:
        raise ConfigError(
            f"evaluation.whole_sea_frequency = {ev.whole_sea_frequency} is not allowed: it must lie within "
            f"the {source} hydrodynamic data [{hlo:.4g}, {hhi:.4g}] rad/s (or leave it unset: the resonance)")
    lo, hi = ev.truth_frequency_range
    if lo < hlo or hi > hhi:
        raise ConfigError(
            f"evaluation.truth_frequency_range = [{lo}, {hi}] is not allowed: it must lie within "
            f"the {source} hydrodynamic data [{hlo:.4g}, {hhi:.4g}] rad/s: narrow it, or "
            f"{REMEDY.get(source, 'use hydrodynamics covering it')}"
            + (" as examples/whole_spectrum.toml does" if source == "fitted" else "")
        )


def truth_sea(cfg: Config, hydro, spectrum, partition) -> tuple[NDArray, NDArray]:
    """The truth sea: ``evaluation.truth_components`` equal-frequency components over
    ``evaluation.truth_frequency_range`` (centres [rad/s], amplitudes [m]), checked against the
    hydrodynamic data and the partition first."""
    ev = cfg.evaluation
    lo, hi = ev.truth_frequency_range
    _check_truth_range(cfg, hydro.source, *hydro.frequency_range)
    _check_truth_grid(cfg, partition)
    fine = equal_frequency_partition(spectrum, ev.truth_components, lo, hi)
    return fine.centres, fine.amplitudes


def truth_loop(truth_d: DiscreteSystem, ctrl: DiscreteSystem, c_meas: NDArray) -> DiscreteSystem:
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


def loop_margin(a: NDArray, dt: float, ev: NDArray | None = None) -> tuple[float, float]:
    """Smallest distance from instability, −max Re(log λ)/T (λ = 1 exactly left out), and the
    frequency [rad/s] of the least stable eigenvalue (``ev``: the eigenvalues of ``a``, if known)."""
    ev = linalg.eigvals(a) if ev is None else ev
    ev = ev[np.abs(ev - 1.0) > 1e-9]
    if not ev.size:
        return float("inf"), 0.0
    k = int(np.argmax(np.abs(ev)))
    return float(-np.log(np.abs(ev[k])) / dt), float(abs(np.angle(ev[k])) / dt)


def _measurement_matrix(truth: TruthPlant, sensors: tuple[str, ...]) -> NDArray:
    c_meas = np.zeros((len(sensors), truth.a.shape[0]))
    for k, s in enumerate(sensors):
        c_meas[k, truth.dof_names.index(s)] = 1.0
    return c_meas


def _augmented_truth(truth: TruthPlant, free: list[int], omega_c: float) -> tuple[NDArray, NDArray, dict[int, int]]:
    """The truth plant with a wave-frequency filter on each unmoored DOF's velocity.

    ``ÿ + √2 ω_c ẏ + ω_c² y = u̇_j`` gives ``ẏ = s²/(s² + √2 ω_c s + ω_c²) u_j``: the DOF's
    displacement above ω_c (a second-order Butterworth high-pass), which velocity sensors can
    see; what it removes from the displacement is the drift.  Returns A, B and the state row of
    each filtered displacement.
    """
    nx, n = truth.a.shape[0], truth.n_dof
    k = 2 * len(free)
    a = np.zeros((nx + k, nx + k))
    a[:nx, :nx] = truth.a
    rows = {}
    for i, j in enumerate(free):
        r = nx + 2 * i
        a[r, r + 1] = 1.0
        a[r + 1, r] = -omega_c**2
        a[r + 1, r + 1] = -np.sqrt(2) * omega_c
        a[r + 1, j] = 1.0
        rows[j] = r + 1
    b = np.vstack([truth.b, np.zeros((k, n))])
    return a, b, rows


def tower_base_row(beam, n: int, n_rigid: int, nx: int) -> NDArray | None:
    """The tower-base bending moment as a row over ``[truth state (nx); force (n)]``: the beam's
    clamp reaction (``BeamModel.base_moment``) on the beam displacements, rows n + n_rigid … 2n of
    the truth state ``[u̇; u; …]``; None without a superstructure."""
    if beam.base_moment is None or n <= n_rigid:
        return None
    row = np.zeros(nx + n)
    row[n + n_rigid : 2 * n] = beam.base_moment
    return row


class TruthSystem(NamedTuple):
    """The truth plant with a wave-frequency filter on each unmoored DOF, discretised at
    ``evaluation.time_step``, and the measured velocities."""

    plant: TruthPlant
    free: list[int]
    a: NDArray
    b: NDArray
    wf_rows: dict[int, int]
    discrete: DiscreteSystem
    sensors: tuple[str, ...]
    c_meas: NDArray


def truth_system(cfg: Config, platform, beam, hydro, omega_c: float) -> TruthSystem:
    """:func:`build_truth_plant` (``evaluation.radiation_order``) with :func:`_augmented_truth` at
    ``omega_c`` [rad/s], its zero-order hold and the sensors' velocity rows."""
    ev = cfg.evaluation
    with keyed(order="evaluation.radiation_order"):
        truth = build_truth_plant(platform, beam, hydro, order=ev.radiation_order)
    n, nr = truth.n_dof, truth.n_rigid
    free = unmoored_dofs(truth.stiffness, nr)
    a_t, b_t, wf_rows = _augmented_truth(truth, free, omega_c)
    nx = a_t.shape[0]
    sensors = tuple(cfg.observer.sensors or truth.dof_names)
    c_meas = np.hstack([_measurement_matrix(truth, sensors), np.zeros((len(sensors), nx - truth.a.shape[0]))])
    phi, gam = zoh(a_t, ev.time_step)
    discrete = DiscreteSystem(phi, gam @ b_t, np.eye(nx), np.zeros((nx, n)), ev.time_step)
    return TruthSystem(truth, free, a_t, b_t, wf_rows, discrete, sensors, c_meas)


def sea_phasors(hydro, platform, n: int, freqs: NDArray, amps: NDArray) -> tuple[NDArray, NDArray]:
    """Excitation per unit amplitude on the rigid DOFs (C, nr) and each component's force phasor
    on all N DOFs (C, N), Eq. (3.15)."""
    exc = np.array([np.asarray(hydro.excitation(w))[platform.indices] for w in freqs])
    phasors = np.zeros((freqs.size, n), complex)
    phasors[:, : exc.shape[1]] = exc * amps[:, None]
    return exc, phasors


def sea_force_model(cfg: Config, freqs: NDArray, amps: NDArray, exc: NDArray):
    """The sea's force as a rational model (:func:`fit_shaping_filter`, ``evaluation.shaping_resonators``)."""
    dw = float(freqs[1] - freqs[0]) if freqs.size > 1 else 1.0
    with keyed(resonators="evaluation.shaping_resonators"):
        return fit_shaping_filter(freqs, amps**2 / (2 * dw), exc, cfg.evaluation.shaping_resonators)


def _force_centroids(freqs: NDArray, amps: NDArray, exc: NDArray, dofs) -> dict[str, float]:
    """Centroid frequency ∫ω S_F dω / ∫S_F dω of the sea's force on each rigid DOF [rad/s]:
    where a real (drift) mode's owner model is built."""
    s = np.abs(exc) ** 2 * (amps**2)[:, None]
    tot = s.sum(axis=0)
    return {d: float((freqs @ s[:, k]) / tot[k]) if tot[k] > 0 else float(np.mean(freqs)) for k, d in enumerate(dofs)}


def _force_reference(truth: TruthPlant, wave_rms: NDArray) -> NDArray:
    """Reference force per actuator for the H2 weighting: the RMS wave force on each rigid DOF,
    and on a beam DOF the force that gives it the acceleration the first rigid DOF's wave force
    gives the platform (M_jj/M_11 of it)."""
    nr = truth.n_rigid
    ref = np.empty(truth.n_dof)
    ref[:nr] = np.maximum(wave_rms[:nr], 1e-12 * max(float(wave_rms[:nr].max()), 1.0))
    diag = np.diag(truth.mass)
    ref[nr:] = ref[0] * diag[nr:] / diag[0]
    return ref


def lqg_controller(model: SegmentModel, sensors: tuple[str, ...], noise_rms: NDArray, dt: float,
                   r_weight: float, force_variance: NDArray, period: float) -> DiscreteSystem:
    """Centralised discrete LQG on the design model at Ω, with a force on every DOF (a mass
    damper's stroke included) whatever ``control.actuators`` names (restricted to named actuators
    its regulator Riccati equation loses stabilisability where an unmoored DOF's drift is out of
    their reach: not designed yet, issue 24) and the same sensors: LQR with Q = I·T in x = Lᵀx*, R = r I·T (``solve_discrete_are``) and a
    predictor Kalman filter with force noise on the platform DOFs (the waves' variance over one
    peak period) and the sensors' noise variance.  Designed in discrete time at T, so it is
    stable on its design model whatever its bandwidth.

    Parameters
    ----------
    model : SegmentModel
        the design model.
    sensors : tuple of str
        measured velocities.
    noise_rms : (ℓ,)
        measurement-noise RMS per sensor.
    dt : float [s]
        sampling interval.
    r_weight : float
        the control weight r of R = r M⁻¹ T.
    force_variance : (N,)
        wave-force variance per DOF [N², (N·m)²].
    period : float [s]
        the correlation time the force noise is spread over.

    Returns
    -------
    DiscreteSystem
        inputs w (ℓ), outputs F (N).
    """
    ss = model.state_space
    n = model.eom.n_dof
    b, x_of = ss.force_input(), ss.to_physical(np.eye(2 * n))
    c = measurement_matrix(model.eom.dof_names, sensors) @ x_of
    phi, gam = zoh(ss.a, dt)
    bd = gam @ b
    q = np.eye(2 * n) * dt
    # Effort weighted by the accelerations it causes, R = r M⁻¹: a newton on the 393 kg beam
    # costs what it does to the beam, not what it would do to the 1.1e8 kg platform.
    r = r_weight * linalg.inv(model.eom.mass) * dt
    k = lqr_gain(phi, bd, q, 0.5 * (r + r.T))
    nr = model.eom.n_rigid
    w = np.zeros((n, n))
    w[:nr, :nr] = np.diag(np.maximum(force_variance[:nr], 1.0) * period / dt)
    qn = bd @ w @ bd.T
    v = np.diag(np.maximum(noise_rms, 1e-12) ** 2)
    # velocity sensors cannot see an unmoored DOF's position (eigenvalue 1 of Φ)
    free = unmoored_dofs(model.eom.stiffness, nr)
    l = kalman_predictor_gain(phi, c, qn, v, unseen=x_of[[n + j for j in free]])
    # x̂(k+1) = (Φ − B_d K − L C) x̂ + L w,  F = −K x̂   (x̂ in x = Lᵀx* coordinates)
    return compensator(phi, bd, c, k, l, dt)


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


def segment_models(plant: Plant, segs: list[int], single: int) -> list[SegmentModel]:
    """One model per segment: explicit overrides, else the single segment's rules transferred
    (:func:`relative_settings`)."""
    from .config import apply_overrides, config_from_dict

    cfg = plant.cfg
    ref = plant.model(single)
    overrides: dict[int, list[str]] = {}
    for o in cfg.evaluation.segment_overrides:
        overrides.setdefault(o.segment, []).extend(o.set)
    models = []
    for s in segs:
        if s in overrides:  # an override may change any key: its own configuration and plant
            try:
                cfg_s = config_from_dict(apply_overrides(cfg.model_dump(mode="json"), overrides[s],
                                                          source="evaluation.segment_overrides.set"))
            except ConfigError as exc:
                raise ConfigError(f"evaluation.segment_overrides (segment {s}): {exc}") from None
            models.append(Plant(cfg_s).model(s))
            continue
        m0 = plant.model(s)
        models.append(m0 if s == single else replace(m0, settings=relative_settings(
            ref.settings, ref, f"segment {s} (Ω = {m0.omega:.4g} rad/s)")))
    return models


# ---------------------------------------------------------------- statistics: one rule

@dataclass(frozen=True)
class LoopStatistics:
    """The exact steady state of one loop on the truth plant in one sea state.

    Attributes
    ----------
    stability_margin : float [1/s]
        −max Re(log z)/T of the loop (> 0: stable).
    least_stable_frequency : float [rad/s]
        where the least stable eigenvalue lies.
    covariance : (nx + N, nx + N) or None
        Over ``[truth state; control force]``: the sea's components plus the sensors' noise;
        None for an unstable loop (it has no steady state).
    response : (C, nx + N) complex or None
        each sea component's phasor of the same vector (the
        spectra behind spectral moments); None for an unstable loop.
    grid : (error, ω_r, σ, Δ) or None
        the loop's least resolved resonance inside the sea's band
        (:func:`semisub.simulate.frequency.grid_resolution`): the share by which its variance may
        depend on where the components fall; None when every one is resolved.
    """

    stability_margin: float
    least_stable_frequency: float
    covariance: NDArray | None
    response: NDArray | None
    grid: tuple[float, float, float, float] | None = None
    quantities: dict[str, NDArray] | None = field(default=None, repr=False, compare=False)
    """The rows of the named quantities (``"pitch"``, ``"q1_velocity"``, ``"tower_base_moment"``,
    ``"force_pitch"``), when the loop came from :meth:`Experiment.statistics`: ``st.rms("pitch")``."""

    def _row(self, row) -> NDArray:
        if not isinstance(row, str):
            return np.asarray(row, float)
        if not self.quantities:
            raise ValueError(f"a quantity by name ({row!r}) needs statistics from Experiment.statistics; give a row of "
                             "[truth state; force] (Experiment.row) instead")
        if row not in self.quantities:
            raise ValueError(f"quantity {row!r} is not one of this loop's: {', '.join(self.quantities)}")
        return self.quantities[row]

    @property
    def stable(self) -> bool:
        """It has a steady state with statistics: a positive margin and a covariance (an
        ill-conditioned loop, :func:`_check_positive`, has none)."""
        return self.stability_margin > 0 and self.covariance is not None

    def rms(self, row: "NDArray | str") -> float | None:
        """RMS of the linear combination ``row`` of ``[truth state; force]``, or of a quantity by name
        (:attr:`quantities`); None: unstable."""
        row = self._row(row)
        if self.covariance is None:
            return None
        return float(np.sqrt(max(float(row @ self.covariance @ row), 0.0)))

    def std(self) -> NDArray | None:
        """RMS of every entry of ``[truth state; force]`` (None: unstable)."""
        return None if self.covariance is None else np.sqrt(np.maximum(np.diag(self.covariance), 0.0))


def _wave_loop(truth: "TruthSystem", state: "SeaState", ctrl: DiscreteSystem | None):
    """The loop of ``ctrl`` on the truth plant (None: the plant alone), its margin and least stable
    frequency, and each sea component's phasor of ``[truth state; force]`` (None: unstable)."""
    n = truth.plant.n_dof
    if ctrl is None:
        sys, ell = truth.discrete, 0
    else:
        sys, ell = truth_loop(truth.discrete, ctrl, truth.c_meas), truth.c_meas.shape[0]
    ev = linalg.eigvals(sys.a)
    margin, where = loop_margin(sys.a, sys.dt, ev)
    if margin <= 0:
        return sys, margin, where, None, (ev, None)
    wave = np.hstack([state.phasors, np.zeros((state.phasors.shape[0], ell))])
    resp = sinusoid_response(sys, state.freqs, wave)
    if ctrl is None:
        resp = np.hstack([resp, np.zeros((resp.shape[0], n))])  # no control force
    return sys, margin, where, resp, (ev, wave)


def loop_statistics(truth: "TruthSystem", state: "SeaState", ctrl: DiscreteSystem | None,
                    reported: NDArray | None = None, resolution: bool = True, label: str = "this loop",
                    remedy: str = "fewer actuators or observed modes make the loop smaller") -> LoopStatistics:
    """Waves (each component exactly, :func:`sinusoid_response`) and, with a controller, the
    sensors' white noise (:func:`noise_covariance`) through the loop; an unstable loop gets its
    margin only (module docstring).  ``label`` names the loop and ``remedy`` what shrinks it, in
    the warning for a steady state that lost its accuracy."""
    n = truth.plant.n_dof
    sys, margin, where, resp, (ev, wave) = _wave_loop(truth, state, ctrl)
    if resp is None:
        return LoopStatistics(margin, where, None, None)
    cov = sinusoid_covariance(resp)
    grid = None
    if reported is not None and resolution:
        grid = grid_resolution(sys, ev, state.freqs, wave, reported, np.einsum("ij,jk,ik->i", reported, cov, reported))
    if ctrl is not None:
        noise = noise_covariance(sys, linalg.block_diag(np.zeros((n, n)), np.diag(state.noise_rms**2)))
        rows = np.eye(noise.shape[0]) if reported is None else reported
        try:
            _check_positive(np.einsum("ij,jk,ik->i", rows, noise, rows), np.einsum("ij,jk,ik->i", rows, cov, rows),
                            sys.a.shape[0], remedy)
        except DesignError as exc:  # no statistics rather than wrong ones
            logging.getLogger(__name__).warning("%s: %s; it has no statistics", label, exc)
            return LoopStatistics(margin, where, None, None)
        cov = cov + noise
    return LoopStatistics(margin, where, cov, resp, grid)


def _check_positive(noise: NDArray, waves: NDArray, states: int,
                    remedy: str = "fewer actuators or observed modes make the loop smaller") -> None:
    """The noise part of a reported statistic's steady-state variance is not negative beyond 5 % of
    its variance: a Lyapunov solution that lost its accuracy is refused, not clamped.  (A loop with a
    mode close to the unit circle, the unmoored drift's estimate, carries errors of about 1 % of a
    variance, which the statistics clamp at zero; unreported states, a beam node's rotation rate,
    may carry more.)"""
    bad = noise < -0.05 * (np.abs(waves) + np.abs(noise))
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        raise DesignError(f"the steady-state noise covariance of its {states}-state loop is not positive (variance "
                          f"{noise[k]:.3g} of reported statistic {k}): the Lyapunov solution lost its accuracy; "
                          f"{remedy}")


@dataclass(frozen=True)
class Load:
    """A load on the truth plant beside the first-order waves, independent of them: a mean force on
    every DOF (N,) and a fluctuating part as independent sinusoids at ``frequencies`` (Q,) [rad/s]
    with real force amplitudes (Q, N) (a phase common to a sinusoid's DOFs)."""

    name: str
    mean: NDArray
    frequencies: NDArray
    amplitudes: NDArray
    long_name: str = ""


@dataclass(frozen=True)
class LoadStatistics:
    """One :class:`Load` through one loop (:meth:`Experiment.load_statistics`): the mean of
    ``[truth state; force]`` (None: a loaded DOF has no restoring) and the covariance of the
    fluctuating part."""

    mean: NDArray | None
    covariance: NDArray
    response: NDArray | None = None
    grid: tuple[float, float, float, float] | None = None
    """The loop's least resolved resonance within the load's components (:attr:`LoopStatistics.grid`)."""
    """(Q, nx + N) complex: each sinusoid's phasor of ``[truth state; force]`` (the spectra)."""

    def rms(self, row: NDArray) -> float:
        return float(np.sqrt(max(float(row @ self.covariance @ row), 0.0)))

    def mean_of(self, row: NDArray) -> float | None:
        return None if self.mean is None else float(self.mean @ row)


# ---------------------------------------------------------------- the sea state

_UNSET: Any = object()


@dataclass(eq=False)
class Designs:
    """What a sea state's strategies design, each once, filled as first asked (the one mutable part
    of a :class:`SeaState`; shared by its copies with the drag linearised about a loop)."""

    single_segment: "SegmentDesign | None" = None
    """The single-segment IMSC's design (:func:`single_segment`)."""
    bank: "SegmentBank | None" = None
    """The all-segment scheme's parts (:func:`segment_bank`)."""
    whole_sea: "WholeSeaImsc | None" = None
    """The whole-sea IMSC (:func:`whole_sea`)."""
    builders: dict[str, "Builder"] = field(default_factory=dict)
    """Each strategy's controller as a function of its effort, by name (:func:`controller_builder`)."""
    whole_sea_effort: float | None = None
    """The whole-sea IMSC's default effort when matched (:func:`default_effort`)."""
    single_segment_force: "float | None" = _UNSET
    """The single-segment IMSC's RMS force on the effort DOF (:func:`single_segment_force`; None: unstable)."""

@dataclass(frozen=True, eq=False)
class SeaState:
    """Everything of one sea state that does not depend on a seed or a strategy (built once).

    Attributes
    ----------
    plant : Plant
        the plant in this sea (its segment models).
    freqs, amps : (C,)
        the truth sea's components [rad/s] and amplitudes [m].
    excitation : (C, nr) complex
        excitation per unit amplitude on the rigid DOFs.
    phasors : (C, N) complex
        each component's wave force on every DOF (Eq. 3.15).
    clean_rms : (ℓ,)
        each sensor's RMS without noise, uncontrolled (exact, frequency domain).
    noise_rms : (ℓ,)
        the sensors' noise RMS (``observer.noise_rms`` or ``noise_fraction`` × clean).
    uncontrolled : LoopStatistics
    """

    plant: Plant
    freqs: NDArray
    amps: NDArray
    excitation: NDArray
    phasors: NDArray
    clean_rms: NDArray
    noise_rms: NDArray
    uncontrolled: LoopStatistics
    designs: "Designs" = field(default_factory=lambda: Designs())
    """Each strategy's design in this sea state, once (see :func:`controller_builder`)."""
    cutoff: float = 0.0
    """[rad/s] The truth plant's wave-frequency cut-off (:class:`Experiment`)."""

    @property
    def cfg(self) -> Config:
        return self.plant.cfg

    @cached_property
    def shaping(self):
        """The sea's force on the rigid DOFs as a rational model (:func:`sea_force_model`)."""
        return sea_force_model(self.cfg, self.freqs, self.amps, self.excitation)

    @cached_property
    def design_loads(self) -> tuple[Load, ...]:
        """The loads whose fluctuating part the designs model (``evaluation.loads_in_design``)."""
        if not self.cfg.evaluation.loads_in_design:
            return ()
        return tuple(ld for ld in self.loads.values() if ld.frequencies.size and np.any(ld.amplitudes))

    @cached_property
    def force_model(self):
        """The disturbance the whole-sea force-model observer and the H2 bound model: the waves'
        :attr:`shaping` on the rigid DOFs, with the :attr:`design_loads`' fluctuating force on every
        DOF beside it (:func:`semisub.sea.shaping.fit_line_force_model`, ``evaluation.shaping_resonators``
        centres; the loads' sinusoids below the wave-frequency cut-off, quasi-static to the loop, left
        out) where there are any."""
        if not self.design_loads:
            return self.shaping
        return combined(self.shaping, self.loads_force_model)

    @cached_property
    def loads_force_model(self):
        """The :attr:`design_loads`' fluctuating force as one rational model (None: no such load)."""
        if not self.design_loads:
            return None
        mu = np.concatenate([ld.frequencies for ld in self.design_loads])
        amp = np.vstack([ld.amplitudes for ld in self.design_loads])
        with keyed(resonators="evaluation.shaping_resonators"):
            return fit_line_force_model(mu, amp, self.cfg.evaluation.shaping_resonators, lowest=self.cutoff)

    @property
    def force_variance(self) -> NDArray:
        """The wave force's variance on each DOF, Σ_c |F_c|²/2 [N², (N·m)²]."""
        return np.sum(np.abs(self.phasors) ** 2, axis=0) / 2

    @cached_property
    def loads(self) -> dict[str, Load]:
        """The loads beside the first-order waves in this sea on the truth plant's DOFs: the second-
        order wave drift (``wave_drift``: the mean drift force, Newman's slow drift; where the
        hydrodynamics have a far field), the current's mean drag on the members (``current``) and
        the wind on the rotor (``wind``: its mean thrust and its turbulent thrust ``(dT/dU) u`` at
        the hub; ``[wind]``)."""
        from .loads import DRIFT_DOFS

        p = self.plant
        names = tuple(p.platform.dofs) + p.beam.dof_names
        out: dict[str, Load] = {}
        wd = self.drift
        if wd is not None:
            mean = np.zeros(len(names))
            for k, d in enumerate(DRIFT_DOFS):
                if d in names:
                    mean[names.index(d)] = wd.mean_force[k]
            mu, amp = wd.slow_components(names)
            out["wave_drift"] = Load("wave_drift", mean, mu, amp, "second-order wave drift (mean, Newman slow drift)")
        cur = getattr(p.hydro, "current_force", None)
        if cur is not None and np.any(cur):
            mean = np.zeros(len(names))
            mean[: len(p.platform.indices)] = cur[p.platform.indices]
            out["current"] = Load("current", mean, np.zeros(0), np.zeros((0, len(names))),
                                  "current's mean drag on the members")
        wind = p.wind_load
        if wind is not None:
            out["wind"] = Load("wind", *wind, "wind on the rotor (mean thrust, turbulent thrust)")
        mean = static_load(p.platform, p.beam)
        if mean is not None:
            out["static"] = Load("static", mean, np.zeros(0), np.zeros((0, len(names))),
                                 "net static load at rest (platform.static_load; the tip body's weight on the tower)")
        return out

    @cached_property
    def drift(self):
        """The wave drift of this sea (:func:`semisub.loads.wave_drift`): None where the
        hydrodynamics have no far field (not a BEM solve)."""
        from .loads import wave_drift

        p = self.plant
        if getattr(p.hydro, "far_field", None) is None and getattr(p.hydro, "drift_table", None) is None:
            return None
        return wave_drift(p.platform, p.beam, p.hydro, self.freqs, self.amps)


def static_load(platform, beam) -> NDArray | None:
    """The net static load at rest over the model's DOFs (N,): ``platform.static_load`` on the kept
    rigid DOFs, and on the superstructure's the tip body's offset weight moment
    ``M_y = m_tip g x_tip`` at the tower top, ``M_y u'(L)`` by the Hermite slope there
    (:func:`semisub.structure.beam.attachment_row`).  A moment at the top does the work
    ``M_y (θ + u'(L))``: its rigid share ``M_y θ`` is part of the net ``platform.static_load`` (None:
    the structure in balance at rest, its rigid share balanced by the hull), its elastic share bends
    the tower whatever balances the hull.  None: no such load."""
    from .structure.beam import attachment_row

    f = np.zeros(6) if platform.static_load is None else np.asarray(platform.static_load, float)
    mean = np.concatenate([f[platform.indices], np.zeros(len(beam.dof_names))])
    tip = beam.tip
    if tip is not None and tip.offset[0] != 0.0:
        mean[len(platform.indices):] = tip.mass * platform.gravity * tip.offset[0] * attachment_row(beam, beam.length, 1)
    return mean if np.any(mean) else None


SLOW_TERMS = 2e9
"""Sinusoid-samples beyond which the sum of the loads' sinusoids is said to take a while (about 1e7
terms a second on one core)."""


@dataclass(frozen=True)
class Draws:
    """A time-domain record's random draws of one seed: the sea's phases and the sensors' noise
    (:func:`draw`), the same for ``evaluate`` and ``sweep``."""

    t: NDArray
    """(K,) [s] the record's times."""
    keep: NDArray
    """(K,) bool: the samples after the warm-up, whose statistics are reported."""
    wave: NDArray
    """(N, K) the wave force."""
    start: NDArray
    """(C, N) complex: the periodic state's input phasors of the wave force."""
    noise: NDArray
    """(ℓ, K) the sensors' noise."""
    phases: NDArray
    """(C,) the sea components' phases."""


def draw(exp: "Experiment", state: "SeaState", seed: int, t: NDArray, warmup: float = 0.0) -> Draws:
    """The draws of ``seed`` over the times ``t``: first the sea components' phases (uniform), then
    every sensor's noise (Gaussian, RMS ``state.noise_rms``), from one generator; the wave force
    ``|X| a sin(ωt + ∠X + p)`` and its phasors ``U = −i X a e^{ip}`` (the force is Re(U e^{iωt}))."""
    rng = np.random.default_rng(seed)
    phases = rng.uniform(0, 2 * np.pi, state.freqs.size)
    plant = state.plant
    fwave = wave_forces(plant.hydro, plant.platform.indices, exp.n, state.freqs, state.amps, phases, t)
    start = np.zeros((state.freqs.size, exp.n), complex)
    start[:, : exp.n_rigid] = -1j * state.excitation * (state.amps * np.exp(1j * phases))[:, None]
    noise = rng.standard_normal((len(exp.truth.sensors), t.size)) * state.noise_rms[:, None]
    return Draws(t, t >= warmup, fwave, start, noise, phases)


@dataclass(frozen=True)
class LoadDraws:
    """The loads beside the waves (:attr:`SeaState.loads`) as a time-domain force: their summed mean
    and every sinusoid, ``Re(U e^{iμt})`` with a random phase (:func:`load_draws`)."""

    mean: NDArray       # (N,)
    omega: NDArray      # (P,) [rad/s]
    phasors: NDArray    # (P, N) complex
    static: bool        # whether the mean has a static state (no loaded DOF without restoring)
    free: tuple[int, ...] = ()  # the DOFs without restoring

    def force(self, t: NDArray) -> NDArray:
        """(N, K) at the times ``t``, summed over blocks of sinusoids so that no (P, K) array is held
        (a wind of 1e5 components over a 3-hour record would need 100 GiB at once)."""
        t = np.asarray(t, float)
        out = np.repeat(self.mean[:, None], t.size, axis=1).astype(float)
        block = max(1, int(frequency.STREAM_BYTES // (16 * max(t.size, 1))))
        terms = float(self.omega.size) * t.size
        if terms > SLOW_TERMS:
            logging.getLogger(__name__).warning(
                "the loads' %d sinusoids over %d samples are %.2g terms to sum (about %.0f s here); fewer components "
                "(wind.components) are quicker", self.omega.size, t.size, terms, terms / 1e7)
        for a in range(0, self.omega.size, block):
            w, u = self.omega[a : a + block], self.phasors[a : a + block]
            out += np.real(u.T @ np.exp(1j * np.outer(w, t)))
        return out

    def start(self, omega: NDArray, phasors: NDArray) -> tuple[NDArray, NDArray]:
        """The waves' ``(omega, phasors)`` for :func:`periodic_state` with these loads' (the mean as
        the sinusoid of frequency 0: all of it where it has a static state, else its part on the
        DOFs with restoring, so that only the free DOFs' part starts up)."""
        held = self.mean.copy()
        held[list(self.free)] = 0.0
        w = [omega, self.omega] + ([np.zeros(1)] if np.any(held) else [])
        u = [phasors, self.phasors] + ([held[None, :].astype(complex)] if len(w) == 3 else [])
        return np.concatenate(w), np.vstack(u)


def load_draws(exp: "Experiment", state: SeaState, seed: int) -> LoadDraws | None:
    """The loads of ``state`` with phases of the seed ``[seed, 2]``: drawn apart from the sea's, so that
    a sea without loads keeps its draws (None: no load)."""
    if not state.loads:
        return None
    rng = np.random.default_rng([seed, 2])
    mean = sum(ld.mean for ld in state.loads.values())
    omega = np.concatenate([ld.frequencies for ld in state.loads.values()])
    amp = np.vstack([ld.amplitudes for ld in state.loads.values()])
    phasors = amp * np.exp(1j * rng.uniform(0, 2 * np.pi, omega.size))[:, None]
    free = tuple(sorted(exp.truth.free))
    static = not any(abs(mean[j]) > 0 for j in free)
    return LoadDraws(np.asarray(mean, float), omega, phasors, static, free)


MEMORY_SHARE = 0.4
"""The share of the machine's memory an evaluation's large arrays may take (:func:`check_memory`)."""

KEPT_LOOPS = 8
"""Loops whose frequency-domain responses and time-domain records an evaluation holds at once."""


def memory_budget() -> float:
    """[bytes] :data:`MEMORY_SHARE` of this machine's physical memory (4 GiB where it cannot be read)."""
    import os

    try:
        return MEMORY_SHARE * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 4 * 2.0**30


def check_memory(cfg: Config, outputs: int) -> None:
    """Refuse, before computing, an evaluation whose largest arrays exceed :func:`memory_budget`:
    each loop's phasor of every sea and load component over its ``outputs`` (truth states and
    forces, complex) and its time-domain record (real), for :data:`KEPT_LOOPS` loops; the refusal
    names the key that makes it large and the most it may be for this model."""
    ev, w = cfg.evaluation, cfg.wind
    wind = w.components if w.mean_speed > 0 and w.spectrum != "none" else 0
    steps = ev.duration / ev.time_step
    parts = {"evaluation.truth_components": (ev.truth_components, 16.0 * outputs * KEPT_LOOPS),
             "wind.components": (wind, 16.0 * outputs * KEPT_LOOPS),
             "evaluation.duration": (steps, 8.0 * outputs * KEPT_LOOPS)}
    need = sum(count * per for count, per in parts.values())
    budget = memory_budget()
    if need <= budget:
        return
    key = max(parts, key=lambda k: parts[k][0] * parts[k][1])
    count, per = parts[key]
    rest = need - count * per
    most = max(0.0, (budget - rest) / per)
    shown = {"evaluation.duration": (ev.duration, f"{most * ev.time_step:.4g} s"),
             "evaluation.truth_components": (ev.truth_components, f"{int(most)}"),
             "wind.components": (w.components, f"{int(most)}")}[key]
    raise ConfigError(f"{key} = {shown[0]:g} is not allowed for this model: its {KEPT_LOOPS} loops' responses over "
                      f"{outputs} states and forces would hold about {need / 2**30:.3g} GiB, beyond "
                      f"{budget / 2**30:.3g} GiB ({MEMORY_SHARE:.0%} of this machine's memory); at most {shown[1]} here")


class Experiment:
    """The truth-plant experiment of one plant: built once, then any sea state and any strategy.

    Parameters
    ----------
    plant : Plant
    """

    def __init__(self, plant: Plant) -> None:
        self.plant = plant
        cfg = plant.cfg
        ev = cfg.evaluation
        _check_truth_grid(cfg, plant.partition)  # before the hydrodynamics (a BEM solve) are computed
        if cfg.hydrodynamics.source == "bem":  # the BEM's range is its configured grid
            _check_truth_range(cfg, "bem", *cfg.hydrodynamics.bem_frequencies[:2])
        # the wave-frequency cut-off: a quarter of the truth grid's first component (the grid's
        # centres depend on its range and count only, so every sea state shares the plant)
        first = equal_frequency_partition(plant.spectrum, ev.truth_components, *ev.truth_frequency_range).centres[0]
        self.cutoff = float(first / 4.0)
        _check_truth_range(cfg, plant.hydro.source, *plant.hydro.frequency_range)  # before the radiation fit
        try:
            self.truth = truth_system(cfg, plant.platform, plant.beam, plant.hydro, self.cutoff)
        except ModelError as exc:
            raise ModelError(str(exc) + negative_damping_hint(cfg)) from None
        t = self.truth.plant
        self.names = t.dof_names
        self.n, self.n_rigid = t.n_dof, t.n_rigid
        self.nx = self.truth.discrete.a.shape[0]
        check_memory(cfg, self.nx + self.n)
        self.performance = performance_rows(self.names, self.n_rigid, self.truth.free, self.truth.wf_rows,
                                            "q1" if "q1" in self.names else None)
        self.base_row = tower_base_row(plant.beam, self.n, self.n_rigid, self.nx)
        rows = [self.row(r) for _, r in self.performance] + [self.row(self.nx + k) for k in range(self.n)]
        self.reported_rows = np.array(rows + ([self.base_row] if self.base_row is not None else []))
        """The statistics the reports give (the performance quantities, every force, the tower-base
        moment): a loop whose noise covariance makes one of them negative has none (:func:`_check_positive`)."""
        self.statistics_settings = StatisticsSettings.from_config(cfg)
        """The statistics duration, Wöhler exponent and equivalent frequency of every measurement."""
        rigid = self.names[: self.n_rigid]
        design_model = plant.model(cfg.evaluation.single_segment or cfg.sea.segment)
        self.actuators = actuator_set(design_model)
        check_dead_times(self.actuators, ev.time_step)
        """The actuators every strategy's forces go through (:mod:`semisub.simulate.devices`)."""
        self.actuator_inverse = np.linalg.pinv(input_matrix(self.actuators, self.n))
        """B⁺ (m × N): each actuator's force from the force on the DOFs it delivers."""
        self.devices = device_block(self.actuators, self.n, ev.time_step)
        """Their delay and lag as one discrete system in series with every controller (None: ideal)."""
        self.stops = end_stops(plant.beam.dampers, self.names, ev.time_step)
        self.named_rows = self._named_rows()
        """The one table of quantities, rows of ``[truth state; force]`` by name (``st.rms("pitch")``,
        :class:`semisub.records.LoopRecord`): every DOF's displacement by its name (a mass damper's is
        its stroke), its velocity ``<dof>_velocity``, an unmoored DOF's wave-frequency part
        ``<dof>_wave_frequency``, the force on every DOF ``force_<dof>``, every actuator's force
        ``actuator_<name>`` and the ``tower_base_moment``; the performance quantities among them."""
        # the DOF whose RMS force the strategies are compared at: the pitch moment, or with named
        # actuators the pitch among them, else the first's (an active mass damper: its stroke's
        # force; a thruster: the axis it pushes along)
        acts = tuple(design_model.settings.control.actuators)
        if "pitch" in acts or not acts:
            self.effort_dof = "pitch" if "pitch" in rigid else rigid[-1]
        else:
            col = np.abs(self.actuators[0].column)
            axes = [k for k, d in enumerate(self.names) if d in ("surge", "sway", "heave") and col[k] > 0]
            self.effort_dof = self.names[max(axes, key=lambda k: col[k]) if axes else int(np.argmax(col))]
        self._states: dict[str, SeaState] = {}

    def _named_rows(self) -> dict[str, NDArray]:
        n, nx, names = self.n, self.nx, self.names
        rows = {**{d: self.row(n + k) for k, d in enumerate(names)},
                **{f"{d}_velocity": self.row(k) for k, d in enumerate(names)},
                **{f"{names[j]}_wave_frequency": self.row(r) for j, r in self.truth.wf_rows.items()},
                **{f"force_{d}": self.row(nx + k) for k, d in enumerate(names)},
                **{f"actuator_{a.name}": self.actuator_row(j) for j, a in enumerate(self.actuators)},
                **({"tower_base_moment": self.base_row} if self.base_row is not None else {})}
        for q, r in self.performance:  # the performance quantities are the table's, under the same names
            if q not in rows or not np.array_equal(rows[q], self.row(r)):
                raise ModelError(f"the performance quantity {q!r} is not the quantity of that name")
        return rows

    @property
    def cfg(self) -> Config:
        return self.plant.cfg

    @cached_property
    def without_dampers(self) -> "Experiment":
        """The same experiment on the plant without its mass dampers (:meth:`Plant.without_dampers`;
        this one where there are none), built once: the reference a passive damper is judged against."""
        bare = self.plant.without_dampers()
        return self if bare is self.plant else Experiment(bare)

    def sea_state(self, plant: Plant | None = None) -> SeaState:
        """The sea state of ``plant`` (default: the configuration's own sea), built once."""
        plant = plant or self.plant
        key = plant.cfg.sea.model_dump_json()
        if key not in self._states:
            self._states[key] = self._build_state(plant)
        return self._states[key]

    def _build_state(self, plant: Plant) -> SeaState:
        cfg = plant.cfg
        freqs, amps = truth_sea(cfg, plant.hydro, plant.spectrum, plant.partition)
        exc, phasors = sea_phasors(plant.hydro, plant.platform, self.n, freqs, amps)
        empty = SeaState(plant, freqs, amps, exc, phasors, np.zeros(0), np.zeros(len(self.truth.sensors)),
                         LoopStatistics(0.0, 0.0, None, None), cutoff=self.cutoff)
        unc = loop_statistics(self.truth, empty, None, self.reported_rows)
        sd = unc.std()
        if sd is None:  # the open-loop model was checked stable; the truth plant must be too
            raise DesignError(f"the uncontrolled truth plant is unstable (margin {unc.stability_margin:.3g} 1/s): "
                              "check the radiation fit (evaluation.radiation_order)")
        c = self.truth.c_meas
        clean = np.sqrt(np.maximum(np.diag(c @ unc.covariance[: self.nx, : self.nx] @ c.T), 0.0))
        o = cfg.observer
        noise = noise_rms_rule(o.noise_rms, o.noise_fraction, self.truth.sensors, clean)
        return replace(empty, clean_rms=clean, noise_rms=noise, uncontrolled=unc, designs=Designs())

    def statistics(self, state: SeaState, ctrl: DiscreteSystem | None, name: str = "a loop",
                   resolution: bool = False) -> LoopStatistics:
        """:func:`loop_statistics` of ``ctrl`` (None: uncontrolled) in ``state``; ``name`` (the
        strategy) names it in a warning; ``resolution``: also judge the sea's grid against the loop's
        resonances (:attr:`LoopStatistics.grid`; the uncontrolled loop's is always judged), which the
        effort sweeps' many loops do not need."""
        if ctrl is None:
            return replace(state.uncontrolled, quantities=self.named_rows)
        delayed = [a for a in self.actuators if a.dead_time > 0]
        remedy = ("a shorter control.dead_time (its delay lines are "
                  f"{sum(a.delay_samples(self.cfg.evaluation.time_step) for a in delayed)} of the states) or fewer "
                  "actuators make the loop smaller" if delayed else
                  "fewer actuators (control.actuators) or observed modes (observer.targets) make the loop smaller")
        return replace(loop_statistics(self.truth, state, ctrl, self.reported_rows, resolution, label=f"strategy {name}",
                                       remedy=remedy), quantities=self.named_rows)

    def load_statistics(self, state: SeaState, ctrl: DiscreteSystem | None, load: "Load",
                        resolution: bool = False) -> "LoadStatistics | None":
        """A load beside the first-order waves (:attr:`SeaState.loads`) through the loop of ``ctrl``
        (None: uncontrolled): the mean of ``[truth state; force]`` under its mean force (the loop's
        static gain; None where a loaded DOF has no restoring) and the covariance of the response to
        its fluctuating part (independent sinusoids).  None: an unstable loop."""
        n = self.n
        if ctrl is None:
            sys, ell = self.truth.discrete, 0
        else:
            sys, ell = truth_loop(self.truth.discrete, ctrl, self.truth.c_meas), self.truth.c_meas.shape[0]
        ev = linalg.eigvals(sys.a)
        if loop_margin(sys.a, sys.dt, ev)[0] <= 0:
            return None
        mean = None
        free = set(self.truth.free)
        if not any(abs(load.mean[j]) > 0 for j in free):
            u = np.concatenate([load.mean, np.zeros(ell)])
            s0 = static_state(sys, u, [n + j for j in sorted(free)])  # a free DOF's position held at zero
            if s0 is not None:
                mean = sys.c @ s0 + sys.d @ u
                if ctrl is None:
                    mean = np.concatenate([mean, np.zeros(n)])
        if load.frequencies.size:
            amp = np.hstack([load.amplitudes.astype(complex), np.zeros((load.frequencies.size, ell))])
            resp = sinusoid_response(sys, load.frequencies, amp)
        else:
            resp = np.zeros((0, sys.c.shape[0]), complex)
        if ctrl is None:
            resp = np.hstack([resp, np.zeros((resp.shape[0], n))])
        cov = sinusoid_covariance(resp)
        rows = self.reported_rows
        amp_in = np.hstack([load.amplitudes.astype(complex), np.zeros((load.frequencies.size, ell))])
        # judged against what a reader sees of each statistic: the load's variance beside the waves'
        # (the uncontrolled sea's): a resonance the load barely drives is no error worth a word
        var = np.einsum("ij,jk,ik->i", rows, cov, rows)
        unc = state.uncontrolled.covariance
        if unc is not None and unc.shape == cov.shape:
            var = var + np.einsum("ij,jk,ik->i", rows, unc, rows)
        grid = grid_resolution(sys, ev, load.frequencies, amp_in, rows, var) \
            if resolution and load.frequencies.size else None
        return LoadStatistics(mean, cov, resp, grid)

    def with_drag(self, state: SeaState, lin, fluid=None) -> tuple["TruthSystem", SeaState]:
        """The truth system and sea state with the members' drag linearised as ``lin`` in place of
        the plant's (:class:`semisub.hydro.morison.DragLinearisation`): the damping ``Σ TᵀPBPT`` in
        the truth plant's velocity block (``−M⁻¹ΔC``) and the drag's excitation in the sea's phasors;
        the radiation memory, the mass and the stiffness are the plant's (``fluid``: the model's
        ``fluid_relative_velocity`` at the sea's frequencies, if already known)."""
        h = self.plant.hydro
        model, idx, nr, n = h.model, self.plant.platform.indices, self.n_rigid, self.n
        sel = np.ix_(idx, idx)
        dc = np.zeros((n, n))
        dc[:nr, :nr] = (model.damping(lin) - h.viscous_damping)[sel]
        minv = np.linalg.inv(self.truth.plant.mass)
        a = self.truth.a.copy()
        a[:n, :n] -= minv @ dc
        phi, gam = zoh(a, self.cfg.evaluation.time_step)
        d = self.truth.discrete
        truth = self.truth._replace(a=a, discrete=DiscreteSystem(phi, gam @ self.truth.b, d.c, d.d, d.dt))
        fluid = model.fluid_relative_velocity(state.freqs) if fluid is None else fluid
        dx = (model.drag_excitation(state.freqs, lin, fluid) - model.drag_excitation(state.freqs, h.linearisation, fluid))[:, idx]
        exc = state.excitation + dx
        phasors = state.phasors.copy()
        phasors[:, :nr] = exc * state.amps[:, None]
        return truth, replace(state, excitation=exc, phasors=phasors, designs=state.designs)

    def _rigid_velocity(self, state: SeaState, resp: NDArray) -> NDArray:
        """(C, 6) the platform's rigid velocity per unit wave amplitude from a loop's phasors ``resp``
        of ``[truth state; force]`` (the kept DOFs' velocities lead the state; zero where a
        component has no amplitude)."""
        vel = np.zeros((state.freqs.size, 6), complex)
        amp = np.where(state.amps > 0, state.amps, 1.0)[:, None]  # per unit amplitude, semisub's phasors
        vel[:, self.plant.platform.indices] = np.where(state.amps[:, None] > 0, resp[:, :self.n_rigid] / amp, 0.0)
        return vel

    def self_consistent_drag(self, state: SeaState, ctrl: DiscreteSystem | None, *, tol: float = 1e-3,
                             max_iter: int = 60, relax: float = 0.5):
        """The members' drag linearised about the loop of ``ctrl``'s own response on the truth plant
        (not the uncontrolled one's): a fixed point of the equivalent drag
        (:meth:`semisub.hydro.morison.MorisonModel.drag_coefficients`) and the closed loop's rigid
        velocities in the truth sea, from the plant's linearisation.  Returns ``(statistics of the
        loop with it, its DragLinearisation, steps)``; None where the plant has no members or the
        loop has no statistics on the way (unstable)."""
        h = self.plant.hydro
        model = getattr(h, "model", None)
        if model is None:
            return None
        lin = h.linearisation
        st = self.statistics(state, ctrl)
        if not st.stable:
            return None
        resp = st.response
        scale = lin.largest()
        fluid = model.fluid_relative_velocity(state.freqs)  # the same in every step
        for it in range(1, max_iter + 1):
            # the iteration needs the waves' phasors only; the noise's steady state once, at the end
            new = model.linearise(state.amps, state.freqs, self._rigid_velocity(state, resp), fluid)
            change = new.change(lin, scale)
            lin = lin.toward(new, relax)
            truth, sea = self.with_drag(state, lin, fluid)
            _, _, _, resp, _ = _wave_loop(truth, sea, ctrl)
            if resp is None:
                return None
            if change <= tol:
                st = loop_statistics(truth, sea, ctrl, self.reported_rows if ctrl is not None else None,
                                     resolution=False)
                return (st, lin, it) if st.stable else None
        raise DesignError(f"the members' drag linearised about this loop did not settle in {max_iter} steps "
                          f"(last relative change {change:.3g})")

    def drag_harmonics(self, state: SeaState, ctrl: DiscreteSystem | None, lin=None) -> NDArray | None:
        """The covariance of ``[truth state; force]`` that the quadratic drag's second- and third-order
        terms (and its ends' fifth order and up) (:mod:`semisub.hydro.harmonics`, what its linearisation leaves out) add through the loop
        of ``ctrl`` (None: uncontrolled), the drag linearised as ``lin`` (None: the plant's, about the
        uncontrolled response; else :meth:`with_drag`'s truth plant with it) and the platform moving
        as that loop makes it.  None: no members or quadratic drag, or an unstable loop."""
        from .hydro.harmonics import harmonic_force

        h = self.plant.hydro
        model = getattr(h, "model", None)
        if model is None:
            return None
        truth, sea = (self.truth, state) if lin is None else self.with_drag(state, lin)
        sys, _, _, resp, _ = _wave_loop(truth, sea, ctrl)
        if resp is None:
            return None
        idx, nr, n = self.plant.platform.indices, self.n_rigid, self.n
        hf = harmonic_force(model, sea.freqs, sea.amps, self._rigid_velocity(sea, resp), idx)
        p = resp.shape[1]
        if not hf.frequency.size:
            return np.zeros((p, p))
        ell = sys.b.shape[1] - n
        unit = np.zeros((nr, n + ell))
        unit[:, :nr] = np.eye(nr)
        gain = sinusoid_response(sys, np.repeat(hf.frequency, nr), np.tile(unit, (hf.frequency.size, 1)))
        gain = gain.reshape(hf.frequency.size, nr, -1)                         # (B, nr, outputs)
        if ctrl is None:
            gain = np.concatenate([gain, np.zeros((*gain.shape[:2], n))], axis=2)  # no control force
        return np.einsum("bap,bac,bcq->pq", gain, hf.power, gain.conj()).real

    def row(self, index: int) -> NDArray:
        """The unit row selecting entry ``index`` of ``[truth state; force]``."""
        r = np.zeros(self.nx + self.n)
        r[index] = 1.0
        return r

    def actuator_row(self, j: int) -> NDArray:
        """Actuator j's force as a row over ``[truth state; force]``: ``(B⁺)_j F`` of the applied
        force (exact where the force is the actuators', :mod:`semisub.simulate.devices`)."""
        r = np.zeros(self.nx + self.n)
        r[self.nx:] = self.actuator_inverse[j]
        return r

    def loads_through(self, state: SeaState, ctrl: DiscreteSystem | None, st: LoopStatistics,
                      rows: dict[str, NDArray]) -> dict[str, Any] | None:
        """Every load of ``state`` through the loop of ``ctrl`` together (a sweep's case): their summed
        mean (None where one has none) and fluctuating RMS of each of ``rows``, the RMS with the waves'
        (√(waves² + loads²)) and the tower-base DEL of waves and loads together; None without loads or
        for a loop without statistics."""
        if not state.loads or not st.stable:
            return None
        parts = []
        for load in state.loads.values():
            ls = self.load_statistics(state, ctrl, load)
            if ls is None:
                return None
            parts.append((load.frequencies, ls))
        cov = sum(ls.covariance for _, ls in parts)
        out: dict[str, Any] = {"names": list(state.loads), "rms": {}, "mean": {}, "rms_with_waves": {}}
        for q, row in rows.items():
            var = max(float(row @ cov @ row), 0.0)
            out["rms"][q] = float(np.sqrt(var))
            means = [ls.mean_of(row) for _, ls in parts]
            out["mean"][q] = None if any(m is None for m in means) else float(sum(means))
            w = st.rms(row)
            out["rms_with_waves"][q] = None if w is None else float(np.sqrt(w**2 + var))
        out["tower_base_del"] = base_moment_del(self, state.freqs, st, self.statistics_settings, tuple(parts))
        return out


# ---------------------------------------------------------------- the strategies, each written once

Builder = Callable[[float], DiscreteSystem]
"""A strategy's controller as a function of its effort scalar (1: the strategy's own weights)."""


def single_segment(exp: Experiment, state: SeaState) -> SegmentDesign:
    """The dissertation's IMSC of one segment (``evaluation.single_segment``, else ``sea.segment``)
    designed for this sea state's noise (Sections 4.3–4.4)."""
    if state.designs.single_segment is None:
        seg = _single_segment_number(exp, state)
        model = state.plant.model(seg)
        try:
            state.designs.single_segment = design_segment(model, state.noise_rms, state.clean_rms)
        except DesignError as exc:
            raise DesignError(f"segment {seg} (Ω = {model.omega:.4g} rad/s): {exc}") from None
    return state.designs.single_segment


def _single_segment_number(exp: Experiment, state: SeaState) -> int:
    return exp.cfg.evaluation.single_segment or state.cfg.sea.segment


def _single_builder(exp: Experiment, state: SeaState) -> Builder:
    d = single_segment(exp, state)
    one = [BandFilter(d.model.segment, 0.0, float("inf"), "allpass", None)]
    dt, integ = exp.cfg.evaluation.time_step, exp.cfg.simulation.integrator
    return lambda sc: imsc_controller([d], one, dt, integ, sc).system


@dataclass(frozen=True)
class SegmentBank:
    """The all-segment scheme's parts: the controlled segments, their models and designs, and the
    band filters (Fig. 3.2)."""

    segments: list[int]
    single: int
    models: list[SegmentModel]
    designs: list[SegmentDesign]
    filters: list[BandFilter]


def segment_bank(exp: Experiment, state: SeaState) -> SegmentBank:
    """Every controlled segment's IMSC on band-filtered measurements (designed once per state)."""
    if state.designs.bank is None:
        cfg, part = state.cfg, state.plant.partition
        segs, single = _controlled_segments(cfg, part)
        models = segment_models(state.plant, segs, single)
        designs = []
        for s, m in zip(segs, models):
            if s == single:
                designs.append(single_segment(exp, state))
                continue
            try:
                designs.append(design_segment(m, state.noise_rms, state.clean_rms))
            except DesignError as exc:
                raise DesignError(f"segment {s} (Ω = {m.omega:.4g} rad/s): {exc}") from None
        ev = cfg.evaluation
        edges = [(s, float(part.edges[s - 1]), float(part.edges[s])) for s in segs]
        if len(segs) == 1 and part.segments == 1:
            edges = [(segs[0], 0.0, float("inf"))]
        with keyed(filter_type="evaluation.filter_type", filter_order="evaluation.filter_order",
                   time_step="evaluation.time_step"):
            filters = design_filter_bank(edges, ev.time_step, ev.filter_type, ev.filter_order)
        state.designs.bank = SegmentBank(segs, single, models, designs, filters)
    return state.designs.bank


def _all_segments_builder(exp: Experiment, state: SeaState) -> Builder:
    bank = segment_bank(exp, state)
    dt, integ = exp.cfg.evaluation.time_step, exp.cfg.simulation.integrator
    return lambda sc: imsc_controller(bank.designs, bank.filters, dt, integ, sc).system


def whole_sea(exp: Experiment, state: SeaState) -> WholeSeaImsc:
    """The whole-sea IMSC for this sea state (``strategies.whole_sea_imsc``): W at the resonance of
    its least-damped rigid pair (or ``evaluation.whole_sea_frequency``), each pair's owner at its
    own resonance, each drift mode's at its DOF's force centroid; designed once per state."""
    if state.designs.whole_sea is None:
        state.designs.whole_sea = _whole_sea_design(exp, state)
    return state.designs.whole_sea


def _whole_sea_design(exp: Experiment, state: SeaState) -> WholeSeaImsc:
    ev = exp.cfg.evaluation
    plant = state.plant
    ref = plant.model(_single_segment_number(exp, state))  # the model only: no design of it is needed
    settings = relative_settings(ref.settings, ref, "the whole-sea design")
    build = lambda w: plant.model(ref.segment, omega=w, settings=settings)  # noqa: E731
    lo, hi = plant.hydro.frequency_range
    if ev.whole_sea_frequency is not None:
        ws_model = build(ev.whole_sea_frequency)
    else:
        ws_model, _ = resonant_frequency(build, ref.omega, lo, hi)
    centroid = _force_centroids(state.freqs, state.amps, state.excitation, plant.platform.dofs)

    def owner(label: str) -> SegmentModel:
        """A drift mode's model at its DOF's force centroid; a pair's at its own resonance."""
        mode = ws_model.basis.find(label)
        if mode.kind == "real":
            return build(float(np.clip(centroid[mode.dominant_dof], lo, hi)))
        if ev.whole_sea_frequency is not None or abs(abs(mode.eigenvalue) - ws_model.omega) < 1e-5:
            return ws_model  # a fixed design frequency, or W's own pair
        return resonant_frequency(build, abs(mode.eigenvalue), lo, hi, label=label)[0]

    try:
        return whole_sea_imsc(ws_model, owner, state.force_model, state.noise_rms, state.clean_rms, ev.time_step,
                              ev.whole_sea_observer)
    except DesignError as exc_:
        raise DesignError(f"whole-sea design at Ω = {ws_model.omega:.4g} rad/s: {exc_}") from None


def _whole_sea_builder(exp: Experiment, state: SeaState) -> Builder:
    return whole_sea(exp, state).controller


def _whole_sea_fixed_builder(exp: Experiment, state: SeaState) -> Builder:
    return whole_sea(exp, exp.sea_state()).controller  # designed at the configuration's own sea


def _lqg_builder(exp: Experiment, state: SeaState) -> Builder:
    ref = state.plant.model(_single_segment_number(exp, state))
    ev = exp.cfg.evaluation
    period = 2 * np.pi / max(ref.omega, 1e-6)
    return lambda sc: lqg_controller(ref, exp.truth.sensors, state.noise_rms, ev.time_step,
                                     ev.lqr_control_weight * sc, state.force_variance, period)


def h2_weighting(exp: Experiment, state: SeaState) -> tuple[dict[str, float], dict[str, float]]:
    """The H2 bound's weighting: each response over its uncontrolled RMS (with the fluctuating part
    of the :attr:`SeaState.design_loads` beside the waves'), each force over :func:`_force_reference`
    of the sea's RMS force."""
    std = state.uncontrolled.std()
    var = {q: float(std[r]) ** 2 for q, r in exp.performance}
    for load in state.design_loads:
        ls = exp.load_statistics(state, None, load)
        for q, r in exp.performance:
            var[q] += ls.rms(exp.row(r)) ** 2
    z_scale = {q: float(np.sqrt(v)) for q, v in var.items()}
    fref = _force_reference(exp.truth.plant, np.sqrt(state.force_variance))
    return z_scale, dict(zip(exp.names, map(float, fref)))


def _h2_builder(exp: Experiment, state: SeaState) -> Builder:
    t = exp.truth
    z_scale, f_ref = h2_weighting(exp, state)
    problem = h2_problem(t.a, t.b, state.force_model, t.c_meas, state.noise_rms,
                         np.eye(exp.nx)[[r for _, r in exp.performance]], np.array(list(z_scale.values())),
                         np.array(list(f_ref.values())), exp.cfg.evaluation.h2_control_weight)
    dt = exp.cfg.evaluation.time_step
    return lambda sc: h2_bound_controller(problem, dt, sc)


@dataclass(frozen=True)
class Strategy:
    """One entry of the registry."""

    name: str
    meaning: str
    builder: Callable[[Experiment, SeaState], Builder] | None
    """The strategy's controller in a sea state as a function of its effort (None: uncontrolled)."""
    matched: bool = False
    """True: the default effort spends the single-segment IMSC's RMS force on the effort DOF
    (``evaluation.whole_sea_effort`` when set)."""
    evaluated: bool = True
    """True: ``semisub evaluate`` compares it in the configuration's sea (the fixed whole-sea design is
    the whole-sea design there; the plant without its dampers is a reference of its own)."""
    bare: bool = False
    """True: the plant without its mass dampers (:attr:`Experiment.without_dampers`), uncontrolled."""
    home_sea: bool = False
    """True: designed once, in the configuration's own ``[sea]``, and used in every sea state."""


_ENTRIES: dict[str, dict[str, Any]] = {
    "uncontrolled": dict(builder=None),
    "without_dampers": dict(builder=None, evaluated=False, bare=True),
    "single_segment": dict(builder=_single_builder),
    "all_segments": dict(builder=_all_segments_builder),
    "whole_sea": dict(builder=_whole_sea_builder, matched=True),
    "whole_sea_fixed": dict(builder=_whole_sea_fixed_builder, matched=True, evaluated=False, home_sea=True),
    "lqg": dict(builder=_lqg_builder),
    "h2": dict(builder=_h2_builder),
}

STRATEGIES: dict[str, Strategy] = {name: Strategy(name, meaning, **_ENTRIES[name])
                                   for name, meaning in STRATEGY_NAMES.items()}
"""Every strategy, by name, for ``evaluate`` and ``sweep`` alike (names and meanings:
:data:`semisub.conventions.STRATEGIES`)."""

EVALUATED = tuple(name for name, s in STRATEGIES.items() if s.evaluated)
"""The strategies ``semisub evaluate`` compares, uncontrolled first."""


def controller_builder(exp: Experiment, state: SeaState, name: str) -> Builder | None:
    """Strategy ``name``'s controller in ``state`` as a function of its effort (None: uncontrolled)."""
    strategy = STRATEGIES[name]
    if strategy.builder is None:
        return None
    built = state.designs.builders
    if name not in built:
        build = strategy.builder(exp, state)
        built[name] = build if exp.devices is None else (lambda sc: in_series(build(sc), exp.devices))
    return built[name]


def default_effort(exp: Experiment, state: SeaState, name: str) -> float:
    """The effort scalar a strategy runs at by default: 1, or for the whole-sea IMSC
    ``evaluation.whole_sea_effort`` if set, else the one that spends the single-segment IMSC's RMS
    force on the effort DOF in the state it was designed for (an equal-effort comparison)."""
    strategy = STRATEGIES[name]
    if not strategy.matched:
        return 1.0
    ev = exp.cfg.evaluation
    if ev.whole_sea_effort is not None:
        return float(ev.whole_sea_effort)
    home = exp.sea_state() if strategy.home_sea else state
    if home.designs.whole_sea_effort is None:
        home.designs.whole_sea_effort = _matched_effort(exp, home)
    return home.designs.whole_sea_effort


def _matched_effort(exp: Experiment, state: SeaState) -> float:
    dof = exp.effort_dof
    reference = single_segment_force(exp, state)
    if reference is None:
        raise DesignError(f"the single-segment IMSC, whose RMS {dof} force the whole-sea IMSC's default effort "
                          "matches, is unstable on the truth plant: set evaluation.whole_sea_effort")
    found = match_effort(lambda sc: exp.statistics(state, controller_builder(exp, state, "whole_sea")(sc)),
                         exp.names.index(dof) + exp.nx, reference)
    if found is None:
        raise DesignError(
            f"the whole-sea IMSC cannot reach the single-segment IMSC's RMS {dof} force "
            f"{reference:.4g} within effort scales 1e-4 … 1e4: set evaluation.whole_sea_effort")
    return found[0]


def single_segment_force(exp: Experiment, state: SeaState) -> float | None:
    """The single-segment IMSC's RMS force on the effort DOF in ``state`` (the equal-effort
    reference); None where that loop is unstable on the truth plant."""
    if state.designs.single_segment_force is _UNSET:
        st = exp.statistics(state, controller_builder(exp, state, "single_segment")(1.0))
        state.designs.single_segment_force = st.rms(exp.row(exp.nx + exp.names.index(exp.effort_dof)))
    return state.designs.single_segment_force


def controller(exp: Experiment, state: SeaState, name: str, effort: float | None = None) -> DiscreteSystem | None:
    """Strategy ``name``'s controller in ``state`` at ``effort`` (default :func:`default_effort`)."""
    build = controller_builder(exp, state, name)
    if build is None:
        return None
    return build(default_effort(exp, state, name) if effort is None else effort)


def match_effort(stats_at: Callable[[float], LoopStatistics], index: int, target: float,
                 scales: list[float] | None = None) -> tuple[float, LoopStatistics] | None:
    """The effort scale at which a strategy's stable loop spends RMS force ``target`` on entry
    ``index`` of ``[truth state; force]``, and its statistics there (Illinois regula falsi on log
    scale, bracketed from ``scales`` or by decades from 1); None if no stable scale in 1e-4 … 1e4
    reaches it.

    Parameters
    ----------
    stats_at : callable
        effort scale → :class:`LoopStatistics` of the strategy there.
    index : int
        the force's entry.
    target : float
        the RMS force to spend.
    scales : list of float or None
        scales already known to bracket (a trade-off curve's).
    """
    cache: dict[float, LoopStatistics | None] = {}

    def stats(log_s: float) -> LoopStatistics | None:
        if log_s not in cache:
            try:
                st = stats_at(float(np.exp(log_s)))
                cache[log_s] = st if st.stable else None
            except (DesignError, linalg.LinAlgError, ValueError):
                cache[log_s] = None
        return cache[log_s]

    def g(log_s: float) -> float:
        st = stats(log_s)
        return np.nan if st is None else float(np.log(max(float(st.std()[index]), 1e-300) / target))

    points = sorted(np.log(scales)) if scales else list(np.log(10.0) * np.arange(-4, 5))
    vals = [(x, g(x)) for x in points]
    bracket = next(((a, b) for (a, ga), (b, gb) in zip(vals, vals[1:])
                    if np.isfinite(ga) and np.isfinite(gb) and ga * gb <= 0), None)
    if bracket is None:
        return None
    x = _illinois(g, *bracket)
    st = None if x is None else stats(x)
    return (float(np.exp(x)), st) if st is not None else None


def _illinois(g: Callable[[float], float], a: float, b: float) -> float | None:
    """Illinois (modified regula falsi) on log force against log scale, nearly a straight line:
    a few evaluations to 1e-4 in the force; an unstable scale inside the bracket ends it (None)."""
    ga, gb = g(a), g(b)
    x, gx = (a, ga) if abs(ga) <= abs(gb) else (b, gb)
    side = 0
    for _ in range(40):
        if abs(gx) < 1e-4 or ga == gb:
            break
        x = (a * gb - b * ga) / (gb - ga)
        gx = g(x)
        if not np.isfinite(gx):
            return None
        if gx * gb < 0:
            a, ga = b, gb
            side = 0
        else:
            ga = ga / 2 if side == -1 else ga
            side = -1
        b, gb = x, gx
    return x
