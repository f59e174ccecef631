"""Benchmark: a loop's exact statistics and the H2 bound over its effort scales, as ``evaluate``
computes them now (issue 40) against the path before, on the same loops in one run.

Before, each loop's statistics took four O(n³) decompositions of its state matrix, unbalanced:
``eigvals``, a complex Schur form for the waves' resolvent, a sorted real Schur form and scipy's
``solve_discrete_lyapunov`` (a second Schur form inside) for the noise; each H2 design at an effort
scale solved both Riccati equations.  Now one real Schur form of the balanced matrix serves the
eigenvalues, the waves and the noise (``semisub.simulate.frequency.loop_form``), and the H2 bound's
Kalman filter, which does not depend on the control weight, is made once per problem
(``semisub.control.h2.H2Synthesis``).

Printed per strategy's loop at its default effort: the states, both times and their ratio, and how
far each path's noise part of the reported variances lies from a reference (scipy's Lyapunov solver
on the *balanced* loop), relative to each whole variance (waves and noise): the new path must agree
within 1e-6; the old path's distance is what it lost.
Then the H2 bound at ``--scales`` effort scales: both times, their ratio and the largest difference
of the controllers' matrices (they must be equal to 1e-9).

    python benchmarks/bench_loop_statistics.py [--config examples/floating_wind.toml] [--scales 5]
"""

from __future__ import annotations

import argparse
import platform
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy import linalg

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ['hydrodynamics.source="fitted"', "evaluation.truth_frequency_range=[0.15, 0.8]", "evaluation.truth_components=60",
         "evaluation.radiation_order=8", "evaluation.shaping_resonators=8", "evaluation.segments=[1, 2, 3, 4]"]


def old_statistics(sys, omega, wave, sig, tol=1e-9):
    """The path before issue 40: eigenvalues, the complex Schur resolvent and the noise covariance
    over the stable subspace by scipy's solve_discrete_lyapunov, all on the unbalanced matrix."""
    ev = linalg.eigvals(sys.a)
    t, u = linalg.schur(sys.a.astype(complex), output="complex")
    ub, cu = u.conj().T @ sys.b, sys.c @ u
    n = t.shape[0]
    resp = np.array([cu @ linalg.solve_triangular(np.exp(1j * w * sys.dt) * np.eye(n) - t, ub @ x) for w, x in
                     zip(omega, wave)])
    limit = (1.0 - tol) ** 2
    tr, z, k = linalg.schur(sys.a, output="real", sort=lambda re, im: re * re + im * im < limit)
    zb, cz = z.T @ sys.b, sys.c @ z
    b1 = zb[:k] - linalg.solve_sylvester(tr[:k, :k], -tr[k:, k:], -tr[:k, k:]) @ zb[k:] if k < n else zb
    p = linalg.solve_discrete_lyapunov(tr[:k, :k], b1 @ sig @ b1.T)
    noise = cz[:, :k] @ p @ cz[:, :k].T + sys.d @ sig @ sys.d.T
    return ev, resp, noise


def new_statistics(sys, omega, wave, sig):
    from semisub.simulate.frequency import loop_form, noise_covariance, sinusoid_response

    form = loop_form(sys.a)
    return form.eigenvalues, sinusoid_response(sys, omega, wave, form), noise_covariance(sys, sig, form=form)


