"""BEM hydrodynamics (Capytaine) against closed forms; meshes, cache and bad input.

Coarse meshes and a few frequencies keep the suite fast; `make hydro` runs the full grid.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy import optimize, special

pytest.importorskip("capytaine")

from semisub.errors import HydrodynamicsError  # noqa: E402
from semisub.hydro import bem  # noqa: E402

from ._figcheck import checked_cli, read_log  # noqa: E402
from .conftest import EXAMPLE, ROOT  # noqa: E402

RHO, G, DEPTH = 1025.0, 9.81, 100.0
GEOM = bem.HullGeometry()


def wavenumber(omega, h=DEPTH):
    return optimize.brentq(lambda k: G * k * np.tanh(k * h) - omega**2, 1e-9, 10.0)


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    mesh = bem.hull_mesh(GEOM, 6.0)
    grid = np.array([0.06, 0.32, 0.5])
    res = bem.bem_coefficients(mesh, grid, water_depth=DEPTH, rho=RHO, g=G,
                               rotation_center=GEOM.center_of_mass, cache_dir=tmp_path_factory.mktemp("c"))
    return mesh, grid, res


def test_generated_hull_is_closed_below_the_waterline_with_outward_normals(coarse):
    mesh, _, res = coarse
    rep = res.mesh_report
    # Table 5.1: V = 105,500 m³; exact for the two cylinders 105,507 m³; the polygonal
    # mesh (inscribed) is a little smaller.
    assert GEOM.displaced_volume == pytest.approx(105500, rel=1e-3)
    assert rep.volume == pytest.approx(GEOM.displaced_volume, rel=0.015)
    assert rep.volume < GEOM.displaced_volume
    assert rep.max_panel_size < 6.0 * 1.5


def test_single_cylinder_hydrostatics_closed_form():
    cyl = bem.HullGeometry(upper_diameter=40.0, lower_diameter=40.0, upper_draft=10.0,
                           lower_height=20.0, center_of_gravity_above_base=12.0)
    mesh = bem.hull_mesh(cyl, 3.0)
    rep = bem.check_immersed_mesh(mesh)
    r, t = 20.0, 30.0
    v = np.pi * r**2 * t
    assert rep.volume == pytest.approx(v, rel=0.01)
    import capytaine as cpt

    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=cyl.center_of_mass),
                            center_of_mass=cyl.center_of_mass)
    k = body.compute_hydrostatic_stiffness(rho=RHO, g=G).values
    z_b, z_g = -t / 2, -t + 12.0
    assert k[2, 2] == pytest.approx(RHO * G * np.pi * r**2, rel=0.01)
    assert k[4, 4] == pytest.approx(RHO * G * (np.pi * r**4 / 4 + v * (z_b - z_g)), rel=0.02)


def froude_krylov_surge(omega):
    """|F_FK,x| per unit amplitude on the two vertical walls (horizontal faces give none)."""
    k = wavenumber(omega)
    walls = ((GEOM.upper_diameter / 2, -GEOM.upper_draft, 0.0),
             (GEOM.lower_diameter / 2, -GEOM.draft, -GEOM.upper_draft))
    total = 0.0
    for r, z1, z2 in walls:
        total += r * special.j1(k * r) * (np.sinh(k * (z2 + DEPTH)) - np.sinh(k * (z1 + DEPTH))) / (k * np.cosh(k * DEPTH))
    return RHO * G * 2 * np.pi * total


def test_froude_krylov_and_long_wave_limit(coarse):
    _, grid, res = coarse
    ds = res.dataset
    fk = np.abs(ds["Froude_Krylov_force"].sel(influenced_dof="Surge").values.ravel())
    for w, f in zip(grid, fk):
        assert f == pytest.approx(froude_krylov_surge(w), rel=0.03), w
    # Long waves: excitation → (ρV + M_a) u̇, i.e. FK × (1 + M_a/(ρV)) (G. I. Taylor).
    w0 = grid[0]
    exc = abs(complex(ds["excitation_force"].sel(influenced_dof="Surge", omega=w0).values.ravel()[0]))
    ma = float(ds["added_mass"].sel(radiating_dof="Surge", influenced_dof="Surge", omega=w0))
    assert exc == pytest.approx(fk[0] * (1 + ma / (RHO * res.mesh_report.volume)), rel=0.05)


def test_against_the_fitted_curves_and_physical_properties(coarse):
    _, grid, res = coarse
    h = bem.hydrodynamics_from_bem(res.dataset)
    # Added mass of the composite body against Section 5.1's M_axx = 1.1e8 kg: the BEM gives
    # 0.8–0.85 of it on these meshes (docs/validation.md), so the stated tolerance is 25 %.
    assert h.added_mass(0.32)[0, 0] == pytest.approx(1.1e8, rel=0.25)
    # The errata's reading of Eq. 5.2a agrees with the BEM within ~6 % at 0.2–0.5 rad/s.
    from semisub.hydro.fitted import surge_excitation_amplitude

    assert abs(h.excitation(0.32)[0]) == pytest.approx(surge_excitation_amplitude(0.32), rel=0.08)
    assert abs(h.excitation(0.5)[0]) == pytest.approx(surge_excitation_amplitude(0.5), rel=0.08)
    # Radiation damping: symmetric (reciprocity, up to discretisation) and non-negative.
    defect = bem.symmetry_defect(res.dataset)
    assert defect["radiation_damping"] < 0.03 and defect["added_mass"] < 0.03
    for w in grid:
        c = h.radiation_damping(w)
        assert np.allclose(c, c.T)
        # non-negative up to the discretisation (at 0.06 rad/s the damping is 1e4 and the
        # surge–pitch block is nearly singular)
        assert np.min(np.linalg.eigvalsh(c)) >= -1e-4 * np.abs(c).max()
        assert np.all(np.diag(c) >= 0)
    k = h.hydrostatic_stiffness
    assert k[2, 2] == pytest.approx(RHO * G * np.pi * 16.0**2, rel=0.02)


def test_mesh_convergence_between_two_resolutions(coarse, tmp_path):
    _, grid, res6 = coarse
    res4 = bem.bem_coefficients(bem.hull_mesh(GEOM, 4.0), grid, water_depth=DEPTH, rho=RHO, g=G,
                                rotation_center=GEOM.center_of_mass, cache_dir=tmp_path)
    a6 = float(res6.dataset["added_mass"].sel(radiating_dof="Surge", influenced_dof="Surge", omega=0.32))
    a4 = float(res4.dataset["added_mass"].sel(radiating_dof="Surge", influenced_dof="Surge", omega=0.32))
    assert abs(a6 - a4) / a4 < 0.05
    e6 = abs(complex(res6.dataset["excitation_force"].sel(influenced_dof="Surge", omega=0.32).values.ravel()[0]))
    e4 = abs(complex(res4.dataset["excitation_force"].sel(influenced_dof="Surge", omega=0.32).values.ravel()[0]))
    assert abs(e6 - e4) / e4 < 0.03


def test_cache_is_used_then_distrusted_when_corrupt(tmp_path, monkeypatch):
    mesh = bem.hull_mesh(GEOM, 10.0)
    grid = np.array([0.3, 0.4])
    kw = dict(water_depth=DEPTH, rho=RHO, g=G, rotation_center=GEOM.center_of_mass, cache_dir=tmp_path)
    first = bem.bem_coefficients(mesh, grid, **kw)
    assert not first.from_cache and first.cache_path.is_file()
    real = bem.solve_bem

    def refuse(*a, **k):
        raise AssertionError("solved again")

    monkeypatch.setattr(bem, "solve_bem", refuse)
    second = bem.bem_coefficients(mesh, grid, **kw)
    assert second.from_cache
    assert np.allclose(second.dataset["added_mass"].values, first.dataset["added_mass"].values)
    first.cache_path.write_bytes(b"garbage")
    monkeypatch.setattr(bem, "solve_bem", real)
    third = bem.bem_coefficients(mesh, grid, **kw)
    assert not third.from_cache
    # A mismatched key (another depth) is a different file; a file with the wrong key is refused.
    assert bem.read_cache(third.cache_path, "not-the-key") is None


def flat_values(mesh):
    verts, faces = bem._faces_of(mesh)
    return verts, faces


def test_bad_meshes_are_refused(tmp_path):
    mesh = bem.hull_mesh(GEOM, 10.0)
    verts, faces = flat_values(mesh)
    below = [i for i, f in enumerate(faces) if verts[f].mean(axis=0)[2] < -20]
    cases = {
        "hole below the waterline": dict(faces_override=[f for i, f in enumerate(faces) if i != below[0]]),
        "inward normals": dict(faces_override=[list(reversed(f)) for f in faces]),
        "above the free surface": dict(vertices_override=verts + np.array([0.0, 0.0, 2.0])),
        # issue 22: every 7th panel reversed kept a positive total volume (29 % short) and was solved
        "oriented against a neighbour": dict(faces_override=[list(reversed(f)) if i % 7 == 0 else list(f)
                                                             for i, f in enumerate(faces)]),
    }
    for needle, kw in cases.items():
        path = bem.write_gdf(mesh, tmp_path / "bad.gdf", **kw)
        with pytest.raises(HydrodynamicsError, match=needle):
            bem.check_immersed_mesh(bem.load_user_mesh(path))
    # Two capped cylinders stacked: the lower one's top disk and the upper one's bottom disk
    # overlap at z = −15 m (the junction must be an annulus).
    import capytaine as cpt

    low = cpt.mesh_vertical_cylinder(length=44, radius=26, center=(0, 0, -37), resolution=(4, 20, 6))
    up = cpt.mesh_vertical_cylinder(length=17, radius=16, center=(0, 0, -6.5), resolution=(3, 20, 4))
    with pytest.raises(HydrodynamicsError, match="overlapping"):
        bem.check_immersed_mesh(low.join_meshes(up).immersed_part())
    good = bem.write_gdf(mesh, tmp_path / "good.gdf")
    assert bem.check_immersed_mesh(bem.load_user_mesh(good)).volume > 0
    with pytest.raises(HydrodynamicsError, match="does not exist"):
        bem.load_user_mesh(tmp_path / "nope.gdf")
    for args in ((0.0, 1.0, 3), (-1.0, 1.0, 3), (0.5, 0.2, 3), (0.1, 1.0, 0)):
        with pytest.raises(HydrodynamicsError, match="bem_frequencies"):
            bem.frequency_grid(*args)


def run(*args):
    return subprocess.run([sys.executable, "-m", "semisub.cli", *args], capture_output=True, text=True)


HYDRO_COMMON = ["--set", "hydrodynamics.bem_panel_size=8.0", "--set", "hydrodynamics.bem_frequencies=[0.25, 0.45, 5]"]


@pytest.fixture(scope="module")
def hydro_run(tmp_path_factory):
    """One `semisub hydro` run on a coarse mesh, shared by the CLI tests below."""
    base = tmp_path_factory.mktemp("hydro_cli")
    common = HYDRO_COMMON + ["--set", f'hydrodynamics.bem_cache_dir="{base / "cache"}"']
    proc = subprocess.run(checked_cli(base / "figures.log") + ["hydro", str(EXAMPLE), "--out", str(base / "h"), *common],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    return base, common


def test_hydro_cli_and_chapter5_pipeline_with_bem(hydro_run, tmp_path):
    base, common = hydro_run
    assert (base / "h" / "hydro.nc").is_file() and (base / "h" / "hydro.md").is_file()
    import xarray as xr

    with xr.open_dataset(base / "h" / "hydro.nc", engine="h5netcdf") as ds:
        for name, var in ds.variables.items():  # issue 16: every variable and coordinate has units
            assert "units" in var.attrs and "long_name" in var.attrs, name
    from ._markdown import table_problems

    assert table_problems((base / "h" / "hydro.md").read_text()) == []
    assert len(list((base / "h" / "figures").glob("*.png"))) == 9
    checked = read_log(base / "figures.log")  # the figure checklist, on every figure written
    assert set(checked) == {p.name for p in (base / "h" / "figures").iterdir()}
    assert {n: p for n, p in checked.items() if p} == {}
    import re

    named = set(re.findall(r"`figures/([^`]+\.png)`", (base / "h" / "hydro.md").read_text()))
    assert named == set(checked)  # the report names every figure written, and only those
    summary = __import__("json").loads((base / "h" / "summary.json").read_text())
    assert summary["mesh"]["lid_faces"] > 0  # the lid is on by default
    proc = run("run", str(EXAMPLE), "--out", str(tmp_path / "r"), "--set", "hydrodynamics.source=bem",
               "--set", "simulation.duration=5", "--no-figures", *common)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "r" / "report.md").is_file()


@pytest.mark.parametrize("override, needle", [
    ("hydrodynamics.bem_frequencies=[0.0, 1.0, 5]", "bem_frequencies"),
    ("hydrodynamics.bem_frequencies=[0.1, 1.0, 0]", "bem_frequencies"),
    ("hydrodynamics.bem_frequencies=[0.5, 0.2, 5]", "bem_frequencies"),
    ('hydrodynamics.bem_mesh_file="/nonexistent/hull.gdf"', "does not exist"),
    ("platform.upper_diameter=60", "upper_diameter"),
])
def test_bad_bem_input_exits_2(override, needle, tmp_path):
    proc = run("hydro", str(EXAMPLE), "--out", str(tmp_path / "h"), "--set", override,
               "--set", f'hydrodynamics.bem_cache_dir="{tmp_path}"')
    assert proc.returncode == 2, proc.stderr
    assert needle in proc.stderr.strip().splitlines()[-1] and "Traceback" not in proc.stderr


def test_bad_mesh_files_exit_2(tmp_path):
    mesh = bem.hull_mesh(GEOM, 10.0)
    verts, faces = flat_values(mesh)
    below = [i for i, f in enumerate(faces) if verts[f].mean(axis=0)[2] < -20]
    bad = {
        "inward normals": dict(faces_override=[list(reversed(f)) for f in faces]),
        "hole below the waterline": dict(faces_override=[f for i, f in enumerate(faces) if i != below[0]]),
        "above the free surface": dict(vertices_override=verts + np.array([0.0, 0.0, 2.0])),
    }
    from typer.testing import CliRunner

    from semisub.cli import app

    for k, (needle, kw) in enumerate(bad.items()):  # in-process: the CLI's own error path, without 4 imports of Capytaine
        path = bem.write_gdf(mesh, tmp_path / f"bad{k}.gdf", **kw)
        res = CliRunner().invoke(app, ["hydro", str(EXAMPLE), "--out", str(tmp_path / "h"), "--set",
                                       f'hydrodynamics.bem_mesh_file="{path}"', "--set", f'hydrodynamics.bem_cache_dir="{tmp_path}"'])
        assert res.exit_code == 2 and needle in res.output, res.output
        assert len(res.output.strip().splitlines()) == 1 and not (tmp_path / "h").exists()
    res = CliRunner().invoke(app, ["modes", str(EXAMPLE), "--set", "hydrodynamics.source=file", "--set",
                                   'hydrodynamics.file="/no/such.nc"'])
    assert res.exit_code == 2 and "does not exist" in res.output


def test_hydro_output_is_readable_as_a_file_source(hydro_run):
    base, common = hydro_run
    nc = base / "h" / "hydro.nc"
    a = run("modes", str(EXAMPLE), "--json", "--set", "hydrodynamics.source=file", "--set", f'hydrodynamics.file="{nc}"')
    b = run("modes", str(EXAMPLE), "--json", "--set", "hydrodynamics.source=bem", *common)
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    import json

    ea, eb = json.loads(a.stdout)["eigenvalues"], json.loads(b.stdout)["eigenvalues"]
    assert np.allclose(ea, eb, rtol=1e-9, atol=1e-12)


def test_haskind_relation_holds_on_the_bem_solution(coarse):
    """B from X (Haskind–Newman, used by the fitted source below its knee) against Capytaine's B."""
    from semisub.hydro.haskind import haskind_damping, wave_number

    _, grid, res = coarse
    h = bem.hydrodynamics_from_bem(res.dataset)
    assert wave_number(0.32, DEPTH, G) == pytest.approx(wavenumber(0.32), rel=1e-10)
    for w in grid[1:]:  # 0.06 rad/s: damping ~1e4, dominated by the discretisation
        b, hb = h.radiation_damping(w), haskind_damping(w, h.excitation(w), DEPTH, RHO, G)
        for i, j in ((0, 0), (4, 4), (0, 4)):
            assert hb[i, j] == pytest.approx(b[i, j], rel=0.05), (w, i, j)


