"""Whole-sea evaluation on the independent truth plant.

The strategies of :mod:`semisub.strategies` (single-segment, all-segment and whole-sea IMSC, a
centralised LQG baseline and the H2 bound) on the same Cummins truth plant, the same irregular
sea and the same noise draws, each judged two ways:

* **time domain** at its default effort: the closed loop simulated over ``evaluation.duration``
  (statistics after ``evaluation.warmup``): RMS and maximum of every DOF, RMS and peak force,
  power, response spectra;
* **frequency domain**: the exact steady-state RMS of the same loop from its transfer functions
  over the sea's components and the sensors' noise (:mod:`semisub.simulate.frequency`), at the
  default effort (checked against the time domain: ``time_to_frequency_ratio``) and over a sweep
  of the effort scalar (the trade-off curves), compared at equal RMS pitch moment.

An unmoored DOF's displacement is split into its wave-frequency part (a second-order high-pass
at a quarter of the lowest sea frequency, realised on the measured velocity, so every controller
can see it) and the drift (the rest), reported on its own.  The stability margin of every loop
is the distance of its least stable eigenvalue from the unit circle, as a rate.
"""

from __future__ import annotations

import logging
import time

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from .config import Config
from .conventions import dof_unit, force_unit, quantity_unit, units_by_dof
from .control.multisegment import BandFilter, MultiSegmentController
from .design import SegmentDesign
from .errors import DesignError, SemisubError
from .experiment import (Draws, Experiment, draw, LoopStatistics, SeaState, truth_loop, loop_margin, load_draws,
                         controller_builder, default_effort, h2_weighting, match_effort, segment_bank,
                         single_segment_force, whole_sea)
from .pipeline import SegmentModel
from .experiment.records import LoopRecord, loop_variables, measure
from .plant import Plant
from .simulate.discrete import DiscreteSystem, simulate_lti
from .simulate.fatigue import rainflow_del
from .simulate.frequency import periodic_state
from .strategies import imsc_controller
from .truth import TruthPlant
from .truth.cummins import wave_forces
from .workers import Workers

Progress = Callable[[str], None]

STAGES = ("truth plant", "uncontrolled", "segment designs", "sea force model", "whole-sea design",
          "frequency domain", "time domain", "metrics", "time domain with the loads", "quadratic drag",
          "saturated run", "trade-off curves and matches", "drag about each loop")
"""The stages :func:`evaluate` announces through ``progress``, in order (the loads' only with a load
beside the waves; the drag's only with ``platform.members``; the saturated run only where an actuator
has a force or rate limit or a mass damper a stroke limit).  The trade-off curves, the matches and
the drag about each loop start in worker processes before the time domain and are collected last."""


@dataclass(frozen=True)
class Evaluation:
    """Records and metrics of every strategy."""

    t: NDArray[np.float64]
    dof_names: tuple[str, ...]
    displacement: dict[str, NDArray]
    velocity: dict[str, NDArray]
    force: dict[str, NDArray]
    margins: dict[str, float]
    controller: MultiSegmentController | None
    """The all-segment scheme's controller (None: ``all_segments`` was not run)."""
    truth: TruthPlant
    sea_frequencies: NDArray
    wave_force: NDArray
    metrics: dict[str, Any]
    """The nested record written as ``summary.json`` (the same numbers as ``statistics``, and the
    designs' records: radiation fit, force model, whole-sea owners, filters)."""
    statistics: xr.Dataset
    """Every strategy's numbers, typed (:func:`statistics_dataset`): what the reports and the CLI read."""
    designs: tuple[SegmentDesign, ...] = ()
    wave_frequency: dict[str, dict[str, NDArray]] | None = None
    """Per strategy, each unmoored DOF's wave-frequency displacement (drift removed)."""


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


def _run_strategies(truth_d: DiscreteSystem, controllers: dict[str, DiscreteSystem], c_meas: NDArray,
                    u: NDArray, duration: float, say: Progress, omega: NDArray,
                    wave_phasors: NDArray) -> tuple[dict, dict, dict]:
    """Simulate each controller closed on the truth plant from the sea's steady state (the
    periodic solution under the wave force, :func:`periodic_state`); a fast-growing loop is only
    reported.  Returns the truth states (nx, K) and control forces (N, K) of each strategy, and
    the margins.
    """
    states, force, margins, worst = {}, {}, {}, {}
    nx, n = truth_d.a.shape[0], truth_d.b.shape[1]
    for name, ctrl in controllers.items():
        cl = truth_loop(truth_d, ctrl, c_meas)
        margins[name], worst[name] = loop_margin(cl.a, truth_d.dt)
        if margins[name] * duration < -5.0:
            # A closed loop that grows by more than e⁵ over the run is reported, not simulated.
            states[name] = np.full((nx, u.shape[1]), np.nan)
            force[name] = np.full((n, u.shape[1]), np.nan)
            continue
        ell = cl.b.shape[1] - wave_phasors.shape[1]
        s0 = periodic_state(cl, omega, np.hstack([wave_phasors, np.zeros((wave_phasors.shape[0], ell))]))
        _, y = simulate_lti(cl, u, s0)
        states[name], force[name] = y[:nx], y[nx : nx + n]
    return states, force, (margins, worst)


def frequency_record(exp: Experiment, state: SeaState, st: LoopStatistics,
                     record_length: float | None = None) -> dict[str, Any]:
    """A loop's exact steady-state statistics as the summary reports them (its :class:`LoopRecord`,
    :func:`semisub.experiment.records.measure`): RMS of every DOF's displacement and velocity (an unmoored
    DOF's displacement has no steady state: None, its wave-frequency part instead), of every force,
    the mean power Σ E|F_j v_j|, the performance quantities, the tower-base moment and its DEL, each
    actuator's force against its limit; every RMS None for an unstable loop (one rule).  With
    ``record_length``: also the relative spread of each quantity's RMS over a record that long."""
    return evaluation_view(exp, measure(exp, state, st, exp.statistics_settings, record_length))


def evaluation_view(exp: Experiment, rec: LoopRecord) -> dict[str, Any]:
    """The record as ``summary.json`` holds a loop's frequency-domain statistics."""
    names, wf = exp.names, exp.truth.wf_rows
    out: dict[str, Any] = {
        "stability_margin": rec.stability_margin,
        "rms": {**{d: rec.rms[d] for d in names}, **{f"{names[j]}_wave_frequency": rec.rms[f"{names[j]}_wave_frequency"]
                                                    for j in wf}},
        "rms_velocity": {d: rec.rms[f"{d}_velocity"] for d in names},
        "force_rms": {d: rec.rms[f"force_{d}"] for d in names},
        "power_mean": rec.power_mean,
        "performance": {q: rec.rms[q] for q in rec.performance},
    }
    if rec.record_spread is not None:
        out["rms_record_spread"] = dict(rec.record_spread)
    if "tower_base_moment" in rec.rms:
        out["tower_base_moment"] = rec.rms["tower_base_moment"]
    out["tower_base_del"] = rec.tower_base_del
    out["actuator_force"] = {a.name: {"rms": rec.rms[q], "maximum": rec.maximum[q], "exceedance": rec.exceedance[q]}
                             for a in exp.actuators for q in (f"actuator_{a.name}",)}
    out["force_beyond_actuators"] = rec.force_beyond_actuators
    return out


def _draws(exp: Experiment, state: SeaState) -> Draws:
    """The time-domain run's draws (``evaluation.seed``) over ``evaluation.duration``, the
    statistics after ``evaluation.warmup``."""
    ev = exp.cfg.evaluation
    t = np.arange(0.0, ev.duration + 0.5 * ev.time_step, ev.time_step)
    return draw(exp, state, ev.seed, t, ev.warmup)


def _loads_time_domain(exp: Experiment, state: SeaState, draws: Draws, controllers: dict, margins: dict,
                       fd: dict, loads: dict) -> dict[str, Any] | None:
    """Every stable loop simulated on the truth plant with the waves and every load together (their
    mean and sinusoids, :class:`semisub.experiment.LoadDraws`; from the steady state of both), each performance
    quantity's record mean and standard deviation beside the frequency domain's: the loads' summed
    mean and ``√(waves² + Σ loads²)`` (independent parts)."""
    ld = load_draws(exp, state, exp.cfg.evaluation.seed)
    if ld is None:
        return None
    t, keep = draws.t, draws.keep
    u = draws.wave + ld.force(t)
    omega, start = ld.start(state.freqs, draws.start)
    stable = {k: c for k, c in controllers.items() if margins.get(k, -1.0) > 0}
    states, _, _ = _run_strategies(exp.truth.discrete, stable, exp.truth.c_meas, np.vstack([u, draws.noise]),
                                   exp.cfg.evaluation.duration, lambda _m: None, omega, start)
    states["uncontrolled"], _ = simulate_lti(exp.truth.discrete, u, periodic_state(exp.truth.discrete, omega, start))
    out: dict[str, Any] = {"static_start": ld.static, "strategies": {}}
    for name in exp.evaluated:
        recs = [loads[k]["strategies"].get(name) for k in loads if isinstance(loads[k], dict) and "strategies" in loads[k]]
        if name not in states or any(r is None for r in recs) or any(v is None for v in fd[name]["performance"].values()):
            out["strategies"][name] = None
            continue
        x = states[name][:, keep]
        rec: dict[str, Any] = {"mean": {}, "std": {}, "mean_frequency_domain": {}, "std_frequency_domain": {},
                               "std_ratio": {}}
        for q, r in exp.performance:
            rec["mean"][q] = float(np.mean(x[r]))
            rec["std"][q] = float(np.std(x[r]))
            means = [lr["mean"][q] for lr in recs]
            rec["mean_frequency_domain"][q] = None if any(m is None for m in means) else float(sum(means))
            sd = float(np.sqrt(fd[name]["performance"][q] ** 2 + sum(lr["rms"][q] ** 2 for lr in recs)))
            rec["std_frequency_domain"][q] = sd
            rec["std_ratio"][q] = _ratio(rec["std"][q], sd)
        out["strategies"][name] = rec
    return out


def _time_statistics(states: NDArray, force: NDArray, keep: NDArray, exp: Experiment) -> dict[str, Any]:
    """The quantities of :func:`frequency_record` from a simulated record (t ≥ warm-up)."""
    n, names, wf = exp.n, exp.names, exp.truth.wf_rows
    x, f = states[:, keep], force[:, keep]
    rms = np.sqrt(np.mean(x**2, axis=1))
    out = {"rms_wave_frequency": {f"{names[j]}_wave_frequency": float(rms[r]) for j, r in wf.items()},
           "drift_rms": {names[j]: float(np.sqrt(np.mean((x[n + j] - x[r]) ** 2))) for j, r in wf.items()},
           "performance": {q: float(rms[r]) for q, r in exp.performance},
           "force_rms": {nm: float(v) for nm, v in zip(names, np.sqrt(np.mean(f**2, axis=1)))}}
    if exp.base_row is not None:
        out["tower_base_moment"] = float(np.sqrt(np.mean((exp.base_row[: x.shape[0]] @ x) ** 2)))
    return out


