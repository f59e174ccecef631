"""An OpenFAST deck as a semisub configuration (``semisub import-openfast``, issue 26).

The deck's files are read by openfast-io (the field's reader of OpenFAST input files): a v5 deck by
openfast-io 5.0, a v4.0–4.1 deck by openfast-io 4.1 installed beside it (:data:`V4_SIDE`), the
version recognised from the main file's own keys (:func:`deck_version`).  Every scalar semisub
takes is checked against the file's own line naming it, each module file's layout against the
deck's version (:data:`V5_MARKERS`) and each counted table against its count (:data:`TABLES`):
openfast-io reads by position, so a file of another version or a miscounted table would
otherwise be read silently wrong or fail with the reader's own text.  What is taken, from where:

* ElastoDyn: the platform's mass, centre of mass and inertias about it; the rigid DOFs switched
  on among surge, heave and pitch (semisub's model is the fore-aft plane); the tower's base and top
  heights and its structural damping; the tower file's distributed mass and fore-aft stiffness
  times their adjustment factors (``superstructure.sections``); the rotor–nacelle assembly as the
  tip body: hub, nacelle, yaw bearing and blades (integrated from the blade file as ElastoDyn
  does, over ``BldNodes`` elements at their midpoints) at their centre of mass, with the inertia
  about it (the rotor's about a lateral axis is half its polar inertia; the nacelle a point mass
  in pitch, as in ElastoDyn).
* The main file and SeaState: gravity, water density and depth (the same in both, or refused),
  and the sea state's Hs and Tp as a JONSWAP sea.
* HydroDyn: the WAMIT files of ``PotFile`` with ``WAMITULEN`` and the reference point, the
  displaced volume, the added linear stiffness (into the mooring stiffness, both linear restoring
  about O), the mean drift file on request (``MnDrift``/``NewmanApp`` 8 or 9), and the members as
  ``platform.members`` (ends, diameter, drag and added-mass coefficients from the simple,
  depth-based (at the member's mid-depth) or member-based tables, the joints' axial drag on the
  ends, ``MDivSize`` as the strip length, ``PropPot``).
* MoorDyn or MAP++: the lines linearised by MoorPy about the undisplaced platform (its analytic
  Jacobian of the lines' force, about the reference point).
* HydroDyn's AddBLin and AddBQuad as the platform's linear and quadratic damping; InflowWind's
  steady wind and ROSCO's rotor performance table as ``[wind]``.
* The deck at rest as ``platform.static_load``: the buoyancy (WAMIT body and strip-theory
  members), the weights, the lines' force and AddF0 about O (:func:`_static_load`).

Everything else the deck holds (blade and drivetrain flexibility, side-to-side modes, sway, roll
and yaw, the controller's pitch and torque control, second-order wave loads beyond the mean drift)
is listed, one line each, in :attr:`Imported.left_out`.
"""

from __future__ import annotations

import functools
import math
import os
import re
from contextvars import ContextVar
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import deck_keys
from .conventions import RIGID_DOFS
from .errors import ConfigError, SemisubError
from .fileio import fortran_float
from .sea.spectrum import iec_peak_enhancement
from .turbine.rosco import performance_file, read_discon, read_performance_table, schedule_from_discon
from .turbine.rotor import TurbineError, operating_point

@dataclass(frozen=True)
class Reader:
    """Who reads a deck: the OpenFAST version its main file's layout is, and the openfast-io of that
    version (``openfast_io.FAST_reader``), which reads its files by position."""

    version: str
    """``"v5"`` or ``"v4"``."""
    module: Any
    """That openfast-io's ``FAST_reader`` module."""
    label: str
    """``openfast-io 5.0.0 (OpenFAST v5 input files)``: what the messages name."""


V5_KEYS = ("ModCoupling", "NRotors", "CompSoil", "MirrorRotor")
"""Main-file keys OpenFAST v5 added: a main file naming any of them is a v5 deck."""
V4_SIDE = "openfast-io-4"
"""The folder under the environment's prefix (``sys.prefix``) that holds openfast-io 4.1 beside the
installed 5.0 (``make`` puts it there: ``pip install --no-deps --target .venv/openfast-io-4
openfast-io==4.1.2``; ``$SEMISUB_OPENFAST_IO_V4`` names another): a package cannot be installed
twice under one name, and each version reads only its own layout."""

_READER: "ContextVar[Reader | None]" = ContextVar("semisub_openfast_reader", default=None)
"""The reader of the deck being imported (set by :func:`read_deck`), named by every message."""


def _reader_label() -> str:
    r = _READER.get()
    return r.label if r is not None else "openfast-io"


def _deck_version() -> str:
    r = _READER.get()
    return r.version if r is not None else "v4 or v5"


def deck_version(fst: Path) -> str:
    """The OpenFAST version of a main input file's layout, from its own lines: ``"v5"`` where it names
    a key v5 added (:data:`V5_KEYS`), ``"v4"`` where it names ``CompSeaSt`` (v4.0 on) and none of
    them; an older layout is refused, naming what it lacks."""
    check_text(fst, "main input")
    names = set(_named_lines(fst))
    if not {_key("TMax"), _key("CompElast")} <= names:
        raise DeckError(f"{fst}: not an OpenFAST main input file (no TMax and CompElast lines): give the deck's .fst")
    v5 = [k for k in V5_KEYS if _key(k) in names]
    if v5 and _key("CompSeaSt") in names:
        return "v5"
    if v5:
        raise DeckError(f"{fst}: a main input file naming {v5[0]} (OpenFAST v5) but no CompSeaSt line: neither "
                        "OpenFAST v5's layout nor v4's, which both have it; semisub reads v4 and v5 decks")
    if _key("CompSeaSt") in names:
        return "v4"
    raise DeckError(f"{fst}: an OpenFAST main input file of v3 or earlier (no CompSeaSt line, none of "
                    f"{', '.join(V5_KEYS)}): semisub reads v4 and v5 decks; convert it with OpenFAST's own "
                    "input-file conversion first")


def reader_for(version: str, fst: Path) -> Reader:
    """The openfast-io that reads a deck of ``version``: the installed 5.0 for v5, the 4.1 beside it
    (:data:`V4_SIDE`) for v4; refused, saying how to install it, where that version is missing."""
    from importlib.metadata import PackageNotFoundError, version as installed

    if version == "v5":
        try:
            got = installed("openfast-io")
        except PackageNotFoundError:
            got = None
        if got is None or not got.startswith("5."):
            raise DeckError(f"{fst}: an OpenFAST v5 deck is read by openfast-io 5.0 ("
                            + ("not installed" if got is None else f"{got} is installed")
                            + "): pip install 'semisub[openfast]'")
        import openfast_io.FAST_reader as fr

        return Reader("v5", fr, f"openfast-io {got} (OpenFAST v5 input files)")
    module, got = _side_v4(fst)
    return Reader("v4", module, f"openfast-io {got} (OpenFAST v4.0–4.1 input files)")


@functools.lru_cache(maxsize=1)
def side_v4_modules(where: str) -> tuple[dict[str, Any], str]:
    """openfast-io 4.1's ``FAST_reader`` and ``FAST_writer`` from the folder ``where`` (by name),
    imported apart from the installed openfast-io, and its version: its package is put in
    ``sys.modules`` for the import only (its modules import each other by absolute name then, and
    hold each other from then on), and the installed one restored."""
    import importlib
    import sys

    dist = sorted(Path(where).glob("openfast_io-*.dist-info"))
    got = dist[-1].name[len("openfast_io-"):-len(".dist-info")] if dist else "?"

    def ours() -> list[str]:
        return [k for k in sys.modules if k == "openfast_io" or k.startswith("openfast_io.")]

    saved = {k: sys.modules.pop(k) for k in ours()}
    sys.path.insert(0, where)
    try:
        modules = {name: importlib.import_module(f"openfast_io.{name}") for name in ("FAST_reader", "FAST_writer")}
    finally:
        sys.path.remove(where)
        for k in ours():
            del sys.modules[k]
        sys.modules.update(saved)
    return modules, got


def _side_v4(fst: Path) -> tuple[Any, str]:
    import sys

    where = Path(os.environ.get("SEMISUB_OPENFAST_IO_V4") or Path(sys.prefix) / V4_SIDE)
    dist = sorted(where.glob("openfast_io-4.1*.dist-info"))
    if not (where / "openfast_io" / "FAST_reader.py").is_file() or not dist:
        raise DeckError(f"{fst}: an OpenFAST v4 deck is read by openfast-io 4.1, which is not installed beside "
                        f"5.0 in {where}: pip install --no-deps --target {where} openfast-io==4.1.2 (make does), "
                        "or convert the deck to v5")
    modules, got = side_v4_modules(str(where))
    return modules["FAST_reader"], got
PLANAR = ("surge", "heave", "pitch")
ED_DOFS = {"surge": "PtfmSgDOF", "sway": "PtfmSwDOF", "heave": "PtfmHvDOF", "roll": "PtfmRDOF",
           "pitch": "PtfmPDOF", "yaw": "PtfmYDOF"}
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(\(\d+\))?$")


class DeckError(ConfigError):
    """A deck semisub cannot import: one line naming the file (and line or parameter)."""


@dataclass
class Imported:
    """A configuration read from a deck: ``values`` (the nested TOML tables), ``sources`` (dotted
    key → the deck's file and parameter), and what the deck holds that semisub does not model."""

    values: dict[str, Any]
    sources: dict[str, str]
    left_out: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    files: tuple[Path, ...] = ()
    """Every file of the deck that was read (never to be overwritten by the configuration)."""


# ---------------------------------------------------------------- reading, checked by name

def _named_lines(path: Path) -> dict[str, tuple[int, str]]:
    """Each ``value NAME - description`` line of an OpenFAST input file: NAME → (line number, value)."""
    out: dict[str, tuple[int, str]] = {}
    for k, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), start=1):
        if k <= 2:
            continue  # the header and the title, free text ("Floating MHK turbine, …" names no MHK)
        parts = line.split()
        if line.lstrip()[:1] in ('"', "'"):  # a quoted value: the name follows its closing quote
            q = line.lstrip()[0]
            head, sep, rest = line.lstrip()[1:].partition(q)
            if sep and " " in head and rest.split() and _NAME.match(rest.split()[0]):
                raise DeckError(f"{path}, line {k}: {rest.split()[0]} = {q}{head}{q}: a path with a space is not read by "
                                f"{_reader_label()}; rename the file or folder")
            parts = [q + head + q] + rest.split() if sep else parts
        if len(parts) >= 2 and _NAME.match(parts[1]) and _key(parts[1]) not in out:
            out[_key(parts[1])] = (k, parts[0])
    return out


def _key(name: str) -> str:
    """A parameter's name with its index unbracketed and its case folded (``BldFile(1)`` and
    ``BldFile1``, ``PLexp`` and ``PLExp`` are one name: OpenFAST reads names so, and its own decks
    and openfast-io's writer spell them both ways)."""
    return name.replace("(", "").replace(")", "").lower()


def _same(token: str, value: Any) -> bool:
    t = token.strip().strip('"').strip("'")
    if isinstance(value, bool):
        return t.lower() in (("true", "t") if value else ("false", "f"))
    if isinstance(value, (int, float, np.integer, np.floating)):
        try:
            x = float(t.replace("D", "E").replace("d", "e"))
        except ValueError:
            return False
        if math.isnan(x) and isinstance(value, (float, np.floating)) and math.isnan(float(value)):
            return True
        return math.isclose(x, float(value), rel_tol=1e-9, abs_tol=1e-12)
    return t == str(value).strip().strip('"').strip("'")


class _Tracked(dict):
    """openfast-io's values of one file, remembering which keys the importer read (the key-by-key
    table's test compares them with the keys it says are read: :mod:`semisub.deck_keys`)."""

    def __init__(self, values: dict[str, Any]) -> None:
        super().__init__(values)
        self.read: set[str] = set()

    def __getitem__(self, key: str) -> Any:
        self.read.add(key)
        return super().__getitem__(key)

    def get(self, key: str, default: Any = None) -> Any:
        self.read.add(key)
        return super().get(key, default)


