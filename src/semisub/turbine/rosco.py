"""ROSCO's files, read into typed records or refused naming the file and line (issue 42).

* the controller input (``DISCON.IN``): ``value(s)  ! NAME - description`` lines, read by name
  (:func:`read_discon`, :class:`Discon`), and the steady schedule its settings give
  (:func:`schedule_from_discon`);
* the rotor performance table (``Cp_Ct_Cq.*.txt``) its ``PerfFileName`` names
  (:func:`read_performance_table`), which ROSCO's controller reads by position.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..fileio import fortran_float
from .rotor import PerformanceTable, Schedule, TurbineError


def _number(x: str) -> float:
    try:
        return fortran_float(x)
    except (TypeError, ValueError):
        return float("nan")


def _text(path: Path, what: str) -> str:
    if path.is_dir():
        raise TurbineError(f"{path}: a folder, not the {what}")
    if not path.is_file():
        raise TurbineError(f"{path}: no such {what}")
    raw = path.read_bytes()
    if b"\0" in raw:
        raise TurbineError(f"{path}: not a text file (a NUL byte)")
    return raw.decode("utf-8", errors="replace")


@dataclass(frozen=True)
class Discon:
    """A ROSCO controller input: each named line's value tokens and line number, by lower-case name."""

    path: Path
    lines: dict[str, tuple[tuple[str, ...], int]]
    empty: dict[str, int] = None  # type: ignore[assignment]
    """Names given on a line without a value (lower case → line)."""

    def where(self, name: str) -> str:
        hit = self.lines.get(name.lower())
        return f"{self.path.name}: {name}" + (f" (line {hit[1]})" if hit else "")

    def tokens(self, name: str) -> tuple[str, ...]:
        """The value tokens of the line naming ``name``, refused where no line names it."""
        hit = self.lines.get(name.lower())
        if hit is None and name.lower() in (self.empty or {}):
            raise TurbineError(f"{self.path}, line {self.empty[name.lower()]}: {name} has no value")
        if hit is None:
            raise TurbineError(f"{self.path}: no line names {name} (a ROSCO controller input names it once)")
        if not hit[0]:
            raise TurbineError(f"{self.path}, line {hit[1]}: {name} has no value")
        return hit[0]

    def numbers(self, name: str, count: int | None = None) -> NDArray[np.float64]:
        """The finite numbers of ``name``'s line (``count`` of them where given)."""
        toks = self.tokens(name)
        x = np.array([_number(t) for t in toks])
        line = self.lines[name.lower()][1]
        if x.size == 0 or not np.all(np.isfinite(x)):
            raise TurbineError(f"{self.path}, line {line}: {name} = {' '.join(toks)!r} is not allowed: finite numbers")
        if count is not None and x.size != count:
            raise TurbineError(f"{self.path}, line {line}: {name} has {x.size} values, {count} expected")
        return x

    def number(self, name: str) -> float:
        """One finite number."""
        return float(self.numbers(name, 1)[0])

    def integer(self, name: str, allowed: tuple[int, ...]) -> int:
        """A switch: one integer among ``allowed``."""
        x = self.number(name)
        if x != int(x) or int(x) not in allowed:
            raise TurbineError(f"{self.path}, line {self.lines[name.lower()][1]}: {name} = {x:g} is not allowed: "
                               f"one of {', '.join(map(str, allowed))}")
        return int(x)


_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def read_discon(path: str | Path) -> Discon:
    """A ROSCO controller input's named lines (a name given on two lines is refused)."""
    path = Path(path)
    lines: dict[str, tuple[tuple[str, ...], int]] = {}
    empty: dict[str, int] = {}
    for k, line in enumerate(_text(path, "controller input file (DISCON.IN)").splitlines(), start=1):
        value, bang, rest = line.partition("!")
        name = rest.split()[0] if bang and rest.split() else ""
        if name and not value.strip() and _NAME.match(name) and line[: len(line) - len(line.lstrip())] != "" \
                and " - " in rest:  # "   ! NAME - description": a parameter's line without its value
            empty.setdefault(name.lower(), k)
            continue
        if not value.strip() or not _NAME.match(name):  # a comment or section line
            continue
        name = name.lower()
        if name in lines:
            raise TurbineError(f"{path}, line {k}: a second {rest.split()[0]} line (the first is line {lines[name][1]})")
        lines[name] = (tuple(value.split()), k)
    if "perffilename" not in lines:
        raise TurbineError(f"{path}: no PerfFileName line: not a ROSCO controller input")
    return Discon(path, lines, empty)


