"""A discrete-time LTI system, the container every discrete stage passes on, and the exact
zero-order-hold discretisation of Eq. (4.65) every stage shares."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..errors import SimulationError


@dataclass(frozen=True)
class DiscreteSystem:
    """``s(k+1) = a s(k) + b u(k)``, ``y(k) = c s(k) + d u(k)``."""

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    d: NDArray[np.float64]
    dt: float


def check_time_step(t: float) -> float:
    """Validate the sampling interval T [s]."""
    if not np.isfinite(t) or t <= 0:
        raise SimulationError(f"time_step = {t!r} is not allowed: must be > 0 s")
    return float(t)


def zoh(a: NDArray, t: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(Φ, Γ)`` of Eq. (4.65): exact zero-order hold of ``ż = a z + u`` over T."""
    n = a.shape[0]
    aug = np.zeros((2 * n, 2 * n))
    aug[:n, :n] = a
    aug[:n, n:] = np.eye(n)
    e = linalg.expm(aug * check_time_step(t))
    return e[:n, :n], e[:n, n:]
