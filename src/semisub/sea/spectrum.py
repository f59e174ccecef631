r"""Wave spectra (Chapter 3).

Every spectrum gives a one-sided density ``S(ω)`` [m²·s/rad] and the energy above a frequency
``E(ω) = ∫_ω^∞ S dω`` [m²].  Two conventions exist and are chosen explicitly:

* ``"dissertation"``: Eqs. (3.2)–(3.4), ``A = 2760 Hs²/Ts⁴``, ``B = 690/Ts⁴``, whose total energy
  is ``E(0) = A/(4B) = Hs²`` (Eq. 3.6).
* ``"standard"``: the oceanographic convention, zeroth moment ``m0 = ∫S dω = Hs²/16``
  (ITTC/ISSC).  The dissertation's spectrum is exactly 16 × the standard one.

References
----------
Dissertation Eqs. (3.2)–(3.6); Pierson & Moskowitz (1964), J. Geophys. Res. 69(24);
Hasselmann et al. (1973), JONSWAP, Dt. Hydrogr. Z. A8(12); DNV-RP-C205 (2021) §3.5.5.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import integrate

from ..conventions import GRAVITY
from ..errors import SeaStateError

Convention = Literal["dissertation", "standard"]

CONVENTION_FACTOR = {"dissertation": 16.0, "standard": 1.0}
"""Factor by which each convention's spectrum exceeds the standard one (m0 = Hs²/16)."""

FULLY_DEVELOPED_PERIOD_COEFFICIENT = 7.34
"""Eq. (3.12): ``Ts = 7.34 √Hs`` [s] for a fully developed sea (Hs in m)."""


def _positive(name: str, value: float) -> float:
    if not np.isfinite(value) or value <= 0.0:
        raise SeaStateError(f"{name} = {value!r} is not allowed: must be a finite number > 0")
    return float(value)


def _convention(value: str) -> Convention:
    if value not in CONVENTION_FACTOR:
        raise SeaStateError(
            f"convention = {value!r} is not allowed: use 'dissertation' or 'standard'"
        )
    return value  # type: ignore[return-value]


def fully_developed_period(significant_wave_height: float) -> float:
    """Average period of the significant waves of a fully developed sea, Eq. (3.12) [s]."""
    hs = _positive("significant_wave_height", significant_wave_height)
    return FULLY_DEVELOPED_PERIOD_COEFFICIENT * np.sqrt(hs)


def iec_peak_enhancement(significant_wave_height: float, peak_period: float) -> float:
    """The JONSWAP peak-shape parameter γ of IEC 61400-3 (Annex B), what OpenFAST's SeaState takes
    for ``WavePkShp = DEFAULT``: with ``r = Tp/√Hs`` [s/√m], γ = 5 for r ≤ 3.6, exp(5.75 − 1.15 r)
    for 3.6 < r < 5 and 1 (Pierson–Moskowitz) for r ≥ 5."""
    hs = _positive("significant_wave_height", significant_wave_height)
    r = _positive("peak_period", peak_period) / np.sqrt(hs)
    if r <= 3.6:
        return 5.0
    if r >= 5.0:
        return 1.0
    return float(np.exp(5.75 - 1.15 * r))


class Spectrum(Protocol):
    """What the partition and the synthesis need of a spectrum."""

    convention: Convention

    @property
    def total_energy(self) -> float:
        """``∫_0^∞ S dω`` [m²]."""

    def density(self, omega: ArrayLike) -> NDArray[np.float64]:
        """One-sided spectral density S(ω) [m²·s/rad]."""

    def energy_above(self, omega: ArrayLike) -> NDArray[np.float64]:
        """``E(ω) = ∫_ω^∞ S dω`` [m²]."""


