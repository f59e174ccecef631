r"""Mean wave drift forces from the far field, in any depth (issue 25, beyond the text).

The body's disturbance of a regular wave ``η = A cos(kx cos β + ky sin β − ωt)`` radiates, far
away, the wave ``η_d ≈ A 𝒜(θ) √(2/(πkr)) e^{i(kr − π/4)}``.  Capytaine's Kochin functions (the
source strength weighted by ``cosh k(ζ+h)/cosh kh e^{−ik(ξ cos θ + η sin θ)}``, over 4π) give it as

    𝒜(θ) = (2π ω K / g) [H_D(θ) + Σ_j X_j H_R,j(θ)],    K = k² / (h(k² − ν²) + ν),  ν = ω²/g

(K = k in deep water) with X the body's motion per unit amplitude in Capytaine's convention.  The
mean horizontal force is the momentum the waves lose (Maruo 1960; Newman 1967), with the group
velocity over the phase velocity ``C_g/C = ½(1 + 2kh/sinh 2kh)``:

    F̄_x = (ρ g A² / k)(C_g/C) [−(1/π) ∫ |𝒜|² cos θ dθ − 2 cos β Re 𝒜(β)]
    F̄_y = (ρ g A² / k)(C_g/C) [−(1/π) ∫ |𝒜|² sin θ dθ − 2 sin β Re 𝒜(β)]

Checked (tests/test_drift.py): in deep water it is Capytaine's ``far_field_mean_drift_force`` to
round-off; for a fixed bottom-mounted cylinder in finite depth it is the exact value (pressure
integration and momentum flux on MacCamy & Fuchs' solution) within the BEM's few per cent, where
Capytaine 3.0's finite-depth coefficient is 31 % low at kh = 0.94 (docs/validation.md); a freely
floating body conserves energy, ``(1/π)∫|𝒜|² dθ = −2 Re 𝒜(β)``, to the BEM's accuracy, which
checks K and the sum of diffraction and radiation.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import HydrodynamicsError


def far_field_amplitude(kochin_diffraction: NDArray, kochin_radiation: NDArray, rao: NDArray, omega: float,
                        wavenumber: float, depth: float, g: float) -> NDArray[np.complex128]:
    """𝒜(θ) of the module docstring.

    Parameters
    ----------
    kochin_diffraction : (T,) complex
        H_D over the angles θ.
    kochin_radiation : (6, T) complex
        H_R,j per unit motion of each rigid DOF (Capytaine's).
    rao : (6,) complex
        the motion per unit wave amplitude (Capytaine's convention, e^{−iωt}).
    omega : float
        [rad/s] the wave frequency.
    wavenumber : float
        [1/m] k at that frequency.
    depth : float
        [m] the water depth h (inf: deep).
    g : float
        [m/s²] gravity.
    """
    nu = omega**2 / g
    k = float(wavenumber)
    big = not np.isfinite(depth) or k * depth > 30
    factor = k if big else k**2 / (depth * (k**2 - nu**2) + nu)
    total = np.asarray(kochin_diffraction, complex) + np.asarray(rao, complex) @ np.asarray(kochin_radiation, complex)
    return 2 * np.pi * omega * factor / g * total


def mean_drift(theta: NDArray, amplitude: NDArray, heading: float, wavenumber: float, depth: float,
               rho: float, g: float) -> tuple[float, float]:
    """(F̄_x, F̄_y) per unit wave amplitude squared [N/m²] (module docstring).

    Parameters
    ----------
    theta : (T,) [rad]
        increasing, covering [0, 2π] (values beyond are ignored); heading β inside.
    amplitude : (T,) complex
        𝒜(θ) (:func:`far_field_amplitude`).
    heading : float
        [rad] the wave heading β.
    wavenumber : float
        [1/m] k.
    depth : float
        [m] the water depth (inf: deep).
    rho : float
        [kg/m³] the water density.
    g : float
        [m/s²] gravity.
    """
    th = np.asarray(theta, float)
    a = np.asarray(amplitude, complex)
    if th.ndim != 1 or th.size != a.size or np.any(np.diff(th) <= 0) or th[0] > 1e-9 or th[-1] < 2 * np.pi - 1e-9:
        raise HydrodynamicsError("the Kochin functions' angles must increase over [0, 2π] (hydrodynamics: recompute "
                                 "the BEM)")
    k = float(wavenumber)
    cg_c = 0.5 if not np.isfinite(depth) or k * depth > 30 else 0.5 * (1 + 2 * k * depth / np.sinh(2 * k * depth))
    inside = (th >= 0) & (th <= 2 * np.pi)
    t, p = th[inside], np.abs(a[inside]) ** 2
    at = complex(np.interp(heading, th, a.real) + 1j * np.interp(heading, th, a.imag))
    scale = rho * g / k * cg_c
    fx = scale * (-np.trapezoid(p * np.cos(t), t) / np.pi - 2 * np.cos(heading) * at.real)
    fy = scale * (-np.trapezoid(p * np.sin(t), t) / np.pi - 2 * np.sin(heading) * at.real)
    return float(fx), float(fy)


def energy_defect(theta: NDArray, amplitude: NDArray, heading: float, parts: tuple | None = None) -> float:
    """``((1/π)∫|𝒜|² dθ + 2 Re 𝒜(β)) / E``: zero for a body that absorbs no energy (the optical
    theorem), so a check of the far-field amplitude's scale and of its radiation part.  ``E`` is
    the energy of the diffraction and radiation parts ``parts = (𝒜_D, 𝒜_R)``, ``(1/π)∫(|𝒜_D|² +
    |𝒜_R|²)dθ`` (a platform that follows the waves nearly cancels its own scattered wave, so the
    total's energy alone would make a tiny absolute error look large), or without them the total's."""
    th = np.asarray(theta, float)
    a = np.asarray(amplitude, complex)
    inside = (th >= 0) & (th <= 2 * np.pi)

    def energy(x) -> float:
        return float(np.trapezoid(np.abs(np.asarray(x, complex)[inside]) ** 2, th[inside]) / np.pi)

    scattered = energy(a)
    scale = scattered if parts is None else energy(parts[0]) + energy(parts[1])
    at = float(np.interp(heading, th, a.real))
    return float((scattered + 2 * at) / scale) if scale > 0 else 0.0


class FarField:
    """The Kochin functions of a BEM solution on its frequency grid, and the mean drift they give
    for a motion (``TabulatedHydrodynamics.far_field``).

    Parameters
    ----------
    omega : (F,) [rad/s]
    wavenumber : (F,) [1/m]
    theta : (T,) [rad]
    diffraction : (F, T) complex
        H_D for the wave heading ``heading``.
    radiation : (F, 6, T) complex
        H_R per unit motion of surge … yaw.
    depth : float
        [m] the water depth (inf: deep).
    rho : float
        [kg/m³] the water density.
    g : float
        [m/s²] gravity.
    heading : float
        [rad] the wave heading.
    """

    def __init__(self, omega, wavenumber, theta, diffraction, radiation, depth: float, rho: float, g: float,
                 heading: float = 0.0) -> None:
        self.omega = np.asarray(omega, float)
        self.wavenumber = np.asarray(wavenumber, float)
        self.theta = np.asarray(theta, float)
        self.diffraction = np.asarray(diffraction, complex)
        self.radiation = np.asarray(radiation, complex)
        self.depth, self.rho, self.g, self.heading = float(depth), float(rho), float(g), float(heading)
        f, t = self.omega.size, self.theta.size
        if self.diffraction.shape != (f, t) or self.radiation.shape != (f, 6, t) or self.wavenumber.shape != (f,):
            raise HydrodynamicsError(f"Kochin functions of shapes {self.diffraction.shape} and {self.radiation.shape} "
                                     f"do not fit {f} frequencies × {t} angles")

    def drift(self, rao: NDArray) -> NDArray[np.float64]:
        """(F, 2): F̄_x, F̄_y per unit amplitude² [N/m²] at each frequency for the motion ``rao``
        (F, 6) per unit amplitude in Capytaine's convention (e^{−iωt}; zero for a fixed body)."""
        x = np.asarray(rao, complex)
        out = np.empty((self.omega.size, 2))
        for i, w in enumerate(self.omega):
            amp = far_field_amplitude(self.diffraction[i], self.radiation[i], x[i], w, self.wavenumber[i], self.depth,
                                      self.g)
            out[i] = mean_drift(self.theta, amp, self.heading, self.wavenumber[i], self.depth, self.rho, self.g)
        return out

    def checks(self, damping: NDArray) -> tuple[NDArray, NDArray]:
        """The far field against the near field, independent of any motion: the fixed body's optical
        theorem defect ``((1/π)∫|𝒜_D|² + 2 Re 𝒜_D(β)) / (1/π)∫|𝒜_D|²`` (F,), and per rigid DOF the power
        its unit motion radiates through a large circle, ``(ρ g C_g / πk) ∫|𝒜_R|² dθ``, with the same
        power from the radiation damping ``damping`` (F, 6, 6), ``½ω² C_jj`` ((F, 6, 2): far, near).
        The defect is 0 and the powers equal for an exact solution: the mesh's error shows here."""
        inside = (self.theta >= 0) & (self.theta <= 2 * np.pi)
        t = self.theta[inside]
        defect = np.empty(self.omega.size)
        power = np.zeros((self.omega.size, 6, 2))
        c = np.asarray(damping, float)
        for i, w in enumerate(self.omega):
            k = float(self.wavenumber[i])
            args = (w, k, self.depth, self.g)
            dif = far_field_amplitude(self.diffraction[i], self.radiation[i], np.zeros(6), *args)
            defect[i] = energy_defect(self.theta, dif, self.heading)
            kh = k * self.depth if np.isfinite(self.depth) else np.inf
            cg = 0.5 * w / k * (1 + (2 * kh / np.sinh(2 * kh) if kh < 30 else 0.0))
            for j in range(6):
                x = np.zeros(6, complex)
                x[j] = 1.0
                rad = far_field_amplitude(self.diffraction[i], self.radiation[i], x, *args) - dif
                power[i, j, 0] = self.rho * self.g * cg / (np.pi * k) * np.trapezoid(np.abs(rad[inside]) ** 2, t)
                power[i, j, 1] = 0.5 * w**2 * c[i, j, j]
        return defect, power

    def energy_defects(self, rao: NDArray) -> NDArray[np.float64]:
        """:func:`energy_defect` at each frequency for ``rao`` (F, 6), relative to the energy of
        the diffraction and radiation parts."""
        x = np.asarray(rao, complex)
        out = np.empty(self.omega.size)
        for i, w in enumerate(self.omega):
            args = (w, self.wavenumber[i], self.depth, self.g)
            total = far_field_amplitude(self.diffraction[i], self.radiation[i], x[i], *args)
            diffraction = far_field_amplitude(self.diffraction[i], self.radiation[i], np.zeros(6), *args)
            out[i] = energy_defect(self.theta, total, self.heading, (diffraction, total - diffraction))
        return out


def far_field_from_dataset(ds) -> FarField | None:
    """The :class:`FarField` of a Capytaine Dataset with Kochin functions (None without them)."""
    if "kochin_diffraction" not in ds or "kochin_radiation" not in ds:
        return None
    dofs = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
    dif = ds["kochin_diffraction"]
    if "wave_direction" in dif.dims:
        dif = dif.isel(wave_direction=0)
    rad = ds["kochin_radiation"].sel(radiating_dof=list(dofs)).transpose("omega", "radiating_dof", "theta")
    heading = float(np.atleast_1d(ds["wave_direction"].values)[0]) if "wave_direction" in ds.coords else 0.0
    depth = float(np.atleast_1d(ds["water_depth"].values)[0])
    return FarField(ds["omega"].values, np.atleast_1d(ds["wavenumber"].values), ds["theta"].values,
                    dif.transpose("omega", "theta").values, rad.values, depth,
                    float(np.atleast_1d(ds["rho"].values)[0]), float(np.atleast_1d(ds["g"].values)[0]), heading)
