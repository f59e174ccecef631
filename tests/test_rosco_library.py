"""Issue 42: the operating points of the turbine's schedule (:func:`semisub.turbine.operating_point`)
against the real ROSCO 2.10.6 controller library (``libdiscon.so``, called through its DISCON entry
with the avrSWAP array, :mod:`semisub.turbine.discon`) holding a rotor in a steady wind: the rotor
settles where the schedule says, below rated (TSR tracking, peak shaving), at rated and above."""

from __future__ import annotations

import math
import shutil

import pytest

from semisub.turbine import operating_point
from semisub.turbine.discon import Discon, rosco_library, settle
from semisub.turbine.rosco import performance_file, read_discon, read_performance_table, schedule_from_discon
from semisub.turbine.rotor import TurbineError

from .test_turbine import IEA, OC4

RHO = 1.225


def _case(path, radius):
    d = read_discon(path)
    return d, read_performance_table(*performance_file(d)), schedule_from_discon(d)


@pytest.fixture(scope="module")
def library():
    return rosco_library()


@pytest.mark.parametrize("deck, radius, u", [(IEA, 120.97, 8.0), (IEA, 120.97, 10.0), (IEA, 120.97, 14.0),
                                             (IEA, 120.97, 20.0), (OC4, 63.0, 11.4), (OC4, 63.0, 20.0)])
def test_the_real_controller_settles_on_the_schedules_operating_point(library, deck, radius, u, capfd):
    """Started 3 % off the schedule's speed, the rotor under ROSCO's library (inertia WE_Jtot, gear ratio
    WE_GearboxRatio, the pitch taking its command at once, as ROSCO's own test model) settles within
    0.2 % of the schedule's rotor speed and 0.05° of its pitch (ROSCO schedules its peak shaving on its
    own wind-speed estimate: the 0.02° at 10 m/s), and nothing the library prints reaches stdout."""
    d, table, schedule = _case(deck, radius)
    op = operating_point(table, schedule, radius, RHO, u)
    st = settle(library, deck, table, radius, RHO, u, d.number("WE_Jtot"), d.number("WE_GearboxRatio"),
                start_speed=0.97 * op.rotor_speed, start_pitch=op.pitch, dt=0.025, duration=150.0,
                generator_efficiency=d.number("VS_GenEff") / 100)
    assert st.rotor_speed == pytest.approx(op.rotor_speed, rel=2e-3)
    assert math.degrees(st.pitch) == pytest.approx(math.degrees(op.pitch), abs=0.05)
    assert st.drift < 1e-3
    assert "ROSCO" not in capfd.readouterr().out


def test_a_library_that_is_missing_or_not_a_controller_is_refused(tmp_path):
    with pytest.raises(TurbineError, match="no such controller library"):
        Discon(tmp_path / "none.so", IEA, 0.025)
    fake = tmp_path / "lib" / "sub" / "libfake.so"  # not a shared library at all
    fake.parent.mkdir(parents=True)
    fake.write_text("not ELF\n")
    with pytest.raises(TurbineError, match="not a DISCON library that loads here"):
        Discon(fake, IEA, 0.025)
    import _ctypes  # a real shared library without the DISCON entry: the Python extension ctypes is

    other = tmp_path / "x" / "y" / "other.so"
    other.parent.mkdir(parents=True)
    shutil.copy(_ctypes.__file__, other)
    with pytest.raises(TurbineError, match="not a DISCON library that loads here .*DISCON"):
        Discon(other, IEA, 0.025)
    with pytest.raises(TurbineError, match="no such controller input file"):
        Discon(rosco_library(), tmp_path / "none.IN", 0.025)
    with pytest.raises(TurbineError, match="time step"):
        Discon(rosco_library(), IEA, 0.0)


def test_a_controller_input_the_library_refuses_is_one_line_with_its_message(library, tmp_path):
    """aviFAIL < 0: the library's own message, in one line."""
    bad = tmp_path / "bad_DISCON.IN"
    bad.write_text("this is not a controller input\n")
    with Discon(library, bad, 0.025) as ctrl, pytest.raises(TurbineError) as err:
        ctrl(0.0, 0.7, 1.0, 0.0, 0.0, 10.0)
    assert "the controller failed (aviFAIL = -1)" in str(err.value) and "\n" not in str(err.value)


def test_a_rotor_the_controller_cannot_hold_is_refused(library, tmp_path):
    """Without pitch control (PC_ControlMode = 0) at 20 m/s the rotor runs away: it leaves the table,
    and that is said rather than a state returned."""
    folder = tmp_path / "oc4"
    shutil.copytree(OC4.parent, folder, ignore=shutil.ignore_patterns("HydroData"))
    path = folder / OC4.name
    text = path.read_text()
    path.write_text(text.replace("1                   ! PC_ControlMode", "0                   ! PC_ControlMode"))
    d, table, _ = _case(path, 63.0)
    with pytest.raises(TurbineError, match="it does not settle"):
        settle(library, path, table, 63.0, RHO, 20.0, d.number("WE_Jtot"), d.number("WE_GearboxRatio"),
               start_speed=1.267, dt=0.025, duration=120.0)
