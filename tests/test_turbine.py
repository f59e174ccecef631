"""Issue 42, first part: the operating point of a regulated turbine per mean wind speed, from its
controller's own schedule (ROSCO's DISCON.IN) and its rotor performance table
(:mod:`semisub.turbine`), and ``[rotor]`` in a configuration."""

from __future__ import annotations

import math
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from semisub.config import load_config
from semisub.errors import ConfigError
from semisub.turbine import operating_point
from semisub.turbine.rosco import performance_file, read_discon, read_performance_table, schedule_from_discon
from semisub.turbine.rotor import Schedule, TurbineError, _loads

ROOT = Path(__file__).resolve().parents[1]
OC4 = ROOT / "tests" / "data" / "oc4_openfast" / "oc4semi_DISCON.IN"
IEA_CASES = Path(sys.prefix) / "rosco-2.10" / "Examples" / "Test_Cases" / "IEA-15-240-RWT"
IEA = IEA_CASES / "IEA-15-240-RWT-UMaineSemi" / "IEA-15-240-RWT-UMaineSemi_DISCON.IN"
RHO = 1.225


def _turbine(path: Path, **kw):
    d = read_discon(path)
    return read_performance_table(*performance_file(d)), schedule_from_discon(d, **kw)


@pytest.fixture(scope="module")
def nrel5():
    return _turbine(OC4)


@pytest.fixture(scope="module")
def iea15():
    assert IEA.is_file(), f"{IEA}: installed by `make` (rosco 2.10.6 into .venv/rosco-2.10)"
    return _turbine(IEA)


def test_the_iea15_operating_point_at_10_ms_is_its_controllers(iea15):
    """ROSCO's IEA-15 VolturnUS-S deck at 10 m/s (issue 42): VS_TSRopt 9.0 gives 9.0 × 10 / 120.97 rad/s
    = 7.10 rpm, its peak shaving PS_BldPitchMin 1.34° there, and the table's C_T at that point 0.7265
    (RAFT 2.0.4 on the same deck, quoted in the issue), not the 7.55 rpm, 1° and C_T 0.780 of the
    deck's initial conditions."""
    table, schedule = iea15
    op = operating_point(table, schedule, 120.97, RHO, 10.0)
    assert op.region == "2"
    assert op.rotor_speed == pytest.approx(9.0 * 10.0 / 120.97, rel=1e-12)
    assert op.rotor_speed * 30 / math.pi == pytest.approx(7.10, abs=0.01)
    assert math.degrees(op.pitch) == pytest.approx(1.34, abs=0.01)
    assert op.ct == pytest.approx(0.7265, abs=5e-4)


@pytest.mark.parametrize("u", [13.0, 18.0, 24.0])
def test_above_rated_the_rotor_holds_rated_speed_and_the_torque_its_controller_sets(iea15, nrel5, u):
    """Region 3: Ω = PC_RefSpd / N, and the pitch makes the aerodynamic torque the rated one: VS_RtTq
    (the IEA deck's constant torque) or VS_RtPwr / (VS_GenEff ω_rated) (the 5-MW's constant power),
    through the gear ratio; the power then ω × that torque (the 5-MW's 5.297 MW mechanical,
    TP-500-38060)."""
    for (table, schedule), radius, power in ((iea15, 120.97, 0.79168 * 1.97868e7), (nrel5, 63.0, 5e6 / 0.944)):
        op = operating_point(table, schedule, radius, RHO, u)
        assert op.region == "3" and op.rotor_speed == pytest.approx(schedule.rated_speed, rel=1e-12)
        assert op.power == pytest.approx(power, rel=1e-9)
    assert 5e6 / 0.944 == pytest.approx(5.296610e6, rel=1e-6)


def test_the_nrel5mw_pitch_above_rated_is_the_published_schedule(nrel5):
    """Against Jonkman et al. (2009, NREL/TP-500-38060, Table 7-1: the steady pitch that holds rated
    power at each wind speed; quoted from the report): within 0.5° from 14 to 25 m/s (the report's
    from WT_Perf on the same blade, ROSCO's table from CCBlade)."""
    table, schedule = nrel5
    published = {14: 8.70, 16: 12.06, 18: 14.92, 20: 17.47, 22: 19.94, 24: 22.35, 25: 23.47}
    for u, pitch in published.items():
        assert math.degrees(operating_point(table, schedule, 63.0, RHO, u).pitch) == pytest.approx(pitch, abs=0.5)


