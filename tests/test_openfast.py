"""`semisub import-openfast` (issue 26): an OpenFAST deck of the OC4 DeepCwind + NREL 5-MW written
by openfast-io's own writer (``tests/data/oc4_openfast``, made by its ``make_deck.py`` from the
public data of ``examples/floating_wind.toml``; WAMIT files by Capytaine) imports to a
configuration with the hand-written example's frequencies, round-trips through openfast-io, and
damaged decks are refused in one line naming the file and parameter."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("openfast_io")
pytest.importorskip("moorpy")

from semisub.config import resolve_paths, config_from_dict, load_config  # noqa: E402
from semisub.errors import ConfigError  # noqa: E402
from semisub.openfast import DeckError, import_openfast, write_config  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "tests" / "data" / "oc4_openfast"
FST = "oc4semi.fst"
EXAMPLE = ROOT / "examples" / "floating_wind.toml"


@pytest.fixture
def deck(tmp_path) -> Path:
    """A copy of the deck to damage."""
    dest = tmp_path / "deck"
    shutil.copytree(DECK, dest, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    return dest


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    out = tmp_path_factory.mktemp("imported") / "oc4.toml"
    imp = write_config(DECK / FST, out)
    return imp, out


def _v4_modules() -> dict:
    """openfast-io 4.1's FAST_reader and FAST_writer, as semisub loads them beside the installed 5.0."""
    from semisub.openfast import V4_SIDE, side_v4_modules

    return side_v4_modules(str(Path(sys.prefix) / V4_SIDE))[0]


def _edit(path: Path, name: str, value: str) -> None:
    """Replace the value on the line naming ``name``."""
    lines = path.read_text().splitlines()
    for k, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1] == name:
            lines[k] = line.replace(parts[0], value, 1)
            break
    else:
        raise AssertionError(f"{name} not in {path}")
    path.write_text("\n".join(lines) + "\n")


def _example_on_the_decks_wamit_files():
    """examples/floating_wind.toml with the deck's WAMIT files in place of its BEM solve."""
    data = tomllib.loads(EXAMPLE.read_text())
    h = data["hydrodynamics"]
    for key in ("bem_panel_size", "bem_frequencies"):
        h.pop(key, None)
    h.update(source="wamit", file=str(DECK / "HydroData" / "oc4semi"), wamit_length=1.0)
    return config_from_dict(resolve_paths(data, EXAMPLE.parent))


def _frequencies(cfg) -> dict[str, float]:
    from semisub.plant import Plant
    from semisub.strategies import resonant_frequency

    plant = Plant(cfg)
    out = {}
    for label, guess in (("heave", 0.36), ("surge", 0.055), ("pitch", 0.25), ("elastic 1", 2.7)):
        m, _ = resonant_frequency(lambda w: plant.model(omega=w), guess, 0.05, 3.0, label=label)
        out[label] = abs(m.basis.find(label).eigenvalue) / (2 * np.pi)
    return out


def test_the_imported_deck_has_the_hand_written_examples_frequencies(imported):
    """The issue's check: the rigid-body and first tower frequencies of the imported configuration
    and of the hand-written example (on the same WAMIT files) within 1 %: the platform, tower, tip
    body and mooring are the example's, read from ElastoDyn, the tower and blade files and
    MoorDyn (through MoorPy)."""
    _, out = imported
    got = _frequencies(load_config(out))
    ref = _frequencies(_example_on_the_decks_wamit_files())
    for label in ref:
        assert got[label] == pytest.approx(ref[label], rel=0.01), label


def test_every_imported_number_names_its_source_and_is_the_decks(imported):
    """The values against the deck's own numbers (independent: the public data the deck was written
    from): platform mass and inertias, the tower's stations (EI and m of the 6.5 → 3.87 m tube), the
    blade mass ElastoDyn integrates (17,537 kg at AdjBlMs 1.04536 over 17 nodes; TP-500-38060's
    17,740 kg is AdjBlMs 1.057344's), MoorPy's surge stiffness (70.1 kN/m, examples/oc4_mooring.py),
    the members (16, the heave plates' axial C_D 9.6 on their bottom ends); each has a comment."""
    imp, out = imported
    text = out.read_text()
    p, s = imp.values["platform"], imp.values["superstructure"]
    assert p["mass"] == 1.3473e7 and p["pitch_inertia"] == 6.827e9 and p["center_of_mass"] == [0.0, 0.0, -13.46]
    assert p["dofs"] == ["surge", "heave", "pitch"] and p["includes_superstructure"] is False
    assert np.isclose(p["mooring_stiffness"][0][0], 70133.7, rtol=2e-3)
    assert s["mount_height"] == 10.0 and np.isclose(s["length"], 77.6) and s["damping_ratio"] == 0.01
    d, t = 6.5, 0.027
    assert np.isclose(s["sections"][0]["bending_stiffness"], 2.1e11 * np.pi / 64 * (d**4 - (d - 2 * t) ** 4), rtol=1e-9)
    assert np.isclose(s["sections"][0]["mass_per_length"], 8500 * np.pi / 4 * (d**2 - (d - 2 * t) ** 2), rtol=1e-9)
    tower = np.trapezoid([x["mass_per_length"] for x in s["sections"]], [x["z"] for x in s["sections"]])
    assert tower == pytest.approx(249_718, rel=1e-3)  # TP-5000-60601's floating tower mass
    # the deck at rest: the WAMIT hull's ρgV₀ and the strip-theory pontoons' and braces' buoyancy
    # against the weights and MoorPy's lines balance within 0.05 % (the OC4 definition's balance of
    # 13,917 m³ with its masses and pretension)
    note = next(x for x in imp.notes if "unbalanced" in x)
    assert abs(float(note.split("unbalanced (")[1].split("%")[0])) < 0.05
    blades = s["tip_mass"] - 56780.0 - 240000.0
    assert blades / 3 == pytest.approx(17537.0, rel=1e-3)
    members = p["members"]
    ex = tomllib.loads(EXAMPLE.read_text())["platform"]["members"]
    assert len(members) == len(ex) == 16
    for m, e in zip(members, ex):
        assert m["end_a"] == pytest.approx(e["end_a"]) and m["end_b"] == pytest.approx(e["end_b"])
        assert m["drag_coefficient"] == e["drag_coefficient"] and m["diameter"] == e["diameter"]
        assert m["end_drag_coefficients"] == list(e.get("end_drag_coefficients", [0.0, 0.0]))
        assert m["potential_flow"] == e.get("potential_flow", False)
    for key in ("mass = 13473000.0  # oc4semi_ElastoDyn.dat: PtfmMass (line", "# oc4semi_HydroDyn.dat: PotFile",
                "# oc4semi_MoorDyn.dat: the lines linearised by MoorPy", "# oc4semi_ElastoDyn_tower.dat: TwrFADmp(1) / 100"):
        assert key in text, key
    assert not any("CompAero" in x for x in imp.left_out)  # the aerodynamics are the [wind] now
    assert any("CompServo = 1" in x and "rotor performance table" in x for x in imp.left_out)
    assert any("PtfmYDOF = True" in x for x in imp.left_out)
    assert all(f"#   - {x}" in text for x in imp.left_out)
    # a starting design on the modes the model has (surge has the mooring's restoring), said to be semisub's
    # the design segment: nearest the spectral peak 2π/Tp among the centres the WAMIT data cover
    from semisub.pipeline import build_partition, build_spectrum

    sea = load_config(out).sea
    assert sea.significant_wave_height == 6.0 and sea.peak_period == 10.0 and sea.peak_enhancement == 2.87
    centres = build_partition(sea, build_spectrum(sea)).centres
    covered = [k for k in range(1, 7) if 0.05 <= centres[k - 1] <= 3.0]
    assert sea.segment == min(covered, key=lambda k: abs(centres[k - 1] - 2 * np.pi / 10.0))
    modes = imp.values["control"]["modes"]
    assert [m["mode"] for m in modes] == ["surge", "heave", "pitch", "elastic 1"]
    assert "semisub's starting design, not the deck's" in text
    # each shift is 5 % of the mode's natural frequency in the design model (semisub modes), its observer 3 × that
    from semisub.plant import segment_model

    model = segment_model(load_config(out))
    for m, t in zip(modes, imp.values["observer"]["targets"]):
        w = abs(model.basis.find(m["mode"]).eigenvalue)
        assert m["real_part_shift"] == pytest.approx(-0.05 * w, rel=1e-9) and t["shift"][0] == pytest.approx(3 * m["real_part_shift"])


