"""Frozen, plain settings that the orchestration passes down to the numerics.

The configuration layer (:mod:`semisub.config`, pydantic) validates a TOML file and translates
it into these dataclasses (:meth:`semisub.config.Config.case_settings`); nothing below the
orchestration sees a configuration key.  Mode labels stay strings (``"rigid 2"``) until the
design resolves them against a model's modal basis.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .requests import ModeRequest


def dof_name_problems(key: str, given: tuple[str, ...], dofs: tuple[str, ...] | list[str]) -> list[str]:
    """Why a list of DOF names (sensors, actuators) does not fit a model's DOFs: unknown names and
    duplicates, one line each (empty when it fits).  Used by the configuration (against the DOFs
    the model will have) and by the design (against the model's own)."""
    out = []
    unknown = [d for d in given if d not in dofs]
    if unknown:
        rigid = [d for d in dofs if not (d[:1] in ("q", "d") and d[1:].isdigit())]
        beam = len([d for d in dofs if d.startswith("q") and d[1:].isdigit()])
        strokes = [d for d in dofs if d.startswith("d") and d[1:].isdigit()]
        have = ", ".join(rigid + ([f"q1–q{beam}"] if beam else []) + strokes)
        out.append(f"{key} names {', '.join(map(repr, unknown))}, not DOFs of the model: its DOFs are {have}")
    dups = sorted({d for d in given if list(given).count(d) > 1})
    if dups:
        out.append(f"{key} lists {', '.join(map(repr, dups))} twice")
    return out


@dataclass(frozen=True)
class ControlSettings:
    """Which modes IMSC controls and how (Section 4.3), and the actuated DOFs.

    Attributes
    ----------
    requests : tuple of ModeRequest
        one per controlled mode.
    actuators : tuple of str
        actuated DOFs and thrusters; empty: a force on every DOF (Eq. 4.51).
    thrusters : tuple of Thruster
        the thrusters the actuators may name.
    dead_time : float [s]
        from measurement to force, every actuator.
    """

    requests: tuple[ModeRequest, ...] = ()
    actuators: tuple[str, ...] = ()
    thrusters: tuple["Thruster", ...] = ()
    dead_time: float = 0.0


@dataclass(frozen=True)
class Thruster:
    """A thruster on the platform: ``position`` [m] from O, unit ``direction``, ``bandwidth``
    [rad/s] (None: instantaneous), ``force_limit`` [N], ``rate_limit`` [N/s], own ``dead_time`` [s]."""

    name: str
    position: tuple[float, float, float]
    direction: tuple[float, float, float] = (1.0, 0.0, 0.0)
    bandwidth: float | None = None
    force_limit: float | None = None
    rate_limit: float | None = None
    dead_time: float = 0.0


@dataclass(frozen=True)
class ObserverSettings:
    """The modal observer (Section 4.4) and the velocity measurements it uses.

    Attributes
    ----------
    method : {"place", "kalman"}
    placement : {"min_noise", "decoupled", "full"}
        gain choice among pole-placing gains.
    control_model : {"applied", "modal"}
        the modal control the observer assumes.
    sensors : tuple of str
        measured DOF velocities; empty: every DOF.
    observed : tuple of str
        observed mode labels; empty: the controlled modes and partners.
    targets : tuple of (label, complex)
        observer eigenvalues (pairs by their Im ≥ 0 member).
    noise_fraction : float
        measurement-noise RMS as a fraction of each sensor's clean RMS.
    noise_rms : tuple of float
        absolute noise RMS per sensor (overrides ``noise_fraction``).
    process_noise_intensity : float [s]
        Kalman force-noise intensity per (|D_j| h)².
    """

    method: str = "place"
    placement: str = "min_noise"
    control_model: str = "applied"
    sensors: tuple[str, ...] = ()
    observed: tuple[str, ...] = ()
    targets: tuple[tuple[str, complex], ...] = ()
    noise_fraction: float = 0.01
    noise_rms: tuple[float, ...] = ()
    process_noise_intensity: float = 1.0


@dataclass(frozen=True)
class SimulationSettings:
    """Discrete-time simulation (Section 4.5): duration [s], sampling interval T [s], integrator."""

    duration: float = 120.0
    time_step: float = 0.01
    integrator: str = "exact"
    initial_state: str = "rest"


@dataclass(frozen=True)
class ScenarioSettings:
    """The Section 5.3 scenario: unmodelled-force model, its RMS fraction, band components."""

    unmodelled: str = "band_random"
    unmodelled_fraction: float = 0.25
    band_components: int = 20


@dataclass(frozen=True)
class SeaDescription:
    """What a report says about the sea (the spectrum object carries the numbers)."""

    spectrum: str = "bretschneider"
    convention: str = "dissertation"
    significant_wave_height: float = 4.0


@dataclass(frozen=True)
class CaseSettings:
    """Everything one segment's design and run need beyond the plant model."""

    control: ControlSettings = field(default_factory=ControlSettings)
    observer: ObserverSettings = field(default_factory=ObserverSettings)
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    scenario: ScenarioSettings = field(default_factory=ScenarioSettings)
    sea: SeaDescription = field(default_factory=SeaDescription)
    seed: int = 20261212
