"""semisub: active control of wave-induced vibration of floating offshore platforms with
flexible superstructures, after the dissertation "Optimal control of wave-induced vibrations
in semisubmersible structures with flexible superstructures" (see ``docs/theory.md``).

Public names are re-exported one by one; stages live in their subpackages.
"""

import logging

from .config import Config, load_config
from .errors import (
    ConfigError,
    DesignError,
    HydrodynamicsError,
    ModalError,
    ModelError,
    SeaStateError,
    SemisubError,
    SimulationError,
)
from .pipeline import SegmentModel, segment_model

__version__ = "0.1.0"

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "Config",
    "ConfigError",
    "DesignError",
    "HydrodynamicsError",
    "ModalError",
    "ModelError",
    "SeaStateError",
    "SegmentModel",
    "SemisubError",
    "SimulationError",
    "__version__",
    "load_config",
    "segment_model",
]
