"""A regulated rotor's steady operating point and its quasi-steady aerodynamic derivatives (issue 42).

The rotor is a table: its power and thrust coefficients C_P(λ, θ) and C_T(λ, θ) over the tip-speed
ratio λ = ΩR/U and the collective blade pitch θ (ROSCO's ``Cp_Ct_Cq`` file), so that

    T = ½ ρ A U² C_T(λ, θ),    P = ½ ρ A U³ C_P(λ, θ),    Q = P / Ω          (rotor side)

with A = πR² and U the rotor-effective (hub-height) wind speed.  The turbine's controller fixes Ω
and θ in a steady wind (its *schedule*, :class:`Schedule`, read from ROSCO's DISCON.IN by
:mod:`semisub.turbine.rosco` or given by keys):

* region 1½ (below the speed the TSR law asks for, the generator's minimum speed): Ω = Ω_min, the
  torque balancing the aerodynamic torque, θ at its minimum;
* region 2 (below rated): Ω tracks the power-maximising tip-speed ratio, Ω = λ* U / R (ROSCO's
  ``VS_ControlMode`` 2 and 3), or balances a generator torque k Ω² (mode 1), θ at its minimum;
* region 2½ (rated speed, below rated torque): Ω = Ω_rated, θ at its minimum;
* region 3 (above rated): Ω = Ω_rated and θ the pitch at which the aerodynamic torque equals the
  rated torque (constant torque, or constant power, the same at rated speed);

where the minimum pitch is the fine pitch or, with peak shaving, the controller's
``PS_BldPitchMin`` at that wind speed.  Below cut-in and above cut-out the rotor is idle or parked
and feathered: no operating point (its drag is the caller's to give).

The derivatives are the table's spline partials: with Ω and θ held (the rotor at its speed and
pitch, what the waves see when the controller is slower than they are),

    ∂T/∂U = ½ρAU (2C_T − λ ∂C_T/∂λ),   ∂T/∂Ω = ½ρAUR ∂C_T/∂λ,   ∂T/∂θ = ½ρAU² ∂C_T/∂θ,
    ∂Q/∂U = ½ρAU² (3C_P − λ ∂C_P/∂λ)/Ω,   ∂Q/∂Ω = ½ρAU³ (λ ∂C_P/∂λ − C_P)/Ω²,   ∂Q/∂θ = ½ρAU³ ∂C_P/∂θ / Ω,

and *regulated*, along the schedule (the controller infinitely fast: the quasi-steady limit at
low frequency), dT/dU = ∂T/∂U + ∂T/∂Ω dΩ/dU + ∂T/∂θ dθ/dU with dΩ/dU = λ*/R in TSR tracking,
−(∂Q/∂U + ∂Q/∂θ θ')/(∂Q/∂Ω − 2kΩ) under the k Ω² law, 0 at a speed limit, and
dθ/dU = −∂Q/∂U / ∂Q/∂θ in region 3 (the torque held), the peak-shaving slope θ' below.
These are not equations of the dissertation (its platform carries no rotor).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import RectBivariateSpline
from scipy.optimize import brentq

from ..errors import TurbineError


@dataclass(frozen=True)
class PerformanceTable:
    """C_P and C_T over tip-speed ratio × pitch (rows: ``tsr``, columns: ``pitch``) [pitch in rad]."""

    pitch: NDArray[np.float64]
    tsr: NDArray[np.float64]
    cp: NDArray[np.float64]
    ct: NDArray[np.float64]
    source: str = "the rotor performance table"
    _splines: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        p, t = np.asarray(self.pitch, float), np.asarray(self.tsr, float)
        for name, table in (("cp", self.cp), ("ct", self.ct)):
            if np.shape(table) != (t.size, p.size):
                raise TurbineError(f"{self.source}: {name} is {np.shape(table)}, not {t.size} TSR × {p.size} pitch")
        if p.size < 4 or t.size < 4 or np.any(np.diff(p) <= 0) or np.any(np.diff(t) <= 0):
            raise TurbineError(f"{self.source}: pitch and TSR must be at least 4 rising values each")
        for name, table in (("C_P", self.cp), ("C_T", self.ct)):
            if not np.max(table) > 0:
                raise TurbineError(f"{self.source}: every {name} is ≤ 0 (largest {np.max(table):g}): not a rotor's table")
        self._splines["cp"] = RectBivariateSpline(t, p, np.asarray(self.cp, float))
        self._splines["ct"] = RectBivariateSpline(t, p, np.asarray(self.ct, float))

    def coefficient(self, name: Literal["cp", "ct"], tsr: float, pitch: float, dtsr: int = 0,
                    dpitch: int = 0) -> float:
        """C_P or C_T (bicubic) or a partial derivative of it at (λ, θ [rad])."""
        return float(self._splines[name].ev(tsr, pitch, dx=dtsr, dy=dpitch))

    def within(self, tsr: float, pitch: float) -> bool:
        """Whether (λ, θ) lies inside the table (no extrapolation)."""
        return bool(self.tsr[0] <= tsr <= self.tsr[-1] and self.pitch[0] <= pitch <= self.pitch[-1])


@dataclass(frozen=True)
class Schedule:
    """A variable-speed, pitch-regulated turbine's controller in a steady wind (module docstring).

    Speeds are the rotor's [rad/s], torques the rotor side's (low-speed shaft) [N·m], pitch [rad],
    wind speeds [m/s]."""

    rated_speed: float
    rated_torque: float
    minimum_speed: float = 0.0
    optimal_tsr: float | None = None
    """λ* of TSR tracking; None: the k Ω² law (``torque_gain``)."""
    torque_gain: float | None = None
    """k [N·m·s²] of Q = k Ω² on the rotor side (ROSCO's VS_Rgn2K × N³ / η_gearbox)."""
    minimum_pitch: float = 0.0
    peak_shaving: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    """(wind speeds, minimum pitches [rad]) of the controller's pitch saturation."""
    pitch_control: bool = True
    """False: the pitch is held at its minimum (no region 3)."""
    maximum_pitch: float = math.pi / 2
    cut_in: float | None = None
    cut_out: float | None = None
    source: str = "the schedule"

    def __post_init__(self) -> None:
        s = self.source
        if not (self.rated_speed > 0 and math.isfinite(self.rated_speed)):
            raise TurbineError(f"{s}: rated speed = {self.rated_speed:g} rad/s is not allowed: > 0")
        if not (self.rated_torque > 0 and math.isfinite(self.rated_torque)):
            raise TurbineError(f"{s}: rated torque = {self.rated_torque:g} N·m is not allowed: > 0")
        if not 0 <= self.minimum_speed <= self.rated_speed:
            raise TurbineError(f"{s}: minimum speed = {self.minimum_speed:g} rad/s is not allowed: within "
                               f"[0, the rated {self.rated_speed:g} rad/s]")
        if (self.optimal_tsr is None) == (self.torque_gain is None):
            raise TurbineError(f"{s}: give one region-2 law: the optimal tip-speed ratio or the torque gain k")
        if self.optimal_tsr is not None and not self.optimal_tsr > 0:
            raise TurbineError(f"{s}: optimal tip-speed ratio = {self.optimal_tsr:g} is not allowed: > 0")
        if self.torque_gain is not None and not self.torque_gain > 0:
            raise TurbineError(f"{s}: torque gain k = {self.torque_gain:g} N·m·s² is not allowed: > 0")
        if not self.minimum_pitch < self.maximum_pitch:
            raise TurbineError(f"{s}: minimum pitch {math.degrees(self.minimum_pitch):g}° is not below the maximum "
                               f"{math.degrees(self.maximum_pitch):g}°")
        if self.peak_shaving is not None:
            u, p = (np.asarray(x, float) for x in self.peak_shaving)
            if u.size != p.size or u.size < 1:
                raise TurbineError(f"{s}: the peak-shaving table has {u.size} wind speeds and {p.size} pitches: "
                                   "one pitch per wind speed")
            if np.any(np.diff(u) <= 0):
                k = int(np.flatnonzero(np.diff(u) <= 0)[0])
                raise TurbineError(f"{s}: the peak-shaving wind speeds must rise: {u[k]:g} then {u[k + 1]:g} m/s")
            if not np.all(np.isfinite(p)) or np.any(np.abs(p) > math.pi / 2):
                raise TurbineError(f"{s}: a peak-shaving pitch beyond ±90°")
        if self.cut_in is not None and self.cut_out is not None and not self.cut_in < self.cut_out:
            raise TurbineError(f"{s}: cut-in {self.cut_in:g} m/s is not below cut-out {self.cut_out:g} m/s")

    def least_pitch(self, u: float) -> tuple[float, float]:
        """The minimum pitch at wind speed ``u`` and its slope dθ_min/dU (peak shaving, linear between
        the table's points as ROSCO interpolates; flat beyond its ends)."""
        if self.peak_shaving is None:
            return self.minimum_pitch, 0.0
        us, ps = (np.asarray(x, float) for x in self.peak_shaving)
        p = float(np.interp(u, us, ps))
        slope = 0.0
        if us.size > 1 and us[0] < u < us[-1]:
            slopes = np.diff(ps) / np.diff(us)
            k = int(np.clip(np.searchsorted(us, u) - 1, 0, us.size - 2))
            at = np.flatnonzero(np.isclose(us, u, rtol=0, atol=1e-9))
            # at a knot the schedule has no derivative: the mean of its two sides (a central difference)
            slope = float(0.5 * (slopes[at[0] - 1] + slopes[at[0]])) if at.size and 0 < at[0] < us.size - 1 \
                else float(slopes[k])
        if p <= self.minimum_pitch:
            return self.minimum_pitch, 0.0
        return p, slope


Region = Literal["1.5", "2", "2.5", "3"]


@dataclass(frozen=True)
class OperatingPoint:
    """The rotor at a steady wind speed: its speed, pitch, loads and derivatives (module docstring)."""

    wind_speed: float
    region: Region
    rotor_speed: float
    """Ω [rad/s]"""
    pitch: float
    """θ [rad]"""
    tsr: float
    ct: float
    cp: float
    thrust: float
    """[N]"""
    torque: float
    """the aerodynamic torque on the rotor [N·m]"""
    power: float
    """the aerodynamic power [W]"""
    dthrust_dwind: float
    """∂T/∂U at fixed Ω and θ [N·s/m]"""
    dthrust_dspeed: float
    """∂T/∂Ω [N·s]"""
    dthrust_dpitch: float
    """∂T/∂θ [N/rad]"""
    dtorque_dwind: float
    dtorque_dspeed: float
    dtorque_dpitch: float
    dspeed_dwind: float
    """dΩ/dU along the schedule [rad/m]"""
    dpitch_dwind: float
    """dθ/dU along the schedule [rad·s/m]"""

    @property
    def regulated_dthrust_dwind(self) -> float:
        """dT/dU along the schedule (the controller's quasi-steady response included) [N·s/m]."""
        return self.dthrust_dwind + self.dthrust_dspeed * self.dspeed_dwind + self.dthrust_dpitch * self.dpitch_dwind

    @property
    def dpower_dpitch(self) -> float:
        """∂P/∂θ = Ω ∂Q/∂θ at fixed Ω and U [W/rad] (the pitch controller's plant gain)."""
        return self.rotor_speed * self.dtorque_dpitch


def _loads(table: PerformanceTable, radius: float, rho: float, u: float, omega: float, pitch: float) -> dict:
    area = math.pi * radius**2
    lam = omega * radius / u
    c = {n: table.coefficient(n, lam, pitch) for n in ("cp", "ct")}
    d_lam = {n: table.coefficient(n, lam, pitch, dtsr=1) for n in ("cp", "ct")}
    d_pitch = {n: table.coefficient(n, lam, pitch, dpitch=1) for n in ("cp", "ct")}
    q0 = 0.5 * rho * area
    return dict(
        tsr=lam, ct=c["ct"], cp=c["cp"], thrust=q0 * u**2 * c["ct"], power=q0 * u**3 * c["cp"],
        torque=q0 * u**3 * c["cp"] / omega,
        dthrust_dwind=q0 * u * (2 * c["ct"] - lam * d_lam["ct"]),
        dthrust_dspeed=q0 * u * radius * d_lam["ct"],
        dthrust_dpitch=q0 * u**2 * d_pitch["ct"],
        dtorque_dwind=q0 * u**2 * (3 * c["cp"] - lam * d_lam["cp"]) / omega,
        dtorque_dspeed=q0 * u**3 * (lam * d_lam["cp"] - c["cp"]) / omega**2,
        dtorque_dpitch=q0 * u**3 * d_pitch["cp"] / omega)


def operating_point(table: PerformanceTable, schedule: Schedule, radius: float, air_density: float,
                    wind_speed: float) -> OperatingPoint:
    """The rotor's steady operating point at ``wind_speed`` [m/s] (module docstring), refused where
    the turbine does not operate (below cut-in, above cut-out) or the table cannot hold it."""
    u, s = float(wind_speed), schedule
    if not (u > 0 and math.isfinite(u)):
        raise TurbineError(f"wind speed = {u:g} m/s is not allowed: > 0 for an operating rotor")
    if not (radius > 0 and air_density > 0):
        raise TurbineError(f"rotor radius {radius:g} m and air density {air_density:g} kg/m³ must be > 0")
    if s.cut_out is not None and u > s.cut_out:
        raise TurbineError(f"wind speed = {u:.4g} m/s is above {s.source}'s cut-out {s.cut_out:g} m/s: the rotor is "
                           "parked and feathered, not operating")
    if s.cut_in is not None and u < s.cut_in:
        raise TurbineError(f"wind speed = {u:.4g} m/s is below {s.source}'s cut-in {s.cut_in:g} m/s: the rotor idles, "
                           "not operating")
    theta, dtheta = s.least_pitch(u)

    def aero_torque(omega: float, pitch: float) -> float:
        return _loads(table, radius, air_density, u, omega, pitch)["torque"]

    def inside(omega: float, pitch: float, what: str) -> None:
        lam = omega * radius / u
        if not table.within(lam, pitch):
            raise TurbineError(
                f"at {u:.4g} m/s {what} needs TSR {lam:.4g} and pitch {math.degrees(pitch):.4g}°, outside "
                f"{table.source} (TSR {table.tsr[0]:g}–{table.tsr[-1]:g}, pitch {math.degrees(table.pitch[0]):g}–"
                f"{math.degrees(table.pitch[-1]):g}°)")

    # region 2: the speed the below-rated law asks for
    if s.optimal_tsr is not None:
        omega = s.optimal_tsr * u / radius
    else:
        lo, hi = table.tsr[0] * u / radius, table.tsr[-1] * u / radius
        f = lambda w: aero_torque(w, theta) - s.torque_gain * w**2  # noqa: E731
        if f(lo) * f(hi) > 0:
            raise TurbineError(f"at {u:.4g} m/s no rotor speed within {table.source}'s TSR range balances the "
                               f"generator's k Ω² (k = {s.torque_gain:.4g} N·m·s²)")
        omega = brentq(f, lo, hi, xtol=1e-12)
    region: Region = "2"
    limited = False  # the generator's torque at its rated value below rated speed
    if omega < s.minimum_speed:
        omega, region = s.minimum_speed, "1.5"
    if omega >= s.rated_speed:
        omega, region = s.rated_speed, "2.5"
    inside(omega, theta, f"region {region}")
    if region != "2.5" and aero_torque(omega, theta) > s.rated_torque:
        # the torque law would pass rated torque below rated speed: the generator's torque saturates
        # there and the rotor speeds up until the aerodynamic torque falls back to it, or reaches rated speed
        top = s.rated_speed
        h = lambda w: aero_torque(w, theta) - s.rated_torque  # noqa: E731
        if h(top) > 0:
            omega, region = top, "2.5"
        else:
            omega, limited = brentq(h, omega, top, xtol=1e-12), True
    if region == "2.5" and aero_torque(omega, theta) > s.rated_torque:
        if not s.pitch_control:
            raise TurbineError(f"at {u:.4g} m/s the rotor's torque at rated speed exceeds the rated "
                               f"{s.rated_torque:.4g} N·m with the pitch held ({s.source} has no pitch control)")
        top = min(s.maximum_pitch, float(table.pitch[-1]))
        g = lambda p: aero_torque(omega, p) - s.rated_torque  # noqa: E731
        if g(top) > 0:
            raise TurbineError(f"at {u:.4g} m/s no pitch up to {math.degrees(top):.4g}° brings the rotor's torque "
                               f"down to the rated {s.rated_torque:.4g} N·m within {table.source}")
        theta, region = brentq(g, theta, top, xtol=1e-12), "3"
    x = _loads(table, radius, air_density, u, omega, theta)
    if x["ct"] < 0:
        raise TurbineError(f"at {u:.4g} m/s the operating point (TSR {x['tsr']:.3g}, pitch {math.degrees(theta):.3g}°) has "
                           f"C_T = {x['ct']:.3g} < 0 in {table.source}: the wind would pull the rotor upwind, not an "
                           "operating turbine")
    if limited:  # Q_aero(U, Ω, θ_min) = Q_rated: the speed follows the wind at that torque
        d_omega, d_theta = -(x["dtorque_dwind"] + x["dtorque_dpitch"] * dtheta) / x["dtorque_dspeed"], dtheta
    elif region == "2":
        if s.optimal_tsr is not None:
            d_omega = s.optimal_tsr / radius
        else:
            d_omega = -(x["dtorque_dwind"] + x["dtorque_dpitch"] * dtheta) / (
                x["dtorque_dspeed"] - 2 * s.torque_gain * omega)
        d_theta = dtheta
    elif region == "3":
        d_omega, d_theta = 0.0, -x["dtorque_dwind"] / x["dtorque_dpitch"]
    else:
        d_omega, d_theta = 0.0, dtheta
    return OperatingPoint(wind_speed=u, region=region, rotor_speed=omega, pitch=theta, dspeed_dwind=d_omega,
                          dpitch_dwind=d_theta, **x)
