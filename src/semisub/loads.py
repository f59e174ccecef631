r"""Loads beyond the first-order wave force (issue 25, the dissertation's future work): wave drift.

**Mean drift.** At each frequency of the BEM grid the coupled model's motion per unit wave
amplitude, ``x(ω) = [K − ω²M(ω) + iωC(ω)]⁻¹ X(ω)`` (the platform and the superstructure together),
gives the far-field mean drift coefficient ``D(ω)`` [N/m²] of :mod:`semisub.hydro.drift` (the
motion in Capytaine's convention is ``conj(x)``, :mod:`semisub.hydro.tabulated_io`).  In a sea of
components ``a_c`` at ``ω_c`` the mean force is ``F̄ = Σ_c D(ω_c) a_c²`` (D interpolated linearly
between the BEM frequencies), and a moored platform's mean offset is the static solution of the
coupled stiffness (mooring, hydrostatics, the superstructure and its weight), ``x̄ = K⁻¹ F̄``.

**Slow drift** (Newman's approximation, 1974). The pairs of components beat at their difference
frequencies: ``F(t) = Σ_i Σ_j a_i a_j T_ij cos((ω_i − ω_j)t + φ_i − φ_j)`` with
``T_ij = D((ω_i + ω_j)/2)``; the part that varies in time has the variance
``σ² = 2 Σ_{i<j} a_i² a_j² T_ij²`` and the spectrum ``S(μ) = Σ_{i<j} 2 a_i² a_j² T_ij² δ(μ − |ω_i − ω_j|)``
(the discrete form of ``8 ∫ S(ω) S(ω + μ) D(ω + μ/2)² dω``).  What the platform does with it
depends on its damping at the difference frequencies, which is viscous (issue 25's drag, not yet
modelled); the force is reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .dynamics.eom import equations_of_motion, unmoored_dofs
from .errors import HydrodynamicsError
from .hydro.morison import DragLinearisation, MemberHydrodynamics, MorisonModel

DRIFT_DOFS = ("surge", "sway")


@dataclass(frozen=True)
class WaveDrift:
    """The wave drift of one plant in one sea (module docstring).

    Attributes
    ----------
    omega : (F,) [rad/s]
        the BEM frequencies
    coefficient : (F, 2) [N/m²]
        D_x, D_y there.
    mean_force : (2,) [N]
        F̄_x, F̄_y in the sea.
    offset : (N,) or None
        the mean displacement of every DOF [m, rad]; None where a loaded DOF has
        no restoring (unmoored: the mean force pushes it away).
    slow_force_rms : (2,) [N]
        RMS of the slow-drift force.
    difference_frequency : (P,) [rad/s], slow_force_spectrum : (P, 2) [N²·s/rad]
        on bins of the
        difference frequency, each one component spacing wide; slow_force_cross : (P, 2, 2) the
        cross-spectral matrix of (F_x, F_y) on the same bins.
    energy_defect : (F,)
        the optical theorem's defect of the far field at each frequency for the
        coupled model's motion (zero for a body that absorbs no energy and feels no force outside
        the BEM; drag, the structure's damping and strip-theory members make it non-zero), and
        :meth:`semisub.hydro.drift.FarField.checks` the clean checks of the far field itself.
    unmoored : tuple of str
        the loaded DOFs without restoring.
    """

    omega: NDArray
    coefficient: NDArray
    mean_force: NDArray
    offset: NDArray | None
    slow_force_rms: NDArray
    difference_frequency: NDArray
    slow_force_spectrum: NDArray
    energy_defect: NDArray
    unmoored: tuple[str, ...]
    slow_force_cross: NDArray | None = None
    diffraction_defect: NDArray | None = None
    """(F,) the fixed body's optical-theorem defect (:meth:`semisub.hydro.drift.FarField.checks`)."""
    radiated_power: NDArray | None = None
    """(F, 6, 2) each DOF's radiated power per unit motion from the far field and from the radiation
    damping (:meth:`semisub.hydro.drift.FarField.checks`)."""
    source: str = "far field"
    """"far field": semisub's from the BEM's Kochin functions on the coupled model's motion;
    "table": a data file's coefficients (WAMIT's .8/.9, for its own body's motion)."""

    @property
    def bin_width(self) -> float:
        """The difference-frequency bins' width [rad/s]."""
        mu = self.difference_frequency
        return float(mu[1] - mu[0]) if mu.size > 1 else 2.0 * float(mu[0]) if mu.size else 0.0

    def slow_components(self, dofs: tuple[str, ...]) -> tuple[NDArray, NDArray]:
        """The slow-drift force as independent sinusoids on the model's DOFs ``dofs``: per bin of the
        difference frequency, the principal components of its cross-spectral matrix S (a bin of
        variance ``S dμ`` is a sinusoid of amplitude ``√(2 S dμ)``).  Returns the frequencies (Q,)
        [rad/s] and the force amplitudes (Q, N) [N] (real: a phase common to a component's DOFs)."""
        cross = self.slow_force_cross
        dw = self.bin_width
        where = [dofs.index(d) if d in dofs else None for d in DRIFT_DOFS]
        freqs, rows = [], []
        for mu, s in zip(self.difference_frequency, cross):
            lam, vec = np.linalg.eigh(0.5 * (s + s.T))
            for k in range(lam.size):
                if lam[k] <= 1e-12 * max(float(lam.max()), 1e-300):
                    continue
                row = np.zeros(len(dofs))
                for c, j in enumerate(where):
                    if j is not None:
                        row[j] = np.sqrt(2.0 * lam[k] * dw) * vec[c, k]
                freqs.append(mu)
                rows.append(row)
        return np.array(freqs), np.array(rows).reshape(-1, len(dofs))


