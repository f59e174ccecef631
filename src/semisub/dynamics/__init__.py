"""Equations of motion (Eqs. 2.13–2.38), state space (Eqs. 2.39–2.45), discrete LTI systems."""

from .eom import EquationsOfMotion, coupled_mass_matrix, equations_of_motion
from .lti import DiscreteSystem
from .statespace import FirstOrderModel, state_space

__all__ = ["DiscreteSystem", "EquationsOfMotion", "FirstOrderModel", "coupled_mass_matrix", "equations_of_motion",
           "state_space"]
