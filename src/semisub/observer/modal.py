r"""Modal observers (Section 4.4, Eqs. 4.53–4.60).

Measurements are velocities at named DOFs (default, as in the dissertation: the platform's
centre of mass and every beam node), ``w = C x* + v`` with ``C`` the ℓ × 2N selection of
velocity rows and v measurement noise.  In modal coordinates (Eqs. 4.54–4.55)

.. math:: w = C^* z + v, \qquad C^* = C L^{-T} X = C P

and the observer (Eq. 4.56) is

.. math:: \dot{\hat z} = \Lambda\hat z + G\hat z + Y^T L^{-1} F_e + \mu (w - C^*\hat z).

The gain μ acts on the *observed* modes (by default the controlled ones; rows of the others
are zero).  It is found by pole placement of ``Λ_O − μ_O C_O*`` (``scipy.signal.place_poles``)
or, optionally, as a steady-state Kalman gain.  The combined plant–observer system of
Eq. (4.60), with the spillover terms ``μ C_R*``, is assembled and its eigenvalues reported; a
design whose combined system is unstable is refused.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg
from scipy.linalg import lapack

from ..errors import DesignError
from ..modal import ModalBasis, Mode
from ..requests import TARGET_SETTINGS, ObserverTarget, cfmt, target_form_problem, target_settings_error  # noqa: F401


def measurement_matrix(dof_names: tuple[str, ...], sensors: tuple[str, ...]) -> NDArray[np.float64]:
    """C (ℓ × 2N) selecting the velocity rows of ``x* = [u̇*; u*]`` of the named DOFs."""
    n = len(dof_names)
    unknown = [s for s in sensors if s not in dof_names]
    if unknown:
        raise DesignError(
            f"sensor {unknown[0]!r} is not a DOF of the model: its DOFs are {', '.join(dof_names)}"
        )
    if len(set(sensors)) != len(sensors):
        raise DesignError(f"sensors = {list(sensors)!r} has duplicates")
    c = np.zeros((len(sensors), 2 * n))
    for k, s in enumerate(sensors):
        c[k, dof_names.index(s)] = 1.0
    return c


@dataclass(frozen=True)
class ObserverDesign:
    """A modal observer.

    Attributes
    ----------
    sensors : tuple of str
        measured DOF velocities.
    c : (ℓ, 2N)
        physical measurement matrix C.
    c_star : (ℓ, 2N)
        modal measurement matrix C* (Eq. 4.55).
    mu : (2N, ℓ)
        observer gain μ (zero rows for unobserved modes).
    observed : tuple of Mode
    targets : (n_O,) complex
        requested observer eigenvalues (pole placement) or ``None``.
    observer_eigenvalues : (2N,) complex
        eigenvalues of Λ − μC*, matched to the modes.
    combined_eigenvalues : (4N,) complex
        of Eq. (4.60)'s matrix over ``[z; ε]``
        (:func:`combined_system`), sorted.
    method : str
        ``"place"`` or ``"kalman"``.
    """

    sensors: tuple[str, ...]
    c: NDArray[np.float64]
    c_star: NDArray[np.float64]
    mu: NDArray[np.float64]
    observed: tuple[Mode, ...]
    targets: NDArray[np.complex128] | None
    observer_eigenvalues: NDArray[np.complex128]
    combined_eigenvalues: NDArray[np.complex128]
    method: str


def _observed_columns(modes: list[Mode]) -> list[int]:
    cols: list[int] = []
    for m in modes:
        cols.extend(range(m.columns.start, m.columns.stop))
    return cols


def _real_block(targets: NDArray) -> NDArray:
    """Real block-diagonal matrix with the given eigenvalues (pairs as [[α, ω], [−ω, α]])."""
    blocks = []
    k = 0
    t = np.asarray(targets, complex)
    while k < t.size:
        z = t[k]
        if z.imag == 0:
            blocks.append(np.array([[z.real]]))
            k += 1
        else:
            blocks.append(np.array([[z.real, abs(z.imag)], [-abs(z.imag), z.real]]))
            k += 2
    return linalg.block_diag(*blocks)


def place_observer_gain(lam_o: NDArray, c_o: NDArray, targets: NDArray, labels: list[str]) -> NDArray:
    """μ_O with eig(Λ_O − μ_O C_O*) = targets (pole placement on the dual pair).

    Parametric (Sylvester-equation) assignment: with ``F`` a real matrix having the target
    eigenvalues and ``H = C_O*``, solve ``Λ_Oᵀ V − V F = C_O*ᵀ H`` and take ``μ_Oᵀ = H V⁻¹``, so
    that ``Λ_Oᵀ − C_O*ᵀ μ_Oᵀ = V F V⁻¹`` (Bhattacharyya & de Souza, 1982).  The choice H = C_O*
    gives the smallest gains here; on this badly scaled problem (platform and beam modal
    coordinates differ by 1e8) it is accurate where ``scipy.signal.place_poles`` (YT), tried
    as the fallback, is not.  The result is checked against the targets.

    Parameters
    ----------
    lam_o : (n, n)
        Λ of the observed modes
    c_o : (ℓ, n)
        their columns of C*.
    targets : (n,) complex
        wanted eigenvalues (conjugate pairs complete).
    labels : list of str
        the modes, for messages.

    Returns
    -------
    (n, ℓ)
    """
    want = np.sort_complex(np.asarray(targets, complex))
    tol = 1e-6 * max(1.0, np.abs(want).max())
    f = _real_block(np.asarray(targets, complex))
    candidates = []
    try:
        v = linalg.solve_sylvester(lam_o.T, -f, c_o.T @ c_o)
        if np.isfinite(v).all() and np.linalg.cond(v) < 1e14:
            candidates.append((c_o @ linalg.inv(v)).T)
    except (ValueError, np.linalg.LinAlgError):
        pass
    try:
        from scipy import signal  # imported here: scipy.signal costs ~1 s to import

        res = signal.place_poles(lam_o.T, c_o.T, targets, method="YT", maxiter=200)
        candidates.append(res.gain_matrix.T)
    except (ValueError, np.linalg.LinAlgError) as exc:
        if not candidates:
            raise DesignError(
                f"observer targets for {', '.join(labels)} cannot be placed: {exc}"
            ) from None
    err = np.inf
    for mu_o in candidates:
        achieved = np.sort_complex(linalg.eigvals(lam_o - mu_o @ c_o))
        err = float(np.max(np.abs(achieved - want)))
        if err <= tol:
            return mu_o
    raise DesignError(
        f"observer targets for {', '.join(labels)} cannot be placed accurately "
        f"(max error {err:.3g}): check their observability from the sensors"
    )


class _Sylvester:
    """``Λᵀ V − V F = Q`` and its adjoint ``Λ Z − Z Fᵀ = Q`` with the real Schur forms of Λ and
    F computed once (LAPACK ``trsyl`` per solve): the two operators of the gain search."""

    def __init__(self, lam: NDArray, f: NDArray) -> None:
        self.t, self.u = linalg.schur(lam.T, output="real")
        self.s, self.w = linalg.schur(f, output="real")

    def solve(self, q: NDArray, adjoint: bool = False) -> NDArray:
        """V of ``Λᵀ V − V F = Q``, or (``adjoint``) Z of ``Λ Z − Z Fᵀ = Q``."""
        trans = "T" if adjoint else "N"
        x, scale, info = _TRSYL(self.t, self.s, self.u.T @ q @ self.w, trana=trans, tranb=trans, isgn=-1)
        if info < 0:
            raise np.linalg.LinAlgError("trsyl failed")
        return self.u @ x @ self.w.T / scale


def _lyapunov_pair(a: NDArray, q1: NDArray, q2: NDArray) -> tuple[NDArray, NDArray]:
    """P and Y of ``A P + P Aᵀ + Q1 = 0`` and ``Aᵀ Y + Y A + Q2 = 0`` from one Schur form of A."""
    t, z = linalg.schur(a, output="real")
    p, sp, ip = _TRSYL(t, t, -(z.T @ q1 @ z), trana="N", tranb="T", isgn=1)
    y, sy, iy = _TRSYL(t, t, -(z.T @ q2 @ z), trana="T", tranb="N", isgn=1)
    if ip < 0 or iy < 0:
        raise np.linalg.LinAlgError("trsyl failed")
    return z @ p @ z.T / sp, z @ y @ z.T / sy


_TRSYL = lapack.get_lapack_funcs("trsyl", (np.zeros((1, 1)),))


def _sylvester_chain(h: NDArray, syl: _Sylvester, c: NDArray):
    """``M = H V⁻¹`` with ``Λᵀ V − V F = Cᵀ H``, and the map from ∂J/∂M to ∂J/∂H.

    For ``dJ = ⟨G_M, dM⟩``: ``dM = dH V⁻¹ − M dV V⁻¹`` and the adjoint Z of the Sylvester
    operator, ``Λ Z − Z Fᵀ = Mᵀ G_M V⁻ᵀ``, turn it into ``∂J/∂H = G_M V⁻ᵀ − C Z``: two n × n
    Sylvester solves per evaluation.
    """
    v = syl.solve(c.T @ h)
    v_inv = np.linalg.inv(v)
    m = h @ v_inv

    def pullback(g_m: NDArray) -> NDArray:
        gv = g_m @ v_inv.T
        return gv - c @ syl.solve(m.T @ gv, adjoint=True)

    return m, pullback


def _error_variance_and_gradient(h: NDArray, lam_o: NDArray, r: NDArray, f: NDArray,
                                 syl: _Sylvester | None = None) -> tuple[float, NDArray]:
    r"""Steady-state variance the unit sensor noise leaves in the estimated measurements, and its gradient.

    With ``K = (H V⁻¹)ᵀ`` the error ``ε̇ = (Λ − K R) ε + K ṽ`` (ṽ white, unit intensity) has the
    covariance P of ``A P + P Aᵀ + K Kᵀ = 0`` (A = Λ − K R); ``J = tr(Rᵀ R P) = E‖R ε‖²``.  With the
    adjoint ``Aᵀ Y + Y A + RᵀR = 0``: ``∂J/∂K = 2 Y (K − P Rᵀ)``, pulled back to H through
    :func:`_sylvester_chain`.
    """
    m, pullback = _sylvester_chain(h, syl or _Sylvester(lam_o, f), r)
    k = m.T
    w = r.T @ r
    p, y = _lyapunov_pair(lam_o - k @ r, k @ k.T, w)
    d_k = 2.0 * y @ (k - p @ r.T)
    return float(np.trace(w @ p)), pullback(d_k.T)


def min_noise_observer_gain(lam_o: NDArray, c_o: NDArray, targets: NDArray, noise_rms: NDArray,
                            labels: list[str]) -> NDArray:
    """The pole-placing gain whose estimates carry the least measurement noise.

    Every gain with ``eig(Λ_O − μ_O C_O*) = targets`` is ``μ_Oᵀ = H V⁻¹`` with V solving the
    Sylvester equation ``Λ_Oᵀ V − V F = C_O*ᵀ H`` (see :func:`place_observer_gain`), so the
    targets hold for every H.  Among them this picks the one that minimises the steady-state
    variance the sensor noise (RMS σ) leaves in the estimated measurements,
    ``E‖diag(σ)⁻¹ C_O* ε‖²`` with the error ``ε̇ = (Λ_O − μ_O C_O*) ε + μ_O v`` (Eq. 4.57 with
    noise): a Lyapunov equation per trial gain.  This H2 criterion penalises both large gains
    and nearly defective (non-normal) error dynamics; the gain norm ``‖μ diag(σ)‖`` alone has no
    minimum (it decreases without bound towards non-normal gains, and such a gain makes the
    Chapter 5 loop unstable through spillover).

    The search is over the n × k problem: with ``diag(σ)⁻¹ C_O* = Q R`` (reduced QR,
    k = min(ℓ, n)) the part of the noise-weighted gain orthogonal to range(Q) only adds noise,
    so the optimum is ``μ_O diag(σ) = K Qᵀ`` with K placing ``eig(Λ_O − K R)``; L-BFGS over the
    Sylvester parameter from H = R, with the exact (adjoint) gradient of
    :func:`_error_variance_and_gradient`.  The result is checked against the targets.

    Parameters
    ----------
    lam_o, c_o, targets, labels : as :func:`place_observer_gain`.
    noise_rms : (ℓ,)
        per-sensor noise RMS (relative weights).

    Returns
    -------
    (n, ℓ)
    """
    from scipy import optimize

    f = _real_block(np.asarray(targets, complex))
    sig = np.asarray(noise_rms, float)
    top = float(sig.max()) if sig.size else 0.0
    # Relative weights; noiseless sensors (or none given) count as the quietest noisy one.
    sig = np.ones_like(sig) if top <= 0 else np.maximum(sig / top, 1e-3)
    # With μ̃ = μ diag(σ) and C̃ = diag(σ)⁻¹ C_O* = Q R (reduced QR), Λ − μ C_O* = Λ − μ̃ C̃, and a
    # part of μ̃ orthogonal to range(Q) adds noise without moving an eigenvalue: the optimum is
    # μ̃ = K Qᵀ, with K (n × k, k = min(ℓ, n)) the least-norm gain placing eig(Λ − K R).  The
    # search is over k·n numbers whatever the number of sensors ℓ.
    q, r = np.linalg.qr(c_o / sig[:, None], mode="reduced")
    shape = r.shape
    syl = _Sylvester(lam_o, f)

    def reduced_gain(h: NDArray) -> NDArray:
        hh = h.reshape(shape)
        v = linalg.solve_sylvester(lam_o.T, -f, r.T @ hh)
        return (hh @ np.linalg.inv(v)).T

    def gain(h: NDArray) -> NDArray:
        return (reduced_gain(h) @ q.T) / sig[None, :]

    def log_cost(h: NDArray) -> tuple[float, NDArray]:
        # log g: the cost spans many decades on these badly scaled problems.
        try:
            with warnings.catch_warnings():
                # a trial H whose V is near-singular gives an inaccurate K: reject the step
                warnings.simplefilter("error", RuntimeWarning)
                val, grad = _error_variance_and_gradient(h.reshape(shape), lam_o, r, f, syl)
        except (ValueError, np.linalg.LinAlgError, RuntimeWarning):
            return 1e300, np.zeros(h.size)
        if not (np.isfinite(val) and val > 0 and np.all(np.isfinite(grad))):
            return 1e300, np.zeros(h.size)
        return float(np.log(val)), (grad / val).ravel()

    res = optimize.minimize(log_cost, r.ravel(), jac=True, method="L-BFGS-B",
                            options={"maxiter": 5000, "maxfun": 20000, "ftol": 1e-13, "gtol": 1e-10})
    want = np.sort_complex(np.asarray(targets, complex))
    tol = 1e-6 * max(1.0, np.abs(want).max())
    for h in (res.x, r.ravel()):
        try:
            mu_o = gain(h)
        except (ValueError, np.linalg.LinAlgError):
            continue
        achieved = np.sort_complex(linalg.eigvals(lam_o - mu_o @ c_o))
        if np.all(np.isfinite(mu_o)) and np.max(np.abs(achieved - want)) <= tol:
            return mu_o
    return place_observer_gain(lam_o, c_o, targets, labels)


def decoupled_observer_gain(lam: NDArray, c_star: NDArray, modes: list[Mode],
                            targets: dict[int, complex]) -> NDArray:
    """Independent modal observer gains: one mode at a time, blind to the other observed modes.

    For each mode r, μ_r = K_r N_rᵀ with N_r an orthonormal basis of the measurement
    combinations that see none of the other observed modes (``N_rᵀ C_s* = 0``, s ≠ r), and K_r
    places ``eig(Λ_r − K_r N_rᵀ C_r*)`` at the target.  The error matrix ``Λ_O − μ_O C_O*`` is then
    block diagonal (each observed mode's error evolves on its own, in the spirit of IMSC) and
    only the spillover ``−μ C_R*`` from residual modes remains (Eq. 4.60).

    Parameters
    ----------
    lam : (2N, 2N)
    c_star : (ℓ, 2N)
    modes : list of Mode
        the modes to move.
    targets : dict mode index → eigenvalue

    Returns
    -------
    (2N, ℓ)
    """
    n2 = lam.shape[0]
    mu = np.zeros((n2, c_star.shape[0]))
    for m in modes:
        cols = list(range(m.columns.start, m.columns.stop))
        others = [c for o in modes if o is not m for c in range(o.columns.start, o.columns.stop)]
        if others:
            u, sv, _ = linalg.svd(c_star[:, others], full_matrices=True)
            rank = int(np.sum(sv > 1e-10 * max(sv.max(), 1e-300)))
            basis = u[:, rank:]
        else:
            basis = np.eye(c_star.shape[0])
        if basis.shape[1] == 0:
            raise DesignError(
                f"observer for {m.label} cannot be decoupled: the {c_star.shape[0]} sensors see no "
                "combination free of the other observed modes; add sensors, observe fewer modes or "
                "use placement = 'full'"
            )
        reduced = basis.T @ c_star[:, cols]
        t = complex(targets[m.index])
        want = np.array([t]) if m.kind == "real" else np.array([t, t.conjugate()])
        k = place_observer_gain(lam[np.ix_(cols, cols)], reduced, want, [m.label])
        mu[cols] = k @ basis.T
    return mu


def kalman_observer_gain(lam_o: NDArray, c_o: NDArray, w_o: NDArray, v: NDArray,
                         block_sizes: list[int] | None = None) -> NDArray:
    """Steady-state Kalman gain ``μ = P C_Oᵀ V⁻¹`` with ``Λ P + P Λᵀ − P Cᵀ V⁻¹ C P + W = 0``.

    The Riccati equation is solved in modal coordinates scaled block by block so that each
    mode's columns of C_O* have unit norm (platform and beam modal coordinates differ by
    orders of magnitude); the scaling commutes with the 2×2 blocks of Eq. (4.8b).

    Parameters
    ----------
    lam_o : (n, n)
    c_o : (ℓ, n)
    w_o : (n, n)
        process-noise intensity
    v : (ℓ, ℓ)
        measurement-noise intensity.
    block_sizes : list of int or None
        modal block sizes for the scaling.

    Returns
    -------
    (n, ℓ)
    """
    sizes = block_sizes or [1] * lam_o.shape[0]
    d = np.ones(lam_o.shape[0])
    start = 0
    for sz in sizes:
        nrm = np.linalg.norm(c_o[:, start:start + sz])
        d[start:start + sz] = 1.0 / nrm if nrm > 0 else 1.0
        start += sz
    lam_s = (lam_o * d[None, :]) / d[:, None]
    c_s = c_o * d[None, :]
    w_s = w_o / np.outer(d, d)
    try:
        p = linalg.solve_continuous_are(lam_s.T, c_s.T, w_s, v)
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise DesignError(f"observer Kalman gain cannot be computed: {exc}") from None
    return d[:, None] * (p @ c_s.T @ linalg.inv(v))


def combined_system(lam: NDArray, g: NDArray, g_applied: NDArray, mu: NDArray, c_star: NDArray) -> NDArray:
    r"""Eq. (4.60) over ``[z; ε]``, ε = ẑ − z, with the control the plant actually receives.

    .. math::
        \dot z = (\Lambda + G_a) z + G_a \varepsilon, \qquad
        \dot\varepsilon = (G - G_a) z + (\Lambda + G - G_a - \mu C^*)\varepsilon

    With ``G_a = G`` (exact IMSC) this is block triangular and the separation principle holds;
    ``−μ C_R*`` is the observation spillover from the residual modes.

    Parameters
    ----------
    lam : (2N, 2N)
        Λ.
    g, g_applied : (2N, 2N)
        the modal control assumed and the one applied.
    mu : (2N, ℓ)
    c_star : (ℓ, 2N)

    Returns
    -------
    (4N, 4N)
    """
    return np.block([[lam + g_applied, g_applied],
                     [g - g_applied, lam + g - g_applied - mu @ c_star]])


@dataclass(frozen=True)
class ObserverOptions:
    """How the observer gain is chosen (Section 4.4).

    Attributes
    ----------
    method : {"place", "kalman"}
        pole placement or a steady-state Kalman gain.
    placement : {"min_noise", "decoupled", "full"}
        which pole-placing gain (``"place"``).
    noise_weights : (ℓ,) or None
        per-sensor weights of ``"min_noise"`` (noise RMS); None: 1.
    process_noise : (2N, 2N) or None
        modal process-noise intensity W (``"kalman"``).
    noise_intensity : (ℓ, ℓ) or None
        measurement-noise intensity V (``"kalman"``).
    """

    method: str = "place"
    placement: str = "min_noise"
    noise_weights: NDArray | None = None
    process_noise: NDArray | None = None
    noise_intensity: NDArray | None = None


METHODS = ("place", "kalman")
PLACEMENTS = ("min_noise", "decoupled", "full")


def _target_of(m: Mode, t: complex, unobservable: bool, sensors: tuple[str, ...]) -> list[complex]:
    """The eigenvalue(s) a mode's target asks for, refused where it cannot be placed."""
    same = abs(t - m.eigenvalue) <= 1e-12 * max(1.0, abs(m.eigenvalue))
    if unobservable and not same:
        raise DesignError(
            f"observer target {t.real:.6g}{t.imag:+.6g}i for {m.label} cannot be placed: "
            f"the mode is unobservable from the sensors ({', '.join(sensors)})"
        )
    problem = target_form_problem(m, t)
    if problem:
        raise DesignError(f"observer target {cfmt(t)} for {m.label} is not allowed: {problem}")
    if m.kind == "complex":
        return [complex(t.real, abs(t.imag)), complex(t.real, -abs(t.imag))]
    return [t]


