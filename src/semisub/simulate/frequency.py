r"""Steady-state statistics of a discrete closed loop, straight from its transfer functions.

A loop ``s(k+1) = A s + B u``, ``y = C s + D u`` driven by

* a sum of sampled sinusoids ``u(k) = Re(U_c e^{iω_c kT})`` (the truth sea's components, each a
  complex force vector U_c on the inputs) settles to ``y(k) = Re(Y_c e^{iω_c kT})`` with
  ``Y_c = H(e^{iω_c T}) U_c``, ``H(z) = C(zI − A)⁻¹B + D``; over a record that holds whole periods
  of every difference frequency the components are uncorrelated, so the output covariance is
  ``Σ_c Re(Y_c Y_cᴴ)/2``;
* discrete white noise of covariance Σ (the sensors' noise) adds ``C P Cᵀ + D Σ Dᵀ`` with
  ``P = A P Aᵀ + B Σ Bᵀ`` (the discrete Lyapunov equation).

Both are exact for a linear loop (no record length, no spectral-estimation error).  The
resolvent is evaluated through one complex Schur form ``A = U T Uᴴ``, so each frequency costs one
triangular solve.  A loop with marginal eigenvalues (|z| = 1: the position of an unmoored DOF,
which a velocity feedback cannot hold) has no stationary noise response in those directions;
the noise covariance is taken over the loop's stable invariant subspace (block-diagonalised by a
Sylvester equation), and the random walk in the marginal directions is the *drift*, reported on
its own by the caller.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..dynamics.lti import DiscreteSystem, LoopForm, loop_form


STREAM_BYTES = 64 * 2**20
"""The largest temporary a sum or a response of many sinusoids may hold at once [bytes]."""


def sinusoid_response(sys: DiscreteSystem, omega: NDArray, inputs: NDArray,
                      form: LoopForm | None = None) -> NDArray[np.complex128]:
    """``Y_c = H(e^{iω_c T}) U_c`` for each component (C, outputs).

    Parameters
    ----------
    sys : DiscreteSystem
    omega : (C,) [rad/s]
    inputs : (C, m) complex
        the input phasor of each component.
    form : LoopForm or None
        the Schur form of ``sys.a`` where the caller has it (:func:`loop_form`).

    Returns
    -------
    (C, p) complex
    """
    form = form or loop_form(sys.a)
    cu = form.outputs(sys.c) @ form.u
    inputs = np.asarray(inputs, complex)
    omega = np.asarray(omega, float)
    out = np.empty((omega.size, cu.shape[0]), complex)
    for a, _, x in _schur_phasors(sys, omega, inputs, form):
        out[a : a + x.shape[0]] = (cu @ x.T).T
    return out + inputs @ sys.d.T


def _schur_phasors(sys: DiscreteSystem, omega: NDArray, inputs: NDArray, form: LoopForm):
    """The state phasors ``(z_c I − T_c)⁻¹ Uᴴ D⁻¹ B U_c`` in the loop form's complex Schur coordinates,
    in blocks of at most :data:`STREAM_BYTES`: ``(first component, z of the block, phasors (block, n))``."""
    ub = form.u.conj().T @ form.inputs(sys.b)
    n = ub.shape[0]
    block = max(1, int(STREAM_BYTES // (16 * max(n, 1))))  # the state phasors held at once
    for a in range(0, omega.size, block):
        z = np.exp(1j * omega[a : a + block] * sys.dt)
        rhs = (ub @ inputs[a : a + block].T).T[:, :, None]  # (block, n, 1)
        yield a, z, form.resolve(z, rhs)[:, :, 0]


GRID_TOLERANCE = 0.02
"""The largest share by which a resonance's variance may depend on where a sum of sinusoids' components
fall (:func:`grid_resolution`) before a statistic is said to be unresolved."""


def grid_resolution(sys: DiscreteSystem, eigenvalues: NDArray, omega: NDArray, inputs: NDArray,
                    rows: NDArray, variance: NDArray) -> tuple[float, float, float, float] | None:
    r"""How well components at ``omega`` resolve the resonances of a discrete loop, for the
    statistics ``rows`` of its outputs.

    A resonance ``λ = −σ + iω_r`` (``λ = log(z)/T``) shapes a response spectrum like a Lorentzian of
    half-width σ; sampled by components spaced Δ near ω_r (a sum of sinusoids, each standing for its
    bin), Poisson's summation gives the sampled share of its variance as
    ``(1 − q²)/(1 − 2q cos θ + q²)`` with ``q = e^{−2πσ/Δ}`` and θ the components' offset from the peak:
    between ``tanh(πσ/Δ)`` and ``coth(πσ/Δ)`` of the exact one.  What that does to a statistic
    depends on how much of its variance the resonance carries: near the pole the response is
    ``C r (lᴴ B U)/(e^{iωT} − z)`` (right and left eigenvectors, ``lᴴr = 1``), so over an input
    spectral density ``S = |lᴴBU|²/(2Δ)`` (from the nearest components) its variance is
    ``|row C r|² S π/(σ T²)``.  The resonance's error ``coth(πσ/Δ) − 1`` times that share of the
    statistic's variance (at most 1), worst over the statistics and the in-band resonances, is
    returned with where it lies, or None when it is within :data:`GRID_TOLERANCE`.

    Parameters
    ----------
    sys : DiscreteSystem
        the loop (its outputs are what ``rows`` combine; fewer outputs than the
        rows' width are padded with zeros, the uncontrolled loop's absent forces).
    eigenvalues : (n,) complex
        of ``sys.a``.
    omega : (C,) [rad/s]
    inputs : (C, m) complex
        the components and their input phasors.
    rows : (R, p)
    variance : (R,)
        the statistics and their variance over the components.

    Returns
    -------
    (error, ω_r [rad/s], σ [1/s], Δ [rad/s]) or None
    """
    order = np.argsort(np.asarray(omega, float))
    w = np.asarray(omega, float)[order]
    u = np.asarray(inputs, complex)[order]
    if w.size < 2:
        return None
    z = np.asarray(eigenvalues, complex)
    keep = (np.abs(z) > 0) & (np.abs(z - 1.0) > 1e-12) & (z.imag > 0)
    z = z[keep]
    lam = np.log(z) / sys.dt
    sigma, wr = -lam.real, lam.imag
    inside = (sigma > 0) & (wr >= w[0]) & (wr <= w[-1])
    gap = np.interp(wr, 0.5 * (w[1:] + w[:-1]), np.diff(w))
    x = np.pi * np.where(inside, sigma, 0.0) / gap
    bound = np.where(inside & (x < 20), 1.0 / np.tanh(np.clip(x, 1e-300, 20)) - 1.0, 0.0)
    var = np.asarray(variance, float)
    best = None
    n = sys.a.shape[0]
    todo = np.flatnonzero(bound > GRID_TOLERANCE)
    if todo.size > 8:  # many: one dense eigensolve with both eigenvectors is cheaper than an LU each
        zz, left, right = linalg.eig(sys.a, left=True, right=True)
        pick = [int(np.argmin(np.abs(zz - z[k]))) for k in todo]
        vectors = {k: (right[:, j], left[:, j]) for k, j in zip(todo, pick)}
    else:
        vectors = {}
        for k in todo:  # inverse iteration on A − zI: the right and left eigenvectors of z
            lu = linalg.lu_factor(sys.a - z[k] * (1 + 1e-12) * np.eye(n), check_finite=False)
            r = l = np.ones(n, complex)
            for _ in range(2):
                r = linalg.lu_solve(lu, r / np.linalg.norm(r), check_finite=False)
                l = linalg.lu_solve(lu, l / np.linalg.norm(l), trans=2, check_finite=False)
            vectors[k] = (r, l)
    for k in todo:
        r, l = vectors[k]
        dot = np.vdot(l, r)
        if not np.isfinite(dot) or dot == 0:
            continue
        near = np.argsort(np.abs(w - wr[k]))[:2]
        dens = np.mean(np.abs(u[near] @ sys.b.T @ l.conj()) ** 2 / 2 / gap[k]) / abs(dot) ** 2
        cr = sys.c @ r
        cr = np.concatenate([cr, np.zeros(rows.shape[1] - cr.size)]) if cr.size < rows.shape[1] else cr
        resonant = np.abs(rows @ cr) ** 2 * dens * np.pi / (sigma[k] * sys.dt**2)
        share = np.where(var > 0, np.minimum(resonant / np.where(var > 0, var, 1.0), 1.0), 0.0)
        err = float(bound[k] * share.max()) if share.size else 0.0
        if err > GRID_TOLERANCE and (best is None or err > best[0]):
            best = (err, float(wr[k]), float(sigma[k]), float(gap[k]))
    return best


def resolving_spacing(sigma: float, tol: float = GRID_TOLERANCE) -> float:
    """The component spacing Δ [rad/s] at which a resonance of half-width σ is resolved to ``tol``
    (``coth(πσ/Δ) − 1 = tol``, :func:`grid_resolution`)."""
    return float(np.pi * sigma / np.arctanh(1.0 / (1.0 + tol)))


def periodic_state(sys: DiscreteSystem, omega: NDArray, inputs: NDArray, k: int = 0,
                   form: LoopForm | None = None) -> NDArray[np.float64]:
    """The state at step k of the steady periodic solution under the sinusoids (n,):
    ``Σ_c Re(S_c e^{iω_c kT})`` with ``S_c = (e^{iω_c T}I − A)⁻¹ B U_c``.  Started there, a
    simulation has no start-up transient (a lightly damped mode would otherwise take many
    times 1/(ζω) to settle).  A component of frequency 0 (a constant input) is its
    :func:`static_state` (a loop with an integrator has one only if the input leaves it alone).
    ``form``: the loop's :func:`loop_form` where the caller has it (the resolvent is solved on it)."""
    omega = np.asarray(omega, float)
    inputs = np.asarray(inputs, complex)
    const = omega == 0.0
    out = np.zeros(sys.a.shape[0])
    for c in np.flatnonzero(const):
        x = static_state(sys, np.real(inputs[c]))
        if x is None:
            raise ValueError("a constant input drives a marginal mode of the loop: it has no static state")
        out += x
    if not np.any(~const):
        return out
    omega, inputs = omega[~const], inputs[~const]
    form = form or loop_form(sys.a)
    acc = np.zeros(form.u.shape[0], complex)
    for _, z, x in _schur_phasors(sys, omega, inputs, form):
        acc += x.T @ z**k
    return out + form.scale * np.real(form.u @ acc)


