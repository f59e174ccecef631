"""Equations of motion (Eqs. 2.13–2.38) and state space (Eqs. 2.39–2.45)."""

from .eom import EquationsOfMotion, coupled_mass_matrix, equations_of_motion
from .statespace import StateSpace, state_space

__all__ = ["EquationsOfMotion", "StateSpace", "coupled_mass_matrix", "equations_of_motion", "state_space"]