Curve = list[tuple[float, LoopRecord]]
"""A strategy's trade-off curve: (effort scale, record) at each scale with a loop."""


def _tradeoff(exp: Experiment, state: SeaState, build: Callable[[float], DiscreteSystem], scales: NDArray) -> Curve:
    """One strategy's record at each effort scale of ``scales`` whose controller can be designed."""
    curve: Curve = []
    for sc in scales:
        try:
            curve.append((float(sc), measure(exp, state, exp.statistics(state, build(float(sc))),
                                             exp.statistics_settings)))
        except (DesignError, np.linalg.LinAlgError, ValueError):
            continue
    return curve


def _curve_view(exp: Experiment, curve: Curve) -> dict[str, Any]:
    """The curve as ``summary.json`` holds it: lists over the effort points (None where unstable)."""
    recs = [r for _, r in curve]

    def along(q: str) -> list[float | None]:
        return [r.rms[q] for r in recs]

    return {"effort_scale": [sc for sc, _ in curve], "stability_margin": [r.stability_margin for r in recs],
            "performance": {q: along(q) for q in recs[0].performance} if recs else {q: [] for q, _ in exp.performance},
            "force_rms": {d: along(f"force_{d}") for d in exp.names[: exp.n_rigid]},
            "power_mean": [r.power_mean for r in recs],
            "stroke_rms": {d.name: along(d.name) for d in exp.plant.beam.dampers},
            "tower_base_moment": [r.rms.get("tower_base_moment") for r in recs],
            "tower_base_del": [r.tower_base_del for r in recs],
            "actuator_force_rms": {a.name: along(f"actuator_{a.name}") for a in exp.actuators},
            "actuator_force_maximum": {a.name: [r.maximum[f"actuator_{a.name}"] for r in recs]
                                          for a in exp.actuators}}


@dataclass(frozen=True)
class Matching:
    """Each controlled strategy at the effort scale where one quantity has a target RMS."""

    quantity: str
    """The named quantity matched (``force_pitch``: the effort; ``d1``: a damper's stroke)."""
    target: float | None
    """Its RMS to match (None: the reference has none, an unstable loop: nothing matched)."""
    reference: str
    """The strategy whose RMS it is."""
    found: dict[str, tuple[float, LoopRecord] | None]
    """Per controlled strategy, the effort scale and its record there (None: no stable scale reaches it)."""

    def above_bound(self) -> dict[str, dict[str, float | None]]:
        """Per strategy, each performance quantity's RMS over the H2 bound's at the same target, minus 1."""
        bound = self.found.get("h2")
        out = {}
        for name, hit in self.found.items():
            if hit is not None:
                rec = hit[1]
                out[name] = {q: (rec.rms[q] / bound[1].rms[q] - 1 if bound and rec.rms[q] is not None
                                 and bound[1].rms[q] else None) for q in rec.performance}
        return out


@dataclass(frozen=True)
class Loops:
    """Every loop ``evaluate`` measured, as records: what its Dataset's loop variables are assembled
    from (:func:`semisub.experiment.records.loop_variables`)."""

    default: dict[str, LoopRecord]
    """Each strategy at its default effort."""
    curves: dict[str, Curve]
    """Each controlled strategy's trade-off curve."""
    equal_effort: Matching
    """Each controlled strategy at the single-segment IMSC's effort."""
    equal_stroke: Matching | None
    """Each controlled strategy at the passive damper's stroke (None: no damper)."""


@dataclass(frozen=True)
class _Target:
    """A quantity every controlled strategy is matched on: its name, its entry of
    ``[truth state; force]``, the RMS to spend and the strategy whose RMS that is."""

    quantity: str
    index: int
    rms: float
    reference: str

    def piece(self, name: str) -> str:
        """The name strategy ``name``'s match is kept under (:class:`FinishedWork`)."""
        return f"matched_{name}_{self.index}_{self.rms!r}"


def _effort_target(exp: Experiment, state: SeaState) -> _Target | None:
    """The single-segment IMSC's RMS force on the effort DOF (the pitch moment where there is a
    pitch); None where that loop is unstable on the truth plant or spends nothing."""
    dof = exp.effort_dof
    effort = single_segment_force(exp, state)
    return _Target(f"force_{dof}", exp.nx + exp.names.index(dof), effort, "single_segment") if effort else None


def _stroke_target(exp: Experiment, records: dict[str, LoopRecord]) -> _Target | None:
    """The first mass damper's RMS stroke on the uncontrolled plant (the passive damper's): what
    active control buys over the passive damper at the same stroke (issue 24).  None without a
    damper, or where it does not move."""
    dampers = exp.plant.beam.dampers
    if not dampers:
        return None
    d = dampers[0].name
    stroke = records["uncontrolled"].rms[d]
    return _Target(d, exp.n + exp.names.index(d), stroke, "uncontrolled") if stroke else None


def strategy_loops(exp: Experiment, name: str, scales: NDArray, curve: Curve | None,
                   targets: tuple[_Target, ...]) -> tuple[Curve, list[tuple[float, LoopRecord] | None]]:
    """Strategy ``name``'s trade-off curve at ``scales`` (``curve``: one already finished) and, for
    each target, the effort scale at which it spends the target's RMS and its record there (None: no
    stable scale reaches it; :func:`match_effort`, bracketed by the curve's points).  One piece of
    :func:`_comparisons`, in this process or a worker (:class:`semisub.workers.Workers`)."""
    state = exp.sea_state()
    build = controller_builder(exp, state, name)
    if curve is None:
        curve = _tradeoff(exp, state, build, scales)
    found: list[tuple[float, LoopRecord] | None] = []
    for t in targets:
        hit = match_effort(lambda sc: exp.statistics(state, build(sc)), t.index, t.rms,
                           [(sc, rec.rms[t.quantity]) for sc, rec in curve])
        found.append(None if hit is None else (hit[0], measure(exp, state, hit[1], exp.statistics_settings)))
    return curve, found


def _kept_curve(piece: Any, single: bool = False) -> Curve | None:
    """A kept piece (:class:`FinishedWork`) as (effort scale, record) pairs: a curve, or with
    ``single`` a comparison's one pair (or none: not reached); None where the piece is missing or is
    not of that shape (recomputed, not trusted)."""
    if not isinstance(piece, list) or (single and len(piece) > 1):
        return None
    try:
        return [(float(sc), LoopRecord.from_json(r)) for sc, r in piece]
    except (TypeError, ValueError):
        return None


def _matching_view(exp: Experiment, m: Matching) -> dict[str, Any]:
    """The comparison as ``summary.json`` holds it: per strategy its effort scale, responses, forces,
    power, tower-base moment and DEL, strokes, actuators and distance above the H2 bound."""
    above = m.above_bound()
    out = {}
    for name, hit in m.found.items():
        if hit is None:
            out[name] = None
            continue
        v = evaluation_view(exp, hit[1])
        out[name] = {"effort_scale": hit[0], "performance": v["performance"], "force_rms": v["force_rms"],
                     "power_mean": v["power_mean"], "stability_margin": v["stability_margin"],
                     "tower_base_moment": v.get("tower_base_moment"), "tower_base_del": v["tower_base_del"],
                     "stroke_rms": {d.name: v["rms"][d.name] for d in exp.plant.beam.dampers},
                     "actuator_force": v["actuator_force"], "above_bound": above[name]}
    return out


class FinishedWork:
    """The slow pieces of an evaluation (each strategy's trade-off curve and equal-effort match),
    kept on disk as each finishes and reused by a rerun of the same inputs, as a sweep's case files
    are: an interrupted or killed ``evaluate`` loses only the piece it was computing.

    The folder is ``$SEMISUB_EVALUATE_CACHE`` (``off``: nothing kept), else
    ``$XDG_CACHE_HOME/semisub/evaluate`` (``~/.cache``), one subfolder per key: the SHA-256 of the
    whole configuration, the digests of its data files and of semisub's own source, so that a
    changed number, file or program never reuses a piece.  A piece is JSON (NaN kept), written
    atomically; one that cannot be read is recomputed, one that cannot be written is said once."""

    def __init__(self, cfg: Config) -> None:
        import hashlib
        import json
        import os
        from pathlib import Path

        from .pipeline import data_file_digests

        where = os.environ.get("SEMISUB_EVALUATE_CACHE", "")
        self.folder: Path | None = None
        self.reused: list[str] = []
        self._said = False
        if where.lower() == "off":
            return
        src = Path(__file__).resolve().parent
        code = hashlib.sha256()
        for f in sorted(src.rglob("*.py")):
            code.update(f.read_bytes())
        config = cfg.model_dump(mode="json")
        config["evaluation"].pop("workers")  # where the pieces run does not change them
        key = hashlib.sha256(json.dumps({"config": config, "data": data_file_digests(cfg),
                                         "code": code.hexdigest()}, sort_keys=True).encode()).hexdigest()
        from .hydro.bem import default_cache_dir

        root = Path(where) if where else default_cache_dir().parent / "evaluate"  # beside the BEM's
        self.folder = root / key[:24]

    def get(self, name: str) -> Any | None:
        """The piece ``name`` a previous run of these inputs finished, or None."""
        import json

        if self.folder is None:
            return None
        path = self.folder / f"{name}.json"
        try:
            obj = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        self.reused.append(name)
        return obj

    def put(self, name: str, obj: Any) -> None:
        """Keep the finished piece ``name`` (a plain dict of numbers, lists, None and NaN)."""
        import json

        from .fileio import write_text_atomic

        if self.folder is None:
            return
        try:
            write_text_atomic(self.folder / f"{name}.json", json.dumps(_plain(obj), allow_nan=True))
        except (OSError, ValueError, TypeError, SemisubError) as exc:
            if not self._said:
                logging.getLogger(__name__).warning("finished work is not kept for a rerun: %s", exc)
                self._said = True


