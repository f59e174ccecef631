"""Issue 41: the decks users have today: ROSCO's published OpenFAST v5 deck (IEA-15-240-RWT on the
UMaine VolturnUS-S, from the ``rosco`` 2.10.6 package the set-up installs apart, with its WAMIT
files) read by openfast-io 5.0, beside the v4 deck of ``tests/test_openfast.py`` read by
openfast-io 4.1; the version recognised from the main file itself; mixed and older decks refused.
"""

from __future__ import annotations

import logging
import math
import shutil
import sys
from pathlib import Path

import pytest

from semisub.config import load_config
from semisub.errors import ConfigError
from semisub.openfast import deck_version, import_openfast, read_deck, write_config
from semisub.sea.spectrum import iec_peak_enhancement

from .test_openfast import DECK as V4_DECK
from .test_openfast import FST as V4_FST
from .test_openfast import _edit

CASES = Path(sys.prefix) / "rosco-2.10" / "Examples" / "Test_Cases" / "IEA-15-240-RWT"
NAME = "IEA-15-240-RWT-UMaineSemi"
IEA = CASES / NAME / f"{NAME}.fst"


@pytest.fixture(scope="module")
def iea():
    assert IEA.is_file(), f"{IEA}: ROSCO's decks are installed by `make` (rosco 2.10.6 into .venv/rosco-2.10)"
    return IEA


@pytest.fixture
def iea_copy(tmp_path, iea) -> Path:
    """A copy of the deck to damage (its linearisation outputs left behind), with the turbine's shared
    folder it names by ``../IEA-15-240-RWT/``."""
    dest = tmp_path / "cases"
    shutil.copytree(iea.parent, dest / NAME, ignore=shutil.ignore_patterns("linearizations"))
    shutil.copytree(CASES / "IEA-15-240-RWT", dest / "IEA-15-240-RWT")
    return dest / NAME / IEA.name


@pytest.fixture(scope="module")
def imported(tmp_path_factory, iea):
    out = tmp_path_factory.mktemp("iea") / "iea.toml"
    return write_config(iea, out), out


def test_the_version_is_read_from_the_main_file_itself(iea):
    assert deck_version(iea) == "v5"
    assert deck_version(V4_DECK / V4_FST) == "v4"


def test_rosco_s_v5_iea15_deck_imports_and_says_which_reader_read_it(iea, tmp_path, caplog):
    """The deck refused before ("openfast-io 4.1.2 … cannot read it": invalid literal for int() with
    base 10: '99999.0') imports; stderr says it is a v5 deck and which openfast-io read it; every
    number names its file and line, as for a v4 deck."""
    with caplog.at_level(logging.INFO, logger="semisub.openfast"):
        imp = write_config(iea, tmp_path / "iea.toml")
    assert any("an OpenFAST v5 deck, read by openfast-io 5." in r.getMessage() for r in caplog.records)
    deck = read_deck(iea)
    ed = deck["ElastoDyn"]
    assert imp.values["platform"]["mass"] == ed.number("PtfmMass") == 17838000.0
    assert imp.sources["platform.mass"] == f"{NAME}_ElastoDyn.dat: PtfmMass (line 90)"
    assert imp.values["wind"]["mean_speed"] == deck["InflowWind"].number("HWindSpeed")
    assert "# read by openfast-io 5." in (tmp_path / "iea.toml").read_text()


def test_the_v5_decks_default_peak_shape_is_openfasts(imported):
    """Issue 41's finding: ``WavePkShp = DEFAULT`` on this deck (Hs 1.1 m, Tp 8.52 s: Tp/√Hs = 8.1)
    is OpenFAST's IEC rule, γ = 1 (Pierson–Moskowitz), not semisub's 3.3 (+14 % uncontrolled pitch)."""
    imp, _ = imported
    sea = imp.values["sea"]
    assert (sea["significant_wave_height"], sea["peak_period"]) == (1.1, 8.52)
    assert sea["peak_enhancement"] == iec_peak_enhancement(1.1, 8.52) == 1.0
    assert "WavePkShp (line 23) = DEFAULT" in imp.sources["sea.peak_enhancement"]


def test_the_imported_v5_configuration_designs_in_every_segment(imported):
    """What the importer writes runs in the commands the README names for it: the configuration
    loads, and its starting design is made at every segment (the v4 IEA-15 deck's was refused at
    segment 4 once: issue 45)."""
    from semisub import design_segment, segment_model

    _, out = imported
    cfg = load_config(out)
    for seg in range(1, cfg.sea.segments + 1):
        model = segment_model(load_config(out, [f"sea.segment={seg}"]))
        design = design_segment(model)
        assert all(z.real < 0 for z in design.imsc.closed_loop_applied)
    freqs = {m.label: abs(m.eigenvalue) / (2 * math.pi) for m in model.basis.modes}
    assert 0.4 < freqs["elastic 1"] < 0.6  # the tower's first fore-aft mode on the floating platform, Hz


def test_a_v5_deck_naming_a_v4_file_is_refused_naming_both_layouts(iea_copy, tmp_path):
    """Mixed versions within one deck: a v5 main file naming a v4 ElastoDyn file (read by position,
    it failed on another line's value with openfast-io's own text) is refused before it is read."""
    shutil.copyfile(V4_DECK / "oc4semi_ElastoDyn.dat", iea_copy.parent / f"{NAME}_ElastoDyn.dat")
    with pytest.raises(ConfigError) as err:
        write_config(iea_copy, tmp_path / "x.toml")
    msg = str(err.value)
    assert f"{NAME}_ElastoDyn.dat: an ElastoDyn file of OpenFAST v4's layout (no PitchDOF line) in an OpenFAST " \
           "v5 deck" in msg and "\n" not in msg
    assert not (tmp_path / "x.toml").exists()