def test_the_deck_round_trips_through_openfast_io(deck, tmp_path):
    """Read by openfast-io, written back by its writer, imported again: every value semisub uses is
    the same (the reader, the writer and the import agree), a preload (AddF0) and an offset centre
    of buoyancy (PtfmCOBxt) included."""
    v4 = _v4_modules()  # the deck is v4: openfast-io 4.1's reader and writer
    InputReader_OpenFAST, InputWriter_OpenFAST = v4["FAST_reader"].InputReader_OpenFAST, v4["FAST_writer"].InputWriter_OpenFAST

    _set_add_f0(deck, [1.0e5, 0.0, -3.0e5, 0.0, 4.0e6, 0.0])
    _edit(deck / "oc4semi_HydroDyn.dat", "PtfmCOBxt", "0.25")
    first = import_openfast(deck / FST, tmp_path / "first.toml")
    assert first.values["platform"]["static_load"][0] > 0.99e5
    r = InputReader_OpenFAST()
    r.FAST_InputFile, r.FAST_directory = FST, str(deck)
    r.read_MainInput()
    r.read_ElastoDyn(str(deck / r.fst_vt["Fst"]["EDFile"]))
    r.read_ElastoDynTower(str(deck / r.fst_vt["ElastoDyn"]["TwrFile"]))
    r.read_ElastoDynBlade(str(deck / r.fst_vt["ElastoDyn"]["BldFile1"]))
    r.read_SeaState(str(deck / r.fst_vt["Fst"]["SeaStFile"]))
    r.read_HydroDyn(str(deck / r.fst_vt["Fst"]["HydroFile"]))
    r.read_MoorDyn(str(deck / r.fst_vt["Fst"]["MooringFile"]))
    r.read_InflowWind()
    r.read_ServoDyn()
    vt = r.fst_vt
    vt["ElastoDynBlade"] = vt["ElastoDynBlade"][0] if isinstance(vt["ElastoDynBlade"], list) else vt["ElastoDynBlade"]
    vt["HydroDyn"]["PotFile"] = ["HydroData/oc4semi"]
    w = InputWriter_OpenFAST()
    again = tmp_path / "again"
    again.mkdir()
    shutil.copytree(deck / "HydroData", again / "HydroData")
    for name in ("oc4semi_DISCON.IN", "Cp_Ct_Cq.NREL5MW.txt"):  # the controller's files (not openfast-io's)
        shutil.copyfile(deck / name, again / name)
    vt["ServoDyn"]["DLL_InFile"] = "oc4semi_DISCON.IN"
    w.fst_vt, w.FAST_runDirectory, w.FAST_namingOut = vt, str(again), "rt"
    for k in (1, 2, 3):
        vt["ElastoDyn"][f"BldFile{k}"] = "rt_ElastoDyn_blade.dat"
    for step in (w.write_ElastoDynBlade, w.write_ElastoDynTower, w.write_ElastoDyn, w.write_SeaState,
                 w.write_HydroDyn, w.write_MoorDyn, w.write_InflowWind, w.write_ServoDyn, w.write_MainInput):
        step()
    second = import_openfast(again / "rt.fst", tmp_path / "rt.toml")
    a, b = dict(first.values), dict(second.values)
    a["hydrodynamics"] = {k: v for k, v in a["hydrodynamics"].items() if k != "file"}
    b["hydrodynamics"] = {k: v for k, v in b["hydrodynamics"].items() if k != "file"}
    for v in (a, b):  # the controller input's path: each deck's own copy
        v["rotor"] = {**v["rotor"], "controller": Path(v["rotor"]["controller"]).name}
    assert a == b


def _refused(fst: Path, tmp_path: Path, *needles: str) -> str:
    with pytest.raises(ConfigError) as err:
        write_config(fst, tmp_path / "out.toml")
    msg = str(err.value)
    assert "\n" not in msg and all(n in msg for n in needles), msg
    assert not (tmp_path / "out.toml").exists()  # nothing written
    return msg


def test_a_missing_referenced_file_is_refused_naming_the_parameter(deck, tmp_path):
    (deck / "oc4semi_ElastoDyn_tower.dat").unlink()
    _refused(deck / FST, tmp_path, "TwrFile", "oc4semi_ElastoDyn_tower.dat", "does not exist")
    (deck / "HydroData" / "oc4semi.3").unlink()
    shutil.copy(DECK / "oc4semi_ElastoDyn_tower.dat", deck)
    _refused(deck / FST, tmp_path, "PotFile", "oc4semi.3", "does not exist")
    _refused(deck / "nothing.fst", tmp_path, "nothing.fst")


def test_unsupported_options_are_refused_naming_the_parameter(deck, tmp_path):
    hd = deck / "oc4semi_HydroDyn.dat"
    _edit(hd, "PotMod", "2")
    _refused(deck / FST, tmp_path, "PotMod = 2", "PotMod = 1")
    _edit(hd, "PotMod", "1")
    _edit(deck / FST, "CompMooring", "4")
    _refused(deck / FST, tmp_path, "CompMooring = 4", "MoorDyn (3) and MAP++ (1)")
    _edit(deck / FST, "CompMooring", "1")  # MAP++ named, but the file is MoorDyn's
    _refused(deck / FST, tmp_path, "oc4semi_MoorDyn.dat")
    _edit(deck / FST, "CompMooring", "3")
    _edit(deck / "oc4semi_SeaState.dat", "WtrDens", "1000.0")
    _refused(deck / FST, tmp_path, "WtrDens", "differs")


@pytest.mark.parametrize("key, needle", [
    ("PitchDOF", "an ElastoDyn file of OpenFAST v5's layout (a PitchDOF line) in an OpenFAST v4 deck"),
    ("ZzzDOF", ""),  # a line of no version: the name check
])
def test_a_deck_of_another_layout_is_refused_not_misread(deck, tmp_path, key, needle):
    """openfast-io reads by position: a line inserted in ElastoDyn (another OpenFAST version's
    layout) would shift every value after it. A v5 key in a v4 deck's file is refused by the layout
    check (issue 41), any other inserted line by the name check at the first value that is not on
    its own line."""
    ed = deck / "oc4semi_ElastoDyn.dat"
    lines = ed.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if " NumBl " in f" {ln} ")
    lines.insert(k, f"0.0                    {key}    - a parameter of another version")
    ed.write_text("\n".join(lines) + "\n")
    msg = _refused(deck / FST, tmp_path, "oc4semi_ElastoDyn.dat")
    assert (needle in msg) if needle else ("another OpenFAST version" in msg or "stopped reading it after" in msg), msg


def test_damaged_and_implausible_values_are_refused(deck, tmp_path):
    ed = deck / "oc4semi_ElastoDyn.dat"
    _edit(ed, "PtfmMass", "heavy")
    _refused(deck / FST, tmp_path, "oc4semi_ElastoDyn.dat")
    _edit(ed, "PtfmMass", "-5.0")  # implausible: the configuration's own check names the key
    _refused(deck / FST, tmp_path, "platform.mass")
    shutil.copy(DECK / "oc4semi_ElastoDyn.dat", ed)
    _edit(ed, "TowerHt", "5.0")
    _refused(deck / FST, tmp_path, "TowerHt", "TowerBsHt")
    shutil.copy(DECK / "oc4semi_ElastoDyn.dat", ed)
    for name in ("PtfmSgDOF", "PtfmHvDOF", "PtfmPDOF"):
        _edit(ed, name, "False")
    _refused(deck / FST, tmp_path, "PtfmSgDOF", "all False")
    md = deck / "oc4semi_MoorDyn.dat"
    text = md.read_text().replace("1          chain         1           2  ", "1          chain         1           9  ")
    md.write_text(text)
    shutil.copy(DECK / "oc4semi_ElastoDyn.dat", ed)
    _refused(deck / FST, tmp_path, "oc4semi_MoorDyn.dat", "point 9")


def test_a_dof_switched_off_in_elastodyn_is_left_out(deck, tmp_path):
    _edit(deck / "oc4semi_ElastoDyn.dat", "PtfmHvDOF", "False")
    imp = write_config(deck / FST, tmp_path / "out.toml")
    assert imp.values["platform"]["dofs"] == ["surge", "pitch"]
    assert load_config(tmp_path / "out.toml").platform.dofs == ("surge", "pitch")
    assert [m["mode"] for m in imp.values["control"]["modes"]] == ["surge", "pitch", "elastic 1"]


def test_an_unmoored_deck_controls_no_drift_mode(deck, tmp_path):
    """Without MoorDyn (CompMooring = 0) and without added stiffness the platform has no surge
    restoring: no mooring stiffness is written, and the starting design leaves the surge drift alone."""
    _edit(deck / FST, "CompMooring", "0")
    imp = write_config(deck / FST, tmp_path / "out.toml")
    assert "mooring_stiffness" not in imp.values["platform"]
    assert [m["mode"] for m in imp.values["control"]["modes"]] == ["heave", "pitch", "elastic 1"]


def test_the_command_writes_the_file_and_refuses_in_one_line(tmp_path):
    def cli(*args):
        return subprocess.run([sys.executable, "-m", "semisub.cli", "import-openfast", *args],
                              capture_output=True, text=True, cwd=tmp_path)

    ok = cli(str(DECK / FST), "--out", "oc4.toml")
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.strip() == "wrote oc4.toml" and "not imported" in ok.stderr
    assert load_config(tmp_path / "oc4.toml").hydrodynamics.source == "wamit"
    again = cli(str(DECK / FST), "--out", "oc4.toml")
    assert again.returncode == 2 and "--force" in again.stderr and "Traceback" not in again.stderr
    bad = cli(str(tmp_path / "missing.fst"), "--out", "x.toml")
    assert bad.returncode == 2 and "missing.fst" in bad.stderr and "Traceback" not in bad.stderr
    assert not (tmp_path / "x.toml").exists()
    wrong = cli(str(DECK / FST), "--out", "oc4.json")
    assert wrong.returncode == 2 and ".toml" in wrong.stderr


def test_deck_errors_are_config_errors():
    assert issubclass(DeckError, ConfigError)


def _skew_damping(deck: Path, factor: float = 1.1) -> None:
    """Scale WAMIT's surge–pitch damping B(5,1) (only that one of the pair) at every period."""
    one = deck / "HydroData" / "oc4semi.1"
    rows = []
    for line in one.read_text().splitlines():
        p = line.split()
        if len(p) == 5 and p[1] == "5" and p[2] == "1":
            p[4] = f"{float(p[4]) * factor:.6e}"
            line = "\t".join(p)
        rows.append(line)
    one.write_text("\n".join(rows) + "\n")