class _File:
    """One deck file as openfast-io read it, its values checked by name on access."""

    def __init__(self, path: Path, values: dict[str, Any], kind: str) -> None:
        self.path, self.values, self.kind = path, _Tracked(values), kind
        self.lines = _named_lines(path)
        self.tokens = {_key(t) for line in path.read_text(encoding="utf-8", errors="replace").splitlines()
                       for t in line.split() if _NAME.match(t)}

    def __call__(self, name: str, key: str | None = None) -> Any:
        """The value of parameter ``name`` (openfast-io's ``key``), refused unless the file's line
        naming it holds the same value."""
        key = key or name
        if key not in self.values:
            raise DeckError(f"{self.path}: openfast-io has no {name!r}: not an OpenFAST {_deck_version()} {self.kind} file ({_reader_label()})")
        value = self.values[key]
        hit = self.lines.get(_key(name))
        if isinstance(value, np.ndarray) or (isinstance(value, (list, tuple)) and len(value) > 1):
            if _key(name) not in self.tokens:  # a matrix or a list: its name ends its first row
                raise DeckError(f"{self.path}: no line names {name!r}: not an OpenFAST {_deck_version()} {self.kind} file ({_reader_label()})")
            return value
        if hit is None:
            raise DeckError(f"{self.path}: no line names {name!r}: not an OpenFAST {_deck_version()} {self.kind} file ({_reader_label()} "
                            "reads by position, and the layout differs)")
        line, token = hit
        probe = value[0] if isinstance(value, (list, tuple)) and len(value) == 1 else value
        if isinstance(probe, str) and not _same(token, probe):  # a path openfast-io joined to the deck's folder
            t = token.strip().strip('"').strip("'")
            if t and (Path(probe) == Path(t) or str(Path(probe)).endswith(str(Path(t)))):
                return value
            if not t:  # the file gives an empty name (openfast-io joined it to the folder)
                return ""
        if isinstance(probe, bool):
            t = token.strip('"').lower()
            if t not in ("true", "false", "t", "f"):
                raise DeckError(f"{self.path}, line {line}: {name} = {token} is not allowed: True or False "
                                f"({_reader_label()} would read it as False)")
            return t in ("true", "t")  # OpenFAST reads T as True; openfast-io only "true"
        if not isinstance(probe, (list, tuple, np.ndarray)) and not _same(token, probe):
            raise DeckError(f"{self.path}, line {line}: {name} = {token} in the file, but {_reader_label()} read {probe!r}: "
                            f"the {self.kind} file's layout is another OpenFAST version's")
        return value

    def number(self, name: str, key: str | None = None) -> float:
        """:meth:`__call__` of a parameter that must be a finite number (openfast-io returns what it
        cannot parse as the text itself)."""
        return self._finite(name, self(name, key))

    def first(self, name: str) -> float:
        """The first (one body's) value of a per-body list parameter, a finite number or refused."""
        value = self(name)
        return self._finite(name, value[0] if isinstance(value, (list, tuple, np.ndarray)) and len(value) else value)

    def integer(self, name: str) -> int:
        """:meth:`__call__` of a parameter that must be an integer (a switch or a count)."""
        value = self(name)
        if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
            return int(value)
        x = _as_float(value)
        if not (math.isfinite(x) and x == int(x)):
            raise DeckError(f"{self._at(name)}: {name} = {value!r} is not allowed: an integer")
        return int(x)

    def _finite(self, name: str, value: Any) -> float:
        x = _as_float(value)
        if not math.isfinite(x):
            raise DeckError(f"{self._at(name)}: {name} = {value!r} is not a finite number")
        return x

    def _at(self, name: str) -> str:
        return f"{self.path}, line {self.lines.get(_key(name), ('?',))[0]}"

    def where(self, name: str) -> str:
        line = self.lines.get(_key(name), (None,))[0]
        return f"{self.path.name}: {name}" + (f" (line {line})" if line else "")


def _is_default(value: Any) -> bool:
    return isinstance(value, str) and value.strip().strip('"').strip("'").lower() == "default"


def _resolve(base: Path, name: str, what: str, param: str) -> Path:
    if not str(name).strip().strip('"').strip("'"):
        raise DeckError(f"{base}: {param} is empty: it must name {what}")
    p = Path(name)
    p = p if p.is_absolute() else (base.parent / p)
    if p.exists() and not p.is_file():
        raise DeckError(f"{base}: {param} = {name!r} names {p}, which is not a file ({what})")
    if not p.is_file():
        raise DeckError(f"{base}: {param} = {name!r} names {p}, which does not exist ({what})")
    return p


def _bounded_readline(f):
    """openfast-io's ``readline_filterComments`` (the next line that is not empty or a comment),
    refusing the end of the file where openfast-io's loops forever (a MoorDyn file cut short)."""
    while True:
        raw = f.readline()
        if raw == "":
            raise ValueError("the file ends inside a section")
        line = raw.strip()
        if line and line[0] != "!":
            return line


V5_MARKERS = {"ElastoDyn": "PitchDOF", "SeaState": "WvCrntMod", "HydroDyn": "HstMod", "ServoDyn": "PitSpr(1)"}
"""A key each of these files has in OpenFAST v5's layout and not in v4's (the two openfast-io readers'
keys compared): a file of the other version in a deck is refused before it is read by position."""


def _check_layout(path: Path, kind: str) -> None:
    """Refuse a module file whose layout is not its deck's version (a v5 main file naming a v4
    ElastoDyn file: read by position, it would fail on another line's value, or be read wrong)."""
    marker = V5_MARKERS.get(kind)
    reader = _READER.get()
    if marker is None or reader is None:
        return
    v5 = _key(marker) in _named_lines(path)
    if v5 != (reader.version == "v5"):
        found, other = ("v5", "v4") if v5 else ("v4", "v5")
        raise DeckError(f"{path}: an {kind} file of OpenFAST {found}'s layout ({'a' if v5 else 'no'} {marker} line) in "
                        f"an OpenFAST {other} deck: give every file of the deck in one version (OpenFAST's own "
                        "input-file conversion updates a v4 deck to v5)")


TABLES = {"ElastoDyn tower": ("NTwInpSt", "DISTRIBUTED TOWER PROPERTIES"),
          "ElastoDyn blade": ("NBlInpSt", "DISTRIBUTED BLADE PROPERTIES"),
          "HydroDyn": ("NMembers", "MEMBERS")}
"""The tables whose row count a file gives by a key (checked before openfast-io reads them by
position: a count larger than the table made it fail with its own IndexError, a smaller one read
the next section as rows): file kind → (count key, the section's title)."""


def _check_rows(path: Path, kind: str) -> None:
    """Refuse a table whose rows disagree with its count (:data:`TABLES`), naming the file, the key,
    its line and the rows found."""
    from .fileio import is_number

    if kind not in TABLES:
        return
    key, title = TABLES[kind]
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    named = _named_lines(path).get(_key(key))
    start = next((k for k, ln in enumerate(lines) if ln.strip().strip("-").strip().upper() == title), None)
    if named is None or start is None or not is_number(named[1]):
        return  # no such line or section: the reading and the name check say so
    n = float(named[1])
    k = start + 1
    if k < len(lines) and [_key(t) for t in lines[k].split()[1:2]] == [_key(key)]:
        k += 1  # the count's own line opens the section (NMembers)
    while k < len(lines) and lines[k].split() and not is_number(lines[k].split()[0]) and not lines[k].lstrip().startswith("-"):
        k += 1  # the table's header rows: names, units
    first, rows = k, 0
    while k < len(lines) and lines[k].split() and is_number(lines[k].split()[0]):
        rows, k = rows + 1, k + 1
    if rows != n:
        raise DeckError(f"{path}, line {named[0]}: {key} = {named[1]} but the {title.lower()} table below it has "
                        f"{rows} row{'s' if rows != 1 else ''} (from line {first + 1})")


MOORDYN_COLUMNS = {"LINE TYPES": 10, "POINTS": 9, "LINES": 7}
"""The values each row of a MoorDyn table needs (MoorDyn's own columns, the optional ones after
them: line types' Name … CaAx, points' ID … CA, lines' Line … Outputs)."""


def _check_moordyn_rows(path: Path) -> None:
    """Refuse a MoorDyn table row with fewer values than its table's columns, naming the file, the
    line and the table (openfast-io failed with its own IndexError)."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    section = None
    for k, line in enumerate(lines, start=1):
        text = line.strip()
        if text.startswith("---"):
            title = text.strip("-").strip().upper()
            section, header = (title, 0) if title in MOORDYN_COLUMNS else (None, 0)
            continue
        if section is None or not text:
            continue
        header += 1
        if header <= 2:  # the names and the units
            continue
        need = MOORDYN_COLUMNS[section]
        if len(text.split()) < need:
            names = lines[k - header].split()  # the table's column names
            span = f" ({names[0]} … {names[need - 1]})" if len(names) >= need else ""
            raise DeckError(f"{path}, line {k}: a row of {len(text.split())} values in the {section.lower()} table, "
                            f"which needs {need}{span}")


VT_KEYS = {"main input": "Fst", "ElastoDyn": "ElastoDyn", "ElastoDyn tower": "ElastoDynTower",
           "ElastoDyn blade": "ElastoDynBlade", "SeaState": "SeaState", "HydroDyn": "HydroDyn", "MoorDyn": "MoorDyn",
           "MAP++": "MAP", "InflowWind": "InflowWind", "ServoDyn": "ServoDyn"}
"""Where openfast-io keeps each kind of file's values (``fst_vt[...]``)."""


def check_text(path: Path, kind: str) -> None:
    """Refuse a deck file that is empty, blank or not UTF-8 text, naming the first byte that is not
    (openfast-io opens every file as UTF-8: a Latin-1 ``°`` in a comment, which OpenFAST reads, stops it;
    a binary file is not a deck's)."""
    data = path.read_bytes()
    if not data.strip():
        raise DeckError(f"{path}: the {kind} file is empty")
    if b"\0" in data[:4096]:
        raise DeckError(f"{path}: not a text file (NUL bytes): not an OpenFAST {kind} input file")
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise DeckError(f"{path}, line {line}: byte 0x{data[exc.start]:02x} is not UTF-8, which {_reader_label()} reads "
                        "the deck's files as: save the file as UTF-8 (a Latin-1 ° or µ in a comment, say)") from None


def _stopped_at(reader, path: Path, kind: str) -> str:
    """Where openfast-io's reading by position stopped: after the last parameter it had read that the
    file names on a line of its own (``after Foo (line 41), at line 42: '…'``), or ``""``."""
    got = reader.fst_vt.get(VT_KEYS.get(kind, ""), {})
    got = got[-1] if isinstance(got, list) and got else got
    if not isinstance(got, dict) or not got:
        return ""
    named = _named_lines(path)
    last = next(((name, named[_key(name)][0]) for name in reversed(list(got)) if _key(name) in named), None)
    if last is None:
        return ""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    k = next((j for j in range(last[1], len(lines)) if lines[j].strip() and not lines[j].lstrip().startswith("!")
              and not lines[j].lstrip().startswith("---")), None)
    there = f", at line {k + 1}: {lines[k].strip()[:60]!r}" if k is not None else ", at the end of the file"
    return f" after {last[0]} (line {last[1]}){there}"


def _read(reader, method: str, path: Path, kind: str, *args, with_path: bool = True) -> None:
    fr = _READER.get().module  # the FAST_reader module of the deck's version (read_deck set it)
    check_text(path, kind)
    _check_layout(path, kind)
    _check_rows(path, kind)
    if kind == "MoorDyn":
        _check_moordyn_rows(path)
    original = fr.readline_filterComments
    fr.readline_filterComments = _bounded_readline
    try:
        with np.errstate(all="ignore"):
            getattr(reader, method)(*((str(path),) if with_path else ()), *args)
    except Exception:  # noqa: BLE001 - openfast-io raises anything, a bare Exception included
        where = _stopped_at(reader, path, kind)
        raise DeckError(f"{path}: not OpenFAST {_deck_version()}'s {kind} layout: {_reader_label()} stopped reading "
                        f"it{where or ' (it names none of the parameters it read)'}: a line missing, added or "
                        "out of order there or before, or a value of the wrong kind") from None
    finally:
        fr.readline_filterComments = original


def _check_add_f0(path: Path) -> None:
    """HydroDyn's AddF0 as one body's six values, one per line from the line naming it (checked here
    with its line numbers: openfast-io reads the block by position, and a short block, text or a
    Fortran ``D`` there fails inside it with another line's message)."""
    from .config import MAX_STATIC_LOAD
    from .fileio import is_number

    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    first = next((k for k, ln in enumerate(lines) if len(ln.split()) > 1 and _key(ln.split()[1]) == _key("AddF0")), None)
    if first is None:
        return  # no AddF0 line: the layout check names it
    for j in range(6):
        k = first + j
        tokens = lines[k].split() if k < len(lines) else []
        word = tokens[0] if tokens else ""
        where = f"{path}, line {k + 1}"
        numbers = [t for t in tokens if is_number(t)]
        if not tokens or not is_number(word) or (j > 0 and len(numbers) > 1):
            raise DeckError(f"{where}: AddF0 needs six values, one per line from the line naming it (value {j + 1} "
                            f"is {lines[k].strip()[:40]!r})" if k < len(lines) else
                            f"{where}: the file ends inside AddF0 (six values, one per line)")
        if "d" in word.lower():
            raise DeckError(f"{where}: AddF0 value {word!r} has a Fortran D exponent, which {_reader_label()} cannot read "
                            f"in this block: write it with E ({word.lower().replace('d', 'E')})")
        x = float(word)
        if not math.isfinite(x) or abs(x) > MAX_STATIC_LOAD:
            raise DeckError(f"{where}: AddF0 value {word} is not allowed: a finite preload of magnitude at most "
                            f"{MAX_STATIC_LOAD:g} N or N·m")
    after = lines[first + 6].split() if first + 6 < len(lines) else []
    if len(after) == 1 and is_number(after[0]):
        raise DeckError(f"{path}, line {first + 7}: AddF0 has more than six values (one body's preload is six, one "
                        "per line from the line naming it)")