def performance_file(discon: Discon) -> tuple[Path, tuple[int, int] | None]:
    """The rotor performance table the controller input names (relative to its folder) and its
    ``PerfTableSize`` (pitch angles, tip-speed ratios; None where the input has none)."""
    toks = discon.tokens("PerfFileName")
    name = " ".join(toks).strip().strip('"').strip("'")
    if not name:
        raise TurbineError(f"{discon.path}, line {discon.lines['perffilename'][1]}: PerfFileName is empty")
    path = Path(name)
    path = path if path.is_absolute() else (discon.path.parent / path)
    size = None
    if "perftablesize" in discon.lines:
        toks, k = discon.lines["perftablesize"]
        if len(toks) != 2 or not all(t.isdigit() for t in toks):
            raise TurbineError(f"{discon.path}, line {k}: PerfTableSize = {' '.join(toks)!r} is not allowed: two counts "
                               "(pitch angles, tip-speed ratios)")
        size = (int(toks[0]), int(toks[1]))
    return path, size


_PERF_SECTIONS = (("pitch", "pitch angle vector"), ("tsr", "tsr vector"), ("u", "wind speed vector"),
                  ("cp", "power coefficient"), ("ct", "thrust coefficient"), ("cq", "torque coefficient"))
"""ROSCO's rotor performance table's sections, in the order its controller reads them."""


def read_performance_table(path: str | Path, size: tuple[int, int] | None = None) -> PerformanceTable:
    """ROSCO's rotor performance table (``Cp_Ct_Cq``) as a :class:`PerformanceTable` (pitch in rad).

    ROSCO's controller reads the file by position, so it is refused, naming the file and line,
    unless it holds the pitch vector, the TSR vector and the power, thrust and torque tables in that
    order, each vector the entries its header says (and the controller input's PerfTableSize,
    ``size``), rising and plausible (pitch within ±90°, TSR within (0, 100]), and each table one
    finite row of one value per pitch angle for every TSR."""
    path = Path(path)
    sections: dict[str, tuple[int, str, list[tuple[int, list[str]]]]] = {}
    current = None
    for k, line in enumerate(_text(path, "rotor performance table (the controller input's PerfFileName)")
                             .splitlines(), start=1):
        text = line.strip()
        if text.startswith("#"):
            low = text.lower()
            current = next((name for name, key in _PERF_SECTIONS if key in low), None)
            if current is not None:
                if current in sections:
                    raise TurbineError(f"{path}, line {k}: a second {text.lstrip('# ')!r} section")
                sections[current] = (k, text, [])
            continue
        if text and current is not None:
            sections[current][2].append((k, text.split()))
    for name, key in _PERF_SECTIONS:
        if name != "u" and name not in sections:
            raise TurbineError(f"{path}: no '# {key.capitalize()}' section: not a ROSCO rotor performance table")
    order = [n for n, _ in _PERF_SECTIONS if n in sections]
    if [sections[n][0] for n in order] != sorted(sections[n][0] for n in order):
        raise TurbineError(f"{path}, line {max(sections[n][0] for n in order)}: the sections are out of ROSCO's order "
                           "(pitch, TSR, wind speed, power, thrust, torque), which its controller reads by position")

    def numbers(line: int, toks: list[str]) -> NDArray:
        x = np.array([_number(t) for t in toks])
        bad = np.flatnonzero(~np.isfinite(x))
        if bad.size:
            raise TurbineError(f"{path}, line {line}: {toks[bad[0]]!r} is not a finite number")
        return x

    def vector(name: str, lo: float, hi: float) -> NDArray:
        k, head, rows = sections[name]
        x = np.concatenate([numbers(line, toks) for line, toks in rows]) if rows else np.zeros(0)
        m = re.search(r"(\d+)\s+entries", head)
        if m and int(m.group(1)) != x.size:
            raise TurbineError(f"{path}, line {k}: the header says {m.group(1)} entries, the vector has {x.size}")
        if x.size < 4 or np.any(np.diff(x) <= 0) or x[0] <= lo or x[-1] > hi:
            raise TurbineError(f"{path}, line {k}: {head.lstrip('# ')!r} must be at least 4 values, rising, within "
                               f"({lo:g}, {hi:g}]")
        return x

    pitch, tsr = vector("pitch", -90.0, 90.0), vector("tsr", 0.0, 100.0)
    if size is not None and size != (pitch.size, tsr.size):
        raise TurbineError(f"{path}: {pitch.size} pitch angles and {tsr.size} tip-speed ratios, but the controller "
                           f"input's PerfTableSize says {size[0]} and {size[1]}: ROSCO would read another table")
    tables = {}
    for name in ("cp", "ct", "cq"):
        k, head, rows = sections[name]
        if len(rows) != tsr.size:
            raise TurbineError(f"{path}, line {k}: the {head.lstrip('# ').lower()} has {len(rows)} rows, one per TSR "
                               f"({tsr.size}) needed")
        table = np.empty((tsr.size, pitch.size))
        for i, (line, toks) in enumerate(rows):
            if len(toks) != pitch.size:
                raise TurbineError(f"{path}, line {line}: {len(toks)} values, one per pitch angle ({pitch.size}) needed")
            table[i] = numbers(line, toks)
            limit = 10.0 if name == "ct" else 100.0  # Cp and Cq run far negative at high TSR and pitch
            if np.any(np.abs(table[i]) > limit):
                raise TurbineError(f"{path}, line {line}: a {head.lstrip('# ').lower()} beyond ±{limit:g}: not a rotor's")
        tables[name] = table
    if np.max(tables["cp"]) > 16 / 27:
        raise TurbineError(f"{path}: a power coefficient of {np.max(tables['cp']):.4g}, above Betz's 16/27: not a rotor's")
    return PerformanceTable(np.radians(pitch), tsr, tables["cp"], tables["ct"], source=path.name)


