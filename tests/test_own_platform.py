"""The user's own hydrodynamic data (issue 13): Capytaine datasets and WAMIT files read back, moved
to the model's reference point, and the floating wind turbine example.

References: Capytaine itself (its own NetCDF export and ``capytaine.io.wamit`` writer, and a second
solve about another rotation centre, which the rigid shift must reproduce), and the OC4 Phase II
free-decay natural frequencies (Robertson et al., OMAE 2014, Fig. 3) for the example.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest

cpt = pytest.importorskip("capytaine")

from semisub.hydro.tabulated_io import hydrodynamics_from_dataset, moved_to, read_hydrodynamics  # noqa: E402
from semisub.hydro.wamit import read_wamit  # noqa: E402

RHO, G = 1025.0, 9.81


def _solve(rotation_center, omegas=(0.4, 0.8, 1.2)):
    import xarray as xr

    logging.getLogger("capytaine").setLevel(logging.ERROR)
    mesh = cpt.mesh_vertical_cylinder(length=10.0, radius=4.0, center=(0, 0, -5.0), resolution=(4, 16, 8)).immersed_part()
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=rotation_center),
                            center_of_mass=rotation_center, mass=RHO * np.pi * 16 * 10, name="cyl")
    test = xr.Dataset(coords={"omega": list(omegas), "radiating_dof": list(body.dofs), "wave_direction": [0.0],
                              "water_depth": [50.0], "rho": [RHO], "g": [G]})
    return cpt.BEMSolver().fill_dataset(test, body, progress_bar=False, hydrostatics=True)


@pytest.fixture(scope="module")
def solved():
    return _solve((0.0, 0.0, -3.0))


def _ours(ds):
    """The dataset's coefficients in semisub's layout [f, influenced, radiating], X = conj(X_capytaine)."""
    a = ds["added_mass"].transpose("omega", "influenced_dof", "radiating_dof").values
    b = ds["radiation_damping"].transpose("omega", "influenced_dof", "radiating_dof").values
    x = np.conj(ds["excitation_force"].sel(wave_direction=0.0).transpose("omega", "influenced_dof").values)
    k = ds["hydrostatic_stiffness"].transpose("influenced_dof", "radiating_dof").values
    return a, b, x, k


def _close(a, b, tol=1e-6):
    return np.allclose(a, b, rtol=tol, atol=tol * np.abs(b).max())


def test_capytaine_netcdf_reads_back_the_same_coefficients(solved, tmp_path):
    path = tmp_path / "cyl.nc"
    cpt.io.xarray.export_dataset(str(path), solved, format="netcdf")  # Capytaine's own writer
    h = read_hydrodynamics(path)
    a, b, x, k = _ours(solved)
    assert _close(h.added_mass_table, a) and _close(h.damping_table, b)
    assert _close(h.excitation_table, x) and _close(h.stiffness, k)
    assert h.present == ("surge", "sway", "heave", "roll", "pitch", "yaw")


def test_wamit_files_written_by_capytaine_read_back_the_same_coefficients(solved, tmp_path):
    from capytaine.io.wamit import export_to_wamit

    export_to_wamit(solved, str(tmp_path / "cyl"), exports=("1", "3", "hst"))
    h = read_wamit(tmp_path / "cyl", length=1.0, rho=RHO, g=G)
    a, b, x, k = _ours(solved)
    sym = lambda m: 0.5 * (m + np.swapaxes(m, -1, -2))  # noqa: E731 (Capytaine 3.0 writes I = radiating)
    assert np.allclose(h.omega, solved["omega"].values, rtol=1e-6)
    assert _close(sym(h.added_mass_table), sym(a)) and _close(sym(h.damping_table), sym(b))
    assert _close(h.excitation_table, x)
    assert _close(h.stiffness, k)


def test_body_prefixed_dofs_and_a_period_coordinate_read_the_same(solved):
    from capytaine.io.xarray import separate_complex_values

    ds = separate_complex_values(solved)
    names = {d: f"cyl__{d}" for d in solved["influenced_dof"].values}
    ds = ds.assign_coords(influenced_dof=[names[d] for d in ds["influenced_dof"].values],
                          radiating_dof=[names[d] for d in ds["radiating_dof"].values])
    ds = ds.swap_dims({"omega": "period"})
    h = hydrodynamics_from_dataset(ds)
    a, _, x, _ = _ours(solved)
    assert _close(h.added_mass_table, a) and _close(h.excitation_table, x)


def test_coefficients_moved_to_another_point_match_a_solve_about_it(solved):
    """The rigid shift of radiation and excitation, and the buoyancy moment arm of the hydrostatics,
    reproduce Capytaine's own solve about the other rotation centre."""
    other = (1.0, 0.5, -7.0)
    direct = hydrodynamics_from_dataset(_solve(other))
    h = hydrodynamics_from_dataset(solved)
    volume = float(solved["disp_mass"].values) / RHO
    moved = moved_to(h, np.subtract((0.0, 0.0, -3.0), other), rho=RHO, g=G, volume=volume)
    # two separate BEM solves: Capytaine's multithreaded solve repeats only to ~1e-5 (measured,
    # tests/test_hydro_bem.py), so 1e-4 here; a wrong shift of these 4–5 m offsets is an O(1) error
    assert _close(moved.added_mass_table, direct.added_mass_table, 1e-4)
    assert _close(moved.damping_table, direct.damping_table, 1e-4)
    assert _close(moved.excitation_table, direct.excitation_table, 1e-4)
    assert _close(moved.stiffness, direct.stiffness, 1e-9)


FLOATING = ["hydrodynamics.bem_panel_size=5.0", "hydrodynamics.bem_frequencies=[0.05, 3.0, 16]"]