STATIC_RESIDUAL = 1e-8

STABLE_STEP = 1e-10
"""A loop whose slowest mode decays by less than this per step (|z| ≥ 1 − 1e-10, a time constant of
more than 1e10 steps) is taken as marginal by :func:`static_state`: an integrator's eigenvalue 1 is
computed within about 1e-15 of it, the slowest stable loop semisub designs decays many orders faster."""
"""The largest residual ``|(I − A) s − B u|`` relative to ``|B u|`` a static state may leave."""


def static_state(sys: DiscreteSystem, u: NDArray, pinned=()) -> NDArray[np.float64] | None:
    """The steady state under a constant input ``u`` (n,): ``s = A s + B u``.

    A loop without integrators has one, ``(I − A)⁻¹ B u``.  Where it has them (an unmoored DOF, whose
    position integrates its velocity), ``I − A`` is singular.  A steady state then exists only if
    ``B u`` leaves the integrators alone (a load on the DOFs with restoring), and it is defined up
    to the integrators' directions (the whole loop shifted along the free DOF).  The states
    ``pinned`` (the free DOFs' positions) are then held at zero, as :func:`semisub.loads._static`
    holds them: ``[I − A; E_pinned] s = [B u; 0]`` by least squares, a full-rank system whatever
    other slow modes the loop has.  Without pins, the minimum-norm solution (integrators cut at 1e-12
    of the largest singular value).  An asymptotically stable loop (every eigenvalue inside the unit
    circle) always has its one steady state, however slow its slowest mode and however
    ill-conditioned ``I − A`` is for that: where the cut integrators leave a residual, it is solved
    for directly.  None: no state leaves a residual below :data:`STATIC_RESIDUAL` of ``|B u|`` (the
    input drives an integrator)."""
    a = np.asarray(sys.a, float)
    n = a.shape[0]
    bu = np.asarray(sys.b, float) @ np.asarray(u, float)
    m = np.eye(n) - a
    try:
        if np.linalg.cond(m) < 1e12:
            return np.linalg.solve(m, bu)
    except np.linalg.LinAlgError:
        pass
    x = _static_lstsq(m, bu, list(pinned))
    if x is None and np.max(np.abs(linalg.eigvals(a)), initial=0.0) < 1.0 - STABLE_STEP:
        try:
            x = np.linalg.solve(m, bu)
        except np.linalg.LinAlgError:
            return None
        # a backward-stable solve's residual is of order ε |I − A| |s|: judged against that, not |B u|
        scale = float(np.linalg.norm(m, 2) * np.linalg.norm(x)) + float(np.linalg.norm(bu))
        if not np.all(np.isfinite(x)) or np.linalg.norm(m @ x - bu) > STATIC_RESIDUAL * max(scale, np.finfo(float).tiny):
            return None
    return x