def _plain(obj: Any) -> Any:
    """``obj`` with numpy scalars and arrays as Python numbers and lists."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def evaluate(cfg: Config, progress: Progress | None = None) -> Evaluation:
    """Run every strategy on the truth plant: time domain at the default effort, frequency domain
    at the default and over the effort sweep (module docstring).

    Parameters
    ----------
    cfg : Config
        the whole configuration (its ``[evaluation]`` section in particular).
    progress : callable or None
        called with the name of each stage as it starts.

    Returns
    -------
    Evaluation
    """
    from contextlib import nullcontext

    from threadpoolctl import threadpool_limits

    # with worker processes, every piece runs on one BLAS thread wherever it runs, the plant included
    with threadpool_limits(limits=1) if cfg.evaluation.workers > 1 else nullcontext():
        return _evaluate(cfg, progress or (lambda _m: None))


def _evaluate(cfg: Config, say: Progress) -> Evaluation:
    say("truth plant")
    start = time.perf_counter()
    exp = Experiment(Plant(cfg))
    say("uncontrolled")
    state = exp.sea_state()
    draws = _draws(exp, state)
    say("segment designs")
    bank = segment_bank(exp, state) if "all_segments" in exp.evaluated else None
    say("sea force model")
    shaping = state.shaping
    say("whole-sea design")
    whole = whole_sea(exp, state) if "whole_sea" in exp.evaluated else None
    say("frequency domain")
    setup = time.perf_counter() - start  # what a worker process repeats before its first piece
    defaults, controllers, records, grids = _default_loops(exp, state, draws)
    work = Workers(exp, _workers(exp, setup, time.perf_counter() - start - setup))
    with work:
        ev = _evaluation(exp, state, draws, bank, shaping, whole, defaults, controllers, records, say, work)
    ev.metrics["truth_grid"] = truth_grid_metrics(exp, state, grids)
    return ev


def truth_grid_metrics(exp: Experiment, state: SeaState, grids: dict) -> dict[str, Any]:
    """The truth sea's grid as the reports state it: its equal bins, the components after refining
    around the uncontrolled plant's resonances, those resonances, and every default-effort loop
    whose resonance the grid still does not resolve (the share its variance may be off by and the
    count of ``evaluation.truth_components`` that resolves it)."""
    from .simulate.frequency import resolving_spacing

    count = exp.cfg.evaluation.truth_components
    unresolved = {}
    for name, grid in grids.items():
        if grid is None:
            continue
        err, wr, sigma, gap = grid
        unresolved[name] = {"error": float(err), "low": float(1.0 - np.tanh(np.pi * sigma / gap)),
                            "omega": float(wr), "half_width": float(sigma), "spacing": float(gap),
                            "resolving_count": int(np.ceil(count * gap / resolving_spacing(sigma)))}
    return {"equal_bins": int(count), "components": int(state.freqs.size),
            "refined": [{"omega": w, "half_width": sg, "added": k} for w, sg, k in state.refined],
            "unresolved": unresolved}


def _workers(exp: Experiment, setup: float, loops: float) -> int:
    """How many processes the per-strategy pieces run in: ``evaluation.workers`` where they are
    expected to take inline more than :data:`WORKERS_PAY` times what a worker spends starting and
    building the plant before its first piece (:data:`WORKER_START`, and ``setup`` as this process
    took), else 1.  The expectation: each
    strategy's loop as the default loops took (``loops`` for all of them), times the curve's effort
    points and about six steps of matching, and as much again for the drag about its loop."""
    n = exp.cfg.evaluation.workers
    if n <= 1:
        return 1
    ev = exp.cfg.evaluation
    per_loop = loops / max(len(exp.evaluated), 1)
    expected = per_loop * (ev.effort_points + 6) * (len(exp.evaluated) - 1) * 2
    use = n if expected > WORKERS_PAY * (setup + WORKER_START) else 1
    logging.getLogger(__name__).info("per-strategy pieces: about %.0f s inline, %.0f s to build a worker: %d process%s",
                                     expected, setup, use, "es" if use > 1 else "")
    return use


WORKER_START = 2.0
"""[s] What a spawned worker takes to start Python and import semisub, numpy and scipy (1.9 s measured
on the 2-core machine)."""

WORKERS_PAY = 3.0
"""How many times a worker's set-up the per-strategy pieces must be expected to take inline before
they are spread over worker processes (:func:`_workers`)."""


def _evaluation(exp: Experiment, state: SeaState, draws: Draws, bank, shaping, whole, defaults: dict[str, float],
                controllers: dict, records: dict[str, LoopRecord], say: Progress, work: Workers) -> Evaluation:
    """The rest of :func:`evaluate`, from its default loops on (the per-strategy pieces in ``work``)."""
    cfg = exp.cfg
    fd = {k: evaluation_view(exp, r) for k, r in records.items()}
    # the per-strategy pieces start in the workers, and this process runs the time domain meanwhile
    comparisons = _comparisons(exp, state, defaults, records, say, work)
    members = getattr(exp.plant.hydro, "model", None) is not None
    drag_loops = _self_consistent_metrics(exp, defaults, fd, work, say) if members else None
    say("time domain")
    states, force, margins, worst = _time_domain(exp, state, draws, controllers, say)
    say("metrics")
    metrics = _strategy_metrics(exp, state, draws, states, force, margins, fd, defaults)
    allseg = None if bank is None else imsc_controller(bank.designs, bank.filters, cfg.evaluation.time_step,
                                                       cfg.simulation.integrator)
    metrics.update(_design_metrics(exp, state, bank, whole, shaping, controllers, draws, allseg))
    metrics["mass_dampers"] = _damper_metrics(exp, records, state)
    metrics["wave_drift"] = _wave_drift_metrics(exp, state)
    _beside_the_waves(exp, state, draws, controllers, margins, fd, metrics, say)
    record = float(np.count_nonzero(draws.keep)) * cfg.evaluation.time_step
    if exp.plant.beam.dampers:  # the same plant and sea without the dampers, uncontrolled
        bare = exp.without_dampers
        bare_state = bare.sea_state()
        metrics["without_dampers"] = frequency_record(bare, bare_state, bare.statistics(bare_state, None), record)
    _nonlinear_runs(exp, state, draws, controllers, states, margins, metrics, say)
    loops = comparisons()
    metrics.update(_comparison_metrics(exp, loops))
    if drag_loops is not None:
        metrics["members"]["self_consistent"] = drag_loops()
    metrics["least_stable_frequency"] = worst
    metrics["least_stable_mode"] = _nearest_mode(exp, worst.get("uncontrolled"))
    metrics["statistics_duration"] = exp.statistics_settings.duration
    n, names = exp.n, exp.names
    return Evaluation(draws.t, names, {k: v[n : 2 * n] for k, v in states.items()},
                      {k: v[:n] for k, v in states.items()}, force, margins, allseg, exp.truth.plant, state.freqs,
                      draws.wave, metrics, statistics_dataset(metrics, names, exp.n_rigid, loops),
                      () if bank is None else tuple(bank.designs),
                      {k: {names[j]: v[r] for j, r in exp.truth.wf_rows.items()} for k, v in states.items()})


def _default_loops(exp: Experiment, state: SeaState, draws: Draws) -> tuple[dict, dict, dict[str, LoopRecord], dict]:
    """Each strategy's default effort, its controller there, its record (with the spread of a record
    as long as the time domain's statistics window) and its least resolved resonance in the sea's grid
    (None: resolved); a sea grid too coarse for a loop is said."""
    defaults = {k: default_effort(exp, state, k) for k in exp.evaluated if k != "uncontrolled"}
    controllers = {k: controller_builder(exp, state, k)(defaults[k]) for k in exp.evaluated if k != "uncontrolled"}
    record = float(np.count_nonzero(draws.keep)) * exp.cfg.evaluation.time_step
    stats = {k: exp.statistics(state, controllers.get(k), k, resolution=True) for k in exp.evaluated}
    for k, st in stats.items():
        say_resolution(k, st.grid, state.freqs.size, "evaluation.truth_components", "the truth sea")
    return defaults, controllers, {k: measure(exp, state, st, exp.statistics_settings, record)
                                   for k, st in stats.items()}, {k: st.grid for k, st in stats.items()}


def _time_domain(exp: Experiment, state: SeaState, draws: Draws, controllers: dict, say: Progress):
    """Every loop's record on the truth plant from the sea's steady state (the uncontrolled plant's
    too), and every loop's margin and least stable frequency."""
    truth = exp.truth.discrete
    states_u, _ = simulate_lti(truth, draws.wave, periodic_state(truth, state.freqs, draws.start))
    states, force, (margins, worst) = _run_strategies(truth, controllers, exp.truth.c_meas,
                                                      np.vstack([draws.wave, draws.noise]),
                                                      exp.cfg.evaluation.duration, say, state.freqs, draws.start)
    m0, w0 = loop_margin(truth.a, truth.dt)
    return ({"uncontrolled": states_u, **states}, {"uncontrolled": np.zeros((exp.n, draws.t.size)), **force},
            {"uncontrolled": m0, **margins}, {"uncontrolled": w0, **worst})


def _comparisons(exp: Experiment, state: SeaState, defaults: dict[str, float], records: dict[str, LoopRecord],
                 say: Progress, work: Workers) -> Callable[[], "Loops"]:
    """The trade-off curves and the equal-effort and equal-stroke matches (:func:`strategy_loops`
    per strategy, started in ``work``'s processes; the call returned collects them), each kept as
    it finishes (:class:`FinishedWork`) and reused by a rerun of the same inputs.  A strategy
    already at a target (within 0.1 %: the reference itself, or its default effort) is matched there."""
    ev = exp.cfg.evaluation
    scales = np.geomspace(*ev.effort_range, ev.effort_points) if ev.effort_points else np.array([])
    controlled = [k for k in exp.evaluated if k != "uncontrolled"]
    kept = FinishedWork(exp.cfg)
    effort, stroke = _effort_target(exp, state), _stroke_target(exp, records)
    targets = [t for t in (effort, stroke) if t is not None]
    curves: dict[str, Curve] = {}
    found: dict[_Target, dict[str, tuple[float, LoopRecord] | None]] = {t: {} for t in targets}
    jobs: dict[str, tuple] = {}
    for k in controlled:
        curve = _kept_curve(kept.get(f"tradeoff_{k}"))
        todo = []
        for t in targets:
            now = records[k].rms[t.quantity]
            if k == t.reference or (now is not None and abs(now / t.rms - 1) < 1e-3):
                found[t][k] = (defaults[k], records[k])
            elif (done := _kept_curve(kept.get(t.piece(k)), single=True)) is not None:
                found[t][k] = done[0] if done else None
            else:
                todo.append(t)
        if curve is None or todo:
            jobs[k] = (k, scales, curve, tuple(todo))
        else:
            curves[k] = curve
    pending = work.submit(strategy_loops, jobs)

    def finished(k: str, result: tuple[Curve, list]) -> None:
        curve, hits = result
        if jobs[k][2] is None:
            kept.put(f"tradeoff_{k}", [[sc, r.to_json()] for sc, r in curve])
        curves[k] = curve
        for t, hit in zip(jobs[k][3], hits):
            found[t][k] = hit
            kept.put(t.piece(k), [] if hit is None else [[hit[0], hit[1].to_json()]])
        if len(curves) < len(controlled):
            say(f"trade-off curves and matches: {k} finished, {len(curves)} of {len(controlled)}")

    def collect() -> Loops:
        say("trade-off curves and matches")
        pending.collect(finished)
        if kept.reused:
            logging.getLogger(__name__).info("reused %d pieces a previous run of these inputs finished (%s)",
                                             len(kept.reused), kept.folder)
        dampers = exp.plant.beam.dampers
        return Loops(records, {k: curves[k] for k in controlled},
                     Matching(f"force_{exp.effort_dof}", None, "single_segment", {}) if effort is None else
                     Matching(effort.quantity, effort.rms, effort.reference, {k: found[effort][k] for k in controlled}),
                     None if not dampers else
                     Matching(dampers[0].name, records["uncontrolled"].rms[dampers[0].name], "uncontrolled",
                              {} if stroke is None else {k: found[stroke][k] for k in controlled}))

    return collect


