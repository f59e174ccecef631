"""One truth-plant experiment, shared by ``semisub evaluate`` and ``semisub sweep``: a package of the
measurement of a loop (:mod:`.records`), the truth plant (:mod:`.truth`), the sea state and its
statistics (:mod:`.sea_state`), the experiment built once (:mod:`.core`) and the strategies'
registry (:mod:`.registry`), each importing only the ones before it.

* :class:`Experiment` — the independent truth plant of a :class:`~semisub.plant.Plant` (Cummins
  radiation memory, wave-frequency filters on the unmoored DOFs, its zero-order hold at
  ``evaluation.time_step``), built once;
* :class:`SeaState` — what a sea state adds and every strategy in it shares, independent of any
  seed: the truth sea's components and force phasors (Eq. 3.15), the sensors' clean RMS and noise,
  the uncontrolled statistics, the sea's force model, and each strategy's design, built once;
* :data:`STRATEGIES` — the registry: each strategy written once, a function of the experiment and
  the sea state returning its controller as a function of one effort scalar, with its default
  effort;
* :func:`loop_statistics` — the exact steady-state statistics of a loop (waves and sensor noise),
  with one rule for unstable loops: a loop with a non-positive stability margin has no steady
  state, so it has no RMS (every one is None) and only its margin is reported.
"""

from .core import Experiment
from .registry import (EVALUATED, STRATEGIES, Strategy, controller, controller_builder, default_effort, h2_weighting,
                       lqg_controller, match_effort, relative_settings, segment_bank, segment_models, single_segment,
                       single_segment_force, whole_sea)
from .sea_state import (Designs, Draws, Load, LoadDraws, LoadStatistics, LoopStatistics, SeaState, draw, load_draws,
                        loop_statistics, static_load)
from .truth import (KEPT_LOOPS, MEMORY_SHARE, TruthSystem, check_memory, loop_margin, memory_budget, tower_base_row,
                    truth_loop, truth_partition, truth_sea, truth_system)

__all__ = ["EVALUATED", "KEPT_LOOPS", "MEMORY_SHARE", "STRATEGIES", "Designs", "Draws", "Experiment", "Load", "LoadDraws",
           "LoadStatistics", "LoopStatistics", "SeaState", "Strategy", "TruthSystem", "check_memory", "controller",
           "controller_builder", "default_effort", "draw", "h2_weighting", "load_draws", "loop_margin", "loop_statistics",
           "lqg_controller", "match_effort", "memory_budget", "relative_settings", "segment_bank", "segment_models",
           "single_segment", "single_segment_force", "static_load", "tower_base_row", "truth_loop", "truth_partition", "truth_sea",
           "truth_system", "whole_sea"]