def test_asymmetric_wamit_data_are_refused_or_their_symmetric_part_taken_when_asked(deck, tmp_path):
    """A file whose damping breaks reciprocity beyond 1 % is refused with the remedy named; with
    hydrodynamics.symmetric_part = true the tables are exactly the symmetric parts of what the file
    says (computed here from the raw read), and the importer asks for them itself, saying so."""
    from semisub.hydro.wamit import read_wamit
    from semisub.pipeline import build_hydrodynamics
    from semisub.plant import segment_model

    _skew_damping(deck)
    stem = deck / "HydroData" / "oc4semi"
    raw = read_wamit(stem, length=1.0, rho=1025.0, g=9.80665)
    value, _, what = raw.asymmetry()
    assert what == "damping" and value > 0.01
    data = tomllib.loads(EXAMPLE.read_text())
    for key in ("bem_panel_size", "bem_frequencies"):
        data["hydrodynamics"].pop(key)
    data["hydrodynamics"].update(source="wamit", file=str(stem))
    with pytest.raises(Exception, match="symmetric_part = true"):
        segment_model(config_from_dict(data))
    data["hydrodynamics"]["symmetric_part"] = True
    cfg = config_from_dict(data)
    h = build_hydrodynamics(cfg.hydrodynamics, cfg.platform)
    assert np.allclose(h.damping_table, 0.5 * (raw.damping_table + np.swapaxes(raw.damping_table, 1, 2)), rtol=1e-12)
    assert h.asymmetry()[0] < 1e-12
    imp = write_config(deck / FST, tmp_path / "out.toml")
    assert imp.values["hydrodynamics"]["symmetric_part"] is True
    assert any("asymmetric" in n for n in imp.notes) and "symmetric_part = true  # the deck's WAMIT damping" in \
        (tmp_path / "out.toml").read_text()


def test_symmetric_wamit_data_are_taken_as_they_are(imported):
    imp, _ = imported
    assert "symmetric_part" not in imp.values["hydrodynamics"]


def test_symmetric_part_is_refused_where_no_file_is_read():
    with pytest.raises(ConfigError, match="symmetric_part"):
        load_config(EXAMPLE, ["hydrodynamics.symmetric_part=true"])


def _replace_line(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


@pytest.mark.parametrize("file, name, value, needles", [
    ("oc4semi_ElastoDyn.dat", "BldNodes", "0", ("BldNodes", "= 0", "[1, 1000]")),
    ("oc4semi_ElastoDyn.dat", "NumBl", "0", ("NumBl", "= 0", "[1, 3]")),
    ("oc4semi_ElastoDyn.dat", "BldNodes", "1000000000", ("BldNodes", "[1, 1000]")),
    ("oc4semi_ElastoDyn.dat", "HubMass", "-56780.0", ("HubMass", "≥ 0")),
    ("oc4semi_ElastoDyn.dat", "TipRad", "1.0", ("TipRad", "HubRad < TipRad")),
    ("oc4semi_ElastoDyn.dat", "PreCone(1)", "1e300", ("PreCone(1)", "−90°")),
    ("oc4semi_ElastoDyn.dat", "PtfmMass", "nan", ("PtfmMass", "not a finite number")),
    ("oc4semi_ElastoDyn.dat", "PtfmMass", "-1.0", ("PtfmMass", "platform.mass")),
    ("oc4semi_ElastoDyn_tower.dat", "NTwInpSt", "0", ("NTwInpSt",)),
    ("oc4semi_ElastoDyn_tower.dat", "NTwInpSt", "2001", ("oc4semi_ElastoDyn_tower.dat",)),
    ("oc4semi_SeaState.dat", "WavePkShp", "abc", ("WavePkShp", "[1, 10]")),
    ("oc4semi_SeaState.dat", "WaveHs", "100.0", ("WaveHs", "Hs 100 m")),
    ("oc4semi.fst", "CompSub", "1", ("CompSub", "= 1", "substructure")),
    ("oc4semi.fst", "WtrDpth", "-200.0", ("WtrDpth", "> 0")),
])
def test_hostile_values_are_refused_in_one_line(deck, tmp_path, file, name, value, needles):
    """The hostile review's findings (helper round, issue 26): each refused in one line naming the
    file and parameter, nothing written; before, tracebacks, a hang or a silently vanished blade."""
    _edit(deck / file, name, value)
    _refused(deck / FST, tmp_path, *needles)


def test_a_moordyn_file_cut_short_is_refused_not_hung(deck, tmp_path):
    """openfast-io's MoorDyn reader loops forever at the end of a file cut inside a table; the import
    refuses it within seconds (in a subprocess with a timeout, so a hang fails the test)."""
    md = deck / "oc4semi_MoorDyn.dat"
    md.write_text("\n".join(md.read_text().splitlines()[:13]) + "\n")
    code = ("import sys; from semisub.openfast import write_config\n"
            f"try:\n    write_config({str(deck / FST)!r}, {str(tmp_path / 'o.toml')!r})\n"
            "except Exception as e:\n    print(type(e).__name__, e); sys.exit(3)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 3 and "DeckError" in proc.stdout and "oc4semi_MoorDyn.dat" in proc.stdout


def test_duplicated_ids_are_refused(deck, tmp_path):
    hd = deck / "oc4semi_HydroDyn.dat"
    text = hd.read_text().replace("29                     NJoints", "30                     NJoints")
    text = text.replace("     1          0.0         0.0        -20.0         1           0     \n",
                        "     1          0.0         0.0        -20.0         1           0     \n"
                        "     1          0.0         0.0        -15.0         1           0     \n", 1)
    hd.write_text(text)
    _refused(deck / FST, tmp_path, "joint 1 is defined twice")
    shutil.copy(DECK / "oc4semi_HydroDyn.dat", hd)
    md = deck / "oc4semi_MoorDyn.dat"
    lines = md.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:1] == ["chain"])
    lines.insert(k + 1, lines[k].replace("113.3500", "226.7000"))
    md.write_text("\n".join(lines) + "\n")
    _refused(deck / FST, tmp_path, "oc4semi_MoorDyn.dat")


def test_an_anchor_below_the_sea_bed_is_refused(deck, tmp_path):
    _replace_line(deck / "oc4semi_MoorDyn.dat", "-837.6000    0.0000     -200.0000", "-837.6000    0.0000     -300.0000")
    _refused(deck / FST, tmp_path, "point 1", "sea bed")


def test_what_the_sea_state_says_that_semisub_does_not_use_is_listed(deck, tmp_path):
    _edit(deck / "oc4semi_SeaState.dat", "WaveDir", "90.0")
    imp = write_config(deck / FST, tmp_path / "a.toml")
    assert any("WaveDir = 90.0" in x for x in imp.left_out)
    _edit(deck / FST, "CompSeaSt", "0")
    imp = write_config(deck / FST, tmp_path / "b.toml")
    assert any("CompSeaSt = 0" in x and "default [sea]" in x for x in imp.left_out) and "sea" not in imp.values


def test_end_coefficients_that_differ_are_said_and_a_flag_must_be_one(deck, tmp_path):
    hd = deck / "oc4semi_HydroDyn.dat"
    _replace_line(hd, "     1         0.56        0.56 ", "     1         0.30        1.20 ")
    imp = write_config(deck / FST, tmp_path / "a.toml")
    assert imp.values["platform"]["members"][0]["drag_coefficient"] == pytest.approx(0.75)
    assert any("member 1's coefficients differ" in x for x in imp.left_out)
    shutil.copy(DECK / "oc4semi_HydroDyn.dat", hd)
    text = hd.read_text()
    k = text.index("True", text.index("NMembers"))
    hd.write_text(text[:k] + "Maybe" + text[k + 4:])
    _refused(deck / FST, tmp_path, "PropPot")


def test_a_path_with_a_space_is_refused_saying_so(deck, tmp_path):
    (deck / "oc4semi_ElastoDyn.dat").rename(deck / "my ED.dat")
    _replace_line(deck / FST, '"oc4semi_ElastoDyn.dat"', '"my ED.dat"')
    _refused(deck / FST, tmp_path, "EDFile", "space")


def test_the_deck_is_never_overwritten(deck, tmp_path):
    ed = deck / "oc4semi_ElastoDyn.dat"
    before = ed.read_bytes()
    (deck / "oc4semi_ElastoDyn.dat").rename(deck / "ed.toml")
    _replace_line(deck / FST, '"oc4semi_ElastoDyn.dat"', '"ed.toml"')
    with pytest.raises(ConfigError, match="is a file of the deck"):
        write_config(deck / FST, deck / "ed.toml")
    assert (deck / "ed.toml").read_bytes() == before
    with pytest.raises(ConfigError, match="is a folder"):
        write_config(deck / FST, tmp_path)


@pytest.mark.parametrize("name, line", [("Cp_Ct_Cq.NREL5MW.txt", '"Cp_Ct_Cq.NREL5MW.txt"      ! PerfFileName'),
                                        ("oc4semi_DISCON.IN", None)])
def test_the_controllers_files_are_never_overwritten(deck, name, line):
    """The controller input and its rotor performance table are files of the deck too: ``--out`` onto
    either (renamed .toml) is refused, the file untouched."""
    new = deck / (Path(name).stem + ".toml")
    (deck / name).rename(new)
    if line is not None:
        _replace_line(deck / "oc4semi_DISCON.IN", line, f'"{new.name}"      ! PerfFileName')
    else:
        _edit(deck / "oc4semi_ServoDyn.dat", "DLL_InFile", f'"{new.name}"')
    before = new.read_bytes()
    with pytest.raises(ConfigError, match="is a file of the deck"):
        write_config(deck / FST, new)
    assert new.read_bytes() == before


def _write_map(deck: Path) -> None:
    """The deck's mooring as MAP++ by openfast-io's writer (one line, ``repeat 120 240``, the anchor at
    ``depth``), and the main file pointed at it."""
    w = _v4_modules()["FAST_writer"].InputWriter_OpenFAST()  # the deck is v4
    w.FAST_runDirectory, w.FAST_namingOut = str(deck), "oc4semi"
    w.fst_vt = {"MAP": {"LineType": ["chain"], "Diam": [0.0766], "MassDenInAir": [113.35], "EA": [753.6e6],
                        "CB": [1.0], "CIntDamp": [0.0], "Ca": [0.0], "Cdn": [0.0], "Cdt": [0.0],
                        "Node": [1, 2], "Type": ["fix", "Vessel"], "X": [-837.6, -40.87], "Y": [0.0, 0.0],
                        "Z": ["depth", -14.0], "M": [0.0, 0.0], "B": [0.0, 0.0], "FX": [0.0, 0.0], "FY": [0.0, 0.0],
                        "FZ": [0.0, 0.0], "Line": [1], "UnstrLen": [835.5], "NodeAnch": [1], "NodeFair": [2],
                        "Flags": [[]], "Option": [["repeat", "120", "240"]]},
                "Fst": {}}
    w.write_MAP()
    _edit(deck / FST, "CompMooring", "1")
    _replace_line(deck / FST, '"oc4semi_MoorDyn.dat"', f'"{w.fst_vt["Fst"]["MooringFile"]}"')


