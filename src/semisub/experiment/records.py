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

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..config import Config
from ..simulate.devices import input_matrix
from ..simulate.fatigue import dirlik_del, exceedance_probability, expected_maximum, spectral_moments
from ..simulate.frequency import mean_abs_product, record_rms_spread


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
    exceedance: Mapping[str, float | None]
    """Probability that a quantity with a limit reaches it within the statistics duration (Rice, from
    its m₀ and m₂): each actuator's force (its force limit) and each mass damper's stroke (its stroke
    limit); None where there is no limit."""
    performance: tuple[str, ...]
    """The performance quantities' names, in the experiment's order."""
    power_mean: float | None
    """[W] Mean absolute control power Σ E|F_j v_j|."""
    tower_base_del: float | None
    """[N·m] The tower-base moment's damage-equivalent load (Dirlik; None without a tower)."""
    force_beyond_actuators: float | None
    """Share of the RMS force no actuator delivers, ‖(I − B B⁺) F‖/‖F‖."""
    record_spread: Mapping[str, float | None] | None = None
    """Relative spread of each performance quantity's RMS over a finite record (:func:`measure`'s
    ``record_length``; None: not asked)."""

    @property
    def stable(self) -> bool:
        """The loop has a steady state (and so statistics)."""
        return self.power_mean is not None

    def to_json(self) -> dict[str, Any]:
        """The record as plain JSON values (:meth:`from_json` gives it back, equal)."""
        return {f.name: (list(v) if isinstance(v, tuple) else dict(v) if isinstance(v, Mapping) else v)
                for f in fields(self) for v in (getattr(self, f.name),)}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> "LoopRecord":
        """The record :meth:`to_json` wrote (a refusal, :class:`ValueError`, for any other shape)."""
        names = {f.name for f in fields(cls)}
        if not isinstance(data, Mapping) or set(data) != names:
            raise ValueError(f"not a loop record: its fields are {sorted(names)}")
        for key in ("rms", "maximum", "exceedance"):
            if not isinstance(data[key], Mapping) or not all(v is None or isinstance(v, (int, float))
                                                             for v in data[key].values()):
                raise ValueError(f"not a loop record: {key} is not a mapping of numbers")
        return cls(**{**data, "performance": tuple(data["performance"])})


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
    moments: dict[str, tuple[float, float]] = {}  # m₀ and m₂: the variance and zero-crossing rate √(m₂/m₀)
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
    limits = {**{f"actuator_{a.name}": a.force_limit for a in exp.actuators},
              **{d.name: d.stroke_limit for d in exp.plant.beam.dampers}}
    exceedance = {q: exceedance_probability(*moments[q], lim, settings.duration) if lim and q in moments else None
                  for q, lim in limits.items()}
    n, nx = exp.n, exp.nx
    spread = None
    if record_length is not None:  # how far a record of this length strays from the exact RMS
        spread = {q: None if not stable else record_rms_spread(np.abs(st.response[:, r]), freqs, record_length,
                                                               float(sd[r]) ** 2) for q, r in exp.performance}
    power = None if not stable else float(np.sum(mean_abs_product(st.covariance, nx + np.arange(n), np.arange(n))))
    return LoopRecord(stability_margin=st.stability_margin, rms=rms, maximum=maximum, exceedance=exceedance,
                      performance=tuple(q for q, _ in exp.performance), power_mean=power,
                      tower_base_del=base_moment_del(exp, freqs, st, settings),
                      force_beyond_actuators=None if not stable else _beyond_actuators(exp, st), record_spread=spread)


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


# ---------------------------------------------------------------- the records into a Dataset

@dataclass(frozen=True)
class LoopVariable:
    """One number of a :class:`LoopRecord` as a Dataset variable: its name, the dimension it runs over
    beside the strategy (and, along a curve, the effort point), its units and its long name."""

    name: str
    over: str | None
    """``"quantity"``, ``"dof"``, ``"rigid_dof"``, ``"actuator"``, ``"damper"`` or None (a scalar)."""
    units: str | None
    """None: by the dimension's entries (the quantities' units, or each DOF's force unit)."""
    long_name: str
    """``{where}``: the loops' effort (at the default effort, along the trade-off curve, …);
    ``{duration}``: the statistics duration in words."""
    value: Callable[[LoopRecord, str], float | None]


