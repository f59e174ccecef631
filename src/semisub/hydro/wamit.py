r"""Read WAMIT output (``.1``, ``.3``, ``.hst``) into :class:`TabulatedHydrodynamics`.

WAMIT writes nondimensional coefficients (WAMIT User Manual v7, §4.2–4.3), with ULEN = L,
water density ρ and gravity g stated by the user (``hydrodynamics.wamit_length``,
``water_density``, ``gravity``):

* ``.1``: ``PER I J Ā(I,J) B̄(I,J)``; ``A = Ā ρ L^k``, ``B = B̄ ρ ω L^k`` with k = 3, 4, 5 for
  translation–translation, mixed and rotation–rotation pairs; ``PER = −1`` (ω = 0) and
  ``PER = 0`` (ω = ∞) carry Ā only and are not used;
* ``.3``: ``PER β I |X̄| arg X̄ Re X̄ Im X̄``; ``X = X̄ ρ g L^m`` per unit wave amplitude, m = 2 for
  forces and 3 for moments; the heading β = 0 is taken;
* ``.hst``: ``I J C̄(I,J)``; ``C = C̄ ρ g L^k`` with k = 2, 3, 4 (required: without it the platform
  would have no restoring);
* ``.8`` (momentum conservation) or ``.9`` (pressure integration), the mean drift force, read on
  request (:func:`read_wamit_drift`): ``PER β₁ β₂ I |F̄| arg F̄ Re F̄ Im F̄``, ``F̄ = F̄_nd ρ g L`` per
  unit wave amplitude squared for forces (``ρ g L²`` for moments); the unidirectional head sea
  β₁ = β₂ = 0 and the horizontal modes 1, 2 are taken.  They are WAMIT's for its own body's
  motion (its ``.frc``), not semisub's coupled model's.

I is the mode of the force and J that of the motion.  WAMIT's time dependence is ``e^{iωt}``,
so its complex excitation is the complex conjugate of Capytaine's (Capytaine's own exporter,
``capytaine.io.wamit``, writes ``conj``), and semisub's ``X`` (``hydro.tabulated_io``) equals
WAMIT's ``X`` directly.  Capytaine 3.0's exporter writes the radiating DOF in column I of the
``.1`` file, the transpose of the manual's convention; the two differ only in the antisymmetric
(discretisation-error) part, which semisub removes anyway (``docs/theory.md``).
"""

from __future__ import annotations

import logging
import math
import os
from pathlib import Path

import numpy as np

from ..conventions import RIGID_DOFS
from ..errors import HydrodynamicsError
from ..fileio import fortran_float, is_number
from .coefficients import TabulatedHydrodynamics

LOG = logging.getLogger(__name__)

HEADING_TOLERANCE = 1e-6
"""[deg] How close to 0° a ``.3`` heading must be to be taken as the head sea."""
MODULUS_TOLERANCE = 1e-3
"""Relative disagreement allowed between a ``.3`` line's modulus and its real and imaginary parts
(the file's own rounding is ~1e-6); more means a damaged line."""


def _lines(path: Path) -> list[tuple[int, list[float]]]:
    """(line number, numbers) of every non-blank line; refuses a line that is not numbers.

    A first line without a single number in it is a header and skipped; any other line that does
    not parse (a typo, a truncated number, bytes that are not text) is refused, naming the line.
    """
    if path.is_dir():
        raise HydrodynamicsError(f"hydrodynamics.file: WAMIT file {str(path)!r} is a folder: give the files' path "
                                 "without .1/.3/.hst (e.g. HydroData/hull)")
    if not path.is_file():
        raise HydrodynamicsError(f"hydrodynamics.file: WAMIT file {str(path)!r} does not exist")
    raw = path.read_bytes()
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise HydrodynamicsError(f"{path} line {line} is not text (byte {exc.start}): a WAMIT file is ASCII") from None
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        parts = line.split()
        if not parts:
            continue
        try:
            vals = [fortran_float(p) for p in parts]
        except ValueError:
            if n == 1 and not any(is_number(p) for p in parts):
                continue  # a header line
            raise HydrodynamicsError(f"{path} line {n} is not numeric: {line.strip()[:60]!r}") from None
        if not all(math.isfinite(v) for v in vals):
            raise HydrodynamicsError(f"{path} line {n} holds a NaN or infinite value: {line.strip()[:60]!r}")
        out.append((n, vals))
    if not out:
        raise HydrodynamicsError(f"{path} has no data")
    if not text.endswith("\n"):
        raise HydrodynamicsError(f"{path} line {out[-1][0]} does not end the file with a newline: the file looks "
                                 "truncated (its last number may be cut short)")
    return out


