"""The turbine on the platform (issue 42): its rotor's table, its controller's steady schedule, its
operating point and aerodynamic derivatives (:mod:`~semisub.turbine.rotor`), and ROSCO's files
(:mod:`~semisub.turbine.rosco`).  Numerics: arrays and frozen records in and out, no configuration."""

from .rotor import OperatingPoint, PerformanceTable, Schedule, TurbineError, operating_point

__all__ = ["OperatingPoint", "PerformanceTable", "Schedule", "TurbineError", "operating_point"]
