"""semisub against NREL's RAFT on the same OC4 DeepCwind + NREL 5-MW (issue 25: "against any public
RAFT or OpenFAST result for the same case").

RAFT 2.0.4's response is in ``tests/data/raft_oc4/raft_oc4.json``, made by its ``make_reference.py``
with RAFT itself (an independent frequency-domain code: its own strip theory, drag linearisation,
mooring linearisation and solver) on semisub's inputs: the test deck's WAMIT files for the columns,
the floating example's 16 members and coefficients, its masses and lines.  semisub here is the
floating example on the same WAMIT files, with two changes that make the case RAFT's:

* the columns' hydrostatics in closed form (RAFT computes them from the exact circles; the test
  deck's .hst is its Capytaine mesh's, 1.8 % short of the circles' waterplane);
* a tower ten times stiffer (RAFT's is rigid; semisub's bends, which lowers the pitch RMS 1.7 % in
  the example's sea; its first fore-aft mode at 0.43 Hz moves to 1.4 Hz).

Each RMS is RAFT's wave amplitudes per bin through semisub's coupled model at each of RAFT's
frequencies, with the members' drag linearised by semisub in its own truth sea of the same
spectrum."""

from __future__ import annotations

import json
import math
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest

from semisub.config import resolve_paths, config_from_dict
from semisub.dynamics.eom import equations_of_motion
from semisub.plant import Plant

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = json.loads((ROOT / "tests" / "data" / "raft_oc4" / "raft_oc4.json").read_text())
EXAMPLE = ROOT / "examples" / "floating_wind.toml"
WAMIT = ROOT / "tests" / "data" / "oc4_openfast" / "HydroData" / "oc4semi"


def _columns_hydrostatics(columns: list[dict]) -> np.ndarray:
    """The vertical columns' hydrostatic stiffness over ρg [m², m⁴] in closed form: the waterplane
    ``A = Σ πD²/4``, ``C₄₄ = Σ (πD⁴/64 + A_c y²) + V z_B``, ``C₅₅`` the same in x (each column an upper
    cylinder from the waterline on an optional base)."""
    c = np.zeros((6, 6))
    vz = 0.0
    for col in columns:
        d, t = col["upper_diameter"], col["upper_draft"]
        a = math.pi / 4 * d**2
        c[2, 2] += a
        c[3, 3] += math.pi / 64 * d**4 + a * col["y"] ** 2
        c[4, 4] += math.pi / 64 * d**4 + a * col["x"] ** 2
        vz += a * t * (-t / 2)
        if col.get("lower_height"):
            h = col["lower_height"]
            vz += math.pi / 4 * col["lower_diameter"] ** 2 * h * (-t - h / 2)
    c[3, 3] += vz
    c[4, 4] += vz
    return c


def _config(folder: Path, sea: dict, drag: bool):
    data = tomllib.loads(EXAMPLE.read_text())
    h = data["hydrodynamics"]
    for key in ("bem_panel_size", "bem_frequencies"):
        h.pop(key, None)
    for ext in (".1", ".3"):
        shutil.copyfile(str(WAMIT) + ext, folder / f"oc4semi{ext}")
    c = _columns_hydrostatics(data["platform"]["columns"])
    (folder / "oc4semi.hst").write_text("\n".join(f"{i + 1} {j + 1} {c[i, j]:.12e}" for i in range(6) for j in range(6)) + "\n")
    h.update(source="wamit", file=str(folder / "oc4semi"), wamit_length=1.0)
    data["superstructure"]["youngs_modulus"] *= 10.0  # RAFT's tower is rigid
    data["sea"].update(significant_wave_height=sea["hs"], peak_period=sea["tp"], peak_enhancement=sea["gamma"])
    if not drag:  # the members without drag: the strip-theory ones keep their inertia and hydrostatics
        data["platform"]["members"] = [dict(m, drag_coefficient=0.0, end_drag_coefficients=[0.0, 0.0])
                                       for m in data["platform"]["members"] if not m.get("potential_flow")]
    return config_from_dict(resolve_paths(data, EXAMPLE.parent))