def test_altered_but_finite_cache_fails_its_checksum_and_is_recomputed(tmp_path, caplog):
    """Issue 11.1: surge added mass × 1000 in the cached NetCDF (finite) must not be used."""
    import xarray as xr

    mesh = bem.hull_mesh(GEOM, 10.0)
    grid = np.array([0.3, 0.4])
    kw = dict(water_depth=DEPTH, rho=RHO, g=G, rotation_center=GEOM.center_of_mass, cache_dir=tmp_path)
    first = bem.bem_coefficients(mesh, grid, **kw)
    with xr.open_dataset(first.cache_path, engine="h5netcdf") as ds:
        ds = ds.load()
    ds["added_mass"] = ds["added_mass"] * 1000.0
    ds.to_netcdf(first.cache_path, engine="h5netcdf")
    with caplog.at_level("WARNING", logger="semisub"):
        again = bem.bem_coefficients(mesh, grid, **kw)
    assert not again.from_cache
    assert sum("checksum" in r.getMessage() for r in caplog.records) == 1
    a, b = again.dataset["added_mass"].values, first.dataset["added_mass"].values
    # Capytaine's multithreaded solve repeats only to ~1e-5 relative on this machine (pitch-pitch
    # added mass, measured run to run); the corruption was a factor 1000, so 1e-3 separates them.
    assert np.allclose(a, b, rtol=1e-3, atol=1e-6 * np.abs(b).max())
    assert bem.bem_coefficients(mesh, grid, **kw).from_cache  # the rewritten cache is trusted again


