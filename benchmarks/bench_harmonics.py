"""Benchmark: the quadratic drag's harmonics in the frequency domain against the time domain, one run.

``semisub evaluate`` gives the drag's second- and third-order terms and its ends' fifth order and up (the part no linearisation has)
in the frequency domain (``semisub.hydro.harmonics.harmonic_force``).  The baseline is the time
domain: the exact ``c|v|v − Bv`` of every strip and end at each sample
(``semisub.simulate.drag.QuadraticDrag``) over a record, its variance by band.  This builds the
floating example's members (the OC4 pontoons, braces, columns and heave plates of
``examples/floating_wind.toml``, the platform at rest in its sea), times both, and prints the two
times, their ratio and the harmonic force's variance on each rigid DOF both ways (the frequency
domain within 20 % of the time domain's: the fifth order and up, and one record's realisation).

    python benchmarks/bench_harmonics.py [--hours 4] [--groups 48] [--smoke]
"""

from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=4.0, help="the time domain's record [h]")
    ap.add_argument("--groups", type=int, default=48, help="the frequency domain's coarse sea groups")
    ap.add_argument("--smoke", action="store_true",
                    help="the smallest size (one pontoon, a 2 h record): that it runs and its check holds")
    args = ap.parse_args()
    from semisub.config import load_config
    from semisub.hydro.harmonics import harmonic_force
    from semisub.hydro.morison import Member, MorisonModel
    from semisub.pipeline import build_members
    from semisub.simulate.drag import QuadraticDrag

    if args.smoke:
        model = MorisonModel((Member((-20.0, 0.0, -12.0), (20.0, 0.0, -12.0), 4.0, drag=1.2, strip=2.0),),
                             1025.0, 9.81, 200.0)
        hours, what = min(args.hours, 2.0), "one pontoon (20 strips)"
    else:
        model = build_members(load_config(ROOT / "examples" / "floating_wind.toml"))
        hours, what = args.hours, f"the floating example's members ({model.strips.position.shape[0]} strips)"
    rng = np.random.default_rng(3)
    w = np.linspace(0.25, 1.6, 300)
    dw = w[1] - w[0]
    hs, tp = 6.0, 10.0  # a Pierson–Moskowitz sea of the example's Hs and Tp
    wp = 2 * np.pi / tp
    s = 5 / 16 * hs**2 * wp**4 / w**5 * np.exp(-1.25 * (wp / w) ** 4)
    amps = np.sqrt(2 * s * dw)
    w = w + rng.uniform(-0.5, 0.5, w.size) * dw  # jittered: a long record's fourth moments are the ensemble's
    idx = [0, 2, 4]
    zero = np.zeros((w.size, 6), complex)
    lin = model.linearise(amps, w, zero)

    t0 = time.perf_counter()
    hf = harmonic_force(model, w, amps, zero, idx, components=args.groups)
    t_fd = time.perf_counter() - t0

    dt = 0.25
    t = np.arange(0.0, hours * 3600.0, dt)
    t0 = time.perf_counter()
    quad = QuadraticDrag(model, lin, idx, w, amps, rng.uniform(0, 2 * np.pi, w.size), t)
    rec = np.array([quad.force(k, np.zeros(3)) for k in range(t.size)]).T
    t_td = time.perf_counter() - t0

    print(f"# {platform.machine()}, Python {platform.python_version()}; {what}, Hs {hs} m, Tp {tp} s, "
          f"300 components; frequency domain {args.groups} groups, time domain {hours:g} h at {dt} s")
    print(f"{'':>10} {'seconds':>9}")
    print(f"{'frequency':>10} {t_fd:9.3f}")
    print(f"{'time':>10} {t_td:9.3f}")
    print(f"time/frequency = {t_td / t_fd:.1f}")
    ok = True
    for k, dof in enumerate(("surge", "heave", "pitch")):
        td, fd = float(rec[k].var()), float(hf.variance[k])
        if td == 0 and fd == 0:
            continue
        ratio = fd / td
        ok &= 0.8 <= ratio <= 1.2
        print(f"{dof}: harmonic force variance FD {fd:.4g}, TD {td:.4g} (FD/TD {ratio:.3f})")
    print("OK" if ok else "FAILED: the frequency domain's harmonics are not within 20 % of the time domain's")
    raise SystemExit(0 if ok else 1)


if __name__ == "__main__":
    main()