def read_deck(fst: str | os.PathLike) -> dict[str, Any]:
    """The deck's files semisub reads, by openfast-io: ``{"Fst", "ElastoDyn", "ElastoDynTower",
    "ElastoDynBlade", "SeaState", "HydroDyn", "MoorDyn", "MAP", "InflowWind", "ServoDyn"}`` as
    :class:`_File` (None where the deck has none of that module; InflowWind and ServoDyn only with
    aerodynamics)."""
    import logging

    fst = Path(fst)
    if not fst.is_file():
        raise DeckError(f"{fst}: no such OpenFAST main input file")
    reader = reader_for(deck_version(fst), fst)
    _READER.set(reader)
    logging.getLogger(__name__).info("%s: an OpenFAST %s deck, read by %s", fst.name, reader.version,
                                     reader.label.split(" (")[0])
    InputReader_OpenFAST = reader.module.InputReader_OpenFAST
    r = InputReader_OpenFAST()
    r.FAST_InputFile, r.FAST_directory = fst.name, str(fst.parent)
    _read(r, "read_MainInput", fst, "main input", with_path=False)
    vt = r.fst_vt
    out: dict[str, Any] = {"Fst": _File(fst, vt["Fst"], "main input")}
    f = out["Fst"]
    if reader.version == "v5":
        if f("NRotors") != 1:
            raise DeckError(f"{f.where('NRotors')} = {f('NRotors')} is not allowed: semisub models one rotor (NRotors = 1)")
        f("MirrorRotor")  # a flag: refused unless T or F (the rotor's sense has no effect on the fore-aft model)
    if f("CompElast") not in (1, 2):
        raise DeckError(f"{fst}: CompElast = {f('CompElast')} is not allowed: semisub reads ElastoDyn (1 or 2)")
    ed_path = _resolve(fst, f("EDFile"), "the ElastoDyn file", "EDFile")
    _read(r, "read_ElastoDyn", ed_path, "ElastoDyn")
    ed = out["ElastoDyn"] = _File(ed_path, vt["ElastoDyn"], "ElastoDyn")
    for name, lo, hi in (("NumBl", 1, 3), ("BldNodes", 1, 1000), ("TwrNodes", 1, 1000)):
        v = ed(name)
        if not isinstance(v, (int, np.integer)) or not lo <= int(v) <= hi:
            raise DeckError(f"{ed.where(name)} = {v!r} is not allowed: an integer within [{lo}, {hi}]")
    for name, what in (("CompSub", "semisub has no substructure model (SubDyn, ExtPtfm): it imports a floating "
                                   "platform as ElastoDyn's rigid one (CompSub = 0)"),
                       ("MHK", "semisub has no marine hydrokinetic turbine (MHK = 0)")):
        if name in f.values and f(name):
            raise DeckError(f"{f.where(name)} = {f(name)} is not read: {what}")
    tw_path = _resolve(ed_path, ed("TwrFile"), "the tower file", "TwrFile")
    _read(r, "read_ElastoDynTower", tw_path, "ElastoDyn tower")
    out["ElastoDynTower"] = _File(tw_path, vt["ElastoDynTower"], "ElastoDyn tower")
    n_tw = out["ElastoDynTower"]("NTwInpSt")
    if not isinstance(n_tw, (int, np.integer)) or not 2 <= int(n_tw) <= MAX_STATIONS:
        raise DeckError(f"{out['ElastoDynTower'].where('NTwInpSt')} = {n_tw!r} is not allowed: 2 … {MAX_STATIONS} "
                        "stations (each is a node of semisub's tower)")
    out["ElastoDynBlade"] = []
    for k in range(1, int(ed("NumBl")) + 1):
        bp = _resolve(ed_path, ed(f"BldFile{k}"), f"blade {k}'s file", f"BldFile{k}")
        r2 = InputReader_OpenFAST()
        _read(r2, "read_ElastoDynBlade", bp, "ElastoDyn blade")
        blade = r2.fst_vt["ElastoDynBlade"]
        bf = _File(bp, blade[0] if isinstance(blade, list) else blade, "ElastoDyn blade")
        nb = bf("NBlInpSt")
        if not isinstance(nb, (int, np.integer)) or not 2 <= int(nb) <= 10000:
            raise DeckError(f"{bf.where('NBlInpSt')} = {nb!r} is not allowed: 2 … 10000 stations")
        out["ElastoDynBlade"].append(bf)
    out["SeaState"] = out["HydroDyn"] = out["MoorDyn"] = out["MAP"] = None
    if f("CompSeaSt") == 1:
        sp = _resolve(fst, f("SeaStFile"), "the SeaState file", "SeaStFile")
        _read(r, "read_SeaState", sp, "SeaState")
        out["SeaState"] = _File(sp, vt["SeaState"], "SeaState")
    if f("CompHydro") == 1:
        hp = _resolve(fst, f("HydroFile"), "the HydroDyn file", "HydroFile")
        _check_add_f0(hp)
        _read(r, "read_HydroDyn", hp, "HydroDyn")
        out["HydroDyn"] = _File(hp, vt["HydroDyn"], "HydroDyn")
    mooring = f("CompMooring")
    if mooring == 3:
        mp_ = _resolve(fst, f("MooringFile"), "the MoorDyn file", "MooringFile")
        _read(r, "read_MoorDyn", mp_, "MoorDyn")
        out["MoorDyn"] = _File(mp_, vt["MoorDyn"], "MoorDyn")
    elif mooring == 1:
        mp_ = _resolve(fst, f("MooringFile"), "the MAP++ file", "MooringFile")
        _read(r, "read_MAP", mp_, "MAP++")
        out["MAP"] = _File(mp_, vt["MAP"], "MAP++")
    elif mooring != 0:
        raise DeckError(f"{fst}: CompMooring = {mooring} is not read: semisub linearises MoorDyn (3) and MAP++ (1) "
                        "with MoorPy; give the mooring so, or platform.mooring_stiffness by hand")
    out["InflowWind"] = out["ServoDyn"] = None
    if f("CompAero") and f("CompInflow") == 1:  # the wind on the rotor: [wind]
        ip = _resolve(fst, f("InflowFile"), "the InflowWind file", "InflowFile")
        _read(r, "read_InflowWind", ip, "InflowWind", with_path=False)
        out["InflowWind"] = _File(ip, vt["InflowWind"], "InflowWind")
        if f("CompServo") == 1:  # its controller's rotor performance table
            sp = _resolve(fst, f("ServoFile"), "the ServoDyn file", "ServoFile")
            _read(r, "read_ServoDyn", sp, "ServoDyn", with_path=False)
            out["ServoDyn"] = _File(sp, vt["ServoDyn"], "ServoDyn")
    return out


# ---------------------------------------------------------------- the structure

MAX_TIP_RADIUS = 250.0
"""[m] The largest rotor radius semisub imports (the largest turbines built are near 150 m)."""
MAX_EA = 1e13
"""[N] The largest line stiffness EA semisub linearises (the stiffest chains and rods are ~1e10 N)."""
MAX_STATIONS = 501
"""Tower stations semisub takes (each a node: 500 elements, ``superstructure.elements``' bound)."""


def _column(f: _File, key: str) -> NDArray:
    """A table column as finite numbers, or refused naming the file and column."""
    try:
        col = np.asarray(f.values[key], float)
    except (KeyError, TypeError, ValueError):
        raise DeckError(f"{f.path}: the {key} column is missing or not all numbers") from None
    if not np.all(np.isfinite(col)):
        raise DeckError(f"{f.path}: the {key} column has a value that is not a finite number")
    return col


def _unique(f: _File, key: str, what: str) -> list:
    ids = list(f.values.get(key, []))
    dup = sorted({i for i in ids if ids.count(i) > 1}, key=str)
    if dup:
        raise DeckError(f"{f.path}: {what} {dup[0]} is defined twice ({key})")
    return ids


def _blade_mass(blade: _File, length: float, nodes: int) -> tuple[float, float, float]:
    """(mass, ∫m r dr, ∫m r² dr) of one blade over ``nodes`` equal elements at their midpoints (r from
    the blade root), the distributed mass density times AdjBlMs, as ElastoDyn integrates it."""
    frac = _column(blade, "BlFract")
    dens = _column(blade, "BMassDen") * blade.number("AdjBlMs")
    if frac.size != int(blade("NBlInpSt")) or dens.size != frac.size:
        raise DeckError(f"{blade.path}: NBlInpSt = {blade('NBlInpSt')} but the table has {frac.size} rows")
    if np.any(np.diff(frac) <= 0) or frac[0] != 0 or frac[-1] != 1 or np.any(dens < 0) or blade.number("AdjBlMs") <= 0:
        raise DeckError(f"{blade.path}: the blade table's BlFract must rise from 0 to 1, BMassDen be ≥ 0 and AdjBlMs > 0")
    dr = length / nodes
    rc = (np.arange(nodes) + 0.5) * dr
    m = np.interp(rc / length, frac, dens) * dr
    return float(m.sum()), float(m @ rc), float(m @ rc**2)


def _rotor_nacelle(deck: dict, sources: dict) -> tuple[float, tuple[float, float], tuple[float, float, float]]:
    """The tip body: mass, centre of mass (dx downwind, dz up) from the tower top, inertias about it."""
    ed = deck["ElastoDyn"]
    tip, hub_r = ed.number("TipRad"), ed.number("HubRad")
    if not 0 <= hub_r < tip:
        raise DeckError(f"{ed.where('TipRad')} = {tip} m and HubRad = {hub_r} m are not allowed: 0 ≤ HubRad < TipRad")
    for name in ("HubMass", "HubIner", "NacMass", "NacYIner", "YawBrMass") + tuple(f"TipMass({k})" for k in (1, 2, 3)):
        if name.startswith("TipMass") and int(name[-2]) > len(deck["ElastoDynBlade"]):
            continue
        if ed.number(name) < 0:
            raise DeckError(f"{ed.where(name)} = {ed(name)} is not allowed: must be ≥ 0")
    for k in range(1, len(deck["ElastoDynBlade"]) + 1):
        if not abs(ed.number(f"PreCone({k})")) < 90:
            raise DeckError(f"{ed.where(f'PreCone({k})')} = {ed(f'PreCone({k})')}° is not allowed: within (−90°, 90°)")
    if not abs(ed.number("ShftTilt")) < 90:
        raise DeckError(f"{ed.where('ShftTilt')} = {ed('ShftTilt')}° is not allowed: within (−90°, 90°)")
    for name, lo, hi in (("TipRad", 0.0, MAX_TIP_RADIUS), ("OverHang", -100.0, 100.0), ("Twr2Shft", -50.0, 50.0)):
        if not lo <= ed.number(name) <= hi:
            raise DeckError(f"{ed.where(name)} = {ed(name)} m is not allowed: within [{lo:g}, {hi:g}] m")
    tilt = math.radians(ed.number("ShftTilt"))
    over, twr2 = ed.number("OverHang"), ed.number("Twr2Shft")

    def along(s: float) -> tuple[float, float]:  # a point s along the shaft from the yaw axis
        return s * math.cos(tilt), twr2 + s * math.sin(tilt)

    points = [(ed.number("NacMass"), (ed.number("NacCMxn"), ed.number("NacCMzn"))),
              (ed.number("YawBrMass"), (0.0, 0.0)),
              (ed.number("HubMass"), along(over + ed.number("HubCM")))]
    polar = ed.number("HubIner")
    for k, blade in enumerate(deck["ElastoDynBlade"], start=1):
        mass, first, second = _blade_mass(blade, tip - hub_r, int(ed("BldNodes")))
        mass += float(ed(f"TipMass({k})", f"TipMass({k})"))
        r_cm = hub_r + (first + float(ed(f"TipMass({k})")) * (tip - hub_r)) / mass if mass > 0 else hub_r
        cone = math.radians(float(ed(f"PreCone({k})")))
        points.append((mass, along(over + r_cm * math.sin(cone))))
        polar += (second + 2 * hub_r * first + hub_r**2 * (mass - float(ed(f"TipMass({k})")))
                  + float(ed(f"TipMass({k})")) * tip**2) * math.cos(cone) ** 2
    total = sum(m for m, _ in points)
    if total <= 0:
        raise DeckError(f"{ed.path}: the rotor, nacelle and yaw bearing have no mass (HubMass, NacMass, YawBrMass)")
    cx = sum(m * p[0] for m, p in points) / total
    cz = sum(m * p[1] for m, p in points) / total
    d2 = lambda p: ((p[0] - cx) ** 2, (p[1] - cz) ** 2)  # noqa: E731
    iyy = 0.5 * polar + sum(m * (d2(p)[0] + d2(p)[1]) for m, p in points)
    ixx = polar + sum(m * d2(p)[1] for m, p in points)
    izz = ed.number("NacYIner") + 0.5 * polar + sum(m * d2(p)[0] for m, p in points)
    src = (f"{ed.path.name}: HubMass, NacMass, YawBrMass, NacCMxn/zn, OverHang, Twr2Shft, ShftTilt, HubCM, "
           f"PreCone, TipRad, HubRad, HubIner, NacYIner, BldNodes; {deck['ElastoDynBlade'][0].path.name}: BMassDen × AdjBlMs")
    for k in ("tip_mass", "tip_offset", "tip_inertia"):
        sources[f"superstructure.{k}"] = src
    return total, (cx, cz), (ixx, iyy, izz)