@dataclass(frozen=True)
class TwoParameterSpectrum:
    r"""Spectrum of the form ``S = A/ω⁵ exp(−B/ω⁴)`` with closed-form energy.

    .. math:: E(\omega) = \frac{A}{4B}\,[1 - \exp(-B/\omega^4)]   \qquad \text{Eq. (3.5)}

    Bretschneider (Eqs. 3.2–3.4) and Pierson–Moskowitz both have this form.
    """

    a: float
    b: float
    convention: Convention
    name: str = "two-parameter"

    @property
    def total_energy(self) -> float:
        """``E(0) = A/(4B)`` [m²], Eq. (3.6)."""
        return self.a / (4.0 * self.b)

    def density(self, omega: ArrayLike) -> NDArray[np.float64]:
        """Eq. (3.2) [m²·s/rad]; zero at ω = 0."""
        w = np.asarray(omega, dtype=float)
        out = np.zeros_like(w)
        pos = w > 0
        out[pos] = self.a / w[pos] ** 5 * np.exp(-self.b / w[pos] ** 4)
        return out

    def energy_above(self, omega: ArrayLike) -> NDArray[np.float64]:
        """Eq. (3.5) [m²]."""
        w = np.asarray(omega, dtype=float)
        out = np.full_like(w, self.total_energy)
        pos = w > 0
        out[pos] = self.total_energy * -np.expm1(-self.b / w[pos] ** 4)
        return out

    def frequency_with_energy_above(self, fraction: ArrayLike) -> NDArray[np.float64]:
        r"""Invert Eq. (3.5): the ω whose energy above is ``fraction·E(0)``, Eq. (3.7b).

        .. math:: \omega = \left[\frac{B}{\ln\left(1/(1-E_i/E)\right)}\right]^{1/4}
        """
        f = np.asarray(fraction, dtype=float)
        with np.errstate(divide="ignore"):
            return (self.b / -np.log1p(-f)) ** 0.25

    @property
    def peak_frequency(self) -> float:
        """``ω_p = (4B/5)^{1/4}`` [rad/s]."""
        return (0.8 * self.b) ** 0.25


def bretschneider(
    significant_wave_height: float,
    period: float | None = None,
    convention: Convention = "dissertation",
) -> TwoParameterSpectrum:
    r"""Bretschneider spectrum, Eqs. (3.2)–(3.4).

    .. math:: S_w = \frac{A}{\omega^5} e^{-B/\omega^4},\quad A = 2760\,H_S^2/T_S^4,\quad
              B = 690/T_S^4

    Parameters
    ----------
    significant_wave_height : float
        H_S [m].
    period : float, optional
        T_S, the average period of the significant waves [s]; ``None`` means the fully
        developed sea of Eq. (3.12), ``T_S = 7.34 √H_S``.
    convention : {"dissertation", "standard"}
        ``"dissertation"`` keeps Eq. (3.3) (total energy H_S²); ``"standard"`` divides A by 16
        so that ``m0 = H_S²/16``.
    """
    hs = _positive("significant_wave_height", significant_wave_height)
    conv = _convention(convention)
    ts = fully_developed_period(hs) if period is None else _positive("period", period)
    a = 2760.0 * hs**2 / ts**4 * CONVENTION_FACTOR[conv] / 16.0
    b = 690.0 / ts**4
    return TwoParameterSpectrum(a=a, b=b, convention=conv, name="bretschneider")


def pierson_moskowitz(
    significant_wave_height: float, convention: Convention = "standard"
) -> TwoParameterSpectrum:
    r"""Pierson–Moskowitz spectrum of a fully developed sea, in terms of H_S.

    .. math:: S(\omega) = \frac{\alpha g^2}{\omega^5}
              \exp\left(-\frac{4\alpha g^2}{H_S^2\,\omega^4}\right),\quad \alpha = 8.1\times10^{-3}

    so that ``m0 = A/(4B) = H_S²/16`` (``B = 3.11/H_S²`` with g = 9.81 m/s²).  Note that the
    PM fully developed sea corresponds to ``T_S ≈ 3.86 √H_S`` in Eq. (3.4), not the
    ``7.34 √H_S`` of Eq. (3.12); see ``docs/theory.md``.

    References: Pierson & Moskowitz (1964); DNV-RP-C205 §3.5.5.
    """
    hs = _positive("significant_wave_height", significant_wave_height)
    conv = _convention(convention)
    alpha = 8.1e-3
    a_std = alpha * GRAVITY**2
    b = a_std / (4.0 * hs**2 / 16.0)
    return TwoParameterSpectrum(
        a=a_std * CONVENTION_FACTOR[conv], b=b, convention=conv, name="pierson_moskowitz"
    )


_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


