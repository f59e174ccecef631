r"""Linear-wave relations that tie radiation damping to the wave excitation.

* Dispersion in water of depth h: ``ω² = g k tanh(k h)``; group velocity
  ``C_g = (ω / 2k)(1 + 2kh / sinh 2kh)`` (e.g. Newman, *Marine Hydrodynamics*, 1977, §6.3).
* The Haskind–Newman relation (Newman, "The exciting forces on fixed bodies in waves",
  J. Ship Res. 6, 1962): the radiation damping of a body follows from its excitation force per
  unit wave amplitude ``X_j(β)`` over all headings β,

  .. math:: B_{ij} = \frac{k}{8\pi\rho g C_g}\,\mathrm{Re}\int_0^{2\pi} X_i(\beta)\,\overline{X_j(\beta)}\,d\beta .

  For a body symmetric about the vertical axis the horizontal DOFs scale with the heading as
  ``X(β) = X(0) cos β`` (surge, pitch) or ``sin β`` (sway, roll), heave and yaw do not depend
  on it, so the integral is ``π X_i X̄_j`` (surge/pitch pair, sway/roll pair) or ``2π X_i X̄_j``
  (heave).

:class:`semisub.hydro.fitted.FittedHydrodynamics` uses it below the knee of Eq. (5.1), where the
fit is not defined (Eq. 5.1 holds "for ω > 0.3").
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

from ..errors import HydrodynamicsError


def wave_number(omega: float, depth: float, g: float = 9.81) -> float:
    """k [1/m] with ``ω² = g k tanh(k h)`` (finite depth h [m]; ``depth = inf``: deep water)."""
    w = float(omega)
    if not np.isfinite(w) or w <= 0 or not depth > 0:
        raise HydrodynamicsError(f"wave_number needs ω > 0 and depth > 0, got ω = {omega!r}, depth = {depth!r}")
    k_deep = w * w / g
    if not np.isfinite(depth) or k_deep * depth > 20.0:
        return k_deep
    # tanh(kh) ≤ 1 → k ≥ k_deep; shallow-water k = ω/√(gh) bounds it above.
    hi = max(k_deep, w / np.sqrt(g * depth)) * 2.0
    return float(optimize.brentq(lambda k: g * k * np.tanh(k * depth) - w * w, k_deep, hi, xtol=1e-14, rtol=1e-13))


def group_velocity(omega: float, depth: float, g: float = 9.81) -> float:
    """C_g [m/s] of linear waves at ω in water of depth h."""
    k = wave_number(omega, depth, g)
    kh = k * depth if np.isfinite(depth) else np.inf
    factor = 1.0 if kh > 20.0 else 1.0 + 2.0 * kh / np.sinh(2.0 * kh)
    return 0.5 * (float(omega) / k) * factor


def haskind_damping(omega: float, excitation: NDArray, depth: float, rho: float = 1025.0,
                    g: float = 9.81) -> NDArray[np.float64]:
    """Radiation damping (6×6) of an axisymmetric body from its head-sea excitation, Haskind–Newman.

    Surge and pitch from their head-sea excitation (``∫cos²β dβ = π``), sway and roll as their
    mirror images (the sway–roll coupling of opposite sign, as the wave from +y gives
    ``X_roll = −X_pitch``), heave with ``∫dβ = 2π``; yaw is not excited by an axisymmetric body.

    Parameters
    ----------
    omega : float [rad/s]
    excitation : (6,) complex
        X_j per unit wave amplitude at heading 0 [N/m, N·m/m].
    depth : float [m]
    rho : float [kg/m³]
    g : float [m/s²]

    Returns
    -------
    (6, 6)
        B [N·s/m, N·s, N·m·s]; symmetric positive semi-definite.
    """
    x = np.asarray(excitation, complex)
    scale = wave_number(omega, depth, g) / (8.0 * np.pi * rho * g * group_velocity(omega, depth, g))
    b = np.zeros((6, 6))
    surge_pitch = np.pi * np.real(np.outer(x[[0, 4]], np.conj(x[[0, 4]])))
    b[np.ix_([0, 4], [0, 4])] = scale * surge_pitch
    b[np.ix_([1, 3], [1, 3])] = scale * surge_pitch * np.array([[1.0, -1.0], [-1.0, 1.0]])
    b[2, 2] = scale * 2.0 * np.pi * abs(x[2]) ** 2
    return b