def test_json_stays_parseable_while_a_bem_solve_runs(tmp_path):
    """Issue 11.4: with a cold cache the solve logs (Capytaine's warnings) go to stderr only."""
    import json

    proc = run("modes", str(EXAMPLE), "--json", "--set", "hydrodynamics.source=bem", "--set",
               "hydrodynamics.bem_panel_size=10.0", "--set", "hydrodynamics.bem_frequencies=[0.3, 1.6, 3]",
               "--set", f'hydrodynamics.bem_cache_dir="{tmp_path}"')
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["segment"] == 2


def test_beam_element_counts_are_bounded_like_the_configuration():
    proc = run("beam", str(EXAMPLE), "--elements", "3000")
    assert proc.returncode == 2 and "1..500" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


# --- the lid: irregular frequencies (issue 16) ------------------------------------------------------

LID_GRID = np.array([0.5, 1.0, 1.5, 1.55, 1.6])


@pytest.fixture(scope="module")
def with_and_without_lid():
    """The Table 5.1 hull on 4 m panels: its first irregular frequency falls at ~1.55 rad/s."""
    mesh, lid = bem.hull_mesh(GEOM, 4.0), bem.hull_lid(GEOM, 4.0)
    kw = dict(water_depth=DEPTH, rho=RHO, g=G, rotation_center=GEOM.center_of_mass)
    return bem.solve_bem(mesh, LID_GRID, **kw), bem.solve_bem(mesh, LID_GRID, lid=lid, **kw), lid