def test_a_map_mooring_is_the_same_as_the_moordyn_one(deck, tmp_path):
    """The deck's mooring as MAP++ (one line and MAP's ``repeat 120 240``, the anchor at ``depth``,
    written by openfast-io's writer) gives MoorDyn's stiffness and the same balance: the repeat
    rotates the line about the vertical axis, ``depth`` is the sea bed."""
    _write_map(deck)
    a = write_config(DECK / FST, tmp_path / "moordyn.toml").values["platform"]["mooring_stiffness"]
    b = write_config(deck / FST, tmp_path / "map.toml").values["platform"]["mooring_stiffness"]
    assert np.allclose(b, a, rtol=1e-9, atol=1e-6 * np.abs(a).max())


def _set_b33(deck: Path, name: str, value: str) -> None:
    """The deck's HydroDyn 6×6 matrix ``name`` (AddBLin, AddBQuad) with ``value`` as its heave entry
    B₃₃ alone (the third row, whose line follows the one naming the matrix by two)."""
    hd = deck / "oc4semi_HydroDyn.dat"
    lines = hd.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if name in ln)
    lines[k + 2] = "   ".join(["0.0", "0.0", value, "0.0", "0.0", "0.0"])
    hd.write_text("\n".join(lines) + "\n")


def test_hydrodyns_added_linear_damping_is_the_platforms_and_damps_heave_as_it_should(deck, tmp_path):
    """AddBLin becomes platform.added_damping; in the model it adds −B₃₃/(2 M₃₃) to the heave mode's
    real part (heave decoupled: M₃₃ the structure's mass and added mass at the mode's frequency),
    checked against the eigenvalues of the model with and without it (1 %)."""
    from semisub.plant import segment_model

    _set_b33(deck, "AddBLin", "2e5")
    imp = write_config(deck / FST, tmp_path / "b.toml")
    b = np.asarray(imp.values["platform"]["added_damping"])
    assert b[2, 2] == 2e5 and np.count_nonzero(b) == 1
    assert not any("AddBLin" in x for x in imp.left_out)
    with_b = segment_model(load_config(tmp_path / "b.toml"))
    without = segment_model(load_config(tmp_path / "b.toml", ["platform.added_damping=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"]))
    m33 = with_b.eom.mass[1, 1]
    shift = with_b.basis.find("heave").eigenvalue.real - without.basis.find("heave").eigenvalue.real
    assert shift == pytest.approx(-2e5 / (2 * m33), rel=0.01)


def test_hydrodyns_added_quadratic_drag_is_the_platforms_and_is_linearised_in_the_sea(deck, tmp_path):
    """AddBQuad becomes platform.quadratic_damping (its source on its comment, not left out); the
    model linearises it at the platform's own RMS velocity, B_eq = √(8/π) σ B (Stein), beside the
    members' drag, and the heave damping grows by exactly that."""
    from semisub.plant import Plant

    _set_b33(deck, "AddBQuad", "5e6")
    imp = write_config(deck / FST, tmp_path / "q.toml")
    b = np.asarray(imp.values["platform"]["quadratic_damping"])
    assert b[2, 2] == 5e6 and np.count_nonzero(b) == 1
    assert not any("AddBQuad" in x for x in imp.left_out)
    assert imp.sources["platform.quadratic_damping"].startswith("oc4semi_HydroDyn.dat")
    assert "AddBQuad" in imp.sources["platform.quadratic_damping"]
    text = (tmp_path / "q.toml").read_text().splitlines()
    at = next(i for i, ln in enumerate(text) if ln.startswith("quadratic_damping"))
    assert "AddBQuad" in " ".join(text[max(at - 2, 0):at + 1])  # the source on its comment
    with_q = Plant(load_config(tmp_path / "q.toml")).hydro
    lin = with_q.linearisation
    assert lin.rigid[2, 2] == pytest.approx(np.sqrt(8 / np.pi) * 5e6 * lin.rigid_rms[2], rel=1e-12)
    members = with_q.model.damping(replace(lin, rigid=np.zeros((6, 6))))
    assert with_q.viscous_damping[2, 2] == pytest.approx(members[2, 2] + lin.rigid[2, 2], rel=1e-12)


@pytest.mark.parametrize("value, needle", [
    ("[1.0, 2.0]", r"shape \(2,\)"),
    ("[0.0, 0.0, -1e5, 0.0, 0.0, 0.0]", "not positive semi-definite"),
])
def test_a_bad_added_damping_is_refused(value, needle):
    with pytest.raises(ConfigError, match=needle):
        load_config(EXAMPLE, [f"platform.added_damping={value}"])


def _set_add_f0(deck: Path, values: list[float]) -> None:
    """The deck's HydroDyn AddF0, one value per line (the first on the line naming it)."""
    hd = deck / "oc4semi_HydroDyn.dat"
    lines = hd.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if "AddF0" in ln)
    lines[k] = lines[k].replace("0.0", repr(values[0]), 1)
    for j, v in enumerate(values[1:], start=1):
        lines[k + j] = f"   {v!r}"
    hd.write_text("\n".join(lines) + "\n")


def test_the_deck_at_rest_is_the_static_load_and_offsets_the_platform_by_its_stiffness(imported):
    """platform.static_load is the deck's net load at rest about O (its source on its comment): the
    vertical balance of buoyancy, weights and lines (within 0.05 % of the buoyancy, OC4's), and the
    pitch moment of the rotor–nacelle's weight 0.41 m upwind of the tower axis, m g x (2e-3: the
    three-fold symmetric lines and hull add none but for the rounding of the published member
    coordinates, 0.1 %); nothing on the DOFs the model does not keep.  Through the
    uncontrolled truth plant the platform heaves by F_z / K₃₃ with K₃₃ = ρ g A_wp (the columns and
    the three piercing braces, πD²/4 / |e_z|) + the lines' (2.5 %: the test deck's WAMIT waterplane is
    its Capytaine mesh's, polygons 1.7 % inside the circles), and every mean is K⁻¹F (1e-6)."""
    from semisub.dynamics.eom import equations_of_motion
    from semisub.experiment import Experiment
    from semisub.loads import _static
    from semisub.plant import Plant

    imp, out = imported
    f = imp.values["platform"]["static_load"]
    s = imp.values["superstructure"]
    assert f[1] == f[3] == f[5] == 0.0
    rho, g = 1025.0, 9.80665
    assert abs(f[2]) < 5e-4 * rho * g * 13917.0
    assert f[4] == pytest.approx(s["tip_mass"] * g * s["tip_offset"][0], rel=2e-3)
    assert s["tip_offset"][0] == pytest.approx(-0.41, abs=0.01)
    assert "AddF0" in imp.sources["platform.static_load"] and "PtfmVol0" in imp.sources["platform.static_load"]
    assert any(ln.startswith("static_load") and "PtfmMass" in ln for ln in out.read_text().splitlines())
    cfg = load_config(out)
    exp = Experiment(Plant(cfg))
    state = exp.sea_state()
    load = state.loads["static"]
    st = exp.load_statistics(state, None, load)
    n = exp.n
    eom = equations_of_motion(exp.plant.platform, exp.plant.beam, exp.plant.hydro, 0.5)
    x = _static(eom.stiffness, load.mean, [])
    np.testing.assert_allclose(st.mean[n: 2 * n], x, rtol=1e-6, atol=1e-9 * np.abs(x).max())
    brace = np.subtract([11.43376, 19.80385, 9.13], [1.625, 2.815, -16.2])
    area = np.pi / 4 * (6.5**2 + 3 * 12.0**2) + 3 * np.pi / 4 * 1.6**2 / (brace[2] / np.linalg.norm(brace))
    k33 = rho * g * area + cfg.platform.mooring_stiffness[2][2]
    heave = exp.names.index("heave")
    assert st.mean[n + heave] == pytest.approx(f[2] / k33, rel=0.025)


def test_addf0_and_the_centre_of_buoyancy_enter_the_static_load(deck, tmp_path):
    """HydroDyn's AddF0 adds to the static load as it is; PtfmCOBxt moves the buoyancy's moment,
    ``M_y = −ρ g V₀ x_B`` (HydroDyn's F_HS_Moment_Offset); AddF0's sway, roll and yaw, which the
    fore-aft model does not keep, are listed with their values, not written."""
    base = write_config(DECK / FST, tmp_path / "a.toml").values["platform"]["static_load"]
    add = [1.0e5, 2.0e4, -3.0e5, 1.0e3, 4.0e6, 5.0e3]
    _set_add_f0(deck, add)
    _edit(deck / "oc4semi_HydroDyn.dat", "PtfmCOBxt", "0.5")
    imp = write_config(deck / FST, tmp_path / "b.toml")
    f = imp.values["platform"]["static_load"]
    b = 1025.0 * 9.80665 * 13556.8
    assert f[0] == pytest.approx(base[0] + add[0], rel=1e-9)
    assert f[2] == pytest.approx(base[2] + add[2], rel=1e-9)
    assert f[4] == pytest.approx(base[4] + add[4] - 0.5 * b, rel=1e-9)
    assert f[1] == f[3] == f[5] == 0.0
    line = next(x for x in imp.left_out if "static load on DOFs semisub does not keep" in x)
    assert "sway +2e+04 N" in line and "roll +1000 N·m" in line and "yaw +5000 N·m" in line
    assert not any("AddF0" in x for x in imp.left_out)


