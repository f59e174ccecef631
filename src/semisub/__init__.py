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

Each command has its job, the function the CLI calls (same outputs, same folder rule):
``ss.run_job(cfg, "out/run")``, ``hydro_job``, ``evaluate_job``, ``sweep_job``, ``export_job``.

Importing semisub changes no global state: no Matplotlib backend, no log handler but a
``NullHandler`` on the ``semisub`` logger.
"""

import logging
from importlib import import_module
from typing import TYPE_CHECKING

from ._version import __version__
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

_LAZY = {
    "Config": "config", "load_config": "config",
    "SegmentDesign": "design", "design_segment": "design",
    "Evaluation": "evaluate", "evaluate": "evaluate",
    "SegmentModel": "pipeline", "segment_model": "plant",
    "run_job": "commands", "hydro_job": "commands", "evaluate_job": "commands",
    "sweep_job": "commands", "export_job": "commands",
    "Plant": "plant", "Experiment": "experiment", "STRATEGIES": "experiment",
    "SimulationResult": "run", "simulate_segment": "run",
    "CaseSettings": "settings",
}
"""Each name of the API and the module it lives in: imported on first use, so that ``import
semisub`` (and the CLI's start) does not pay for SciPy's signal module, xarray or the numerics
a command does not need."""

if TYPE_CHECKING:  # pragma: no cover - for type checkers and IDEs
    from .config import Config, load_config
    from .design import SegmentDesign, design_segment
    from .evaluate import Evaluation, evaluate
    from .pipeline import SegmentModel
    from .plant import segment_model
    from .experiment import STRATEGIES, Experiment
    from .plant import Plant
    from .commands import evaluate_job, export_job, hydro_job, run_job, sweep_job
    from .run import SimulationResult, simulate_segment
    from .settings import CaseSettings


SUBMODULES = ("config", "design", "evaluate", "experiment", "export", "hydro", "pipeline", "plant", "results",
              "run", "scenario", "sea", "simulate", "strategies", "structure", "sweep", "truth", "control",
              "observer", "modal", "dynamics")
"""Subpackages reachable as attributes after ``import semisub`` (``semisub.export.export_design``)."""


def __getattr__(name: str):
    if name in SUBMODULES:
        return import_module(f".{name}", __name__)
    if name in _LAZY:
        value = getattr(import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'semisub' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "CaseSettings",
    "Config",
    "Experiment",
    "Plant",
    "STRATEGIES",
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
    "evaluate_job",
    "export_job",
    "hydro_job",
    "load_config",
    "run_job",
    "segment_model",
    "simulate_segment",
    "sweep_job",
]
