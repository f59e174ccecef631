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

import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from .config import Config
from .dynamics.eom import equations_of_motion
from .errors import ModelError
from .plant import Plant, without_dampers
from .structure.beam import attachment_row

LOG = logging.getLogger(__name__)
MAX_MASS = 1e8
"""[kg] The largest damper mass (the configuration's limit)."""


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
        what, _, how = self.mode.partition(", ")
        head = f"{how} for {what}" if how else f"Den Hartog for {what}"
        return (f"[[superstructure.mass_dampers]]   # {head} "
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
    return _tune(_plain_plant(cfg, mass), mass, height, mode)


def _plain_plant(cfg: Config, mass: float) -> Plant:
    """The plant to tune a damper of ``mass`` on: the configuration without its dampers (said)."""
    if not math.isfinite(mass) or not 0 < mass <= MAX_MASS:
        raise ModelError(f"mass = {mass!r} is not allowed: a finite mass in (0, {MAX_MASS:g}] kg "
                         "(superstructure.mass_dampers.mass)")
    if cfg.superstructure.mass_dampers:
        LOG.info("tuning on the model without its %d configured mass damper(s): the new damper replaces them",
                 len(cfg.superstructure.mass_dampers))
    return Plant(without_dampers(cfg))


def _tune(plant: Plant, mass: float, height: float | None, mode: str) -> Tuning:
    """:func:`tune_damper` on a plant without dampers (its data read once by the caller)."""
    plain = plant.cfg
    beam, platform = plant.beam, plant.platform
    z = beam.length if height is None else float(height)
    lo, hi = plant.hydro.frequency_range
    # the added mass at the mode's own frequency ω_n, as far as the hydrodynamic data reach
    found = plant.model(plain.sea.segment).basis.find(mode)
    if found.kind != "complex":
        raise ModelError(f"mode {mode!r} ({found.label}) does not oscillate (a real eigenvalue, "
                         f"{found.eigenvalue.real:.4g} 1/s): a tuned mass damper needs a mode with a natural frequency")
    wn = abs(found.eigenvalue)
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
    total = float(eom.structural_mass[0, 0]) if eom.structural_mass.size else float(np.trace(eom.mass))
    if modal_mass > 1e3 * total:
        raise ModelError(f"{mode} barely moves the point {z:g} m above the superstructure's base fore-aft (modal "
                         f"mass there {modal_mass:.3g} kg, {modal_mass / total:.3g} × the whole structure's): a "
                         "damper there cannot be tuned to it; place it higher")
    wn = float(np.sqrt(max(w2[k], 0.0)))
    wd, zeta = den_hartog(wn, modal_mass, mass)
    return Tuning(mode, wn, modal_mass, mass / modal_mass, wd, zeta, mass * wd**2, 2 * zeta * mass * wd)


@dataclass(frozen=True)
class Optimum:
    """The damper's spring and dashpot that minimise the RMS tower-base bending moment in the
    configured sea (:func:`optimise_damper`), beside Den Hartog's start."""

    tuning: Tuning
    frequency: float
    """√(k/m) [rad/s] at the optimum."""
    damping_ratio: float
    rms: float
    """RMS tower-base bending moment there [N·m]."""
    rms_den_hartog: float
    rms_without: float
    """Without the damper [N·m]."""
    evaluations: int
    at_bound: tuple[str, ...] = ()
    """The parameters whose optimum lies on the search range's edge (:data:`BOUNDS`,
    :data:`DAMPING_BOUNDS`): the objective wants the damper further off (e.g. locked)."""


def truth_grid(plant: Plant) -> tuple[np.ndarray, np.ndarray]:
    """The truth sea's components (:func:`semisub.experiment.truth_partition`), its bins refined
    around each lightly damped mode of the plant's design model inside the band that they do not
    resolve (:func:`semisub.sea.refine_partition`, as the experiment refines around its truth
    plant's): the undamped tower's resonance is otherwise sampled wherever the bins fall."""
    from .experiment import truth_partition
    from .sea.partition import refine_partition
    from .simulate.frequency import resolving_spacing

    part = truth_partition(plant.cfg, plant.hydro, plant.spectrum, plant.partition)
    if not plant.cfg.evaluation.truth_refinement:
        return part.centres, part.amplitudes
    lo, hi = plant.cfg.evaluation.truth_frequency_range
    model = plant.model(plant.cfg.sea.segment)
    for mode in model.basis.modes:
        lam = mode.eigenvalue
        sigma, wr = -lam.real, abs(lam.imag)
        if not (sigma > 0 and lo <= wr <= hi):
            continue
        e = part.edges
        k = int(np.clip(np.searchsorted(e, wr) - 1, 0, e.size - 2))
        need = resolving_spacing(sigma)
        if e[k + 1] - e[k] > need:
            part = refine_partition(plant.spectrum, part, wr, sigma, need)
    return part.centres, part.amplitudes


def base_moment_rms(plant: Plant, dampers: tuple = (), omegas=None, amps=None) -> float:
    """RMS tower-base bending moment of the uncontrolled ``plant`` with ``dampers`` (``MassDamper``;
    none: the plant's own superstructure) in the truth sea of ``evaluation`` (:func:`truth_grid`,
    or the given ``omegas`` and ``amps``), exact in the frequency
    domain with the hydrodynamics at each component's frequency:
    ``x(ω) = [K − ω²M(ω) + iωC(ω)]⁻¹ X(ω) a``, ``σ² = Σ ½ |b·q(ω)|²``."""
    from .pipeline import build_beam

    beam = plant.beam if not dampers else build_beam(plant.cfg, dampers=dampers)
    if omegas is None:
        omegas, amps = truth_grid(plant)
    total = 0.0
    for w, a in zip(np.asarray(omegas, float), np.asarray(amps, float)):
        eom = equations_of_motion(plant.platform, beam, plant.hydro, float(w))
        lhs = eom.stiffness - w**2 * eom.mass + 1j * w * eom.damping
        x = np.linalg.solve(lhs, eom.excitation * a)
        total += 0.5 * abs(beam.base_moment @ x[eom.n_rigid:]) ** 2
    return float(np.sqrt(total))


def optimise_damper(cfg: Config, mass: float, height: float | None = None, mode: str = "elastic 1",
                    max_evaluations: int = 80) -> Optimum:
    """Den Hartog's damper (:func:`tune_damper`), then its frequency and damping ratio optimised
    (Nelder–Mead on log f and log ζ) for the RMS tower-base bending moment of the uncontrolled
    plant in the configured truth sea (:func:`base_moment_rms`; issue 24)."""
    from scipy import optimize

    from .structure.beam import MassDamper

    plant = _plain_plant(cfg, mass)  # read once: the tuning and every evaluation below share it
    t = _tune(plant, mass, height, mode)
    z = plant.beam.length if height is None else float(height)
    omegas, amps = truth_grid(plant)
    count = [0]

    def rms(p) -> float:
        w, zeta = float(np.exp(p[0])), float(np.exp(p[1]))
        if zeta >= 1.0:
            return np.inf
        count[0] += 1
        d = MassDamper(mass, z, mass * w**2, 2 * zeta * mass * w)
        return base_moment_rms(plant, (d,), omegas, amps)

    start = np.log([t.frequency, t.damping_ratio])
    bounds = [(start[0] + np.log(BOUNDS[0]), start[0] + np.log(BOUNDS[1])), tuple(np.log(DAMPING_BOUNDS))]
    res = optimize.minimize(rms, np.clip(start, *np.array(bounds).T), method="Nelder-Mead", bounds=bounds,
                            options={"maxfev": max_evaluations, "xatol": 1e-3, "fatol": 1e-6})
    w, zeta = np.exp(res.x)
    edge = [name for name, x, (lo, hi) in zip(("frequency", "damping ratio"), res.x, bounds)
            if min(x - lo, hi - x) < 1e-2]
    return Optimum(t, float(w), float(zeta), float(res.fun), rms(start), base_moment_rms(plant, (), omegas, amps),
                   count[0], tuple(edge))


BOUNDS = (0.5, 2.0)
"""The frequency search range, × Den Hartog's."""
DAMPING_BOUNDS = (0.005, 0.5)
"""The damping-ratio search range."""
