"""Benchmark: the closed-loop Chapter 5 simulation, semisub's modal simulator against
``scipy.signal.dlsim`` and ``control.forced_response`` (python-control) in the same process.

For each model size it builds the plant + observer discrete system of the 120 s scenario,
runs all three on the same input record, checks that the trajectories agree to 1e-9 (RMS of the
difference over RMS of the reference, per output), and prints the times and the ratios.

    python benchmarks/bench_simulation.py [--elements 4,16] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import control as ct
import numpy as np
from scipy import signal

from semisub import load_config, segment_model
from semisub.design import design_segment
from semisub.simulate import simulate_lti
from semisub.scenario import measurement_noise_rms, scenario_forces

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "chapter5.toml"


def best_of(fn, repeat: int) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", default="4,16")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"{'elements':>8} {'states':>6} {'steps':>6} {'semisub [s]':>11} {'dlsim [s]':>10} "
          f"{'python-control [s]':>18} {'dlsim/semisub':>13} {'control/semisub':>15} {'max rel. diff':>13}")
    for n_el in [int(x) for x in args.elements.split(",")]:
        cfg = load_config(EXAMPLE, [f"superstructure.elements={n_el}"])
        model = segment_model(cfg)
        noise_rms = measurement_noise_rms(model)
        design = design_segment(model, noise_rms)
        dt = cfg.simulation.time_step
        sys = design.closed_loop(dt, cfg.simulation.integrator)
        forces = scenario_forces(model, design.observer.c.shape[0])
        u = np.vstack([forces.actual, forces.estimated, forces.unit_noise * noise_rms[:, None]])
        t_ours, (_, y_ours) = best_of(lambda: simulate_lti(sys, u), args.repeat)
        t_dl, res_dl = best_of(lambda: signal.dlsim((sys.a, sys.b, sys.c, sys.d, dt), u.T), args.repeat)
        y_dl = res_dl[1].T
        ct_sys = ct.ss(sys.a, sys.b, sys.c, sys.d, dt)
        t_ct, res_ct = best_of(lambda: ct.forced_response(ct_sys, T=forces.t, U=u), args.repeat)
        y_ct = res_ct.outputs
        def rel(a, b):
            den = np.linalg.norm(b, axis=1)
            ok = den > 0
            return float(np.max(np.linalg.norm(a - b, axis=1)[ok] / den[ok]))
        diff = max(rel(y_ours, y_dl), rel(y_ours, y_ct))
        status = "OK" if diff <= 1e-9 else "MISMATCH"
        print(f"{n_el:>8} {sys.a.shape[0]:>6} {u.shape[1]:>6} {t_ours:>11.4f} {t_dl:>10.4f} {t_ct:>18.4f} "
              f"{t_dl / t_ours:>13.2f} {t_ct / t_ours:>15.2f} {diff:>13.2e} {status}")
        if diff > 1e-9:
            raise SystemExit(f"trajectories differ by {diff:.3e} > 1e-9")


if __name__ == "__main__":
    main()
