"""The strategies, each written once (:data:`STRATEGIES`): a function of the experiment and the sea
state returning its controller as a function of one effort scalar, with its default effort; the
segment models and designs they share; the search for an equal effort."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..config import Config
from ..conventions import EVALUATED as CAN_EVALUATE
from ..conventions import STRATEGIES as STRATEGY_NAMES
from ..control.h2 import compensator, kalman_predictor_gain, lqr_gain
from ..control.multisegment import BandFilter, design_filter_bank
from ..design import SegmentDesign, design_segment
from ..errors import ConfigError, DesignError, keyed
from ..dynamics.eom import unmoored_dofs
from ..observer import measurement_matrix
from ..pipeline import SegmentModel
from ..plant import Plant
from ..settings import CaseSettings
from ..simulate.devices import in_series
from ..simulate.discrete import DiscreteSystem, zoh
from ..control.h2 import H2Synthesis
from ..strategies import (WholeSeaImsc, h2_problem, imsc_controller, resonant_frequency, whole_sea_imsc)
from .truth import force_centroids, force_reference
from .sea_state import LoopStatistics, SeaState, UNSET
from .core import Experiment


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
    from ..config import apply_overrides, config_from_dict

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
    centroid = force_centroids(state.freqs, state.amps, state.excitation, plant.platform.dofs)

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
    of the :attr:`SeaState.design_loads` beside the waves'), each force over :func:`force_reference`
    of the sea's RMS force."""
    std = state.uncontrolled.std()
    var = {q: float(std[r]) ** 2 for q, r in exp.performance}
    for load in state.design_loads:
        ls = exp.load_statistics(state, None, load)
        for q, r in exp.performance:
            var[q] += ls.rms(exp.row(r)) ** 2
    z_scale = {q: float(np.sqrt(v)) for q, v in var.items()}
    fref = force_reference(exp.truth.plant, np.sqrt(state.force_variance))
    return z_scale, dict(zip(exp.names, map(float, fref)))


def _h2_builder(exp: Experiment, state: SeaState) -> Builder:
    t = exp.truth
    z_scale, f_ref = h2_weighting(exp, state)
    problem = h2_problem(t.a, t.b, state.force_model, t.c_meas, state.noise_rms,
                         np.eye(exp.nx)[[r for _, r in exp.performance]], np.array(list(z_scale.values())),
                         np.array(list(f_ref.values())), exp.cfg.evaluation.h2_control_weight)
    return H2Synthesis(problem, exp.cfg.evaluation.time_step).controller  # the filter made once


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
    bare: bool = False
    """True: the plant without its mass dampers (:attr:`Experiment.without_dampers`), uncontrolled."""
    home_sea: bool = False
    """True: designed once, in the configuration's own ``[sea]``, and used in every sea state."""


_ENTRIES: dict[str, dict[str, Any]] = {
    "uncontrolled": dict(builder=None),
    "without_dampers": dict(builder=None, bare=True),
    "single_segment": dict(builder=_single_builder),
    "all_segments": dict(builder=_all_segments_builder),
    "whole_sea": dict(builder=_whole_sea_builder, matched=True),
    "whole_sea_fixed": dict(builder=_whole_sea_fixed_builder, matched=True, home_sea=True),
    "lqg": dict(builder=_lqg_builder),
    "h2": dict(builder=_h2_builder),
}

STRATEGIES: dict[str, Strategy] = {name: Strategy(name, meaning, **_ENTRIES[name])
                                   for name, meaning in STRATEGY_NAMES.items()}
"""Every strategy, by name, for ``evaluate`` and ``sweep`` alike (names and meanings:
:data:`semisub.conventions.STRATEGIES`)."""

EVALUATED = CAN_EVALUATE
"""The strategies ``semisub evaluate`` can compare, uncontrolled first
(:data:`semisub.conventions.EVALUATED`; ``evaluation.strategies`` chooses among them:
:attr:`Experiment.evaluated`)."""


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
    if state.designs.single_segment_force is UNSET:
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
                 known: list[tuple[float, float | None]] | None = None) -> tuple[float, LoopStatistics] | None:
    """The effort scale at which a strategy's stable loop spends RMS force ``target`` on entry
    ``index`` of ``[truth state; force]``, and its statistics there (Illinois regula falsi on log
    scale, bracketed from the ``known`` points or by decades from 1e-4 to 1e4); None if no stable
    scale among them brackets it.

    Parameters
    ----------
    stats_at : callable
        effort scale → :class:`LoopStatistics` of the strategy there.
    index : int
        the force's entry.
    target : float
        the RMS force to spend.
    known : list of (float, float or None) or None
        (effort scale, RMS of entry ``index`` there; None: unstable) already measured, a trade-off
        curve's: the bracket is sought among them, and they are not measured again.
    """
    cache: dict[float, LoopStatistics | None] = {}
    values: dict[float, float] = {float(np.log(sc)): (np.nan if v is None else float(np.log(max(v, 1e-300) / target)))
                                  for sc, v in known or []}

    def stats(log_s: float) -> LoopStatistics | None:
        if log_s not in cache:
            try:
                st = stats_at(float(np.exp(log_s)))
                cache[log_s] = st if st.stable else None
            except (DesignError, linalg.LinAlgError, ValueError):
                cache[log_s] = None
        return cache[log_s]

    def g(log_s: float) -> float:
        if log_s not in values:
            st = stats(log_s)
            values[log_s] = np.nan if st is None else float(np.log(max(float(st.std()[index]), 1e-300) / target))
        return values[log_s]

    points = sorted(values) if known else list(np.log(10.0) * np.arange(-4, 5))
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
