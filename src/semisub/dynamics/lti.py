"""A discrete-time LTI system, the container every discrete stage passes on."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class DiscreteSystem:
    """``s(k+1) = a s(k) + b u(k)``, ``y(k) = c s(k) + d u(k)``."""

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    d: NDArray[np.float64]
    dt: float
