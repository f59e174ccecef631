"""Control: modal Riccati equations and Independent Modal-Space Control (Section 4.3)."""

from .imsc import ImscDesign, ModeDesign, ModeRequest, design_imsc, design_mode, mode_settings_error
from .riccati import (
    pair_gain,
    pair_riccati,
    pair_weight_for_target,
    potter_riccati,
    real_mode_riccati,
    real_mode_weight_for_eigenvalue,
    undamped_pair_riccati,
)

__all__ = [
    "ImscDesign",
    "ModeDesign",
    "ModeRequest",
    "design_imsc",
    "design_mode",
    "mode_settings_error",
    "pair_gain",
    "pair_riccati",
    "pair_weight_for_target",
    "potter_riccati",
    "real_mode_riccati",
    "real_mode_weight_for_eigenvalue",
    "undamped_pair_riccati",
]
