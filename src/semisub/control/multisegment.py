r"""All segments of the spectrum controlled at once (Chapters 3–4, Fig. 3.2, Section 4.4).

For every segment i the controller has the segment's IMSC gains and modal observer (designed at
Ω_i, Eq. 3.16); the observer of segment i is fed the measurements filtered to its band Δω_i by a
discrete band-pass filter (second-order sections; low-pass for the first segment, whose lower
edge is 0, high-pass for the last, whose upper edge is ∞), and the net control force is the sum
of the segments' forces (Section 4.3's conclusion).  The whole controller — filters, observers
and gains — is one discrete LTI system from the measurements w to the force F:

.. math::
   s_{f,i}(k+1) = A_{f,i} s_{f,i} + B_{f,i} w,\quad w_i = C_{f,i} s_{f,i} + D_{f,i} w \\
   \hat z_i(k+1) = \Phi_i^* \hat z_i + \Gamma_i^* \mu_i (w_i - C_i^* \hat z_i),\qquad
   F = \textstyle\sum_i K_i \hat z_i

(Eq. 4.64 per segment, with no estimated-force input: against the truth plant the controller
knows only the measurements).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg, signal

from ..errors import DesignError
from ..dynamics.lti import DiscreteSystem

FILTER_TYPES = ("butter", "cheby1", "bessel")


@dataclass(frozen=True)
class BandFilter:
    """One segment's measurement filter (``sos`` None = all-pass)."""

    segment: int
    lower: float
    upper: float
    btype: str
    sos: NDArray | None

    def response(self, omega: NDArray, dt: float) -> NDArray[np.complex128]:
        """Complex gain at ω [rad/s]."""
        if self.sos is None:
            return np.ones(np.shape(omega), complex)
        _, h = signal.sosfreqz(self.sos, worN=np.asarray(omega) * dt)
        return h


def design_filter_bank(edges: list[tuple[int, float, float]], dt: float, kind: str = "butter",
                       order: int = 2, ripple_db: float = 1.0) -> list[BandFilter]:
    """Band-pass filters with edges from the partition (Eq. 3.9), one per listed segment.

    ``edges`` holds ``(segment, lower, upper)``; a single segment covering [0, ∞) is all-pass.

    Parameters
    ----------
    edges : list of (segment, lower, upper)
        band edges [rad/s].
    dt : float [s]
        sampling interval.
    kind : {"butter", "cheby1", "bessel"}
    order : int
        1..8.
    ripple_db : float
        pass-band ripple of ``cheby1`` [dB].

    Returns
    -------
    list of BandFilter

    Raises
    ------
    DesignError
        Overlapping or empty bands, an order outside 1..8, a type not offered, an edge at or
        beyond the Nyquist frequency, or a filter whose poles are not inside the unit circle.
    """
    if kind not in FILTER_TYPES:
        raise DesignError(f"filter_type = {kind!r} is not allowed: use {', '.join(FILTER_TYPES)}")
    if isinstance(order, bool) or int(order) != order or not 1 <= order <= 8:
        raise DesignError(
            f"filter_order = {order!r} is not allowed: the bank is realised for orders 1..8"
        )
    nyq = np.pi / dt
    ordered = sorted(edges, key=lambda e: e[1])
    for (s1, lo1, hi1), (s2, lo2, hi2) in zip(ordered, ordered[1:]):
        if lo2 < hi1 - 1e-12:
            raise DesignError(
                f"bands of segments {s1} [{lo1:.4g}, {hi1:.4g}] and {s2} [{lo2:.4g}, {hi2:.4g}] rad/s "
                "overlap: each frequency must belong to one segment's filter"
            )
    out = []
    for seg, lo, hi in edges:
        if not hi > lo:
            raise DesignError(f"band of segment {seg} [{lo:.4g}, {hi:.4g}] rad/s is empty")
        finite_hi = np.isfinite(hi)
        if (finite_hi and hi >= nyq) or lo >= nyq:
            raise DesignError(
                f"band of segment {seg} reaches the Nyquist frequency {nyq:.4g} rad/s: lower "
                "the time_step"
            )
        if lo <= 0 and not finite_hi:
            out.append(BandFilter(seg, lo, hi, "allpass", None))
            continue
        if lo <= 0:
            btype, wn = "lowpass", hi
        elif not finite_hi:
            btype, wn = "highpass", lo
        else:
            btype, wn = "bandpass", [lo, hi]
        fs = 1.0 / dt
        wn_hz = np.asarray(wn) / (2 * np.pi)
        if kind == "butter":
            sos = signal.butter(order, wn_hz, btype=btype, fs=fs, output="sos")
        elif kind == "cheby1":
            sos = signal.cheby1(order, ripple_db, wn_hz, btype=btype, fs=fs, output="sos")
        else:
            sos = signal.bessel(order, wn_hz, btype=btype, fs=fs, output="sos", norm="phase")
        poles = np.concatenate([np.roots(sec[3:]) for sec in sos])
        if not np.all(np.isfinite(poles)) or np.max(np.abs(poles)) >= 1.0 - 1e-12:
            raise DesignError(
                f"filter_order = {order} cannot be realised for segment {seg}'s band "
                f"[{lo:.4g}, {hi:.4g}] rad/s at T = {dt} s: poles at |z| = {np.max(np.abs(poles)):.12f}; "
                "use a lower order or a longer time step"
            )
        out.append(BandFilter(seg, lo, hi, btype, sos))
    return out