@pytest.mark.parametrize("u", [6.0, 9.0, 10.0, 12.0, 16.0, 22.0])
def test_the_derivatives_are_the_tables_finite_differences(iea15, u):
    """∂T/∂U, ∂T/∂Ω, ∂T/∂θ, ∂Q/∂U, ∂Q/∂Ω, ∂Q/∂θ at each operating point against central differences
    of T = ½ρAU²C_T(ΩR/U, θ) and Q = ½ρAU³C_P/Ω on the same spline (1e-6)."""
    table, schedule = iea15
    r = 120.97
    op = operating_point(table, schedule, r, RHO, u)
    base = dict(u=op.wind_speed, omega=op.rotor_speed, pitch=op.pitch)
    steps = dict(u=1e-4 * u, omega=1e-5 * op.rotor_speed, pitch=1e-6)
    for var, name in (("u", "wind"), ("omega", "speed"), ("pitch", "pitch")):
        for load in ("thrust", "torque"):
            hi = _loads(table, r, RHO, **{**base, var: base[var] + steps[var]})[load]
            lo = _loads(table, r, RHO, **{**base, var: base[var] - steps[var]})[load]
            fd = (hi - lo) / (2 * steps[var])
            got = getattr(op, f"d{load}_d{name}")
            assert got == pytest.approx(fd, rel=1e-6, abs=1e-9 * abs(op.thrust)), (load, var)


@pytest.mark.parametrize("u", [6.0, 8.5, 10.3, 14.0, 20.0])
def test_the_regulated_derivative_is_the_schedules_finite_difference(iea15, nrel5, u):
    """dT/dU along the schedule (the controller's quasi-steady response) against the thrust of the
    operating points at U ± h (1e-4): TSR tracking, the speed limits, peak shaving and region 3."""
    for (table, schedule), r in ((iea15, 120.97), (nrel5, 63.0)):
        op = operating_point(table, schedule, r, RHO, u)
        h = 1e-4
        hi, lo = (operating_point(table, schedule, r, RHO, u + s).thrust for s in (h, -h))
        assert op.regulated_dthrust_dwind == pytest.approx((hi - lo) / (2 * h), rel=1e-4, abs=1e-6 * op.thrust)


def test_the_k_omega_squared_law_balances_the_generators_torque(tmp_path):
    """VS_ControlMode 1: below rated the rotor runs where the aerodynamic torque equals
    VS_Rgn2K ω_g² through the gearbox (N³ K Ω² on the rotor side), and dΩ/dU along that law is the
    finite difference of the operating points' speeds."""
    deck = tmp_path / "deck"
    shutil.copytree(OC4.parent, deck, ignore=shutil.ignore_patterns("HydroData"))
    path = deck / OC4.name
    path.write_text(path.read_text().replace("2                   ! VS_ControlMode", "1                   ! VS_ControlMode"))
    table, schedule = _turbine(path)
    k = 2.31055 * 97.0**3
    assert schedule.torque_gain == pytest.approx(k, rel=1e-12) and schedule.optimal_tsr is None
    op = operating_point(table, schedule, 63.0, RHO, 8.0)
    assert op.region == "2" and op.torque == pytest.approx(k * op.rotor_speed**2, rel=1e-9)
    h = 1e-4
    hi, lo = (operating_point(table, schedule, 63.0, RHO, 8.0 + s).rotor_speed for s in (h, -h))
    assert op.dspeed_dwind == pytest.approx((hi - lo) / (2 * h), rel=1e-5)


def test_below_the_tsr_law_the_rotor_runs_at_its_minimum_speed(iea15):
    """Region 1½: at 5 m/s VS_TSRopt would ask 3.55 rpm, below VS_MinOMSpd (5 rpm)."""
    table, schedule = iea15
    op = operating_point(table, schedule, 120.97, RHO, 5.0)
    assert op.region == "1.5" and op.rotor_speed == pytest.approx(0.5236, rel=1e-12) and op.dspeed_dwind == 0