def _placed_gain(lam: NDArray, c_star: NDArray, observed: list[Mode], targets: dict[int, complex],
                 unobservable: list[Mode], sensors: tuple[str, ...], options: ObserverOptions
                 ) -> tuple[NDArray, NDArray]:
    """μ of the pole-placement observer and the targets it meets (all observed modes).

    Modes kept at their open-loop value, and unobservable ones, get μ rows = 0: the error
    matrix is then block triangular and they keep their eigenvalue exactly.
    """
    if options.placement not in PLACEMENTS:
        raise DesignError(f"placement = {options.placement!r} is not allowed: use {', '.join(PLACEMENTS)}")
    mu = np.zeros((lam.shape[0], len(sensors)))
    want: list[complex] = []
    moved: list[Mode] = []
    for m in observed:
        t = complex(targets.get(m.index, m.eigenvalue))
        want.extend(_target_of(m, t, m in unobservable, sensors))
        if abs(t - m.eigenvalue) > 1e-12 * max(1.0, abs(m.eigenvalue)) and m not in unobservable:
            moved.append(m)
    kcols = _observed_columns(moved)
    if not kcols:
        return mu, np.array(want)
    if options.placement == "decoupled":
        full_t = {m.index: complex(targets.get(m.index, m.eigenvalue)) for m in moved}
        return decoupled_observer_gain(lam, c_star, moved, full_t), np.array(want)
    cols = _observed_columns(observed)
    kidx = [cols.index(cc) for cc in kcols]
    lam_k, c_k, want_k = lam[np.ix_(kcols, kcols)], c_star[:, kcols], np.array(want)[kidx]
    labels = [m.label for m in moved]
    if options.placement == "min_noise":
        sig = np.ones(len(sensors)) if options.noise_weights is None else np.asarray(options.noise_weights, float)
        mu[kcols] = min_noise_observer_gain(lam_k, c_k, want_k, sig, labels)
    else:
        mu[kcols] = place_observer_gain(lam_k, c_k, want_k, labels)
    return mu, np.array(want)