def sos_state_space(sos: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Cascade of second-order sections as one discrete state space (SISO), section by section."""
    a = np.zeros((0, 0))
    b = np.zeros((0, 1))
    c = np.zeros((1, 0))
    d = np.ones((1, 1))
    for sec in sos:
        ai, bi, ci, di = signal.tf2ss(sec[:3], sec[3:])
        # series: previous output feeds this section
        n0, n1 = a.shape[0], ai.shape[0]
        an = np.zeros((n0 + n1, n0 + n1))
        an[:n0, :n0] = a
        an[n0:, :n0] = bi @ c
        an[n0:, n0:] = ai
        bn = np.vstack([b, bi @ d])
        cn = np.hstack([di @ c, ci])
        dn = di @ d
        a, b, c, d = an, bn, cn, dn
    return a, b, c, d


@dataclass(frozen=True)
class SegmentController:
    """One segment's discrete observer and gains, the ingredients of :func:`build_controller`.

    Attributes
    ----------
    segment : int
    transition : (Φ*, Γ*)
        the observer's discrete transition (Eq. 4.64).
    mu : (2N, ℓ)
        observer gain
    c_star : (ℓ, 2N)
        modal measurement matrix (Eq. 4.55).
    force_gain : (N, 2N)
        physical force per modal estimate ẑ.
    sensors : tuple of str
    """

    segment: int
    transition: tuple[NDArray, NDArray]
    mu: NDArray
    c_star: NDArray
    force_gain: NDArray
    sensors: tuple[str, ...]


@dataclass(frozen=True)
class MultiSegmentController:
    """The summed controller of all segments as one discrete LTI system (w → F)."""

    segments: tuple[SegmentController, ...]
    filters: tuple[BandFilter, ...]
    system: DiscreteSystem
    sensors: tuple[str, ...]

    @property
    def eigenvalues(self) -> NDArray[np.complex128]:
        """Eigenvalues of the controller's transition matrix."""
        return linalg.eigvals(self.system.a)

    def frequency_response(self, omega: NDArray) -> NDArray[np.complex128]:
        """``F/w`` at ω [rad/s]: (len(ω), N, ℓ)."""
        return self.system.frequency_response(omega)


def _filter_matrices(f: BandFilter, ell: int) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """One filter per sensor channel as a block-diagonal state space (identity if all-pass)."""
    if f.sos is None:
        return np.zeros((0, 0)), np.zeros((0, ell)), np.zeros((ell, 0)), np.eye(ell)
    a1, b1, c1, d1 = sos_state_space(f.sos)
    eye = np.eye(ell)
    return np.kron(eye, a1), np.kron(eye, b1), np.kron(eye, c1), np.kron(eye, d1)


def build_controller(segments: list[SegmentController], filters: list[BandFilter],
                     dt: float) -> MultiSegmentController:
    """Assemble filters + observers + gains of every segment (module docstring).

    Parameters
    ----------
    segments : list of SegmentController
        one per controlled segment.
    filters : list of BandFilter
        the measurement filter of each, in the same order.
    dt : float [s]
        sampling interval.

    Returns
    -------
    MultiSegmentController
    """
    if len(segments) != len(filters):
        raise DesignError("one filter per segment controller is needed")
    sensors = segments[0].sensors
    ell = len(sensors)
    n = segments[0].force_gain.shape[0]
    blocks_a, blocks_b, blocks_c = [], [], []
    for sc, f in zip(segments, filters):
        if sc.sensors != sensors:
            raise DesignError("all segments must use the same sensors")
        phi, gam = sc.transition
        mu, cs = sc.mu, sc.c_star
        af, bf, cf, df = _filter_matrices(f, ell)
        nf, nz = af.shape[0], phi.shape[0]
        a = np.zeros((nf + nz, nf + nz))
        a[:nf, :nf] = af
        a[nf:, :nf] = gam @ mu @ cf
        a[nf:, nf:] = phi - gam @ mu @ cs
        blocks_a.append(a)
        blocks_b.append(np.vstack([bf, gam @ mu @ df]))
        blocks_c.append(np.hstack([np.zeros((n, nf)), sc.force_gain]))
    sys = DiscreteSystem(linalg.block_diag(*blocks_a), np.vstack(blocks_b), np.hstack(blocks_c),
                         np.zeros((n, ell)), dt)
    return MultiSegmentController(tuple(segments), tuple(filters), sys, tuple(sensors))
