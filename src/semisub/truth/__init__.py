"""An independent truth plant: the Cummins equation with frequency-dependent hydrodynamics."""

from .cummins import RadiationModel, TruthPlant, build_truth_plant, radiation_model

__all__ = ["RadiationModel", "TruthPlant", "build_truth_plant", "radiation_model"]