def _response(cfg, raft: dict) -> tuple[dict, dict, Plant]:
    """Each DOF's RMS under RAFT's wave amplitudes on RAFT's grid, and |RAO| at its frequencies."""
    plant = Plant(cfg)
    hydro = plant.hydro
    w, zeta = np.asarray(raft["omega"]), np.asarray(raft["zeta"])
    lo, hi = hydro.frequency_range
    keep = (w >= lo) & (w <= hi)
    assert np.sum(zeta[~keep] ** 2) < 1e-9 * np.sum(zeta**2)  # the sea lies within the WAMIT data
    names = list(plant.platform.dofs)
    rao = {d: np.zeros(w.size) for d in names}
    for k in np.flatnonzero(keep):
        e = equations_of_motion(plant.platform, plant.beam, hydro, float(w[k]))
        x = np.linalg.solve(e.stiffness - w[k] ** 2 * e.mass + 1j * w[k] * e.damping, e.excitation)
        for j, d in enumerate(names):
            rao[d][k] = abs(x[j])
    rms = {d: float(np.sqrt(np.sum(rao[d] ** 2 * zeta**2) / 2)) for d in names}
    return rms, rao, plant


@pytest.fixture(scope="module", params=range(len(REFERENCE["seas"])), ids=lambda k: f"sea{k + 1}")
def case(request, tmp_path_factory):
    ref = REFERENCE["seas"][request.param]
    out = {}
    for drag in (True, False):
        folder = tmp_path_factory.mktemp("raft_wamit")
        out[drag] = _response(_config(folder, ref["sea"], drag), ref["with_drag" if drag else "without_drag"])
    return ref, out


def test_the_rms_response_is_raft_s_with_the_drag_and_without(case):
    """Surge, heave and pitch RMS against RAFT's with the members' drag linearised, each code at its
    own fixed point: within 1 % in both seas.  In the swell at the heave resonance the drag decides
    (RAFT's heave RMS is 5.5 times smaller with it), so this is the drag linearisation's check.

    Without the drag: within 1 % in the example's sea.  In the swell, radiation alone then damps the
    heave and pitch resonances (0.364 and 0.246 rad/s), whose RMS turns on the radiation damping
    between the WAMIT grid's coarse points (0.1 rad/s apart there), which the two codes interpolate
    differently: RAFT interpolates B/(ρω) and multiplies by ω, semisub interpolates B (semisub's
    B₃₃ is 2.4–4 % smaller at the heave resonance, its undamped heave RMS 4 % larger, its pitch
    18 % smaller).  That case compares interpolations, not models, and is not held to a tolerance."""
    ref, out = case
    resonant = ref["sea"]["tp"] > 15.0
    for drag, key in ((True, "with_drag"), (False, "without_drag")):
        if resonant and not drag:
            continue
        rms, _, _ = out[drag]
        for d, v in ref[key]["std"].items():
            assert rms[d] == pytest.approx(v, rel=0.01), (key, d)
    if resonant:
        assert ref["without_drag"]["std"]["heave"] > 5 * ref["with_drag"]["std"]["heave"]
        assert out[False][0]["heave"] > 5 * out[True][0]["heave"]


def test_the_raos_are_raft_s_where_the_sea_is(case):
    """|RAO| of surge, heave and pitch at every RAFT frequency carrying 1 % or more of the sea's
    peak amplitude and where RAFT's RAO is 10 % or more of its largest there: within 3 %."""
    ref, out = case
    raft = ref["with_drag"]
    zeta = np.asarray(raft["zeta"])
    _, rao, _ = out[True]
    band = zeta > 0.01 * zeta.max()
    for d in raft["std"]:
        x = np.abs(np.asarray(raft["response"][d]["re"]) + 1j * np.asarray(raft["response"][d]["im"]))
        theirs = np.where(zeta > 0, x / np.where(zeta > 0, zeta, 1.0), 0.0)
        sel = band & (theirs >= 0.1 * theirs[band].max())
        np.testing.assert_allclose(rao[d][sel], theirs[sel], rtol=0.03, err_msg=d)


def test_the_masses_and_the_heave_restoring_are_raft_s(case):
    """The inputs RAFT computed itself: the structure's mass (1e-6) and RAFT's hydrostatic heave
    stiffness against semisub's (the columns' closed form and the strip members' waterplanes, the
    braces' an ellipse πD²/4 / cos φ as RAFT takes it): 0.1 % (RAFT's g is 9.81, the example's
    9.80665)."""
    ref, out = case
    raft = ref["with_drag"]
    _, _, plant = out[True]
    e = equations_of_motion(plant.platform, plant.beam, plant.hydro, 0.5)
    assert e.mass[0, 0] - plant.hydro.added_mass(0.5)[0, 0] == pytest.approx(raft["mass"], rel=1e-6)
    assert plant.hydro.hydrostatic_stiffness[2, 2] == pytest.approx(raft["hydrostatic_heave"], rel=1e-3)
