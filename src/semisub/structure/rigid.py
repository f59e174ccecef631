r"""Rigid-body mass and gravity matrices about a reference point O (six DOFs).

A body of mass m whose centre of mass is at ``r = (x, y, z)`` from O and whose inertia tensor
about its own centre of mass is ``I_c`` has, for the generalised velocity ``[v_O; ω]``
(surge, sway, heave, roll, pitch, yaw), the kinetic energy ``½ m |v_O − S(r) ω|² + ½ ωᵀ I_c ω``
with ``S(r)`` the cross-product matrix (``S(r) a = r × a``), hence

.. math:: M_O = \begin{bmatrix} m\,I & -m\,S(r) \\ m\,S(r) & I_c - m\,S(r)^2 \end{bmatrix}

(Eq. 2.11a with the first moment ``B = m S(r)`` kept; Chapter 5 puts O at the centre of mass,
``r = 0``).  Its weight, linearised about the upright position, adds the restoring terms of
WAMIT's and Capytaine's hydrostatic matrices (Newman, *Marine Hydrodynamics*, §6.16):
``C₄₄ = C₅₅ = −m g z``, ``C₄₆ = m g x``, ``C₅₆ = m g y`` (``docs/theory.md``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def skew(r) -> NDArray[np.float64]:
    """S(r), with ``S(r) a = r × a``."""
    x, y, z = (float(v) for v in r)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rigid_body_mass(mass: float, position, inertia=None) -> NDArray[np.float64]:
    """6×6 mass matrix about O of a body of ``mass`` [kg] at ``position`` [m] from O.

    Parameters
    ----------
    mass : float [kg]
    position : (3,) [m]
        the body's centre of mass relative to O.
    inertia : (3,) or (3, 3) or None [kg·m²]
        about the body's own centre of mass (None: a point mass).
    """
    s = skew(position)
    out = np.zeros((6, 6))
    out[:3, :3] = mass * np.eye(3)
    out[:3, 3:] = -mass * s
    out[3:, :3] = mass * s
    ic = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, float)
    if ic.ndim == 1:
        ic = np.diag(ic)
    out[3:, 3:] = ic - mass * s @ s
    return out


def gravity_stiffness(mass: float, position, g: float) -> NDArray[np.float64]:
    """6×6 restoring matrix of a weight ``m g`` at ``position`` from O (WAMIT/Capytaine convention)."""
    x, y, z = (float(v) for v in position)
    w = np.float64(mass) * g  # numpy arithmetic, so an overflow raises under np.errstate
    out = np.zeros((6, 6))
    out[3, 3] = out[4, 4] = -w * z
    out[3, 5] = w * x
    out[4, 5] = w * y
    return out


def shift_matrix(offset) -> NDArray[np.float64]:
    """J with ``x_P = J x_Q`` for rigid motions about Q and P = Q + ``offset``: ``[[I, −S(d)], [0, I]]``.

    Coefficients given about P move to Q as ``A_Q = Jᵀ A_P J`` and forces as ``F_Q = Jᵀ F_P``.
    """
    j = np.eye(6)
    j[:3, 3:] = -skew(offset)
    return j
