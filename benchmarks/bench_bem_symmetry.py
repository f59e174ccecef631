"""Benchmark: the OC4 columns solved as a mirror-symmetric mesh against the same panels as one mesh.

A column layout symmetric about y = 0 (OC4: the main and upwind columns on the plane, the two
downwind columns a pair) is kept as a ``capytaine.ReflectionSymmetricMesh`` of its half
(``semisub.hydro.bem.columns_mesh``), and Capytaine builds and solves two half-size systems
instead of one full one.  This solves the hull of ``examples/floating_wind.toml`` (its lids too)
both ways over the same frequencies, prints the two times and their ratio, and checks that the
added mass, radiation damping and excitation agree (relative to each coefficient's largest value,
within 1e-3: the two differ only in how the panel integrals are summed).

    python benchmarks/bench_bem_symmetry.py [--panel 3.0] [--frequencies 6]
"""

from __future__ import annotations

import argparse
import logging
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--panel", type=float, default=3.0, help="panel size [m] (the example's: 3)")
    ap.add_argument("--frequencies", type=int, default=6)
    ap.add_argument("--smoke", action="store_true", help="the smallest size (10 m panels, 2 frequencies): "
                                                         "that it runs and its check holds, not its timings")
    args = ap.parse_args()
    panel, count = (10.0, 2) if args.smoke else (args.panel, args.frequencies)
    from semisub.config import load_config
    from semisub.hydro import bem
    from semisub.pipeline import _columns, reference_point

    cfg = load_config(ROOT / "examples" / "floating_wind.toml")
    cols = _columns(cfg.platform)
    if not bem.xoz_symmetric(cols):
        sys.exit("the example's columns are not symmetric about y = 0")
    omegas = np.linspace(0.2, 1.5, count)
    depth = cfg.hydrodynamics.water_depth
    rc = reference_point(cfg.platform)
    logging.getLogger("capytaine").setLevel(logging.ERROR)  # its mesh-resolution advice, once per solve
    # the first solve of a process carries Capytaine's set-up (Green function tables): not timed
    bem.solve_bem(bem.columns_mesh(cols, 10.0, symmetric=False), omegas[:1], water_depth=depth, rotation_center=rc,
                  progress=lambda k, n: None)
    runs = {}
    for name, sym in (("symmetric", True), ("full", False)):
        mesh, lid = bem.columns_mesh(cols, panel, symmetric=sym), bem.columns_lid(cols, panel, symmetric=sym)
        t0 = time.perf_counter()
        ds = bem.solve_bem(mesh, omegas, water_depth=depth, rotation_center=rc, lid=lid, progress=lambda k, n: None)
        runs[name] = (time.perf_counter() - t0, ds, mesh.merged().nb_faces + lid.merged().nb_faces)
    (ts, a, faces), (tf, b, _) = runs["symmetric"], runs["full"]
    print(f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}; OC4 columns, "
          f"{panel:g} m panels ({faces} with the lids), {count} frequencies {omegas[0]:.2f}–{omegas[-1]:.2f} rad/s")
    print(f"{'mesh':>10} {'seconds':>9}")
    print(f"{'full':>10} {tf:9.2f}")
    print(f"{'symmetric':>10} {ts:9.2f}")
    print(f"full/symmetric = {tf / ts:.2f}")
    worst = 0.0
    for v in ("added_mass", "radiation_damping", "excitation_force"):
        x, y = np.asarray(a[v].values), np.asarray(b[v].values)
        d = float(np.max(np.abs(x - y)) / np.max(np.abs(y)))
        worst = max(worst, d)
        print(f"{v}: max |symmetric − full| / max |full| = {d:.2e}")
    if not worst < 1e-3:
        sys.exit(f"FAILED: the symmetric solve differs by {worst:.2e}")
    print("OK")


if __name__ == "__main__":
    main()
