"""Benchmark: ``evaluate`` in one process against its per-strategy pieces in two worker processes
(issue 40), and the Stein solver of every loop's noise covariance before against now, in one run.

1. ``evaluate`` of ``--config`` twice, SEMISUB_EVALUATE_CACHE off (the BEM cached by a first build
   of the plant, as a user's second run has it): with ``evaluation.workers = 1`` (every piece in
   this process, one BLAS thread) and with ``--workers`` (the trade-off curves, matches and drag
   about each loop started in worker processes before the time domain, collected last).  Printed:
   both wall times and their ratio; checked: the workers ran, and the curves, the matches, the
   drag about each loop and the members' metrics are the same numbers to the last digit (the
   suite's check of issue 40's "the numbers do not depend on where a piece ran", at the smallest
   size).
2. On each strategy's loop at its default effort, the Stein equation P = T P Tᵀ + Q of its noise
   covariance on the loop's real Schur form: LAPACK's unblocked ``dtrsyl`` on the whole (the path
   before) against the recursive blocked solver (``semisub.simulate.frequency.triangular_lyapunov``).
   Printed: the states, both times, their ratio and both residuals; checked: the recursion's
   residual within 3× of dtrsyl's.

    python benchmarks/bench_evaluate.py [--config examples/floating_wind.toml] [--workers 2] [--smoke]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np
from scipy import linalg

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ['hydrodynamics.source="fitted"', "evaluation.truth_frequency_range=[0.15, 0.8]", "evaluation.truth_components=40",
         "evaluation.radiation_order=8", "evaluation.shaping_resonators=8", "evaluation.duration=20",
         "evaluation.effort_points=2", "evaluation.segments=[1, 2, 3, 4]",
         'platform.members=[{name="leg", end_a=[30.0, 0.0, -59.0], end_b=[30.0, 0.0, 5.0], diameter=6.0, '
         'drag_coefficient=1.0}]']


def stein_rows(exp, state) -> list[tuple[str, int, float, float, float, float]]:
    """(strategy, states, dtrsyl s, recursive s, dtrsyl residual, recursive residual) per loop."""
    from semisub.experiment import controller_builder, default_effort, truth_loop
    from semisub.simulate.frequency import _dtrsyl, bilinear_stein, loop_form, triangular_lyapunov

    n = exp.n
    sig = linalg.block_diag(np.zeros((n, n)), np.diag(state.noise_rms**2))
    rows = []
    for name in exp.evaluated[1:]:
        ctrl = controller_builder(exp, state, name)(default_effort(exp, state, name))
        sys = truth_loop(exp.truth.discrete, ctrl, exp.truth.c_meas)
        form = loop_form(sys.a)
        k = form.stable
        t = form.t[:k, :k]
        zb = (form.z.T @ form.inputs(sys.b))[:k]
        ac, c = bilinear_stein(t, zb @ sig @ zb.T)
        t0 = time.perf_counter()
        before = _dtrsyl(ac, ac, c)
        t1 = time.perf_counter()
        now = triangular_lyapunov(ac, c)
        t2 = time.perf_counter()
        before = 0.5 * (before + before.T)

        def residual(x):
            return float(np.abs(ac @ x + x @ ac.T - c).max() / max(np.abs(c).max(), 1e-300))

        rows.append((name, k, t1 - t0, t2 - t1, residual(before), residual(now)))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "examples" / "floating_wind.toml"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--smoke", action="store_true", help="the smallest size (site.toml on its fitted coefficients, "
                    "no BEM, pieces spread however small): that it runs and its checks hold, not its timings")
    args = ap.parse_args()
    os.environ["SEMISUB_EVALUATE_CACHE"] = "off"
    from threadpoolctl import threadpool_limits

    import semisub.evaluate as ev_mod
    from semisub.config import load_config
    from semisub.experiment import Experiment
    from semisub.fileio import strict_json
    from semisub.plant import Plant

    path = ROOT / "examples" / "site.toml" if args.smoke else Path(args.config)
    over = SMOKE if args.smoke else []
    if args.smoke:
        ev_mod.WORKERS_PAY = 0.0  # spread even this small evaluation
    import semisub.workers as workers_mod

    pools: list[int] = []
    spawn = workers_mod.worker_pool
    workers_mod.worker_pool = lambda n: pools.append(n) or spawn(n)  # that the workers do run
    with threadpool_limits(limits=1):
        exp = Experiment(Plant(load_config(path, over)))  # solves and caches the BEM where it is not yet
        state = exp.sea_state()
        print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, {path.name}, "
              f"{state.freqs.size} sea components")
        times, results = {}, {}
        for w in (1, args.workers):
            cfg = load_config(path, over + [f"evaluation.workers={w}"])
            t0 = time.perf_counter()
            e = ev_mod.evaluate(cfg)
            times[w] = time.perf_counter() - t0
            results[w] = {k: json.dumps(strict_json(e.metrics.get(k)), sort_keys=True)
                          for k in ("tradeoff", "equal_effort", "equal_stroke", "members")}
        differ = [k for k in results[1] if results[1][k] != results[args.workers][k]]
        assert not differ, f"the pieces differ between 1 and {args.workers} processes: {differ}"
        assert pools == ([min(args.workers, os.cpu_count() or 1)] if args.workers > 1 else []), pools
        print(f"evaluate: 1 process {times[1]:.1f} s, {args.workers} workers {times[args.workers]:.1f} s, "
              f"ratio {times[1] / times[args.workers]:.2f}; curves, matches and drag equal to the last digit")
        print(f"{'loop':>15} {'states':>6} {'dtrsyl [s]':>10} {'recursive [s]':>13} {'ratio':>6} "
              f"{'dtrsyl residual':>15} {'recursive residual':>18}")
        for name, k, a, b, ra, rb in stein_rows(exp, state):
            assert rb < 3 * ra + 1e-14, (name, ra, rb)
            print(f"{name:>15} {k:>6} {a:>10.3f} {b:>13.3f} {a / b:>6.1f} {ra:>15.1e} {rb:>18.1e}")
    print("OK")


if __name__ == "__main__":
    main()