def motion_per_amplitude(platform, beam, hydro, omega: float) -> NDArray[np.complex128]:
    """The coupled model's motion per unit wave amplitude at ``omega`` (N,), semisub's convention."""
    eom = equations_of_motion(platform, beam, hydro, float(omega))
    lhs = eom.stiffness - omega**2 * eom.mass + 1j * omega * eom.damping
    return np.linalg.solve(lhs, eom.excitation.astype(complex))


def drift_coefficients(platform, beam, hydro) -> tuple[NDArray, NDArray, NDArray]:
    """(ω, D (F, 2), energy defect (F,)) on the BEM grid for the coupled model's motion."""
    ff = getattr(hydro, "far_field", None)
    if ff is None:
        table = getattr(hydro, "drift_table", None)
        if table is not None:  # the data's own coefficients (WAMIT's .8/.9, for its body's motion)
            w, coef = table
            return np.asarray(w, float), np.asarray(coef, float), np.zeros(len(w))
        raise HydrodynamicsError(f"hydrodynamics.source = {hydro.source!r} has no far field (Kochin functions): wave "
                                 "drift needs hydrodynamics.source = 'bem' or WAMIT's .8/.9 (hydrodynamics.wamit_drift)")
    rao = np.zeros((ff.omega.size, 6), complex)
    for i, w in enumerate(ff.omega):
        x = motion_per_amplitude(platform, beam, hydro, float(w))
        rao[i, platform.indices] = np.conj(x[: len(platform.indices)])  # Capytaine's convention
    return ff.omega, ff.drift(rao), ff.energy_defects(rao)


def wave_drift(platform, beam, hydro, freqs: NDArray, amps: NDArray) -> WaveDrift:
    """The mean and slow drift of the coupled model in the sea of components ``amps`` [m] at
    ``freqs`` [rad/s] (module docstring)."""
    w, coef, defect = drift_coefficients(platform, beam, hydro)
    freqs, amps = np.asarray(freqs, float), np.asarray(amps, float)
    if freqs.min() < w[0] - 1e-12 or freqs.max() > w[-1] + 1e-12:
        where = ("BEM's far field", "widen hydrodynamics.bem_frequencies") if getattr(hydro, "far_field", None) \
            is not None else ("mean drift file's periods", "give the .8/.9 file over the sea's band, or narrow "
                              "evaluation.truth_frequency_range")
        raise HydrodynamicsError(f"the sea's components [{freqs.min():.4g}, {freqs.max():.4g}] rad/s reach beyond the "
                                 f"{where[0]} [{w[0]:.4g}, {w[-1]:.4g}] rad/s: {where[1]}")
    mean, rms, mu, spec, cross = drift_in_sea(freqs, amps, w, coef, cross=True)
    eom = equations_of_motion(platform, beam, hydro, float(np.clip(freqs[np.argmax(amps)], w[0], w[-1])))
    names = eom.dof_names
    force = np.zeros(eom.n_dof)
    for k, dof in enumerate(DRIFT_DOFS):
        if dof in names:
            force[names.index(dof)] = mean[k]
    free = unmoored_dofs(eom.stiffness, eom.n_rigid)
    loaded_free = tuple(names[f] for f in free if names[f] in DRIFT_DOFS and abs(force[f]) > 0)
    offset = None if loaded_free else _static(eom.stiffness, force, free)
    ff = getattr(hydro, "far_field", None)
    if ff is None:  # a data file's table: no far field to check, no coupled-motion energy balance
        return WaveDrift(w, coef, mean, offset, rms, mu, spec, defect, loaded_free, cross, None, None, "table")
    dd, rr = ff.checks(np.array([np.asarray(hydro.radiation_damping(float(x)), float) for x in w]))
    return WaveDrift(w, coef, mean, offset, rms, mu, spec, defect, loaded_free, cross, dd, rr)


