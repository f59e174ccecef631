"""One measurement of a loop in one sea state, for ``evaluate`` and ``sweep`` alike (issue 39).

:func:`measure` turns a loop's exact steady-state statistics (:class:`semisub.experiment.LoopStatistics`)
into a frozen :class:`LoopRecord`: the stability margin and, per named quantity of the experiment's
one table (:attr:`semisub.experiment.Experiment.named_rows`), the RMS and the expected maximum over
the one statistics duration, the tower-base damage-equivalent load, each actuator's force against its
limit, the control power and the share of the force no actuator delivers.  Both campaigns read their
numbers from it; :class:`StatisticsSettings` are the settings every measurement shares, taken from
the configuration once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .config import Config
from .simulate.devices import input_matrix
from .simulate.fatigue import dirlik_del, exceedance_probability, expected_maximum, spectral_moments
from .simulate.frequency import mean_abs_product, record_rms_spread


@dataclass(frozen=True)
class StatisticsSettings:
    """What every measurement of a loop shares, from the configuration once.

    Attributes
    ----------
    duration : float
        [s] The duration of the expected maxima, of a limit's exceedance and of the damage-equivalent
        load (``sweep.duration``, 3 hours by default).
    wohler_exponent : float
        The S–N curve's exponent m of the damage-equivalent load (``sweep.wohler_exponent``).
    equivalent_frequency : float
        [Hz] N_eq = equivalent_frequency × duration cycles of the damage-equivalent load
        (``sweep.equivalent_frequency``).
    """

    duration: float
    wohler_exponent: float
    equivalent_frequency: float

    @classmethod
    def from_config(cls, cfg: Config) -> "StatisticsSettings":
        """The settings of ``cfg`` (its ``[sweep]`` section's statistics keys)."""
        sw = cfg.sweep
        return cls(float(sw.duration), float(sw.wohler_exponent), float(sw.equivalent_frequency))

    @property
    def cycles(self) -> float:
        """N_eq, the damage-equivalent load's number of cycles."""
        return self.equivalent_frequency * self.duration


@dataclass(frozen=True)
class ActuatorRecord:
    """One actuator's force in a loop (None: the loop is unstable)."""

    rms: float | None
    """[N] RMS force (waves and sensor noise)."""
    maximum: float | None
    """[N] Expected largest force over the statistics duration (Davenport)."""
    exceedance: float | None
    """Probability of reaching the force limit within the statistics duration (Rice; None: no limit)."""


@dataclass(frozen=True)
class LoopRecord:
    """One loop in one sea state, measured once (:func:`measure`).

    Every mapping is keyed by the experiment's quantity names (:attr:`Experiment.named_rows`): a
    DOF's displacement by its name (``"pitch"``, ``"d1"``, the stroke of a mass damper), its velocity
    ``"<dof>_velocity"``, an unmoored DOF's wave-frequency part ``"<dof>_wave_frequency"``, the
    force on a DOF ``"force_<dof>"``, an actuator's force ``"actuator_<name>"`` and the
    ``"tower_base_moment"``.  None where the loop has no steady state (unstable), and for the total
    displacement of an unmoored DOF (its noise-driven drift is not stationary).
    """

    stability_margin: float
    """[1/s] −max Re(log z)/T of the loop on the truth plant."""
    rms: Mapping[str, float | None]
    """Exact steady-state RMS of every named quantity."""
    maximum: Mapping[str, float | None]
    """Expected largest value of every named quantity over the statistics duration (Davenport, m₀ the
    whole variance; m₂ a DOF displacement's velocity variance, else m₀ times the waves' m₂/m₀)."""
    performance: tuple[str, ...]
    """The performance quantities' names, in the experiment's order."""
    power_mean: float | None
    """[W] Mean absolute control power Σ E|F_j v_j|."""
    tower_base_del: float | None
    """[N·m] The tower-base moment's damage-equivalent load (Dirlik; None without a tower)."""
    actuators: Mapping[str, ActuatorRecord]
    """Each actuator's force against its limit."""
    force_beyond_actuators: float | None
    """Share of the RMS force no actuator delivers, ‖(I − B B⁺) F‖/‖F‖."""
    moments: Mapping[str, tuple[float, float]]
    """m₀ and m₂ of every named quantity (of a stable loop): its variance and zero-crossing rate √(m₂/m₀)."""
    record_spread: Mapping[str, float | None] | None = None
    """Relative spread of each performance quantity's RMS over a finite record (:func:`measure`'s
    ``record_length``; None: not asked)."""

    @property
    def stable(self) -> bool:
        """The loop has a steady state (and so statistics)."""
        return self.power_mean is not None

    def exceedance(self, quantity: str, limit: float | None, duration: float) -> float | None:
        """The probability that ``quantity`` reaches ±``limit`` within ``duration`` (Rice, from its m₀
        and m₂); None without a limit or for an unstable loop."""
        return _exceedance(self.moments, quantity, limit, duration)


def measure(exp, state, st, settings: StatisticsSettings, record_length: float | None = None) -> LoopRecord:
    """The record of one loop in one sea state from its exact statistics.

    Parameters
    ----------
    exp : Experiment
        The truth-plant experiment the loop runs in.
    state : SeaState
        The sea state (its component frequencies give the spectra of the maxima and the DEL).
    st : LoopStatistics
        The loop's statistics there (:meth:`Experiment.statistics`).
    settings : StatisticsSettings
        The statistics duration, Wöhler exponent and equivalent frequency.
    record_length : float or None
        [s] Also the spread of each performance quantity's RMS over a record this long.

    Returns
    -------
    LoopRecord
    """
    names = list(exp.named_rows)
    freqs = state.freqs
    sd = st.std()
    stable = st.stable
    rms: dict[str, float | None] = dict.fromkeys(names)
    maximum: dict[str, float | None] = dict.fromkeys(names)
    moments: dict[str, tuple[float, float]] = {}
    if stable:  # every quantity at once: one product with the covariance, one with the sinusoids
        rows = np.array([exp.named_rows[q] for q in names])
        m0 = np.maximum(((rows @ st.covariance) * rows).sum(axis=1), 0.0)
        waves = spectral_moments(freqs, st.response @ rows.T, orders=(0, 2))  # the waves' m₀ and m₂
        at = {q: k for k, q in enumerate(names)}
        for k, q in enumerate(names):
            rate = at.get(f"{q}_velocity")
            if rate is not None:  # a DOF's displacement: m₂ is its velocity's variance, exactly
                m2 = float(m0[rate])
            else:  # m₀ times the waves' m₂/m₀: their zero-crossing rate
                m2 = float(waves[2][k] * m0[k] / waves[0][k]) if waves[0][k] > 0 else 0.0
            moments[q] = (float(m0[k]), m2)
            rms[q], maximum[q] = float(np.sqrt(m0[k])), expected_maximum(float(m0[k]), m2, settings.duration)
    for j in exp.truth.wf_rows:  # the total displacement includes the noise-driven drift: not stationary
        rms[exp.names[j]] = maximum[exp.names[j]] = None
        moments.pop(exp.names[j], None)
    n, nx = exp.n, exp.nx
    spread = None
    if record_length is not None:  # how far a record of this length strays from the exact RMS
        spread = {q: None if not stable else record_rms_spread(np.abs(st.response[:, r]), freqs, record_length,
                                                               float(sd[r]) ** 2) for q, r in exp.performance}
    power = None if not stable else float(np.sum(mean_abs_product(st.covariance, nx + np.arange(n), np.arange(n))))
    acts = {a.name: ActuatorRecord(rms[f"actuator_{a.name}"], maximum[f"actuator_{a.name}"],
                                   _exceedance(moments, f"actuator_{a.name}", a.force_limit, settings.duration))
            for a in exp.actuators}
    return LoopRecord(stability_margin=st.stability_margin, rms=rms, maximum=maximum,
                      performance=tuple(q for q, _ in exp.performance), power_mean=power,
                      tower_base_del=base_moment_del(exp, freqs, st, settings), actuators=acts,
                      force_beyond_actuators=None if not stable else _beyond_actuators(exp, st), moments=moments,
                      record_spread=spread)


def _exceedance(moments: Mapping[str, tuple[float, float]], quantity: str, limit: float | None,
                duration: float) -> float | None:
    """Rice's probability that ``quantity`` reaches ±``limit`` within ``duration``, from its m₀ and m₂
    (None without a limit, or without moments: an unstable loop)."""
    if not limit or quantity not in moments:
        return None
    return exceedance_probability(*moments[quantity], limit, duration)


def base_moment_del(exp, freqs: NDArray, st, settings: StatisticsSettings, loads: tuple = ()) -> float | None:
    """The tower-base bending moment's damage-equivalent load over the statistics duration (Dirlik,
    from the waves' part of the loop's steady state at the sea's component frequencies ``freqs``, and
    with ``loads`` — pairs of a load's frequencies and its statistics through the same loop — the
    fluctuating parts of those loads beside it, independent sinusoids all); None for an unstable loop
    or without a superstructure."""
    if exp.base_row is None or not st.stable:
        return None
    w = np.concatenate([freqs] + [f for f, _ in loads])
    y = np.concatenate([st.response @ exp.base_row] + [ls.response @ exp.base_row for _, ls in loads])
    return dirlik_del(spectral_moments(w, y), settings.wohler_exponent, settings.duration, settings.cycles)


def _beyond_actuators(exp, st) -> float:
    """The share of the RMS force the actuators cannot deliver, ``√(E‖(I − B B⁺) F‖²/E‖F‖²)``: zero
    for the IMSC strategies (realised by the actuators), the ideal forces the centralised LQG and
    the H2 bound put on every DOF (the DOFs' forces and moments summed as they stand)."""
    rest = np.eye(exp.n) - input_matrix(exp.actuators, exp.n) @ exp.actuator_inverse
    f = slice(exp.nx, exp.nx + exp.n)
    cov = st.covariance[f, f]
    total = float(np.trace(cov))
    return float(np.sqrt(max(np.trace(rest @ cov @ rest.T), 0.0) / total)) if total > 0 else 0.0