def _static_lstsq(m: NDArray, bu: NDArray, pinned: list[int]) -> NDArray[np.float64] | None:
    n = m.shape[0]
    if pinned:
        e = np.zeros((len(pinned), n))
        e[np.arange(len(pinned)), pinned] = 1.0
        scale = float(np.linalg.norm(m, 2))
        x = np.linalg.lstsq(np.vstack([m, scale * e]), np.concatenate([bu, np.zeros(len(pinned))]), rcond=None)[0]
    else:
        x = np.linalg.lstsq(m, bu, rcond=1e-12)[0]
    if np.linalg.norm(m @ x - bu) > STATIC_RESIDUAL * max(float(np.linalg.norm(bu)), np.finfo(float).tiny):
        return None
    return x


def sinusoid_covariance(response: NDArray) -> NDArray[np.float64]:
    """``Σ_c Re(Y_c Y_cᴴ)/2`` (p, p) from :func:`sinusoid_response`."""
    y = np.asarray(response)
    return 0.5 * np.real(y.T @ y.conj())


def noise_covariance(sys: DiscreteSystem, input_cov: NDArray, tol: float = 1e-9,
                     form: LoopForm | None = None) -> NDArray[np.float64]:
    """Stationary output covariance under white input noise, over the stable subspace (p, p).

    Parameters
    ----------
    sys : DiscreteSystem
    input_cov : (m, m)
        per-sample input covariance Σ.
    tol : float
        eigenvalues with ``|z| > 1 − tol`` count as marginal (left out).
    form : LoopForm or None
        the Schur form of ``sys.a`` where the caller has it (:func:`loop_form`, of the same ``tol``).
    """
    a, b, c, d = sys.a, sys.b, sys.c, sys.d
    sig = np.asarray(input_cov, float)
    if form is None or form.tol != tol:
        form = loop_form(a, tol)
    t, z, k = form.t, form.z, form.stable
    zb, cz = z.T @ form.inputs(b), form.outputs(c) @ z
    if k < a.shape[0]:
        x = linalg.solve_sylvester(t[:k, :k], -t[k:, k:], -t[:k, k:])
        b1 = zb[:k] - x @ zb[k:]
    else:
        b1 = zb
    q = b1 @ sig @ b1.T
    p = schur_stein(t[:k, :k], 0.5 * (q + q.T)) if k else np.zeros((0, 0))
    c1 = cz[:, :k]
    out = c1 @ p @ c1.T + d @ sig @ d.T
    return 0.5 * (out + out.T)


