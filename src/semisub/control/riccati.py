r"""Steady-state modal Riccati equations of IMSC (Section 4.3).

Real modes (Eqs. 4.37a, 4.42, 4.48–4.49a), with ``Q* = 1``:

.. math:: 0 = -2\alpha K^* - 1 + K^{*2}/R^*, \qquad
          K^* = \frac{\alpha + \sqrt{\alpha^2 + 1/R^*}}{1/R^*}, \qquad
          G = -\left(\alpha + \sqrt{\alpha^2 + 1/R^*}\right)

(the ``+`` root of Eq. 4.42 is the one that makes the closed loop ``α + G = −√(α² + 1/R*)``
stable).  Complex modes ``Λ_r = [[α, ω], [−ω, α]]`` (Eq. 4.8b) with ``Q_r = I`` and
``R_r = diag(∞, R22)`` (Eqs. 4.38–4.39), i.e. ``B = [0, 1]ᵀ``:

.. math:: 0 = -K\Lambda_r - \Lambda_r^T K - I + K R_r^{-1} K                \qquad (4.37c, 4.41)

solved in closed form for ``α = 0`` (Eq. 4.43) and by Potter's eigenvector method
(Ref. 13) in general; the gain is ``G_r = −R22⁻¹ [[0, 0], [K12, K22]]`` (Eq. 4.49b) and the
closed-loop block ``Λ*_r = Λ_r + G_r`` (Eq. 4.45).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import linalg, optimize

from ..errors import DesignError

B_PAIR = np.array([[0.0], [1.0]])
"""Input matrix of a complex modal pair under ``R_r = diag(∞, R22)`` (Eq. 4.39)."""


def _positive_weight(name: str, value: float) -> float:
    if not np.isfinite(value) or value <= 0:
        raise DesignError(f"{name} = {value!r} is not allowed: a control weight must be > 0")
    return float(value)


def real_mode_riccati(alpha: float, r_star: float) -> tuple[float, float]:
    """Steady-state K* and gain G of a real mode, Eqs. (4.42) and (4.49a).

    Returns ``(K*, G)``; the closed-loop eigenvalue is ``α + G = −√(α² + 1/R*)`` (Eq. 4.48).
    """
    r = _positive_weight("control weight R*", r_star)
    root = np.sqrt(alpha**2 + 1.0 / r)
    k = (alpha + root) * r
    return float(k), float(-(alpha + root))


def real_mode_weight_for_eigenvalue(alpha: float, target: float) -> float:
    """R* that moves a real eigenvalue α to ``target`` (Eq. 4.48): ``1/R* = target² − α²``.

    Raises
    ------
    DesignError
        If ``target`` is not negative or not further left than ``−|α|`` (the optimal
        closed loop of Eq. 4.48 always lies left of −|α|).
    """
    if not np.isfinite(target) or target >= 0:
        raise DesignError(
            f"closed_loop_eigenvalue = {target!r} is not allowed: a real mode's target must be < 0"
        )
    inv_r = target**2 - alpha**2
    if inv_r <= 0:
        raise DesignError(
            f"closed_loop_eigenvalue = {target!r} is not allowed for open-loop α = {alpha:.6g}: "
            f"Eq. (4.48) needs target < −|α| = {-abs(alpha):.6g}"
        )
    return float(1.0 / inv_r)


def undamped_pair_riccati(omega: float, r22: float) -> NDArray[np.float64]:
    """Closed-form steady state of Eqs. (4.41) for ``α = 0``, Eq. (4.43).

    .. math::
        K_{12} = -\\omega R_{22} + \\sqrt{\\omega^2 R_{22}^2 + R_{22}},\\quad
        K_{22} = \\left(R_{22} - 2\\omega^2 R_{22}^2 + 2\\omega R_{22}
                 \\sqrt{\\omega^2R_{22}^2 + R_{22}}\\right)^{1/2}

    and ``K11 = [ω⁻² + 2ω⁻¹R22⁻¹(ω²R22² + R22)^{3/2} − 2R22²ω² − R22]^{1/2}`` as printed.
    """
    r = _positive_weight("control weight R22", r22)
    w = float(omega)
    if w == 0:
        raise DesignError("Eq. (4.43) needs ω ≠ 0 (use the real-mode formulas for ω = 0)")
    s = np.sqrt(w**2 * r**2 + r)
    k12 = -w * r + s
    k22 = np.sqrt(r - 2 * w**2 * r**2 + 2 * w * r * s)
    k11 = np.sqrt(w**-2 + 2 / w / r * (w**2 * r**2 + r) ** 1.5 - 2 * r**2 * w**2 - r)
    return np.array([[k11, k12], [k12, k22]])


def potter_riccati(a: NDArray, b: NDArray, q: NDArray, r: NDArray) -> NDArray[np.float64]:
    r"""Steady-state CARE ``AᵀK + KA − KBR⁻¹BᵀK + Q = 0`` by Potter's method (Ref. 13).

    The Hamiltonian :math:`H = [[A, -BR^{-1}B^T], [-Q, -A^T]]` has n stable eigenvalues; with
    :math:`[X_1; X_2]` their eigenvectors, :math:`K = X_2 X_1^{-1}` (real, symmetric).

    Parameters
    ----------
    a : (n, n)
    b : (n, m)
    q : (n, n) ≥ 0
    r : (m, m) > 0

    Returns
    -------
    (n, n)
        the stabilising solution K.

    Raises
    ------
    DesignError
        If H has eigenvalues on the imaginary axis (no stabilising solution).
    """
    n = a.shape[0]
    rinv = linalg.inv(np.atleast_2d(r))
    h = np.block([[a, -b @ rinv @ b.T], [-q, -a.T]])
    w, v = linalg.eig(h)
    scale = max(np.abs(w).max(), 1.0)
    if np.any(np.abs(w.real) <= 1e-13 * scale):
        raise DesignError("Riccati: the Hamiltonian has eigenvalues on the imaginary axis")
    stable = v[:, w.real < 0]
    if stable.shape[1] != n:
        raise DesignError("Riccati: the Hamiltonian does not split into stable/unstable halves")
    k = np.real(stable[n:] @ linalg.inv(stable[:n]))
    return 0.5 * (k + k.T)


def pair_riccati(block: NDArray, r22: float) -> NDArray[np.float64]:
    """Steady state of Eqs. (4.41) for a complex pair: Eq. (4.43) if undamped, else Potter."""
    r = _positive_weight("control weight R22", r22)
    alpha, omega = float(block[0, 0]), float(block[0, 1])
    if alpha == 0.0:
        return undamped_pair_riccati(omega, r)
    return potter_riccati(np.asarray(block, float), B_PAIR, np.eye(2), np.array([[r]]))


def pair_gain(block: NDArray, r22: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(K, G_r)`` of a complex pair, Eq. (4.49b): ``G_r = −R22⁻¹[[0, 0], [K12, K22]]``."""
    k = pair_riccati(block, r22)
    g = np.zeros((2, 2))
    g[1, :] = -k[1, :] / r22
    return k, g


