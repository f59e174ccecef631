"""`semisub modes` and `semisub spectrum`: acceptance numbers and error exits."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from .conftest import EXAMPLE


def run(*args, check=False):
    proc = subprocess.run([sys.executable, "-m", "semisub.cli", *args], capture_output=True, text=True)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


@pytest.fixture(scope="module")
def modes_json():
    return json.loads(run("modes", str(EXAMPLE), "--json", check=True).stdout)


def test_modes_json_acceptance(modes_json):
    ev = [complex(*p) for p in modes_json["eigenvalues"]]
    assert len(ev) == 20
    # sorted by |im| then re
    keys = [(abs(z.imag), z.real) for z in ev]
    assert keys == sorted(keys)
    assert modes_json["center_frequency"] == pytest.approx(0.32181, rel=3e-4)
    pitch = [z for z in ev if 0.1 < z.imag < 1.0][0]
    assert pitch.imag == pytest.approx(0.2120, rel=0.01)
    assert pitch.real == pytest.approx(-0.0005, abs=1e-4)
    surge = [z for z in ev if z.imag == 0 and z.real < -1e-6][0]
    assert surge.real == pytest.approx(-0.0270, rel=0.03)
    flex = sorted(z.imag for z in ev if z.imag > 1.0)
    assert flex[0] == pytest.approx(2.4084, rel=0.02)
    assert flex[1] == pytest.approx(14.8747, rel=0.02)
    assert modes_json["p12_relative"] < 1e-2 and modes_json["p32_relative"] < 1e-2
    assert modes_json["modes"][2]["class"] == "rigid"


def test_modes_table_output():
    proc = run("modes", str(EXAMPLE), check=True)
    assert "Table 5.2" in proc.stdout and "P12" in proc.stdout and "elastic 8" in proc.stdout


def test_spectrum_json_and_plot(tmp_path):
    png = tmp_path / "spec.png"
    data = json.loads(run("spectrum", str(EXAMPLE), "--json", "--plot", str(png), check=True).stdout)
    assert data["segments"] == 6 and data["edges"][0] == 0.0 and data["edges"][-1] is None
    assert data["center_frequencies"][1] == pytest.approx(0.32181, rel=3e-4)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*"))


@pytest.mark.parametrize("override, needle", [
    ("sea.significant_wave_height=0", "sea.significant_wave_height"),
    ("sea.segments=0", "sea.segments"),
    ("sea.segment=9", "sea.segment"),
    ("superstructure.elements=0", "superstructure.elements"),
    ("superstructure.length=0", "superstructure.length"),
    ("superstructure.youngs_modulus=-1", "superstructure.youngs_modulus"),
    ("superstructure.mass_per_length=0", "superstructure.mass_per_length"),
    ("platform.mass=-1", "platform.mass"),
    ("sea.bogus=1", "sea.bogus"),
    ("bogus.key=1", "bogus.key"),
    ("hydrodynamics.frequency_max=0.3", "outside the fitted hydrodynamic data range"),
])
def test_bad_input_exits_2_with_one_line(override, needle):
    proc = run("modes", str(EXAMPLE), "--set", override)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert "Traceback" not in proc.stderr


def test_missing_config_and_bad_plot_name(tmp_path):
    proc = run("modes", str(tmp_path / "nope.toml"))
    assert proc.returncode == 2 and "does not exist" in proc.stderr
    proc = run("spectrum", str(EXAMPLE), "--plot", str(tmp_path / "x.jpg"))
    assert proc.returncode == 2 and ".png" in proc.stderr


def test_nan_hydrodynamic_data_is_refused(tmp_path):
    import numpy as np

    from semisub.hydro import FittedHydrodynamics, TabulatedHydrodynamics
    from semisub.hydro.tabulated_io import dataset_from_hydrodynamics

    f = FittedHydrodynamics()
    grid = np.linspace(0.31, 0.5, 4)
    tab = TabulatedHydrodynamics(grid, np.array([f.added_mass(w) for w in grid]),
                                 np.array([f.radiation_damping(w) for w in grid]),
                                 np.array([f.excitation(w) for w in grid]), f.hydrostatic_stiffness)
    ds = dataset_from_hydrodynamics(tab)
    ds["radiation_damping"][1, 0, 0] = np.nan
    path = tmp_path / "nan.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    proc = run("modes", str(EXAMPLE), "--set", "hydrodynamics.source=file",
               "--set", f'hydrodynamics.file="{path}"')
    assert proc.returncode == 2 and "NaN" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_printed_mass_matrix_reproduces_the_higher_table_5_2_eigenvalues():
    # Table 5.2's beam eigenvalues 4–8 are up to 45 % from a correct 4-element model but
    # within 9 % of one that keeps Eq. 5.12's printed (4,2) entry −ρh²/140.
    from semisub.reference import TABLE_5_2_OPEN_LOOP

    def diffs(form):
        d = json.loads(run("modes", str(EXAMPLE), "--json", "--set",
                           f"superstructure.mass_matrix={form}", check=True).stdout)
        return [m["relative_difference"] for m in d["modes"]][3:]

    consistent, printed = diffs("consistent"), diffs("dissertation")
    assert max(consistent) > 0.4
    assert max(printed) < 0.09
    assert sum(printed) < 0.5 * sum(consistent)
    # The comparison covers beam modes 4..8 of Table 5.2 (the rows after the three rigid ones).
    assert len(consistent) == len(printed) == len(TABLE_5_2_OPEN_LOOP) - 3 == 8


def test_mass_matrix_not_positive_definite_exits_2(tmp_path):
    import numpy as np

    from semisub.hydro import FittedHydrodynamics, TabulatedHydrodynamics
    from semisub.hydro.tabulated_io import write_hydrodynamics

    f = FittedHydrodynamics()
    grid = np.linspace(0.31, 0.5, 4)
    am = np.array([f.added_mass(w) for w in grid])
    am[:, 0, 0] = -5e8  # a negative surge added mass larger than the platform's mass
    tab = TabulatedHydrodynamics(grid, am, np.array([f.radiation_damping(w) for w in grid]),
                                 np.array([f.excitation(w) for w in grid]), f.hydrostatic_stiffness)
    path = write_hydrodynamics(tab, tmp_path / "neg.nc")
    proc = run("modes", str(EXAMPLE), "--set", "hydrodynamics.source=file", "--set", f'hydrodynamics.file="{path}"')
    assert proc.returncode == 2 and "not positive definite" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


def test_spectrum_plot_and_cache_dir_that_cannot_be_written_are_one_line(tmp_path):
    """Issue 11's traceback items: `spectrum --plot` onto an existing directory, and a BEM cache
    directory that is a file, end in one line and exit 2."""
    target = tmp_path / "plot.png"
    target.mkdir()
    proc = run("spectrum", str(EXAMPLE), "--plot", str(target))
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    cache = tmp_path / "cache"
    cache.write_text("not a folder")
    proc = run("modes", str(EXAMPLE), "--set", "hydrodynamics.source=bem", "--set", "hydrodynamics.bem_panel_size=10.0",
               "--set", "hydrodynamics.bem_frequencies=[0.3, 1.6, 3]", "--set", f'hydrodynamics.bem_cache_dir="{cache}"')
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert "hydrodynamics.bem_cache_dir" in proc.stderr.strip().splitlines()[-1] and "Solving" not in proc.stderr


def test_full_stdout_is_one_line_and_exit_2():
    """Issue 11: `> /dev/full` ends in one line on stderr, not a traceback."""
    import os
    import subprocess
    import sys

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full here")
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "semisub.cli", "modes", str(EXAMPLE), "--json"],
                              stdout=full, stderr=subprocess.PIPE, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "No space left" in proc.stderr