def schur_stein(t: NDArray, q: NDArray) -> NDArray[np.float64]:
    """P of ``P = T P Tᵀ + Q`` (the discrete Lyapunov, or Stein, equation) for ``T`` already in real
    Schur form with every eigenvalue inside the unit circle.

    The bilinear map ``A_c = (T + I)⁻¹(T − I)`` turns it into ``A_c P + P A_cᵀ = −2 (T + I)⁻¹ Q (T + I)⁻ᵀ``
    (what :func:`scipy.linalg.solve_discrete_lyapunov` does for n > 10).  A_c is a rational
    function of T, so it is quasi-triangular with T's 2 × 2 blocks (entries below them are rounding
    and are set to zero), and that continuous equation is solved on it directly, with no second
    Schur decomposition, by :func:`triangular_lyapunov`."""
    x = triangular_lyapunov(*bilinear_stein(t, q))
    return 0.5 * (x + x.T)


def bilinear_stein(t: NDArray, q: NDArray) -> tuple[NDArray, NDArray]:
    """``(A_c, C)`` of the continuous equation ``A_c P + P A_cᵀ = C`` that has the solution of
    ``P = T P Tᵀ + Q`` (:func:`schur_stein`), A_c quasi-triangular with T's 2 × 2 blocks."""
    n = t.shape[0]
    eye = np.eye(n)
    tpi = linalg.inv(t + eye)
    ac = tpi @ (t - eye)
    ac[np.tril_indices(n, -2)] = 0.0
    sub = np.diag(t, -1) == 0.0
    ac[np.arange(1, n)[sub], np.arange(n - 1)[sub]] = 0.0
    return ac, -2.0 * tpi @ q @ tpi.T