def _pitch_damping(ds):
    return ds["radiation_damping"].sel(radiating_dof="Pitch", influenced_dof="Pitch").values.squeeze()


def test_the_lid_removes_the_irregular_frequency(with_and_without_lid):
    plain, lidded, _ = with_and_without_lid
    for b, limit, compare in ((_pitch_damping(plain), 0.2, np.greater), (_pitch_damping(lidded), 0.01, np.less)):
        # the spike: how far 1.55 rad/s lies from the mean of its neighbours 1.5 and 1.6
        kink = abs(b[3] - 0.5 * (b[2] + b[4])) / b[3]
        assert compare(kink, limit), kink


def test_the_lid_changes_nothing_below_the_first_irregular_frequency(with_and_without_lid):
    # Both equations have the same unique solution there; they differ by discretisation only (the
    # lid's own panels), and the difference halves with the panels: surge damping at 1 rad/s 3.3 %
    # on 4 m panels, 1.7 % on 2 m; pitch damping at 0.5 rad/s 2.4 % and 1.3 % (docs/validation.md).
    plain, lidded, _ = with_and_without_lid
    for name in ("added_mass", "radiation_damping"):
        for dof in ("Surge", "Pitch"):
            a = plain[name].sel(radiating_dof=dof, influenced_dof=dof).values.squeeze()[:2]
            b = lidded[name].sel(radiating_dof=dof, influenced_dof=dof).values.squeeze()[:2]
            np.testing.assert_allclose(b, a, rtol=0.04, err_msg=f"{name} {dof}")
    fa = np.abs(plain["excitation_force"].sel(influenced_dof="Pitch").values.squeeze()[:2])
    fb = np.abs(lidded["excitation_force"].sel(influenced_dof="Pitch").values.squeeze()[:2])
    np.testing.assert_allclose(fb, fa, rtol=0.03)