def test_a_deck_whose_reference_point_is_off_the_tower_axis_is_refused(deck, tmp_path):
    """ElastoDyn's tower stands on (0, 0); semisub's on O's vertical: a WAMIT reference point
    elsewhere would move the tower, so it is refused naming the parameter."""
    _edit(deck / "oc4semi_HydroDyn.dat", "PtfmRefxt", "3.0")
    _refused(deck / FST, tmp_path, "PtfmRefxt", "3 m", "(0, 0)")


def test_fortran_exponents_are_read_and_an_unbalanced_deck_is_said(deck, tmp_path):
    """OpenFAST reads ``1.3473D7`` (Fortran's exponent) as 1.3473e7, so does the import; a deck whose
    weights and lines do not balance its buoyancy at rest (here 10 % more platform mass) is listed:
    semisub's model is linear about the undisplaced platform."""
    ed = deck / "oc4semi_ElastoDyn.dat"
    _edit(ed, "PtfmMass", "1.3473D7")
    imp = write_config(deck / FST, tmp_path / "a.toml")
    assert imp.values["platform"]["mass"] == 1.3473e7
    assert not any("out of vertical balance" in x for x in imp.left_out)
    _edit(ed, "PtfmMass", "1.48203D7")
    imp = write_config(deck / FST, tmp_path / "b.toml")
    assert any("out of vertical balance" in x for x in imp.left_out)


@pytest.mark.parametrize("file, name, value, needles", [
    ("oc4semi_HydroDyn.dat", "NewmanApp", "abc", ("NewmanApp", "an integer")),
    ("oc4semi_HydroDyn.dat", "PtfmVol0", "0.0", ("PtfmVol0", "> 0")),
    ("oc4semi_HydroDyn.dat", "WAMITULEN", "abc", ("WAMITULEN",)),
    ("oc4semi_SeaState.dat", "WaveHs", "31.0", ("WaveHs", "Hs (0, 30] m")),
    ("oc4semi_SeaState.dat", "WaveHs", "-6.0", ("WaveHs", "negative")),
    ("oc4semi_SeaState.dat", "WaveMod", "abc", ("WaveMod", "an integer")),
])
def test_second_round_values_are_refused_in_one_line(deck, tmp_path, file, name, value, needles):
    """The second hostile round's findings: a switch or a list value as text, a zero volume, a sea
    out of semisub's range (the range said), negative Hs."""
    _edit(deck / file, name, value)
    _refused(deck / FST, tmp_path, *needles)


def test_openfasts_t_and_f_are_read_as_openfast_reads_them(deck, tmp_path):
    """OpenFAST reads T as True; openfast-io only "true" (else False): the file's word decides."""
    _edit(deck / "oc4semi_ElastoDyn.dat", "PtfmPDOF", "T")
    hd = deck / "oc4semi_HydroDyn.dat"
    text = hd.read_text()
    k = text.index("True", text.index("NMembers"))
    hd.write_text(text[:k] + "T   " + text[k + 4:])
    imp = write_config(deck / FST, tmp_path / "a.toml")
    assert "pitch" in imp.values["platform"]["dofs"] and imp.values["platform"]["members"][0]["potential_flow"] is True


def test_moordyn_lines_to_rods_and_options_of_their_own_are_refused(deck, tmp_path):
    md = deck / "oc4semi_MoorDyn.dat"
    _replace_line(md, "1          chain         1           2  ", "1          chain         R1          2  ")
    _refused(deck / FST, tmp_path, "line 1 attaches to 'R1'")
    shutil.copy(DECK / "oc4semi_MoorDyn.dat", md)
    _replace_line(md, "0.001000 DTM", "250.0 WtrDpth     - depth\n              0.001000 DTM")
    _refused(deck / FST, tmp_path, "WtrDpth", "main file")
    shutil.copy(DECK / "oc4semi_MoorDyn.dat", md)
    _replace_line(md, "753600000.0000", "1e30")
    _refused(deck / FST, tmp_path, "not plausible", "EA")


def test_a_map_line_takes_its_own_type_from_the_dictionary(deck, tmp_path):
    """openfast-io renames MAP's line dictionary after the lines' types (and its writer writes one row
    per line); the import takes the dictionary as the file gives it: a dictionary [rope, chain] with
    the line on chain is chain's."""
    _write_map(deck)
    lines = (deck / "oc4semi_MAP.dat").read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:1] == ["chain"])  # its writer writes one row per line
    lines.insert(k, "   rope         0.2        30.0     100000000.0 1.0         0.0         0.0         0.0         0.0")
    (deck / "oc4semi_MAP.dat").write_text("\n".join(lines) + "\n")
    a = write_config(DECK / FST, tmp_path / "moordyn.toml").values["platform"]["mooring_stiffness"]
    b = write_config(deck / FST, tmp_path / "map.toml").values["platform"]["mooring_stiffness"]
    assert np.allclose(b, a, rtol=1e-9, atol=1e-6 * np.abs(a).max())


# -- the wind on the rotor: InflowWind's steady wind, the controller's rotor performance table ------

def _table(path: Path):
    """ROSCO's Cp_Ct_Cq table read independently of semisub (numpy on the file's sections)."""
    lines = path.read_text().splitlines()
    at = {key: next(i for i, ln in enumerate(lines) if key in ln) for key in
          ("Pitch angle vector", "TSR vector", "Thrust coefficient", "Torque coefficient")}
    pitch = np.array(lines[at["Pitch angle vector"] + 1].split(), float)
    tsr = np.array(lines[at["TSR vector"] + 1].split(), float)
    rows = [ln.split() for ln in lines[at["Thrust coefficient"] + 1:at["Torque coefficient"]] if ln.strip()]
    return pitch, tsr, np.array(rows, float)


def _discon_row(path: Path, name: str) -> np.ndarray:
    """A DISCON.IN line's numbers, read independently of semisub (the tokens before ``! NAME``)."""
    line = next(ln for ln in path.read_text().splitlines() if re.search(rf"!\s*{name}\b", ln))
    return np.array(line.split("!")[0].split(), float)


def test_the_rotor_is_imported_as_its_controller_runs_it(imported):
    """InflowWind's steady 11.4 m/s at 90 m (PLExp 0.14) and the rotor of ElastoDyn (TipRad 63 m, the
    hub 2.4 m above the tower top: the 5-MW's 90 m) become [wind], and the deck's controller input
    [rotor] (issue 42): the operating point at 11.4 m/s is the controller's, read here independently
    of semisub. At 11.4 m/s the 5-MW's TSR-tracking speed (VS_TSRopt 7.5) passes its rated speed
    (PC_RefSpd / WE_GearboxRatio = 12.1 rpm), so the rotor runs at rated speed with the pitch at the
    peak-shaving minimum (PS_BldPitchMin at 11.4 m/s, interpolated linearly as ROSCO does) below
    rated torque; C_T there against scipy's linear interpolation of the table (1 %), the thrust
    ½ρAU²C_T and the derivative at that speed and pitch a central difference of ½ρAU²C_T(ΩR/U)
    (2 %)."""
    from scipy.interpolate import RegularGridInterpolator

    from semisub.pipeline import build_rotor, build_beam

    imp, out = imported
    w = imp.values["wind"]
    assert (w["mean_speed"], w["reference_height"], w["shear_exponent"], w["spectrum"]) == (11.4, 90.0, 0.14, "none")
    assert w["rotor_diameter"] == 126.0 and w["hub_above_top"] == pytest.approx(2.4, abs=1e-4)
    assert "thrust_coefficient" not in w and "thrust_derivative" not in w
    assert Path(out.parent, imp.values["rotor"]["controller"]).resolve() == (DECK / "oc4semi_DISCON.IN").resolve()
    discon = DECK / "oc4semi_DISCON.IN"
    omega = _discon_row(discon, "PC_RefSpd")[0] / _discon_row(discon, "WE_GearboxRatio")[0]
    assert omega * 30 / np.pi == pytest.approx(12.1, rel=1e-3)
    assert _discon_row(discon, "VS_TSRopt")[0] * 11.4 / 63.0 > omega  # the TSR law would pass rated speed
    pitch = np.interp(11.4, _discon_row(discon, "PS_WindSpeeds"), _discon_row(discon, "PS_BldPitchMin"))
    pitch_deg, tsr, ct = _table(DECK / "Cp_Ct_Cq.NREL5MW.txt")
    table = RegularGridInterpolator((tsr, pitch_deg), ct)
    r, u = 63.0, 11.4
    c_t = float(table([omega * r / u, np.degrees(pitch)])[0])
    cfg = load_config(out)  # the configuration takes it
    thrust, _, _ = build_rotor(cfg, build_beam(cfg))
    area = np.pi * r**2
    assert thrust.mean_thrust == pytest.approx(0.5 * 1.225 * area * u**2 * c_t, rel=0.01)
    t = lambda v: 0.5 * 1.225 * area * v**2 * float(table([omega * r / v, np.degrees(pitch)])[0])  # noqa: E731
    assert thrust.derivative == pytest.approx((t(u + 0.3) - t(u - 0.3)) / 0.6, rel=0.02)
    text = out.read_text()
    assert "[rotor]" in text and "controller = " in text and "# oc4semi_ServoDyn.dat: DLL_InFile" in text
    assert any("region 2.5, 12.1 rpm" in x for x in imp.notes), imp.notes


@pytest.mark.parametrize("edit, needles", [
    (("oc4semi_InflowWind.dat", "HWindSpeed", "200.0"), ("oc4semi_InflowWind.dat", "HWindSpeed", "[0, 80]")),
    (("oc4semi_InflowWind.dat", "PLExp", "-0.2"), ("PLExp", "[0, 1]")),
    (("oc4semi_InflowWind.dat", "HWindSpeed", "fast"), ("HWindSpeed",)),
    (("oc4semi.fst", "InflowFile", '"missing_InflowWind.dat"'), ("InflowFile", "does not exist")),
    (("oc4semi_ServoDyn.dat", "DLL_InFile", '"missing_DISCON.IN"'), ("DLL_InFile", "does not exist")),
])
def test_a_bad_wind_or_controller_file_is_refused_naming_it(deck, tmp_path, edit, needles):
    _edit(deck / edit[0], edit[1], edit[2])
    _refused(deck / FST, tmp_path, *needles)