def test_outside_the_turbines_range_there_is_no_operating_point(iea15):
    table, schedule = iea15
    s = Schedule(**{**schedule.__dict__, "cut_in": 4.0, "cut_out": 25.0})
    with pytest.raises(TurbineError, match="above .*cut-out 25 m/s: the rotor is parked"):
        operating_point(table, s, 120.97, RHO, 26.0)
    with pytest.raises(TurbineError, match="below .*cut-in 4 m/s"):
        operating_point(table, s, 120.97, RHO, 3.5)
    with pytest.raises(TurbineError, match=r"TSR .* outside Cp_Ct_Cq.IEA15MW.txt"):
        operating_point(table, schedule, 120.97, RHO, 4.0)  # 5 rpm at 4 m/s: TSR 15.8, beyond the table's 14.5


# ---------------------------------------------------------------- hostile controller inputs

def _damaged(tmp_path: Path, old: str, new: str) -> Path:
    deck = tmp_path / "deck"
    if not deck.exists():
        shutil.copytree(OC4.parent, deck, ignore=shutil.ignore_patterns("HydroData"))
    path = deck / OC4.name
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old, new, needle", [
    ("7.50000             ! VS_TSRopt", "-7.5   ! VS_TSRopt", "VS_TSRopt (line 94) = -7.5 is not allowed"),
    ("4.30935e+04         ! VS_RtTq", "4.3e4 ! VS_RtTq\n1 ! VS_RtTq", "a second VS_RtTq line"),
    ("2                   ! VS_ControlMode", "0                   ! VS_ControlMode", "VS_ControlMode (line 13) = 0"),
    ("2                   ! VS_ControlMode", "2.5                 ! VS_ControlMode", "line 13: VS_ControlMode = 2.5 is not allowed"),
    ("122.9096700000      ! PC_RefSpd", "150.0      ! PC_RefSpd", "PC_RefSpd (line 67) = 150 and"),
    ("97.0                ! WE_GearboxRatio", "0.5  ! WE_GearboxRatio", "WE_GearboxRatio (line 124) = 0.5"),
    ("94.40000            ! VS_GenEff", "140.0  ! VS_GenEff", "VS_GenEff (line 81) = 140 %"),
    ("34.64286            ! VS_MinOMSpd", "500.0   ! VS_MinOMSpd", "VS_MinOMSpd (line 86) = 500"),
    ("0.000000000000      ! PC_MinPit", "2.0      ! PC_MinPit", "PC_MinPit (line 64) = 2"),
])
def test_a_damaged_controller_input_is_refused_naming_its_line(tmp_path, old, new, needle):
    path = _damaged(tmp_path, old, new)
    with pytest.raises(TurbineError) as err:
        _turbine(path)
    assert needle in str(err.value) and "\n" not in str(err.value), str(err.value)


def test_a_peak_shaving_schedule_that_does_not_rise_or_miscounts_is_refused(tmp_path):
    path = _damaged(tmp_path, "1                   ! PS_Mode", "1                   ! PS_Mode")
    text = path.read_text()
    speeds = next(ln for ln in text.splitlines() if "! PS_WindSpeeds" in ln)
    vals = speeds.split("!")[0].split()
    vals[3], vals[4] = vals[4], vals[3]
    path.write_text(text.replace(speeds, "  ".join(vals) + "   ! PS_WindSpeeds"))
    with pytest.raises(TurbineError, match=r"PS_WindSpeeds \(line 152\): must rise from ≥ 0 m/s: [0-9.]+ then [0-9.]+"):
        _turbine(path)
    path.write_text(text.replace(speeds, "  ".join(speeds.split("!")[0].split()[:-1]) + "   ! PS_WindSpeeds"))
    with pytest.raises(TurbineError, match=r"PS_WindSpeeds has \d+ values, \d+ expected"):
        _turbine(path)


