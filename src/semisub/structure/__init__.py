"""Structure: finite-element beam (Section 5.2) and rigid platform (Table 5.1)."""

from .beam import (
    BeamModel,
    assemble_beam,
    cantilever_frequencies,
    element_mass,
    element_rotation_coupling,
    element_stiffness,
    element_translation_coupling,
)
from .platform import Platform

__all__ = [
    "BeamModel",
    "Platform",
    "assemble_beam",
    "cantilever_frequencies",
    "element_mass",
    "element_rotation_coupling",
    "element_stiffness",
    "element_translation_coupling",
]