def _comparison_metrics(exp: Experiment, loops: "Loops") -> dict[str, Any]:
    """The curves and matches as ``summary.json`` holds them."""
    effort, stroke = loops.equal_effort, loops.equal_stroke
    return {"tradeoff": {k: _curve_view(exp, c) for k, c in loops.curves.items()},
            "equal_effort": {"dof": exp.effort_dof, "force_rms": effort.target, "reference": effort.reference,
                             "strategies": _matching_view(exp, effort)},
            "equal_stroke": None if stroke is None else {
                "damper": stroke.quantity, "stroke_rms": stroke.target, "reference": stroke.reference,
                "strategies": _matching_view(exp, stroke)}}


def _beside_the_waves(exp: Experiment, state: SeaState, draws: Draws, controllers: dict, margins: dict, fd: dict,
                      metrics: dict[str, Any], say: Progress) -> None:
    """The loads beside the waves through every loop (and their record with the waves), the H2 cost of
    what the bound was designed for, and the actuators."""
    ev = exp.cfg.evaluation
    metrics["loads"] = _load_metrics(exp, state, controllers, fd)
    if metrics["loads"]:
        say("time domain with the loads")
        metrics["loads_time_domain"] = _loads_time_domain(exp, state, draws, controllers, margins, fd, metrics["loads"])
    if state.design_loads:  # the H2 bound's cost of the disturbance it was designed for: waves and loads
        z_scale, f_ref = h2_weighting(exp, state)
        designed = [k for k, ld in state.loads.items() if ld in state.design_loads]
        for name, rec in metrics["strategies"].items():
            rec["h2_cost"] = h2_cost(fd[name], z_scale, f_ref, ev.h2_control_weight,
                                     [metrics["loads"][k]["strategies"][name] for k in designed])
        metrics["h2_weighting"]["loads"] = designed
    metrics["actuators"] = {a.name: {"kind": a.kind, "column": dict(zip(exp.names, map(float, a.column))),
                                     "bandwidth_hz": None if a.bandwidth is None else a.bandwidth / (2 * np.pi),
                                     "dead_time": a.delay_samples(ev.time_step) * ev.time_step,
                                     "force_limit": a.force_limit, "rate_limit": a.rate_limit}
                            for a in exp.actuators}


def _nonlinear_runs(exp: Experiment, state: SeaState, draws: Draws, controllers: dict, states: dict,
                    margins: dict, metrics: dict[str, Any], say: Progress) -> None:
    """The members' quadratic drag (time domain; their drag about each loop, in the frequency domain,
    is :func:`_self_consistent_metrics`'s) and the run with the actuators' limits and the end stops,
    where there are any."""
    members = getattr(exp.plant.hydro, "model", None) is not None
    if members:
        say("quadratic drag")
        metrics["quadratic_drag"] = _saturated_metrics(exp, state, draws, controllers, states, margins,
                                                       limits=False, drag=True)
        metrics["members"] = _member_metrics(exp)
    if any(a.force_limit or a.rate_limit for a in exp.actuators) or exp.stops:
        say("saturated run")
        metrics["saturated"] = _saturated_metrics(exp, state, draws, controllers, states, margins, drag=members)


def _strategy_metrics(exp: Experiment, state: SeaState, draws: Draws, states: dict, force: dict,
                      margins: dict, fd: dict, defaults: dict) -> dict[str, Any]:
    """Per strategy: the stability margin and default effort, the time-domain record's statistics
    (``time_domain``: RMS, maximum, reductions of every DOF, forces, power, drift) beside the exact
    ones (``frequency_domain``), their ratio, the tower-base moment and the H2 cost."""
    n, keep, names = exp.n, draws.keep, exp.names
    metrics = _metrics(draws.t[keep], names, {k: v[n : 2 * n, keep] for k, v in states.items()},
                       {k: v[:n, keep] for k, v in states.items()}, {k: v[:, keep] for k, v in force.items()},
                       margins, exp.cfg.evaluation.time_step)
    unc = fd["uncontrolled"]
    z_scale, f_ref = h2_weighting(exp, state)
    r = exp.cfg.evaluation.h2_control_weight
    for name, record in list(metrics["strategies"].items()):
        td, f = _time_statistics(states[name], force[name], keep, exp), fd[name]
        record.update(drift_rms=td["drift_rms"], rms_wave_frequency=td["rms_wave_frequency"],
                      performance=td["performance"])
        margin = record.pop("stability_margin")
        # one meaning per name: the record's statistics under time_domain, the exact ones under
        # frequency_domain, each with the same keys where they measure the same thing
        rec = metrics["strategies"][name] = {
            "stability_margin": margin, "effort_scale": defaults.get(name), "time_domain": record,
            "frequency_domain": f, "time_to_frequency_ratio": {q: _ratio(td["performance"][q], f["performance"][q])
                                                               for q, _ in exp.performance}}
        f["rms_reduction"] = {q: _reduction(f["performance"][q], unc["performance"][q]) for q, _ in exp.performance}
        if "tower_base_moment" in f:
            rec["tower_base_moment"] = {"rms": f["tower_base_moment"], "rms_time_domain": td["tower_base_moment"],
                                        "rms_reduction": _reduction(f["tower_base_moment"], unc["tower_base_moment"])}
        rec["h2_cost"] = h2_cost(f, z_scale, f_ref, r)
    metrics["h2_weighting"] = {"control_weight": r, "response_scale": z_scale, "force_reference": f_ref}
    return metrics


def _damper_metrics(exp: Experiment, records: dict[str, LoopRecord], state: SeaState) -> dict[str, Any]:
    """Per mass damper and strategy (its :class:`LoopRecord`): the stroke's RMS, its expected maximum
    over the statistics duration (Davenport, from the stroke's and its velocity's variance, m₀ and
    m₂) and the probability of reaching the end stops
    within the statistics duration (Rice), with the force between mass and structure (None: an unstable loop).

    With a stroke limit L, also the damper's authority at the sea's peak: a stroke of RMS L/4 (its
    3-hour maximum about L) at the frequency ω_p of the sea's largest component moves the mass
    with an inertial force of RMS m ω_p² L/4, which at the damper's height z above the tower base
    is a base moment of RMS m ω_p² (L/4) z: the most the damper can change the RMS tower-base
    moment by at that frequency, whatever controls it."""
    out: dict[str, Any] = {}
    w_peak = float(state.freqs[int(np.argmax(state.amps))])
    base = records["uncontrolled"].rms.get("tower_base_moment")
    for d in exp.plant.beam.dampers:
        rec: dict[str, Any] = {"mass": d.mass, "height": d.height, "frequency_hz": d.frequency / (2 * np.pi),
                               "damping": d.damping, "stroke_limit": d.stroke_limit, "strategies": {}}
        if d.stroke_limit:
            force = d.mass * w_peak**2 * d.stroke_limit / 4
            rec["authority"] = {"omega_peak": w_peak, "force_rms": force, "base_moment_rms": force * d.height,
                                "fraction_of_base_moment": force * d.height / base if base else None}
        for s, r in records.items():
            rec["strategies"][s] = {
                "stroke_rms": r.rms[d.name], "stroke_maximum": r.maximum[d.name],
                "stroke_exceedance": r.exceedance[d.name],
                "force_rms": r.rms[f"force_{d.name}"]}
        out[d.name] = rec
    return out


def _wave_drift_metrics(exp: Experiment, state: SeaState) -> dict[str, Any] | None:
    """The mean and slow drift of the plant in the truth sea (:mod:`semisub.loads`; issue 25), where
    the hydrodynamics have a far field (a BEM solve): the mean force, the mean offset of every DOF
    (None for an unmoored one), the slow-drift force's RMS, and the far field's energy defect over
    the sea's band (its quality: zero for a body that absorbs nothing)."""
    from .loads import DRIFT_DOFS

    wd = state.drift
    if wd is None:
        return None
    band = (wd.omega >= state.freqs[0]) & (wd.omega <= state.freqs[-1])
    return {"mean_force": dict(zip(DRIFT_DOFS, map(float, wd.mean_force))),
            "slow_force_rms": dict(zip(DRIFT_DOFS, map(float, wd.slow_force_rms))),
            "offset": None if wd.offset is None else dict(zip(exp.names, map(float, wd.offset))),
            "unmoored": list(wd.unmoored),
            "source": wd.source,
            "energy_defect_max": (float(np.max(np.abs(wd.energy_defect[band]))) if band.any() and wd.source != "table"
                                  else None),
            "diffraction_defect_max": (float(np.max(np.abs(wd.diffraction_defect[band])))
                                       if band.any() and wd.diffraction_defect is not None else None),
            "radiated_power_error": {d: (float(np.max(np.abs(wd.radiated_power[band, j, 0] - wd.radiated_power[band, j, 1]))
                                               / np.max(wd.radiated_power[band, j, 1]))
                                         if band.any() and wd.radiated_power is not None
                                         and np.max(wd.radiated_power[band, j, 1]) > 0 else None)
                                     for d, j in zip(exp.plant.platform.dofs, exp.plant.platform.indices)},
            "coefficient": {"omega": wd.omega.tolist(), "surge": wd.coefficient[:, 0].tolist(),
                            "sway": wd.coefficient[:, 1].tolist(), "energy_defect": wd.energy_defect.tolist()}}


LOAD_COUNT_KEYS = {"wind": "wind.components"}
"""The configuration key that sets each load's count of sinusoids."""

LINEAR_TILT = float(np.radians(10.0))
"""[rad] The mean roll, pitch or yaw beyond which a load's mean offset is said to leave the range of
semisub's model, linear about the undisplaced platform (its hydrostatics and lines taken there)."""


def say_resolution(name: str, grid, count: int, key: str, what: str) -> None:
    """One line on stderr when a loop's resonance inside a sum of sinusoids' band is narrower than
    their spacing resolves (:func:`semisub.simulate.frequency.grid_resolution`): by how much its
    variance depends on where the components fall, and the count of ``key`` that resolves it (the
    local spacing goes as 1/count, for equal and for log-spaced components alike)."""
    if grid is None:
        return
    from .simulate.frequency import GRID_TOLERANCE, resolving_spacing

    err, wr, sigma, gap = grid
    need = int(np.ceil(count * gap / resolving_spacing(sigma)))
    low = 1.0 - np.tanh(np.pi * sigma / gap)
    logging.getLogger(__name__).warning(
        "%s: %s's components (spacing %.3g rad/s at %.4g rad/s) do not resolve this loop's resonance there "
        "(half-width %.3g rad/s): its frequency-domain variance may be off by −%.0f %% to +%.0f %%, depending on where "
        "the components fall; %s ≥ %d (now %d) resolves it to %.0f %%", name, what, gap, wr, sigma, 100 * low,
        100 * err, key, need, count, 100 * GRID_TOLERANCE)