def _tower(deck: dict, ref_z: float, values: dict, sources: dict, left: list) -> None:
    ed, tw = deck["ElastoDyn"], deck["ElastoDynTower"]
    base, top = ed.number("TowerBsHt"), ed.number("TowerHt")
    if top <= base:
        raise DeckError(f"{ed.where('TowerHt')} = {top} m is not above TowerBsHt = {base} m: the tower has no length")
    n = int(tw("NTwInpSt"))
    frac = _column(tw, "HtFract")
    for factor in ("AdjTwMa", "AdjFASt"):  # OpenFAST requires each > 0
        if not tw.number(factor) > 0:
            raise DeckError(f"{tw.where(factor)} = {tw(factor)} is not allowed: the adjustment factor of the "
                            f"tower's {'mass' if factor == 'AdjTwMa' else 'fore-aft stiffness'} must be > 0")
    mass = _column(tw, "TMassDen") * tw.number("AdjTwMa")
    ei = _column(tw, "TwFAStif") * tw.number("AdjFASt")
    if not (frac.size == mass.size == ei.size == n):
        raise DeckError(f"{tw.path}: NTwInpSt = {n} but the distributed properties have {frac.size} rows")
    if frac[0] != 0 or frac[-1] != 1 or np.any(np.diff(frac) <= 0):
        raise DeckError(f"{tw.path}: HtFract must rise from 0 to 1 (it is {frac.tolist()})")
    if np.any(mass <= 0) or np.any(ei <= 0) or not np.all(np.isfinite(mass * ei)):
        raise DeckError(f"{tw.path}: TMassDen and TwFAStif must be > 0 and finite at every station")
    length = top - base
    s = values.setdefault("superstructure", {})
    s.update(elements=min(max(10, n - 1), MAX_STATIONS - 1), mount_height=base - ref_z, length=length, gravity=True,
             damping_ratio=tw.number("TwrFADmp(1)", "TwrFADmp1") / 100.0,
             sections=[{"z": float(f * length), "bending_stiffness": float(b), "mass_per_length": float(m)}
                       for f, b, m in zip(frac, ei, mass)])
    sources["superstructure.mount_height"] = f"{ed.path.name}: TowerBsHt − PtfmRefzt"
    sources["superstructure.length"] = f"{ed.path.name}: TowerHt − TowerBsHt"
    sources["superstructure.damping_ratio"] = f"{tw.path.name}: TwrFADmp(1) / 100"
    sources["superstructure.sections"] = f"{tw.path.name}: HtFract × length, TwFAStif × AdjFASt, TMassDen × AdjTwMa"
    sources["superstructure.elements"] = "semisub: one element per station interval, at least 10"
    if tw.number("TwrFADmp(2)", "TwrFADmp2") != tw.number("TwrFADmp(1)", "TwrFADmp1"):
        left.append(f"{tw.path.name}: TwrFADmp(2) = {tw('TwrFADmp(2)', 'TwrFADmp2')} % (semisub gives every tower "
                    f"mode the first's {tw('TwrFADmp(1)', 'TwrFADmp1')} %)")
    if not ed("TwFADOF1"):
        left.append(f"{ed.path.name}: TwFADOF1 = False (semisub's tower bends fore-aft)")


# ---------------------------------------------------------------- the mooring (MoorPy)

@dataclass
class _Lines:
    """A mooring as MoorPy takes it: line types (name, diameter, mass per length in air, EA), points
    (ID, "fixed" or "vessel", position in the hull's frame) and lines (ID, type, point A, point B,
    unstretched length)."""

    path: Path
    types: list[tuple[str, float, float, float]]
    points: list[tuple[int, str, NDArray]]
    lines: list[tuple[Any, str, int, int, float]]
    notes: tuple[str, ...] = ()
    """What the reading gave up (listed as left out of the import)."""


def _as_float(x: Any) -> float:
    """A value as a number, OpenFAST's way (Fortran's ``1.3473D7`` included); NaN where it is none."""
    try:
        return fortran_float(x) if isinstance(x, str) else float(x)
    except (TypeError, ValueError):
        return float("nan")


def _number(path: Path, what: str, x: Any) -> float:
    v = _as_float(x)
    if not math.isfinite(v):
        raise DeckError(f"{path}: {what} = {x!r} is not a finite number")
    return v


def _point_id(path: Path, line: Any, attach: Any) -> int:
    """A line end's point ID (MoorDyn's R…/P… ends on rods and other objects are not read)."""
    x = _as_float(attach)
    if not (math.isfinite(x) and x == int(x)):
        raise DeckError(f"{path}: line {line} attaches to {attach!r}: semisub reads lines between points (an integer "
                        "point ID), not rods or bodies")
    return int(x)


def _moordyn_lines(md: _File) -> _Lines:
    """MoorDyn's line types, points and lines (Fixed and Vessel points)."""
    v = md.values
    for key in ("Name", "Point_ID", "Line_ID", "Attachment", "X", "Y", "Z", "AttachA", "AttachB", "UnstrLen"):
        if key not in v:
            raise DeckError(f"{md.path}: no {key} column: the line types, points and lines tables are all needed")
    names = _unique(md, "Name", "line type")
    _unique(md, "Point_ID", "point")
    _unique(md, "Line_ID", "line")
    types = []
    for k, name in enumerate(names):
        if v.get("NonLinearEA", [None] * len(names))[k] not in (None, "", "-"):
            raise DeckError(f"{md.path}: line type {name!r} has a nonlinear EA table, which MoorPy's linearisation "
                            "here does not read")
        ea = v["EA"][k][0] if isinstance(v["EA"][k], (list, tuple)) else v["EA"][k]
        types.append((str(name), _number(md.path, f"line type {name!r} Diam", v["Diam"][k]),
                      _number(md.path, f"line type {name!r} MassDen", v["MassDen"][k]),
                      _number(md.path, f"line type {name!r} EA (a nonlinear EA table is not read)", ea)))
    points = []
    for k, pid in enumerate(v["Point_ID"]):
        kind = str(v["Attachment"][k]).lower()
        if kind not in ("fixed", "vessel", "coupled"):
            raise DeckError(f"{md.path}: point {pid} is attached as {v['Attachment'][k]!r}: semisub's MoorPy "
                            "linearisation reads Fixed and Vessel points only")
        pos = np.array([_number(md.path, f"point {pid} {c}", v[c][k]) for c in ("X", "Y", "Z")])
        points.append((int(pid), "fixed" if kind == "fixed" else "vessel", pos))
    lines = [(lid, str(v["LineType"][k]), _point_id(md.path, lid, v["AttachA"][k]), _point_id(md.path, lid, v["AttachB"][k]),
              _number(md.path, f"line {lid} UnstrLen", v["UnstrLen"][k])) for k, lid in enumerate(v["Line_ID"])]
    for key, name in (("WtrDpth", "its water depth"), ("rhoW", "its water density"), ("g", "its gravity")):
        if key.upper() in [str(o).upper() for o in v.get("option_names", [])]:
            raise DeckError(f"{md.path}: the option {key} sets {name} apart from the main file's: give the main file's "
                            "value alone (semisub's MoorPy uses the main file's)")
    return _Lines(md.path, types, points, lines)


def _map_lines(mp_: _File, depth: float) -> _Lines:
    """MAP++'s line dictionary, nodes (fix and Vessel; ``depth`` for the sea bed) and lines, each line
    repeated about the vertical axis at the angles of the ``repeat`` option."""
    v = mp_.values
    for key in ("LineType", "Node", "Type", "X", "Y", "Z", "Line", "NodeAnch", "NodeFair", "UnstrLen"):
        if key not in v:
            raise DeckError(f"{mp_.path}: no {key} column: the line dictionary, nodes and lines are all needed")
    rows = _section_rows(mp_.path, "LINE DICTIONARY")
    names = [r[0] for r in rows]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise DeckError(f"{mp_.path}: line type {dup[0]!r} is defined twice in the line dictionary")
    if len(rows) != len(v["Diam"]) or any(len(r) < 4 for r in rows):
        raise DeckError(f"{mp_.path}: the line dictionary's rows do not match what {_reader_label()} read")
    types = [(n, _number(mp_.path, f"line type {n!r} Diam", r[1]), _number(mp_.path, f"line type {n!r} MassDenInAir", r[2]),
              _number(mp_.path, f"line type {n!r} EA", r[3])) for n, r in zip(names, rows)]
    _unique(mp_, "Node", "node")
    _unique(mp_, "Line", "line")
    line_rows = _section_rows(mp_.path, "LINE PROPERTIES")
    line_types = [r[1] if len(r) > 1 else "" for r in line_rows]
    if len(line_types) != len(v["Line"]):
        raise DeckError(f"{mp_.path}: the line properties' rows do not match what {_reader_label()} read")
    notes = ()
    if any(len(r) > 5 for r in line_rows):
        notes = (f"{mp_.path.name}: the lines' flags ({', '.join(sorted({f for r in line_rows for f in r[5:]}))}) are "
                 "not read (MoorPy's catenaries about the undisplaced platform)",)
    base = []
    for k, nid in enumerate(v["Node"]):
        kind = str(v["Type"][k]).lower()
        if kind not in ("fix", "fixed", "vessel"):
            raise DeckError(f"{mp_.path}: node {nid} is of type {v['Type'][k]!r}: semisub's MoorPy linearisation reads "
                            "fix and Vessel nodes only")
        z = -depth if str(v["Z"][k]).strip().lower() == "depth" else _number(mp_.path, f"node {nid} Z", v["Z"][k])
        pos = np.array([_number(mp_.path, f"node {nid} X", v["X"][k]), _number(mp_.path, f"node {nid} Y", v["Y"][k]), z])
        base.append((int(nid), "fixed" if kind.startswith("fix") else "vessel", pos))
    angles = [0.0]
    for opt in v.get("Option", []):
        if opt and str(opt[0]).lower() == "repeat":
            angles += [_number(mp_.path, "the repeat option's angle", a) for a in opt[1:]]
    known = {nid for nid, _, _ in base}
    for k, lid in enumerate(v["Line"]):
        for end in ("NodeAnch", "NodeFair"):
            if _point_id(mp_.path, lid, v[end][k]) not in known:
                raise DeckError(f"{mp_.path}: line {lid}'s {end} = {v[end][k]} names no node of the file")
    if len(set(a % 360.0 for a in angles)) != len(angles):
        raise DeckError(f"{mp_.path}: the repeat option {angles[1:]} repeats a line onto itself (0° or 360° or twice)")
    points, lines = [], []
    top = max(nid for nid, _, _ in base)
    for r, ang in enumerate(angles):
        c, s_ = math.cos(math.radians(ang)), math.sin(math.radians(ang))
        rot = np.array([[c, -s_, 0.0], [s_, c, 0.0], [0.0, 0.0, 1.0]])
        points += [(nid + r * top, kind, rot @ pos) for nid, kind, pos in base]
        lines += [(f"{lid}" + (f" (repeat {ang:g}°)" if r else ""), line_types[k], int(v["NodeAnch"][k]) + r * top,
                   int(v["NodeFair"][k]) + r * top, _number(mp_.path, f"line {lid} UnstrLen", v["UnstrLen"][k]))
                  for k, lid in enumerate(v["Line"])]
    return _Lines(mp_.path, types, points, lines, notes)


def _mooring(lines: _Lines, ref: tuple[float, float, float], rho: float, g: float, depth: float) -> tuple[np.ndarray, np.ndarray]:
    """The lines linearised by MoorPy about the undisplaced platform: (6×6 stiffness about the
    reference point, the lines' force on it at rest)."""
    import moorpy as mp

    path = lines.path
    ms = mp.System(depth=depth, rho=rho, g=g)
    names = [t[0] for t in lines.types]
    for name, d, mass, ea in lines.types:
        if not (d > 0 and mass > 0 and ea > 0):
            raise DeckError(f"{path}: line type {name!r} needs a diameter, a mass per length and EA > 0 (got {d}, {mass}, {ea})")
        if ea > MAX_EA or d > 10 or mass > 1e5:
            raise DeckError(f"{path}: line type {name!r} (d {d:g} m, {mass:g} kg/m, EA {ea:g} N) is not plausible: EA up to "
                            f"{MAX_EA:g} N, d up to 10 m, mass up to 1e5 kg/m (MoorPy's catenary loses accuracy beyond)")
        wet = (mass - rho * math.pi / 4 * d**2) * g
        ms.setLineType(dnommm=d * 1e3, name=name, d_vol=d, mass=mass, w=wet, EA=ea)
    ms.addBody(-1, np.array([*ref, 0.0, 0.0, 0.0]))
    index = {}
    for pid, kind, pos in lines.points:
        if pos[2] < -depth - 1e-6 or pos[2] > 0:
            raise DeckError(f"{path}: point {pid} at z = {pos[2]:g} m is not allowed: between the sea bed (−{depth:g} m) "
                            "and the still-water level")
        ms.addPoint(1, pos)
        if kind == "vessel":
            ms.bodyList[0].attachPoint(len(ms.pointList), pos - np.asarray(ref))
        index[pid] = len(ms.pointList)
    if not any(kind == "vessel" for _, kind, _ in lines.points):
        raise DeckError(f"{path}: no line is attached to the platform (no Vessel point)")
    for lid, ltype, a, b, length in lines.lines:
        if a not in index or b not in index:
            raise DeckError(f"{path}: line {lid} attaches to point {a if a not in index else b}, which is not defined")
        if ltype not in names:
            raise DeckError(f"{path}: line {lid} has line type {ltype!r}, which is not defined")
        if not length > 0:
            raise DeckError(f"{path}: line {lid} has an unstretched length of {length:g} m: must be > 0")
        ms.addLine(length, ltype, pointA=index[a], pointB=index[b])
    try:
        ms.initialize()
        ms.solveEquilibrium()
        k6 = np.asarray(ms.getCoupledStiffnessA(lines_only=True), float)
        force = np.asarray(ms.bodyList[0].getForces(lines_only=True), float)
    except Exception as exc:  # noqa: BLE001 - MoorPy's catenary solver raises plain Exceptions
        raise DeckError(f"{path}: MoorPy cannot solve these lines at the undisplaced platform ({exc})") from None
    if k6.shape != (6, 6) or not np.all(np.isfinite(k6)) or not np.all(np.isfinite(force)):
        raise DeckError(f"{path}: MoorPy's stiffness of these lines is not a finite 6×6 matrix")
    _check_balance(lines, ms, index, force)
    return k6, force


UNBALANCED_LINES = 0.05
"""The share of the largest line's horizontal tension by which the lines' net horizontal pull on the
undisplaced platform may differ from zero before the mooring is refused as not balanced at rest."""