def _damage_table(deck: Path, how: str) -> None:
    path = deck / "Cp_Ct_Cq.NREL5MW.txt"
    lines = path.read_text().splitlines()
    ct = next(i for i, ln in enumerate(lines) if "Thrust coefficient" in ln)
    first = next(i for i in range(ct + 1, len(lines)) if lines[i].strip())
    if how == "row short":
        lines[first] = " ".join(lines[first].split()[:-1])
    elif how == "not a number":
        lines[first] = lines[first].replace(lines[first].split()[3], "x0.5", 1)
    elif how == "row missing":
        del lines[first]
    elif how == "count":
        k = next(i for i, ln in enumerate(lines) if "Pitch angle vector" in ln)
        lines[k] = lines[k].replace("36 entries", "35 entries")
    elif how == "falling":
        k = next(i for i, ln in enumerate(lines) if "TSR vector" in ln) + 1
        v = lines[k].split()
        v[1], v[2] = v[2], v[1]
        lines[k] = "   ".join(v)
    elif how == "no thrust":
        lines[ct] = "# Something else"
    elif how == "twice":
        lines.insert(ct, "#  Thrust coefficient")
    elif how == "huge":
        lines[first] = lines[first].replace(lines[first].split()[3], "1e6", 1)
    elif how == "fortran":  # ROSCO's controller reads Fortran's D exponent: so does the import
        lines[first] = lines[first].replace(lines[first].split()[3], "0.5D0", 1)
    elif how in ("cp row missing", "cq nan", "swapped", "pitch huge"):
        cp = next(i for i, ln in enumerate(lines) if "Power coefficient" in ln)
        cq = next(i for i, ln in enumerate(lines) if "Torque coefficient" in ln)
        if how == "cp row missing":
            del lines[next(i for i in range(cp + 1, len(lines)) if lines[i].strip())]
        elif how == "cq nan":
            k = next(i for i in range(cq + 1, len(lines)) if lines[i].strip())
            lines[k] = lines[k].replace(lines[k].split()[2], "nan", 1)
        elif how == "swapped":  # the thrust table before the power table: ROSCO would read them swapped
            lines[cp], lines[ct] = lines[ct], lines[cp]
        else:
            k = next(i for i, ln in enumerate(lines) if "Pitch angle vector" in ln) + 1
            v = lines[k].split()
            v[-1] = "1e300"
            lines[k] = "   ".join(v)
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("how, needles", [
    ("row short", ("Cp_Ct_Cq.NREL5MW.txt, line", "one per pitch angle (36)")),
    ("not a number", ("Cp_Ct_Cq.NREL5MW.txt, line", "'x0.5' is not a finite number")),
    ("row missing", ("rows, one per TSR (26)",)),
    ("count", ("the header says 35 entries, the vector has 36",)),
    ("falling", ("TSR vector", "rising")),
    ("no thrust", ("no '# Thrust coefficient' section",)),
    ("twice", ("a second",)),
    ("huge", ("beyond ±10",)),
    ("cp row missing", ("power coefficient has 25 rows",)),
    ("cq nan", ("'nan' is not a finite number",)),
    ("swapped", ("out of ROSCO's order",)),
    ("pitch huge", ("Pitch angle vector", "within (-90, 90]")),
])
def test_a_damaged_rotor_performance_table_is_refused_naming_its_line(deck, tmp_path, how, needles):
    _damage_table(deck, how)
    _refused(deck / FST, tmp_path, *needles)


@pytest.mark.parametrize("change, needle", [
    ('"Cp_Ct_Cq.NREL5MW.txt"      ! PerfFileName', "no PerfFileName line"),     # removed
    (None, "a second PerfFileName line (the first is line 127)"),               # twice
])
def test_a_controller_input_without_one_performance_table_is_refused(deck, tmp_path, change, needle):
    path = deck / "oc4semi_DISCON.IN"
    text = path.read_text()
    line = next(ln for ln in text.splitlines() if "! PerfFileName" in ln)
    path.write_text(text.replace(line, "") if change else text + line + "\n")
    _refused(deck / FST, tmp_path, needle)


def test_a_missing_performance_table_is_refused(deck, tmp_path):
    (deck / "Cp_Ct_Cq.NREL5MW.txt").unlink()
    _refused(deck / FST, tmp_path, "PerfFileName", "does not exist")


@pytest.mark.parametrize("file, name, value, needle", [
    ("oc4semi_InflowWind.dat", "WindType", "3", "WindType = 3 (a wind file"),
    ("oc4semi_ServoDyn.dat", "PCMode", "0", "no ROSCO controller with a rotor performance table"),
    ("oc4semi_InflowWind.dat", "HWindSpeed", "45.0", "outside Cp_Ct_Cq.NREL5MW.txt"),
])
def test_a_rotor_semisub_cannot_read_the_thrust_of_is_listed_not_guessed(deck, tmp_path, file, name, value, needle):
    """A turbulent wind file, no controller table, or a wind whose operating point is off the table:
    no [wind] is written (a rotor needs its C_T), and the list says what to give by hand."""
    _edit(deck / file, name, value)
    imp = write_config(deck / FST, tmp_path / "w.toml")
    assert "wind" not in imp.values
    assert any(needle in x for x in imp.left_out), imp.left_out
    load_config(tmp_path / "w.toml")  # still a configuration


def test_still_air_writes_no_wind(deck, tmp_path):
    _edit(deck / "oc4semi_InflowWind.dat", "HWindSpeed", "0.0")
    imp = write_config(deck / FST, tmp_path / "w.toml")
    assert "wind" not in imp.values and any("still air" in x for x in imp.notes)


def test_a_fortran_exponent_in_the_table_is_read_as_rosco_reads_it(deck, tmp_path):
    _damage_table(deck, "fortran")
    imp = write_config(deck / FST, tmp_path / "w.toml")
    assert "wind" in imp.values


def test_the_tables_size_must_be_the_controllers(deck, tmp_path):
    """ROSCO reads the table by position with the controller input's PerfTableSize: a table of
    another size is refused naming both."""
    path = deck / "oc4semi_DISCON.IN"
    line = next(ln for ln in path.read_text().splitlines() if "! PerfTableSize" in ln)
    _replace_line(path, line, line.replace("36      26", "30      20"))
    _refused(deck / FST, tmp_path, "36 pitch angles and 26 tip-speed ratios", "PerfTableSize says 30 and 20")


@pytest.mark.parametrize("file, name, value, needles", [
    ("oc4semi_InflowWind.dat", "WindType", "9", ("WindType", "= 9 is not allowed", "one of 1, 2, 3")),
    ("oc4semi.fst", "CompAero", "9", ("CompAero", "= 9 is not allowed")),
    ("oc4semi_ServoDyn.dat", "PCMode", "9", ("PCMode", "= 9 is not allowed")),
    ("oc4semi_ElastoDyn.dat", "TowerHt", "40.0", ("TowerHt", "not above the still-water level")),
    ("oc4semi_ElastoDyn.dat", "TipRad", "1e300", ("TipRad", "within [0, 250]")),
    ("oc4semi_ElastoDyn.dat", "OverHang", "1e200", ("OverHang", "within [-100, 100]")),
    ("oc4semi_ServoDyn.dat", "DLL_InFile", '""', ("DLL_InFile is empty",)),
    ("oc4semi_ServoDyn.dat", "DLL_InFile", '"HydroData"', ("DLL_InFile", "which is not a file")),
])
def test_bad_rotor_or_switch_values_are_refused_in_one_line(deck, tmp_path, file, name, value, needles):
    if name == "TowerHt":
        _edit(deck / "oc4semi_ElastoDyn.dat", "TowerBsHt", "10.0")
        _edit(deck / "oc4semi_ElastoDyn.dat", "Twr2Shft", "-45.0")
    _edit(deck / file, name, value)
    _refused(deck / FST, tmp_path, *needles)


def test_the_controller_inputs_names_are_read_whatever_their_case_and_initial_pitches_are_not_read(deck, tmp_path):
    """ROSCO reads DISCON.IN's names case-blind; ElastoDyn's initial blade pitches are a simulation's
    start, so blades that start apart change nothing (the operating point is the schedule's)."""
    path = deck / "oc4semi_DISCON.IN"
    _replace_line(path, "! PerfFileName", "! perffilename")
    base = write_config(DECK / FST, tmp_path / "a.toml")
    _edit(deck / "oc4semi_ElastoDyn.dat", "BlPitch(2)", "10.0")
    imp = write_config(deck / FST, tmp_path / "w.toml")
    assert imp.values["wind"] == base.values["wind"]
    assert [x for x in imp.notes if "the rotor at" in x] == [x for x in base.notes if "the rotor at" in x]


def test_a_rotor_the_wind_pulls_upwind_is_listed_and_the_list_gives_the_wind(deck, tmp_path):
    """A minimum pitch of 29° (PC_MinPit) puts the operating point where the table's C_T is negative:
    listed, not refused; the listed remedy gives the wind the deck holds (mean speed, height, shear,
    air), not only the rotor."""
    path = deck / "oc4semi_DISCON.IN"
    _replace_line(path, "0.000000000000      ! PC_MinPit", "0.5061      ! PC_MinPit")
    imp = write_config(deck / FST, tmp_path / "w.toml")
    assert "wind" not in imp.values
    item = next(x for x in imp.left_out if "C_T = " in x)
    assert "< 0" in item and "mean_speed = 11.4" in item and "reference_height = 90" in item