def test_a_controller_input_that_is_missing_binary_or_without_a_table_is_refused(tmp_path):
    with pytest.raises(TurbineError, match="no such controller input file"):
        read_discon(tmp_path / "none.IN")
    (tmp_path / "bin.IN").write_bytes(b"1 ! VS_ControlMode\0\0")
    with pytest.raises(TurbineError, match="not a text file"):
        read_discon(tmp_path / "bin.IN")
    (tmp_path / "short.IN").write_text("2   ! VS_ControlMode - the torque law\n")
    with pytest.raises(TurbineError, match="no PerfFileName line"):
        read_discon(tmp_path / "short.IN")
    path = _damaged(tmp_path, '"Cp_Ct_Cq.NREL5MW.txt"', '"gone.txt"')
    with pytest.raises(TurbineError, match="gone.txt: no such rotor performance table"):
        _turbine(path)


def test_a_performance_table_above_betz_is_refused(tmp_path):
    deck = tmp_path / "deck"
    shutil.copytree(OC4.parent, deck, ignore=shutil.ignore_patterns("HydroData"))
    perf = deck / "Cp_Ct_Cq.NREL5MW.txt"
    lines = perf.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if "Power coefficient" in ln) + 3
    lines[k] = " ".join(["0.7"] * len(lines[k].split()))
    perf.write_text("\n".join(lines) + "\n")
    with pytest.raises(TurbineError, match="above Betz's 16/27"):
        read_performance_table(perf)


# ---------------------------------------------------------------- [rotor] in a configuration

OPERATING = ROOT / "examples" / "floating_wind_operating.toml"


def _rotor_config(tmp_path: Path, rotor: str, extra: str = "") -> Path:
    text = OPERATING.read_text().replace("thrust_coefficient = 0.8\n", extra)
    path = tmp_path / "c.toml"
    path.write_text(text + "\n[rotor]\n" + rotor)
    return path


def test_rotor_by_its_controller_and_by_keys_give_the_same_operating_point(tmp_path):
    """``[rotor] controller`` (the 5-MW's DISCON.IN) and the same schedule by keys (its table, rated
    speed, minimum speed, TSR, rated power, generator efficiency and peak shaving, read here from the
    file independently): the same thrust and derivative in the model at three winds (below, at and
    above rated); ``wind.mean_speed`` moves the operating point."""
    from semisub.pipeline import build_beam, build_rotor

    from .test_openfast import _discon_row

    shutil.copy(OC4.parent / "Cp_Ct_Cq.NREL5MW.txt", tmp_path / "Cp_Ct_Cq.NREL5MW.txt")
    a = load_config(_rotor_config(tmp_path, f'controller = "{OC4}"\n'))
    speeds = ", ".join(repr(float(x)) for x in _discon_row(OC4, "PS_WindSpeeds"))
    pitches = ", ".join(repr(math.degrees(x)) for x in _discon_row(OC4, "PS_BldPitchMin"))
    b = load_config(_rotor_config(tmp_path, 'performance_table = "Cp_Ct_Cq.NREL5MW.txt"\nrated_speed = 12.1\n'
                                  'minimum_speed = 3.4330\noptimal_tsr = 7.5\nrated_power = 5e6\n'
                                  f'generator_efficiency = 0.944\npeak_shaving_wind_speeds = [{speeds}]\n'
                                  f'peak_shaving_pitch = [{pitches}]\n'))
    rpm = 122.90967 / 97 * 30 / math.pi
    b = b.model_copy(update={"rotor": b.rotor.model_copy(update={"rated_speed": rpm,
                                                                 "minimum_speed": 34.64286 / 97 * 30 / math.pi})})
    for u in (8.0, 11.4, 16.0):
        ta, tb = (build_rotor(c.model_copy(update={"wind": c.wind.model_copy(update={"mean_speed": u})}),
                              build_beam(c))[0] for c in (a, b))
        assert tb.mean_thrust == pytest.approx(ta.mean_thrust, rel=1e-9)
        assert tb.derivative == pytest.approx(ta.derivative, rel=1e-9)
    assert a.rotor.controller == str(OC4)