def _check_balance(lines: _Lines, ms, index: dict[int, int], force: np.ndarray) -> None:
    """A mooring whose lines do not balance at rest (a line too short for its ends: taut, pulling the
    platform off) is refused naming that line, its ends' distance and its unstretched length (MoorPy
    linearises an unbalanced system into an asymmetric stiffness, which had been the message)."""
    horizontal = [float(getattr(ln, "HF", 0.0)) for ln in ms.lineList]
    if not horizontal or max(horizontal) <= 0:
        return
    net = float(np.hypot(force[0], force[1]))
    if net <= UNBALANCED_LINES * max(horizontal):
        return
    k = int(np.argmax([float(getattr(ln, "TB", 0.0)) for ln in ms.lineList]))
    lid, _, a, b, length = lines.lines[k]
    ends = {pid: pos for pid, _, pos in lines.points}
    gap = float(np.linalg.norm(np.asarray(ends[a]) - np.asarray(ends[b])))
    others = sorted(float(ln.TB) for j, ln in enumerate(ms.lineList) if j != k)
    raise DeckError(f"{lines.path}: line {lid}'s ends are {gap:.4g} m apart against its unstretched length "
                    f"{length:g} m (UnstrLen): its tension at rest is {float(ms.lineList[k].TB):.3g} N"
                    + (f" against the others' {others[0]:.3g}–{others[-1]:.3g} N" if others else "")
                    + f", and the lines pull the undisplaced platform with a net {net:.3g} N horizontally: not a "
                    "mooring in balance at rest (check that line's UnstrLen and its points)")


# ---------------------------------------------------------------- hydrodynamics and members

def _member_coefficients(hd: _File, k: int, zmid: float) -> tuple[float, float, float, float, str | None]:
    """(C_D, C_a, and the member-based axial C_D at each end) of member k by its MCoefMod."""
    v = hd.values
    mod = int(v["MCoefMod"][k])
    mid = v["MemberID"][k]
    if mod == 1:
        return float(v["CylSimplCd"]), float(v["CylSimplCa"]), 0.0, 0.0, None
    if mod == 2:
        z = np.asarray(v["CylDpth"], float)
        if z.size == 0:
            raise DeckError(f"{hd.path}: member {mid} uses the depth-based coefficients (MCoefMod = 2), but there are none")
        order = np.argsort(z)
        pick = lambda key: float(np.interp(zmid, z[order], np.asarray(v[key], float)[order]))  # noqa: E731
        return pick("CylDpthCd"), pick("CylDpthCa"), 0.0, 0.0, None
    if mod == 3:
        ids = list(v["MemberID_HydCCyl"])
        if mid not in ids:
            raise DeckError(f"{hd.path}: member {mid} uses member-based coefficients (MCoefMod = 3), but the table has no row for it")
        j = ids.index(mid)
        cd = 0.5 * (float(v["CylMemberCd1"][j]) + float(v["CylMemberCd2"][j]))
        ca = 0.5 * (float(v["CylMemberCa1"][j]) + float(v["CylMemberCa2"][j]))
        note = None
        if v["CylMemberCd1"][j] != v["CylMemberCd2"][j] or v["CylMemberCa1"][j] != v["CylMemberCa2"][j]:
            note = (f"{hd.path.name}: member {mid}'s coefficients differ at its ends (Cd {v['CylMemberCd1'][j]} / "
                    f"{v['CylMemberCd2'][j]}, Ca {v['CylMemberCa1'][j]} / {v['CylMemberCa2'][j]}): given their means")
        return cd, ca, float(v["CylMemberAxCd1"][j]), float(v["CylMemberAxCd2"][j]), note
    raise DeckError(f"{hd.path}: member {mid} has MCoefMod = {mod}: allowed are 1 (simple), 2 (depth-based), 3 (member-based)")


def _section_rows(path: Path, title: str) -> list[list[str]]:
    """The data rows of the section headed ``---- TITLE ----`` (after its two header lines, up to
    the next ``---`` line), as the file's own tokens."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    for k, line in enumerate(lines):
        if line.startswith("-") and title in line.upper():
            out = []
            for ln in lines[k + 3:]:
                if ln.startswith("---"):
                    break
                if ln.split():
                    out.append(ln.split())
            return out
    raise DeckError(f"{path}: no {title} section")


def _table_rows(path: Path, count: str, n: int) -> list[list[str]]:
    """The ``n`` rows of the table whose count line names ``count`` (after its two header lines),
    as the file's own tokens."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    for k, line in enumerate(lines):
        parts = line.split()
        if len(parts) > 1 and parts[1] == count:
            return [ln.split() for ln in lines[k + 3 : k + 3 + n]]
    return []


def _members(hd: _File, ref: tuple[float, float, float]) -> tuple[list[dict], list[str]]:
    """HydroDyn's strip-theory members in the hull's frame, and what their reading gave up."""
    v = hd.values
    for key, what in (("JointID", "joint"), ("CylPropSetID", "property set"), ("AxCoefID", "axial coefficient set"),
                      ("MemberID", "member"), ("MemberID_HydCCyl", "member-coefficient row for member")):
        _unique(hd, key, what)
    rows = _table_rows(hd.path, "NMembers", hd.integer("NMembers"))
    joints = {int(j): (float(x), float(y), float(z), int(a))
              for j, x, y, z, a in zip(v["JointID"], v["Jointxi"], v["Jointyi"], v["Jointzi"], v["JointAxID"])}
    axial = {int(i): float(cd) for i, cd in zip(v["AxCoefID"], v["AxCd"])}
    props = {int(i): float(d) for i, d in zip(v["CylPropSetID"], v["CylPropD"])}
    out, left = [], []
    for k, mid in enumerate(v["MemberID"]):
        if int(v.get("MSecGeom", [1] * (k + 1))[k]) != 1:
            raise DeckError(f"{hd.path}: member {mid} is rectangular (MSecGeom = 2): semisub's members are circular")
        ends = []
        for side in ("1", "2"):
            j = int(v[f"MJointID{side}"][k])
            if j not in joints:
                raise DeckError(f"{hd.path}: member {mid} names joint {j} (MJointID{side}), which is not in the joint table")
            ends.append(joints[j])
        diam = []
        for side in ("1", "2"):
            p = int(v[f"MPropSetID{side}"][k])
            if p not in props:
                raise DeckError(f"{hd.path}: member {mid} names property set {p} (MPropSetID{side}), which is not defined")
            diam.append(props[p])
        zmid = 0.5 * (ends[0][2] + ends[1][2])
        cd, ca, ax1, ax2, note = _member_coefficients(hd, k, zmid)
        if note:
            left.append(note)
        a_end = [axial.get(ends[0][3], 0.0) + ax1, axial.get(ends[1][3], 0.0) + ax2]
        if ends[0][3] not in axial or ends[1][3] not in axial:
            raise DeckError(f"{hd.path}: member {mid}'s joints name an axial coefficient set (JointAxID) that is not defined")
        flag = rows[k][10] if k < len(rows) and len(rows[k]) > 10 else ""
        if flag.lower() not in ("true", "false", "t", "f"):
            raise DeckError(f"{hd.path}: member {mid}'s PropPot = {flag!r} is not allowed: True or False "
                            f"({_reader_label()} would read it as False)")
        potential = flag.lower() in ("true", "t")  # the file's word, as OpenFAST reads it
        m = {"name": f"member {mid}", "end_a": [e - r for e, r in zip(ends[0][:3], ref)],
             "end_b": [e - r for e, r in zip(ends[1][:3], ref)], "diameter": 0.5 * (diam[0] + diam[1]),
             "drag_coefficient": cd, "end_drag_coefficients": a_end,
             "potential_flow": potential, "strip_length": float(v["MDivSize"][k])}
        if not m["potential_flow"]:
            m["added_mass_coefficient"] = ca
        if ends[0][2] >= 0 and ends[1][2] >= 0:  # HydroDyn puts no load on a member above the still-water level
            left.append(f"{hd.path.name}: member {mid} lies above the still-water level (no hydrodynamic load on it "
                        "in HydroDyn either)")
            continue
        if diam[0] != diam[1]:
            left.append(f"{hd.path.name}: member {mid} tapers from {diam[0]} m to {diam[1]} m (given its mean diameter)")
        out.append(m)
    return out, left


# ---------------------------------------------------------------- the import

