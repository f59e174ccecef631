r"""Partition of a spectrum into segments (Section 3.3).

The equal-energy partition (Eqs. 3.7–3.14) splits the spectrum into M segments of equal
energy ``E/M``.  Segment ``i = 1`` is the lowest-frequency segment; its outer edges are
``ω = 0`` (below segment 1) and ``ω = ∞`` (above segment M).  The centre frequency of a segment
is the frequency at half of its energy (Eq. 3.10), and every segment's sinusoid has the same
amplitude ``h = √(2 E/M)`` (Eq. 3.14: ``H_S/√(M/2)`` in the dissertation's convention).

The equal-frequency partition, which other tools use, splits a finite band into equal
``Δω`` with midpoint centres and amplitudes ``√(2 S(ω_i) Δω)``; :func:`refine_partition` splits
its bins around a lightly damped resonance finely enough for a sum of sinusoids to resolve it
(not in the dissertation, whose segments are its controller's, not a truth sea's).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

from ..errors import SeaStateError
from .spectrum import Spectrum, TwoParameterSpectrum

PartitionKind = Literal["equal_energy", "equal_frequency", "refined"]


@dataclass(frozen=True)
class Partition:
    """A partitioned spectrum.

    Attributes
    ----------
    edges : (M+1,) array
        Segment edges [rad/s], increasing; ``edges[0]`` may be 0 and ``edges[-1]`` ``inf``.
    centres : (M,) array
        Centre frequency Ω_i of each segment [rad/s] (Eq. 3.11).
    energies : (M,) array
        Energy of each segment [m²] (in the spectrum's convention).
    amplitudes : (M,) array
        Amplitude h_i of each segment's sinusoid [m] (Eq. 3.14).
    kind : str
        ``"equal_energy"`` or ``"equal_frequency"``.
    """

    edges: NDArray[np.float64]
    centres: NDArray[np.float64]
    energies: NDArray[np.float64]
    amplitudes: NDArray[np.float64]
    kind: PartitionKind

    @property
    def segments(self) -> int:
        """Number of segments M."""
        return int(self.centres.size)

    def segment(self, i: int) -> tuple[float, float, float, float]:
        """``(lower edge, upper edge, centre, amplitude)`` of segment i (1-based)."""
        if not 1 <= i <= self.segments:
            raise SeaStateError(
                f"segment = {i!r} is not allowed: must be within 1..{self.segments}"
            )
        k = i - 1
        return (float(self.edges[k]), float(self.edges[k + 1]),
                float(self.centres[k]), float(self.amplitudes[k]))


def _check_segments(m: int) -> int:
    if isinstance(m, bool) or int(m) != m or m < 1:
        raise SeaStateError(f"segments = {m!r} is not allowed: must be an integer >= 1")
    return int(m)


def frequency_with_energy_above(spectrum: Spectrum, fraction: NDArray[np.float64]) -> NDArray[np.float64]:
    """The frequency above which lies ``fraction`` of the total energy, Eq. (3.7b).

    Closed form for spectra of the form of Eq. (3.2); otherwise a bracketed root of the
    cumulative energy (numerical inversion), accurate to ~1e-12 relative.
    """
    frac = np.asarray(fraction, dtype=float)
    if isinstance(spectrum, TwoParameterSpectrum):
        return spectrum.frequency_with_energy_above(frac)
    return numerical_frequency_with_energy_above(spectrum, frac)


def numerical_frequency_with_energy_above(
    spectrum: Spectrum, fraction: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Numerical inversion of ``E(ω)/E(0) = fraction`` by Brent's method (any spectrum)."""
    total = spectrum.total_energy
    out = np.empty(np.shape(fraction))
    for idx, f in np.ndenumerate(np.asarray(fraction, dtype=float)):
        if f >= 1.0:
            out[idx] = 0.0
            continue
        if f <= 0.0:
            out[idx] = np.inf
            continue
        g = lambda w: float(spectrum.energy_above(np.array(w))) / total - f  # noqa: E731
        lo, hi = 1e-3, 1.0
        while g(hi) > 0:
            hi *= 2.0
        while g(lo) < 0:
            lo /= 2.0
        out[idx] = optimize.brentq(g, lo, hi, xtol=1e-14, rtol=1e-13)
    return out


def equal_energy_partition(spectrum: Spectrum, segments: int) -> Partition:
    r"""Equal-energy partition into M segments, Eqs. (3.8)–(3.14).

    Edges (Eq. 3.9, with energy above the upper edge of segment i equal to ``(M−i)/M``):

    .. math:: \omega_{u,i} = \left[\frac{B}{\ln(M/i)}\right]^{1/4}, \quad i = 1..M-1

    centres (Eqs. 3.10–3.11, energy above ``(2M−2i+1)/(2M)``):

    .. math:: \Omega_i = \left[\frac{B}{\ln(2M/(2i-1))}\right]^{1/4}

    and amplitude ``h = √(2E/M)`` (Eq. 3.14), which is ``H_S/√(M/2)`` when ``E = H_S²``.
    """
    m = _check_segments(segments)
    i = np.arange(1, m + 1, dtype=float)
    inner = frequency_with_energy_above(spectrum, (m - i[:-1]) / m)
    edges = np.concatenate([[0.0], inner, [np.inf]])
    centres = frequency_with_energy_above(spectrum, (2 * m - 2 * i + 1) / (2 * m))
    energy = spectrum.total_energy / m
    return Partition(
        edges=edges,
        centres=np.asarray(centres, dtype=float),
        energies=np.full(m, energy),
        amplitudes=np.full(m, np.sqrt(2.0 * energy)),
        kind="equal_energy",
    )


def equal_frequency_partition(
    spectrum: Spectrum, segments: int, omega_min: float, omega_max: float
) -> Partition:
    """Equal-Δω partition of ``[omega_min, omega_max]`` [rad/s] with midpoint centres.

    Each segment's energy is the integral of S over the segment (not the midpoint rule), and
    its amplitude ``√(2 E_i)`` so the synthesised variance equals the partitioned energy.

    Parameters
    ----------
    spectrum : Spectrum
    segments : int
        number of segments M.
    omega_min, omega_max : float [rad/s]
        the band to split.

    Returns
    -------
    Partition
    """
    m = _check_segments(segments)
    if not (np.isfinite(omega_min) and np.isfinite(omega_max) and 0.0 <= omega_min < omega_max):
        raise SeaStateError(
            f"frequency_range = [{omega_min!r}, {omega_max!r}] is not allowed: "
            "must satisfy 0 <= min < max < inf"
        )
    edges = np.linspace(omega_min, omega_max, m + 1)
    above = np.asarray(spectrum.energy_above(edges), dtype=float)
    energies = above[:-1] - above[1:]
    return Partition(
        edges=edges,
        centres=0.5 * (edges[:-1] + edges[1:]),
        energies=energies,
        amplitudes=np.sqrt(2.0 * energies),
        kind="equal_frequency",
    )


def partition_from_edges(spectrum: Spectrum, edges: NDArray, kind: PartitionKind = "refined") -> Partition:
    """The partition of ``spectrum`` with the given rising finite ``edges`` [rad/s]: midpoint centres,
    each bin's energy the integral of S over it, amplitudes ``√(2 E_i)``."""
    edges = np.asarray(edges, float)
    if edges.ndim != 1 or edges.size < 2 or not np.all(np.isfinite(edges)) or np.any(np.diff(edges) <= 0) \
            or edges[0] < 0:
        raise SeaStateError("edges must be at least two finite rising frequencies >= 0 [rad/s]")
    above = np.asarray(spectrum.energy_above(edges), dtype=float)
    energies = np.maximum(above[:-1] - above[1:], 0.0)
    return Partition(edges=edges, centres=0.5 * (edges[:-1] + edges[1:]), energies=energies,
                     amplitudes=np.sqrt(2.0 * energies), kind=kind)


def refine_partition(spectrum: Spectrum, partition: Partition, omega: float, half_width: float,
                     spacing: float, reach: float = 50.0) -> Partition:
    """``partition`` with its bins within ``reach`` half-widths of a resonance at ``omega`` (a
    Lorentzian of half-width σ = ``half_width``, :func:`semisub.simulate.frequency.grid_resolution`)
    split into bins no wider than ``spacing``: outside that window the bins stay as they were (a
    window's end within a quarter of a bin of an old edge moves onto it: no sliver bins), so a sum
    of sinusoids resolves the resonance
    where it is and costs ``2 · reach · σ / spacing`` more components, not a finer grid everywhere.
    ``reach`` = 50 leaves 1.3 % of the Lorentzian's variance, 2/π · arctan(1/50), outside the window."""
    if not (half_width > 0 and spacing > 0 and np.isfinite(omega)):
        raise SeaStateError(f"a resonance at {omega!r} rad/s of half-width {half_width!r} and spacing {spacing!r}: "
                            "all must be finite and the last two > 0")
    e = np.asarray(partition.edges, float)

    def end(x: float) -> float:  # the window's end: an old edge within a quarter bin of it, else x itself
        x = float(np.clip(x, e[0], e[-1]))
        k = int(np.argmin(np.abs(e - x)))
        width = float(np.diff(e)[min(k, e.size - 2)])
        return float(e[k]) if abs(e[k] - x) <= 0.25 * width else x
    lo, hi = end(omega - reach * half_width), end(omega + reach * half_width)
    if hi <= lo:
        return partition
    count = max(int(np.ceil((hi - lo) / spacing)), 1)
    inner = np.linspace(lo, hi, count + 1)
    edges = np.concatenate([e[e < lo], inner, e[e > hi]])
    return partition_from_edges(spectrum, edges)