MIN_EFFICIENCY = 0.5
"""The least generator or gearbox efficiency taken (below it a fraction written where a percentage
belongs, 0.944 for 94.4 %, is the likelier reading)."""
MAX_TIP_SPEED = 150.0
"""[m/s] The fastest blade tip a rated rotor speed may give (offshore rotors run 80–100 m/s)."""
MIN_POWER, MAX_POWER = 1e3, 1e9
"""[W] The rated power's plausible range."""


def schedule_from_discon(discon: Discon, *, gearbox_efficiency: float = 1.0, cut_in: float | None = None,
                         cut_out: float | None = None) -> Schedule:
    """The steady schedule of a ROSCO controller input (:class:`Schedule`): ``VS_ControlMode`` 1 (the
    k ω² law, ``VS_Rgn2K``) or 2–3 (TSR tracking, ``VS_TSRopt``), rated speed ``PC_RefSpd`` and
    ``VS_RefSpd``, minimum speed ``VS_MinOMSpd`` (generator side, through ``WE_GearboxRatio``),
    the rated torque ``VS_RtTq`` (``VS_ConstPower`` 0) or ``VS_RtPwr`` / (``VS_GenEff`` ω_rated)
    (``VS_ConstPower`` 1), on the rotor side through the gear ratio and ``gearbox_efficiency``
    (ElastoDyn's ``GBoxEff``, which DISCON.IN does not hold), the minimum pitch
    max(``PC_MinPit``, ``PC_FinePit``) and, with ``PS_Mode`` 1, ``PS_WindSpeeds`` /
    ``PS_BldPitchMin``; ``PC_ControlMode`` 0 holds the pitch.  Cut-in and cut-out are not in
    DISCON.IN: the caller's."""
    d = discon
    mode = d.integer("VS_ControlMode", (0, 1, 2, 3, 4))
    if mode in (0, 4):
        raise TurbineError(f"{d.where('VS_ControlMode')} = {mode} is not allowed: semisub's schedule reads the k ω² law "
                           "(1) and TSR tracking (2, 3); 0 has no torque control, 4 is a torque-based TSR tracking "
                           "it does not read")
    n = d.number("WE_GearboxRatio")
    if not n >= 1:
        raise TurbineError(f"{d.where('WE_GearboxRatio')} = {n:g} is not allowed: ≥ 1")
    if not MIN_EFFICIENCY <= gearbox_efficiency <= 1:
        raise TurbineError(f"gearbox efficiency = {gearbox_efficiency:g} is not allowed: within [{MIN_EFFICIENCY:g}, 1]")
    eff = d.number("VS_GenEff") / 100.0
    if not MIN_EFFICIENCY <= eff <= 1:
        raise TurbineError(f"{d.where('VS_GenEff')} = {eff * 100:g} % is not allowed: a percentage within "
                           f"[{100 * MIN_EFFICIENCY:g}, 100] (ROSCO's is in %: 94.4, not 0.944)")
    pc_ref, vs_ref = d.number("PC_RefSpd"), d.number("VS_RefSpd")
    for name, x in (("PC_RefSpd", pc_ref), ("VS_RefSpd", vs_ref)):
        if not x > 0:
            raise TurbineError(f"{d.where(name)} = {x:g} rad/s is not allowed: > 0 (the rated generator speed)")
    if "we_bladeradius" in d.lines:
        tip = pc_ref / n * d.number("WE_BladeRadius")
        if not tip <= MAX_TIP_SPEED:
            raise TurbineError(f"{d.where('PC_RefSpd')} = {pc_ref:g} rad/s (the generator's) through WE_GearboxRatio "
                               f"{n:g} gives a tip speed of {tip:.4g} m/s at WE_BladeRadius {d.number('WE_BladeRadius'):g} m: "
                               f"beyond any rotor's {MAX_TIP_SPEED:g} m/s (a speed in rpm, not rad/s?)")
    if not math.isclose(pc_ref, vs_ref, rel_tol=1e-3):
        raise TurbineError(f"{d.where('PC_RefSpd')} = {pc_ref:g} and {d.where('VS_RefSpd')} = {vs_ref:g} rad/s differ: "
                           "semisub's schedule has one rated speed")
    if d.integer("VS_ConstPower", (0, 1)):
        power = d.number("VS_RtPwr")
        if not MIN_POWER <= power <= MAX_POWER:
            raise TurbineError(f"{d.where('VS_RtPwr')} = {power:g} W is not allowed: within [{MIN_POWER:g}, {MAX_POWER:g}]")
        torque_hss = power / (eff * vs_ref)
    else:
        torque_hss = d.number("VS_RtTq")
        if not 0 < torque_hss * vs_ref <= MAX_POWER:
            raise TurbineError(f"{d.where('VS_RtTq')} = {torque_hss:g} N·m is not allowed: > 0, and at VS_RefSpd "
                               f"{vs_ref:g} rad/s at most {MAX_POWER:g} W")
    min_speed = d.number("VS_MinOMSpd") / n
    if not 0 <= min_speed * n <= vs_ref:
        raise TurbineError(f"{d.where('VS_MinOMSpd')} = {min_speed * n:g} rad/s is not allowed: within [0, VS_RefSpd "
                           f"{vs_ref:g}]")
    tsr = gain = None
    if mode == 1:
        k = d.number("VS_Rgn2K")
        if not k > 0:
            raise TurbineError(f"{d.where('VS_Rgn2K')} = {k:g} is not allowed: > 0 (the k ω² law's gain)")
        gain = k * n**3 / gearbox_efficiency
    else:
        tsr = d.number("VS_TSRopt")
        if not 0 < tsr <= 100:
            raise TurbineError(f"{d.where('VS_TSRopt')} = {tsr:g} is not allowed: within (0, 100]")
    lo, hi = d.number("PC_MinPit"), d.number("PC_MaxPit")
    fine = d.number("PC_FinePit")
    if not (-math.pi / 2 <= lo < hi <= math.pi / 2 and -math.pi / 2 <= fine < hi):
        raise TurbineError(f"{d.where('PC_MinPit')} = {lo:g}, {d.where('PC_MaxPit')} = {hi:g}, {d.where('PC_FinePit')} "
                           f"= {fine:g} rad: not allowed: −π/2 ≤ PC_MinPit < PC_MaxPit ≤ π/2 and PC_FinePit below "
                           "PC_MaxPit (radians)")
    shaving = None
    if d.integer("PS_Mode", (0, 1, 2, 3)):
        count = d.number("PS_BldPitchMin_N")
        if count != int(count) or not 1 <= count <= 10000:
            raise TurbineError(f"{d.where('PS_BldPitchMin_N')} = {count:g} is not allowed: a count within [1, 10000]")
        u = d.numbers("PS_WindSpeeds", int(count))
        p = d.numbers("PS_BldPitchMin", int(count))
        bad = np.flatnonzero(np.diff(u) <= 0)
        if u[0] < 0 or bad.size:
            raise TurbineError(f"{d.where('PS_WindSpeeds')}: must rise from ≥ 0 m/s"
                               + (f": {u[bad[0]]:g} then {u[bad[0] + 1]:g}" if bad.size else f": starts at {u[0]:g}"))
        if np.any(np.abs(p) > math.pi / 2):
            raise TurbineError(f"{d.where('PS_BldPitchMin')}: {p[np.argmax(np.abs(p))]:g} rad is not allowed: within "
                               "±π/2 (radians)")
        shaving = (tuple(u.tolist()), tuple(p.tolist()))
    pitch_control = d.integer("PC_ControlMode", (0, 1, 2)) != 0
    return Schedule(rated_speed=pc_ref / n, rated_torque=n * torque_hss / gearbox_efficiency,
                    minimum_speed=min_speed, optimal_tsr=tsr, torque_gain=gain, minimum_pitch=max(lo, fine),
                    maximum_pitch=hi, peak_shaving=shaving, pitch_control=pitch_control, cut_in=cut_in,
                    cut_out=cut_out, source=d.path.name)