def import_openfast(fst: str | os.PathLike, out: str | os.PathLike) -> Imported:
    """The semisub configuration of the deck whose main input file is ``fst`` (module docstring),
    its paths relative to ``out``'s folder."""
    deck = read_deck(fst)
    f, ed, ss, hd = deck["Fst"], deck["ElastoDyn"], deck["SeaState"], deck["HydroDyn"]
    values: dict[str, Any] = {}
    src: dict[str, str] = {}
    left: list[str] = []
    notes: list[str] = []
    if hd is None:
        raise DeckError(f"{f.path}: CompHydro = 0: no HydroDyn (a land-based turbine, or one without waves): "
                        "semisub models a floating platform, from HydroDyn's potential-flow data (WAMIT files)")
    if hd("PotMod") != 1:
        raise DeckError(f"{hd.where('PotMod')}: PotMod = {hd('PotMod')} is not allowed: semisub reads WAMIT output (PotMod = 1)")
    if hd("NBody") != 1:
        raise DeckError(f"{hd.where('NBody')}: NBody = {hd('NBody')} is not allowed: semisub models one floating body")
    for name, what in (("ExctnMod", "no wave excitation in the deck: semisub's sea excites the platform through the "
                                    "WAMIT forces"),
                       ("RdtnMod", "no radiation memory in the deck: semisub's truth plant has the WAMIT radiation "
                                   "(Cummins), its design model the frequency-dependent damping")):
        if hd.integer(name) == 0:
            left.append(f"{hd.where(name)} = 0 ({what})")
    # environment: the main file's, the same in SeaState
    g, rho, depth = f.number("Gravity"), f.number("WtrDens"), f.number("WtrDpth")
    for name, v in (("Gravity", g), ("WtrDens", rho), ("WtrDpth", depth)):
        if v <= 0:
            raise DeckError(f"{f.where(name)} = {v:g} is not allowed: must be > 0")
    if f.number("MSL2SWL") != 0.0:
        raise DeckError(f"{f.where('MSL2SWL')} = {f('MSL2SWL')} is not allowed: WAMIT data need MSL2SWL = 0")
    if ss is not None:
        for name, val in (("WtrDens", rho), ("WtrDpth", depth), ("MSL2SWL", 0.0)):
            if _is_default(ss(name)):  # SeaState's "default": the main file's
                continue
            if not math.isclose(ss.number(name), val, rel_tol=1e-9, abs_tol=1e-12):
                raise DeckError(f"{ss.where(name)} = {ss(name)} differs from {f.where(name)} = {val}: which one is the sea?")
    ref = (hd.first("PtfmRefxt"), hd.first("PtfmRefyt"), hd.first("PtfmRefzt"))
    if not math.isclose(ed.number("PtfmRefzt"), ref[2], abs_tol=1e-9):
        raise DeckError(f"{ed.where('PtfmRefzt')} = {ed('PtfmRefzt')} m differs from {hd.where('PtfmRefzt')} = {ref[2]} m")
    for name in ("PtfmRefxt", "PtfmRefyt"):
        if hd.first(name) != 0.0:
            raise DeckError(f"{hd.where(name)} = {hd.first(name):g} m is not allowed: semisub's superstructure stands on "
                            "the reference point's vertical, ElastoDyn's tower on (0, 0): give the WAMIT data about (0, 0)")
    if hd.first("PtfmRefztRot") != 0.0:
        raise DeckError(f"{hd.where('PtfmRefztRot')} = {hd('PtfmRefztRot')[0]}° is not allowed: semisub's hull frame is the deck's")
    if not hd.first("PtfmVol0") > 0:
        raise DeckError(f"{hd.where('PtfmVol0')} = {hd.first('PtfmVol0'):g} m³ is not allowed: the displaced volume must be > 0")
    if not hd.first("WAMITULEN") > 0:
        raise DeckError(f"{hd.where('WAMITULEN')} = {hd.first('WAMITULEN'):g} m is not allowed: must be > 0")
    # the platform
    dofs = [d for d in PLANAR if ed(ED_DOFS[d])]
    if not dofs:
        raise DeckError(f"{ed.path}: PtfmSgDOF, PtfmHvDOF and PtfmPDOF are all False: semisub models at least one "
                        "of surge, heave and pitch")
    for d in ("sway", "roll", "yaw"):
        if ed(ED_DOFS[d]):
            left.append(f"{ed.path.name}: {ED_DOFS[d]} = True ({d}: semisub's model is the fore-aft plane)")
    for name in ("PtfmXYIner", "PtfmYZIner", "PtfmXZIner"):
        if float(ed(name)) != 0.0:
            left.append(f"{ed.path.name}: {name} = {ed(name)} kg·m² (the products of inertia)")
    values["platform"] = {
        "includes_superstructure": False, "mass": ed.number("PtfmMass"),
        "center_of_mass": [ed.number("PtfmCMxt") - ref[0], ed.number("PtfmCMyt") - ref[1], ed.number("PtfmCMzt") - ref[2]],
        "roll_inertia": ed.number("PtfmRIner"), "pitch_inertia": ed.number("PtfmPIner"),
        "yaw_inertia": ed.number("PtfmYIner"), "reference_point": list(ref), "dofs": dofs,
        "displaced_volume": hd.first("PtfmVol0")}
    src.update({"platform.mass": ed.where("PtfmMass"), "platform.center_of_mass": f"{ed.path.name}: PtfmCMxt/yt/zt − PtfmRef",
                "platform.roll_inertia": ed.where("PtfmRIner"), "platform.pitch_inertia": ed.where("PtfmPIner"),
                "platform.yaw_inertia": ed.where("PtfmYIner"), "platform.reference_point": f"{hd.path.name}: PtfmRefxt/yt/zt",
                "platform.dofs": f"{ed.path.name}: PtfmSgDOF, PtfmHvDOF, PtfmPDOF",
                "platform.displaced_volume": hd.where("PtfmVol0"),
                "platform.includes_superstructure": "ElastoDyn: PtfmMass is the platform's alone"})
    # the mooring and the added stiffness, both linear restoring about O
    k6 = np.asarray(hd("AddCLin"), float).reshape(6, 6)
    lines6 = np.zeros(6)
    moor = deck["MoorDyn"] or deck["MAP"]
    if moor is not None:
        lines = _moordyn_lines(moor) if deck["MoorDyn"] is not None else _map_lines(moor, depth)
        km, force = _mooring(lines, ref, rho, g, depth)
        left.extend(lines.notes)
        k6 = k6 + km
        lines6 = np.asarray(force, float)
        src["platform.mooring_stiffness"] = (f"{moor.path.name}: the lines linearised by MoorPy about the undisplaced "
                                             f"platform + {hd.path.name}: AddCLin")
    elif np.any(k6):
        src["platform.mooring_stiffness"] = hd.where("AddCLin")
    if np.any(k6):
        values["platform"]["mooring_stiffness"] = [[float(x) for x in row] for row in k6]
    kept = [RIGID_DOFS.index(d) for d in dofs]
    for name, key in (("AddBLin", "added_damping"), ("AddBQuad", "quadratic_damping")):
        # HydroDyn: F = −AddBLin q̇ and −AddBQuad (|q̇| q̇) on the platform's own velocity about O; the
        # rows and columns of the DOFs semisub does not keep are listed, not carried
        b6 = np.asarray(hd(name), float).reshape(6, 6)
        cut = [RIGID_DOFS[k] for k in range(6) if k not in kept and (np.any(b6[k]) or np.any(b6[:, k]))]
        if cut:
            left.append(f"{hd.where(name)}: the entries on {', '.join(cut)} (not kept: platform.dofs)")
        mask = np.zeros((6, 6), bool)
        mask[np.ix_(kept, kept)] = True
        b6 = np.where(mask, b6, 0.0)
        if np.any(b6):
            values["platform"][key] = [[float(x) for x in row] for row in b6]
            src[f"platform.{key}"] = hd.where(name)
    members, gave_up = _members(hd, ref) if hd.integer("NMembers") else ([], [])
    left.extend(gave_up)
    if members:
        values["platform"]["members"] = members
        src["platform.members"] = f"{hd.path.name}: members, joints (JointAxID → AxCd), CylPropD, coefficients, MDivSize, PropPot"
    for name, what in (("NMGDepths", "marine growth"), ("NFillGroups", "filled members")):
        if hd.integer(name):
            left.append(f"{hd.path.name}: {name} = {hd(name)} ({what})")
    # the potential-flow data
    hd("PotFile")  # checked against its line; OpenFAST takes the line's path relative to the HydroDyn file
    pot = Path(hd.lines[_key("PotFile")][1].strip().strip('"').strip("'"))
    pot = pot if pot.is_absolute() else hd.path.parent / pot
    for ext in (".1", ".3", ".hst"):
        if not Path(str(pot) + ext).is_file():
            raise DeckError(f"{hd.where('PotFile')} = {hd('PotFile')[0]!r}: {pot}{ext} does not exist (the WAMIT files)")
    rel = os.path.relpath(pot.resolve(), Path(out).resolve().parent)
    values["hydrodynamics"] = {"source": "wamit", "file": rel, "wamit_length": hd.first("WAMITULEN"),
                               "water_density": rho, "water_depth": depth, "gravity": g}
    src.update({"hydrodynamics.file": hd.where("PotFile"), "hydrodynamics.wamit_length": hd.where("WAMITULEN"),
                "hydrodynamics.water_density": f.where("WtrDens"), "hydrodynamics.water_depth": f.where("WtrDpth"),
                "hydrodynamics.gravity": f.where("Gravity"), "hydrodynamics.source": f"{hd.path.name}: PotMod = 1"})
    from .dynamics.eom import SYMMETRY_TOLERANCE
    from .hydro.wamit import read_wamit

    try:
        wamit = read_wamit(pot, length=hd.first("WAMITULEN"), rho=rho, g=g)
        value, w_asym, what = wamit.asymmetry()
    except SemisubError as exc:
        raise DeckError(f"{hd.where('PotFile')}: {str(exc).splitlines()[0]}") from None
    if value > SYMMETRY_TOLERANCE:
        values["hydrodynamics"]["symmetric_part"] = True
        src["hydrodynamics.symmetric_part"] = (f"the deck's WAMIT {what} is {100 * value:.2g} % asymmetric (at "
                                               f"{w_asym:.3g} rad/s): semisub takes the symmetric parts")
        notes.append(f"{pot.name}: the WAMIT {what} is {100 * value:.2g} % asymmetric at {w_asym:.3g} rad/s; the "
                     "configuration takes the symmetric parts (hydrodynamics.symmetric_part = true)")
    drift = {8: "momentum", 9: "pressure"}
    for name in ("MnDrift", "NewmanApp"):
        n = hd.integer(name)
        if n in drift:
            values["hydrodynamics"]["wamit_drift"] = drift[n]
            src["hydrodynamics.wamit_drift"] = hd.where(name)
        elif n:
            left.append(f"{hd.path.name}: {name} = {n} (WAMIT's .{n} second-order file; semisub reads .8 and .9)")
    for name in ("DiffQTF", "SumQTF"):
        if hd.integer(name):
            left.append(f"{hd.path.name}: {name} = {hd(name)} (full second-order QTF)")
    # the sea
    if ss is None:
        left.append(f"{f.path.name}: CompSeaSt = 0 (no sea state in the deck: the configuration has semisub's default "
                    "[sea]; give yours)")
    if ss is not None:
        hs, tp = ss.number("WaveHs"), ss.number("WaveTp")
        if hs < 0 or tp < 0:
            raise DeckError(f"{ss.path}: WaveHs = {hs:g} m, WaveTp = {tp:g} s is not allowed: neither may be negative")
        if not (hs > 0 and tp > 0):
            left.append(f"{ss.path.name}: WaveHs = {hs:g} m, WaveTp = {tp:g} s (no sea state: the configuration has "
                        "semisub's default [sea]; give yours)")
        if ss.number("WaveDir") != 0.0:
            left.append(f"{ss.path.name}: WaveDir = {ss('WaveDir')}° (semisub's sea comes from ahead, along the "
                        "platform's x axis)")
        if ss.integer("WaveDirMod") != 0:
            left.append(f"{ss.where('WaveDirMod')} = {ss('WaveDirMod')} (directional spreading: semisub's sea is "
                        "long-crested, every component from WaveDir)")
        if hs > 0 and tp > 0:
            values["sea"] = {"spectrum": "jonswap", "convention": "standard", "significant_wave_height": hs, "peak_period": tp}
            src["sea.significant_wave_height"], src["sea.peak_period"] = ss.where("WaveHs"), ss.where("WaveTp")
            shape = str(ss("WavePkShp")).strip('"').upper()
            if shape == "DEFAULT":  # OpenFAST's DEFAULT: the IEC 61400-3 rule, not semisub's 3.3
                values["sea"]["peak_enhancement"] = iec_peak_enhancement(hs, tp)
                src["sea.peak_enhancement"] = (f"{ss.where('WavePkShp')} = DEFAULT: IEC 61400-3's γ at "
                                               f"Tp/√Hs = {tp / math.sqrt(hs):.3g} s/√m, as OpenFAST computes it")
            else:
                try:
                    gamma = float(shape)
                except ValueError:
                    gamma = float("nan")
                if not 1.0 <= gamma <= 10.0:
                    raise DeckError(f"{ss.where('WavePkShp')} = {ss('WavePkShp')} is not allowed: DEFAULT or a JONSWAP "
                                    "peak-shape parameter within [1, 10]")
                values["sea"]["peak_enhancement"] = gamma
                src["sea.peak_enhancement"] = ss.where("WavePkShp")
            _cut_offs(ss, values["sea"], left)
            if ss.integer("WaveMod") != 2:
                left.append(f"{ss.path.name}: WaveMod = {ss('WaveMod')} (semisub's sea here is a JONSWAP of the deck's Hs and Tp)")
            _design_segment(values["sea"], src, wamit.frequency_range)
        if ss.integer("CurrMod"):
            left.append(f"{ss.path.name}: CurrMod = {ss('CurrMod')} (the current: give [current])")
    # the superstructure
    _tower(deck, ref[2], values, src, left)
    mass, (cx, cz), inertia = _rotor_nacelle(deck, src)
    values["superstructure"].update(tip_mass=mass, tip_offset=[cx, cz], tip_inertia=list(inertia))
    # the deck at rest: buoyancy against the weights, the lines and the preload
    _static_load(deck, values, src, left, notes, lines6, rho, g, ref, mass, cx)
    for name, what in (("FlapDOF1", "blade flap modes"), ("EdgeDOF", "blade edge modes"),
                       ("DrTrDOF", "drivetrain torsion"), ("GenDOF", "the generator's rotation"),
                       ("YawDOF", "nacelle yaw"), ("TeetDOF", "teeter")):
        if ed(name):
            left.append(f"{ed.path.name}: {name} = True ({what}; semisub's rotor and nacelle are one rigid tip body)")
    if f("CompAero"):
        _wind(deck, values, src, left, notes, Path(out).resolve().parent)
    if "wind" in values:  # the rotor yawed off the wind: semisub's faces it
        wind_dir = float(values["wind"].get("direction", 0.0))
        if (ed.number("NacYaw") - wind_dir + 180.0) % 360.0 - 180.0 != 0.0:
            left.append(f"{ed.where('NacYaw')} = {ed('NacYaw')}° (the rotor yawed off the wind, which blows toward "
                        f"{wind_dir:g}°: semisub's rotor faces the wind)")
    if f("CompServo"):
        used = (": its steady schedule and rotor performance table give the operating point ([rotor]); its pitch "
                "and torque control's dynamics are not modelled") if "rotor" in values else ""
        left.append(f"{f.path.name}: CompServo = {f('CompServo')} (the turbine's controller{used})")
    if int(f("CompElast")) == 2:
        left.append(f"{f.path.name}: CompElast = 2 (BeamDyn blades; their mass is taken from ElastoDyn's blade files)")
    moored = "mooring_stiffness" in values["platform"]
    controlled = [d for d in dofs if d != "surge" or moored] + ["elastic 1"]
    values["control"], values["observer"] = _starting_design(values, controlled, Path(out).resolve().parent, src)
    src["control.modes"] = (f"semisub's starting design, not the deck's: each mode's real part shifted by "
                            f"{STARTING_DAMPING:g} × its natural frequency (about +{STARTING_DAMPING:.0%} of critical) on "
                            "each rigid mode with restoring and the first tower mode, at the design segment (see semisub modes)")
    src["observer.targets"] = f"semisub's starting design: each controlled mode's observer {OBSERVER_FACTOR:g} × faster"
    left += _unmodelled(deck)
    files = [x.path for k, x in deck.items() if isinstance(x, _File)] + [b.path for b in deck["ElastoDynBlade"]]
    files += deck.get("extra", [])  # the controller input and its rotor performance table
    files += [Path(str(pot) + ext) for ext in (".1", ".3", ".hst")]
    return Imported(values, src, left, notes, tuple(files))


_APPLIES_TO_STRIPS = ("Ca", "Cp", "Cb", "AxCa", "AxCp")
"""The coefficients HydroDyn applies to strip-theory members only (PropPot = False): a
potential-flow member takes its inertia, pressure and buoyancy from WAMIT, its drag alone from
strip theory."""


def _used_coefficients(hd: _File) -> dict[str, Any]:
    """HydroDyn's values with the coefficient entries no member uses taken out: a table (simple,
    depth-based, member-based) that no member's MCoefMod selects, a member-based row of a member
    that selects another, and the strip-theory-only coefficients (:data:`_APPLIES_TO_STRIPS`)
    where every member using them is a potential-flow one; what is left is what HydroDyn applies,
    so the key-by-key table lists a non-neutral value only where it acts."""
    v = dict(hd.values)
    rows = _table_rows(hd.path, "NMembers", len(v.get("MemberID", [])))
    use = [(mid, int(mod), not (k < len(rows) and len(rows[k]) > 10 and rows[k][10].lower() in ("true", "t")))
           for k, (mid, mod) in enumerate(zip(v.get("MemberID", []), v.get("MCoefMod", [])))]

    def strip_only(key: str, prefix: str) -> bool:
        rest = key[len(prefix):].rstrip("12")
        return rest in _APPLIES_TO_STRIPS
    for mod, prefix in ((1, "CylSimpl"), (2, "CylDpth")):
        users = [strip for _, m, strip in use if m == mod]
        for key in [k for k in v if k.startswith(prefix) and "MG" not in k]:
            if not users or (strip_only(key, prefix) and not any(users)):
                del v[key]
    ids = list(v.get("MemberID_HydCCyl", []))
    by_id = {mid: (m, strip) for mid, m, strip in use}
    for key in [k for k in v if k.startswith("CylMember") and "MG" not in k]:
        keep = [j for j, mid in enumerate(ids) if by_id.get(mid, (0, False))[0] == 3
                and (by_id[mid][1] or not strip_only(key, "CylMember"))]
        v[key] = [v[key][j] for j in keep if j < len(v[key])]
    if not any(strip for _, _, strip in use):  # no strip-theory member: their inertia and hydrostatics act on none
        for key in ("AxCa", "AxCp", "HstMod", "AMMod", "MHstLMod"):
            v.pop(key, None)
    return v


