"""semisub: active control of wave-induced vibration of floating offshore platforms with
flexible superstructures, after the dissertation "Optimal control of wave-induced vibrations
in semisubmersible structures with flexible superstructures" (see ``docs/theory.md``).

The names below are the notebook API, re-exported one by one; the stages live in their
subpackages (``semisub.sea``, ``semisub.hydro``, … ``semisub.simulate``)::

    import semisub as ss
    cfg = ss.load_config("examples/chapter5.toml", ["sea.segment=3"])
    model = ss.segment_model(cfg)          # plant and modal basis of one segment
    design = ss.design_segment(model)      # IMSC gains and modal observer
    result = ss.simulate_segment(design)   # uncontrolled and controlled runs, same draws

Importing semisub changes no global state: no Matplotlib backend, no log handler but a
``NullHandler`` on the ``semisub`` logger.
"""

import logging

from ._version import __version__
from .config import Config, load_config
from .design import SegmentDesign, design_segment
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
from .evaluate import Evaluation, evaluate
from .pipeline import SegmentModel, segment_model
from .results.job import run_job
from .run import SimulationResult, simulate_segment
from .settings import CaseSettings

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "CaseSettings",
    "Config",
    "ConfigError",
    "DesignError",
    "Evaluation",
    "HydrodynamicsError",
    "ModalError",
    "ModelError",
    "SeaStateError",
    "SegmentDesign",
    "SegmentModel",
    "SemisubError",
    "SimulationError",
    "SimulationResult",
    "__version__",
    "design_segment",
    "evaluate",
    "load_config",
    "run_job",
    "segment_model",
    "simulate_segment",
]
