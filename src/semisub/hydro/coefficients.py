r"""Frequency-dependent hydrodynamic coefficients of the rigid platform.

The interface gives, for a frequency ω [rad/s], the 6×6 matrices over the rigid DOFs
(surge, sway, heave, roll, pitch, yaw; see :mod:`semisub.conventions`):

* added mass ``M_a(ω)`` [kg, kg·m, kg·m²] (Eq. 2.36),
* radiation (potential) damping ``C_a(ω)`` [N·s/m, N·s, N·m·s] (Eq. 2.36),
* hydrostatic stiffness ``K_R`` [N/m, N, N·m/rad] (Eq. 2.17b),
* the excitation force per unit wave amplitude as a complex vector ``X(ω)`` [N/m, N·m/m]
  such that the force is ``|X| h sin(ωt + arg X + ρ)`` (Eq. 3.15).

Implementations: :class:`semisub.hydro.fitted.FittedHydrodynamics` (Eqs. 5.1–5.2) and
:class:`TabulatedHydrodynamics` (data on a frequency grid, e.g. from a BEM solver), both
subclasses of :class:`Hydrodynamics`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..conventions import RIGID_DOFS
from ..errors import HydrodynamicsError

def _check_frequency(omega: float, lo: float, hi: float, source: str) -> float:
    w = float(omega)
    if not np.isfinite(w) or w <= 0.0:
        raise HydrodynamicsError(f"frequency = {omega!r} rad/s is not allowed: must be > 0")
    if not lo <= w <= hi:
        raise HydrodynamicsError(
            f"frequency = {w:.6g} rad/s is outside the {source} hydrodynamic data "
            f"range [{lo:.6g}, {hi:.6g}] rad/s (no extrapolation)"
        )
    return w


def _check_finite(name: str, value: NDArray) -> NDArray:
    if not np.all(np.isfinite(value)):
        bad = np.argwhere(~np.isfinite(np.asarray(value)))
        raise HydrodynamicsError(
            f"hydrodynamics.{name} contains NaN/inf at index {tuple(int(i) for i in bad[0])}: "
            "all coefficients must be finite"
        )
    return value


class Hydrodynamics(ABC):
    """Hydrodynamic coefficients as functions of frequency, over the six rigid DOFs."""

    dofs: tuple[str, ...] = RIGID_DOFS
    source: str = "abstract"
    viscous_damping: NDArray[np.float64] | None = None
    """A damping constant in ω beside the radiation damping (the members' linearised drag,
    :mod:`semisub.hydro.morison`), 6×6 [N·s/m, N·s, N·m·s]; None: none."""

    @property
    @abstractmethod
    def frequency_range(self) -> tuple[float, float]:
        """Closed range of ω [rad/s] over which the data hold."""

    @property
    @abstractmethod
    def hydrostatic_stiffness(self) -> NDArray[np.float64]:
        """K_R (6×6)."""

    @abstractmethod
    def added_mass(self, omega: float) -> NDArray[np.float64]:
        """M_a(ω) (6×6)."""

    @abstractmethod
    def radiation_damping(self, omega: float) -> NDArray[np.float64]:
        """C_a(ω) (6×6)."""

    @abstractmethod
    def excitation(self, omega: float) -> NDArray[np.complex128]:
        """Complex excitation per unit wave amplitude (6,)."""

    def available(self, dofs: tuple[str, ...]) -> None:
        """Raise if the data cannot describe the requested rigid DOFs."""
        unknown = [d for d in dofs if d not in RIGID_DOFS]
        if unknown:
            raise HydrodynamicsError(
                f"dofs contains {unknown[0]!r}: allowed are {', '.join(RIGID_DOFS)}"
            )

    def check_frequency(self, omega: float) -> float:
        """Validate ω against :attr:`frequency_range`."""
        lo, hi = self.frequency_range
        return _check_frequency(omega, lo, hi, self.source)


@dataclass(frozen=True)
class TabulatedHydrodynamics(Hydrodynamics):
    """Coefficients on a frequency grid, linearly interpolated; no extrapolation.

    Parameters
    ----------
    omega : (F,) array
        Strictly increasing frequencies [rad/s].
    added_mass_table, damping_table : (F, 6, 6) arrays
    excitation_table : (F, 6) complex array
        Per unit wave amplitude, in the convention of :mod:`semisub.hydro.coefficients`.
    stiffness : (6, 6) array
    source : str
        Where the data came from (``"bem"``, ``"file"``, …).
    dofs : tuple of str
        The rigid DOFs the tables' rows and columns stand for (all six).
    present : tuple of str or None
        The rigid DOFs the data describe (the rest of the tables is zero fill); None: all.
        :meth:`available` refuses a model DOF outside them.
    drift_table : tuple or None
        The mean drift force a data file gives (see the attribute).
    far_field : FarField or None
        The Kochin functions of a BEM solve (see the attribute).
    """

    omega: NDArray[np.float64]
    added_mass_table: NDArray[np.float64]
    damping_table: NDArray[np.float64]
    excitation_table: NDArray[np.complex128]
    stiffness: NDArray[np.float64]
    source: str = "file"
    dofs: tuple[str, ...] = field(default=RIGID_DOFS)
    present: tuple[str, ...] | None = None
    drift_table: tuple | None = field(default=None, compare=False, repr=False)
    """(ω (F,), D (F, 2)) the mean drift force per unit amplitude² in surge and sway as a data file
    gives it (WAMIT's .8/.9, for its own body's motion); None: none."""
    far_field: object | None = field(default=None, compare=False, repr=False)
    """The Kochin functions (:class:`semisub.hydro.drift.FarField`) where the source has them
    (a BEM solve); None: no mean drift forces from this source."""

    def asymmetry(self) -> tuple[float, float, str]:
        """The largest relative asymmetry ``|A_ij − A_ji| / max|A|`` of the added mass and damping
        tables over the grid: (value, ω [rad/s], which table)."""
        worst = (0.0, float(self.omega[0]) if self.omega.size else 0.0, "added mass")
        for what, tab in (("added mass", self.added_mass_table), ("damping", self.damping_table)):
            top = np.maximum(np.abs(tab).max(axis=(1, 2)), 1e-300)
            rel = np.abs(tab - np.swapaxes(tab, 1, 2)).max(axis=(1, 2)) / top
            k = int(np.argmax(rel))
            if rel[k] > worst[0]:
                worst = (float(rel[k]), float(self.omega[k]), what)
        return worst

    def symmetric(self) -> "TabulatedHydrodynamics":
        """The same data with the added mass and damping replaced by their symmetric parts."""
        from dataclasses import replace

        sym = lambda a: 0.5 * (a + np.swapaxes(a, 1, 2))  # noqa: E731
        return replace(self, added_mass_table=sym(self.added_mass_table), damping_table=sym(self.damping_table))

    def available(self, dofs: tuple[str, ...]) -> None:
        """Raise if a requested DOF is unknown or absent from the data (zero-filled)."""
        super().available(dofs)
        if self.present is not None:
            missing = [d for d in dofs if d not in self.present]
            if missing:
                raise HydrodynamicsError(
                    f"DOF {missing[0]!r} is not described by the {self.source} hydrodynamic data "
                    f"(they have {', '.join(self.present) or 'none'}): remove it from the model's DOFs "
                    "or supply data for it"
                )

    def __post_init__(self) -> None:
        w = np.asarray(self.omega, dtype=float)
        if w.ndim != 1 or w.size < 1 or not np.all(np.isfinite(w)) or np.any(w <= 0) or np.any(np.diff(w) <= 0):
            bad = ("empty" if w.size < 1 else f"{w.ndim}-dimensional" if w.ndim != 1 else
                   next((f"value {k} is {w[k]:g} rad/s" for k in range(w.size) if not (np.isfinite(w[k]) and w[k] > 0)),
                        None) or next(f"value {k + 1} ({w[k + 1]:g}) does not exceed value {k} ({w[k]:g})"
                                      for k in range(w.size - 1) if w[k + 1] <= w[k]))
            raise HydrodynamicsError(
                f"the {self.source} data's frequency grid ({w.size} values) is not allowed ({bad}): it must be a "
                "non-empty, strictly increasing grid of positive frequencies [rad/s]"
            )
        n = len(self.dofs)
        for name, arr, shape in (
            ("added_mass", self.added_mass_table, (w.size, n, n)),
            ("radiation_damping", self.damping_table, (w.size, n, n)),
            ("excitation_force", self.excitation_table, (w.size, n)),
            ("hydrostatic_stiffness", self.stiffness, (n, n)),
        ):
            if np.shape(arr) != shape:
                raise HydrodynamicsError(
                    f"hydrodynamics.{name} has shape {np.shape(arr)} but should be {shape}"
                )
            _check_finite(name, np.asarray(arr))

    @property
    def frequency_range(self) -> tuple[float, float]:
        return float(self.omega[0]), float(self.omega[-1])

    @property
    def hydrostatic_stiffness(self) -> NDArray[np.float64]:
        return np.array(self.stiffness, dtype=float)

    def _interp(self, table: NDArray, omega: float) -> NDArray:
        w = self.check_frequency(omega)
        flat = np.asarray(table).reshape(self.omega.size, -1)
        if np.iscomplexobj(flat):
            out = np.array([np.interp(w, self.omega, c.real) + 1j * np.interp(w, self.omega, c.imag)
                            for c in flat.T])
        else:
            out = np.array([np.interp(w, self.omega, c) for c in flat.T])
        return out.reshape(np.shape(table)[1:])

    def added_mass(self, omega: float) -> NDArray[np.float64]:
        return self._interp(self.added_mass_table, omega)

    def radiation_damping(self, omega: float) -> NDArray[np.float64]:
        return self._interp(self.damping_table, omega)

    def excitation(self, omega: float) -> NDArray[np.complex128]:
        return self._interp(self.excitation_table, omega)