def _unmodelled(deck: dict) -> list[str]:
    """The generic listing of the key-by-key table (:func:`semisub.deck_keys.unmodelled`) over
    every file the table covers (the first blade file stands for the others: ElastoDyn reads each,
    and the table's blade keys are all read or without effect), HydroDyn's coefficients as far as
    its members use them (:func:`_used_coefficients`)."""
    files = [x for x in deck.values() if isinstance(x, _File)] + deck["ElastoDynBlade"][:1]
    return [line for x in files if x.kind in deck_keys.KINDS
            for line in deck_keys.unmodelled(x.kind, x.path.name,
                                             _used_coefficients(x) if x.kind == "HydroDyn" else dict(x.values))]


# ---------------------------------------------------------------- the deck at rest

def _strip_buoyancy(member: dict, ref_z: float) -> tuple[float, np.ndarray]:
    """The submerged volume [m³] of a member's cylinder below the still-water level and its centroid
    (x, y, z from the reference point): the axis's submerged length × πD²/4 (exact for a
    horizontal cut that misses the ends, Cavalieri), at the submerged part's middle."""
    a, b = np.asarray(member["end_a"], float), np.asarray(member["end_b"], float)
    za, zb = a[2] + ref_z, b[2] + ref_z
    if za >= 0 and zb >= 0:
        return 0.0, np.zeros(3)
    if za < 0 and zb < 0:
        lo, hi = 0.0, 1.0
    else:
        t = za / (za - zb)  # where the axis crosses the still-water level
        lo, hi = (0.0, t) if za < 0 else (t, 1.0)
    length = float(np.linalg.norm(b - a)) * (hi - lo)
    return math.pi / 4 * member["diameter"] ** 2 * length, a + (b - a) * 0.5 * (lo + hi)


def _static_load(deck: dict, values: dict, src: dict, left: list, notes: list, lines6: np.ndarray, rho: float,
                 g: float, ref: tuple, tip_mass: float, tip_x: float) -> None:
    """``platform.static_load``: the deck's net load at rest about the reference point O, as
    OpenFAST's modules apply it to the undisplaced platform.  HydroDyn's buoyancy ``ρ g PtfmVol0``
    at (PtfmCOBxt, PtfmCOByt) (its ``F_HS_Moment_Offset``: ``M_x = ρgV₀ y_B``, ``M_y = −ρgV₀ x_B``)
    and that of the strip-theory members (PropPot = False: ``ρ g V`` of their submerged part at its
    centroid), less ElastoDyn's weights (the platform at PtfmCM, the tower on its axis, the
    rotor–nacelle at its centre of mass: ``M_y = W x``), with the lines' force at rest (MoorPy) and
    HydroDyn's AddF0.  The components on DOFs semisub does not keep are listed, not written."""
    ed, hd = deck["ElastoDyn"], deck["HydroDyn"]
    p, sup = values["platform"], values["superstructure"]

    def vertical(force: float, x: float, y: float) -> np.ndarray:  # a vertical force at (x, y) about O
        return np.array([0.0, 0.0, force, force * y, -force * x, 0.0])

    from .config import MAX_STATIC_LOAD

    volume = hd.first("PtfmVol0")
    buoyancy = rho * g * volume
    parts = {f"{hd.path.name}: ρg PtfmVol0 at PtfmCOBxt/yt = ({hd.first('PtfmCOBxt'):g}, {hd.first('PtfmCOByt'):g}) m":
             vertical(buoyancy, hd.first("PtfmCOBxt"), hd.first("PtfmCOByt"))}
    strips = 0.0
    for m in p.get("members", []):
        if not m["potential_flow"]:
            v, c = _strip_buoyancy(m, ref[2])
            strips += v
            key = f"{hd.path.name}: {m['name']}'s buoyancy"
            parts[key] = vertical(rho * g * v, c[0], c[1])
    sec = sup["sections"]
    tower = float(np.trapezoid([x["mass_per_length"] for x in sec], [x["z"] for x in sec]))
    cm = p["center_of_mass"]
    parts[f"{ed.path.name}: PtfmMass's weight at PtfmCM"] = vertical(-g * p["mass"], cm[0], cm[1])
    parts[f"{ed.path.name}: the tower's weight"] = vertical(-g * tower, 0.0, 0.0)
    parts[f"{ed.path.name}: the rotor–nacelle's weight"] = vertical(-g * tip_mass, tip_x, 0.0)
    parts["the lines at rest (MoorPy)"] = lines6
    add = np.asarray(hd("AddF0"), float).ravel()
    parts[hd.where("AddF0")] = add
    f = sum(parts.values())
    for k in range(6):
        if not abs(f[k]) <= MAX_STATIC_LOAD:
            worst = max(parts, key=lambda n: abs(parts[n][k]))
            unit = "N" if k < 3 else "N·m"
            raise DeckError(f"{worst}: the deck's static load at rest on {RIGID_DOFS[k]} is {f[k]:.3g} {unit} (this part "
                            f"{parts[worst][k]:.3g}), beyond {MAX_STATIC_LOAD:g}: not a plausible platform")
    weight = g * (p["mass"] + tower + tip_mass)
    up = buoyancy + rho * g * strips
    net = f[2]
    kept = [RIGID_DOFS.index(d) for d in p["dofs"]]
    dropped = [(d, f[k]) for k, d in enumerate(RIGID_DOFS) if k not in kept and abs(f[k]) > 1e-9 * up]
    if dropped:
        left.append("the deck's static load on DOFs semisub does not keep: "
                    + ", ".join(f"{d} {x:+.4g} {'N' if RIGID_DOFS.index(d) < 3 else 'N·m'}" for d, x in dropped))
    out = [float(f[k]) if k in kept else 0.0 for k in range(6)]
    if any(out):
        p["static_load"] = out
        src["platform.static_load"] = (
            f"the deck at rest about O: {hd.path.name}: ρg PtfmVol0 at PtfmCOBxt/yt"
            + (", the PropPot = False members' buoyancy" if strips else "") + ", AddF0; "
            f"{ed.path.name}: the weights of PtfmMass at PtfmCM, the tower, the rotor–nacelle at its centre of mass"
            + ("; the lines at rest (MoorPy)" if np.any(lines6) else ""))
    if p["mass"] > 0 and weight > 0 and abs(net) > SINKING * weight:  # (a mass ≤ 0 is the configuration's to refuse)
        vol = hd("PtfmVol0")
        vol = vol[0] if isinstance(vol, (list, tuple)) and len(vol) == 1 else vol
        raise DeckError(f"{hd.where('PtfmVol0')} = {vol} m³ gives a buoyancy of {up:.4g} N against the weights "
                        f"{weight:.4g} N ({ed.where('PtfmMass')} = {p['mass']:g} kg and the rest) and the lines' "
                        f"{lines6[2]:.4g} N: out of vertical balance by {net:+.3g} N, "
                        f"{abs(net) / weight:.2g} × the weight, not a floating platform (check PtfmVol0, PtfmMass and "
                        "the lines)")
    if abs(net) > BALANCE * up:
        left.append(f"the deck at rest is out of vertical balance by {net:+.3g} N ({100 * net / up:+.2g} % of the "
                    "buoyancy): platform.static_load carries it, but the platform's mean heave, taken by semisub's "
                    "model linear about the undisplaced platform, is then large enough that the waterplane and the "
                    "lines would need relinearising there")
    notes.append(f"at rest: buoyancy {up:.4g} N (ρgV₀ {buoyancy:.4g} N"
                 + (f", the strip-theory members' {rho * g * strips:.4g} N" if strips else "")
                 + f"), weights (platform, tower {tower:.4g} kg, rotor–nacelle) {weight:.4g} N, lines {lines6[2]:.4g} N, "
                 f"AddF0 {add[2]:.4g} N: {net:+.3g} N unbalanced ({100 * net / up:+.2g} % of the buoyancy); "
                 f"platform.static_load [F_x, F_z, M_y] = [{f[0]:.4g} N, {f[2]:.4g} N, {f[4]:.4g} N·m]")


# ---------------------------------------------------------------- the wind on the rotor

_SWITCHES = (("Fst", "CompAero", (0, 1, 2, 3)), ("Fst", "CompInflow", (0, 1, 2)), ("Fst", "CompServo", (0, 1)),
             ("InflowWind", "WindType", (1, 2, 3, 4, 5, 6, 7)), ("ServoDyn", "PCMode", (0, 3, 4, 5)),
             ("ServoDyn", "VSContrl", (0, 1, 3, 4, 5)))
"""The switches the wind's import reads and the values OpenFAST allows them."""


def _check_switches(deck: dict) -> None:
    for kind, name, allowed in _SWITCHES:
        f = deck.get(kind)
        if f is None:
            continue
        v = f.integer(name)
        if v not in allowed:
            raise DeckError(f"{f.where(name)} = {v} is not allowed: one of {', '.join(map(str, allowed))}")


def _wind(deck: dict, values: dict, src: dict, left: list, notes: list, out_folder: Path) -> None:
    """``[wind]`` from the deck's aerodynamics (module docstring): InflowWind's steady wind, the
    rotor's diameter and hub height from ElastoDyn, and C_T and dT/dU from the controller's rotor
    performance table at the deck's initial rotor speed and pitch.  Where the thrust cannot be
    read, no ``[wind]`` is written and the list gives every value the deck does give."""
    _check_switches(deck)
    f, ed, iw, sd = deck["Fst"], deck["ElastoDyn"], deck["InflowWind"], deck["ServoDyn"]
    if iw is None:
        left.append(f"{f.path.name}: CompAero = {f('CompAero')} with CompInflow = {f('CompInflow')} (no InflowWind "
                    "wind to import: give [wind])")
        return
    wt = iw.integer("WindType")
    if wt != 1:
        left.append(f"{iw.where('WindType')}: WindType = {wt} (a wind file, not InflowWind's steady wind: give "
                    "wind.mean_speed, wind.spectrum and the rotor's wind.thrust_coefficient by hand)")
        return
    u, z_ref, alpha = iw.number("HWindSpeed"), iw.number("RefHt"), iw.number("PLExp")
    for name, x, lo, hi in (("HWindSpeed", u, 0.0, 80.0), ("RefHt", z_ref, 1.0, 1000.0), ("PLExp", alpha, 0.0, 1.0)):
        if not lo <= x <= hi:
            raise DeckError(f"{iw.where(name)} = {x:g} is not allowed: within [{lo:g}, {hi:g}]")
    if u == 0:
        notes.append(f"{iw.where('HWindSpeed')} = 0: still air, no [wind]")
        return
    prop = (iw.number("PropagationDir") + 180.0) % 360.0 - 180.0  # within [−180, 180)
    if prop != 0.0:
        left.append(f"{iw.where('PropagationDir')} = {iw('PropagationDir')}° (taken as wind.direction: the fore-aft "
                    "part of the wind's thrust, damping and turbulence; its side-to-side part is left out, with "
                    "sway and roll)")
    if iw.number("VFlowAng") % 360.0 != 0.0:
        left.append(f"{iw.where('VFlowAng')} = {iw('VFlowAng')}° (semisub's wind is horizontal)")
    tip, tilt = ed.number("TipRad"), math.radians(ed.number("ShftTilt"))
    hub = ed.number("Twr2Shft") + ed.number("OverHang") * math.sin(tilt)   # above the tower top
    rho_a = f.number("AirDens")
    if not (0 < tip <= MAX_TIP_RADIUS and 0 < rho_a <= 5):
        raise DeckError(f"{ed.where('TipRad')} = {tip:g} m, {f.where('AirDens')} = {rho_a:g} kg/m³: not a rotor in air")
    z_hub = ed.number("TowerHt") + hub
    if not z_hub > tip:
        raise DeckError(f"{ed.where('TowerHt')} = {ed('TowerHt')} m with Twr2Shft, OverHang and ShftTilt puts the hub "
                        f"at {z_hub:.4g} m, not above the still-water level by the rotor's radius {tip:g} m")
    u_hub = u * (z_hub / z_ref) ** alpha
    wind: dict[str, Any] = {"mean_speed": u, "reference_height": z_ref, "shear_exponent": alpha, "air_density": rho_a,
                            "spectrum": "none", **({"direction": prop} if prop else {})}
    if prop:
        src["wind.direction"] = f"{iw.where('PropagationDir')}: the direction the wind propagates toward"
    given = (f"[wind] mean_speed = {u:g}, reference_height = {z_ref:g}, shear_exponent = {alpha:g}, air_density = "
             f"{rho_a:g}, rotor_diameter = {2 * tip:g}, hub_above_top = {hub:.4g} and thrust_coefficient (C_T at "
             f"{u_hub:.4g} m/s at the hub)")
    src.update({"wind.mean_speed": iw.where("HWindSpeed"), "wind.reference_height": iw.where("RefHt"),
                "wind.shear_exponent": iw.where("PLExp"), "wind.air_density": f.where("AirDens"),
                "wind.spectrum": f"{iw.where('WindType')} = 1: a steady wind (give a spectrum for its turbulence)"})
    discon_path = None
    if sd is not None and sd.integer("PCMode") == 5 and sd.integer("VSContrl") == 5:
        discon_path = _resolve(sd.path, sd("DLL_InFile"), "the controller input file", "DLL_InFile")
    if discon_path is None:
        left.append(f"{f.path.name}: CompAero = {f('CompAero')}: the rotor's thrust (no ROSCO controller with a rotor "
                    f"performance table in ServoDyn: give {given})")
        return
    try:
        discon = read_discon(discon_path)
        perf, size = performance_file(discon)
        perf = _resolve(discon_path, str(perf), "the rotor performance table", "PerfFileName")
        table = read_performance_table(perf, size)
        gearbox = ed.number("GBoxEff") / 100.0
        if not 0.5 <= gearbox <= 1.0:
            raise DeckError(f"{ed.where('GBoxEff')} = {ed('GBoxEff')} % is not allowed: a percentage within [50, 100] "
                            "(ElastoDyn's is in %: 94.4, not 0.944)")
        schedule = schedule_from_discon(discon, gearbox_efficiency=gearbox)
    except TurbineError as exc:
        raise DeckError(str(exc)) from None
    deck.setdefault("extra", []).extend([discon_path, perf])
    blade = discon.number("WE_BladeRadius") if "we_bladeradius" in discon.lines else None
    if blade is not None and not math.isclose(blade, tip, rel_tol=0.01):
        left.append(f"{discon.where('WE_BladeRadius')} = {blade:g} m differs from {ed.where('TipRad')} = {tip:g} m: "
                    "the operating point uses TipRad")
    try:
        op = operating_point(table, schedule, tip, rho_a, u_hub)
    except TurbineError as exc:
        left.append(f"{iw.where('HWindSpeed')} = {u:g} m/s ({u_hub:.4g} m/s at the hub): no operating point of the "
                    f"deck's controller there ({exc}): give {given}")
        return
    if op.ct < 0:
        left.append(f"{perf.name}: C_T = {op.ct:.3g} < 0 at the operating point (TSR {op.tsr:.3g}, pitch "
                    f"{math.degrees(op.pitch):.3g}°: a rotor the wind pulls upwind, which semisub's [wind] does not take: "
                    f"give {given})")
        return
    if schedule.peak_shaving is not None and u_hub < schedule.peak_shaving[0][0]:
        left.append(f"{iw.where('HWindSpeed')} = {u:g} m/s ({u_hub:.4g} m/s at the hub) is below the controller's "
                    f"schedule ({discon.where('PS_WindSpeeds')} starts at {schedule.peak_shaving[0][0]:g} m/s): a "
                    "turbine idles below its cut-in, which DISCON.IN does not give (set rotor.cut_in)")
    if schedule.peak_shaving is not None and u_hub > schedule.peak_shaving[0][-1]:
        left.append(f"{iw.where('HWindSpeed')} = {u:g} m/s ({u_hub:.4g} m/s at the hub) is beyond the controller's "
                    f"schedule ({discon.where('PS_WindSpeeds')} ends at {schedule.peak_shaving[0][-1]:g} m/s): a turbine "
                    "is parked above its cut-out, which DISCON.IN does not give (set rotor.cut_out)")
    wind.update(rotor_diameter=2 * tip, hub_above_top=hub)
    values["rotor"] = {"controller": os.path.relpath(discon_path.resolve(), Path(out_folder).resolve()),
                       **({"gearbox_efficiency": round(gearbox, 12)} if gearbox != 1.0 else {})}
    src.update({"wind.rotor_diameter": f"{ed.path.name}: 2 × TipRad (the performance table's radius)",
                "wind.hub_above_top": f"{ed.path.name}: Twr2Shft + OverHang·sin(ShftTilt), above TowerHt",
                "rotor.controller": f"{sd.where('DLL_InFile')}: the operating point from its schedule and {perf.name}",
                "rotor.gearbox_efficiency": f"{ed.where('GBoxEff')} / 100"})
    notes.append(f"the rotor at {u_hub:.4g} m/s at the hub ({z_hub:.4g} m), as its controller runs it: region "
                 f"{op.region}, {op.rotor_speed * 30 / math.pi:.4g} rpm (TSR {op.tsr:.3g}), pitch "
                 f"{math.degrees(op.pitch):.3g}°: C_T {op.ct:.4f}, thrust {op.thrust:.4g} N, dT/dU "
                 f"{op.dthrust_dwind:.4g} N·s/m at that speed and pitch ({op.regulated_dthrust_dwind:.4g} along the "
                 "controller's schedule); the deck's initial RotSpeed and BlPitch are a simulation's start, not read")
    values["wind"] = wind