def _load_metrics(exp: Experiment, state: SeaState, controllers: dict, fd: dict) -> dict[str, Any] | None:
    """Each load beside the first-order waves (:attr:`SeaState.loads`: the wave drift, the wind)
    through every strategy's loop on the truth plant (:meth:`Experiment.load_statistics`): the mean
    (None: a loaded DOF has no restoring) and the RMS of every performance quantity, every DOF's
    displacement and the tower-base moment (None: an unstable loop)."""
    if not state.loads:
        return None
    out: dict[str, Any] = {}
    for key, load in state.loads.items():
        loops = {}
        for name in exp.evaluated:
            # one rule: a loop without statistics (unstable, or an inaccurate steady state) has none here
            st = None if any(v is None for v in fd[name]["performance"].values()) else \
                exp.load_statistics(state, controllers.get(name), load, resolution=True)
            if st is None:
                loops[name] = None
                continue
            say_resolution(name, st.grid, load.frequencies.size, LOAD_COUNT_KEYS.get(key, f"the {key} load's count"),
                           f"the {key} load")
            rec = {"mean": {q: st.mean_of(exp.row(r)) for q, r in exp.performance},
                   "rms": {q: st.rms(exp.row(r)) for q, r in exp.performance},
                   "force_rms": {d: st.rms(exp.row(exp.nx + k)) for k, d in enumerate(exp.names)},
                   "mean_displacement": {d: st.mean_of(exp.row(exp.n + j)) for j, d in enumerate(exp.names)}}
            if exp.base_row is not None:
                rec["tower_base_moment_mean"] = st.mean_of(exp.base_row)
                rec["tower_base_moment_rms"] = st.rms(exp.base_row)
            loops[name] = rec
        force = {d: float(np.sqrt(np.sum(load.amplitudes[:, j] ** 2) / 2)) for j, d in enumerate(exp.names)}
        drifting = [exp.names[j] for j in sorted(exp.truth.free) if load.mean[j] != 0]
        log = logging.getLogger(__name__)
        if drifting:
            log.warning("%s: its mean acts on %s, which has no restoring (no mooring): the platform drifts under it, "
                        "so it has no mean response", key, ", ".join(drifting))
        unc = loops.get("uncontrolled")
        tilted = {d: v for d, v in (unc or {}).get("mean_displacement", {}).items()
                  if d in ("roll", "pitch", "yaw") and v is not None and abs(v) > LINEAR_TILT}
        for d, v in tilted.items():
            log.warning("%s: the mean %s is %.4g rad (%.3g°), beyond the %g° within which semisub's model, linear "
                        "about the undisplaced platform, holds", key, d, v, np.degrees(v), np.degrees(LINEAR_TILT))
        out[key] = {"long_name": load.long_name, "mean_force": dict(zip(exp.names, map(float, load.mean))),
                    "force_rms": force, "components": int(load.frequencies.size), "strategies": loops,
                    "drifting": drifting, "beyond_linear": tilted}
    from .pipeline import build_rotor

    rot = build_rotor(exp.cfg, exp.plant.beam) if "wind" in out else None
    if rot is not None:
        thrust, _, z_hub = rot
        out["wind"]["rotor"] = {"hub_height": z_hub, "hub_speed": thrust.hub_speed, "mean_thrust": thrust.mean_thrust,
                                "thrust_derivative": thrust.derivative, "area": thrust.area,
                                "direction": exp.cfg.wind.direction}
    return out


def _self_consistent_metrics(exp: Experiment, defaults: dict[str, float], fd: dict, work: Workers,
                             say: Progress) -> Callable[[], dict[str, Any]]:
    """Every stable strategy with the members' drag linearised about its own loop's response
    (:func:`drag_about_loop`, per strategy started in ``work``'s processes; the call returned
    collects them), in the order of the strategies."""
    out: dict[str, Any] = {}
    jobs = {}
    for name in exp.evaluated:
        ref = fd[name]
        if any(v is None for v in ref["performance"].values()):
            out[name] = None
        else:
            jobs[name] = (name, defaults.get(name), ref["performance"], ref.get("tower_base_moment"))

    def finished(name: str, result: tuple[dict | None, str | None]) -> None:
        out[name], failure = result
        if failure:
            logging.getLogger(__name__).warning("%s: %s", name, failure)
        if len(out) < len(exp.evaluated):
            say(f"drag about each loop: {name} finished, {len(out)} of {len(exp.evaluated)}")

    pending = work.submit(drag_about_loop, jobs)

    def collect() -> dict[str, Any]:
        say("drag about each loop")
        pending.collect(finished)
        return {name: out[name] for name in exp.evaluated}

    return collect


def drag_about_loop(exp: Experiment, name: str, effort: float | None, performance: dict[str, float],
                    base_moment: float | None) -> tuple[dict[str, Any] | None, str | None]:
    """Strategy ``name`` at ``effort`` with the members' drag linearised about its own loop's
    response (:meth:`Experiment.self_consistent_drag`) instead of the uncontrolled one's: the steps,
    and the RMS of every performance quantity and of the tower-base moment over the plant-linearised
    loop's (``performance``, ``base_moment``); under ``harmonics`` the same with the drag's second-
    and third-order terms (and its ends' fifth order and up) added through that loop
    (:meth:`Experiment.drag_harmonics`): the frequency domain's counterpart of the time domain with
    the quadratic drag itself.  Also why it has none (the linearisation did not settle), else None.
    One piece of :func:`_self_consistent_metrics`, in this process or a worker."""
    state = exp.sea_state()
    ctrl = None if effort is None else controller_builder(exp, state, name)(effort)
    try:
        res = exp.self_consistent_drag(state, ctrl)
    except DesignError as exc:
        return None, str(exc)
    if res is None:
        return None, None
    st, lin, steps = res
    rec: dict[str, Any] = {"iterations": steps,
                           "rms_ratio": {q: _ratio(st.rms(exp.row(r)), performance[q]) for q, r in exp.performance}}
    if exp.base_row is not None and base_moment is not None:
        rec["tower_base_moment_ratio"] = _ratio(st.rms(exp.base_row), base_moment)
    # and the drag's second- and third-order terms through the same loop (semisub.hydro.harmonics)
    cov = exp.drag_harmonics(state, ctrl, lin)
    if cov is not None:
        both = LoopStatistics(st.stability_margin, st.least_stable_frequency, st.covariance + cov, st.response)
        rec["harmonics"] = {"rms_ratio": {q: _ratio(both.rms(exp.row(r)), performance[q]) for q, r in exp.performance}}
        if "tower_base_moment_ratio" in rec:
            rec["harmonics"]["tower_base_moment_ratio"] = _ratio(both.rms(exp.base_row), base_moment)
    return rec, None


def _member_metrics(exp: Experiment) -> dict[str, Any]:
    """The members' drag linearisation (:func:`semisub.loads.linearise_members`): its steps, the
    linear damping it gives each kept rigid DOF beside the radiation damping at the sea's peak,
    and the largest RMS relative speeds it was linearised at; with ``platform.quadratic_damping``
    its equivalent damping and the RMS velocities of its own linearisation."""
    h = exp.plant.hydro
    idx, dofs = exp.plant.platform.indices, exp.plant.platform.dofs
    spec = exp.plant.spectrum
    lo, hi = h.frequency_range
    peak = float(np.clip(spec.peak_frequency, lo, hi))
    rad = np.asarray(h.radiation_damping(peak), float)
    st, lin = h.model.strips, h.linearisation
    names = [m.name or f"member {i + 1}" for i, m in enumerate(h.model.members)]
    per = {}
    for i, nm in enumerate(names):
        sel = st.member == i
        per[nm] = {"strips": int(sel.sum()),
                   "rms_relative_speed": float(lin.strip_rms[sel].max()) if sel.any() else None}
    return {"iterations": h.iterations, "peak_frequency": peak,
            "viscous_damping": {d: float(h.viscous_damping[j, j]) for d, j in zip(dofs, idx)},
            "radiation_damping_at_peak": {d: float(rad[j, j]) for d, j in zip(dofs, idx)},
            "end_rms_relative_speed": [float(v) for v in lin.end_rms],
            "members": per,
            # the platform's own quadratic drag (platform.quadratic_damping), its B_eq's diagonal and
            # the RMS velocities it was linearised at; None without it
            "quadratic_damping": None if not np.any(h.model.quadratic) else {
                d: {"equivalent_damping": float(lin.rigid[j, j]), "rms_velocity": float(lin.rigid_rms[j])}
                for d, j in zip(dofs, idx)}}


def _saturated_metrics(exp: Experiment, state: SeaState, draws: Draws, controllers: dict, states: dict,
                       margins: dict, *, limits: bool = True, drag: bool = False) -> dict[str, Any]:
    """Every stable strategy at its default effort, rerun on the same draws with the actuators'
    force and rate limits and the dampers' end stops (``limits``) and with the members' quadratic
    drag in place of its linearisation (``drag``; :func:`semisub.simulate.devices.saturated_run`):
    how often each limit is reached and what the nonlinearities cost in RMS against the linear record.

    Per strategy (None: unstable): the record's RMS of every performance quantity and of the
    tower-base moment with the limits (``rms``), over the linear record's (``rms_ratio``), the
    tower-base DEL by rainflow counting of both (over the record, ``sweep.wohler_exponent`` and
    ``sweep.equivalent_frequency``); per actuator the largest force, the fraction of samples at
    the force and at the rate limit and how often each is reached per hour; per end stop the
    impacts per hour and the largest stroke with and without the stops; the largest and the mean
    absolute control power Σ|F_j v_j| [W] and the energy per hour [J]."""
    from .simulate.devices import saturated_run

    keep, dt = draws.keep, exp.cfg.evaluation.time_step
    hours = float(np.count_nonzero(keep)) * dt / 3600.0
    lead = draws.t.size
    wave, noise, quad = _lead_in(exp, state, draws, lead, drag)
    stops = exp.stops if limits else ()
    out: dict[str, Any] = {"record_hours": hours, "lead_in": lead * dt, "quadratic_drag": drag, "limits": limits,
                           "end_stop_stiffness": {s.name: s.stiffness for s in stops}, "strategies": {}}
    truth = exp.truth
    for name in exp.evaluated:
        ctrl = controllers.get(name)
        if name != "uncontrolled" and (ctrl is None or margins.get(name, -1.0) <= 0):
            out["strategies"][name] = None
            continue
        if ctrl is None:
            x0, z0 = periodic_state(truth.discrete, state.freqs, draws.start, -lead), None
        else:
            cl = truth_loop(truth.discrete, ctrl, truth.c_meas)
            ell = truth.c_meas.shape[0]
            s0 = periodic_state(cl, state.freqs, np.hstack([draws.start, np.zeros((draws.start.shape[0], ell))]), -lead)
            x0, z0 = s0[:exp.nx], s0[exp.nx:]
        with np.errstate(all="ignore"):
            run = saturated_run(truth.discrete, truth.c_meas, ctrl,
                                exp.actuators if ctrl is not None and limits else (), stops, wave, noise, x0, z0,
                                record_from=lead, drag=quad)
        out["strategies"][name] = _limited_record(exp, run, states[name][:, keep], keep, hours,
                                                  limits, ctrl is not None)
    return out


