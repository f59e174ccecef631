"""Discrete-time solution (Section 4.5): zero-order hold, Euler, the closed loop, a fast LTI simulator."""

from .closed_loop import check_sampling, closed_loop_system, observer_transition, open_loop_system
from .discrete import DiscreteSystem, euler, simulate_lti, zoh

__all__ = ["DiscreteSystem", "check_sampling", "closed_loop_system", "euler", "observer_transition",
           "open_loop_system", "simulate_lti", "zoh"]