def closed_loop_pair(block: NDArray, r22: float) -> complex:
    """Eigenvalue (Im ≥ 0) of ``Λ*_r = Λ_r + G_r`` (Eq. 4.45)."""
    _, g = pair_gain(block, r22)
    ev = linalg.eigvals(np.asarray(block, float) + g)
    return complex(ev[np.argmax(ev.imag)])


R22_RANGE = (1e-8, 1e12)
"""The range of a pair's weight R22 searched for a target (Eq. 4.49b)."""


def pair_weight_for_target(
    block: NDArray, target_real_part: float | None = None, target_damping_ratio: float | None = None
) -> float:
    """R22 that puts the closed-loop pair at a target real part or damping ratio.

    The closed-loop real part decreases monotonically from ``α`` (R22 → ∞) as R22 decreases,
    so the target is found by Brent's method on ``log R22``.

    Parameters
    ----------
    block : (2, 2)
        the open-loop block Λ_r (Eq. 4.8b).
    target_real_part : float or None [1/s]
    target_damping_ratio : float or None
        (exactly one of the two).

    Returns
    -------
    float
        R22.

    Raises
    ------
    DesignError
        If the target is not reachable (to the right of the open-loop value, or beyond what
        ``R22 ∈ [1e-8, 1e12]`` can give).
    """
    if (target_real_part is None) == (target_damping_ratio is None):
        raise DesignError("give exactly one of target_real_part and target_damping_ratio")
    alpha = float(block[0, 0])

    def measure(lam: complex) -> float:
        if target_real_part is not None:
            return lam.real - target_real_part
        return -lam.real / abs(lam) - target_damping_ratio  # type: ignore[operator]

    f = lambda logr: measure(closed_loop_pair(block, float(np.exp(logr))))  # noqa: E731
    lo, hi = np.log(R22_RANGE[0]), np.log(R22_RANGE[1])
    flo, fhi = f(lo), f(hi)
    if target_real_part is not None:
        ok = target_real_part < alpha and flo < 0 < fhi
        what = f"target_real_part = {target_real_part!r}"
    else:
        ok = flo > 0 > fhi
        what = f"target_damping_ratio = {target_damping_ratio!r}"
    if not ok:
        raise DesignError(
            f"{what} cannot be reached for the mode at {alpha:.6g} ± {abs(block[0, 1]):.6g}i: "
            "it must lie left of the open-loop value and within reach of R22 ∈ [1e-8, 1e12]"
        )
    logr = optimize.brentq(f, lo, hi, xtol=1e-12, rtol=1e-12)
    return float(np.exp(logr))
