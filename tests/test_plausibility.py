"""Physical plausibility, cost and folders (issue 22): refused or said before any solve, each with the
number that decides it.  Each case here was silently solved, silently wrong or a traceback before.

References: Euler's cantilever buckling load π²EI/(4L²) for the critical load factor; DNV-RP-C205
§3.5.5.4 for the steepness limit; the rest are refusals whose wording is the contract.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from semisub.config import load_config
from semisub.errors import ConfigError, HydrodynamicsError, ModelError, OutputError

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "chapter5.toml"


def cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "semisub.cli", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=600)


def one_line_exit_2(proc, needle):
    assert proc.returncode == 2, proc.stderr
    assert needle in proc.stderr and len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr, \
        proc.stderr


# ---------------------------------------------------------------- structure

TOWER = ["superstructure.gravity=true", "superstructure.second_moment_of_area=0.01", "superstructure.youngs_modulus=2e11",
         "superstructure.length=50", "superstructure.mass_per_length=1e-3", "superstructure.elements=10"]


@pytest.mark.parametrize("tip", [1.0e5, 4.0e5])
def test_critical_load_factor_is_eulers_cantilever(tip):
    from semisub.pipeline import build_beam, critical_load_factor

    cfg = load_config(None, TOWER + [f"superstructure.tip_mass={tip}"])
    euler = np.pi**2 * 2e11 * 0.01 / (4 * 50.0**2) / (tip * 9.81)
    assert critical_load_factor(cfg, build_beam(cfg)) == pytest.approx(euler, rel=1e-5)


def test_a_buckled_tower_is_refused_with_its_critical_load():
    """Was: "0.00000 Hz", exit 0."""
    from semisub.plant import segment_model

    with pytest.raises(ModelError, match="buckles under its weight: the critical load is 0.201 × the applied") as info:
        segment_model(load_config(EXAMPLE, TOWER + ["superstructure.tip_mass=1e6"]))
    assert "most of the load is superstructure.tip_mass" in str(info.value)


def test_a_tower_buckled_by_its_mass_dampers_names_them_not_the_tip_body():
    """Issue 38, case 8: the key that causes it, not a neighbouring one."""
    from semisub.plant import segment_model

    with pytest.raises(ModelError) as info:
        segment_model(load_config(EXAMPLE, TOWER + ["superstructure.tip_mass=1e3", "superstructure.mass_dampers=[{mass = "
                                                    "1e6, frequency = 0.3, damping_ratio = 0.1}]"]))
    msg = str(info.value)
    assert "buckles under its weight" in msg and "most of the load is superstructure.mass_dampers" in msg, msg


def test_a_rotor_whose_blades_reach_the_water_is_refused_naming_its_diameter():
    """Issue 38, case 8: a 300 m rotor on a hub 90 m above the water."""
    from pathlib import Path

    from semisub.pipeline import build_beam, build_wind

    op = Path(__file__).resolve().parents[1] / "examples" / "floating_wind_operating.toml"
    cfg = load_config(op, ["wind.rotor_diameter=300"])
    with pytest.raises(ConfigError) as info:
        build_wind(cfg, build_beam(cfg))
    msg = str(info.value)
    assert msg.startswith("wind.rotor_diameter = 300 is not allowed") and "at most 180 m" in msg, msg


def test_a_statically_unstable_platform_is_named_not_the_observer():
    proc = cli("design", str(EXAMPLE), "--set", "platform.center_of_mass=[0, 0, 60]")
    one_line_exit_2(proc, "the platform is statically unstable")
    assert "restoring matrix has the eigenvalue" in proc.stderr


# ---------------------------------------------------------------- configuration

@pytest.mark.parametrize("override, needle", [
    ("platform.mooring_stiffness=[1e5, 1e5, 0, 0, 0, -1e8]", "not positive semi-definite (its yaw diagonal entry is -1e+08)"),
    ("platform.mooring_stiffness=[[1e5,0,0,0,5e4,0],[0,1e5,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,1e6,0],"
     "[0,0,0,0,0,1e6]]", "not symmetric (surge–pitch = 50000"),
    ('platform.columns=[{upper_diameter = 6.5, upper_draft = 20, lower_diameter = 24}]', "without lower_height"),
    ('hydrodynamics.file="x.nc"', "hydrodynamics.file is not allowed with hydrodynamics.source = 'fitted'"),
    ("hydrodynamics.wamit_length=2", "hydrodynamics.wamit_length is not allowed"),
    ("sweep.seeds=[]", "sweep.seeds = [] is not allowed"),
    ("evaluation.strategies=[\"lqg\", \"lqg\"]", "lists an entry twice"),
    ("evaluation.strategies=[\"whole_sea_fixed\"]", "evaluation.strategies[1] = 'whole_sea_fixed' is not allowed"),
    ("sweep.seeds=[-1]", "sweep.seeds contains -1"),
    ("sweep.time_domain_duration=1e6", "at most 2e+06"),
    ("sweep.time_domain_duration=0.01", "at least 10 samples"),
])
def test_implausible_configuration_is_refused_at_load(override, needle):
    with pytest.raises(ConfigError) as err:
        load_config(EXAMPLE, [override])
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_a_symmetric_positive_mooring_is_accepted():
    load_config(EXAMPLE, ["platform.mooring_stiffness=[[1e5,0,0,0,5e4,0],[0,1e5,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0],"
                          "[5e4,0,0,0,1e6,0],[0,0,0,0,0,1e6]]"])


def test_relative_paths_in_a_configuration_file_are_relative_to_it(tmp_path):
    folder = tmp_path / "site"
    folder.mkdir()
    (folder / "scatter.csv").write_text("hs,tp,probability\n2,8,1\n")
    toml = folder / "site.toml"
    toml.write_text('[sweep]\nscatter_file = "scatter.csv"\n')
    cfg = load_config(toml)
    assert Path(cfg.sweep.scatter_file) == folder / "scatter.csv"
    assert Path(load_config(toml, ['sweep.scatter_file="other.csv"']).sweep.scatter_file) == Path("other.csv")


def test_a_sea_steeper_than_breaking_is_said(caplog):
    import logging

    from semisub.plant import Plant
    from semisub.pipeline import steepness_limit

    assert steepness_limit(6.0) == pytest.approx(1 / 15) and steepness_limit(20.0) == pytest.approx(1 / 25)
    assert steepness_limit(11.5) == pytest.approx(0.5 * (1 / 15 + 1 / 25))
    with caplog.at_level(logging.WARNING):
        Plant(load_config(None, ['sea.spectrum="jonswap"', "sea.peak_period=4", "sea.significant_wave_height=12"]))
    assert "steeper than waves can be" in caplog.text and "1/2.08" in caplog.text
    caplog.clear()
    with caplog.at_level(logging.WARNING):  # a calmer sea is not said
        Plant(load_config(None, ['sea.spectrum="jonswap"', "sea.peak_period=10", "sea.significant_wave_height=4"]))
    assert "steeper" not in caplog.text


def test_a_site_with_steep_sea_states_is_said_in_one_line(caplog):
    """Hs 12 m at Tp 4 s and 5 s are beyond the limit (S_p = 1/2.08, 1/3.25 > 1/15); Hs 1 m at any of the
    periods and Hs 12 m at Tp 20 s (1/52 < 1/25) are not: one warning for the site, naming the two."""
    import logging

    from semisub.sweep import _check_states, scatter_diagram

    cfg = load_config(EXAMPLE, ["sweep.hs=[1, 12]", "sweep.tp=[4, 5, 20]",
                                "sweep.probability=[[0.2, 0.2, 0.2], [0.1, 0.1, 0.2]]"])
    with caplog.at_level(logging.WARNING):
        try:
            _check_states(cfg, scatter_diagram(cfg))
        except ConfigError:
            pass  # a segment outside the data at Tp 4 s is another matter; the steepness line comes first
    lines = [r.getMessage() for r in caplog.records if "steeper" in r.getMessage()]
    assert len(lines) == 1, lines
    assert lines[0].startswith("2 of 6 sea states") and "Hs 12 m / Tp 4 s (1/2.08" in lines[0]
    assert "Tp 5 s (1/3.25" in lines[0] and "Hs 1 m" not in lines[0]
    assert "Tp 20 s" not in lines[0]


# ---------------------------------------------------------------- hull and BEM cost

def test_a_hull_reaching_the_seabed_is_refused_before_the_solve():
    pytest.importorskip("capytaine")
    from semisub.pipeline import build_bem

    cfg = load_config(EXAMPLE, ['hydrodynamics.source="bem"', "hydrodynamics.water_depth=50",
                                "hydrodynamics.bem_panel_size=10"])  # the Table 5.1 hull's draft is 59 m
    with pytest.raises(ConfigError, match="draft is 59 m, so it would reach the seabed"):
        build_bem(cfg.hydrodynamics, cfg.platform)


def test_a_bem_that_cannot_fit_in_memory_is_refused_before_the_mesh():
    pytest.importorskip("capytaine")
    from semisub.pipeline import build_bem

    cfg = load_config(EXAMPLE, ['hydrodynamics.source="bem"', "hydrodynamics.bem_panel_size=0.5"])
    with pytest.raises(HydrodynamicsError, match=r"hydrodynamics.bem_panel_size gives \d+ panels .* GiB"):
        build_bem(cfg.hydrodynamics, cfg.platform)


def test_an_unwritable_bem_cache_warns_and_keeps_the_result(tmp_path, caplog):
    pytest.importorskip("capytaine")
    import logging

    import capytaine as cpt

    from semisub.hydro import bem

    mesh = cpt.mesh_vertical_cylinder(length=10.0, radius=4.0, center=(0, 0, -5.0), resolution=(2, 8, 4)).immersed_part()
    with caplog.at_level(logging.WARNING):
        res = bem.bem_coefficients(mesh, np.array([0.8]), water_depth=50.0, rho=1025.0, g=9.81,
                                   rotation_center=(0, 0, 0), cache_dir=Path("/proc/semisub-cache"))
    assert "not writable" in caplog.text and res is not None and res.cache_path is None
    assert np.all(np.isfinite(res.dataset["added_mass"].values))


# ---------------------------------------------------------------- folders

def test_a_sweep_folder_is_not_replaced_by_another_command(tmp_path):
    out = tmp_path / "site"
    (out / "cases").mkdir(parents=True)
    (out / ".semisub").write_text("written by semisub sweep; cases/ is reused by the next run\n")
    (out / "cases" / "abc.json").write_text("{}")
    from semisub.fileio import check_output_folder

    for cmd in ("run", "hydro", "evaluate", "export"):
        with pytest.raises(OutputError, match="a `semisub sweep` folder"):
            check_output_folder(out, cmd)
    one_line_exit_2(cli("export", str(EXAMPLE), "--out", str(out)), "a `semisub sweep` folder")  # the CLI's contract
    assert (out / "cases" / "abc.json").is_file()


def test_sweep_does_not_write_into_a_run_folder(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / ".semisub").write_text("written by semisub run; the next `semisub run` into it replaces this folder\n")
    (out / "report.md").write_text("the run's report")
    one_line_exit_2(cli("sweep", str(ROOT / "examples" / "site.toml"), "--out", str(out)), "`semisub run`")
    assert (out / "report.md").read_text() == "the run's report"


def test_a_second_writer_of_one_folder_is_refused(tmp_path):
    from semisub.fileio import check_output_folder, release_output

    out = tmp_path / "busy"
    check_output_folder(out, "run")  # this process holds the folder
    try:
        proc = cli("run", str(EXAMPLE), "--out", str(out), "--set", "simulation.duration=5")
        one_line_exit_2(proc, "another semisub process")
    finally:
        release_output(out)
    assert not (tmp_path / ".busy.lock").exists()


def test_a_full_disk_is_one_line_before_the_write(tmp_path, monkeypatch):
    import shutil

    import xarray as xr

    from semisub import fileio

    usage = shutil.disk_usage(tmp_path)
    monkeypatch.setattr(fileio.shutil, "disk_usage", lambda _p: usage._replace(free=1000))
    ds = xr.Dataset({"x": ("t", np.zeros(1000))})
    with pytest.raises(OutputError, match="needs about 7.81 KiB and semisub keeps 16 MiB free beside it, but only "
                                          "1000 B are free"):  # issue 38: was "0.0 MiB and 0.0 MiB"
        fileio.write_netcdf_atomic(ds, tmp_path / "a.nc")
    with pytest.raises(OutputError, match="needs about 4 B .* only 1000 B are free"):
        fileio.write_text_atomic(tmp_path / "a.md", "text")
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- sweep cost

@pytest.mark.parametrize("address, needle", [
    ("http://127.0.0.1:8787", "http:// is the dashboard's address"),
    ("garbage", "is not allowed"),
    ("tcp://host:99999", "is not allowed"),
])
def test_a_scheduler_address_that_cannot_be_dasks_is_refused_first(address, needle):
    from semisub.sweep import check_scheduler_address

    with pytest.raises(ConfigError, match=needle):
        check_scheduler_address(address)
    check_scheduler_address("tcp://127.0.0.1:8786")
    check_scheduler_address("10.0.0.5:8786")


def test_a_non_dask_server_is_one_line(tmp_path):
    """A server that answers something else (was a traceback asking for a 3 EiB allocation)."""
    import socket
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(4)
    port = srv.getsockname()[1]

    def answer():
        for _ in range(4):
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            conn.sendall(b"HTTP/1.1 200 OK\r\n" + b"\xff" * 64)
            conn.close()
    threading.Thread(target=answer, daemon=True).start()
    try:
        proc = cli("sweep", str(ROOT / "examples" / "site.toml"), "--out", str(tmp_path / "o"),
                   "--scheduler", f"tcp://127.0.0.1:{port}", "--set", "sweep.scheduler_timeout=2",
                   "--set", "hydrodynamics.bem_panel_size=8")
    finally:
        srv.close()
    assert proc.returncode == 2 and "--scheduler" in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_a_folder_where_a_file_belongs_is_named_as_itself(tmp_path):
    """Issue 38 (unclear): a folder in place of a sweep's case file was named by the hidden temporary
    beside it; the write is refused naming the path it meant, and nothing is left behind."""
    from semisub import fileio

    (tmp_path / "case.json").mkdir()
    with pytest.raises(OutputError) as info:
        fileio.write_json_atomic(tmp_path / "case.json", {"a": 1})
    msg = str(info.value)
    assert msg.startswith(f"{str(tmp_path / 'case.json')!r} cannot be written: a folder is there") and ".part" not in msg
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.json"]


def test_a_mesh_path_that_is_a_folder_or_read_by_nothing_is_refused_at_load(tmp_path):
    """Issue 38 (unclear): a folder given as the mesh "did not exist"; a mesh under a source that reads
    none, with the comparison off, was ignored without a word."""
    (tmp_path / "hull").mkdir()
    (tmp_path / "hull.stl").write_text("solid x\nendsolid x\n")
    with pytest.raises(ConfigError, match="hydrodynamics.bem_mesh_file = .* is a folder: give the hull's mesh file"):
        load_config(EXAMPLE, [f'hydrodynamics.bem_mesh_file="{tmp_path / "hull"}"', 'hydrodynamics.source="bem"'])
    with pytest.raises(ConfigError, match="nothing reads the mesh"):
        load_config(EXAMPLE, [f'hydrodynamics.bem_mesh_file="{tmp_path / "hull.stl"}"',
                              'hydrodynamics.bem_comparison="off"'])


@pytest.mark.parametrize("sets, words", [
    (["sweep.hs=[2.0, 3.0]", "sweep.tp=[8.0]", "sweep.probability=[[-0.5], [1.5]]"],
     "sweep.probability row 1, column 1 (Hs 2 m, Tp 8 s) = -0.5 is not allowed"),
    (["sweep.hs=[2.0, 2.0]", "sweep.tp=[8.0]", "sweep.probability=[[0.5], [0.5]]"],
     "sweep.hs lists 2 twice (entries 1 and 2)"),
])
def test_a_bad_scatter_bin_is_named_with_its_value_and_bin(sets, words):
    """Issue 38 (unclear): a negative probability and a repeated Hs were refused without the value or the bin."""
    from semisub.sweep import plan

    site = Path(__file__).resolve().parents[1] / "examples" / "site.toml"
    with pytest.raises(ConfigError) as info:
        plan(load_config(site, sets))
    assert words in str(info.value), str(info.value)


@pytest.mark.parametrize("config, sets, words", [
    ("chapter5.toml", ["control.thrusters=[{position=[0.0,0.0,-20.0]},{position=[0.0,0.0,20.0], rate_limit=nan}]"],
     "control.thrusters[2].rate_limit = nan is not allowed"),
    ("chapter5.toml", ['control.thrusters=[{position=[0.0,0.0,-20.0], direction="yaw"}]'],
     "control.thrusters[1].direction = 'yaw' is not allowed: input should be 'surge', 'sway' or 'heave'"),
    ("chapter5.toml", ["platform.mooring_stiffness=1e5"], "platform.mooring_stiffness = 100000.0 is not allowed: give six"),
    ("nrel5mw_tower.toml", ["superstructure.sections=[{z=0.0, diameter=6.0, thickness=3.1},{z=87.6, diameter=3.87, "
                            "thickness=0.02}]"], "superstructure.sections[1].thickness = 3.1 is not allowed with diameter"),
    ("chapter5.toml", ["superstructure.mass_dampers=[{mass=1e4, frequency=0.3}, {mass=1e4, frequency=0.3, stiffness=1e5}]"],
     "superstructure.mass_dampers[2].frequency / stiffness: give exactly one"),
])
def test_hostile_round_keys_are_named_as_set_takes_them(config, sets, words):
    """Issue 38's own hostile round: a thruster's key without its index, pydantic's union tags in a
    key (``direction.literal[…]``, ``mooring_stiffness.tuple[…]``), a tube's wall and a damper's
    exclusive keys without the entry."""
    with pytest.raises(ConfigError) as info:
        load_config(ROOT / "examples" / config, sets)
    msg = str(info.value)
    assert msg.startswith(words) and "\n" not in msg, msg


def test_hostile_round_a_hub_under_water_names_the_key_that_put_it_there(tmp_path):
    """A negative superstructure.mount_height put the hub under water and wind.hub_above_top (2.4, the
    default-valued one) was blamed; a folder as the WAMIT files and a reader's words mapped to the
    wrong key ("Unknown hydrodynamics.file format")."""
    from semisub.pipeline import build_beam, build_wind

    op = ROOT / "examples" / "floating_wind_operating.toml"
    cfg = load_config(op, ["superstructure.mount_height=-100.0"])
    with pytest.raises(ConfigError) as info:
        build_wind(cfg, build_beam(cfg))
    assert str(info.value).startswith("superstructure.mount_height = -100 puts the hub at z = -20 m"), str(info.value)
    (tmp_path / "hull").mkdir()
    with pytest.raises(ConfigError, match="hydrodynamics.file = .* is a folder: give the WAMIT files' path"):
        load_config(EXAMPLE, ['hydrodynamics.source="wamit"', f'hydrodynamics.file="{tmp_path / "hull"}"'])
    from semisub.errors import HydrodynamicsError, keyed

    with pytest.raises(HydrodynamicsError) as info:
        with keyed(mesh_file="hydrodynamics.bem_mesh_file", file="hydrodynamics.file"):
            raise HydrodynamicsError("mesh_file = 'x.dat' cannot be read: Unknown file format 'dat'")
    assert str(info.value) == "hydrodynamics.bem_mesh_file = 'x.dat' cannot be read: Unknown file format 'dat'"


def test_a_mooring_coupling_to_a_dof_the_model_holds_fixed_is_said(caplog):
    """Hostile round: a surge–heave coupling on the Chapter 5 model (heave not kept) was dropped
    without a word; the entries wholly on held DOFs (the examples' sway, roll, yaw) are the
    constraint's and need none."""
    import logging

    from semisub.pipeline import build_platform

    k = "[[1e5,0,9e4,0,0,0],[0,0,0,0,0,0],[9e4,0,1e5,0,0,0],[0,0,0,0,0,0],[0,0,0,0,1e8,0],[0,0,0,0,0,0]]"
    with caplog.at_level(logging.WARNING):
        build_platform(load_config(EXAMPLE, [f"platform.mooring_stiffness={k}"]))
    assert "couples surge–heave to DOFs platform.dofs ['surge', 'pitch'] does not keep" in caplog.text
    caplog.clear()
    with caplog.at_level(logging.WARNING):
        build_platform(load_config(ROOT / "examples" / "floating_wind.toml"))
    assert "couples" not in caplog.text
