"""Sea state: spectra, partitions, wave synthesis (Chapter 3)."""

from .partition import (
    Partition,
    equal_energy_partition,
    equal_frequency_partition,
    frequency_with_energy_above,
    numerical_frequency_with_energy_above,
)
from .spectrum import Jonswap, TwoParameterSpectrum, bretschneider, fully_developed_period, pierson_moskowitz
from .waves import random_phases, wave_elevation

__all__ = [
    "Jonswap",
    "Partition",
    "TwoParameterSpectrum",
    "bretschneider",
    "equal_energy_partition",
    "equal_frequency_partition",
    "frequency_with_energy_above",
    "fully_developed_period",
    "numerical_frequency_with_energy_above",
    "pierson_moskowitz",
    "random_phases",
    "wave_elevation",
]
