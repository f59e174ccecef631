r"""Read WAMIT output (``.1``, ``.3``, ``.hst``) into :class:`TabulatedHydrodynamics`.

WAMIT writes nondimensional coefficients (WAMIT User Manual v7, §4.2–4.3), with ULEN = L,
water density ρ and gravity g stated by the user (``hydrodynamics.wamit_length``,
``water_density``, ``gravity``):

* ``.1``: ``PER I J Ā(I,J) B̄(I,J)``; ``A = Ā ρ L^k``, ``B = B̄ ρ ω L^k`` with k = 3, 4, 5 for
  translation–translation, mixed and rotation–rotation pairs; ``PER = −1`` (ω = 0) and
  ``PER = 0`` (ω = ∞) carry Ā only and are not used;
* ``.3``: ``PER β I |X̄| arg X̄ Re X̄ Im X̄``; ``X = X̄ ρ g L^m`` per unit wave amplitude, m = 2 for
  forces and 3 for moments; the heading β = 0 is taken;
* ``.hst``: ``I J C̄(I,J)``; ``C = C̄ ρ g L^k`` with k = 2, 3, 4.

I is the mode of the force and J that of the motion.  WAMIT's time dependence is ``e^{iωt}``,
so its complex excitation is the complex conjugate of Capytaine's (Capytaine's own exporter,
``capytaine.io.wamit``, writes ``conj``), and semisub's ``X`` (``hydro.tabulated_io``) equals
WAMIT's ``X`` directly.  Capytaine 3.0's exporter writes the radiating DOF in column I of the
``.1`` file, the transpose of the manual's convention; the two differ only in the antisymmetric
(discretisation-error) part, which semisub removes anyway (``docs/theory.md``).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..conventions import RIGID_DOFS
from ..errors import HydrodynamicsError
from .coefficients import TabulatedHydrodynamics


def _rows(path: Path, columns: int) -> np.ndarray:
    if not path.is_file():
        raise HydrodynamicsError(f"hydrodynamics.file: WAMIT file {str(path)!r} does not exist")
    rows = []
    with path.open() as fh:
        for n, line in enumerate(fh, 1):
            parts = line.split()
            if not parts:
                continue
            try:
                vals = [float(p.replace("D", "E").replace("d", "e")) for p in parts]
            except ValueError:
                if n == 1:
                    continue  # a header line
                raise HydrodynamicsError(f"{path}: line {n} is not numeric: {line.strip()[:60]!r}") from None
            rows.append(vals + [np.nan] * (columns - len(vals)) if len(vals) < columns else vals[:columns])
    if not rows:
        raise HydrodynamicsError(f"{path} has no data")
    return np.array(rows, float)


def _power(i: int, j: int, base: int) -> int:
    return base + (i > 3) + (j > 3)


def read_wamit(stem: str | os.PathLike, *, length: float = 1.0, rho: float, g: float) -> TabulatedHydrodynamics:
    """WAMIT ``stem.1``, ``stem.3`` and (optionally) ``stem.hst`` → dimensional coefficients.

    Parameters
    ----------
    stem : path without the extension.
    length : ULEN [m].
    rho : float [kg/m³]; g : float [m/s²]

    Returns
    -------
    TabulatedHydrodynamics  (source ``"wamit"``), DOFs present as the files have them.
    """
    stem = Path(stem)
    if stem.suffix in (".1", ".3", ".hst"):
        stem = stem.with_suffix("")
    rad = _rows(stem.with_suffix(".1"), 5)
    rad = rad[rad[:, 0] > 0]  # drop the zero- and infinite-frequency limits
    periods = np.unique(rad[:, 0])
    omega = np.sort(2 * np.pi / periods)
    nf = omega.size
    k_of = {w: n for n, w in enumerate(omega)}
    am = np.zeros((nf, 6, 6))
    bd = np.zeros((nf, 6, 6))
    seen = set()
    for per, i, j, a, b in rad:
        i, j = int(i), int(j)
        if not (1 <= i <= 6 and 1 <= j <= 6):
            continue  # generalised modes: not rigid DOFs
        w = 2 * np.pi / per
        f = k_of[w]
        scale = rho * length ** _power(i, j, 3)
        am[f, i - 1, j - 1] = a * scale
        bd[f, i - 1, j - 1] = b * scale * w
        seen.update((i - 1, j - 1))
    exc = _rows(stem.with_suffix(".3"), 7)
    exc = exc[exc[:, 0] > 0]
    betas = np.unique(exc[:, 1])
    beta = betas[np.argmin(np.abs(betas))]
    ex = np.zeros((nf, 6), complex)
    have = np.zeros((nf, 6), bool)
    for per, b, i, _, _, re, im in exc:
        i = int(i)
        if b != beta or not 1 <= i <= 6:
            continue
        w = 2 * np.pi / per
        f = int(np.argmin(np.abs(omega - w)))
        if abs(omega[f] - w) > 1e-6 * w:
            raise HydrodynamicsError(f"{stem.with_suffix('.3')}: period {per:g} s is not among the .1 file's periods")
        ex[f, i - 1] = (re + 1j * im) * rho * g * length ** (2 if i <= 3 else 3)
        have[f, i - 1] = True
    dofs = sorted(seen)
    missing = [RIGID_DOFS[d] for d in dofs if not have[:, d].all()]
    if missing:
        raise HydrodynamicsError(f"{stem.with_suffix('.3')} lacks the excitation of {', '.join(missing)} at some "
                                 "periods (heading 0)")
    stiff = np.zeros((6, 6))
    hst = stem.with_suffix(".hst")
    if hst.is_file():
        for i, j, c in _rows(hst, 3):
            i, j = int(i), int(j)
            if 1 <= i <= 6 and 1 <= j <= 6:
                stiff[i - 1, j - 1] = c * rho * g * length ** _power(i, j, 2)
    return TabulatedHydrodynamics(omega=omega, added_mass_table=am, damping_table=bd, excitation_table=ex,
                                  stiffness=stiff, source="wamit", present=tuple(RIGID_DOFS[d] for d in dofs))