def reference_noise(sys, sig):
    """scipy's solver on the balanced loop (D⁻¹AD, D⁻¹B, CD): the digits both paths are judged by."""
    from semisub.dynamics.lti import DiscreteSystem

    ab, (d, _) = linalg.matrix_balance(sys.a, permute=False, separate=True)
    bal = DiscreteSystem(ab, sys.b / d[:, None], sys.c * d[None, :], sys.d, sys.dt)
    return old_statistics(bal, np.zeros(0), np.zeros((0, sys.b.shape[1])), sig)[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "examples" / "floating_wind.toml"))
    ap.add_argument("--scales", type=int, default=5)
    ap.add_argument("--smoke", action="store_true", help="the smallest size (site.toml on its fitted coefficients, "
                    "no BEM): that it runs and its checks hold, not its timings")
    args = ap.parse_args()
    from threadpoolctl import threadpool_limits

    from semisub.config import load_config
    from semisub.control.h2 import H2Synthesis, h2_controller
    from semisub.experiment import Experiment, controller_builder, default_effort, h2_weighting, truth_loop
    from semisub.plant import Plant
    from semisub.strategies import h2_problem

    cfg = load_config(ROOT / "examples" / "site.toml" if args.smoke else args.config, SMOKE if args.smoke else [])
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    n = exp.n
    sig = linalg.block_diag(np.zeros((n, n)), np.diag(state.noise_rms**2))
    rows = exp.reported_rows
    print(f"# {platform.processor() or platform.machine()}, one BLAS thread, {Path(args.config if not args.smoke else 'site.toml').name}"
          f", {state.freqs.size} sea components")
    print(f"{'loop':>15} {'states':>6} {'before [s]':>10} {'now [s]':>8} {'ratio':>6} {'before: lost':>12} {'now: lost':>9} {'waves before/now':>16}")
    with threadpool_limits(limits=1):
        for name in exp.evaluated[1:]:
            ctrl = controller_builder(exp, state, name)(default_effort(exp, state, name))
            sys = truth_loop(exp.truth.discrete, ctrl, exp.truth.c_meas)
            wave = np.hstack([state.phasors, np.zeros((state.phasors.shape[0], sys.b.shape[1] - n))])
            t0 = time.perf_counter()
            old = old_statistics(sys, state.freqs, wave, sig)
            t1 = time.perf_counter()
            new = new_statistics(sys, state.freqs, wave, sig)
            t2 = time.perf_counter()
            ref = np.einsum("ij,jk,ik->i", rows, reference_noise(sys, sig), rows)
            total = ref + np.einsum("ij,jk,ik->i", rows, 0.5 * np.real(new[1].T @ new[1].conj()), rows)
            lost = [float(np.max(np.abs(np.einsum("ij,jk,ik->i", rows, x[2], rows) - ref) / np.maximum(total, 1e-300)))
                    for x in (old, new)]  # of each reported variance (waves and noise)
            assert lost[1] < 1e-6, (name, lost)
            pick = np.linspace(0, state.freqs.size - 1, 5).astype(int)  # the resolvent by a dense solve there
            dense = np.array([sys.c @ np.linalg.solve(np.exp(1j * state.freqs[i] * sys.dt) * np.eye(sys.a.shape[0])
                                                      - sys.a, sys.b @ wave[i]) + sys.d @ wave[i] for i in pick])
            off = [float(np.max(np.abs(x[1][pick] - dense)) / np.abs(dense).max()) for x in (old, new)]
            assert off[1] < 1e-8, (name, off)
            print(f"{name:>15} {sys.a.shape[0]:>6} {t1 - t0:>10.3f} {t2 - t1:>8.3f} {(t1 - t0) / (t2 - t1):>6.2f} "
                  f"{lost[0]:>12.1e} {lost[1]:>9.1e} {off[0]:>8.0e}/{off[1]:.0e}")
        t = exp.truth
        z_scale, f_ref = h2_weighting(exp, state)
        problem = h2_problem(t.a, t.b, state.force_model, t.c_meas, state.noise_rms,
                             np.eye(exp.nx)[[r for _, r in exp.performance]], np.array(list(z_scale.values())),
                             np.array(list(f_ref.values())), cfg.evaluation.h2_control_weight)
        scales = np.geomspace(*cfg.evaluation.effort_range, args.scales)
        dt = cfg.evaluation.time_step
        t0 = time.perf_counter()
        before = [h2_controller(replace(problem, r=problem.r * sc), dt) for sc in scales]
        t1 = time.perf_counter()
        synth = H2Synthesis(problem, dt)
        now = [synth.controller(sc) for sc in scales]
        t2 = time.perf_counter()
    diff = max(float(np.max(np.abs(getattr(a, m) - getattr(b, m))) / max(float(np.max(np.abs(getattr(a, m)))), 1e-300))
               for a, b in zip(before, now) for m in ("a", "b", "c"))
    assert diff < 1e-9, diff
    print(f"H2 bound at {scales.size} effort scales ({before[0].a.shape[0]} controller states): before {t1 - t0:.2f} s, "
          f"now {t2 - t1:.2f} s, ratio {(t1 - t0) / (t2 - t1):.2f}; controllers equal to {diff:.1e}")


if __name__ == "__main__":
    main()
