"""Rigid platform: inertia about the centre of mass O of the whole structure (Eq. 2.13)."""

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
    """

    mass: float
    roll_inertia: float
    pitch_inertia: float
    yaw_inertia: float
    dofs: tuple[str, ...] = ("surge", "pitch")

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

    @property
    def indices(self) -> list[int]:
        """Positions of the kept DOFs in the six-DOF ordering."""
        return [RIGID_DOFS.index(d) for d in self.dofs]

    def rigid_mass_matrix(self) -> NDArray[np.float64]:
        """Full 6×6 ``diag(m, m, m, I_xx, I_yy, I_zz)``."""
        m = self.mass
        return np.diag([m, m, m, self.roll_inertia, self.pitch_inertia, self.yaw_inertia])
