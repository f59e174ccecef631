"""Benchmark: modal (IMSC) design against centralised Riccati design, same process, same plant.

For each beam size it builds the Chapter 5 model (``superstructure.elements`` changed only),
times

* the model (spectrum → hydrodynamics → FE beam → state space → modal basis),
* the modal design (``design_segment``: IMSC gains of every controlled mode and the modal
  observer) with the measurement-noise level given, and the default library path (a fresh model
  and ``design_segment(model)``, whose noise level is the scenario's steady state from the
  frequency domain: nothing is simulated),
* one eigen-decomposition of A with left and right vectors (``scipy.linalg.eig``): the cost the
  modal design is built on (the default path and it at their best of three: their ratio
  ``default/eig`` is the physical limit's measure, issue 40's goal at most 2 at 800 states),
* the centralised CARE on the same A with a force on every velocity row
  (``scipy.linalg.solve_continuous_are``, Q = I, R = I), and python-control's ``lqr`` on the same
  matrices,

prints the states, the times, the ratios (CARE/default: the centralised CARE against the whole
default path) and the peak memory, and checks that the modal
design's closed-loop eigenvalues equal the dense eigenvalues of ``A + L⁻¹[K_F; 0]`` built from
its gains.

    python benchmarks/bench_design.py [--elements 4,40,100,250,500] [--care-max-states 1100]
"""

from __future__ import annotations

import argparse
import platform
import resource
import time
import tracemalloc
from pathlib import Path

import control as ct
import numpy as np
from scipy import linalg

from semisub import design_segment, load_config, segment_model

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "chapter5.toml"


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def timed_solver(fn) -> tuple[float, str]:
    """Time a centralised solver; a failure is a result too (the time it took to fail)."""
    t0 = time.perf_counter()
    try:
        fn()
        return time.perf_counter() - t0, ""
    except (np.linalg.LinAlgError, ValueError) as exc:
        return time.perf_counter() - t0, f"{type(exc).__name__}: {exc}"


def eigen_check(model, design) -> float:
    """Max distance of the design's closed-loop eigenvalues from the dense ones, relative."""
    ss = model.state_space
    n2 = ss.a.shape[0]
    full = np.zeros((n2, n2))
    full[: n2 // 2] = design.imsc.physical_gain
    dense = linalg.eigvals(ss.a + linalg.solve_triangular(ss.cholesky, full, lower=True))
    return max(float(np.min(np.abs(dense - z))) / max(abs(z), 1.0) for z in design.imsc.closed_loop_applied)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", default="4,40,100,250,500")
    ap.add_argument("--care-max-states", type=int, default=1100,
                    help="skip the centralised solvers above this many states (at 1004 states each "
                         "takes ~95 s here and fails; at 2004 an n³ extrapolation gives ~13 min)")
    args = ap.parse_args()
    sizes = [int(x) for x in args.elements.split(",")]
    print(f"machine: {platform.processor() or platform.machine()}, {resource.getpagesize()} B pages, "
          f"numpy {np.__version__}, python-control {ct.__version__}")
    head = (f"{'elements':>8} {'states':>6} {'model s':>8} {'design s':>9} {'default s':>9} {'eig(A) s':>9} "
            f"{'CARE s':>8} {'lqr s':>8} {'CARE/design':>11} {'CARE/default':>12} {'lqr/design':>10} "
            f"{'design/eig':>10} {'default/eig':>11} {'peak MB':>8} {'eig check':>9}")
    print(head)
    for el in sizes:
        cfg = load_config(EXAMPLE, [f"superstructure.elements={el}"])
        t_model, model = timed(lambda: segment_model(cfg))
        ell = model.eom.n_dof
        t_design, design = timed(lambda: design_segment(model, noise_rms=np.full(ell, 1e-3)))
        # the default library path: a fresh model and the design with its own noise rule (frequency
        # domain); it and one eig are each timed at their best of three, so that their ratio (issue 40:
        # at most 2 at 800 states) does not swing with the machine's load
        t_default = min(timed(lambda: design_segment(segment_model(cfg)))[0] for _ in range(3))
        tracemalloc.start()  # a second, traced design for its peak memory (tracing slows numpy)
        design_segment(model, noise_rms=np.full(ell, 1e-3))
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        a = model.state_space.a
        n2 = a.shape[0]
        t_eig = min(timed(lambda: linalg.eig(a, left=True, right=True))[0] for _ in range(3))
        b = linalg.solve_triangular(model.state_space.cholesky, np.vstack([np.eye(n2 // 2), np.zeros((n2 // 2, n2 // 2))]),
                                    lower=True)
        q, r = np.eye(n2), np.eye(n2 // 2)
        notes = []
        if n2 <= args.care_max_states:
            t_care, why_care = timed_solver(lambda: linalg.solve_continuous_are(a, b, q, r))
            t_lqr, why_lqr = timed_solver(lambda: ct.lqr(a, b, q, r))
            care = f"{t_care:7.2f}" + ("!" if why_care else " ")
            lqr = f"{t_lqr:7.2f}" + ("!" if why_lqr else " ")
            r_care, r_lqr = f"{t_care / t_design:11.1f}", f"{t_lqr / t_design:10.1f}"
            r_default = f"{t_care / t_default:12.1f}"
            notes = [f"    ! {name} failed after the time shown: {why}"
                     for name, why in (("CARE", why_care), ("lqr", why_lqr)) if why]
        else:
            care = lqr = f"{'skipped':>8}"
            r_care, r_lqr, r_default = f"{'—':>11}", f"{'—':>10}", f"{'—':>12}"
            notes = [f"    centralised solvers skipped above {args.care_max_states} states (--care-max-states)"]
        check = eigen_check(model, design)
        # the dense reference carries rounding of about κ(λ)·ε·‖A‖ (κ up to 1e4 for the rigid
        # modes of the finest beams), the block computation much less
        assert check < 1e-4, f"closed-loop eigenvalues differ from the dense ones by {check:.2e}"
        print(f"{el:8d} {n2:6d} {t_model:8.2f} {t_design:9.2f} {t_default:9.2f} {t_eig:9.2f} {care} {lqr} {r_care} "
              f"{r_default} {r_lqr} "
              f"{t_design / t_eig:10.2f} {t_default / t_eig:11.2f} {peak:8.1f} {check:9.1e}", flush=True)
        for line in notes:
            print(line, flush=True)
    print(f"process peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