def _lead_in(exp: Experiment, state: SeaState, draws: Draws, lead: int, drag: bool):
    """The wave force and the noise of a lead-in of ``lead`` samples before the record (the same sea,
    its own noise: the limited loop starts from the linear loop's steady state, and its own transient
    decays before the record) and the record's; with ``drag`` the members' quadratic drag over both."""
    dt = exp.cfg.evaluation.time_step
    t_lead = (np.arange(lead) - lead) * dt
    plant = state.plant
    wave = np.hstack([wave_forces(plant.hydro, plant.platform.indices, exp.n, state.freqs, state.amps, draws.phases,
                                  t_lead), draws.wave])
    rng = np.random.default_rng([exp.cfg.evaluation.seed, 1])
    noise = np.hstack([rng.standard_normal((draws.noise.shape[0], lead)) * state.noise_rms[:, None], draws.noise])
    quad = None
    if drag:
        from .simulate.drag import QuadraticDrag

        h = plant.hydro
        quad = QuadraticDrag(h.model, h.linearisation, plant.platform.indices, state.freqs, state.amps, draws.phases,
                             np.concatenate([t_lead, draws.t]))
    return wave, noise, quad


def _limited_record(exp: Experiment, run, lin_x: NDArray, keep: NDArray, hours: float, limits: bool,
                    controlled: bool) -> dict[str, Any]:
    """One loop's run with the limits (or the drag) against its linear record ``lin_x`` (:func:`_saturated_metrics`)."""
    n, nx, sw = exp.n, exp.nx, exp.statistics_settings
    n_eq = sw.equivalent_frequency * hours * 3600.0
    x, f = run.states[:, keep], run.force[:, keep]
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(f))):
        return {"diverged": True}

    def rms(rec: NDArray) -> dict[str, float]:
        return {q: float(np.sqrt(np.mean(rec[r] ** 2))) for q, r in exp.performance}

    rec: dict[str, Any] = {"rms": rms(x), "rms_ratio": {}}
    lin = rms(lin_x)
    rec["rms_ratio"] = {q: _ratio(v, lin[q]) for q, v in rec["rms"].items()}
    if exp.base_row is not None:
        m_sat, m_lin = exp.base_row[:nx] @ x, exp.base_row[:nx] @ lin_x  # the beam's state alone
        rec["tower_base_moment"] = float(np.sqrt(np.mean(m_sat**2)))
        rec["tower_base_moment_ratio"] = _ratio(rec["tower_base_moment"], float(np.sqrt(np.mean(m_lin**2))))
        rec["tower_base_del"] = rainflow_del(m_sat, sw.wohler_exponent, n_eq)
        rec["tower_base_del_linear"] = rainflow_del(m_lin, sw.wohler_exponent, n_eq)
    if not limits:
        return rec
    u = run.actuator_force[:, keep]
    rec["actuators"] = {a.name: {"force_maximum": float(np.max(np.abs(u[j]))) if u.size else 0.0,
                                 "force_limit": a.force_limit, "rate_limit": a.rate_limit,
                                 "at_force_limit": float(run.force_limited[j]),
                                 "force_limit_events_per_hour": float(run.force_events[j]) / hours,
                                 "at_rate_limit": float(run.rate_limited[j]),
                                 "rate_limit_events_per_hour": float(run.rate_events[j]) / hours}
                        for j, a in enumerate(exp.actuators)} if controlled else {}
    rec["end_stops"] = {st.name: {"limit": st.limit, "impacts_per_hour": float(run.stop_events[i]) / hours,
                                  "beyond": float(run.stop_fraction[i]),
                                  "stroke_maximum": float(np.max(np.abs(x[n + st.dof]))),
                                  "stroke_maximum_linear": float(np.max(np.abs(lin_x[n + st.dof])))}
                        for i, st in enumerate(exp.stops)}
    p = np.abs(f * x[:n]).sum(axis=0)  # the control force's power (the end stops' apart)
    rec["power_peak"], rec["power_mean"] = float(np.max(p)), float(np.mean(p))
    rec["energy_per_hour"] = rec["power_mean"] * 3600.0
    return rec


def _device_variables(data: dict, metrics: dict, strategies: list[str], quantities: list[str], q_units: str) -> None:
    """The devices' variables of :func:`statistics_dataset` beside their records' (issue 24): each
    actuator's limits and dynamics, and the saturated run."""
    acts = metrics.get("actuators") or {}
    an = list(acts)
    dn = list(metrics.get("mass_dampers") or {})
    for key, unit, ln in (("force_limit", "N", "the actuator's force limit (NaN: none)"),
                          ("rate_limit", "N/s", "the actuator's force-rate limit (NaN: none)"),
                          ("bandwidth_hz", "Hz", "the actuator's first-order bandwidth (NaN: instantaneous)"),
                          ("dead_time", "s", "the actuator's dead time, in whole samples")):
        if an:
            data[f"actuator_{key}"] = (("actuator",), [_nan(acts[a][key]) for a in an], unit, ln)
    sat = metrics.get("saturated")
    if not sat:
        return
    ss = sat["strategies"]

    def pick(s: str, f) -> float:
        r = ss.get(s)
        return np.nan if r is None or r.get("diverged") else _nan(f(r))

    data["saturated_rms"] = (("strategy", "quantity"), [[pick(s, lambda r, q=q: r["rms"][q]) for q in quantities]
                                                        for s in strategies], q_units,
                             "RMS of the time-domain record with the actuators' limits and the end stops")
    data["saturated_rms_ratio"] = (("strategy", "quantity"),
                                   [[pick(s, lambda r, q=q: r["rms_ratio"][q]) for q in quantities] for s in strategies],
                                   "1", "RMS with the limits over the linear record's (same sea and noise)")
    for key, unit, ln in (("power_peak", "W", "largest absolute control power Σ|F_j v_j| with the limits"),
                          ("energy_per_hour", "J", "control energy per hour, mean Σ|F_j v_j| × 3600 s, with the "
                                                   "limits"),
                          ("tower_base_moment", "N·m", "RMS tower-base bending moment with the limits"),
                          ("tower_base_moment_ratio", "1", "RMS tower-base moment with the limits over the linear "
                                                          "record's"),
                          ("tower_base_del", "N·m", "tower-base DEL with the limits (rainflow, the record)"),
                          ("tower_base_del_linear", "N·m", "tower-base DEL of the linear record (rainflow)")):
        if all(ss.get(s) is None or ss[s].get("diverged") or key in ss[s] for s in strategies):
            data[f"saturated_{key}"] = (("strategy",), [pick(s, lambda r, k=key: r.get(k)) for s in strategies],
                                        unit, ln)
    if an:
        for key, unit, ln in (("force_maximum", "N", "largest actuator force with the limits"),
                              ("at_force_limit", "1", "fraction of the record at the force limit"),
                              ("force_limit_events_per_hour", "1/h", "times per hour the force limit is reached"),
                              ("at_rate_limit", "1", "fraction of the record at the rate limit"),
                              ("rate_limit_events_per_hour", "1/h", "times per hour the rate limit is reached")):
            data[f"saturated_{key}"] = (("strategy", "actuator"),
                                        [[pick(s, lambda r, a=a, k=key: (r["actuators"].get(a) or {}).get(k))
                                          for a in an] for s in strategies], unit, ln)
    stops = list(sat["end_stop_stiffness"])
    if stops:
        for key, unit, ln in (("impacts_per_hour", "1/h", "impacts on the end stops per hour"),
                              ("stroke_maximum", "m", "largest stroke with the end stops"),
                              ("stroke_maximum_linear", "m", "largest stroke of the linear record (no end stops)")):
            vals = [[pick(s, lambda r, d=d, k=key: r["end_stops"][d][k]) if d in stops else np.nan for d in dn]
                    for s in strategies]
            data[f"end_stop_{key}"] = (("strategy", "damper"), vals, unit, ln)


def _ratio_variables(data: dict, tower: bool, prefix: str, records: dict, strategies: list[str], quantities: list[str],
                     what: str) -> None:
    """``{prefix}_rms_ratio`` (strategy, quantity) and, with a tower, ``{prefix}_tower_base_moment_ratio``
    (strategy) from per-strategy records of ``rms_ratio`` and ``tower_base_moment_ratio`` (NaN where a
    strategy has none, or its run diverged)."""
    def pick(s_: str, f) -> float:
        r = records.get(s_)
        return np.nan if not r or r.get("diverged") else _nan(f(r))

    data[f"{prefix}_rms_ratio"] = (("strategy", "quantity"), [[pick(s_, lambda r, q=q: r["rms_ratio"][q])
                                                               for q in quantities] for s_ in strategies], "1",
                                   "RMS with " + what)
    if tower:
        data[f"{prefix}_tower_base_moment_ratio"] = (
            ("strategy",), [pick(s_, lambda r: r.get("tower_base_moment_ratio")) for s_ in strategies], "1",
            "RMS tower-base bending moment with " + what)


def _ratio(a: float | None, b: float | None) -> float | None:
    return a / b if a is not None and b else None


def _reduction(x: float | None, ref: float | None) -> float | None:
    """1 − x/ref (None where either is unknown: an unstable loop, or nothing to reduce)."""
    return 1 - x / ref if x is not None and ref else None


def _nearest_mode(exp: Experiment, omega: float | None) -> str | None:
    """The design model's mode (its label) whose frequency |Im λ| is nearest ``omega`` [rad/s]: what
    the truth plant's least stable mode is, named."""
    if omega is None or not np.isfinite(omega):
        return None
    modes = exp.plant.model(exp.cfg.evaluation.single_segment or exp.cfg.sea.segment).basis.modes
    if not modes:
        return None
    m = min(modes, key=lambda m: abs(abs(m.eigenvalue.imag) - omega))
    dof = getattr(m, "dominant_dof", None)
    return m.label + (f" ({dof})" if dof and dof not in m.label else "")


def _sea_metrics(cfg: Config, state: SeaState) -> dict[str, Any]:
    """The sea state as the report states it: spectrum, convention, Hs, its peak period and energy m₀
    (and the standard convention's Hs of that energy, 4√m₀)."""
    spec = state.plant.spectrum
    m0 = float(spec.total_energy)
    sea = cfg.sea
    return {"spectrum": sea.spectrum, "convention": sea.convention, "significant_wave_height": sea.significant_wave_height,
            "peak_period": float(2 * np.pi / spec.peak_frequency), "energy": m0, "standard_height": float(4 * np.sqrt(m0)),
            "peak_enhancement": sea.peak_enhancement if sea.spectrum == "jonswap" else None}


