r"""The truth plant: platform and beam under an irregular sea, hydrodynamics varying with ω.

Cummins' equation for the rigid DOFs (Cummins 1962; Ogilvie 1964), with the beam coupled as
in Eq. (2.37):

.. math::
   (M^* + M_\infty)\ddot u + \int_0^t K(t-\tau)\,\dot u(\tau)\,d\tau + K^* u = F_{exc}(t) + F_c(t)

* radiation kernel ``K(t) = (2/π) ∫₀^∞ C_a(ω) cos(ωt) dω`` from the damping curve on the
  hydrodynamic grid (beyond its upper end C_a is taken as zero: the truncation is reported by
  the kernel's fit quality);
* ``M_∞`` from the added mass at high frequency by Ogilvie's relation
  ``M_∞ = M_a(ω) + (1/ω) ∫₀^∞ K(t) sin(ωt) dt``, averaged over the upper half of the grid;
* the convolution replaced by a low-order state space ``ξ̇ = A_r ξ + B_r u̇``,
  ``F_rad = −C_r ξ``, fitted element by element to the sampled kernel as WEC-Sim's state-space
  radiation option does: poles from the eigensystem realisation algorithm (Hankel SVD,
  Kung 1978), any on or outside the unit circle reflected inside, residues by linear least
  squares — stable by construction.  Its quality is reported as R² of the kernel and of
  ``C_a(ω)`` reconstructed from it, ``Re C_r(iωI − A_r)⁻¹B_r``.

The plant's first-order state is ``[u̇; u; ξ]`` in physical coordinates (no Cholesky
transform: this model is independent of the design model of Eqs. 2.39–2.45).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import integrate, linalg

from ..errors import ModelError
from ..hydro.coefficients import Hydrodynamics
from ..structure.beam import BeamModel
from ..structure.platform import Platform


def _trap_weights(x: NDArray) -> NDArray:
    """Trapezoid-rule weights on the grid x."""
    wts = np.zeros_like(x)
    d = np.diff(x)
    wts[:-1] += d / 2
    wts[1:] += d / 2
    return wts


def _r2(y: NDArray, yhat: NDArray) -> float:
    ss_res = float(np.sum((y - yhat) ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    return 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0


@dataclass(frozen=True)
class RadiationModel:
    """Radiation memory of the kept rigid DOFs: kernel, M_∞ and its state-space fit."""

    omega: NDArray[np.float64]
    damping: NDArray[np.float64]          # (F, nr, nr) C_a(ω) on the grid
    added_mass: NDArray[np.float64]       # (F, nr, nr)
    t: NDArray[np.float64]
    kernel: NDArray[np.float64]           # (T, nr, nr)
    m_inf: NDArray[np.float64]            # (nr, nr)
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    r2_kernel: float
    r2_damping: float
    r2_added_mass: float = float("nan")
    m_inf_ogilvie: NDArray[np.float64] | None = None
    pairs: tuple = ()
    """Each fitted kernel element as ``(i, j, A_ij, B_ij, C_ij)`` (SISO, u̇_j → its share of F_i)."""

    @property
    def order(self) -> int:
        """Number of radiation states."""
        return self.a.shape[0]

    def fitted_kernel(self, t: NDArray) -> NDArray:
        """``C_r e^{A_r t} B_r`` (T, nr, nr)."""
        w, v = linalg.eig(self.a)
        vinv = linalg.inv(v)
        cv, vb = self.c @ v, vinv @ self.b
        return np.real(np.einsum("ik,tk,kj->tij", cv, np.exp(np.outer(t, w)), vb))

    def fitted_impedance(self, omega: NDArray) -> NDArray:
        """``K̂(ω) = C_r (iωI − A_r)⁻¹ B_r`` (F, nr, nr): Re K̂ is the damping, Im K̂/ω the added
        mass minus M_∞ (Ogilvie: ``A(ω) = M_∞ + Im K̂(ω)/ω``)."""
        n = self.order
        return np.array([self.c @ linalg.solve(1j * w * np.eye(n) - self.a, self.b) for w in omega])


def _era(markov: NDArray, order: int) -> tuple[NDArray, NDArray, NDArray]:
    """Eigensystem realisation: ``markov[k] ≈ C A^k B`` (k = 0..), MIMO, order ``order``."""
    nk, p, m = markov.shape
    rows = (nk - 1) // 2
    ij = np.add.outer(np.arange(rows), np.arange(rows))  # block (i, j) of the Hankel matrix is markov[i + j]
    h0 = markov[ij].transpose(0, 2, 1, 3).reshape(rows * p, rows * m)
    h1 = markov[ij + 1].transpose(0, 2, 1, 3).reshape(rows * p, rows * m)
    u, s, vt = linalg.svd(h0)
    r = min(order, int(np.sum(s > s[0] * 1e-12)))
    if r < 1:
        raise ModelError("radiation kernel is zero: no radiation damping in the data")
    sr = np.sqrt(s[:r])
    ur, vr = u[:, :r], vt[:r].T
    a = (ur.T @ h1 @ vr) / np.outer(sr, sr)
    b = (sr[:, None] * vr.T)[:, :m]
    c = (ur * sr[None, :])[:p, :]
    return a, b, c


def _fit_siso(kern: NDArray, t: NDArray, dt: float, order: int) -> tuple[NDArray, NDArray, NDArray]:
    """One kernel element: ERA poles, unstable ones reflected inside, residues by least squares.

    Returns a real realisation (A, b, c) of ``Σ r_j e^{p_j t}`` (complex pairs as 2×2 blocks).
    """
    ad, _, _ = _era(kern[1:, None, None] * dt, order)
    z = linalg.eigvals(ad)
    z = np.where(np.abs(z) >= 0.9995, z / np.abs(z) * 0.9995, z)
    p = np.log(z.astype(complex)) / dt
    # keep one of each conjugate pair (Im ≥ 0), fit real and complex residues jointly
    reps = []
    for pj in p:
        if pj.imag < -1e-12:
            continue
        if any(abs(pj - q) < 1e-9 * max(1.0, abs(pj)) for q in reps):
            continue
        reps.append(pj)
    cols = []
    for pj in reps:
        e = np.exp(pj * t)
        if abs(pj.imag) <= 1e-12:
            cols.append(e.real)
        else:
            cols.extend([2 * e.real, -2 * e.imag])  # 2Re(r e^{pt}) = 2 Re r·Re e − 2 Im r·Im e
    mat = np.column_stack(cols)
    # Passivity at ω → 0: the radiation damping vanishes for long waves, so the fitted kernel
    # must integrate to zero, ∫K dt = Σ −r/p = 0 (without this the unmoored surge drifts away).
    dc = []
    for pj in reps:
        if abs(pj.imag) <= 1e-12:
            dc.append(-1.0 / pj.real)
        else:
            q = 1.0 / pj
            dc.extend([-2 * q.real, 2 * q.imag])
    weight = 1e3 * np.sqrt(len(t)) / dt
    mat = np.vstack([mat, weight * np.array(dc)[None, :] / max(np.abs(dc).max(), 1e-300)])
    rhs = np.concatenate([kern, [0.0]])
    coef, *_ = linalg.lstsq(mat, rhs)
    blocks_a, blocks_b, blocks_c = [], [], []
    k = 0
    for pj in reps:
        if abs(pj.imag) <= 1e-12:
            blocks_a.append(np.array([[pj.real]]))
            blocks_b.append(np.array([[1.0]]))
            blocks_c.append(np.array([[coef[k]]]))
            k += 1
        else:
            s_, w_ = pj.real, pj.imag
            blocks_a.append(np.array([[s_, -w_], [w_, s_]]))
            blocks_b.append(np.array([[1.0], [0.0]]))
            blocks_c.append(np.array([[2 * coef[k], -2 * coef[k + 1]]]))
            k += 2
    return linalg.block_diag(*blocks_a), np.vstack(blocks_b), np.hstack(blocks_c)


def radiation_model(hydro: Hydrodynamics, idx: list[int], *, dt: float = 0.25, t_max: float = 150.0,
                    order: int = 8) -> RadiationModel:
    """Kernel, M_∞ and the ERA state-space fit for the rigid DOFs ``idx`` of ``hydro``."""
    lo, hi = hydro.frequency_range
    grid = getattr(hydro, "omega", None)
    if grid is None:
        grid = np.linspace(lo, hi, 200)
    grid = np.asarray(grid, float)
    # Start the integral at 0 with C(0) = 0 (radiation damping vanishes for long waves), and
    # continue past the grid with the ω⁻³ tail of a surface-piercing body up to 4 ω_max, so
    # the kernel does not ring at the truncation frequency.
    sel = np.ix_(idx, idx)
    damp = np.array([np.asarray(hydro.radiation_damping(x))[sel] for x in grid])
    amass = np.array([np.asarray(hydro.added_mass(x))[sel] for x in grid])
    # The cosine transform is taken on a fine grid (Δω ≪ 2π/t_max): on the coarse BEM grid
    # itself the kernel would repeat with period 2π/Δω (126 s for Δω = 0.05 rad/s).
    tail_w = np.linspace(grid[-1], 4.0 * grid[-1], 400)[1:]
    tail = damp[-1][None] * ((grid[-1] / tail_w) ** 3)[:, None, None] * np.cos(
        0.5 * np.pi * (tail_w - grid[-1]) / (3.0 * grid[-1]))[:, None, None] ** 2
    coarse_w = np.concatenate([[0.0], grid, tail_w])
    coarse_d = np.concatenate([np.zeros((1,) + damp.shape[1:]), damp, tail])
    dw = min(0.2 * np.pi / t_max, float(np.min(np.diff(grid))) / 4 if grid.size > 1 else 0.01)
    w = np.arange(0.0, coarse_w[-1] + 0.5 * dw, dw)
    dfull = np.stack([[np.interp(w, coarse_w, coarse_d[:, i, j]) for j in range(len(idx))]
                      for i in range(len(idx))]).transpose(2, 0, 1)
    t = np.arange(0.0, t_max + 0.5 * dt, dt)
    kern = (2.0 / np.pi) * np.einsum("tw,wij->tij", np.cos(np.outer(t, w)) * _trap_weights(w)[None, :], dfull)
    # Ogilvie: M∞ = M_a(ω) + (1/ω) ∫ K(t) sin ωt dt over the upper half of the grid (a check).
    upper = grid[grid.size // 2:]
    est = []
    for x in upper:
        s = integrate.trapezoid(kern * np.sin(x * t)[:, None, None], t, axis=0)
        est.append(np.asarray(hydro.added_mass(x))[sel] + s / x)
    ogilvie = np.mean(est, axis=0)
    m_inf = 0.5 * (ogilvie + ogilvie.T)
    nr = len(idx)
    blocks_a, blocks_b, blocks_c, pairs = [], [], [], []
    scale = np.abs(kern).max()
    for i in range(nr):
        for j in range(nr):
            kij = kern[:, i, j]
            if np.abs(kij).max() <= 1e-9 * scale:
                continue
            a_, b_, c_ = _fit_siso(kij, t, dt, order)
            pairs.append((i, j, a_, b_, c_))
            bb = np.zeros((a_.shape[0], nr))
            bb[:, j] = b_[:, 0]
            cc = np.zeros((nr, a_.shape[0]))
            cc[i] = c_[0]
            blocks_a.append(a_)
            blocks_b.append(bb)
            blocks_c.append(cc)
    if not blocks_a:
        raise ModelError("radiation kernel is zero: no radiation damping in the data")
    ac = linalg.block_diag(*blocks_a)
    bc = np.vstack(blocks_b)
    cd = np.hstack(blocks_c)
    model = RadiationModel(grid, damp, amass, t, kern, m_inf, ac, bc, cd, 0.0, 0.0)
    kfit = model.fitted_kernel(t)
    zfit = model.fitted_impedance(grid)
    # M∞ consistent with the fitted memory: least squares of A(ω) = M∞ + Im K̂_fit(ω)/ω over
    # the grid (the Ogilvie average above uses the raw kernel and serves as the check).
    m_inf_ls = np.mean(amass - zfit.imag / grid[:, None, None], axis=0)
    m_inf = 0.5 * (m_inf_ls + m_inf_ls.T)
    r2k = _r2(kern.ravel(), kfit.ravel())
    r2c = _r2(damp.ravel(), zfit.real.ravel())
    if np.any(linalg.eigvals(ac).real >= 0):
        raise ModelError(
            f"order = {order} of the state-space radiation fit is not allowed: the fit is unstable; lower it"
        )
    r2a = _r2(amass.ravel(), (m_inf[None] + zfit.imag / grid[:, None, None]).ravel())
    return RadiationModel(grid, damp, amass, t, kern, m_inf, ac, bc, cd, r2k, r2c, r2a, ogilvie, tuple(pairs))


@dataclass(frozen=True)
class TruthPlant:
    """``ẋ = A x + B f``, ``x = [u̇; u; ξ]``; f = physical forces on the N DOFs."""

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    structural_mass: NDArray[np.float64]
    radiation: RadiationModel
    dof_names: tuple[str, ...]
    n_rigid: int

    @property
    def n_dof(self) -> int:
        return len(self.dof_names)

    def frequency_response(self, omega: float) -> NDArray[np.complex128]:
        """Displacement per unit force at ω from the state space (N × N)."""
        n = self.n_dof
        x = linalg.solve(1j * omega * np.eye(self.a.shape[0]) - self.a, self.b)
        return x[n : 2 * n]

    def exact_frequency_response(self, hydro: Hydrodynamics, idx: list[int], omega: float) -> NDArray:
        """``[−ω²(M* + M_a(ω)) + iωC_a(ω) + K]⁻¹`` straight from the coefficients at ω."""
        nr = self.n_rigid
        m = self.structural_mass.copy()
        c = np.zeros_like(m)
        sel = np.ix_(idx, idx)
        m[:nr, :nr] += np.asarray(hydro.added_mass(omega))[sel]
        c[:nr, :nr] = np.asarray(hydro.radiation_damping(omega))[sel]
        if hydro.viscous_damping is not None:
            c[:nr, :nr] += np.asarray(hydro.viscous_damping, float)[sel]
        return linalg.inv(-omega**2 * m + 1j * omega * c + self.stiffness)


def build_truth_plant(platform: Platform, beam: BeamModel, hydro: Hydrodynamics, *, order: int = 16,
                      dt: float = 0.25, t_max: float = 150.0) -> TruthPlant:
    """Assemble the Cummins-equation plant of the module docstring.

    The radiation fit's order is lowered from ``order`` until the coupled plant is stable
    (a least-squares fit is not passive by construction).

    Parameters
    ----------
    platform : Platform
    beam : BeamModel
    hydro : Hydrodynamics
        the frequency-domain data the radiation memory is fitted to.
    order : int
        largest state-space order of each radiation fit.
    dt, t_max : float [s]
        kernel sampling interval and length.

    Returns
    -------
    TruthPlant
    """
    hydro.available(platform.dofs)
    idx = platform.indices
    for trial in range(order, 0, -1):
        rad = radiation_model(hydro, idx, dt=dt, t_max=t_max, order=trial)
        plant = _assemble(platform, beam, hydro, rad)
        if np.max(linalg.eigvals(plant.a).real) <= 1e-9:
            return plant
    raise ModelError(
        f"no stable state-space radiation fit of order ≤ {order}: check the damping data"
    )


def _assemble(platform: Platform, beam: BeamModel, hydro: Hydrodynamics, rad: RadiationModel) -> TruthPlant:
    from ..dynamics.eom import coupled_mass_matrix, external_damping, restoring_matrix

    idx = platform.indices
    nr = len(idx)
    ms = coupled_mass_matrix(platform, beam)
    n = ms.shape[0]
    mass = ms.copy()
    mass[:nr, :nr] += rad.m_inf
    stiff = restoring_matrix(platform, beam, np.asarray(hydro.hydrostatic_stiffness))
    r = rad.order
    minv = linalg.inv(mass)
    a = np.zeros((2 * n + r, 2 * n + r))
    # ü = M⁻¹(−K u − S C_r ξ + f), u̇ = u̇, ξ̇ = A_r ξ + B_r u̇_rigid
    sel_r = np.zeros((n, nr))
    sel_r[:nr, :nr] = np.eye(nr)
    a[:n, n : 2 * n] = -minv @ stiff
    a[:n, 2 * n :] = -minv @ sel_r @ rad.c
    c_other = np.zeros((n, n))
    if beam.damping is not None:  # structural damping of the tower/beam (superstructure.damping_ratio)
        c_other[nr:, nr:] = beam.damping
    if hydro.viscous_damping is not None:  # the members' linearised drag, constant in ω (no memory)
        c_other[:nr, :nr] = np.asarray(hydro.viscous_damping, float)[np.ix_(idx, idx)]
    c_other += external_damping(platform, beam)  # a rotor's aerodynamic damping
    if np.any(c_other):
        a[:n, :n] = -minv @ c_other
    a[n : 2 * n, :n] = np.eye(n)
    a[2 * n :, :nr] = rad.b
    a[2 * n :, 2 * n :] = rad.a
    b = np.zeros((2 * n + r, n))
    b[:n] = minv
    return TruthPlant(a, b, mass, stiff, ms, rad, tuple(platform.dofs) + beam.dof_names, nr)


def wave_forces(hydro: Hydrodynamics, idx: list[int], n_dof: int, frequencies: NDArray,
                amplitudes: NDArray, phases: NDArray, t: NDArray) -> NDArray[np.float64]:
    """Excitation of a long-crested sea on the rigid DOFs (N × K) [N, N·m], Eq. (3.15) per component.

    Parameters
    ----------
    hydro : Hydrodynamics
    idx : list of int
        rigid-DOF indices (0..5) of the model.
    n_dof : int
        the model's DOF count N.
    frequencies, amplitudes, phases : (C,)
        sea components [rad/s], [m], [rad].
    t : (K,) [s]

    Returns
    -------
    (N, K) [N, N·m]
    """
    out = np.zeros((n_dof, t.size))
    for w, a, p in zip(frequencies, amplitudes, phases):
        x = np.asarray(hydro.excitation(w))[idx]
        out[: len(idx)] += (np.abs(x)[:, None] * a) * np.sin(w * t[None, :] + np.angle(x)[:, None] + p)
    return out


def simulate_convolution(plant: TruthPlant, forces: NDArray, dt: float) -> tuple[NDArray, NDArray]:
    """The uncontrolled truth plant with the radiation memory as a convolution (no state space).

    Newmark average-acceleration steps of
    ``(M* + M_∞) ü + Σ_j K(t − t_j) u̇_j Δt + K u = f`` with the kernel sampled at the step; the
    current velocity's share of the integral (trapezoid weight ½) is solved implicitly.  It
    serves to check the state-space fit of :func:`build_truth_plant`.  Returns displacement and
    velocity (N × K).

    Parameters
    ----------
    plant : TruthPlant
    forces : (N, K) [N, N·m]
    dt : float [s]

    Returns
    -------
    (displacement (N, K), velocity (N, K))
    """
    rad = plant.radiation
    n, nr = plant.n_dof, plant.n_rigid
    steps = forces.shape[1]
    tk = np.arange(0.0, rad.t[-1] + 0.5 * dt, dt)
    kern = np.stack([[np.interp(tk, rad.t, rad.kernel[:, i, j]) for j in range(nr)] for i in range(nr)]).transpose(2, 0, 1)
    m, kmat = plant.mass, plant.stiffness
    u = np.zeros((n, steps))
    v = np.zeros((n, steps))
    a_prev = linalg.solve(m, forces[:, 0])
    hist = np.zeros((kern.shape[0], nr))  # past rigid velocities, newest first
    k0 = np.zeros((n, n))
    k0[:nr, :nr] = 0.5 * dt * kern[0]
    # effective matrix of the implicit Newmark step (β = 1/4, γ = 1/2)
    lhs = m + 0.5 * dt * k0 + 0.25 * dt**2 * kmat
    lu = linalg.lu_factor(lhs)
    for k in range(1, steps):
        hist = np.roll(hist, 1, axis=0)
        hist[0] = v[:nr, k - 1]
        # past part of the convolution, Δt Σ_{j≥1} K(jΔt) u̇_{k−j} (the kernel is ~0 at t_max)
        conv = np.zeros(n)
        conv[:nr] = dt * np.einsum("tij,tj->i", kern[1:], hist[:-1])
        u_pred = u[:, k - 1] + dt * v[:, k - 1] + 0.25 * dt**2 * a_prev
        v_pred = v[:, k - 1] + 0.5 * dt * a_prev
        # (M + ½Δt·k0 + ¼Δt²K) a = f − K u_pred − (past convolution) − k0 v_pred
        a = linalg.lu_solve(lu, forces[:, k] - kmat @ u_pred - conv - k0 @ v_pred)
        u[:, k] = u_pred + 0.25 * dt**2 * a
        v[:, k] = v_pred + 0.5 * dt * a
        a_prev = a
    return u, v
