"""Linearised mooring stiffness of the OC4 DeepCwind semisubmersible, with MoorPy.

Data (Robertson et al. 2014, NREL/TP-5000-60601, Table 3-5 and Figure 3-3): three catenary lines 120° apart, one upwind (at 180°, the
platform's x axis pointing downwind), fairleads 14 m below SWL at 40.87 m radius, anchors at
200 m depth and 837.6 m radius, unstretched length 835.5 m, diameter 0.0766 m, mass in air
113.35 kg/m, extensional stiffness 753.6 MN; sea water 1025 kg/m³, MoorPy's g.

The stiffness is the Jacobian of the lines' force on the platform at its undisplaced position
(MoorPy's analytic ``getCoupledStiffnessA``), about the platform's reference point at SWL on
its centreline, the point `examples/floating_wind.toml` uses.  Run it to reproduce the matrix in
that file (``python examples/oc4_mooring.py``, needs ``pip install moorpy``); it prints TOML.
"""

import numpy as np
import moorpy as mp

DEPTH = 200.0
FAIRLEAD_RADIUS, FAIRLEAD_DEPTH = 40.87, 14.0
ANCHOR_RADIUS = 837.6
LENGTH = 835.5
DIAMETER, MASS, EA = 0.0766, 113.35, 753.6e6


def oc4_system() -> mp.System:
    ms = mp.System(depth=DEPTH, rho=1025.0)
    wet = (MASS - 1025.0 * np.pi / 4 * DIAMETER**2) * ms.g  # weight in water [N/m]
    ms.setLineType(dnommm=DIAMETER * 1e3, name="chain", d_vol=DIAMETER, mass=MASS, w=wet, EA=EA)
    ms.addBody(-1, np.zeros(6))  # coupled externally: the platform
    for k, angle in enumerate(np.deg2rad([180.0, 60.0, -60.0])):
        c, s = np.cos(angle), np.sin(angle)
        ms.addPoint(1, [ANCHOR_RADIUS * c, ANCHOR_RADIUS * s, -DEPTH])
        ms.addPoint(1, [FAIRLEAD_RADIUS * c, FAIRLEAD_RADIUS * s, -FAIRLEAD_DEPTH])
        ms.bodyList[0].attachPoint(2 * k + 2, [FAIRLEAD_RADIUS * c, FAIRLEAD_RADIUS * s, -FAIRLEAD_DEPTH])
        ms.addLine(LENGTH, "chain", pointA=2 * k + 1, pointB=2 * k + 2)
    ms.initialize()
    ms.solveEquilibrium()
    return ms


if __name__ == "__main__":
    ms = oc4_system()
    k = ms.getCoupledStiffnessA(lines_only=True)
    f = ms.bodyList[0].getForces(lines_only=True)
    print(f"# MoorPy {getattr(mp, '__version__', '')}: force of the lines on the platform at rest [N, N·m]:")
    print("# " + ", ".join(f"{v:.6g}" for v in f))
    print("mooring_stiffness = [")
    for row in k:
        print("    [" + ", ".join(f"{v:.6g}" for v in row) + "],")
    print("]")
