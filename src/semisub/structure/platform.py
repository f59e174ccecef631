"""Rigid platform: mass properties about the reference point O (Eq. 2.13), mooring, weight.

Chapter 5 puts O at the centre of mass of the whole structure (platform and beam together),
so the rigid block of M* is diagonal.  Beyond the text, the platform's centre of mass may sit
anywhere relative to O (``center_of_mass``), its mass properties may describe the platform
alone (``includes_superstructure = False``: the tower's and the tip body's are then added),
and a linear mooring stiffness acts on the rigid DOFs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..conventions import RIGID_DOFS
from ..errors import ModelError


@dataclass(frozen=True)
class Platform:
    """Mass properties of the whole structure about O (Table 5.1).

    Because O is the centre of mass of the entire undeformed structure, the first moment
    ``B`` of Eq. (2.11a) vanishes and the rigid block of M* (Eq. 2.34b) is
    ``diag(m, m, m, I_xx, I_yy, I_zz)``.

    Parameters
    ----------
    mass : float
        m, total mass of the structure [kg].
    roll_inertia, pitch_inertia, yaw_inertia : float
        Moments of inertia about O [kg·m²].
    dofs : tuple of str
        The rigid DOFs the model keeps, a subset of :data:`semisub.conventions.RIGID_DOFS`.
    center_of_mass, includes_superstructure, mooring_stiffness, added_damping, static_load, gravity, hydrostatics_include_weight
        As the attributes of the same names say (below).
    """

    mass: float
    roll_inertia: float
    pitch_inertia: float
    yaw_inertia: float
    dofs: tuple[str, ...] = ("surge", "pitch")
    center_of_mass: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Its centre of mass relative to O [m] (Chapter 5: O itself)."""
    includes_superstructure: bool = True
    """True: mass, inertia and centre of mass are the whole structure's (Table 5.1)."""
    mooring_stiffness: tuple[tuple[float, ...], ...] | None = None
    """6×6 linear mooring stiffness about O [N/m, N, N·m/rad], or None."""
    added_damping: tuple[tuple[float, ...], ...] | None = None
    """6×6 linear damping on the platform about O beside the radiation's [N·s/m, N·s, N·m·s/rad], or None."""
    static_load: tuple[float, ...] | None = None
    """The net static load at rest about O on the six rigid DOFs [N, N·m] (``platform.static_load``), or None."""
    gravity: float = 9.81
    """g [m/s²] for the weight's restoring terms."""
    hydrostatics_include_weight: bool = False
    """True: the hydrostatic data already hold the platform's own weight terms (−m g z_G …)."""

    def __post_init__(self) -> None:
        for key in ("mass", "roll_inertia", "pitch_inertia", "yaw_inertia"):
            val = getattr(self, key)
            if not np.isfinite(val) or val <= 0:
                raise ModelError(f"platform.{key} = {val!r} is not allowed: must be > 0")
        if not self.dofs:
            raise ModelError("dofs = [] is not allowed: keep at least one rigid DOF")
        for d in self.dofs:
            if d not in RIGID_DOFS:
                raise ModelError(
                    f"dofs contains {d!r}: allowed are {', '.join(RIGID_DOFS)}"
                )
        if len(set(self.dofs)) != len(self.dofs):
            raise ModelError(f"dofs = {list(self.dofs)!r} has duplicates")
        if len(self.center_of_mass) != 3 or not np.all(np.isfinite(self.center_of_mass)):
            raise ModelError(f"platform.center_of_mass = {list(self.center_of_mass)!r} is not allowed: "
                             "three finite coordinates [x, y, z] in m from the reference point")
        if self.added_damping is not None:
            b = np.asarray(self.added_damping, float)
            if b.shape != (6, 6) or not np.all(np.isfinite(b)):
                raise ModelError(f"platform.added_damping has shape {b.shape}: it must be a finite 6×6 matrix or six "
                                 "diagonal values (surge … yaw)")
        if self.static_load is not None:
            f = np.asarray(self.static_load, float)
            if f.shape != (6,) or not np.all(np.isfinite(f)):
                raise ModelError(f"platform.static_load has shape {f.shape}: it must be six finite values "
                                 "[F_x, F_y, F_z, M_x, M_y, M_z] in N and N·m")
        if self.mooring_stiffness is not None:
            k = np.asarray(self.mooring_stiffness, float)
            if k.shape != (6, 6) or not np.all(np.isfinite(k)):
                raise ModelError(f"platform.mooring_stiffness has shape {k.shape}: it must be a finite 6×6 "
                                 "matrix or six diagonal values (surge … yaw)")

    @property
    def indices(self) -> list[int]:
        """Positions of the kept DOFs in the six-DOF ordering."""
        return [RIGID_DOFS.index(d) for d in self.dofs]

    def rigid_mass_matrix(self) -> NDArray[np.float64]:
        """Full 6×6 mass matrix about O; ``diag(m, m, m, I_xx, I_yy, I_zz)`` when the centre of mass is O."""
        from .rigid import rigid_body_mass

        return rigid_body_mass(self.mass, self.center_of_mass,
                               (self.roll_inertia, self.pitch_inertia, self.yaw_inertia))

    def weight_stiffness(self) -> NDArray[np.float64]:
        """6×6 restoring terms of the platform's weight about O (zero when the data hold them)."""
        from .rigid import gravity_stiffness

        if self.hydrostatics_include_weight:
            return np.zeros((6, 6))
        return gravity_stiffness(self.mass, self.center_of_mass, self.gravity)

    def damping(self) -> NDArray[np.float64]:
        """6×6 added linear damping about O (zeros without)."""
        return np.zeros((6, 6)) if self.added_damping is None else np.asarray(self.added_damping, float)

    def mooring(self) -> NDArray[np.float64]:
        """6×6 mooring stiffness about O (zeros without mooring)."""
        return np.zeros((6, 6)) if self.mooring_stiffness is None else np.asarray(self.mooring_stiffness, float)
