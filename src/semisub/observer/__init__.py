"""Modal observers (Section 4.4)."""

from .modal import (
    ObserverDesign,
    ObserverOptions,
    ObserverTarget,
    combined_system,
    design_observer,
    measurement_matrix,
)

__all__ = ["ObserverDesign", "ObserverOptions", "ObserverTarget", "combined_system", "design_observer",
           "measurement_matrix"]
