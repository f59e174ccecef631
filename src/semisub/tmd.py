r"""A tuned mass damper for the configured platform and superstructure: Den Hartog's rule on the
coupled model (issue 24, beyond the text).

For a damper of mass m at height z tuned to one mode of the coupled platform–superstructure
model: the mode's undamped shape φ (``K* φ = ω_n² M* φ`` with the added mass at ω_n, iterated to
a fixed point), scaled to unit fore-aft displacement of the damper's point, ``x(z) = x_O + z_abs ψ
+ N(z)·q = 1``, has the modal mass ``M = φᵀ M* φ``; with ``μ = m/M`` Den Hartog's optimum for a
force on an undamped structure (Mechanical Vibrations, 1956, §3.3) is the tuning
``ω_d = ω_n/(1 + μ)`` and the damping ratio ``ζ_d = √(3μ / (8 (1 + μ)³))``.  Optimising the spring
and dashpot on the truth plant for the RMS tower-base moment is the next step (issue 24).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from .config import Config
from .dynamics.eom import equations_of_motion
from .errors import ModelError
from .plant import Plant
from .structure.beam import attachment_row


@dataclass(frozen=True)
class Tuning:
    """Den Hartog's damper for one mode (module docstring)."""

    mode: str
    natural_frequency: float
    """ω_n of the mode in the coupled model without the damper [rad/s]."""
    modal_mass: float
    """[kg] at the damper's point."""
    mass_ratio: float
    frequency: float
    """The damper's own √(k/m) [rad/s]."""
    damping_ratio: float
    stiffness: float
    damping: float

    def toml(self, mass: float, height: float) -> str:
        """The ``[[superstructure.mass_dampers]]`` entry."""
        return (f"[[superstructure.mass_dampers]]   # Den Hartog for {self.mode} "
                f"({self.natural_frequency / (2 * math.pi):.4g} Hz, μ = {self.mass_ratio:.4g})\n"
                f"mass = {mass:g}\nheight = {height:g}\nfrequency = {self.frequency / (2 * math.pi):.6g}\n"
                f"damping_ratio = {self.damping_ratio:.6g}\n")


def den_hartog(natural_frequency: float, modal_mass: float, mass: float) -> tuple[float, float]:
    """Den Hartog's optimum (ω_d, ζ_d) for a damper of ``mass`` on a mode of ``modal_mass`` at
    ``natural_frequency`` (module docstring)."""
    mu = mass / modal_mass
    return natural_frequency / (1 + mu), math.sqrt(3 * mu / (8 * (1 + mu) ** 3))


def tune_damper(cfg: Config, mass: float, height: float | None = None, mode: str = "elastic 1") -> Tuning:
    """Den Hartog's damper of ``mass`` [kg] at ``height`` [m above the superstructure's base;
    default its top] for ``mode`` of the configured model (without the dampers it already has).

    Returns
    -------
    Tuning
    """
    if not math.isfinite(mass) or mass <= 0:
        raise ModelError(f"mass = {mass!r} is not allowed: must be > 0 kg")
    plain = cfg.model_copy(update={"superstructure": cfg.superstructure.model_copy(update={"mass_dampers": ()})})
    plant = Plant(plain)
    beam, platform = plant.beam, plant.platform
    z = beam.length if height is None else float(height)
    lo, hi = plant.hydro.frequency_range
    # the added mass at the mode's own frequency ω_n, as far as the hydrodynamic data reach
    wn = abs(plant.model(plain.sea.segment).basis.find(mode).eigenvalue)
    omega = float(np.clip(wn, lo, hi))
    for _ in range(20):
        wn = abs(plant.model(plain.sea.segment, omega=omega).basis.find(mode).eigenvalue)
        new = float(np.clip(wn, lo, hi))
        if abs(new - omega) < 1e-9 * max(omega, 1.0):
            break
        omega = new
    eom = equations_of_motion(platform, beam, plant.hydro, omega)
    w2, phi = linalg.eigh(eom.stiffness, eom.mass)
    k = int(np.argmin(np.abs(np.sqrt(np.maximum(w2, 0.0)) - wn)))  # the undamped twin of the mode
    row = np.zeros(eom.n_dof)  # the damper point's fore-aft displacement per DOF
    names = eom.dof_names
    if "surge" in names:
        row[names.index("surge")] = 1.0
    if "pitch" in names:
        row[names.index("pitch")] = beam.mount_height + z
    row[eom.n_rigid:] = attachment_row(beam, z)
    x = float(row @ phi[:, k])
    if abs(x) < 1e-9 * np.linalg.norm(phi[:, k]):
        raise ModelError(f"{mode} does not move the point {z:g} m above the superstructure's base fore-aft: a "
                         "damper there cannot be tuned to it")
    v = phi[:, k] / x
    modal_mass = float(v @ eom.mass @ v)
    wn = float(np.sqrt(max(w2[k], 0.0)))
    wd, zeta = den_hartog(wn, modal_mass, mass)
    return Tuning(mode, wn, modal_mass, mass / modal_mass, wd, zeta, mass * wd**2, 2 * zeta * mass * wd)