SINKING = 0.5
"""The share of its weight by which a deck at rest may be out of vertical balance before it is refused
(a displaced volume of 1 m³ under a 13,000 t platform had been imported with a note)."""
BALANCE = 0.01
"""The share of the buoyancy a deck may be out of vertical balance at rest before it is listed."""
STARTING_DAMPING = 0.05
"""The imported configuration's starting design shifts each controlled mode's real part by this
times its natural frequency (for a lightly damped mode, that much more critical damping)."""
OBSERVER_FACTOR = 3.0
"""Its observer targets: each controlled mode's shift this many times the control's."""


CUT_OFF_SHARE = 0.01
"""The share of the sea's variance SeaState's cut-off frequencies may drop before they are listed."""


def _cut_offs(ss: "_File", sea: dict, left: list) -> None:
    """SeaState's ``WvLowCOff`` and ``WvHiCOff``: OpenFAST's sea has no energy outside them, semisub's
    is the whole JONSWAP; listed where they drop more than :data:`CUT_OFF_SHARE` of its variance
    (an empty band refused)."""
    from .sea.spectrum import Jonswap

    lo, hi = ss.number("WvLowCOff"), ss.number("WvHiCOff")
    if not 0 <= lo < hi:
        raise DeckError(f"{ss.where('WvLowCOff')} = {lo:g} and WvHiCOff = {hi:g} rad/s are not allowed: a band "
                        "0 ≤ WvLowCOff < WvHiCOff (OpenFAST's sea lies within it)")
    spec = Jonswap(sea["significant_wave_height"], sea["peak_period"], sea.get("peak_enhancement", 3.3))
    kept = float((spec.energy_above(lo) - spec.energy_above(hi)) / spec.total_energy)
    if 1.0 - kept > CUT_OFF_SHARE:
        left.append(f"{ss.where('WvLowCOff')} and WvHiCOff = {lo:g} … {hi:g} rad/s: OpenFAST's sea keeps only that "
                    f"band, {100 * kept:.3g} % of the JONSWAP's variance; semisub's sea is the whole spectrum")


def _design_segment(sea: dict, src: dict, data_range: tuple[float, float]) -> None:
    """``sea.segment``: of the equal-energy segments whose centre the WAMIT data cover, the one whose
    centre is nearest the spectral peak 2π/Tp (the dissertation's default, segment 2, may lie below a
    WAMIT file's first frequency)."""
    from .config import SeaConfig
    from .pipeline import build_partition, build_spectrum

    try:
        cfg = SeaConfig(**sea)
    except ValueError as exc:  # pydantic's ValidationError is a ValueError
        errs = getattr(exc, "errors", lambda: [])()
        why = "; ".join(f"{'Hs' if e['loc'][0] == 'significant_wave_height' else 'Tp'}: {e['msg'].lower()}"
                        for e in errs if e.get("loc") and e["loc"][0] in ("significant_wave_height", "peak_period"))
        raise DeckError(f"{src.get('sea.significant_wave_height', 'SeaState')}: the deck's sea state (Hs "
                        f"{sea['significant_wave_height']:g} m, Tp {sea['peak_period']:g} s) is refused: "
                        f"{why or str(exc).splitlines()[1].strip()} (semisub's seas: Hs (0, 30] m, Tp [1, 40] s)") from None
    centres = build_partition(cfg, build_spectrum(cfg)).centres
    lo, hi = data_range
    inside = [k for k, c in enumerate(centres, start=1) if lo <= c <= hi]
    if not inside:
        raise DeckError(f"none of the sea's {len(centres)} segment centres ({centres.min():.3g}–{centres.max():.3g} rad/s) "
                        f"lies in the WAMIT data's range [{lo:.3g}, {hi:.3g}] rad/s")
    peak = 2 * math.pi / float(sea["peak_period"])
    sea["segment"] = min(inside, key=lambda k: abs(centres[k - 1] - peak))
    src["sea.segment"] = (f"semisub: of the {len(centres)} equal-energy segments, the one whose centre is nearest the "
                          f"spectral peak {peak:.3g} rad/s within the WAMIT data")


def _starting_design(values: dict, controlled: list[str], folder: Path, src: dict) -> tuple[dict, dict]:
    """``[control]`` and ``[observer]`` of a starting design on the imported model: the modes'
    natural frequencies from its design segment's model (``semisub modes``)."""
    from .config import resolve_paths, config_from_dict
    from .errors import ModalError
    from .plant import segment_model

    try:
        model = segment_model(config_from_dict(resolve_paths(values, folder)))
    except SemisubError as exc:
        raise DeckError(f"the configuration imported from the deck is refused: {_from_deck(exc, src)}") from None
    modes, targets = [], []
    for label in controlled:
        try:
            w = abs(model.basis.find(label).eigenvalue)
        except ModalError:
            continue  # a mode this model does not have
        shift = -STARTING_DAMPING * float(w)
        modes.append({"mode": label, "real_part_shift": shift})
        targets.append({"mode": label, "shift": [OBSERVER_FACTOR * shift, 0.0]})
    return {"modes": modes}, {"method": "place", "targets": targets}


# ---------------------------------------------------------------- the TOML file

def _toml(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        x = float(v)
        return repr(x) if math.isfinite(x) else "nan"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    raise TypeError(f"no TOML for {type(v).__name__}")


def render_toml(imp: Imported, fst: str | os.PathLike) -> str:
    """The configuration file: every imported number with its source (deck file and parameter) in a
    comment, what the deck holds that semisub does not model listed at the top."""
    lines = [f"# semisub configuration imported from the OpenFAST deck {Path(fst).name} (semisub import-openfast;",
             f"# read by {_reader_label()}). Each value's comment names the deck file and parameter it comes from.",
             "# Not imported (semisub does not model it):"] + [f"#   - {x}" for x in imp.left_out] + [""]
    for table, body in imp.values.items():
        arrays = {k: v for k, v in body.items() if k in ("members", "modes", "targets")}
        lines.append(f"[{table}]")
        for key, val in body.items():
            if key in arrays:
                continue
            where = imp.sources.get(f"{table}.{key}")
            if key in ("sections", "mooring_stiffness", "added_damping", "quadratic_damping") and isinstance(val, list):
                lines.append(f"{key} = [" + (f"  # {where}" if where else ""))
                lines += [f"    {_toml(x)}," for x in val]
                lines.append("]")
                continue
            lines.append(f"{key} = {_toml(val)}" + (f"  # {where}" if where else ""))
        for key, rows in arrays.items():
            where = imp.sources.get(f"{table}.{key}")
            lines.append("")
            if where:
                lines.append(f"# {table}.{key}: {where}")
            for row in rows:
                lines.append(f"[[{table}.{key}]]")
                lines += [f"{k} = {_toml(x)}" for k, x in row.items()]
        lines.append("")
    return "\n".join(lines)


def _from_deck(exc: Exception, sources: dict[str, str]) -> str:
    """A configuration refusal with the deck's file and parameter the refused key came from."""
    msg = str(exc).splitlines()[0]
    m = re.match(r"([a-z_]+\.[a-z_]+)", msg)
    where = sources.get(m.group(1)) if m else None
    return (f"{where}: " if where else "") + msg


def _check_finite(values: Any, sources: dict[str, str], key: str = "") -> None:
    """Every number of the configuration finite, or refused naming its key and source."""
    if isinstance(values, dict):
        for k, v in values.items():
            _check_finite(v, sources, f"{key}.{k}" if key else k)
    elif isinstance(values, (list, tuple)):
        for v in values:
            _check_finite(v, sources, key)
    elif isinstance(values, (float, np.floating)) and not math.isfinite(float(values)):
        top = ".".join(key.split(".")[:2])
        raise DeckError(f"{sources.get(top, 'the deck')}: {key} = {values} is not a finite number (an implausible value "
                        "in the deck)")


def write_config(fst: str | os.PathLike, out: str | os.PathLike) -> Imported:
    """Import ``fst`` and write the configuration to ``out`` atomically, after checking that semisub
    loads it (a refused configuration is never written; a deck file is never overwritten)."""
    import tomllib

    from .config import resolve_paths, config_from_dict
    from .fileio import write_text_atomic

    out = Path(out)
    if out.is_dir():
        raise DeckError(f"--out {str(out)!r} is a folder: give the configuration file's name")
    with np.errstate(all="ignore"):  # an implausible number is refused below by name, not warned about
        try:
            imp = import_openfast(fst, out)
        except (ValueError, TypeError, ZeroDivisionError, IndexError, KeyError, OverflowError) as exc:
            if isinstance(exc, ConfigError):
                raise
            raise DeckError(f"{fst}: a value of the deck cannot be used ({type(exc).__name__}: "
                            f"{str(exc).splitlines()[0] if str(exc) else ''})") from None
    read = {p.resolve() for p in imp.files}
    if out.resolve() in read:
        raise DeckError(f"--out {str(out)!r} is a file of the deck: write the configuration elsewhere")
    _check_finite(imp.values, imp.sources)
    text = render_toml(imp, fst)
    try:  # its paths relative to its own folder, as load_config reads them
        config_from_dict(resolve_paths(tomllib.loads(text), out.resolve().parent))
    except ConfigError as exc:
        raise DeckError(f"the configuration imported from {fst} is refused: {_from_deck(exc, imp.sources)}") from None
    folder = out.resolve().parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise DeckError(f"--out {str(out)!r}: its folder cannot be made ({exc.strerror})") from None
    if not os.access(folder, os.W_OK):
        raise DeckError(f"--out {str(out)!r}: its folder {folder} is not writable")
    write_text_atomic(out, text)
    return imp