def _mode(path: Path, n: int, value: float) -> int:
    """A WAMIT mode index 1..6; refuses bodies 2+ and generalised modes (7+)."""
    if value != int(value) or value < 1:
        raise HydrodynamicsError(f"{path} line {n}: mode index {value:g} is not allowed: WAMIT modes are 1, 2, …")
    if value > 6:
        raise HydrodynamicsError(
            f"{path} line {n}: mode {int(value)} is not allowed: modes 7 and above are a second body or generalised "
            "modes, and semisub models one rigid platform (modes 1–6); give the data of that body alone")
    return int(value) - 1


def _power(i: int, j: int, base: int) -> int:
    return base + (i > 3) + (j > 3)


def _radiation(path: Path, rho: float, length: float):
    """The ``.1`` file: ω, A, B, the DOFs it describes (modes counted from 0)."""
    entries: dict[tuple[float, int, int], tuple[float, float, int]] = {}
    for n, vals in _lines(path):
        per = vals[0]
        if per in (-1.0, 0.0):  # the zero- and infinite-frequency limits carry Ā only
            if len(vals) not in (4, 5):
                raise HydrodynamicsError(f"{path} line {n} has {len(vals)} numbers: a limit line (PER = {per:g}) "
                                         "is PER I J A")
            _mode(path, n, vals[1]), _mode(path, n, vals[2])
            continue
        if per < 0:
            raise HydrodynamicsError(f"{path} line {n}: period {per:g} s is not allowed: WAMIT's periods are > 0 "
                                     "(−1 and 0 mark the zero- and infinite-frequency limits)")
        if len(vals) != 5:
            raise HydrodynamicsError(f"{path} line {n} has {len(vals)} numbers, not 5 (PER I J A B)")
        i, j = _mode(path, n, vals[1]), _mode(path, n, vals[2])
        key = (per, i, j)
        if key in entries:
            raise HydrodynamicsError(f"{path} line {n} repeats period {per:g} s, modes {i + 1} {j + 1} of line "
                                     f"{entries[key][2]}: each entry once")
        entries[key] = (vals[3], vals[4], n)
    periods = sorted({k[0] for k in entries}, reverse=True)
    if not periods:
        raise HydrodynamicsError(f"{path} has no periods > 0 (only the zero- and infinite-frequency limits)")
    pairs = sorted({(i, j) for _, i, j in entries})
    for per in periods:
        for i, j in pairs:
            if (per, i, j) not in entries:
                raise HydrodynamicsError(
                    f"{path} lacks modes {i + 1} {j + 1} at period {per:g} s, which it gives at other periods: a line "
                    "is missing (a file is read completely or not at all)")
    dofs = sorted({i for i, _ in pairs} | {j for _, j in pairs})
    absent = len(dofs) ** 2 - len(pairs)
    if absent:
        LOG.warning("%s omits %d of the %d mode pairs of its DOFs at every period: taken as zero (WAMIT omits the "
                    "coefficients that are zero)", path, absent, len(dofs) ** 2)
    omega = 2 * np.pi / np.array(periods, float)
    if np.any(np.diff(omega) <= 0):
        raise HydrodynamicsError(f"{path}: two periods give the same frequency")
    am = np.zeros((omega.size, 6, 6))
    bd = np.zeros((omega.size, 6, 6))
    for f, per in enumerate(periods):
        for i, j in pairs:
            a, b, _ = entries[(per, i, j)]
            scale = rho * length ** _power(i + 1, j + 1, 3)
            am[f, i, j] = a * scale
            bd[f, i, j] = b * scale * omega[f]
    return periods, omega, am, bd, dofs