@pytest.mark.parametrize("rotor, extra, needle", [
    (f'controller = "{OC4}"\n', "thrust_coefficient = 0.8\n", "wind.thrust_coefficient = 0.8 is not allowed with [rotor]"),
    (f'controller = "{OC4}"\nrated_speed = 12.1\n', "", "rotor.rated_speed is not allowed with rotor.controller"),
    ('performance_table = "x.txt"\nrated_speed = 12.1\n', "", "needs rotor.optimal_tsr"),
    ('controller = "nowhere.IN"\n', "", "rotor.controller = "),
    (f'controller = "{OC4}"\ncut_in = 25\ncut_out = 3\n', "", "rotor.cut_in = 25.0 is not allowed"),
    ("", "", "wind.rotor_diameter needs the rotor's thrust"),
])
def test_a_rotor_section_that_contradicts_itself_is_refused(tmp_path, rotor, extra, needle):
    with pytest.raises(ConfigError) as err:
        load_config(_rotor_config(tmp_path, rotor, extra))
    assert needle in str(err.value), str(err.value)


def test_a_wind_with_no_operating_point_is_refused_naming_the_mean_speed(tmp_path):
    from semisub.pipeline import build_beam, build_rotor

    cfg = load_config(_rotor_config(tmp_path, f'controller = "{OC4}"\ncut_out = 25.0\n'))
    cfg = cfg.model_copy(update={"wind": cfg.wind.model_copy(update={"mean_speed": 27.0})})
    with pytest.raises(ConfigError, match=r"wind.mean_speed = 27 m/s \(27 m/s at the hub\) has no operating point "
                                          r"of \[rotor\]: .*cut-out 25 m/s"):
        build_rotor(cfg, build_beam(cfg))


# ---------------------------------------------------------------- a hostile round's findings (issue 42)

@pytest.mark.parametrize("old, new, needle", [
    ("94.40000            ! VS_GenEff", "0.944   ! VS_GenEff", "VS_GenEff (line 81) = 0.944 % is not allowed: a percentage"),
    ("122.9096700000      ! PC_RefSpd", "1173.7   ! PC_RefSpd", "a tip speed of"),
    ("5.00000e+06         ! VS_RtPwr", "5e15   ! VS_RtPwr", "VS_RtPwr (line 88) = 5e+15 W is not allowed"),
    ("5.00000e+06         ! VS_RtPwr", "1e-3   ! VS_RtPwr", "VS_RtPwr (line 88) = 0.001 W is not allowed"),
    ("60                  ! PS_BldPitchMin_N", "60.7   ! PS_BldPitchMin_N", "PS_BldPitchMin_N (line 151) = 60.7"),
    ("7.50000             ! VS_TSRopt", "   ! VS_TSRopt", "line 94: VS_TSRopt has no value"),
])
def test_implausible_controller_values_are_refused_not_run(tmp_path, old, new, needle):
    """A hostile round (263 cases) found these taken silently: a fraction where ROSCO wants a percentage
    (0.944 for 94.4 %: a rated torque 106 × too large), a rated speed in rpm (1173.7) or with a tip
    speed no rotor has, a rated power of 5e15 or 1e-3 W, a fractional count, an empty value."""
    path = _damaged(tmp_path, old, new)
    text = path.read_text()
    if "VS_RefSpd" in needle or "tip speed" in needle:
        path.write_text(text.replace("122.90967           ! VS_RefSpd", "1173.7   ! VS_RefSpd"))
    with pytest.raises(TurbineError) as err:
        _turbine(path)
    assert needle in str(err.value) and "\n" not in str(err.value), str(err.value)


def test_a_rated_speed_the_rotor_cannot_reach_still_caps_the_torque(nrel5):
    """A rated speed the wind does not drive the rotor to (3 rad/s, no peak shaving): the torque law
    would pass rated torque below it (the hostile round's TSR tracking at any torque, 57 MW from a
    5-MW rotor); the generator's torque saturates at rated and the rotor speeds up only until the
    aerodynamic torque falls back to it, as ROSCO's saturated torque controller lets it."""
    table, schedule = nrel5
    high = Schedule(**{**schedule.__dict__, "rated_speed": 3.0, "peak_shaving": None})
    op = operating_point(table, high, 63.0, RHO, 14.0)
    assert op.torque == pytest.approx(schedule.rated_torque, rel=1e-9)
    assert 7.5 * 14.0 / 63.0 < op.rotor_speed < 3.0 and op.pitch == 0.0  # off the TSR line, below "rated"
    h = 1e-4
    speeds = [operating_point(table, high, 63.0, RHO, 14.0 + d).rotor_speed for d in (h, -h)]
    assert op.dspeed_dwind == pytest.approx((speeds[0] - speeds[1]) / (2 * h), rel=1e-4)


