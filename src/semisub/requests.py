"""What a configuration can ask of the design, checked without a model: the controlled modes
(:class:`ModeRequest`, Section 4.3) and the observer targets (:class:`ObserverTarget`, Section 4.4).

Plain data and model-free checks only (no scipy): the configuration imports them to validate a
file before anything is computed, and :mod:`semisub.control.imsc` and :mod:`semisub.observer.modal`
resolve them against a model's modes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .errors import DesignError

if TYPE_CHECKING:
    from .modal import Mode


MODE_SETTINGS = ("weight", "closed_loop_eigenvalue", "closed_loop_ratio", "target_real_part",
                 "real_part_shift", "target_damping_ratio", "added_damping_ratio")
"""The ways to set a controlled mode's weight; exactly one is given per mode.

Absolute: ``weight`` (R* of a real mode, R22 of a pair), ``closed_loop_eigenvalue`` (real
modes), ``target_real_part`` and ``target_damping_ratio`` (pairs).  Relative to the mode's own
open-loop eigenvalue, so that one setting means the same in every segment and sea:
``closed_loop_ratio`` (real modes, λ_cl/λ_ol), ``real_part_shift`` (either kind,
Re λ_cl − Re λ_ol < 0) and ``added_damping_ratio`` (pairs, ζ_cl − ζ_ol > 0).
"""

WEIGHT_RANGE = (1e-12, 1e15)
"""Control weights whose Riccati solutions stay representable (1/R enters Eq. 4.48 squared)."""



def mode_settings_error(label: str, values: Any) -> str | None:
    """The one-line reason a controlled mode's settings are invalid, or None.

    ``values`` has the attributes of :data:`MODE_SETTINGS` (a :class:`ModeRequest` or a
    configuration entry).  Only what can be checked without the model.
    """
    given = [k for k in MODE_SETTINGS if getattr(values, k, None) is not None]
    if len(given) != 1:
        return (f"control mode {label}: give exactly one of {', '.join(MODE_SETTINGS)} "
                f"(got {', '.join(given) or 'none'})")
    name, v = given[0], getattr(values, given[0])
    if not math.isfinite(v):
        return f"control mode {label}: {name} = {v!r} is not allowed: must be finite"
    rules = {"weight": (WEIGHT_RANGE[0] <= v <= WEIGHT_RANGE[1],
                        f"must be within [{WEIGHT_RANGE[0]:g}, {WEIGHT_RANGE[1]:g}] (R* or R22 of Eqs. 4.35, 4.38)"),
             "closed_loop_eigenvalue": (v < 0, "must be < 0"),
             "target_real_part": (v < 0, "must be < 0"),
             "real_part_shift": (v < 0, "must be < 0 (left of the open loop)"),
             "target_damping_ratio": (0 < v < 1, "must be within (0, 1)"),
             "added_damping_ratio": (0 < v < 1, "must be within (0, 1)"),
             "closed_loop_ratio": (abs(v) > 1, "must be > 1 (faster than the open loop; < −1 for an unstable mode)")}
    ok, why = rules[name]
    if not ok:
        return f"control mode {label}: {name} = {v!r} is not allowed: {why}"
    return None


@dataclass(frozen=True)
class ModeRequest:
    """What the configuration asks for one mode (exactly one of :data:`MODE_SETTINGS`)."""

    mode_class: str
    number: int
    weight: float | None = None
    closed_loop_eigenvalue: float | None = None
    target_real_part: float | None = None
    target_damping_ratio: float | None = None
    closed_loop_ratio: float | None = None
    real_part_shift: float | None = None
    added_damping_ratio: float | None = None
    dof: str | None = None
    """A rigid DOF naming the mode instead of (mode_class, number): see ``ModalBasis.find``."""
    carried: str | None = None
    """Where a relative setting was carried to from the design segment (``"segment 4 (Ω = 0.809
    rad/s)"``), or None: the setting as configured.  A carried target beyond that model's reach is
    taken at 95 % of the reach and said, not refused (:func:`semisub.control.imsc.resolve_request`):
    the configuration asked for it where it holds."""

    @property
    def label(self) -> str:
        return self.dof if self.dof is not None else f"{self.mode_class} {self.number}"

    @classmethod
    def of(cls, label: str, **settings: float | None) -> "ModeRequest":
        """From a configuration label: ``"rigid 2"``, ``"elastic 1"`` or a rigid DOF name."""
        parts = label.split()
        if len(parts) == 2 and parts[1].isdigit():
            return cls(parts[0], int(parts[1]), **settings)
        return cls("rigid", 0, dof=label, **settings)

    @property
    def setting(self) -> tuple[str, float]:
        """The one setting given, as (name, value)."""
        for k in MODE_SETTINGS:
            if getattr(self, k) is not None:
                return k, float(getattr(self, k))
        raise DesignError(f"control mode {self.label}: give exactly one of {', '.join(MODE_SETTINGS)}")



TARGET_SETTINGS = ("eigenvalue", "shift", "added_damping_ratio")
"""The ways to give an observer target; exactly one per mode."""


def target_settings_error(label: str, values) -> str | None:
    """The one-line reason an observer target's settings are invalid (model-free checks), or None."""
    given = [k for k in TARGET_SETTINGS if getattr(values, k, None) is not None]
    if len(given) != 1:
        return (f"observer target {label}: give exactly one of {', '.join(TARGET_SETTINGS)} "
                f"(got {', '.join(given) or 'none'})")
    v = values.added_damping_ratio
    if v is not None and not 0 < v < 1:
        return f"observer target {label}: added_damping_ratio = {v!r} is not allowed: must be within (0, 1)"
    return None