def test_the_lid_covers_the_interior_waterplane_and_keys_the_cache(with_and_without_lid):
    *_, lid = with_and_without_lid
    full = lid.merged()
    r1 = GEOM.upper_diameter / 2

    def polygon(r, n):  # the waterplane the hull's n wedges inscribe in the circle of radius r
        return 0.5 * n * r**2 * np.sin(2 * np.pi / n)

    assert np.allclose(full.vertices[:, 2], 0.0)
    assert full.faces_areas.sum() == pytest.approx(polygon(r1, lid.n), rel=1e-9)
    assert lid.n == bem.hull_mesh(GEOM, 4.0).n and full.faces_areas.sum() == pytest.approx(np.pi * r1**2, rel=0.01)
    mesh, grid = bem.hull_mesh(GEOM, 4.0), np.array([0.5])
    args = (mesh, grid, DEPTH, RHO, G, GEOM.center_of_mass)
    assert bem.cache_key(*args) != bem.cache_key(*args, lid)
    # a column hull and a user's mesh get lids too: one disk per column, Capytaine's for a file
    cols = [bem.Column(0.0, 0.0, 6.5, 20.0), bem.Column(30.0, 0.0, 12.0, 14.0, 24.0, 6.0)]
    areas = bem.columns_lid(cols, 3.0).faces_areas.sum()
    n = [bem.hull_mesh(c.geometry(), 3.0).n for c in cols]
    assert areas == pytest.approx(polygon(3.25, n[0]) + polygon(6.0, n[1]), rel=1e-9)
    # Capytaine's generate_lid keeps the grid squares wholly inside the waterline: 80 % of it here,
    # which removes the 1.55 rad/s spike as well as the full disk does (measured, docs/validation.md)
    user = bem.generated_lid(mesh.merged())
    assert user is not None and 0.7 * np.pi * r1**2 < user.faces_areas.sum() < np.pi * r1**2
    assert np.allclose(user.vertices[user.faces].reshape(-1, 3)[:, 2], 0.0)