def _add_f0_block(deck: Path, edit) -> None:
    """Apply ``edit(lines, k)`` to the HydroDyn file's lines, k the line naming AddF0."""
    hd = deck / "oc4semi_HydroDyn.dat"
    lines = hd.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if "AddF0" in ln)
    edit(lines, k)
    hd.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("edit, needles", [
    (lambda ls, k: ls.pop(k + 5), ("line", "AddF0 needs six values, one per line")),
    (lambda ls, k: ls.insert(k + 6, "   0.0"), ("AddF0 has more than six values",)),
    (lambda ls, k: ls.__setitem__(k + 3, "   abc"), ("line", "AddF0 needs six values", "'abc'")),
    (lambda ls, k: ls.__setitem__(k + 4, "   1.5D6"), ("AddF0 value '1.5D6' has a Fortran D exponent", "1.5E6")),
    (lambda ls, k: ls.__setitem__(k + 3, "   nan"), ("AddF0 value nan is not allowed", "finite")),
    (lambda ls, k: ls.__setitem__(k + 3, "   1e30"), ("AddF0 value 1e30 is not allowed", "at most 1e+12")),
])
def test_a_damaged_preload_is_refused_naming_its_line(deck, tmp_path, edit, needles):
    """The hostile round's AddF0 findings: a value missing or one too many, text, a Fortran D
    exponent (which openfast-io cannot read in this block), nan and 1e30 (on roll, a DOF semisub
    drops: refused all the same): each in one line naming the file and the line, not openfast-io's
    message from another line."""
    _add_f0_block(deck, edit)
    msg = _refused(deck / FST, tmp_path, "oc4semi_HydroDyn.dat", *needles)
    assert "openfast-io" not in msg or "D exponent" in msg


def test_an_implausible_static_load_names_its_largest_part(deck, tmp_path):
    """A centre of buoyancy 1e9 m off the axis gives a pitch moment beyond 1e12 N·m: refused naming
    PtfmCOBxt and its value, not the configuration's key."""
    _edit(deck / "oc4semi_HydroDyn.dat", "PtfmCOBxt", "1e9")
    _refused(deck / FST, tmp_path, "PtfmCOBxt", "1e+09", "static load at rest on pitch", "beyond 1e+12")


def test_a_member_above_the_water_is_listed_not_refused(deck, tmp_path):
    """A strip-theory member wholly above the still-water level (an OC4 upper pontoon at z = 10 m) has
    no hydrodynamic load in HydroDyn: it is listed and left out, the rest imported."""
    hd = deck / "oc4semi_HydroDyn.dat"
    text = hd.read_text().splitlines()
    joints = next(i for i, ln in enumerate(text) if "NJoints" in ln)
    n = int(text[joints].split()[0])
    last = joints + 2 + n  # the joints' table: a header and a units line after the count
    ids = [int(text[joints + 2 + j].split()[0]) for j in range(1, n + 1)]
    a, b = max(ids) + 1, max(ids) + 2
    text[joints] = text[joints].replace(str(n), str(n + 2), 1)
    text[last + 1:last + 1] = [f"{a}   20.0   0.0   10.0   1   0", f"{b}   -10.0   17.0   10.0   1   0"]
    members = next(i for i, ln in enumerate(text) if "NMembers" in ln)
    m = int(text[members].split()[0])
    row = text[members + 2 + m].split()
    row[0], row[1], row[2], row[8] = "17", str(a), str(b), "1"  # the simple coefficients (MCoefMod = 1)
    text[members] = text[members].replace(str(m), str(m + 1), 1)
    text.insert(members + 3 + m, "   ".join(row))
    hd.write_text("\n".join(text) + "\n")
    imp = write_config(deck / FST, tmp_path / "a.toml")
    assert len(imp.values["platform"]["members"]) == 16
    assert any("member 17 lies above the still-water level" in x for x in imp.left_out)


def test_closed_loop_eigenvalues_keep_their_modes_when_a_design_moves_one_past_another(imported):
    """Issue 38, case 1: pitch weighted so hard (R22 = 5) that its closed-loop eigenvalue lands
    nearer heave's open-loop one than its own.  Each labelled closed-loop eigenvalue must be the one
    that participates most in that mode's modal coordinates (left and right eigenvectors): checked on
    the whole 2N × 2N modal closed loop Λ + G_a (scipy's eigenvectors, no block extraction), and in the
    `--json` rows."""
    from scipy import linalg

    from semisub.design import design_segment
    from semisub.plant import segment_model
    from semisub.results.summary import design_summary

    _, out = imported
    d = design_segment(segment_model(load_config(out, ["control.modes[pitch].weight=5"])))
    b = d.model.basis
    w, vl, vr = linalg.eig(b.lam + d.imsc.modal_applied_gain, left=True, right=True)
    part = np.abs(vl.conj() * vr / np.sum(vl.conj() * vr, axis=0))  # participation factors
    share = part / part.sum(axis=0)
    rows = {r["mode"]: complex(*r["closed_loop"]) for r in design_summary(d)["modes"]}
    pitch, heave = b.find("pitch"), b.find("heave")
    for mode in (pitch, heave):
        cols = slice(mode.columns.start, mode.columns.stop)
        mine = w[np.argmax(share[cols].sum(axis=0) * (w.imag >= 0))]
        assert abs(rows[mode.label] - mine) < 1e-9 * abs(mine)
    # the case is the one that fooled nearest-eigenvalue matching: heave's closed loop is nearer
    # pitch's open loop than pitch's own closed loop is
    assert abs(rows[heave.label] - pitch.eigenvalue) < abs(rows[pitch.label] - pitch.eigenvalue)


def test_a_sum_of_sinusoids_too_coarse_for_the_loops_resonances_is_said(imported, caplog):
    """Issue 38, cases 4–5, on the imported OC4 deck without its members (no drag): (a) ten log-spaced
    wind components give a wind surge RMS far below 2000 components' (the surge resonance at 0.055
    rad/s falls between them), and the wind's grid says so, naming wind.components; 2000 resolve it;
    (b) the heave resonance (0.36 rad/s, half-width 4e-4 1/s) is narrower than the truth sea's
    spacing (300 over 1.75 rad/s): said with the count that resolves it."""
    import logging

    from semisub.evaluate import say_resolution
    from semisub.experiment import Experiment
    from semisub.plant import Plant

    _, out = imported
    rms = {}
    for n in (10, 2000):
        cfg = load_config(out, [f"wind.components={n}", "platform.members=[]", 'wind.spectrum="kaimal"',
                                "wind.turbulence_intensity=0.14"])
        exp = Experiment(Plant(cfg))
        st = exp.sea_state()
        ls = exp.load_statistics(st, None, st.loads["wind"], resolution=True)
        rms[n] = ls.rms(exp.row(exp.n + exp.names.index("surge")))
        if n == 10:
            err, wr, sigma, gap = ls.grid
            assert wr == pytest.approx(0.055, rel=0.05) and err > 1.0
            with caplog.at_level(logging.WARNING):
                say_resolution("uncontrolled", ls.grid, n, "wind.components", "the wind load")
            assert "wind.components ≥" in caplog.text and "(now 10)" in caplog.text
        else:
            assert ls.grid is None
        # the sea's own grid: the heave resonance the equal bins miss is refined around, then resolved
        assert st.uncontrolled.grid is None
        assert any(w == pytest.approx(0.36, rel=0.01) and sigma < 1e-3 for w, sigma, _ in st.refined), st.refined
    assert rms[10] < 0.6 * rms[2000]  # the error the grid warns of is real


def test_openfasts_default_peak_shape_is_iecs_rule_not_semisubs():
    """Issue 41: ``WavePkShp = DEFAULT`` is OpenFAST's IEC 61400-3 rule (SeaState's
    WavePkShpDefault): γ = 5 up to Tp/√Hs = 3.6, exp(5.75 − 1.15 Tp/√Hs) to 5, then 1; the rule is
    continuous at both ends (to 1e-3, as IEC rounds it)."""
    from semisub.sea.spectrum import iec_peak_enhancement

    assert iec_peak_enhancement(6.0, 10.0) == pytest.approx(math.exp(5.75 - 1.15 * 10.0 / math.sqrt(6.0)), rel=1e-12)
    assert iec_peak_enhancement(4.0, 6.0) == 5.0 and iec_peak_enhancement(2.0, 9.0) == 1.0
    assert iec_peak_enhancement(1.0, 3.6) == pytest.approx(5.0, abs=3e-3)
    assert iec_peak_enhancement(1.0, 5.0 - 1e-9) == pytest.approx(1.0, abs=1e-6)


def test_a_deck_whose_peak_shape_is_default_gets_openfasts_gamma(deck, tmp_path):
    """Issue 41: imported as semisub's γ = 3.3 before (uncontrolled pitch +14 % on ROSCO's IEA deck);
    now the γ OpenFAST computes for the deck's Hs and Tp, and its source says so."""
    _edit(deck / "oc4semi_SeaState.dat", "WavePkShp", "DEFAULT")
    imp = write_config(deck / FST, tmp_path / "a.toml")
    assert imp.values["sea"]["peak_enhancement"] == pytest.approx(math.exp(5.75 - 1.15 * 10.0 / math.sqrt(6.0)))
    assert "WavePkShp (line 22) = DEFAULT" in imp.sources["sea.peak_enhancement"]
    _edit(deck / "oc4semi_SeaState.dat", "WaveTp", "20.0")  # Tp/√Hs = 8.2: Pierson–Moskowitz
    imp = write_config(deck / FST, tmp_path / "b.toml")
    assert imp.values["sea"]["peak_enhancement"] == 1.0


@pytest.mark.parametrize("file, name, value, needle", [
    ("oc4semi_SeaState.dat", "WaveDirMod", "1", "= 1 (directional spreading"),
    ("oc4semi_InflowWind.dat", "PropagationDir", "180.0", "= 180.0° (taken as wind.direction: the fore-aft part"),
    ("oc4semi_InflowWind.dat", "VFlowAng", "8.0", "= 8.0° (semisub's wind is horizontal)"),
])
def test_a_wave_spreading_or_a_wind_direction_semisub_does_not_model_is_listed(deck, tmp_path, file, name, value,
                                                                               needle):
    """Issue 41: values the deck sets that semisub's sea or wind do not represent were lost without a
    word (a wind propagating to −x still pushed the platform to +x); they are listed as left out,
    naming the file and line."""
    _edit(deck / file, name, value)
    imp = write_config(deck / FST, tmp_path / "a.toml")
    hit = [x for x in imp.left_out if needle in x]
    assert hit and hit[0].startswith(f"{file}: {name} (line "), imp.left_out
    assert not any(name in x for x in write_config(DECK / FST, tmp_path / "b.toml").left_out)  # not when it is 0