def _excitation(path: Path, periods: list[float], dofs: list[int], rho: float, g: float, length: float):
    """The ``.3`` file at heading 0: X per unit wave amplitude over the ``.1`` file's periods."""
    lines = _lines(path)
    headings = sorted({vals[1] for _, vals in lines if len(vals) > 1 and vals[0] > 0})
    head = [b for b in headings if abs((b + 180.0) % 360.0 - 180.0) <= HEADING_TOLERANCE]
    if not head:
        shown = ", ".join(f"{b:g}" for b in headings[:8]) + (" …" if len(headings) > 8 else "")
        raise HydrodynamicsError(f"{path} has no heading 0° (head seas along +x): its headings are {shown} deg; "
                                 "semisub's waves travel along +x: give the data at 0°")
    beta = head[0]
    index = {per: k for k, per in enumerate(periods)}
    ex = np.zeros((len(periods), 6), complex)
    seen: dict[tuple[float, int], int] = {}
    for n, vals in lines:
        if vals[0] in (-1.0, 0.0):
            continue
        if vals[0] < 0:
            raise HydrodynamicsError(f"{path} line {n}: period {vals[0]:g} s is not allowed: periods are > 0")
        if len(vals) != 7:
            raise HydrodynamicsError(f"{path} line {n} has {len(vals)} numbers, not 7 (PER BETA I |X| PHASE Re Im)")
        per, b, i = vals[0], vals[1], _mode(path, n, vals[2])
        if b != beta:
            continue
        if per not in index:
            raise HydrodynamicsError(f"{path} line {n}: period {per:g} s is not among the periods of "
                                     f"{path.with_suffix('.1')} (a .1 file cut short, or a .3 file of other periods)")
        if (per, i) in seen:
            raise HydrodynamicsError(f"{path} line {n} repeats period {per:g} s, mode {i + 1} of line "
                                     f"{seen[(per, i)]}: each entry once")
        seen[(per, i)] = n
        mod, re, im = vals[3], vals[5], vals[6]
        if abs(math.hypot(re, im) - abs(mod)) > MODULUS_TOLERANCE * max(abs(mod), 1e-12) + 1e-9:
            raise HydrodynamicsError(f"{path} line {n}: modulus {mod:g} disagrees with the real and imaginary parts "
                                     f"({re:g}, {im:g}): a damaged line")
        ex[index[per], i] = (re + 1j * im) * rho * g * length ** (2 if i < 3 else 3)
    modes = sorted({i for _, i in seen})
    for i in modes:
        lacking = [per for per in periods if (per, i) not in seen]
        if lacking:
            raise HydrodynamicsError(f"{path} lacks mode {i + 1} at period {lacking[0]:g} s (heading {beta:g}°), "
                                     "which it gives at other periods: a line is missing")
    absent = [RIGID_DOFS[d] for d in dofs if d not in modes]
    if absent:
        LOG.warning("%s gives no excitation of %s at any period (heading %g°): taken as zero (WAMIT omits the "
                    "excitation that is zero)", path, ", ".join(absent), beta)
    return ex


def _restoring(path: Path, dofs: list[int], rho: float, g: float, length: float):
    """The ``.hst`` file: the full square over its modes, each entry once."""
    if not path.is_file():
        raise HydrodynamicsError(
            f"hydrodynamics.file: WAMIT file {str(path)!r} does not exist: the hydrostatic restoring is needed (WAMIT "
            "writes it with the .1 and .3); without it the platform would have no restoring at all")
    stiff = np.zeros((6, 6))
    seen: dict[tuple[int, int], int] = {}
    for n, vals in _lines(path):
        if len(vals) != 3:
            raise HydrodynamicsError(f"{path} line {n} has {len(vals)} numbers, not 3 (I J C)")
        i, j = _mode(path, n, vals[0]), _mode(path, n, vals[1])
        if (i, j) in seen:
            raise HydrodynamicsError(f"{path} line {n} repeats modes {i + 1} {j + 1} of line {seen[(i, j)]}")
        seen[(i, j)] = n
        stiff[i, j] = vals[2] * rho * g * length ** _power(i + 1, j + 1, 2)
    modes = sorted({i for i, _ in seen} | {j for _, j in seen} | set(dofs))
    lacking = [(i, j) for i in modes for j in modes if (i, j) not in seen]
    if lacking:
        i, j = lacking[0]
        raise HydrodynamicsError(f"{path} lacks modes {i + 1} {j + 1} ({len(lacking)} entries of the {len(modes)}×"
                                 f"{len(modes)} matrix missing): a .hst file gives every entry")
    return stiff