_LEAF = 64          # the order below which LAPACK's unblocked dtrsyl is faster than splitting


def _boundary(a: NDArray, k: int) -> int:
    """``k``, or ``k + 1`` where a 2 × 2 block of the quasi-triangular ``a`` straddles it."""
    return k + 1 if a[k, k - 1] != 0.0 else k


def _dtrsyl(a: NDArray, b: NDArray, c: NDArray) -> NDArray:
    x, scale, info = linalg.lapack.dtrsyl(a, b, c, trana="N", tranb="T", isgn=1)
    if info < 0:
        raise ValueError(f"dtrsyl: argument {-info} is illegal")
    return x / scale


def triangular_sylvester(a: NDArray, b: NDArray, c: NDArray) -> NDArray[np.float64]:
    """X of ``A X + X Bᵀ = C`` for upper quasi-triangular A and B (real Schur forms).

    The recursive blocked Bartels–Stewart method (Jonsson & Kågström's RECSY): split the larger of
    A and B between its diagonal blocks, solve the trailing block's equation, move its coupling to
    the right-hand side by one matrix product, and solve the leading block's; LAPACK's ``dtrsyl``
    solves the pieces below order 64.  The arithmetic is that of ``dtrsyl`` on the whole, but in
    level-3 products (about 7× faster at order 500)."""
    m, n = c.shape
    if m <= _LEAF and n <= _LEAF:
        return _dtrsyl(a, b, c)
    if m >= n:
        k = _boundary(a, m // 2)
        x2 = triangular_sylvester(a[k:, k:], b, c[k:])
        x1 = triangular_sylvester(a[:k, :k], b, c[:k] - a[:k, k:] @ x2)
        return np.vstack([x1, x2])
    k = _boundary(b, n // 2)
    x2 = triangular_sylvester(a, b[k:, k:], c[:, k:])
    x1 = triangular_sylvester(a, b[:k, :k], c[:, :k] - x2 @ b[:k, k:].T)
    return np.hstack([x1, x2])


def triangular_lyapunov(a: NDArray, c: NDArray) -> NDArray[np.float64]:
    """X of ``A X + X Aᵀ = C`` (C symmetric) for upper quasi-triangular A, by the recursion of
    :func:`triangular_sylvester` on ``A = [A₁₁ A₁₂; 0 A₂₂]``: ``A₂₂X₂₂ + X₂₂A₂₂ᵀ = C₂₂``, then
    ``A₁₁X₁₂ + X₁₂A₂₂ᵀ = C₁₂ − A₁₂X₂₂``, then ``A₁₁X₁₁ + X₁₁A₁₁ᵀ = C₁₁ − A₁₂X₁₂ᵀ − X₁₂A₁₂ᵀ``.
    Each diagonal block is made exactly symmetric before it is used: the (1, 2) and (2, 1) blocks'
    equations are each other's transpose only for a symmetric X₂₂, and on an ill-conditioned loop
    (926 states, ``|z|`` to 1 − 4.5e-5) the rounding asymmetry of an unsymmetrised X₂₂ left a
    residual 1e4 times that of ``dtrsyl`` on the whole."""
    n = c.shape[0]
    if n <= _LEAF:
        x = _dtrsyl(a, a, c)
        return 0.5 * (x + x.T)
    k = _boundary(a, n // 2)
    x22 = triangular_lyapunov(a[k:, k:], c[k:, k:])  # symmetric, as X₁₂'s equation and its transpose's
    x12 = triangular_sylvester(a[:k, :k], a[k:, k:], c[:k, k:] - a[:k, k:] @ x22)
    r = a[:k, k:] @ x12.T
    x11 = triangular_lyapunov(a[:k, :k], c[:k, :k] - r - r.T)
    return np.block([[x11, x12], [x12.T, x22]])


def mean_abs_product(cov: NDArray, i: NDArray, j: NDArray) -> NDArray[np.float64]:
    """``E|y_i y_j|`` for zero-mean jointly Gaussian signals of covariance ``cov``:
    ``(2σ_iσ_j/π)(√(1 − ρ²) + ρ arcsin ρ)`` (the mean absolute power of force i on velocity j)."""
    var = np.maximum(np.diag(cov), 0.0)
    si, sj = np.sqrt(var[i]), np.sqrt(var[j])
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = np.where(si * sj > 0, cov[i, j] / (si * sj), 0.0)
    rho = np.clip(rho, -1.0, 1.0)
    return 2 * si * sj / np.pi * (np.sqrt(1 - rho**2) + rho * np.arcsin(rho))


def record_rms_spread(amplitude: NDArray, omega: NDArray, duration: float,
                      variance: float | None = None) -> float:
    """Relative standard deviation of the RMS of a record of ``duration`` T of a sum of sinusoids
    ``x(t) = Σ_i c_i cos(ω_i t + θ_i)`` with independent uniform phases, about the exact RMS.

    The record's mean square ``σ̂² = (1/T)∫ x² dt`` has the mean ``σ² = Σ c_i²/2`` and, since
    every product of two components is a sinusoid of the sum or difference frequency with an
    independent uniform phase, the variance

        Var σ̂² = Σ_i c_i⁴/8 · sinc²(ω_i T) + Σ_{i<j} c_i² c_j²/2 · [sinc²((ω_i − ω_j) T/2) + sinc²((ω_i + ω_j) T/2)]

    (sinc x = sin x / x): the beating of components closer than 2π/T is not averaged out by the
    record.  To first order the RMS spreads by ``½ √(Var σ̂²) / σ²``; ``variance`` replaces σ²
    in the denominator when the record also holds other, uncorrelated signals (sensor noise).

    Parameters
    ----------
    amplitude : (C,)
        |c_i|
    omega : (C,) [rad/s]
    duration : T [s]
    variance : float or None

    Returns
    -------
    float
        the relative standard deviation of the record's RMS (0 for a record of infinite length).
    """
    c2 = np.abs(np.asarray(amplitude, float)) ** 2
    w = np.asarray(omega, float)
    s2 = 0.5 * float(np.sum(c2)) if variance is None else float(variance)
    if s2 <= 0:
        return 0.0

    def sinc2(x: NDArray) -> NDArray:
        return np.sinc(x / np.pi) ** 2

    var = float(np.sum(c2**2 / 8 * sinc2(w * duration)))
    cross = np.outer(c2, c2) / 2 * (sinc2(np.subtract.outer(w, w) * duration / 2)
                                     + sinc2(np.add.outer(w, w) * duration / 2))
    var += float(np.sum(np.triu(cross, 1)))
    return 0.5 * np.sqrt(var) / s2
