"""Benchmark: the scatter-diagram sweep — cases per second, frequency domain against time domain
per case, and the speed-up from one to two workers, in one run.

On ``examples/site.toml`` (the Chapter 5 platform on BEM, 300-component truth seas):

1. per case at the most probable sea state (Hs 3 m, Tp 9 s), one whole-sea case: the time of its
   frequency-domain statistics (RMS of every response, expected maxima, Dirlik DEL) against the
   time-domain simulation of the same loop over the statistics' duration (``sweep.duration``,
   3 h) that yields the same RMS, maxima and a rainflow DEL; the design, which both need, is
   timed apart;
2. the sweep of the 4 × 4 diagram (15 sea states with a probability), both whole-sea strategies
   and the uncontrolled reference, two seeds, no time-domain checks, with 1 and with 2 local
   workers (fresh case folders): cases per second and the speed-up.  Each worker process starts
   and builds the truth plant once (about 5 s), which a short sweep does not amortise.

    python benchmarks/bench_sweep.py [--seeds 2]
"""

from __future__ import annotations

import argparse
import json
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--smoke", action="store_true",
                    help="the smallest size (the fitted coefficients, no BEM; 60 components over 0.15–0.8 rad/s, two sea "
                         "states, 600 s records): "
                         "that it runs and its checks hold, not its timings")
    args = ap.parse_args()
    small = (['hydrodynamics.source="fitted"', "evaluation.truth_frequency_range=[0.15, 0.8]",
              "evaluation.truth_components=60", "evaluation.radiation_order=8",
              "evaluation.shaping_resonators=8", "sweep.hs=[3.0]", "sweep.tp=[9.0, 12.0]",
              "sweep.probability=[[0.6, 0.4]]"] if args.smoke else [])
    from semisub.config import load_config
    from semisub.sweep import run_case, run_sweep

    site = ROOT / "examples" / "site.toml"
    cfg = load_config(site, small)
    print(f"# semisub sweep benchmark on {platform.node()} ({platform.machine()}), examples/site.toml")
    cfg_json = json.dumps(cfg.model_dump(mode="json"), sort_keys=True)
    run_case(cfg_json, dict(hs=3.0, tp=9.0, strategy="uncontrolled", seed=1, time_domain=False))  # build the plant
    long = load_config(site, small + [f"sweep.time_domain_duration={600.0 if args.smoke else cfg.sweep.duration}"])
    long_json = json.dumps(long.model_dump(mode="json"), sort_keys=True)
    run_case(long_json, dict(hs=3.0, tp=9.0, strategy="uncontrolled", seed=1, time_domain=False))
    r = run_case(long_json, dict(hs=3.0, tp=9.0, strategy="whole_sea", seed=1, time_domain=True))
    repeats = [run_case(long_json, dict(hs=3.0, tp=9.0, strategy="whole_sea", seed=1, time_domain=False))
               ["frequency_domain_seconds"] for _ in range(5)]
    fd, td = float(np.median(repeats)), r["time_domain"]["seconds"]  # FD: median of 5 repeats
    print(f"per case (Hs 3 m, Tp 9 s, whole_sea): design {r['design_seconds']:.3f} s (both paths); "
          f"frequency domain {fd:.3f} s (median of 5); time domain over {r['time_domain']['duration']:.0f} s: {td:.2f} s; "
          f"ratio TD/FD = {td / fd:.0f}x")
    print(f"  RMS pitch FD {r['rms']['pitch']:.5g} rad, TD {r['time_domain']['rms']['pitch']:.5g} rad; "
          f"DEL Dirlik {r['tower_base_del']:.5g} N·m, rainflow {r['time_domain']['tower_base_del_rainflow']:.5g} N·m")
    ratio = r["time_domain"]["rms"]["pitch"] / r["rms"]["pitch"]
    if abs(ratio - 1) > 0.1:
        raise SystemExit(f"time-domain RMS pitch is {ratio:.3f} × the frequency domain's (more than 10 % off)")
    over = [f"sweep.seeds={list(range(1, args.seeds + 1))}", "sweep.time_domain=[]"]
    small = load_config(site, small + over)
    times = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            run = run_sweep(small, Path(d) / "sweep", workers=workers)
            times[workers] = time.perf_counter() - t0
            print(f"{workers} worker(s): {run.computed} cases in {times[workers]:.1f} s = "
                  f"{run.computed / times[workers]:.2f} cases/s (each worker builds its truth plant once)")
    print(f"speed-up 1 -> 2 workers: {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    main()
