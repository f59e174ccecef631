r"""The dissertation's platform: fitted hydrodynamic curves of Section 5.1 (Ref. 12).

* Hydrostatic stiffness: ``k_zz = 8.24e6 N/m``, ``k_φφ = k_ψψ = 3.1e9 N·m/rad``, zero in
  surge, sway and yaw (unmoored).
* Potential damping, Eq. (5.1a–c), given by the text "for ω > 0.3" only:
  ``C_xx = 2.78(ω−0.3)·1e8``, ``C_ψψ = 13.88(ω−0.3)²·1e10``, ``C_xψ = 8.5(ω−0.3)²·1e9``.
  At and below the knee ω ≤ 0.3 rad/s, where the fit is not defined (taken as zero it leaves
  the unmoored surge undamped, a double zero eigenvalue and a defective A), the damping is the
  Haskind–Newman damping of Eq. (5.2)'s excitation (:func:`semisub.hydro.haskind.haskind_damping`,
  Newman 1962) in water of depth ``water_depth``: the radiation damping the same body must
  have if it feels that excitation.  A BEM solution of the Table 5.1 hull satisfies the same
  relation within 2 % at 0.2–0.8 rad/s (tests/test_hydro_bem.py).  Eq. (5.1) is kept as printed above the
  knee, so Table 5.2 (Ω₂ = 0.32181 rad/s) is unchanged; the damping jumps at the knee (surge
  1.8e6 → 0 N·s/m), see docs/theory.md.
* Added mass, constant at these frequencies: ``M_xx = M_yy = 1.1e8``, ``M_zz = 5.9e7``,
  ``M_φφ = M_ψψ = 2.63e10``, ``M_xψ = M_ψx = 2.6e8``.
* Excitation per unit wave amplitude, Eq. (5.2) with the errata's reading of Eq. (5.2a):
  ``F_x = (5.82 Ω − 1.64 Ω²)·1e7`` for Ω ≤ 0.5 (as printed, ``(5.82 − 1.64Ω²)`` lacks the
  1e7 and a power of Ω; this reading is continuous with Eq. (5.2b) at Ω = 0.5 and vanishes
  for long waves), ``F_x = (2.69 − 5.26(Ω − 0.69)²)·1e7`` for Ω > 0.5, and
  ``M_ψ = (11 Ω² − 6 Ω³)·1e8``.  Phases are not given by the text: they are a configuration
  input (default: surge force and pitch moment in phase).

The platform is axisymmetric: sway and roll mirror surge and pitch, with the sway–roll
coupling of opposite sign to the surge–pitch one in a right-handed frame (the text writes
``M_ayφ = M_axψ``, which holds in magnitude).  The fit gives no heave damping or heave
excitation curve (Fig. 5.4 is not digitised) and nothing for yaw; asking for those DOFs raises.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..conventions import RIGID_DOFS
from ..errors import HydrodynamicsError
from .coefficients import Hydrodynamics
from .haskind import haskind_damping

SURGE, SWAY, HEAVE, ROLL, PITCH, YAW = range(6)

DAMPING_KNEE = 0.3
"""Frequency at and below which the fits of Eq. (5.1) are not defined [rad/s]."""

DEFINITE_LIMIT = DAMPING_KNEE + (2.78e8 * 13.88e10) / (8.5e9) ** 2
"""Frequency above which Eq. (5.1)'s damping matrix is indefinite [rad/s] (≈ 0.834).

