r"""The Section 5.3 scenario: one segment's estimated wave force, unmodelled forces, noisy
velocity measurements, uncontrolled against controlled, from the same random draws.

Forces on the platform DOFs (zero on the beam):

* estimated (Eq. 3.15): ``F_e,j(t) = |D_j| h sin(Ω t + ϕ_j + ρ)`` with D the excitation per unit
  wave amplitude at the segment's centre Ω, h the segment amplitude (Eq. 3.14) and ρ a random
  phase;
* actual = estimated + unmodelled N (Eq. 3.16), N by ``ScenarioSettings.unmodelled``:

  - ``"band_random"`` (default): "the unmodeled forces can be regarded as random forces"
    (Section 4.1), and a wave force has energy only where the sea has: N is a random force
    band-limited to the segment ``[ω_l, ω_u]``, cut to the hydrodynamic data's frequency range
    (K equal-energy sub-components, random phases,
    each shaped by the excitation at its own frequency), scaled so that its RMS on each DOF is
    ``unmodelled_fraction`` × the RMS of F_e;
  - ``"band_difference"``: the actual force is the segment's whole band at full energy (K
    sub-components) and ``N = F_band − F_e`` is what a single sinusoid of random phase leaves
    out (the estimate is then uncorrelated with the actual force);
  - ``"white"``: Gaussian white forces of RMS ``unmodelled_fraction·|D_j| h/√2`` (broadband:
    they also excite the residual beam modes, which have no damping);
  - ``"none"``: N = 0.

Measurements (Eq. 4.54) are the velocities of the sensor DOFs plus Gaussian white noise of RMS
``noise_fraction`` × the RMS of that sensor's noise-free uncontrolled signal (or the absolute
``noise_rms``) of :class:`semisub.settings.ObserverSettings`.

The closed loop is :func:`semisub.simulate.closed_loop_system` (Section 4.5).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .errors import SimulationError
from .observer import measurement_matrix
from .pipeline import SegmentModel
from .sea.partition import frequency_with_energy_above
from .simulate import open_loop_system
from .simulate.discrete import DiscreteSystem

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


def _band_components(m: SegmentModel, count: int) -> tuple[NDArray, NDArray]:
    """Sub-component frequencies and amplitudes splitting segment i's energy K ways (Eq. 3.9).

    The band is the segment's ``[ω_l, ω_u]`` cut to the frequency range of the hydrodynamic
    data (the last segment reaches ω = ∞, the first ω = 0): a wave component the data cannot
    describe exerts no known force.  The energy beyond the data is left out of the band.
    """
    spec, part, i = m.spectrum, m.partition, m.segment
    k = np.arange(1, count + 1)
    lo, hi = float(part.edges[i - 1]), float(part.edges[i])
    d_lo, d_hi = m.hydro.frequency_range
    cut = lo < d_lo or hi > d_hi
    if part.kind == "equal_energy" and not cut:
        total = spec.total_energy
        above_hi = (part.segments - i) / part.segments
        frac = above_hi + (1.0 / part.segments) * (2 * count - 2 * k + 1) / (2 * count)
        freqs = np.asarray(frequency_with_energy_above(spec, frac), float)
        amps = np.full(count, np.sqrt(2 * total / (part.segments * count)))
    elif part.kind == "equal_energy":
        total = spec.total_energy
        lo, hi = max(lo, d_lo), min(hi, d_hi)
        e_lo, e_hi = (float(spec.energy_above(np.array(x))) for x in (lo, hi))
        frac = (e_hi + (e_lo - e_hi) * (2 * count - 2 * k + 1) / (2 * count)) / total
        freqs = np.clip(np.asarray(frequency_with_energy_above(spec, frac), float), lo, hi)
        amps = np.full(count, np.sqrt(2 * max(e_lo - e_hi, 0.0) / count))
    else:
        lo, hi = max(lo, d_lo), min(hi, d_hi)
        edges = np.linspace(lo, hi, count + 1)
        e = -np.diff(np.asarray(spec.energy_above(edges), float))
        freqs = 0.5 * (edges[:-1] + edges[1:])
        amps = np.sqrt(2 * e)
    return freqs, amps


def scenario_forces(m: SegmentModel, n_sensors: int) -> ScenarioForces:
    """All random draws of the scenario, from the case's seed in a fixed order."""
    sim = m.settings.simulation
    sc = m.settings.scenario
    t = np.arange(0.0, sim.duration + 0.5 * sim.time_step, sim.time_step)
    rng = np.random.default_rng(m.settings.seed)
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