def _design_metrics(exp: Experiment, state: SeaState, bank, whole, shaping, controllers: dict,
                    draws: Draws, allseg: MultiSegmentController) -> dict[str, Any]:
    """What the report says about the designs: radiation fit, force model, whole-sea owners, filters."""
    truth, cfg = exp.truth.plant, exp.cfg
    rigid = exp.names[: exp.n_rigid]
    lo, hi = cfg.evaluation.truth_frequency_range
    dw = (hi - lo) / cfg.evaluation.truth_components  # the equal bins' (refined ones beat slower still)
    t_keep = draws.t[draws.keep]
    out: dict[str, Any] = {
        "radiation_fit": {"order": truth.radiation.order, "r2_kernel": truth.radiation.r2_kernel,
                          "r2_damping": truth.radiation.r2_damping, "r2_added_mass": truth.radiation.r2_added_mass},
        "shaping_filter": {"resonators": int(shaping.centres.size), "states": shaping.order,
                           "band": [float(shaping.centres[0]), float(shaping.centres[-1])],
                           "variance_ratio": dict(zip(rigid, map(float, shaping.variance_ratio))),
                           "r2_density": dict(zip(rigid, map(float, shaping.r2)))},
        "loads_force_model": _loads_model_metrics(exp, state),
        "whole_sea": None if whole is None else {
            "omega": whole.omega, "owners": whole.owners(), "controller_states": int(controllers["whole_sea"].a.shape[0]),
            "closed_loop": {d.mode.label: [d.closed_loop.real, abs(d.closed_loop.imag)]
                            for _, _, imsc in whole.parts for d in imsc.modes}},
        "statistics_window": {"warmup": cfg.evaluation.warmup, "length": float(t_keep[-1] - t_keep[0]),
                              "difference_period": float(2 * np.pi / dw)},
        "wave_frequency_cutoff": exp.cutoff,
        "sea": _sea_metrics(cfg, state),
        "structural_damping_ratio": cfg.superstructure.damping_ratio,
        "segments": None if bank is None else bank.segments,
        "single_segment": None if bank is None else bank.single,
    }
    if bank is None:  # the all-segment scheme was not run: no filters, no controller to describe
        return out
    dt, integ = cfg.evaluation.time_step, cfg.simulation.integrator
    k = bank.segments.index(bank.single)
    single = imsc_controller([bank.designs[k]], [BandFilter(bank.single, 0.0, float("inf"), "allpass", None)],
                             dt, integ)
    out.update(_controller_metrics(allseg, single, bank.filters, bank.models, exp.names, exp.truth.sensors, dt))
    from .design import POOR_REALISATION

    out["poor_realisation"] = {str(seg): poor for seg, d in zip(bank.segments, bank.designs)
                               if (poor := {m.mode.label: float(d.imsc.realisation_error.get(m.mode.label, 0.0))
                                            for m in d.imsc.modes
                                            if d.imsc.realisation_error.get(m.mode.label, 0.0) > POOR_REALISATION})}
    return out


def _loads_model_metrics(exp: Experiment, state: SeaState) -> dict[str, Any] | None:
    """The loads' force model the designs see (:attr:`SeaState.loads_force_model`): which loads, its
    size and band, and per loaded DOF its variance over the loads' and the R² of its variance per band."""
    lf = state.loads_force_model
    if lf is None:
        return None
    loaded = [k for k, d in enumerate(exp.names) if any(np.any(ld.amplitudes[:, k]) for ld in state.design_loads)]
    return {"loads": [k for k, ld in state.loads.items() if ld in state.design_loads],
            "resonators": int(lf.centres.size), "states": lf.order,
            "band": [float(lf.centres.min()), float(lf.centres.max())],
            "variance_ratio": {exp.names[k]: float(lf.variance_ratio[k]) for k in loaded},
            "r2_band_variance": {exp.names[k]: float(lf.r2[k]) for k in loaded}}


def h2_cost(stats: dict[str, Any], z_scale: dict[str, float], f_ref: dict[str, float], r: float,
            loads: list[dict[str, Any] | None] = ()) -> float | None:
    """The H2 bound's cost of any loop, ``Σ_q σ_q²/σ_q0² + r Σ_j σ_Fj²/F_ref,j²`` (per unit time),
    from its frequency-domain statistics, with each of ``loads`` (a load's record of the same loop,
    :func:`_load_metrics`: independent of the waves, so the variances add) where the bound was
    designed for them: the H2 controller has the least of every linear one (None for an unstable
    loop, or one without statistics)."""
    if stats["stability_margin"] <= 0 or any(v is None for v in stats["performance"].values()):
        return None
    if any(ld is None for ld in loads):
        return None
    var = {q: stats["performance"][q] ** 2 + sum(ld["rms"][q] ** 2 for ld in loads) for q in z_scale}
    fvar = {d: stats["force_rms"][d] ** 2 + sum(ld["force_rms"][d] ** 2 for ld in loads) for d in f_ref}
    return float(sum(var[q] / z_scale[q] ** 2 for q in z_scale) + r * sum(fvar[d] / f_ref[d] ** 2 for d in f_ref))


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


UNSTABLE = "NaN where the loop is unstable on the truth plant (no steady state)"


def _nan(x: float | None) -> float:
    return np.nan if x is None else float(x)


@dataclass(frozen=True)
class _Frame:
    """The Dataset's coordinates and units, from the metrics and records once."""

    strategies: list[str]
    names: list[str]
    rigid: list[str]
    quantities: list[str]
    q_units: str
    free: list[str]
    coords: dict[str, list[str]]
    units: dict[str, str]
    tower: bool
    duration: float

    def table(self, loops: Mapping[str, Sequence[LoopRecord | None]], names: list[str], prefix: str, where: str,
              curve: bool = False, over: Mapping[str, str] | None = None) -> dict[str, tuple]:
        """:func:`semisub.experiment.records.loop_variables` over this frame."""
        return loop_variables(loops, names, prefix=prefix, where=where, coords=self.coords, units=self.units,
                              duration=self.duration, curve=curve, over=over)

    def stacked(self, found: Mapping[str, tuple[float, LoopRecord] | None]) -> dict[str, list]:
        """Per strategy its one record of a comparison (None: not reached, or no comparison)."""
        return {s: [None if found.get(s) is None else found[s][1]] for s in self.strategies}


def _frame(metrics: dict[str, Any], names: tuple[str, ...], n_rigid: int, loops: "Loops") -> _Frame:
    st = metrics["strategies"]
    names_ = list(names)
    rigid = names_[:n_rigid]
    quantities = list(st["uncontrolled"]["frequency_domain"]["performance"])
    q_units = "; ".join(f"{q}: {quantity_unit(q)}" for q in quantities)
    coords = {"quantity": quantities, "dof": names_, "rigid_dof": rigid, "actuator": list(metrics.get("actuators") or {}),
              "damper": list(metrics.get("mass_dampers") or {})}
    units = {"quantity": q_units, "dof": units_by_dof(force_unit, names_), "rigid_dof": units_by_dof(force_unit, rigid)}
    return _Frame(list(st), names_, rigid, quantities, q_units, list(st["uncontrolled"]["time_domain"]["drift_rms"]),
                  coords, units, "tower_base_moment" in loops.default["uncontrolled"].rms, metrics["statistics_duration"])


def statistics_dataset(metrics: dict[str, Any], names: tuple[str, ...], n_rigid: int, loops: "Loops") -> xr.Dataset:
    """Every strategy's numbers as typed variables over (strategy, quantity, effort point, DOF):
    the exact frequency-domain RMS at the default effort and its time-domain check, the reductions,
    every force, the power, the margins and H2 costs, the drift, the trade-off curves and the
    equal-effort comparison, each with its unit and long name; NaN where the loop is unstable.

    This is what the reports, the figures and the CLI read (``Evaluation.statistics``); the nested
    ``metrics`` are kept only for ``summary.json``, holding the same numbers.  The loops' numbers come
    from their records (``loops``) through one table (:data:`semisub.experiment.records.LOOP_VARIABLES`).
    """
    f = _frame(metrics, names, n_rigid, loops)
    data = {**_strategy_variables(f, metrics), **_loop_part(f, metrics, loops)}
    _device_variables(data, metrics, f.strategies, f.quantities, f.q_units)
    data.update(_load_variables(f, metrics))
    data.update(_drag_variables(f, metrics))
    data.update(_damper_variables(f, metrics, loops))
    points = max([len(c) for c in loops.curves.values()] + [0])
    return _labelled(f, metrics, data, points)


def _strategy_variables(f: _Frame, metrics: dict[str, Any]) -> dict[str, tuple]:
    """Each strategy's margin, effort, time-domain RMS, reductions, H2 cost, drift."""
    st, ss, qs = metrics["strategies"], f.strategies, f.quantities
    fd = {s: st[s]["frequency_domain"] for s in ss}
    data = {
        "stability_margin": (("strategy",), [st[s]["stability_margin"] for s in ss], "1/s",
                             "stability margin of the loop on the truth plant, −max Re(log z)/T"),
        "effort_scale": (("strategy",), [_nan(st[s].get("effort_scale")) for s in ss], "1",
                         "default effort scalar (NaN: uncontrolled)"),
        "rms_time_domain": (("strategy", "quantity"), [[_nan(st[s]["time_domain"]["performance"][q]) for q in qs]
                                                       for s in ss], f.q_units,
                            "RMS of the time-domain record at the default effort"),
        "rms_reduction": (("strategy", "quantity"), [[_nan(fd[s]["rms_reduction"][q]) for q in qs] for s in ss], "1",
                          "1 − RMS / uncontrolled RMS (frequency domain)"),
        "h2_cost": (("strategy",), [_nan(st[s]["h2_cost"]) for s in ss], "1",
                    "H2 cost in the bound's weighting (lower is better)"),
    }
    if f.free:
        data["drift_rms"] = (("strategy", "free_dof"), [[_nan(st[s]["time_domain"]["drift_rms"][d]) for d in f.free]
                                                        for s in ss], units_by_dof(dof_unit, f.free),
                             "RMS of the drift (displacement below the wave-frequency cut-off; time domain)")
    if f.tower:
        data["tower_base_moment_rms_time_domain"] = (
            ("strategy",), [_nan(st[s]["tower_base_moment"]["rms_time_domain"]) for s in ss], "N·m",
            "RMS tower-base bending moment of the time-domain record")
        data["tower_base_moment_rms_reduction"] = (
            ("strategy",), [_nan(st[s]["tower_base_moment"]["rms_reduction"]) for s in ss], "1",
            "1 − RMS tower-base bending moment / uncontrolled (frequency domain)")
    return data