def _kalman_gain(lam: NDArray, c_star: NDArray, observed: list[Mode], unobservable: list[Mode],
                 n_sensors: int, options: ObserverOptions) -> NDArray:
    """μ of the steady-state Kalman observer on the observable observed modes."""
    if options.process_noise is None or options.noise_intensity is None:
        raise DesignError("method = 'kalman' needs process_noise and noise_intensity")
    mu = np.zeros((lam.shape[0], n_sensors))
    keep = [m for m in observed if m not in unobservable]
    kcols = _observed_columns(keep)
    if kcols:
        mu[kcols] = kalman_observer_gain(lam[np.ix_(kcols, kcols)], c_star[:, kcols],
                                         options.process_noise[np.ix_(kcols, kcols)],
                                         options.noise_intensity, [m.size for m in keep])
    return mu


def combined_eigenvalues(lam: NDArray, g: NDArray, g_applied: NDArray, mu: NDArray,
                         c_star: NDArray, observer: NDArray | None = None) -> NDArray[np.complex128]:
    """The 4N eigenvalues of Eq. (4.60)'s matrix (:func:`combined_system`) without forming it.

    G and G_a have non-zero columns only at the controlled modes C, so the plant states
    z_R of every other mode feed nothing back (their columns hold Λ only): their eigenvalues
    are Λ_RR's, and the rest are those of the (|C| + 2N) matrix over ``[z_C; ε]`` (ε couples
    to the residual modes through the observation spillover μ C_R* and the control spillover
    G_a, so it stays whole).  Same eigenvalues as the dense 4N problem at a quarter of the size.
    Where the forces realise the design exactly (G_a = G, no control spillover) that matrix is
    block upper triangular, ``[[Λ + G_a, G_a], [0, Λ − μC*]]`` (the separation principle): with
    ``observer``, the eigenvalues of Λ − μC* (:func:`_observer_eigenvalues`), nothing of size 2N
    is solved.
    """
    n2 = lam.shape[0]
    cols = [int(c) for c in np.flatnonzero(np.any(g != 0, axis=0) | np.any(g_applied != 0, axis=0))]
    rest = [c for c in range(n2) if c not in cols]
    residual = block_diagonal_eigenvalues(lam[np.ix_(rest, rest)]) if rest else np.array([], complex)
    if observer is not None and np.array_equal(g, g_applied):
        closed = linalg.eigvals((lam + g_applied)[np.ix_(cols, cols)]) if cols else np.array([], complex)
        return np.sort_complex(np.concatenate([closed, np.asarray(observer, complex), residual]))
    top = np.hstack([(lam + g_applied)[np.ix_(cols, cols)], g_applied[cols]])
    bottom = np.hstack([(g - g_applied)[:, cols], lam + g - g_applied - mu @ c_star])
    reduced = linalg.eigvals(np.vstack([top, bottom]))
    return np.sort_complex(np.concatenate([reduced, residual]))