def sensor_names(model: SegmentModel) -> tuple[str, ...]:
    """The configured sensors (default: every DOF's velocity)."""
    return tuple(model.settings.observer.sensors or model.eom.dof_names)


def scenario_components(m: SegmentModel) -> tuple[NDArray, NDArray]:
    """The scenario's actual force as sinusoids: frequencies (C,) and force phasors (C, N) whose
    steady-state response has the scenario's mean square, ``Σ_c |H(ω_c) U_c|²/2`` (phases are
    irrelevant to it): the estimated force ``|D| h`` at Ω and, for ``band_random``, the band's
    sub-components scaled as :func:`scenario_forces` scales them (their RMS per DOF
    ``unmodelled_fraction × |D_j| h/√2``), for ``band_difference`` the band alone."""
    sc = m.settings.scenario
    n, nr = m.eom.n_dof, m.eom.n_rigid
    d = np.asarray(m.eom.excitation, complex)
    omega, phasors = np.array([m.omega]), (d * m.amplitude)[None, :]
    if sc.unmodelled not in ("band_random", "band_difference"):
        return omega, phasors
    band_w, band_h = _band_components(m, sc.band_components)
    band = np.zeros((band_w.size, n), complex)
    for k, (wk, hk) in enumerate(zip(band_w, band_h)):
        band[k, :nr] = np.asarray(m.hydro.excitation(wk))[m.platform.indices] * hk
    if sc.unmodelled == "band_difference":
        return band_w, band
    rms_band = np.sqrt(np.sum(np.abs(band) ** 2, axis=0) / 2)
    rms_est = np.abs(d) * m.amplitude / np.sqrt(2.0)
    scale = np.divide(sc.unmodelled_fraction * rms_est, rms_band, out=np.zeros(n), where=rms_band > 0)
    return np.concatenate([omega, band_w]), np.vstack([phasors, band * scale])


def sensor_signal_rms(model: SegmentModel) -> NDArray[np.float64]:
    """RMS of each sensor's noise-free signal in the uncontrolled scenario, in steady state and
    without simulating: the zero-order-held modal plant's response ``C* (e^{iωT}I − Φ)⁻¹ Γ Qᵀ U``
    to each of :func:`scenario_components` (Λ block diagonal, so Φ and Γ are computed and solved
    block by block: no factorisation and no matrix exponential of the whole plant) plus, for ``white`` unmodelled forces, their stationary variance on the
    discrete plant (:func:`semisub.simulate.frequency.noise_covariance`, over the stable modes: an
    unmoored DOF's position is not a velocity sensor's).

    This is the expectation over the scenario's random phases; a simulated record from rest
    differs by its start-up transient and by the cross terms of its finite length.
    """
    sensors = sensor_names(model)
    basis = model.basis
    c_star = measurement_matrix(model.eom.dof_names, sensors) @ basis.p
    n = model.eom.n_dof
    omega, phasors = scenario_components(model)
    dt = model.settings.simulation.time_step
    phi, gam = _block_zoh(basis.lam, dt)  # the zero-order hold `simulate_segment` runs, block by block
    modal = _block_solve(phi, gam @ (basis.q[:n].T @ phasors.T), np.exp(1j * omega * dt))
    var = np.sum(np.abs(c_star @ modal) ** 2, axis=1) / 2
    sc = model.settings.scenario
    if sc.unmodelled == "white":
        from .simulate.frequency import noise_covariance

        ol = open_loop_system(basis, c_star, model.settings.simulation.time_step)
        sys = DiscreteSystem(ol.a, ol.b, c_star, np.zeros((len(sensors), n)), ol.dt)
        sigma = sc.unmodelled_fraction * np.abs(model.eom.excitation) * model.amplitude / np.sqrt(2.0)
        var = var + np.diag(noise_covariance(sys, np.diag(sigma**2)))
    return np.sqrt(np.maximum(var.real, 0.0))


def _blocks(a: NDArray) -> list[slice]:
    """The 1 × 1 and 2 × 2 diagonal blocks of a block-diagonal matrix (the real modal form)."""
    n = a.shape[0]
    out, k = [], 0
    while k < n:
        size = 2 if k + 1 < n and (a[k, k + 1] != 0 or a[k + 1, k] != 0) else 1
        out.append(slice(k, k + size))
        k += size
    return out