def _loop_part(f: _Frame, metrics: dict[str, Any], loops: "Loops") -> dict[str, tuple]:
    """The records' variables: at the default efforts, along the trade-off curves, at equal effort."""
    ss = f.strategies
    curves = {s: loops.curves.get(s, []) for s in ss}
    points = max([len(c) for c in curves.values()] + [0])
    eq = metrics["equal_effort"]
    above = loops.equal_effort.above_bound()
    towered = ["tower_base_moment_rms", "tower_base_del"] if f.tower else []
    actuated = ["actuator_force_rms", "actuator_force_maximum"] if f.coords["actuator"] else []
    strokes = ["stroke_rms"] if f.coords["damper"] else []
    found = loops.equal_effort.found
    effort_what = "moment" if eq["dof"] in ("roll", "pitch", "yaw") else "force"
    return {
        "tradeoff_effort_scale": (("strategy", "effort_point"),
                                  [[sc for sc, _ in curves[s]] + [np.nan] * (points - len(curves[s])) for s in ss], "1",
                                  "effort scalar of the trade-off curve"),
        "equal_effort_scale": (("strategy",), [np.nan if found.get(s) is None else float(found[s][0]) for s in ss], "1",
                               f"effort scalar at which the strategy spends the single-segment IMSC's RMS "
                               f"{eq['dof']} {effort_what} (NaN: not reached by a stable loop)"),
        "equal_effort_above_bound": (("strategy", "quantity"),
                                     [[_nan((above.get(s) or {}).get(q)) for q in f.quantities] for s in ss],
                                     "1", "RMS at equal effort over the H2 bound's, minus 1"),
        **f.table({s: [loops.default[s]] for s in ss},
                  ["rms", "rms_record_spread", "force_rms", "power_mean"] + towered + actuated
                  + (["actuator_force_exceedance", "force_beyond_actuators"] if actuated else [])
                  + (["stroke_rms", "stroke_maximum", "stroke_exceedance"] if strokes else []),
                  "", "at the default effort"),
        **f.table({s: [r for _, r in curves[s]] + [None] * (points - len(curves[s])) for s in ss},
                  ["rms", "force_rms", "power_mean"] + towered + actuated + strokes,
                  "tradeoff_", "along the trade-off curve", curve=True, over={"force_rms": "rigid_dof"}),
        **f.table(f.stacked(found), ["rms", "force_rms", "power_mean"], "equal_effort_", "at equal effort",
                  over={"force_rms": "rigid_dof"}),
    }


def _load_variables(f: _Frame, metrics: dict[str, Any]) -> dict[str, tuple]:
    """The wave drift's and the loads' variables beside the first-order waves."""
    data: dict[str, tuple] = {}
    ss, qs = f.strategies, f.quantities
    drift = metrics.get("wave_drift")
    if drift:
        dd = list(drift["mean_force"])
        data["wave_drift_mean_force"] = (("drift_dof",), [drift["mean_force"][d] for d in dd], "N",
                                         "mean wave drift force in the truth sea (far field, second order)")
        data["wave_drift_slow_force_rms"] = (("drift_dof",), [drift["slow_force_rms"][d] for d in dd], "N",
                                             "RMS slow-drift force (Newman's approximation)")
        off = drift["offset"]
        data["wave_drift_offset"] = (("dof",), [np.nan if off is None else off[d] for d in f.names],
                                     units_by_dof(dof_unit, f.names),
                                     "mean offset under the mean drift force, K⁻¹F̄ (NaN: a loaded DOF is unmoored)")
    loads = metrics.get("loads")
    if loads:
        keys = list(loads)

        def lpick(k: str, s_: str, f) -> float:
            r = loads[k]["strategies"].get(s_)
            if r is None:
                return np.nan
            v = f(r)
            return np.nan if v is None else _nan(v)

        data["load_rms"] = (("load", "strategy", "quantity"),
                            [[[lpick(k, s_, lambda r, q=q: r["rms"][q]) for q in qs] for s_ in ss]
                             for k in keys], f.q_units, "RMS response to each load beside the first-order waves")
        data["load_mean"] = (("load", "strategy", "quantity"),
                             [[[lpick(k, s_, lambda r, q=q: r["mean"][q]) for q in qs] for s_ in ss]
                              for k in keys], f.q_units, "mean response to each load (the loop's static gain; NaN: "
                                                       "a loaded DOF without restoring)")
        data["load_mean_displacement"] = (
            ("load", "strategy", "dof"), [[[lpick(k, s_, lambda r, d=d: r["mean_displacement"][d]) for d in f.names]
                                           for s_ in ss] for k in keys],
            units_by_dof(dof_unit, f.names), "mean displacement of every DOF under each load (offset, tilt)")
        if f.tower:
            data["load_tower_base_moment_rms"] = (
                ("load", "strategy"), [[lpick(k, s_, lambda r: r.get("tower_base_moment_rms")) for s_ in ss]
                                       for k in keys], "N·m", "RMS tower-base bending moment from each load")
            data["load_tower_base_moment_mean"] = (
                ("load", "strategy"), [[lpick(k, s_, lambda r: r.get("tower_base_moment_mean")) for s_ in ss]
                                       for k in keys], "N·m", "mean tower-base bending moment under each load")
    ltd = metrics.get("loads_time_domain")
    if ltd:
        def tpick(s_: str, q: str, key: str) -> float:
            r = ltd["strategies"].get(s_)
            return np.nan if r is None else _nan(r[key][q])

        data["loads_time_std_ratio"] = (
            ("strategy", "quantity"), [[tpick(s_, q, "std_ratio") for q in qs] for s_ in ss], "1",
            "standard deviation of the record with waves and loads over the frequency domain's √(waves² + Σ loads²)")
        data["loads_time_mean"] = (
            ("strategy", "quantity"), [[tpick(s_, q, "mean") for q in qs] for s_ in ss], f.q_units,
            "mean of the record with waves and loads")
    return data


def _drag_variables(f: _Frame, metrics: dict[str, Any]) -> dict[str, tuple]:
    """The members' drag: their damping, and each loop with the drag about its own response."""
    data: dict[str, tuple] = {}
    ss, qs = f.strategies, f.quantities
    mem = metrics.get("members")
    if mem:
        data["viscous_damping"] = (("rigid_dof",), [mem["viscous_damping"][d] for d in f.rigid], "N·s/m | N·m·s",
                                   "the members' linearised drag damping (diagonal; stochastic linearisation)")
        data["radiation_damping_at_peak"] = (("rigid_dof",), [mem["radiation_damping_at_peak"][d] for d in f.rigid],
                                             "N·s/m | N·m·s", "radiation damping at the sea's peak (diagonal)")
    sc = (metrics.get("members") or {}).get("self_consistent")
    if sc:
        _ratio_variables(data, f.tower, "self_consistent_drag", sc, ss, qs,
                         "the members' drag linearised about the loop's own response over the plant's (uncontrolled) "
                         "linearisation")
        harm = {k: v["harmonics"] for k, v in sc.items() if v and "harmonics" in v}
        if harm:
            _ratio_variables(data, f.tower, "harmonic_drag", harm, ss, qs,
                             "the drag linearised about the loop's own response and its second- and third-order "
                             "(Wiener–Hermite) terms, its ends' fifth order and up (frequency domain) over the "
                             "plant's linearisation")
    quad = metrics.get("quadratic_drag")
    if quad:
        _ratio_variables(data, f.tower, "quadratic_drag", quad["strategies"], ss, qs,
                         "the members' quadratic drag (time domain) over the linearised loop's (same draws)")
    return data


def _damper_variables(f: _Frame, metrics: dict[str, Any], loops: "Loops") -> dict[str, tuple]:
    """Each strategy at the passive damper's stroke, and the plant without its dampers."""
    data: dict[str, tuple] = {}
    ss, qs = f.strategies, f.quantities
    es = metrics.get("equal_stroke")
    if es is not None:
        hits = loops.equal_stroke.found
        data["equal_stroke_scale"] = (("strategy",), [np.nan if hits.get(s) is None else float(hits[s][0]) for s in ss],
                                      "1", f"effort scalar at which the strategy's RMS stroke of {es['damper']} is the "
                                           "passive damper's (NaN: not reached by a stable loop)")
        data.update(f.table(f.stacked(hits), ["rms"] + (["tower_base_moment_rms", "tower_base_del"] if f.tower else [])
                            + ["force_rms"], "equal_stroke_", "at the passive damper's stroke"))
    bare = metrics.get("without_dampers")
    if bare is not None:
        data["rms_without_dampers"] = (("quantity",), [_nan(bare["performance"].get(q)) for q in qs], f.q_units,
                                       "exact RMS of the plant without its mass dampers, uncontrolled")
        if "tower_base_moment" in bare:
            data["tower_base_moment_rms_without_dampers"] = ((), _nan(bare["tower_base_moment"]), "N·m",
                                                             "RMS tower-base bending moment without the mass dampers, "
                                                             "uncontrolled")
        if bare.get("tower_base_del") is not None:
            data["tower_base_del_without_dampers"] = ((), _nan(bare["tower_base_del"]), "N·m",
                                                      "tower-base DEL without the mass dampers, uncontrolled (Dirlik)")
    return data


def _labelled(f: _Frame, metrics: dict[str, Any], data: dict[str, tuple], points: int) -> xr.Dataset:
    """The variables as one Dataset with their coordinates, units, long names and attributes."""
    ss = f.strategies
    drift = metrics.get("wave_drift")
    dampers = metrics.get("mass_dampers") or {}
    es = metrics.get("equal_stroke")
    eq = metrics["equal_effort"]
    coords = {"strategy": ss, "quantity": f.quantities, "effort_point": np.arange(points),
              "dof": f.names, "rigid_dof": f.rigid}
    if metrics.get("actuators"):
        coords["actuator"] = list(metrics["actuators"])
    if drift:
        coords["drift_dof"] = list(drift["mean_force"])
    if metrics.get("loads"):
        coords["load"] = list(metrics["loads"])
    if dampers:
        coords["damper"] = list(dampers)
    if f.free:
        coords["free_dof"] = f.free
    ds = xr.Dataset({k: (dims, np.asarray(v, float)) for k, (dims, v, _, _) in data.items()}, coords=coords)
    for k, (_, _, unit, ln) in data.items():
        ds[k].attrs.update(units=unit, long_name=ln, comment=UNSTABLE)
    ds["quantity"].attrs.update(units="1", long_name="response quantity (performance output)")
    ds["effort_point"].attrs.update(units="1", long_name="point of the effort sweep")
    if dampers:
        ds["damper"].attrs.update(units="1", long_name="mass damper (its stroke's DOF)")
        if es is not None:
            ds.attrs.update(equal_stroke_damper=es["damper"], equal_stroke_rms=_nan(es["stroke_rms"]))
        ds["stroke_limit"] = ("damper", np.array([_nan(dampers[d]["stroke_limit"]) for d in dampers], float),
                              {"units": "m", "long_name": "the damper's stroke limit, ± (NaN: none given)"})
    if metrics.get("actuators"):
        ds["actuator"].attrs.update(units="1", long_name="actuator (a DOF's force, a damper's stroke, a thruster)")
        ds = ds.assign_coords(actuator_kind=("actuator", [r["kind"] for r in metrics["actuators"].values()]))
        ds["actuator_kind"].attrs.update(units="1", long_name="force (on a DOF), mass_damper (its stroke) or thruster")
    if "drift_dof" in ds.coords:
        ds["drift_dof"].attrs.update(units="1", long_name="horizontal DOF of the wave drift force")
    if "load" in ds.coords:
        ds["load"].attrs.update(units="1", long_name="load beside the first-order waves (wave_drift, current, wind)")
    ds.attrs.update(statistics_duration=metrics["statistics_duration"], equal_effort_dof=eq["dof"],
                    equal_effort_reference=eq["reference"],
                    equal_effort_force_rms=_nan(eq["force_rms"]))
    return ds
