"""Benchmark: frequency-domain statistics against time-domain simulation, same loops, one run.

``semisub evaluate`` judges every strategy two ways: the exact steady-state RMS from the closed
loop's transfer functions over the sea's components and the sensors' noise
(``semisub.simulate.frequency``), and a time-domain run of the same loop
(``semisub.simulate.simulate_lti``) over 2π/Δω of the truth grid, the record over which its RMS
converges to the frequency-domain one.  This runs ``evaluate`` on a coarse case of
``examples/whole_spectrum.toml`` (6 m panels, 60 sea components, 215.4 s = 2π/Δω, no effort
sweep), times every call of each, and prints per strategy the two times, their ratio and the two
RMS pitch values (which must agree within 5 %).

    python benchmarks/bench_frequency.py [--components 60] [--panel 6.0]
"""

from __future__ import annotations

import argparse
import importlib
import platform
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--components", type=int, default=60)
    ap.add_argument("--panel", type=float, default=6.0)
    ap.add_argument("--smoke", action="store_true",
                    help="the smallest size (the fitted coefficients, no BEM: truth sea 0.15–0.8 rad/s; radiation order 8, 8 "
                         "resonators, segments 1–3): that it runs and "
                         "its checks hold, not its timings")
    args = ap.parse_args()
    smoke = (["evaluation.radiation_order=8", "evaluation.shaping_resonators=8", "evaluation.segments=[1, 2, 3]",
              'hydrodynamics.source="fitted"', "evaluation.truth_frequency_range=[0.15, 0.8]"] if args.smoke else [])
    ev = importlib.import_module("semisub.evaluate")
    xp = importlib.import_module("semisub.experiment.core")  # where the experiment calls loop_statistics
    from semisub.config import load_config

    lo, hi = (0.15, 0.8) if args.smoke else (0.15, 1.9)
    period = 2 * np.pi / ((hi - lo) / args.components)
    cfg = load_config(ROOT / "examples" / "whole_spectrum.toml",
                      [f"hydrodynamics.bem_panel_size={args.panel}", f"evaluation.truth_components={args.components}",
                       "evaluation.truth_refinement=false",  # equal bins: a record of whole periods is exact
                       f"evaluation.duration={period:.2f}", "evaluation.effort_points=0",
                       "evaluation.whole_sea_effort=1.0"] + smoke)
    fd_times: list[float] = []
    td_times: list[float] = []
    stats, sim = xp.loop_statistics, ev.simulate_lti

    def timed_stats(*a, **k):
        t0 = time.perf_counter()
        out = stats(*a, **k)
        fd_times.append(time.perf_counter() - t0)
        return out

    def timed_sim(*a, **k):
        t0 = time.perf_counter()
        out = sim(*a, **k)
        td_times.append(time.perf_counter() - t0)
        return out

    xp.loop_statistics, ev.simulate_lti = timed_stats, timed_sim
    try:
        t0 = time.perf_counter()
        e = ev.evaluate(cfg)
        total = time.perf_counter() - t0
    finally:
        xp.loop_statistics, ev.simulate_lti = stats, sim
    names = list(e.metrics["strategies"])
    # evaluate calls: FD the uncontrolled sea state, then each strategy in order (the equal-effort
    # search after them); TD: uncontrolled, then each controlled strategy in order
    fd = dict(zip(names, fd_times))
    td = dict(zip(names, td_times))
    print(f"# {platform.processor() or platform.machine()}, {args.components} sea components, "
          f"{period:.1f} s at T = {cfg.evaluation.time_step} s ({int(period / cfg.evaluation.time_step)} steps); "
          f"evaluate total {total:.1f} s")
    print(f"{'strategy':>16} {'frequency [s]':>14} {'time [s]':>9} {'time/freq':>9} "
          f"{'RMS pitch FD':>13} {'TD/FD':>7}")
    for s in names:
        r = e.metrics["strategies"][s]
        ratio = td[s] / fd[s] if fd.get(s) else float("nan")
        if r["stability_margin"] <= 0:
            print(f"{s:>16} {fd[s]:14.3f} {td[s]:9.3f} {ratio:9.1f} {'unstable':>13} {'—':>7}")
            continue
        print(f"{s:>16} {fd[s]:14.3f} {td[s]:9.3f} {ratio:9.1f} "
              f"{r['frequency_domain']['performance']['pitch']:13.5g} "
              f"{r['time_to_frequency_ratio']['pitch']:7.4f}")
    stable = [s for s in names if e.metrics["strategies"][s]["stability_margin"] > 0]
    if len(stable) < 2:
        raise SystemExit(f"only {stable} stable on the truth plant: nothing to compare")
    off = {s: e.metrics["strategies"][s]["time_to_frequency_ratio"]["pitch"] for s in stable}
    bad = {s: v for s, v in off.items() if v is None or abs(v - 1) > 0.05}
    if bad:
        raise SystemExit(f"time and frequency domain disagree by more than 5 % in RMS pitch: {bad}")


if __name__ == "__main__":
    main()
