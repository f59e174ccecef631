r"""Fatigue and extreme-value statistics of a stationary Gaussian response (beyond the text).

* Spectral moments ``m_k = ∫ ω^k S(ω) dω`` of a sum of sinusoids with complex amplitudes Y_j at
  ω_j: ``m_k = Σ ½|Y_j|² ω_j^k`` (ω in rad/s).
* Expected maximum over a duration T (Davenport 1964): with the zero up-crossing rate
  ``ν₀ = √(m₂/m₀)/2π`` and ``N = ν₀T``, ``E[max] ≈ σ(√(2 ln N) + 0.5772/√(2 ln N))``.
* Damage-equivalent load (DEL) for a Wöhler exponent m over N_eq equivalent cycles:
  ``DEL = (Σ n_i S_i^m / N_eq)^{1/m}`` with S the cycle *range*.
  - From a time series: rainflow counting (ASTM E1049-85, the ``rainflow`` package).
  - From the spectrum: Dirlik's range density (Dirlik 1985; Halfpenny 1999), with
    ``x_m = (m₁/m₀)√(m₂/m₄)``, ``γ = m₂/√(m₀m₄)``, ``D₁ = 2(x_m − γ²)/(1 + γ²)``,
    ``R = (γ − x_m − D₁²)/(1 − γ − D₁ + D₁²)``, ``D₂ = (1 − γ − D₁ + D₁²)/(1 − R)``,
    ``D₃ = 1 − D₁ − D₂``, ``Q = 1.25(γ − D₃ − D₂R)/D₁``, ``Z = S/(2√m₀)``:
    ``p(S) = [D₁/Q e^{−Z/Q} + D₂Z/R² e^{−Z²/2R²} + D₃Z e^{−Z²/2}] / (2√m₀)``,
    whose m-th moment is ``(2√m₀)^m [D₁Q^mΓ(1+m) + 2^{m/2}Γ(1+m/2)(D₂|R|^m + D₃)]``; the number of
    cycles in T is the peak count ``ν_p T``, ``ν_p = √(m₄/m₂)/2π``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

EULER_GAMMA = 0.5772156649015329


def spectral_moments(omega: NDArray, amplitude: NDArray, orders=(0, 1, 2, 4)) -> dict[int, float]:
    """``m_k = Σ ½|Y_j|² ω_j^k`` of a sum of sinusoids (ω [rad/s], Y complex amplitudes): floats
    for amplitudes (C,), arrays (Q,) for amplitudes (C, Q) of Q quantities at once."""
    p = 0.5 * np.abs(np.asarray(amplitude)) ** 2
    w = np.asarray(omega, float).reshape((-1,) + (1,) * (p.ndim - 1))
    if p.ndim == 1:
        return {k: float(np.sum(p * w**k)) for k in orders}
    return {k: np.sum(p * w**k, axis=0) for k in orders}


def expected_maximum(m0: float, m2: float, duration: float) -> float:
    """Expected largest value of a zero-mean Gaussian process over ``duration`` [s] (Davenport)."""
    if m0 <= 0:
        return 0.0
    n = max(math.sqrt(m2 / m0) / (2 * math.pi) * duration, math.e)
    root = math.sqrt(2 * math.log(n))
    return math.sqrt(m0) * (root + EULER_GAMMA / root)


def exceedance_probability(m0: float, m2: float, level: float, duration: float) -> float:
    """Probability that a zero-mean Gaussian process leaves ±``level`` at least once in ``duration``
    [s]: up-crossings of +a and down-crossings of −a as a Poisson process of rate
    ``2 ν₀ exp(−a²/2m₀)`` (Rice 1944), ``P = 1 − exp(−2 ν₀ T exp(−a²/2m₀))``.  Exact for independent
    crossings (a broad band, high levels); for a narrow band the crossings clump and this is an
    upper bound (tested against Monte Carlo both ways)."""
    if m0 <= 0:
        return 0.0
    nu0 = math.sqrt(max(m2, 0.0) / m0) / (2 * math.pi)
    return float(-math.expm1(-2 * nu0 * duration * math.exp(-level**2 / (2 * m0))))


def dirlik_del(moments: dict[int, float], m: float, duration: float, n_eq: float) -> float:
    """Damage-equivalent range over ``n_eq`` cycles of ``duration`` [s] of the process (Dirlik)."""
    m0, m1, m2, m4 = (moments[k] for k in (0, 1, 2, 4))
    if m0 <= 0 or m2 <= 0 or m4 <= 0:
        return 0.0
    xm = m1 / m0 * math.sqrt(m2 / m4)
    g = m2 / math.sqrt(m0 * m4)
    d1 = 2 * (xm - g**2) / (1 + g**2)
    r = (g - xm - d1**2) / (1 - g - d1 + d1**2)
    d2 = (1 - g - d1 + d1**2) / (1 - r)
    d3 = 1 - d1 - d2
    q = 1.25 * (g - d3 - d2 * r) / d1
    moment = (2 * math.sqrt(m0)) ** m * (d1 * q**m * math.gamma(1 + m)
                                         + 2 ** (m / 2) * math.gamma(1 + m / 2) * (d2 * abs(r) ** m + d3))
    cycles = math.sqrt(m4 / m2) / (2 * math.pi) * duration
    return (cycles * moment / n_eq) ** (1.0 / m)


def rainflow_del(series: NDArray, m: float, n_eq: float) -> float:
    """Damage-equivalent range over ``n_eq`` cycles of a record, by rainflow counting (ASTM E1049-85)."""
    import rainflow

    total = sum(count * rng**m for rng, count in rainflow.count_cycles(np.asarray(series, float)))
    return float((total / n_eq) ** (1.0 / m))