@pytest.fixture(scope="module")
def floating_cfg(tmp_path_factory):
    from pathlib import Path

    from semisub.config import load_config

    toml = Path(__file__).resolve().parents[1] / "examples" / "floating_wind.toml"
    cache = tmp_path_factory.mktemp("bem_fw")
    return load_config(toml, FLOATING + [f'hydrodynamics.bem_cache_dir="{cache}"'])


def test_floating_wind_rigid_natural_frequencies_are_near_oc4_phase_ii(floating_cfg):
    """Each rigid mode with the hydrodynamics at its own frequency (fixed point) against the OC4
    Phase II free-decay values (Robertson et al. 2014, Fig. 3): heave 0.0578 Hz within 3 %; surge
    0.0093 Hz and pitch 0.0373 Hz within 10 % (a 5 m mesh without the pontoons and braces, whose
    buoyancy lowers the pitch stiffness; docs/validation.md has the 3 m mesh's numbers)."""
    from semisub.plant import Plant
    from semisub.strategies import resonant_frequency

    plant = Plant(floating_cfg)  # one plant: the members' drag linearised once, each model built once
    for label, published, tol in (("heave", 0.0578, 0.03), ("surge", 0.0093, 0.10), ("pitch", 0.0373, 0.10)):
        m, _ = resonant_frequency(lambda w: plant.model(omega=w), 0.3, 0.05, 3.0, label=label)
        f = abs(m.basis.find(label).eigenvalue) / (2 * np.pi)
        assert f == pytest.approx(published, rel=tol), label


def test_floating_wind_designs_and_runs_with_the_tower_quantities(floating_cfg):
    from semisub.design import design_segment
    from semisub.plant import segment_model
    from semisub.results.summary import run_summary, stability_margin
    from semisub.run import simulate_segment

    cfg = floating_cfg.model_copy(update={"simulation": floating_cfg.simulation.model_copy(update={"duration": 60.0})})
    model = segment_model(cfg)
    assert model.eom.dof_names[:3] == ("surge", "heave", "pitch")
    # the rigid block about SWL: platform + tower + rotor–nacelle assembly, first moments off O
    total = 1.3473e7 + 249_646 + 350_000
    assert model.eom.structural_mass[0, 0] == pytest.approx(total, rel=1e-4)
    d = design_segment(model)
    assert stability_margin(d.observer.combined_eigenvalues) > 0
    rsum = run_summary(simulate_segment(d))
    names = {q["quantity"] for q in rsum["structural"]}
    assert names == {"top_displacement", "top_acceleration", "base_moment"}
    assert all(q["rms_uncontrolled"] > 0 for q in rsum["structural"])


def test_a_gmsh_or_stl_mesh_file_is_the_same_hull(tmp_path):
    """A hull written by meshio as Gmsh .msh (the same quadrilaterals) solves to the same
    coefficients as the columns it came from; as triangulated .stl it has the same volume."""
    import meshio

    from semisub.hydro import bem

    cols = [bem.Column(0.0, 0.0, 6.5, 20.0), bem.Column(-28.87, 0.0, 12.0, 14.0, 24.0, 6.0)]
    mesh = bem.columns_mesh(cols, 6.0, symmetric=False)  # one plain mesh, as the file holds it
    v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    meshio.write(tmp_path / "hull.msh", meshio.Mesh(v, [("quad", f)]), file_format="gmsh22", binary=False)
    meshio.write(tmp_path / "hull.stl", meshio.Mesh(v, [("triangle", np.vstack([f[:, [0, 1, 2]], f[:, [0, 2, 3]]]))]))
    kw = dict(water_depth=200.0, rho=RHO, g=G, rotation_center=(0.0, 0.0, 0.0))
    grid = np.array([0.5])
    a = bem.solve_bem(mesh, grid, **kw)
    b = bem.solve_bem(bem.load_user_mesh(tmp_path / "hull.msh"), grid, **kw)
    assert _close(b["added_mass"].values, a["added_mass"].values, 1e-6)
    assert _close(b["hydrostatic_stiffness"].values, a["hydrostatic_stiffness"].values, 1e-9)
    stl = bem.check_immersed_mesh(bem.load_user_mesh(tmp_path / "hull.stl"))
    assert stl.volume == pytest.approx(bem.check_immersed_mesh(mesh).volume, rel=1e-9)
    volume = sum(c.displaced_volume for c in cols)  # the exact cylinders; the mesh is polygonal
    assert stl.volume == pytest.approx(volume, rel=0.05)


@pytest.mark.parametrize("override, needle", [
    ("platform.mooring_stiffness=[1.0, 2.0, 3.0]", "platform.mooring_stiffness has shape (3,)"),
    ("superstructure.sections=[{z=1.0, diameter=1.0, thickness=0.1}, {z=5.0, diameter=1.0, thickness=0.1}]",
     "superstructure.sections z = [1.0, 5.0]"),
    ("superstructure.tip_inertia=[1.0, -2.0, 0.0]", "superstructure.tip_inertia"),
    ('hydrodynamics.source="wamit"', "hydrodynamics.file is required"),
    ("platform.columns=[{x=0.0, y=0.0, upper_diameter=20.0, upper_draft=10.0}, "
     "{x=5.0, y=0.0, upper_diameter=20.0, upper_draft=10.0}]", "overlap"),
])
def test_bad_platform_and_tower_input_is_one_line(override, needle, tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    toml = Path(__file__).resolve().parents[1] / "examples" / "floating_wind.toml"
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", "modes", str(toml), "--set", override, "--set",
                           f'hydrodynamics.bem_cache_dir="{tmp_path}"'], capture_output=True, text=True)
    assert proc.returncode == 2 and needle in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