def drift_in_sea(freqs: NDArray, amps: NDArray, omega: NDArray, coefficient: NDArray, cross: bool = False
                 ) -> tuple[NDArray, ...]:
    """The mean force ``Σ_c D(ω_c) a_c²``, the slow-drift force's RMS ``√(2 Σ_{i<j} a_i² a_j² T_ij²)``
    with ``T_ij = D((ω_i + ω_j)/2)`` (Newman), and its spectrum on bins of the difference frequency
    one component spacing wide (module docstring); ``coefficient`` (F, m) on ``omega`` (F,),
    interpolated linearly.

    Returns
    -------
    mean (m,) [N], rms (m,) [N], difference frequencies (P,) [rad/s], spectrum (P, m) [N²·s/rad],
    and with ``cross`` the cross-spectral matrices (P, m, m) [N²·s/rad]
    """
    freqs, amps = np.asarray(freqs, float), np.asarray(amps, float)
    coef = np.asarray(coefficient, float).reshape(len(omega), -1)
    m = coef.shape[1]
    d = np.column_stack([np.interp(freqs, omega, coef[:, j]) for j in range(m)])  # (C, m)
    mean = (amps[:, None] ** 2 * d).sum(axis=0)
    i, j = np.triu_indices(freqs.size, 1)  # the pairs i < j
    t = np.column_stack([np.interp(0.5 * (freqs[i] + freqs[j]), omega, coef[:, c]) for c in range(m)])
    power = 2 * (amps[i] ** 2 * amps[j] ** 2)[:, None] * t**2
    mu = np.abs(freqs[i] - freqs[j])
    dw = float(np.median(np.diff(freqs))) if freqs.size > 1 else 1.0  # the bins' typical width (some refined)
    edges = np.arange(0.0, (mu.max() if mu.size else 0.0) + 1.5 * dw, dw)
    idx = np.clip(np.digitize(mu, edges) - 1, 0, edges.size - 2)
    spec = np.zeros((edges.size - 1, m))
    np.add.at(spec, idx, power)
    out = (mean, np.sqrt(power.sum(axis=0)), 0.5 * (edges[:-1] + edges[1:]), spec / dw)
    if not cross:
        return out
    cs = np.zeros((edges.size - 1, m, m))
    np.add.at(cs, idx, 2 * (amps[i] ** 2 * amps[j] ** 2)[:, None, None] * t[:, :, None] * t[:, None, :])
    return (*out, cs / dw)


def _static(k: NDArray, f: NDArray, free: list[int]) -> NDArray:
    """``K x = F`` with the unloaded DOFs that have no restoring held at zero."""
    keep = [i for i in range(k.shape[0]) if i not in free]
    x = np.zeros(k.shape[0])
    x[keep] = np.linalg.solve(k[np.ix_(keep, keep)], f[keep])
    return x


def linearise_members(platform, beam, base, model: MorisonModel, freqs: NDArray, amps: NDArray, *,
                      tol: float = 1e-4, max_iter: int = 200, relax: float = 0.5) -> MemberHydrodynamics:
    """The hydrodynamics ``base`` with the members of ``model`` added, their drag linearised at the
    uncontrolled coupled model's response in the sea of components ``amps`` [m] at ``freqs``
    [rad/s] (:mod:`semisub.hydro.morison`): a fixed point of the equivalent linear drag and the
    response it gives, iterated from the drag of the fluid's velocity on a platform at rest, each
    step relaxed by ``relax``, until the largest change of any strip's or end's coefficient is
    below ``tol`` of the largest.

    Raises
    ------
    HydrodynamicsError  no fixed point within ``max_iter`` steps (the error names the worst member).
    """
    freqs, amps = np.asarray(freqs, float), np.asarray(amps, float)
    idx = platform.indices
    nr = len(idx)
    st = model.strips
    zero = DragLinearisation(np.zeros((st.position.shape[0], 2, 2)), np.zeros(st.end_area.size),
                             np.zeros(st.position.shape[0]), np.zeros(st.end_area.size))
    still = MemberHydrodynamics(base, model, zero)
    z0, x0 = [], []
    for w in freqs:
        eom = equations_of_motion(platform, beam, still, float(w))
        z0.append(eom.stiffness - w**2 * eom.mass + 1j * w * eom.damping)
        x0.append(eom.excitation)
    z0, x0 = np.array(z0), np.array(x0)
    sel = np.ix_(idx, idx)
    fluid = model.fluid_relative_velocity(freqs)  # the same in every step
    lin = model.linearise(amps, freqs, np.zeros((freqs.size, 6)), fluid)
    scale = lin.largest()
    for it in range(1, max_iter + 1):
        b6 = model.damping(lin)
        xd = model.drag_excitation(freqs, lin, fluid)
        z = z0.copy()
        z[:, :nr, :nr] += 1j * freqs[:, None, None] * b6[sel][None]
        f = x0.copy()
        f[:, :nr] += xd[:, idx]
        x = np.linalg.solve(z, f[:, :, None])[:, :, 0]
        vel = np.zeros((freqs.size, 6), complex)
        vel[:, idx] = 1j * freqs[:, None] * x[:, :nr]
        new = model.linearise(amps, freqs, vel, fluid)
        change = new.change(lin, scale)
        if change <= tol:
            return MemberHydrodynamics(base, model, new, it)
        lin = lin.toward(new, relax)
    keys = " and ".join((["platform.members"] if model.members else [])
                        + (["platform.quadratic_damping"] if np.any(model.quadratic) else []))
    raise HydrodynamicsError(f"{keys}: the drag linearisation did not settle in {max_iter} steps "
                             f"(last relative change {change:.3g} > {tol:g})")