def test_negative_thrust_and_degenerate_tables_are_refused(nrel5, tmp_path):
    from semisub.turbine.rotor import PerformanceTable

    table, schedule = nrel5
    steep = Schedule(**{**schedule.__dict__, "minimum_pitch": np.radians(29.0)})
    with pytest.raises(TurbineError, match="C_T = .* < 0 .*not an operating turbine"):
        operating_point(table, steep, 63.0, RHO, 11.4)
    with pytest.raises(TurbineError, match="every C_T is ≤ 0"):
        PerformanceTable(table.pitch, table.tsr, table.cp, np.zeros_like(table.ct), source="t")
    with pytest.raises(TurbineError, match="every C_P is ≤ 0"):
        PerformanceTable(table.pitch, table.tsr, -np.abs(table.cp), table.ct, source="t")


def test_at_a_knot_of_the_peak_shaving_schedule_the_slope_is_its_two_sides_mean(nrel5):
    """11.4 m/s lies on a knot of the 5-MW's PS_WindSpeeds: the regulated dT/dU had flipped sign between
    11.3999 and 11.4001; at the knot it is now between its two sides."""
    table, schedule = nrel5
    us = np.asarray(schedule.peak_shaving[0])
    knot = float(us[np.argmin(np.abs(us - 11.4))])
    sides = [operating_point(table, schedule, 63.0, RHO, knot + d).regulated_dthrust_dwind for d in (-1e-4, 1e-4)]
    at = operating_point(table, schedule, 63.0, RHO, knot).regulated_dthrust_dwind
    assert min(sides) - 1e-6 * abs(min(sides)) <= at <= max(sides) + 1e-6 * abs(max(sides))


def test_the_rotor_keys_say_what_is_wrong_with_them(tmp_path):
    from semisub.pipeline import build_beam, build_rotor

    with pytest.raises(ConfigError, match="rotor.peak_shaving_wind_speeds = .* is not allowed: finite, rising"):
        load_config(_rotor_config(tmp_path, 'performance_table = "x.txt"\nrated_speed = 12.1\noptimal_tsr = 7.5\n'
                                  'rated_power = 5e6\npeak_shaving_wind_speeds = [10.0, 5.0]\npeak_shaving_pitch = [1.0, 2.0]\n'))
    with pytest.raises(ConfigError, match="rotor.peak_shaving_wind_speeds is not allowed with rotor.controller"):
        load_config(_rotor_config(tmp_path, f'controller = "{OC4}"\n'), ["rotor.peak_shaving_wind_speeds=[5, 10]"])
    with pytest.raises(ConfigError, match="a folder, not a file"):
        load_config(_rotor_config(tmp_path, f'controller = "{tmp_path}"\n'))
    cfg = load_config(_rotor_config(tmp_path, f'controller = "{OC4}"\n'), ["wind.rotor_diameter=60"])
    with pytest.raises(ConfigError, match="wind.rotor_diameter = 60 m is not the controller's rotor: .*WE_BladeRadius"):
        build_rotor(cfg, build_beam(cfg))


def test_a_wind_outside_the_controllers_schedule_is_said(tmp_path, caplog):
    import logging

    from semisub.pipeline import build_beam, build_rotor

    cfg = load_config(_rotor_config(tmp_path, f'controller = "{OC4}"\n'), ["wind.mean_speed=30"])
    with caplog.at_level(logging.WARNING):
        build_rotor(cfg, build_beam(cfg))
    assert "outside the controller's schedule" in caplog.text and "rotor.cut_out" in caplog.text
