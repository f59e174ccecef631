r"""A site, not one sea state: scatter-diagram sweeps on the truth plant (``semisub sweep``).

Cases are (Hs, Tp, strategy, seed) over the scatter diagram of ``[sweep]``; the strategies are
``uncontrolled`` (the reference of every reduction), ``whole_sea`` (the whole-sea IMSC of
``semisub evaluate``, its modes' owners, observer and force model designed for each sea state),
``whole_sea_fixed`` (designed once at the ``[sea]`` of the configuration and evaluated
everywhere) and ``single_segment`` (the dissertation's IMSC at each sea state's ``sea.segment``).
Every sea state is a JONSWAP spectrum in the standard convention (m₀ = Hs²/16) with
``sweep.peak_enhancement``, discretised like ``semisub evaluate``'s truth sea.

Per case, on the Cummins truth plant of ``semisub evaluate`` (built once per worker):

* frequency domain (exact for the linear plant, seed-independent): RMS of each response and
  actuator force from the sinusoidal covariance plus the sensor noise's Lyapunov part
  (:mod:`semisub.simulate.frequency`), the expected maximum over ``sweep.duration``
  (Davenport) and the tower-base damage-equivalent load by Dirlik's method from the spectral
  moments of the wave-driven response (:mod:`semisub.simulate.fatigue`);
* time domain, for the sea states of ``sweep.time_domain``: a record of random phases (the
  seed), started in the sea's steady state, whose RMS checks the frequency domain and whose
  base-moment rainflow count gives the damage-equivalent load beside Dirlik's.

Each finished case is written atomically as ``cases/<key>.json``, the key a SHA-256 of the
inputs that case depends on (the uncontrolled cases do not depend on ``[control]``, the fixed
ones do depend on ``[sea]``): a rerun computes only the cases that are missing or changed.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._version import __version__
from .config import Config
from .workers import config_json, worker_experiment, worker_pool
from .errors import ConfigError, SimulationError
from .experiment import STRATEGIES as REGISTRY
from .sea.site import ScatterDiagram, read_scatter_csv

BARE = next(name for name, s in REGISTRY.items() if s.bare)
"""The sweep's reference beside the uncontrolled plant when mass dampers are configured: the same
plant without them, uncontrolled (what the passive dampers are judged against)."""
STRATEGIES = tuple(REGISTRY)
"""Every strategy a sweep can run (the registry of :mod:`semisub.experiment`), uncontrolled first."""


@dataclass(frozen=True)
class Case:
    hs: float
    tp: float
    strategy: str
    seed: int
    time_domain: bool
    key: str = ""


def scatter_diagram(cfg: Config) -> ScatterDiagram:
    sw = cfg.sweep
    if sw.scatter_file:
        return read_scatter_csv(sw.scatter_file)
    if not sw.hs or not sw.tp or not sw.probability:
        raise ConfigError("sweep.hs, sweep.tp and sweep.probability (or sweep.scatter_file) are required for "
                          "semisub sweep: the site's scatter diagram")
    return ScatterDiagram(np.array(sw.hs, float), np.array(sw.tp, float), np.array(sw.probability, float))


DESIGN_EVALUATION = ("whole_sea_frequency", "whole_sea_effort", "shaping_resonators", "whole_sea_observer")
"""The [evaluation] keys of the whole-sea design (not an input of the uncontrolled cases)."""

NOT_INPUTS = {
    "hydrodynamics": ("bem_cache_dir", "bem_comparison"),
    "sweep": ("hs", "tp", "probability", "scatter_file", "strategies", "seeds", "time_domain", "workers",
              "scheduler_timeout"),
}
"""Keys that say where or how, or which cases there are, never what one case computes: the only keys
left out of a case's key.  Every other key of the resolved configuration is in it, so a key added to
the configuration later is an input until it is listed here."""
SEA_STATE_KEYS = ("spectrum", "convention", "significant_wave_height", "period", "peak_period", "peak_enhancement")
"""The [sea] keys each sea state of the scatter diagram replaces (``Plant.sea_state``); the fixed design keeps them."""


def _inputs_for(cfg: Config, strategy: str) -> dict[str, Any]:
    """The resolved configuration a case of ``strategy`` depends on (its hash): all of it but
    :data:`NOT_INPUTS`; the uncontrolled cases leave out the controller ([control] and the whole-sea
    design keys), and every strategy but the fixed design leaves out the [sea] keys each sea state
    replaces.  The contents of the data files (SHA-256) are in it too, not just their paths."""
    data = cfg.model_dump(mode="json")
    for section, keys in NOT_INPUTS.items():
        for k in keys:
            data[section].pop(k)
    entry = REGISTRY[strategy]
    if entry.builder is None:
        data.pop("control")
        for k in DESIGN_EVALUATION:
            data["evaluation"].pop(k)
    if not entry.home_sea:
        for k in SEA_STATE_KEYS:
            data["sea"].pop(k)
    if entry.bare:
        data["superstructure"].pop("mass_dampers")
    from .pipeline import data_file_digests

    data["data_files"] = data_file_digests(cfg)
    return data


def case_key(cfg: Config, case: Case, inputs: dict[str, Any] | None = None) -> str:
    """SHA-256 of the case's inputs (:func:`_inputs_for`), the case itself and the version.  A case
    without a time-domain record is seed-independent (the frequency domain is exact): its key has no
    seed, so the seeds of such a sea state share one computation."""
    parts = dict(inputs if inputs is not None else _inputs_for(cfg, case.strategy))
    seed = case.seed if case.time_domain else None
    parts.update(case=[case.hs, case.tp, case.strategy, seed, case.time_domain],
                 version=__version__)
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:32]


def plan(cfg: Config) -> tuple[ScatterDiagram, list[Case]]:
    """The scatter diagram and every case, each with its key."""
    sc = scatter_diagram(cfg)
    sw = cfg.sweep
    td = [sc.most_probable()] if sw.time_domain is None else [tuple(map(float, x)) for x in sw.time_domain]
    for h, t in td:
        if h not in set(map(float, sc.hs)) or t not in set(map(float, sc.tp)):
            raise ConfigError(f"sweep.time_domain names [{h}, {t}], which is not a sea state of the scatter diagram")
    strategies = ("uncontrolled",) + tuple(sw.strategies)
    inputs = {s: _inputs_for(cfg, s) for s in strategies}
    cases = []
    for h, t, _ in sc.states():
        for s in strategies:
            for seed in sw.seeds:
                c = Case(h, t, s, int(seed), (h, t) in td)
                cases.append(Case(**{**asdict(c), "key": case_key(cfg, c, inputs[s])}))
    return sc, cases


# ---------------------------------------------------------------- one case (runs in a worker)

def sweep_names(exp) -> dict[str, str]:
    """The sweep's quantities by their names in a case file, each the name of a quantity of the
    experiment's one table (:attr:`semisub.experiment.Experiment.named_rows`): the performance
    responses, the tower-base moment, each rigid DOF's control force, each mass
    damper's stroke (``stroke_<d>``, its displacement) and the force between its mass and the
    structure, and each thruster's force."""
    names = {q: q for q, _ in exp.performance}
    if "tower_base_moment" in exp.named_rows:
        names["tower_base_moment"] = "tower_base_moment"
    for d in exp.names[: exp.n_rigid]:
        names[f"force_{d}"] = f"force_{d}"
    for d in exp.plant.beam.dampers:
        names[f"stroke_{d.name}"] = d.name
        names[f"force_{d.name}"] = f"force_{d.name}"
    for a in exp.actuators:
        if a.kind == "thruster":
            names[f"actuator_{a.name}"] = f"actuator_{a.name}"
    return names


