r"""Wind: the mean profile, the turbulence spectra, and a rotor's thrust (issue 25, the dissertation's
future work: "the forces due to wind may be significant").

* **Profile**: the power law ``U(z) = U_ref (z / z_ref)^α`` above the still-water level (IEC
  61400-3 takes α = 0.14 offshore).
* **Kaimal** (IEC 61400-1 Ed. 3, Annex B): ``S_u(f) = 4 σ² (L/U) / (1 + 6 f L/U)^{5/3}`` with
  ``L = 8.1 Λ``, ``Λ = 0.7 z`` below 60 m and 42 m above; σ = I U at the hub.  Its integral is σ².
* **Frøya** (NORSOK N-003, ISO 19901-1 for platforms and superstructures):
  ``S(f) = 320 (U₀/10)² (z/10)^{0.45} / (1 + f̃ⁿ)^{5/(3n)}``, ``f̃ = 172 f (z/10)^{2/3} (U₀/10)^{−3/4}``,
  n = 0.468, U₀ the one-hour mean at 10 m [m²/s²/Hz].
* **Rotor thrust** at the hub: ``T = ½ ρ_a A C_T U²``; a fluctuation u of the wind (or a fore-aft
  velocity ẋ of the hub) changes it by ``(dT/dU)(u − ẋ)`` with ``dT/dU = ρ_a A C_T U`` for a
  constant C_T (a parked rotor, or an operating one below rated) unless given: the turbulent
  thrust, and the aerodynamic damping ``c = dT/dU`` on the hub's fore-aft velocity.  The wind is
  taken as one point at the hub (no rotor-averaging of the turbulence: conservative above the
  rotor's own frequencies).

Spectra are returned per rad/s: ``S(ω) = S(f)/2π``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import ModelError


def power_law(z: NDArray, u_ref: float, z_ref: float, alpha: float) -> NDArray:
    """``U(z) = U_ref (z/z_ref)^α`` [m/s] (z > 0 above the still-water level)."""
    z = np.asarray(z, float)
    if np.any(z <= 0):
        raise ModelError(f"a height of {float(np.min(z)):g} m is not above the still-water level: the wind "
                          "profile holds for z > 0")
    return u_ref * (z / z_ref) ** alpha


def kaimal_length(z: float) -> float:
    """IEC 61400-1's integral scale ``L = 8.1 Λ``, ``Λ = 0.7 min(z, 60)`` [m]."""
    return 8.1 * 0.7 * min(float(z), 60.0)


def kaimal(omega: NDArray, mean_speed: float, sigma: float, height: float) -> NDArray:
    """Kaimal's longitudinal spectrum per rad/s at ``height`` (module docstring)."""
    f = np.asarray(omega, float) / (2 * np.pi)
    lu = kaimal_length(height) / mean_speed
    return 4 * sigma**2 * lu / (1 + 6 * f * lu) ** (5.0 / 3.0) / (2 * np.pi)


def froya(omega: NDArray, u10: float, height: float) -> NDArray:
    """The Frøya spectrum per rad/s at ``height`` for the one-hour mean ``u10`` at 10 m (module docstring)."""
    f = np.asarray(omega, float) / (2 * np.pi)
    n = 0.468
    ft = 172.0 * f * (height / 10.0) ** (2.0 / 3.0) * (u10 / 10.0) ** -0.75
    return 320.0 * (u10 / 10.0) ** 2 * (height / 10.0) ** 0.45 / (1 + ft**n) ** (5.0 / (3.0 * n)) / (2 * np.pi)


@dataclass(frozen=True)
class RotorThrust:
    """A rotor's thrust at its hub in a mean wind (module docstring).

    Attributes
    ----------
    hub_speed : float [m/s]
        U at the hub.
    mean_thrust : float [N]
        ½ ρ_a A C_T U².
    derivative : float [N·s/m]
        dT/dU, the aerodynamic damping on the hub's fore-aft velocity.
    area : float [m²]
    """

    hub_speed: float
    mean_thrust: float
    derivative: float
    area: float

    @classmethod
    def from_coefficient(cls, diameter: float, thrust_coefficient: float, hub_speed: float, air_density: float,
                         derivative: float | None = None) -> "RotorThrust":
        area = np.pi * diameter**2 / 4
        t = 0.5 * air_density * area * thrust_coefficient * hub_speed**2
        d = air_density * area * thrust_coefficient * hub_speed if derivative is None else float(derivative)
        return cls(float(hub_speed), float(t), float(d), float(area))


def turbulence_components(spectrum: NDArray, omega: NDArray) -> NDArray:
    """Amplitudes ``√(2 S(ω_k) Δω_k)`` of independent sinusoids at ``omega`` (bins between the
    midpoints of a sorted grid) carrying the spectrum ``S`` per rad/s."""
    w = np.asarray(omega, float)
    edges = np.concatenate([[w[0] - 0.5 * (w[1] - w[0])], 0.5 * (w[1:] + w[:-1]), [w[-1] + 0.5 * (w[-1] - w[-2])]])
    return np.sqrt(2 * np.asarray(spectrum, float) * np.diff(np.maximum(edges, 0.0)))
