"""Modal observers (Section 4.4)."""

from .modal import ObserverDesign, ObserverOptions, combined_system, design_observer, measurement_matrix

__all__ = ["ObserverDesign", "ObserverOptions", "combined_system", "design_observer", "measurement_matrix"]