def _block_zoh(lam: NDArray, dt: float) -> tuple[NDArray, NDArray]:
    """Φ = e^{ΛT} and Γ = ∫₀ᵀ e^{Λs} ds (Eq. 4.65) of a block-diagonal Λ, block by block (each from
    the exponential of its augmented ``[[Λ_b, I], [0, 0]] T``, as :func:`semisub.simulate.zoh`)."""
    from scipy.linalg import expm
    from threadpoolctl import threadpool_limits

    n = lam.shape[0]
    phi, gam = np.zeros((n, n)), np.zeros((n, n))
    blocks = _blocks(lam)
    for k in (1, 2):  # the blocks of each size in one stacked exponential (scipy's expm, slice by slice)
        of = [b for b in blocks if b.stop - b.start == k]
        if not of:
            continue
        aug = np.zeros((len(of), 2 * k, 2 * k))
        for j, b in enumerate(of):
            aug[j, :k, :k], aug[j, :k, k:] = lam[b, b] * dt, np.eye(k) * dt
        with threadpool_limits(limits=1):  # 4 × 4 products: a second BLAS thread only costs its wake-ups (5×)
            e = expm(aug)
        for j, b in enumerate(of):
            phi[b, b], gam[b, b] = e[j, :k, :k], e[j, :k, k:]
    return phi, gam


def _block_solve(phi: NDArray, rhs: NDArray, z: NDArray) -> NDArray[np.complex128]:
    """``(z_c I − Φ)⁻¹ rhs[:, c]`` for every c, Φ block diagonal with 1 × 1 and 2 × 2 blocks (the
    real modal form): O(n) per frequency instead of a factorisation of Φ."""
    blocks = _blocks(phi)
    out = np.empty(rhs.shape, complex)
    s1 = np.asarray([b.start for b in blocks if b.stop - b.start == 1], int)
    out[s1] = rhs[s1] / (z[None, :] - np.diag(phi)[s1, None])
    i = np.asarray([b.start for b in blocks if b.stop - b.start == 2], int)
    if i.size:
        a, b, c, d = phi[i, i][:, None], phi[i, i + 1][:, None], phi[i + 1, i][:, None], phi[i + 1, i + 1][:, None]
        zz = z[None, :]
        det = (zz - a) * (zz - d) - b * c
        r1, r2 = rhs[i], rhs[i + 1]
        out[i] = ((zz - d) * r1 + b * r2) / det
        out[i + 1] = (c * r1 + (zz - a) * r2) / det
    return out


def noise_rms_rule(noise_rms: tuple[float, ...], noise_fraction: float, sensors: tuple[str, ...],
                   signal_rms: NDArray | Callable[[], NDArray]) -> NDArray[np.float64]:
    """Measurement-noise RMS per sensor: ``noise_rms`` if given (one per sensor), else
    ``noise_fraction`` × ``signal_rms`` (a callable is only evaluated when needed).

    Parameters
    ----------
    noise_rms : tuple of float
        absolute RMS per sensor (empty: use the fraction).
    noise_fraction : float
        fraction of each sensor's clean RMS.
    sensors : tuple of str
    signal_rms : (ℓ,) or callable
        the clean RMS (a callable is evaluated only when needed).

    Returns
    -------
    (ℓ,)
    """
    if noise_rms:
        if len(noise_rms) != len(sensors):
            raise SimulationError(
                f"observer.noise_rms has {len(noise_rms)} entries but there are {len(sensors)} "
                f"sensors ({', '.join(sensors)})"
            )
        return np.asarray(noise_rms, float)
    sig = signal_rms() if callable(signal_rms) else signal_rms
    return noise_fraction * np.asarray(sig, float)


def measurement_noise_rms(model: SegmentModel, signal_rms: NDArray | None = None) -> NDArray[np.float64]:
    """Noise RMS per sensor (:func:`noise_rms_rule`) on the design plant's noise-free
    uncontrolled signal (:func:`sensor_signal_rms`).

    Parameters
    ----------
    model : SegmentModel
    signal_rms : (ℓ,) or None
        precomputed clean RMS.

    Returns
    -------
    (ℓ,)
    """
    sig = (lambda: sensor_signal_rms(model)) if signal_rms is None else signal_rms
    oc = model.settings.observer
    return noise_rms_rule(oc.noise_rms, oc.noise_fraction, sensor_names(model), sig)
