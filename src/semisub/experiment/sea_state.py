"""What a sea state adds to an experiment and every strategy in it shares, independent of any seed
(:class:`SeaState`), the exact statistics of a loop in it with one rule for unstable loops
(:func:`loop_statistics`), its loads beside the waves, and the random draws of a seed."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..config import Config
from ..design import SegmentDesign
from ..errors import DesignError, keyed
from ..plant import Plant
from ..sea.shaping import combined, fit_line_force_model
from ..simulate.discrete import DiscreteSystem
from ..simulate import frequency
from ..simulate.frequency import grid_resolution, loop_form, noise_covariance, sinusoid_covariance, sinusoid_response
from ..strategies import WholeSeaImsc
from ..truth.cummins import wave_forces
from .truth import TruthSystem, loop_margin, sea_force_model, truth_loop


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
        ill-conditioned loop, :func:`check_positive`, has none)."""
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


def wave_loop(truth: "TruthSystem", state: "SeaState", ctrl: DiscreteSystem | None):
    """The loop of ``ctrl`` on the truth plant (None: the plant alone), its margin and least stable
    frequency, and each sea component's phasor of ``[truth state; force]`` (None: unstable)."""
    n = truth.plant.n_dof
    if ctrl is None:
        sys, ell = truth.discrete, 0
    else:
        sys, ell = truth_loop(truth.discrete, ctrl, truth.c_meas), truth.c_meas.shape[0]
    form = loop_form(sys.a)  # one Schur form for the eigenvalues, the waves and the noise
    ev = form.eigenvalues
    margin, where = loop_margin(sys.a, sys.dt, ev)
    if margin <= 0:
        return sys, margin, where, None, (form, None)
    wave = np.hstack([state.phasors, np.zeros((state.phasors.shape[0], ell))])
    resp = sinusoid_response(sys, state.freqs, wave, form)
    if ctrl is None:
        resp = np.hstack([resp, np.zeros((resp.shape[0], n))])  # no control force
    return sys, margin, where, resp, (form, wave)


def loop_statistics(truth: "TruthSystem", state: "SeaState", ctrl: DiscreteSystem | None,
                    reported: NDArray | None = None, resolution: bool = True, label: str = "this loop",
                    remedy: str = "fewer actuators or observed modes make the loop smaller") -> LoopStatistics:
    """Waves (each component exactly, :func:`sinusoid_response`) and, with a controller, the
    sensors' white noise (:func:`noise_covariance`) through the loop; an unstable loop gets its
    margin only (module docstring).  ``label`` names the loop and ``remedy`` what shrinks it, in
    the warning for a steady state that lost its accuracy."""
    n = truth.plant.n_dof
    sys, margin, where, resp, (form, wave) = wave_loop(truth, state, ctrl)
    if resp is None:
        return LoopStatistics(margin, where, None, None)
    cov = sinusoid_covariance(resp)
    grid = None
    if reported is not None and resolution:
        grid = grid_resolution(sys, form.eigenvalues, state.freqs, wave, reported, np.einsum("ij,jk,ik->i", reported, cov, reported))
    if ctrl is not None:
        noise = noise_covariance(sys, linalg.block_diag(np.zeros((n, n)), np.diag(state.noise_rms**2)), form=form)
        rows = np.eye(noise.shape[0]) if reported is None else reported
        try:
            check_positive(np.einsum("ij,jk,ik->i", rows, noise, rows), np.einsum("ij,jk,ik->i", rows, cov, rows),
                            sys.a.shape[0], remedy)
        except DesignError as exc:  # no statistics rather than wrong ones
            logging.getLogger(__name__).warning("%s: %s; it has no statistics", label, exc)
            return LoopStatistics(margin, where, None, None)
        cov = cov + noise
    return LoopStatistics(margin, where, cov, resp, grid)


def check_positive(noise: NDArray, waves: NDArray, states: int,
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

UNSET: Any = object()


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
    single_segment_force: "float | None" = UNSET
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
    widths: NDArray | None = None
    """(C,) [rad/s] each component's bin (None: equal bins, the components' spacing)."""
    refined: tuple[tuple[float, float, int], ...] = ()
    """The uncontrolled truth plant's resonances the grid was refined around (:class:`Experiment`):
    (ω_r [rad/s], half-width σ [1/s], components added)."""

    @property
    def cfg(self) -> Config:
        return self.plant.cfg

    @cached_property
    def shaping(self):
        """The sea's force on the rigid DOFs as a rational model (:func:`sea_force_model`)."""
        return sea_force_model(self.cfg, self.freqs, self.amps, self.excitation, self.widths)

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
        from ..loads import DRIFT_DOFS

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
        from ..loads import wave_drift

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
    from ..structure.beam import attachment_row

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
