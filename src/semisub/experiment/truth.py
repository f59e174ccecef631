"""The truth plant of an experiment: its sea's components and force phasors, its state space with the
wave-frequency filters of the unmoored DOFs and its zero-order hold, a loop closed on it and its
margin, and the memory a run of it needs (the independent plant every strategy is judged on)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..config import Config
from ..errors import ConfigError, keyed
from ..dynamics.eom import unmoored_dofs
from ..pipeline import REMEDY
from ..sea import equal_frequency_partition
from ..sea.shaping import fit_shaping_filter
from ..simulate.discrete import DiscreteSystem, zoh
from ..truth import TruthPlant, build_truth_plant


def check_truth_grid(cfg: Config, partition) -> None:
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


def check_truth_range(cfg: Config, source: str, hlo: float, hhi: float) -> None:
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


def truth_partition(cfg: Config, hydro, spectrum, partition):
    """The truth sea's bins: ``evaluation.truth_components`` equal-frequency bins over
    ``evaluation.truth_frequency_range``, checked against the hydrodynamic data and the partition
    first (:class:`semisub.sea.Partition`; :class:`Experiment` refines it around the uncontrolled
    truth plant's resonances)."""
    ev = cfg.evaluation
    lo, hi = ev.truth_frequency_range
    check_truth_range(cfg, hydro.source, *hydro.frequency_range)
    check_truth_grid(cfg, partition)
    return equal_frequency_partition(spectrum, ev.truth_components, lo, hi)


def truth_sea(cfg: Config, hydro, spectrum, partition) -> tuple[NDArray, NDArray]:
    """The truth sea's equal-frequency components (:func:`truth_partition`): centres [rad/s] and
    amplitudes [m]."""
    fine = truth_partition(cfg, hydro, spectrum, partition)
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


def sea_force_model(cfg: Config, freqs: NDArray, amps: NDArray, exc: NDArray, widths: NDArray | None = None):
    """The sea's force as a rational model (:func:`fit_shaping_filter`, ``evaluation.shaping_resonators``),
    fitted to the wave spectrum ``a²/(2Δω)`` of each component's bin (``widths``; equal bins:
    the components' spacing)."""
    if widths is None:
        widths = np.full(freqs.size, float(freqs[1] - freqs[0]) if freqs.size > 1 else 1.0)
    with keyed(resonators="evaluation.shaping_resonators"):
        return fit_shaping_filter(freqs, amps**2 / (2 * np.asarray(widths, float)), exc,
                                  cfg.evaluation.shaping_resonators)


def force_centroids(freqs: NDArray, amps: NDArray, exc: NDArray, dofs) -> dict[str, float]:
    """Centroid frequency ∫ω S_F dω / ∫S_F dω of the sea's force on each rigid DOF [rad/s]:
    where a real (drift) mode's owner model is built."""
    s = np.abs(exc) ** 2 * (amps**2)[:, None]
    tot = s.sum(axis=0)
    return {d: float((freqs @ s[:, k]) / tot[k]) if tot[k] > 0 else float(np.mean(freqs)) for k, d in enumerate(dofs)}


def force_reference(truth: TruthPlant, wave_rms: NDArray) -> NDArray:
    """Reference force per actuator for the H2 weighting: the RMS wave force on each rigid DOF,
    and on a beam DOF the force that gives it the acceleration the first rigid DOF's wave force
    gives the platform (M_jj/M_11 of it)."""
    nr = truth.n_rigid
    ref = np.empty(truth.n_dof)
    ref[:nr] = np.maximum(wave_rms[:nr], 1e-12 * max(float(wave_rms[:nr].max()), 1.0))
    diag = np.diag(truth.mass)
    ref[nr:] = ref[0] * diag[nr:] / diag[0]
    return ref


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