def sweep_rows(exp) -> dict[str, NDArray]:
    """The rows over ``[truth state; force]`` of :func:`sweep_names`."""
    return {q: exp.named_rows[t] for q, t in sweep_names(exp).items()}


def _state(exp, hs: float, tp: float):
    """The sea state (Hs, Tp) of the scatter diagram: JONSWAP with ``sweep.peak_enhancement``."""
    return exp.sea_state(exp.plant.sea_state(hs, tp, exp.cfg.sweep.peak_enhancement))


def run_case(cfg_json: str, case: dict[str, Any]) -> dict[str, Any]:
    """The statistics of one case (a plain dict; picklable for process pools and Dask).

    BLAS runs on one thread, so that every worker (inline, process pool, Dask) reproduces the
    same numbers to the last bit; the parallelism is over cases.
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return _run_case(cfg_json, case)


def _run_case(cfg_json: str, case: dict[str, Any]) -> dict[str, Any]:
    from .experiment import controller

    exp = worker_experiment(cfg_json)
    if REGISTRY[case["strategy"]].bare:  # the same plant without its dampers, uncontrolled
        return _bare_case(exp, case)
    start = time.perf_counter()
    state = _state(exp, case["hs"], case["tp"])
    t_design = time.perf_counter()
    ctrl = controller(exp, state, case["strategy"])
    design_seconds = time.perf_counter() - t_design
    st = exp.statistics(state, ctrl)
    out = _frequency_case(exp, state, st, ctrl)
    out["design_seconds"] = design_seconds
    out["frequency_domain_seconds"] = time.perf_counter() - start - design_seconds
    if case["time_domain"] and st.stable:
        out["time_domain"] = _time_domain_case(exp, state, ctrl, case["seed"])
    return out


def _bare_case(exp, case: dict[str, Any]) -> dict[str, Any]:
    """A :data:`BARE` case: the uncontrolled plant without its mass dampers, with the quantities of
    the plant with them (the dampers' strokes and forces None: there are none)."""
    bare = exp.without_dampers
    start = time.perf_counter()
    state = _state(bare, case["hs"], case["tp"])
    st = bare.statistics(state, None)
    out = _frequency_case(bare, state, st, None)
    keys = list(sweep_rows(exp))
    for part in ("rms", "expected_maximum"):
        out[part] = {q: out[part].get(q) for q in keys}
    if out["loads"] is not None:
        for part in ("rms", "mean", "rms_with_waves"):
            out["loads"][part] = {q: out["loads"][part].get(q) for q in keys}
    out["design_seconds"] = 0.0
    out["frequency_domain_seconds"] = time.perf_counter() - start
    if case["time_domain"]:
        td = _time_domain_case(bare, state, None, case["seed"])
        td["rms"] = {q: td["rms"].get(q) for q in keys}
        out["time_domain"] = td
    return out


def _frequency_case(exp, state, st, ctrl) -> dict[str, Any]:
    """RMS, expected maximum over ``sweep.duration`` (Davenport) of every quantity and the tower-base
    DEL by Dirlik's method, from the loop's record (:func:`semisub.experiment.records.measure`; None for an
    unstable loop); with loads beside the waves (wave drift, current, wind:
    :meth:`Experiment.loads_through`) their mean, RMS, the RMS with the waves' and the DEL of both
    (``loads``; None without)."""
    from .experiment.records import measure

    rec = measure(exp, state, st, exp.statistics_settings)
    names = sweep_names(exp)
    return {"stability_margin": rec.stability_margin, "rms": {q: rec.rms[t] for q, t in names.items()},
            "expected_maximum": {q: rec.maximum[t] for q, t in names.items()}, "noise_rms": state.noise_rms.tolist(),
            "tower_base_del": rec.tower_base_del, "loads": exp.loads_through(state, ctrl, st, sweep_rows(exp))}


def _time_domain_case(exp, state, ctrl, seed: int) -> dict[str, Any]:
    """A record of random phases (the seed) started in the sea's steady state: RMS of every quantity
    and the base moment's rainflow DEL; with loads beside the waves, the same record with them too
    (:func:`semisub.experiment.load_draws` of the seed), each quantity's standard deviation and the
    base moment's rainflow DEL of waves and loads together."""
    from .experiment import draw, load_draws, truth_loop
    from .simulate.discrete import simulate_lti
    from .simulate.fatigue import rainflow_del
    from .simulate.frequency import periodic_state

    t0 = time.perf_counter()
    sw, n = exp.cfg.sweep, exp.n
    truth = exp.truth
    dt = truth.discrete.dt
    freqs = state.freqs
    lo, hi = exp.cfg.evaluation.truth_frequency_range
    dw = (hi - lo) / exp.cfg.evaluation.truth_components  # the equal bins' spacing (refined bins aside)
    t = np.arange(0.0, sw.time_domain_duration or 2 * np.pi / dw, dt)
    dr = draw(exp, state, seed, t)
    fwave, start_ph = dr.wave, dr.start
    ell = 0 if ctrl is None else truth.c_meas.shape[0]
    sys = truth.discrete if ctrl is None else truth_loop(truth.discrete, ctrl, truth.c_meas)
    v = dr.noise if ell else np.zeros((0, t.size))

    def record(force: NDArray, omega: NDArray, phasors: NDArray) -> dict[str, NDArray]:
        s0 = periodic_state(sys, omega, np.hstack([phasors, np.zeros((omega.size, ell))]))
        _, y = simulate_lti(sys, np.vstack([force, v]), s0)
        if ctrl is None:
            y = np.vstack([y, np.zeros((n, t.size))])
        return {q: row @ y for q, row in sweep_rows(exp).items()}

    stats = exp.statistics_settings
    cycles = stats.equivalent_frequency * float(t[-1] + dt)
    rec = record(fwave, freqs, start_ph)
    out = {"duration": float(t[-1] + dt),
           "rms": {q: float(np.sqrt(np.mean(s**2))) for q, s in rec.items()},
           "tower_base_del_rainflow": rainflow_del(rec["tower_base_moment"], stats.wohler_exponent, cycles)}
    ld = load_draws(exp, state, seed)
    if ld is not None:
        both = record(fwave + ld.force(t), *ld.start(freqs, start_ph))
        out["with_loads"] = {"std": {q: float(np.std(s)) for q, s in both.items()},
                             "mean": {q: float(np.mean(s)) for q, s in both.items()},
                             "tower_base_del_rainflow": rainflow_del(both["tower_base_moment"], stats.wohler_exponent,
                                                                     cycles)}
    out["seconds"] = time.perf_counter() - t0
    return out


# ---------------------------------------------------------------- execution and storage

Progress = Callable[[int, int, int], None]
"""progress(done, total, reused)"""


@dataclass(frozen=True)
class SweepRun:
    scatter: ScatterDiagram
    cases: list[Case]
    results: dict[str, dict[str, Any]]
    computed: int
    reused: int
    seconds: float


def _case_file(folder: Path, case: Case) -> Path:
    return folder / "cases" / f"{case.key}.json"


CASE_FIELDS = ("stability_margin", "rms", "expected_maximum", "tower_base_del", "noise_rms", "loads")
"""What every case file's result holds (and ``time_domain`` for the checked sea states)."""


def _record_digest(case: dict[str, Any], result: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps({"case": case, "result": result}, sort_keys=True,
                                     allow_nan=False).encode()).hexdigest()


def case_record(case: Case, result: dict[str, Any]) -> dict[str, Any]:
    """What a case file holds: the case, its result and the SHA-256 of both (strict JSON)."""
    from .fileio import strict_json

    c, r = strict_json(asdict(case)), strict_json(result)
    return {"case": c, "result": r, "sha256": _record_digest(c, r)}


def _record_problem(rec: Any, case: Case) -> str | None:
    """Why a case file cannot be reused, or None."""
    if not isinstance(rec, dict) or not isinstance(rec.get("case"), dict) or not isinstance(rec.get("result"), dict):
        return "not a case record"
    if rec["case"].get("key") != case.key:
        return "another case's record"
    try:
        digest = _record_digest(rec["case"], rec["result"])
    except (TypeError, ValueError):
        return "not strict JSON"
    if rec.get("sha256") != digest:
        return "fails its checksum (changed since it was written)"
    res = rec["result"]
    missing = [k for k in CASE_FIELDS if k not in res]
    if missing:
        return f"lacks {missing[0]!r}"
    if case.time_domain and res["stability_margin"] is not None and res["stability_margin"] > 0 \
            and not isinstance(res.get("time_domain"), dict):
        return "lacks its time-domain record"
    if isinstance(res.get("time_domain"), dict) and res.get("loads") and "with_loads" not in res["time_domain"]:
        return "lacks its time-domain record with the loads (written by an earlier semisub)"
    return None


def load_finished(folder: Path, cases: list[Case]) -> dict[str, dict[str, Any]]:
    """The results of the cases already written (matching key, shape and checksum), by key.

    A case file that fails (unreadable, not strict JSON, another shape, a changed number) is
    recomputed; one log line says how many and why the first did.
    """
    import logging

    done: dict[str, dict[str, Any]] = {}
    bad: list[tuple[Path, str]] = []
    for c in cases:
        p = _case_file(folder, c)
        if c.key in done or not p.is_file():
            continue
        try:
            rec = json.loads(p.read_text(encoding="utf-8"), parse_constant=_no_constant)
        except (OSError, ValueError) as exc:
            bad.append((p, f"unreadable ({str(exc)[:60]})"))
            continue
        problem = _record_problem(rec, c)
        if problem:
            bad.append((p, problem))
        else:
            done[c.key] = rec["result"]
    if bad:
        logging.getLogger(__name__).warning("%d case file(s) cannot be reused and are recomputed: %s %s",
                                            len(bad), bad[0][0].name, bad[0][1])
    return done


def _no_constant(name: str):
    raise ValueError(f"{name} is not JSON")


def run_sweep(cfg: Config, folder: Path, scheduler: str | None = None, workers: int | None = None,
              progress: Progress | None = None) -> SweepRun:
    """Compute every missing case (in parallel), writing each as it finishes."""
    from .fileio import write_json_atomic

    t0 = time.perf_counter()
    scatter, cases = plan(cfg)
    (folder / "cases").mkdir(parents=True, exist_ok=True)
    results = load_finished(folder, cases)
    reused = len(results)
    todo = list({c.key: c for c in cases if c.key not in results}.values())  # seed-independent cases once
    cfg_json = config_json(cfg)
    say = progress or (lambda *_: None)

    def finish(case: Case, res: dict[str, Any]) -> None:
        write_json_atomic(_case_file(folder, case), case_record(case, res))
        results[case.key] = res
        say(len(results), len(todo) + reused, reused)

    if len(todo) > MAX_CASES:
        raise ConfigError(f"the sweep has {len(todo)} cases to compute ({len(scatter.states())} sea states × "
                          f"{len(set(c.strategy for c in cases))} strategies, seeds): at most {MAX_CASES} in one run; "
                          "coarsen the scatter diagram, drop bins of negligible probability or split the site")
    if todo:
        import logging
        import os

        n_workers = workers or cfg.sweep.workers
        cores = os.cpu_count() or 1
        if not scheduler and n_workers > cores:
            logging.getLogger(__name__).warning("%d workers asked on %d cores: %d workers (more would only compete "
                                                "for the cores and the memory)", n_workers, cores, cores)
            n_workers = cores

        client = _dask_client(scheduler, cfg.sweep.scheduler_timeout) if scheduler else None  # reachable first
        try:
            # the configuration's own sea state is checked (and its truth sea built) before any worker starts
            _check_states(cfg, scatter)
            say(reused, len(todo) + reused, reused)  # the work starts: nothing was said before a refusal
            if client is not None:
                _run_dask(client, cfg_json, todo, finish)
            else:
                _run_local(n_workers, cfg_json, todo, finish)
        finally:
            if client is not None:
                client.close()
    else:
        say(reused, reused, reused)
    return SweepRun(scatter, cases, results, len(todo), reused, time.perf_counter() - t0)


def _check_states(cfg: Config, scatter: ScatterDiagram) -> None:
    """Each sea state's spectrum and truth grid are valid (a one-line error before any case)."""
    from .experiment import truth_sea
    from .plant import Plant

    _say_steep([(h, t) for h, t, _ in scatter.states()])
    base = Plant(cfg)
    hydro = base.hydro
    plants = []
    for h, t, _ in scatter.states():
        try:
            plants.append((h, t, base.sea_state(h, t, cfg.sweep.peak_enhancement)))
        except ConfigError as exc:
            raise ConfigError(f"sweep sea state Hs = {h:g} m, Tp = {t:g} s: {exc}") from None
    for h, t, plant in plants:
        truth_sea(plant.cfg, hydro, plant.spectrum, plant.partition)
        _, _, centre, _ = plant.partition.segment(plant.cfg.sea.segment)
        lo, hi = hydro.frequency_range
        if not lo <= centre <= hi:
            raise ConfigError(f"sweep sea state Hs = {h:g} m, Tp = {t:g} s: segment {plant.cfg.sea.segment}'s centre "
                              f"{centre:.4g} rad/s is outside the hydrodynamic data [{lo:.4g}, {hi:.4g}] rad/s")


def _say_steep(states: list[tuple[float, float]]) -> None:
    """One line for every (Hs, Tp) of the site steeper than the breaking limit (instead of one per
    state; Tp is the JONSWAP peak period the steepness is defined on)."""
    import logging

    from .pipeline import steepness

    steep = []
    for h, tp in states:
        sp, limit = steepness(h, tp)
        if sp > limit:
            steep.append(f"Hs {h:g} m / Tp {tp:.3g} s (1/{1 / sp:.3g} > 1/{1 / limit:.3g})")
    if steep:
        shown = ", ".join(steep[:4]) + (f" and {len(steep) - 4} more" if len(steep) > 4 else "")
        logging.getLogger(__name__).warning(
            "%d of %d sea states are steeper than waves can be (S_p = 2πHs/(gTp²) beyond the breaking limit of "
            "DNV-RP-C205 §3.5.5.4; linear wave theory does not hold there): %s", len(steep), len(states), shown)


def _run_local(workers: int, cfg_json: str, todo: list[Case], finish) -> None:
    if workers <= 1:
        for c in todo:
            finish(c, run_case(cfg_json, asdict(c)))
        return
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool

    pool = worker_pool(workers)

    try:
        futures = {pool.submit(run_case, cfg_json, asdict(c)): c for c in todo}
        for fut in as_completed(futures):
            finish(futures[fut], fut.result())
    except BrokenProcessPool:
        raise SimulationError("a sweep worker process died (killed, out of memory, or a script calling run_sweep "
                              "with workers > 1 without `if __name__ == '__main__':`): the finished cases are kept "
                              "in cases/; run the same command again to resume") from None
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


MAX_CASES = 20_000
"""Most cases one sweep computes (a 100 × 100 scatter diagram with two strategies)."""
SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
"""Dask's communication protocols (``tcp://host:8786``); ``http://`` is a dashboard, not a scheduler."""


def check_scheduler_address(address: str) -> None:
    """Refuse, before connecting, an address that cannot be a Dask scheduler's."""
    import re

    m = re.fullmatch(r"(?:(?P<scheme>[a-z]+)://)?(?P<host>[^\s:/]+|\[[0-9a-fA-F:]+\]):(?P<port>\d{1,5})/?", address)
    if m is None or (m["scheme"] or "tcp") not in SCHEMES or not 0 < int(m["port"]) < 65536:
        hint = " (http:// is the dashboard's address, not the scheduler's)" if address.startswith("http") else ""
        raise ConfigError(f"--scheduler {address!r} is not allowed{hint}: give a Dask scheduler's address, "
                          "tcp://host:port (e.g. tcp://127.0.0.1:8786)")


def _dask_client(address: str, timeout: float = 10.0):
    """A connected Dask client, or a one-line :class:`ConfigError` (before any computation)."""
    try:
        from dask.distributed import Client
    except ImportError:  # pragma: no cover - the README's commands install it
        raise ConfigError("--scheduler needs dask.distributed: pip install -e \".[dask]\"") from None
    check_scheduler_address(address)
    try:
        client = Client(address, timeout=f"{timeout:g}s")
    except (OSError, TimeoutError) as exc:
        raise ConfigError(f"--scheduler {address!r} cannot be reached: {str(exc).splitlines()[0][:160]}") from None
    except Exception as exc:  # noqa: BLE001 - a server that is not a Dask scheduler answers anything
        raise ConfigError(f"--scheduler {address!r} did not answer as a Dask scheduler ({type(exc).__name__}): "
                          "check the address and port") from None
    return client


def _run_dask(client, cfg_json: str, todo: list[Case], finish) -> None:
    from dask.distributed import as_completed

    futures = {client.submit(run_case, cfg_json, asdict(c), pure=False, key=f"semisub-case-{c.key}"): c
               for c in todo}
    for fut in as_completed(list(futures)):
        finish(futures[fut], fut.result())