LOOP_VARIABLES: dict[str, LoopVariable] = {v.name: v for v in (
    LoopVariable("rms", "quantity", None, "exact steady-state RMS {where} (frequency domain)",
                 lambda r, q: r.rms[q]),
    LoopVariable("rms_record_spread", "quantity", "1",
                 "relative standard deviation of the RMS of a record as long as the time-domain statistics window, "
                 "about the exact RMS {where} (the sea's components beat over the record)",
                 lambda r, q: (r.record_spread or {}).get(q)),
    LoopVariable("force_rms", "dof", None, "RMS control force {where} (frequency domain)",
                 lambda r, d: r.rms[f"force_{d}"]),
    LoopVariable("power_mean", None, "W", "mean absolute control power Σ E|F_j v_j| {where} (frequency domain)",
                 lambda r, _: r.power_mean),
    LoopVariable("tower_base_moment_rms", None, "N·m", "RMS tower-base bending moment {where} (frequency domain)",
                 lambda r, _: r.rms["tower_base_moment"]),
    LoopVariable("tower_base_del", None, "N·m", "tower-base damage-equivalent load over {duration} {where} (Dirlik)",
                 lambda r, _: r.tower_base_del),
    LoopVariable("actuator_force_rms", "actuator", "N", "RMS force of each actuator {where} (frequency domain)",
                 lambda r, a: r.rms[f"actuator_{a}"]),
    LoopVariable("actuator_force_maximum", "actuator", "N",
                 "expected largest actuator force in {duration} {where} (Davenport)",
                 lambda r, a: r.maximum[f"actuator_{a}"]),
    LoopVariable("actuator_force_exceedance", "actuator", "1",
                 "probability of reaching the actuator's force limit within {duration} {where} (Rice; NaN: no limit "
                 "given)", lambda r, a: r.exceedance[f"actuator_{a}"]),
    LoopVariable("force_beyond_actuators", None, "1",
                 "share of the RMS force no actuator delivers, ‖(I − BB⁺)F‖/‖F‖, {where} (the LQG's and H2's ideal "
                 "forces on every DOF; 0 for IMSC)", lambda r, _: r.force_beyond_actuators),
    LoopVariable("stroke_rms", "damper", "m", "RMS stroke of each mass damper {where} (frequency domain)",
                 lambda r, d: r.rms[d]),
    LoopVariable("stroke_maximum", "damper", "m", "expected largest stroke in {duration} {where} (Davenport)",
                 lambda r, d: r.maximum[d]),
    LoopVariable("stroke_exceedance", "damper", "1",
                 "probability of reaching the stroke limit within {duration} {where} (Rice; NaN: no limit given)",
                 lambda r, d: r.exceedance[d]),
)}
"""Every number a loop record gives the Dataset, once: what ``evaluate``'s default efforts, trade-off
curves and equal-effort comparisons write, each under its prefix (:func:`loop_variables`)."""


def loop_variables(loops: Mapping[str, Sequence[LoopRecord | None]], names: Sequence[str], *, prefix: str = "",
                   where: str, coords: Mapping[str, Sequence[str]], units: Mapping[str, str], duration: float,
                   curve: bool = False, over: Mapping[str, str] | None = None) -> dict[str, tuple]:
    """The variables ``names`` of :data:`LOOP_VARIABLES` over the strategies' records, as
    ``{prefix + name: (dims, values, units, long name)}``: NaN where a strategy has no record there (an
    unstable loop, a curve's missing point, a comparison not reached) or the record no number.

    Parameters
    ----------
    loops : mapping of str to sequence of LoopRecord or None
        Per strategy, its records: one (``curve`` False) or one per effort point, padded with None.
    names : sequence of str
        The variables to write (keys of :data:`LOOP_VARIABLES`).
    prefix : str
        Put before each name (``"tradeoff_"``, ``"equal_effort_"``).
    where : str
        The loops' effort in the long names (``"at the default effort"``).
    coords : mapping of str to sequence of str
        The entries of each dimension a variable runs over (``"quantity"``: the performance quantities).
    units : mapping of str to str
        The units of a dimension's entries, for the variables whose units go by them.
    duration : float
        [s] The statistics duration, said in the long names.
    curve : bool
        The records run over the effort points (a dimension ``effort_point`` after the strategy).
    over : mapping of str to str or None
        A variable's dimension where it differs from the table's (the trade-off's forces: ``rigid_dof``).

    Returns
    -------
    dict
    """
    from ..conventions import duration_words

    out = {}
    for name in names:
        v = LOOP_VARIABLES[name]
        dim = (over or {}).get(name, v.over)
        keys = list(coords[dim]) if dim else [None]
        points = max((len(recs) for recs in loops.values()), default=0)
        vals = np.array([[[np.nan if r is None or (x := v.value(r, k)) is None else float(x) for k in keys]
                          for r in recs] for recs in loops.values()], float).reshape(len(loops), points, len(keys))
        vals = vals if curve else vals[:, 0]
        vals = vals if dim else vals[..., 0]
        dims = ("strategy",) + (("effort_point",) if curve else ()) + ((dim,) if dim else ())
        out[prefix + name] = (dims, vals, v.units if v.units is not None else units[dim],
                              v.long_name.format(where=where, duration=duration_words(duration)))
    return out
