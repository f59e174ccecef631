"""Discrete-time solution (Section 4.5) and the Section 5.3 scenario."""

from .discrete import DiscreteSystem, euler, simulate_lti, zoh
from .scenario import SimulationResult, closed_loop_system, open_loop_system, simulate_segment

__all__ = ["DiscreteSystem", "SimulationResult", "closed_loop_system", "euler", "open_loop_system",
           "simulate_lti", "simulate_segment", "zoh"]