def test_a_v4_deck_naming_a_v5_file_is_refused(tmp_path, iea):
    deck = tmp_path / "deck"
    shutil.copytree(V4_DECK, deck, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    shutil.copyfile(iea.parent / f"{NAME}_SeaState.dat", deck / "oc4semi_SeaState.dat")
    with pytest.raises(ConfigError, match=r"oc4semi_SeaState.dat: an SeaState file of OpenFAST v5's layout "
                                          r"\(a WvCrntMod line\) in an OpenFAST v4 deck"):
        import_openfast(deck / V4_FST, tmp_path / "x.toml")


def test_an_older_deck_is_refused_naming_the_versions_read(tmp_path):
    """A main file of OpenFAST v3 or earlier (no CompSeaSt: SeaState came with v4) is refused naming
    what it lacks, not read by position."""
    deck = tmp_path / "deck"
    shutil.copytree(V4_DECK, deck, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    fst = deck / V4_FST
    fst.write_text("\n".join(ln for ln in fst.read_text().splitlines() if " CompSeaSt " not in f" {ln} ") + "\n")
    with pytest.raises(ConfigError, match="v3 or earlier .no CompSeaSt line.*semisub reads v4 and v5 decks"):
        import_openfast(fst, tmp_path / "x.toml")


def test_a_v4_deck_without_openfast_io_4_beside_5_says_how_to_install_it(tmp_path, monkeypatch):
    monkeypatch.setenv("SEMISUB_OPENFAST_IO_V4", str(tmp_path / "nowhere"))
    with pytest.raises(ConfigError, match=r"an OpenFAST v4 deck is read by openfast-io 4.1, which is not installed "
                                          r"beside 5.0 in .*nowhere: pip install --no-deps --target"):
        import_openfast(V4_DECK / V4_FST, tmp_path / "x.toml")


@pytest.mark.parametrize("file, name, value, needles", [
    (f"{NAME}_SeaState.dat", "WaveDirMod", "1", ["WaveDirMod (line", "directional spreading"]),
    ("../IEA-15-240-RWT/IEA-15-240-RWT_InflowFile.dat", "PropagationDir", "180.0", ["PropagationDir (line", "taken as wind.direction"]),
])
def test_what_a_v5_deck_sets_that_semisub_does_not_model_is_listed(iea_copy, tmp_path, file, name, value, needles):
    _edit(iea_copy.parent / file, name, value)
    imp = write_config(iea_copy, tmp_path / "x.toml")
    assert any(all(n in x for n in needles) for x in imp.left_out), imp.left_out


def test_a_damaged_v5_tower_table_is_refused_naming_its_count(iea_copy, tmp_path):
    """Hostile: the tower file's station count disagrees with its table (openfast-io's IndexError
    text reached the user before)."""
    tower = iea_copy.parent / f"{NAME}_ElastoDyn_tower.dat"
    _edit(tower, "NTwInpSt", "40")
    with pytest.raises(ConfigError) as err:
        write_config(iea_copy, tmp_path / "x.toml")
    assert "NTwInpSt" in str(err.value) and "\n" not in str(err.value)


def _published_decks() -> list[Path]:
    return sorted(p for p in (CASES.parent).rglob("*.fst") if "linearizations" not in p.parts)


@pytest.mark.parametrize("fst", _published_decks(), ids=lambda p: p.stem)
def test_every_deck_rosco_publishes_imports_or_is_refused_saying_why(fst, tmp_path):
    """Acceptance (issue 41): each of ROSCO 2.10.6's example decks either imports (the IEA-15
    UMaineSemi) or is refused in one line that says what semisub cannot represent (a land-based
    turbine, a monopile's substructure, a tidal turbine, a main file of neither layout), never with a
    reader's exception text, and nothing is written."""
    out = tmp_path / "x.toml"
    if fst.name == IEA.name:
        write_config(fst, out)
        assert out.is_file()
        return
    with pytest.raises(ConfigError) as err:
        write_config(fst, out)
    msg = str(err.value)
    assert "\n" not in msg and not any(e in msg for e in ("ValueError", "IndexError", "TypeError", "KeyError")), msg
    assert any(why in msg for why in ("land-based", "substructure", "hydrokinetic", "neither OpenFAST v5")), msg
    assert not out.exists()


@pytest.mark.parametrize("name, value, needle", [
    ("NRotors", "0", "NRotors (line 17) = 0 is not allowed: semisub models one rotor (NRotors = 1)"),
    ("MirrorRotor", "maybe", "MirrorRotor"),
])
def test_a_v5_main_files_rotor_switches_are_checked(iea_copy, tmp_path, name, value, needle):
    """Hostile: ``NRotors = 0`` imported a normal rotor and ``MirrorRotor = maybe`` was taken as F."""
    _edit(iea_copy, name, value)
    with pytest.raises(ConfigError) as err:
        write_config(iea_copy, tmp_path / "x.toml")
    assert needle in str(err.value) and "\n" not in str(err.value), str(err.value)
    assert not (tmp_path / "x.toml").exists()
