"""Issue 41: the key-by-key table of what the OpenFAST import does with every key of a deck
(:mod:`semisub.deck_keys`): every key of the two acceptance decks (the v4 OC4 deck, ROSCO's v5
IEA-15 UMaineSemi deck) has exactly one row; every key the importer reads is a ``read`` row and
every ``read`` row names a key the importer's code reads; a ``listed`` row is listed exactly when its
value leaves the neutral one; HydroDyn's coefficients are listed only where a member uses them;
docs/openfast-keys.md is the table."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

import semisub.openfast as of
from semisub import deck_keys
from semisub.deck_keys import ROWS, is_neutral, row_for, unmodelled

from .test_openfast import DECK as V4_DECK
from .test_openfast import FST as V4_FST
from .test_openfast import _edit
from .test_openfast_v5 import IEA

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def decks(tmp_path_factory):
    """Both acceptance decks imported, each file as the importer left it (with the keys it read)."""
    out = {}
    seen = {}
    original = of.read_deck

    def capture(fst):
        seen["deck"] = original(fst)
        return seen["deck"]
    mp = pytest.MonkeyPatch()
    mp.setattr(of, "read_deck", capture)
    try:
        for name, fst in (("v4", V4_DECK / V4_FST), ("v5", IEA)):
            imp = of.write_config(fst, tmp_path_factory.mktemp(name) / "c.toml")
            deck = seen["deck"]
            files = [x for x in deck.values() if isinstance(x, of._File)] + deck["ElastoDynBlade"]
            out[name] = (files, imp)
    finally:
        mp.undo()
    return out


def test_every_key_of_both_decks_has_exactly_one_row(decks):
    for name, (files, _) in decks.items():
        for f in files:
            assert f.kind in deck_keys.KINDS, f"{name}: {f.kind} has no table"
            for key in f.values:
                hits = [r for r in ROWS if r.kind == f.kind and r.matches(key)]
                assert len(hits) == 1, f"{name} {f.path.name}: {key} matches {len(hits)} rows"


def test_every_key_the_importer_reads_is_a_read_row(decks):
    for name, (files, _) in decks.items():
        for f in files:
            for key in f.values.read:
                assert row_for(f.kind, key).fate == "read", f"{name} {f.path.name}: {key} is read, table says otherwise"


def test_every_read_row_names_a_key_the_importers_code_reads():
    """The reverse: a row cannot claim a key is read that no line of the importer names."""
    source = (ROOT / "src" / "semisub" / "openfast.py").read_text()
    for r in ROWS:
        if r.fate != "read":
            continue
        for p in r.patterns:
            stem = re.split(r"[?*\[]", p)[0].rstrip("(")
            assert re.search(rf"[\"'(]{re.escape(stem)}", source), f"{r.kind}: {p} is said to be read"


def _moved(neutral):
    if isinstance(neutral, bool):
        return not neutral
    if isinstance(neutral, list):
        return [1]
    return neutral + 0.5


def test_a_listed_key_is_listed_exactly_when_its_value_leaves_the_neutral_one(decks):
    files, _ = decks["v5"]
    seen = 0
    for f in files:
        for key, value in f.values.items():
            row = row_for(f.kind, key)
            if row.fate != "listed":
                continue
            seen += 1
            assert unmodelled(f.kind, "x", {key: row.neutral}) == []
            lines = unmodelled(f.kind, "x", {key: _moved(row.neutral)})
            assert len(lines) == 1 and f"x: {key} = " in lines[0] and "left out" in lines[0], lines
            if isinstance(value, list) and value and not isinstance(row.neutral, list):  # a column: any one entry
                column = [row.neutral] * len(value)
                column[-1] = _moved(row.neutral)
                assert len(unmodelled(f.kind, "x", {key: column})) == 1
    assert seen > 30


def test_neutral_values_compare_as_openfast_reads_them():
    assert is_neutral("False", False) and is_neutral("f", False) and not is_neutral("True", False)
    assert is_neutral(0, 0.0) and is_neutral("0.0", 0) and not is_neutral("1e-3", 0)
    assert is_neutral([], 1.0) and is_neutral([1.0, 1], 1.0) and not is_neutral([1.0, 0.9], 1.0)
    assert is_neutral([], []) and not is_neutral([3], [])
    assert not is_neutral("DEFAULT", 0)  # a word where a number belongs is not neutral


def test_a_key_the_table_does_not_know_is_listed_as_not_read():
    """Hostile: a newer OpenFAST's key (openfast-io reads it, semisub's table has no row)."""
    lines = unmodelled("SeaState", "s.dat", {"WaveHs": 2.0, "WaveFutureMod": 3})
    assert lines == ["s.dat: WaveFutureMod = 3 is not read (semisub's table of SeaState keys does not know it)"]


def test_a_deck_value_left_out_reaches_the_import_list(tmp_path):
    """Through the import: stretched wave kinematics (WaveStMod), a second fore-aft tower mode
    switched off (TwFADOF2) and a lateral nacelle offset (NacCMyn) are listed naming the file and
    the value; the deck as published lists none of them."""
    dest = tmp_path / "deck"
    shutil.copytree(V4_DECK, dest, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    plain = of.write_config(dest / V4_FST, tmp_path / "a.toml").left_out
    assert not any(k in x for x in plain for k in ("WaveStMod", "TwFADOF2", "NacCMyn"))
    _edit(dest / "oc4semi_SeaState.dat", "WaveStMod", "1")
    _edit(dest / "oc4semi_ElastoDyn.dat", "TwFADOF2", "False")
    _edit(dest / "oc4semi_ElastoDyn.dat", "NacCMyn", "0.5")
    left = of.write_config(dest / V4_FST, tmp_path / "b.toml").left_out
    for start in ("oc4semi_SeaState.dat: WaveStMod = 1 — ", "oc4semi_ElastoDyn.dat: TwFADOF2 = False — ",
                  "oc4semi_ElastoDyn.dat: NacCMyn = 0.5 — "):
        assert sum(x.startswith(start) for x in left) == 1, (start, left)


def _member_coefficient(path: Path, member: int, column: int, value: str) -> None:
    """Set one entry of HydroDyn's member-based cylindrical coefficient table (column 0 the ID)."""
    lines = path.read_text().splitlines()
    start = next(k for k, ln in enumerate(lines) if "MEMBER-BASED CYLINDRICAL" in ln)
    for k in range(start + 4, len(lines)):
        parts = lines[k].split()
        if parts and parts[0] == str(member):
            parts[column] = value
            lines[k] = "   ".join(parts)
            break
    path.write_text("\n".join(lines) + "\n")


def test_a_coefficient_is_listed_only_where_hydrodyn_applies_it(tmp_path):
    """The dynamic-pressure factor Cp acts on strip-theory members only: moved on a potential-flow
    member (OC4's member 1, PropPot True) nothing is listed; on a strip-theory brace (member 8) it is.
    The simple table's zeros are not listed while every member uses the member-based one."""
    dest = tmp_path / "deck"
    shutil.copytree(V4_DECK, dest, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    hd = dest / "oc4semi_HydroDyn.dat"
    _member_coefficient(hd, 1, 9, "0.5")  # MemberCp1 of the centre column
    left = of.write_config(dest / V4_FST, tmp_path / "a.toml").left_out
    assert not any("Cp" in x for x in left), [x for x in left if "Cp" in x]
    _member_coefficient(hd, 8, 9, "0.5")
    left = of.write_config(dest / V4_FST, tmp_path / "b.toml").left_out
    hits = [x for x in left if "CylMemberCp1" in x]
    assert len(hits) == 1 and "= [0.5, 1.0]" in hits[0], left


def test_the_docs_table_is_the_modules():
    assert (ROOT / "docs" / "openfast-keys.md").read_text() == deck_keys.markdown() + "\n"