def read_wamit(stem: str | os.PathLike, *, length: float = 1.0, rho: float, g: float) -> TabulatedHydrodynamics:
    """WAMIT ``stem.1``, ``stem.3`` and ``stem.hst`` → dimensional coefficients, read completely or refused.

    Parameters
    ----------
    stem : path without the extension.
    length : ULEN [m].
    rho : float [kg/m³]
    g : float [m/s²]

    Returns
    -------
    TabulatedHydrodynamics
        (source ``"wamit"``), DOFs present as the files have them.

    Raises
    ------
    HydrodynamicsError  one line naming the file and line: a missing file, a short, long, repeated or
        non-numeric line, a mode of a second body, an entry given at some periods and not others, no
        0° heading, a ``.hst`` without every entry.  Entries WAMIT omits at every period (zero) are
        taken as zero with one log line.
    """
    stem = Path(stem)
    if stem.suffix in (".1", ".3", ".hst"):
        stem = stem.with_suffix("")
    periods, omega, am, bd, dofs = _radiation(stem.with_suffix(".1"), rho, length)
    ex = _excitation(stem.with_suffix(".3"), periods, dofs, rho, g, length)
    stiff = _restoring(stem.with_suffix(".hst"), dofs, rho, g, length)
    return TabulatedHydrodynamics(omega=omega, added_mass_table=am, damping_table=bd, excitation_table=ex,
                                  stiffness=stiff, source="wamit", present=tuple(RIGID_DOFS[d] for d in dofs))


def read_wamit_drift(path: str | os.PathLike, *, length: float = 1.0, rho: float, g: float):
    """A WAMIT ``.8`` or ``.9`` file's mean drift force in head seas (module docstring), read
    completely or refused.

    Returns
    -------
    omega : (F,) [rad/s] increasing
    coefficient : (F, 2) [N/m²]
        surge and sway per unit amplitude².

    Raises
    ------
    HydrodynamicsError  one line naming the file and line: missing, short or long, repeated or
        non-numeric lines, no unidirectional 0° heading, no surge, an entry given at some periods
        and not others, a modulus that disagrees with the real and imaginary parts.  Sway omitted at
        every period (WAMIT omits zeros) is taken as zero with one log line.
    """
    path = Path(path)
    lines = _lines(path)
    entries: dict[tuple[float, int], tuple[float, int]] = {}
    headings = set()
    for n, vals in lines:
        if len(vals) != 8:
            raise HydrodynamicsError(f"{path} line {n} has {len(vals)} numbers, not 8 (PER BETA1 BETA2 I |F| PHASE Re Im)")
        per, b1, b2 = vals[0], vals[1], vals[2]
        if per <= 0:
            raise HydrodynamicsError(f"{path} line {n}: period {per:g} s is not allowed: the mean drift needs periods > 0")
        i = _mode(path, n, vals[3])
        headings.add((b1, b2))
        if abs((b1 + 180.0) % 360.0 - 180.0) > HEADING_TOLERANCE or abs((b2 + 180.0) % 360.0 - 180.0) > HEADING_TOLERANCE:
            continue
        if i not in (0, 1):
            continue  # heave, the moments: not used
        mod, re, im = vals[4], vals[6], vals[7]
        if abs(math.hypot(re, im) - abs(mod)) > MODULUS_TOLERANCE * max(abs(mod), 1e-12) + 1e-9:
            raise HydrodynamicsError(f"{path} line {n}: modulus {mod:g} disagrees with the real and imaginary parts "
                                     f"({re:g}, {im:g}): a damaged line")
        if (per, i) in entries:
            raise HydrodynamicsError(f"{path} line {n} repeats period {per:g} s, mode {i + 1} of line "
                                     f"{entries[(per, i)][1]}: each entry once")
        entries[(per, i)] = (re, n)
    if not any(k[1] == 0 for k in entries):
        shown = ", ".join(f"({a:g}, {b:g})" for a, b in sorted(headings)[:6])
        raise HydrodynamicsError(f"{path} has no surge mean drift in the unidirectional head sea (BETA1 = BETA2 = 0°); "
                                 f"its headings are {shown}")
    periods = sorted({k[0] for k in entries}, reverse=True)
    for i in sorted({k[1] for k in entries}):
        lacking = [per for per in periods if (per, i) not in entries]
        if lacking:
            raise HydrodynamicsError(f"{path} lacks mode {i + 1} at period {lacking[0]:g} s, which it gives at other "
                                     "periods: a line is missing")
    if not any(k[1] == 1 for k in entries):
        LOG.warning("%s gives no sway mean drift at heading 0°: taken as zero (WAMIT omits zeros)", path)
    omega = 2 * np.pi / np.array(periods, float)
    coef = np.zeros((omega.size, 2))
    for f, per in enumerate(periods):
        for i in (0, 1):
            if (per, i) in entries:
                coef[f, i] = entries[(per, i)][0] * rho * g * length
    return omega, coef