def test_a_bem_solve_without_a_progress_bar_is_said(caplog):
    """Issue 27: a cold BEM solve was silent for minutes. Without a progress callback it logs its size
    before the first frequency, an estimate after the second and its progress by quarters."""
    import logging

    import capytaine as cpt

    mesh = cpt.mesh_vertical_cylinder(length=10, radius=5, center=(0, 0, -5), resolution=(2, 8, 3)).immersed_part()
    with caplog.at_level(logging.INFO, logger="semisub"):
        bem.solve_bem(mesh, np.array([0.5, 0.8, 1.1, 1.4]), water_depth=50.0)
    lines = [r.getMessage() for r in caplog.records if r.name == "semisub.hydro.bem"]
    assert lines[0].startswith(f"solving the BEM (Capytaine): {mesh.nb_faces} panels × 4 frequencies")
    assert lines[1].startswith("BEM: about") and lines[-1].startswith("BEM: 4 of 4 frequencies")


def test_hydro_of_another_hull_stands_alone(tmp_path):
    """`semisub hydro` on a hull that is not Table 5.1's (one column) sets no fitted curves beside the
    BEM: no fitted or ratio column in the terminal table, the report or summary.json, and none of the
    Table 5.1 reference numbers (issue 27: OC4 was compared with the Table 5.1 hull's curves)."""
    from typer.testing import CliRunner

    from semisub.cli import app

    cols = 'platform.columns=[{x = 0.0, y = 0.0, upper_diameter = 20.0, upper_draft = 20.0}]'
    args = ["hydro", str(EXAMPLE), "--out", str(tmp_path / "h"), *HYDRO_COMMON, "--set", cols,
            "--set", f'hydrodynamics.bem_cache_dir="{tmp_path / "cache"}"']
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    assert "BEM/fitted" not in res.stdout and "Table 5.1 hull" in res.stdout
    md = (tmp_path / "h" / "hydro.md").read_text()
    assert "fitted 8.24e6" not in md and "105,500" not in md and "| BEM/fitted |" not in md
    assert "describe the Table 5.1 hull, not this one" in md
    summary = __import__("json").loads((tmp_path / "h" / "summary.json").read_text())
    assert summary["mesh"]["table_5_1_hull"] is False
    assert all(r["fitted"] is None and r["ratio"] is None and r["bem"] is not None for r in summary["table"]
               if r["coefficient"].startswith("added mass"))
    from ._markdown import table_problems

    assert table_problems(md) == []


