"""Hydrodynamic coefficients: interface, fitted curves (Section 5.1), tabulated data."""

from .coefficients import Hydrodynamics, TabulatedHydrodynamics
from .fitted import FittedHydrodynamics, pitch_excitation_amplitude, surge_excitation_amplitude

__all__ = [
    "FittedHydrodynamics",
    "Hydrodynamics",
    "TabulatedHydrodynamics",
    "pitch_excitation_amplitude",
    "surge_excitation_amplitude",
]