def _gauss_legendre(f, a: NDArray, b: NDArray) -> NDArray:
    """``∫_a^b f`` per interval by 10-point Gauss–Legendre (vectorised over the intervals)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    half, mid = 0.5 * (b - a), 0.5 * (b + a)
    x = mid[:, None] + half[:, None] * _GL_X[None, :]
    return half * (f(x.ravel()).reshape(x.shape) @ _GL_W)


@dataclass(frozen=True)
class Jonswap:
    r"""JONSWAP spectrum normalised to the requested ``m0`` (numerical energy).

    .. math:: S(\omega) = C\,\frac{5}{16} H_S^2 \omega_p^4 \omega^{-5}
              \exp\!\left[-\tfrac54 (\omega_p/\omega)^4\right]
              \gamma^{\exp\left[-(\omega-\omega_p)^2/(2\sigma^2\omega_p^2)\right]}

    with σ = 0.07 (ω ≤ ω_p) or 0.09 (ω > ω_p), and C fixed numerically so that
    ``m0 = H_S²/16`` exactly (DNV-RP-C205's ``1 − 0.287 ln γ`` is its approximation).
    """

    significant_wave_height: float
    peak_period: float
    peak_enhancement: float = 3.3
    convention: Convention = "standard"
    name: str = "jonswap"

    def __post_init__(self) -> None:
        _positive("significant_wave_height", self.significant_wave_height)
        _positive("peak_period", self.peak_period)
        _convention(self.convention)
        g = self.peak_enhancement
        if not np.isfinite(g) or not 1.0 <= g <= 10.0:
            raise SeaStateError(
                f"peak_enhancement = {g!r} is not allowed: must be within [1, 10]"
            )
        raw = float(self._raw_energy_above(0.0)[0])
        target = self.significant_wave_height**2 / 16.0 * CONVENTION_FACTOR[self.convention]
        object.__setattr__(self, "_scale", target / raw)

    @property
    def peak_frequency(self) -> float:
        """ω_p = 2π/T_p [rad/s]."""
        return 2.0 * np.pi / self.peak_period

    def _raw(self, w: NDArray[np.float64]) -> NDArray[np.float64]:
        wp = self.peak_frequency
        hs = self.significant_wave_height
        out = np.zeros_like(w)
        pos = w > 0
        wv = w[pos]
        sigma = np.where(wv <= wp, 0.07, 0.09)
        r = np.exp(-((wv - wp) ** 2) / (2.0 * sigma**2 * wp**2))
        out[pos] = (
            5.0 / 16.0 * hs**2 * wp**4 / wv**5 * np.exp(-1.25 * (wp / wv) ** 4)
            * self.peak_enhancement**r
        )
        return out

    def _raw_tail_above(self, omega: float) -> float:
        """``∫_ω^∞`` of the raw density for ω ≥ 20 ω_p (u = 1/ω: the ω⁻⁵ tail on a finite interval)."""
        f = lambda u: float(self._raw(np.array([1.0 / u]))[0]) / u**2  # noqa: E731
        return float(integrate.quad(f, 0.0, 1.0 / omega)[0])

    def _cumulative(self) -> tuple[NDArray, NDArray]:
        """Cell edges from 1e-3 ω_p to 20 ω_p (one at ω_p, where σ changes) and ``∫_edge^∞``.

        Ten-point Gauss–Legendre on 3,000 geometric cells (0.46 % wide) is exact to rounding
        for this smooth density; computed once per spectrum.
        """
        cached = getattr(self, "_table", None)
        if cached is not None:
            return cached
        wp = self.peak_frequency
        edges = np.concatenate([np.geomspace(1e-3 * wp, wp, 1501), np.geomspace(wp, 20 * wp, 1501)[1:]])
        cells = _gauss_legendre(self._raw, edges[:-1], edges[1:])
        above = np.concatenate([np.cumsum(cells[::-1])[::-1], [0.0]]) + self._raw_tail_above(20 * wp)
        object.__setattr__(self, "_table", (edges, above))
        return edges, above

    def _raw_energy_above(self, omega: float | NDArray) -> NDArray:
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        edges, above = self._cumulative()
        out = np.empty_like(w)
        low, high = w <= edges[0], w >= edges[-1]
        out[low] = above[0]  # the density below 1e-3 ω_p is exp(−1.25e12) × …: zero
        mid = ~(low | high)
        if np.any(mid):
            k = np.searchsorted(edges, w[mid], side="right") - 1
            out[mid] = _gauss_legendre(self._raw, w[mid], edges[k + 1]) + above[k + 1]
        for idx in np.flatnonzero(high):
            out[idx] = self._raw_tail_above(float(w[idx]))
        return out

    @property
    def total_energy(self) -> float:
        """``m0 × convention factor`` [m²]."""
        return self.significant_wave_height**2 / 16.0 * CONVENTION_FACTOR[self.convention]

    def density(self, omega: ArrayLike) -> NDArray[np.float64]:
        """S(ω) [m²·s/rad]."""
        return self._scale * self._raw(np.asarray(omega, dtype=float))  # type: ignore[attr-defined]

    def energy_above(self, omega: ArrayLike) -> NDArray[np.float64]:
        """``∫_ω^∞ S dω`` [m²] (Gauss–Legendre on a fixed fine grid, :meth:`_cumulative`)."""
        w = np.asarray(omega, dtype=float)
        return (self._scale * self._raw_energy_above(w.ravel())).reshape(w.shape)  # type: ignore[attr-defined]