``C_xx C_ψψ − C_xψ² = (ω−0.3)³ [2.78e8·13.88e10 − (8.5e9)² (ω−0.3)]`` turns negative there: the
surge–pitch coupling exceeds ``√(C_xx C_ψψ)``, some motion would draw energy from the water,
and the open loop is unstable (surge α = +0.03 1/s at 0.87 rad/s).  The fits are not used
beyond it."""


def surge_excitation_amplitude(omega: float) -> float:
    """Eq. (5.2a–b), errata reading of (5.2a) [N per m of wave amplitude]."""
    w = float(omega)
    if w <= 0.5:
        return (5.82 * w - 1.64 * w**2) * 1e7
    return (2.69 - 5.26 * (w - 0.69) ** 2) * 1e7


def pitch_excitation_amplitude(omega: float) -> float:
    """Eq. (5.2c) [N·m per m of wave amplitude]."""
    w = float(omega)
    return (11.0 * w**2 - 6.0 * w**3) * 1e8


@dataclass(frozen=True)
class FittedHydrodynamics(Hydrodynamics):
    """Section 5.1's fitted curves for the Table 5.1 platform.

    Parameters
    ----------
    surge_phase, pitch_phase : float
        Phase ϕ of the surge force and pitch moment relative to the wave [rad] (Eq. 3.15).
    frequency_max : float
        Upper end of the range where the fits are used [rad/s], at most
        :data:`DEFINITE_LIMIT` (0.834 rad/s; Eq. (5.2b) itself turns negative near 1.40 rad/s).
    water_depth, rho, g : float
        [m], [kg/m³], [m/s²] of the Haskind damping below the knee.
    source : str
        The name the reports give the source (``"fitted"``).
    dofs : tuple of str
        The rigid DOFs the curves' tables stand for (all six; the fits describe surge and pitch).
    """

    surge_phase: float = 0.0
    pitch_phase: float = 0.0
    frequency_max: float = DEFINITE_LIMIT
    water_depth: float = 100.0
    rho: float = 1025.0
    g: float = 9.81
    source: str = "fitted"
    dofs: tuple[str, ...] = field(default=RIGID_DOFS)

    @property
    def frequency_range(self) -> tuple[float, float]:
        return (1e-6, min(self.frequency_max, DEFINITE_LIMIT))

    @property
    def range_note(self) -> str:
        """Why the range ends where it does."""
        if self.frequency_range[1] > DEFINITE_LIMIT - 1e-3:
            return f"Eq. (5.1)'s damping matrix is indefinite above {DEFINITE_LIMIT:.4g} rad/s"
        return "frequency_max"

    def check_frequency(self, omega: float) -> float:
        """Validate ω; beyond the range, say why the fits stop there."""
        w = float(omega)
        if np.isfinite(w) and w > self.frequency_range[1]:
            raise HydrodynamicsError(
                f"frequency = {w:.6g} rad/s is outside the fitted hydrodynamic data range "
                f"[1e-06, {self.frequency_range[1]:.6g}] rad/s ({self.range_note})"
            )
        return super().check_frequency(omega)

    def available(self, dofs: tuple[str, ...]) -> None:
        super().available(dofs)
        for d in dofs:
            if d in ("heave", "yaw"):
                raise HydrodynamicsError(
                    f"dofs contains {d!r}, but the fitted hydrodynamics have no "
                    f"{d} damping/excitation curve (Section 5.1): use 'surge', 'sway', 'roll', "
                    "'pitch', or BEM or file hydrodynamics"
                )

    @property
    def hydrostatic_stiffness(self) -> NDArray[np.float64]:
        k = np.zeros((6, 6))
        k[HEAVE, HEAVE] = 8.24e6
        k[ROLL, ROLL] = k[PITCH, PITCH] = 3.1e9
        return k

    def added_mass(self, omega: float) -> NDArray[np.float64]:
        self.check_frequency(omega)
        m = np.zeros((6, 6))
        m[SURGE, SURGE] = m[SWAY, SWAY] = 1.1e8
        m[HEAVE, HEAVE] = 5.9e7
        m[ROLL, ROLL] = m[PITCH, PITCH] = 2.63e10
        m[SURGE, PITCH] = m[PITCH, SURGE] = 2.6e8
        m[SWAY, ROLL] = m[ROLL, SWAY] = -2.6e8
        return m

    def radiation_damping(self, omega: float) -> NDArray[np.float64]:
        """Eq. (5.1a–c) for ω > 0.3 rad/s; the Haskind–Newman damping of Eq. (5.2) below."""
        w = self.check_frequency(omega)
        if w <= DAMPING_KNEE:
            return haskind_damping(w, self.excitation(w), self.water_depth, self.rho, self.g)
        d = w - DAMPING_KNEE
        c = np.zeros((6, 6))
        c[SURGE, SURGE] = c[SWAY, SWAY] = 2.78 * d * 1e8
        c[ROLL, ROLL] = c[PITCH, PITCH] = 13.88 * d**2 * 1e10
        c[SURGE, PITCH] = c[PITCH, SURGE] = 8.5 * d**2 * 1e9
        c[SWAY, ROLL] = c[ROLL, SWAY] = -8.5 * d**2 * 1e9
        return c

    def excitation(self, omega: float) -> NDArray[np.complex128]:
        """Eq. (5.2) with the configured phases; head seas along x (no sway/roll force)."""
        w = self.check_frequency(omega)
        x = np.zeros(6, dtype=complex)
        x[SURGE] = surge_excitation_amplitude(w) * np.exp(1j * self.surge_phase)
        x[PITCH] = pitch_excitation_amplitude(w) * np.exp(1j * self.pitch_phase)
        return x