def block_diagonal_eigenvalues(m: NDArray) -> NDArray[np.complex128]:
    """The eigenvalues of a block-diagonal matrix of 1 × 1 and 2 × 2 blocks (Λ of the real modal
    form, Eq. 4.6, or a part of it) block by block, in their order: a 796-state Λ_RR took a
    dense ``eigvals`` of 0.06 s for what its blocks give in a millisecond.  A matrix with any
    other coupling gets the dense ``eigvals``."""
    m = np.asarray(m, float)
    n = m.shape[0]
    coupled = (np.diag(m, 1) != 0) | (np.diag(m, -1) != 0)  # (n − 1,): i couples to i + 1
    starts, i = [], 0
    while i < n:
        starts.append(i)
        i += 2 if i < n - 1 and coupled[i] else 1
    sizes = np.diff(starts + [n])
    inside = np.zeros((n, n), bool)
    for a, k in zip(starts, sizes):
        inside[a:a + k, a:a + k] = True
    if np.any(m[~inside] != 0):
        return linalg.eigvals(m)
    out = np.empty(n, complex)
    for a, k in zip(starts, sizes):
        out[a:a + k] = m[a, a] if k == 1 else np.linalg.eigvals(m[a:a + 2, a:a + 2])
    return out


def _checked_combined(lam: NDArray, g: NDArray, g_applied: NDArray, mu: NDArray,
                      c_star: NDArray, observer: NDArray | None = None) -> NDArray:
    """Eq. (4.60)'s eigenvalues; an unstable combined system is refused."""
    comb_ev = combined_eigenvalues(lam, g, g_applied, mu, c_star, observer)
    scale = max(np.abs(comb_ev).max(), 1.0)
    unstable = comb_ev[comb_ev.real > 1e-9 * scale]
    if unstable.size:
        shown = ", ".join(f"{z.real:.4g}{z.imag:+.4g}i" for z in unstable[:4])
        raise DesignError(
            f"the combined plant–observer system (Eq. 4.60) is unstable: eigenvalues {shown}; "
            "choose other observer targets, sensors or control weights"
        )
    return comb_ev