@pytest.mark.parametrize("factor", ["AdjTwMa", "AdjFASt"])
def test_a_tower_adjustment_factor_of_zero_is_refused_naming_it(deck, tmp_path, factor):
    """Issue 41: ``AdjFASt = 0`` was refused as "TMassDen and TwFAStif must be > 0", naming neither
    the factor nor its line."""
    _edit(deck / "oc4semi_ElastoDyn_tower.dat", factor, "0.0")
    msg = _refused(deck / FST, tmp_path, factor, "oc4semi_ElastoDyn_tower.dat", "must be > 0")
    assert "line" in msg


@pytest.mark.parametrize("file, key, value, rows", [
    ("oc4semi_ElastoDyn_tower.dat", "NTwInpSt", "12", 11),
    ("oc4semi_ElastoDyn_tower.dat", "NTwInpSt", "5", 11),
    ("oc4semi_ElastoDyn_blade.dat", "NBlInpSt", "60", 49),
    ("oc4semi_HydroDyn.dat", "NMembers", "17", 16),
    ("oc4semi_HydroDyn.dat", "NMembers", "3", 16),
])
def test_a_table_whose_count_disagrees_with_its_rows_is_refused_naming_both(deck, tmp_path, file, key, value, rows):
    """Issue 41: a count larger than its table made openfast-io fail with its own IndexError, a smaller
    one read the next section as rows; refused before reading, naming the file, the key, its line and
    the rows found."""
    _edit(deck / file, key, value)
    msg = _refused(deck / FST, tmp_path, f"{file}, line", f"{key} = {value} but the",
                   f"table below it has {rows} rows")
    assert "Error" not in msg  # no reader's exception text


def test_a_wind_beyond_the_controllers_schedule_is_listed(deck, tmp_path):
    """Issue 41: ``HWindSpeed = 30`` (above the 5-MW's cut-out) took C_T at the deck's initial rotor
    speed and pitch, 1.33 MN of thrust, without a word. Now the operating point is the controller's
    (issue 42: region 3, the blades pitched to hold rated power, a few hundred kN), and a wind beyond
    the controller's own schedule (its PS_WindSpeeds end at 25 m/s) is said, naming it, since
    DISCON.IN holds no cut-out; at the deck's own 11.4 m/s nothing is said."""
    assert not any("beyond the controller's schedule" in x
                   for x in write_config(DECK / FST, tmp_path / "a.toml").left_out)
    _edit(deck / "oc4semi_InflowWind.dat", "HWindSpeed", "30.0")
    imp = write_config(deck / FST, tmp_path / "b.toml")
    hit = [x for x in imp.left_out if "beyond the controller's schedule" in x]
    assert hit and "PS_WindSpeeds (line" in hit[0] and "rotor.cut_out" in hit[0], imp.left_out
    note = next(x for x in imp.notes if "the rotor at" in x)
    assert "region 3" in note
    thrust = float(re.search(r"thrust ([0-9.e+]+) N", note).group(1))
    assert 1e5 < thrust < 4e5  # the pitched rotor's, not the 1.33 MN of the initial state


@pytest.mark.parametrize("line, cut, table, need", [
    (8, 6, "line types", "10 (Name … CaAx)"),
    (13, 4, "points", "9 (ID … CA)"),
    (22, 5, "lines", "7 (Line … Outputs)"),
])
def test_a_moordyn_row_cut_short_is_refused_naming_its_line_and_table(deck, tmp_path, line, cut, table, need):
    """Issue 41: a short MoorDyn row failed inside openfast-io with its own IndexError text."""
    path = deck / "oc4semi_MoorDyn.dat"
    rows = path.read_text().splitlines()
    rows[line - 1] = " ".join(rows[line - 1].split()[:cut])
    path.write_text("\n".join(rows) + "\n")
    msg = _refused(deck / FST, tmp_path, f"oc4semi_MoorDyn.dat, line {line}: a row of {cut} values in the {table} "
                   f"table, which needs {need}")
    assert "Error" not in msg


@pytest.mark.parametrize("file, name, value, needles", [
    ("oc4semi_ElastoDyn.dat", "NacYaw", "30.0", ["NacYaw (line", "= 30.0° (the rotor yawed off the wind"]),
    ("oc4semi_HydroDyn.dat", "ExctnMod", "0", ["ExctnMod (line", "= 0 (no wave excitation in the deck"]),
    ("oc4semi_HydroDyn.dat", "RdtnMod", "0", ["RdtnMod (line", "= 0 (no radiation memory in the deck"]),
    ("oc4semi_SeaState.dat", "WvLowCOff", "2.0", ["WvLowCOff (line", "2 … 3.2 rad/s: OpenFAST's sea keeps only that band"]),
    ("oc4semi_SeaState.dat", "WvHiCOff", "0.3", ["0.111527 … 0.3 rad/s", "of the JONSWAP's variance"]),
])
def test_the_hostile_rounds_silent_losses_are_listed(deck, tmp_path, file, name, value, needles):
    """Issue 41, second hostile round: values the deck sets that the configuration did not represent
    and did not list (a yawed nacelle, no wave excitation or radiation memory in the deck, a sea cut
    to a band by SeaState's cut-offs, a rated power that is not a number) are listed, naming the file
    and line; at the deck's own values none of them is."""
    if file.endswith(".IN"):
        path = deck / file
        path.write_text(path.read_text().replace("5.00000e+06         ! VS_RtPwr", f"{value}         ! VS_RtPwr"))
    else:
        _edit(deck / file, name, value)
    imp = write_config(deck / FST, tmp_path / "a.toml")
    assert any(all(n in x for n in needles) for x in imp.left_out), imp.left_out
    base = write_config(DECK / FST, tmp_path / "b.toml").left_out
    assert not any(needles[0] in x for x in base)


def test_an_empty_wave_band_is_refused(deck, tmp_path):
    _edit(deck / "oc4semi_SeaState.dat", "WvLowCOff", "3.5")
    _refused(deck / FST, tmp_path, "oc4semi_SeaState.dat: WvLowCOff (line", "= 3.5 and WvHiCOff = 3.2 rad/s are not allowed")


@pytest.mark.parametrize("damage, needle", [
    (lambda p: p.write_bytes(p.read_bytes().replace(b"(degrees)", "(°)".encode("latin-1"), 1)),
     "byte 0xb0 is not UTF-8"),
    (lambda p: p.write_bytes(b"\x00\x01\x02" * 400), "not a text file (NUL bytes)"),
    (lambda p: p.write_text("\n\n   \n"), "the ElastoDyn file is empty"),
])
def test_a_file_that_is_not_utf8_text_is_refused_naming_it(deck, tmp_path, damage, needle):
    """Hostile: a Latin-1 byte (which OpenFAST reads, openfast-io not), a binary file and a blank one
    were read as another version's layout or failed with a UnicodeDecodeError's text."""
    damage(deck / "oc4semi_ElastoDyn.dat")
    msg = _refused(deck / FST, tmp_path, "oc4semi_ElastoDyn.dat", needle)
    assert "Error" not in msg


def test_a_shifted_file_is_refused_naming_where_the_reader_stopped(deck, tmp_path):
    """A deleted line shifts every value after it: openfast-io stops on a value of the wrong kind,
    and the message names the last parameter it read, its line and the line it stopped at, not the
    reader's own exception text."""
    _edit(deck / "oc4semi_HydroDyn.dat", "NJoints", "28")  # one joint row more than the count
    msg = _refused(deck / FST, tmp_path, "oc4semi_HydroDyn.dat: not OpenFAST v4's HydroDyn layout",
                   "stopped reading it after", "(line")
    assert "Error" not in msg


def test_a_rated_power_that_is_not_a_number_is_refused_naming_its_line(deck, tmp_path):
    """The deck's controller runs at constant power (VS_ConstPower = 1), so its rated torque is
    VS_RtPwr / (VS_GenEff ω_rated): a VS_RtPwr that is not a number is refused (it had been listed
    while C_T was read at the initial state)."""
    path = deck / "oc4semi_DISCON.IN"
    path.write_text(path.read_text().replace("5.00000e+06         ! VS_RtPwr", "fiveMW         ! VS_RtPwr"))
    _refused(deck / FST, tmp_path, "oc4semi_DISCON.IN, line 88: VS_RtPwr = 'fiveMW' is not allowed")


def test_a_mooring_line_too_short_for_its_ends_is_refused_naming_it(deck, tmp_path):
    """Issue 41 (a hostile round's leftover): a line shorter than its ends' distance pulls the platform
    off at rest, and MoorPy's linearisation of that unbalanced system had been refused as an
    asymmetric stiffness; now the line is named with its ends' distance and its length."""
    path = deck / "oc4semi_MoorDyn.dat"
    rows = path.read_text().splitlines()
    k = next(i for i, ln in enumerate(rows) if ln.split()[:2] == ["1", "chain"])
    rows[k] = rows[k].replace("835.5000", "790.0000")
    path.write_text("\n".join(rows) + "\n")
    msg = _refused(deck / FST, tmp_path, "line 1's ends are 818.2 m apart against its unstretched length 790 m")
    assert "not a mooring in balance at rest" in msg and "symmetric" not in msg


def test_a_platform_that_would_sink_is_refused_naming_its_volume(deck, tmp_path):
    """Issue 41 (a hostile round's leftover): PtfmVol0 = 1 m³ under a 13,473 t platform had been imported
    with a note of a −2e6 % imbalance."""
    _edit(deck / "oc4semi_HydroDyn.dat", "PtfmVol0", "1.0")
    _refused(deck / FST, tmp_path, "PtfmVol0 (line", "not a floating platform")