@dataclass(frozen=True)
class ObserverTarget:
    """One mode's observer eigenvalue (Im ≥ 0 member for a pair): absolute, or relative to the
    mode's open loop (a shift ``Δre + iΔim``, or an added damping ratio at the same natural
    frequency), so that one setting means the same in every segment and sea."""

    label: str
    eigenvalue: complex | None = None
    shift: complex | None = None
    added_damping_ratio: float | None = None

    def resolve(self, mode: Mode) -> complex:
        """The absolute target for ``mode`` (Im ≥ 0), checked: Re < 0, the kind's form."""
        problem = target_settings_error(self.label, self)
        if problem:
            raise DesignError(problem)
        ol = complex(mode.eigenvalue)
        if self.eigenvalue is not None:
            t, what = complex(self.eigenvalue), f"eigenvalue = {cfmt(complex(self.eigenvalue))}"
        elif self.shift is not None:
            t, what = ol + complex(self.shift), f"shift = {cfmt(complex(self.shift))}"
        else:
            wn = abs(ol)
            zeta = (-ol.real / wn if wn > 0 else 1.0) + float(self.added_damping_ratio)  # type: ignore[arg-type]
            what = f"added_damping_ratio = {self.added_damping_ratio!r}"
            if mode.kind == "real" or zeta >= 1:
                raise DesignError(
                    f"observer target {self.label}: {what} is not allowed: the open loop is "
                    f"{cfmt(ol)} 1/s; an added damping ratio needs a complex mode and a closed-loop "
                    f"ζ < 1 (open loop ζ = {-ol.real / wn if wn else 1.0:.6g})")
            t = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
        t = complex(t.real, abs(t.imag) if mode.kind == "complex" else t.imag)
        problem = target_form_problem(mode, t)
        if problem:
            raise DesignError(f"observer target {self.label}: {what} is not allowed: {problem}")
        return t


def target_form_problem(mode: Mode, t: complex) -> str | None:
    """Why ``t`` cannot be the observer eigenvalue of ``mode`` (its kind, or Re ≥ 0), or None;
    keeping the open-loop value is always allowed."""
    ol = complex(mode.eigenvalue)
    if mode.kind == "real" and t.imag != 0:
        return f"the mode is real (open loop {cfmt(ol)} 1/s), its target must be real"
    if mode.kind == "complex" and t.imag == 0:
        return f"the mode is a pair (open loop {cfmt(ol)} 1/s), its target needs Im ≠ 0"
    if t.real >= 0 and abs(t - ol) > 1e-12 * max(1.0, abs(ol)):
        return (f"the open loop is {cfmt(ol)} 1/s and an observer eigenvalue needs Re < 0 (a negative "
                f"real part; shift Δre < {-ol.real:.6g})")
    return None


def cfmt(z: complex) -> str:
    return f"{z.real:.6g}" if z.imag == 0 else f"{z.real:.6g}{z.imag:+.6g}i"