def test_a_mirror_symmetric_column_layout_is_solved_as_its_half():
    """OC4's layout (main and upwind columns on y = 0, the downwind pair at ±y) is kept as a
    ReflectionSymmetricMesh whose whole is exactly the plain mesh's panels; a layout without a
    twin is one plain mesh, and asking it to be symmetric is refused."""
    import capytaine as cpt

    from semisub.errors import HydrodynamicsError
    from semisub.hydro import bem

    oc4 = [bem.Column(0.0, 0.0, 6.5, 20.0), bem.Column(-28.87, 0.0, 12.0, 14.0, 24.0, 6.0),
           bem.Column(14.43, 25.0, 12.0, 14.0, 24.0, 6.0), bem.Column(14.43, -25.0, 12.0, 14.0, 24.0, 6.0)]
    assert bem.xoz_symmetric(oc4)
    sym, plain = bem.columns_mesh(oc4, 8.0), bem.columns_mesh(oc4, 8.0, symmetric=False)
    assert isinstance(sym, cpt.ReflectionSymmetricMesh) and sym.half.nb_faces * 2 == plain.nb_faces
    key = lambda m: np.round(np.sort(np.asarray(m.faces_centers), axis=0), 9)  # noqa: E731
    assert np.array_equal(key(sym.merged()), key(plain))
    assert np.isclose(bem.check_immersed_mesh(sym).volume, bem.check_immersed_mesh(plain).volume, rtol=1e-12)
    lopsided = oc4[:3]
    assert not bem.xoz_symmetric(lopsided) and not isinstance(bem.columns_mesh(lopsided, 8.0), cpt.ReflectionSymmetricMesh)
    with pytest.raises(HydrodynamicsError, match="not symmetric about y = 0"):
        bem.columns_mesh(lopsided, 8.0, symmetric=True)