def _observer_eigenvalues(basis: ModalBasis, mu: NDArray, c_star: NDArray) -> NDArray[np.complex128]:
    """Eigenvalues of Λ − μ C*, mode-matched: μ has rows only at the observed modes K, so the
    matrix is block triangular and every other mode keeps its open-loop eigenvalue."""
    rows = set(np.flatnonzero(np.any(mu != 0, axis=1)).tolist())
    cols = [c for m in basis.modes if any(r in rows for r in range(m.columns.start, m.columns.stop))
            for c in range(m.columns.start, m.columns.stop)]
    block = basis.lam[np.ix_(cols, cols)] - mu[cols] @ c_star[:, cols]
    return basis.with_block_eigenvalues(cols, block)


def design_observer(
    basis: ModalBasis,
    dof_names: tuple[str, ...],
    sensors: tuple[str, ...],
    observed: list[Mode],
    g: NDArray,
    g_applied: NDArray,
    *,
    targets: dict[int, complex] | None = None,
    options: ObserverOptions = ObserverOptions(),
) -> ObserverDesign:
    """Design the modal observer (Eqs. 4.53–4.60).

    Parameters
    ----------
    basis : ModalBasis
    dof_names : tuple of str
        the model's DOFs.
    sensors : tuple of str
        DOFs whose velocities are measured (Eq. 4.54).
    observed : list of Mode
        Modes whose estimates are corrected (μ rows non-zero).
    g : (2N, 2N)
        the modal control the observer assumes (Eq. 4.56's G z).
    g_applied : (2N, 2N)
        the modal control the plant receives (for Eq. 4.60).
    targets : dict mode index → eigenvalue (Im ≥ 0 for pairs), for ``method = "place"``.
        Modes not listed keep their open-loop eigenvalue as target.
    options : ObserverOptions

    Returns
    -------
    ObserverDesign
    """
    sensors = tuple(sensors)
    c = measurement_matrix(dof_names, sensors)
    c_star = basis.p[[dof_names.index(x) for x in sensors]]  # = C P: C selects velocity rows
    lam = basis.lam
    mu = np.zeros((lam.shape[0], len(sensors)))
    want: NDArray | None = None
    if options.method not in METHODS:
        raise DesignError(f"method = {options.method!r} is not allowed: use {', '.join(METHODS)}")
    if observed:
        scale = max(np.abs(c_star).max(), 1e-300)
        unobservable = [m for m in observed if np.abs(c_star[:, m.columns]).max() < 1e-9 * scale]
        if options.method == "place":
            mu, want = _placed_gain(lam, c_star, observed, targets or {}, unobservable, sensors, options)
        else:
            mu = _kalman_gain(lam, c_star, observed, unobservable, len(sensors), options)
    obs_ev = _observer_eigenvalues(basis, mu, c_star)
    comb_ev = _checked_combined(lam, g, g_applied, mu, c_star, obs_ev)
    return ObserverDesign(sensors, c, c_star, mu, tuple(observed), want, obs_ev, comb_ev, options.method)
