"""The turbine's own controller library in the time domain (issue 42): a Bladed-style DISCON shared
library (ROSCO's ``libdiscon.so``) called through ctypes with its ``avrSWAP`` array, and a rotor whose
speed it regulates in a steady wind (:func:`settle`): the real controller's steady state, against
which :func:`semisub.turbine.operating_point`'s schedule is checked.

The ``avrSWAP`` records used (1-based, the Bladed interface as ROSCO reads it): 1 status (0 first
call, 1 running, −1 last), 2 time [s], 3 step [s], 4/33/34 the blades' pitch [rad], 15 electrical
power [W], 20 generator speed [rad/s], 21 rotor speed [rad/s], 23 measured generator torque [N·m],
27 hub wind speed [m/s], 49 the message buffer's size, 50 the input file name's length, 51 the
output name's length, 53 and 83 the tower-top and nacelle fore-aft accelerations [m/s²], 61 the
number of blades; the commands read back: 42 blade 1's pitch [rad], 47 the generator torque [N·m].
The rotor (ROSCO's own test model): ``J dΩ/dt = Q_aero(U, Ω, θ) − N Q_g / η_gb``, J the drivetrain's
inertia on the rotor side (DISCON.IN's ``WE_Jtot``), the pitch taking its command at once.
"""

from __future__ import annotations

import ctypes
import math
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .rotor import PerformanceTable, TurbineError

SWAP_SIZE = 500
"""Records of the avrSWAP array (ROSCO reads far fewer)."""

MESSAGE_SIZE = 1000


def rosco_library() -> Path:
    """ROSCO's controller library: ``$SEMISUB_ROSCO_LIB``, else the ``rosco`` 2.10 package the set-up
    installs beside the environment (``.venv/rosco-2.10/rosco/lib/libdiscon.so``); refused naming
    both where neither exists."""
    given = os.environ.get("SEMISUB_ROSCO_LIB")
    path = Path(given) if given else Path(sys.prefix) / "rosco-2.10" / "rosco" / "lib" / "libdiscon.so"
    if not path.is_file():
        raise TurbineError(f"{path}: no controller library (set SEMISUB_ROSCO_LIB to a DISCON library, or run "
                           "`make`, which installs rosco 2.10.6 beside the environment)")
    return path


def _private_copy(lib: Path, folder: Path) -> Path:
    """A copy of ``lib`` in ``folder`` at the same depth below a mirror of its folder two levels up,
    whose other entries are links to the original's: a wheel's library finds its bundled ones
    (``$ORIGIN/../../rosco.libs``) from the copy as from the original."""
    root = lib.resolve().parents[2]
    rel = lib.resolve().relative_to(root)
    for entry in root.iterdir():
        if entry.name != rel.parts[0]:
            (folder / entry.name).symlink_to(entry)
    private = folder / rel
    private.parent.mkdir(parents=True)
    shutil.copyfile(lib, private)
    return private


class Discon:
    """One DISCON library bound to one controller input (its state lives in the library: one
    controller per process at a time, as OpenFAST loads it once per turbine)."""

    def __init__(self, library: str | os.PathLike, infile: str | os.PathLike, dt: float, blades: int = 3,
                 outname: str | os.PathLike = "semisub") -> None:
        if not (dt > 0 and math.isfinite(dt)):
            raise TurbineError(f"controller time step = {dt!r} s is not allowed: > 0")
        lib = Path(library)
        self.status, self._lib = 0, None
        if not lib.is_file():
            raise TurbineError(f"{lib}: no such controller library")
        # a private copy: ROSCO keeps its state in the library and refuses a second start in the
        # same loaded copy ("already been loaded"), so each controller gets its own
        # gfortran buffers the library's writes to standard output and flushes them whenever it likes;
        # unbuffered (read when libgfortran first loads), they go where _call points them: stderr
        os.environ.setdefault("GFORTRAN_UNBUFFERED_PRECONNECTED", "y")
        self._folder = tempfile.mkdtemp(prefix="semisub-discon-")
        private = _private_copy(lib, Path(self._folder))
        try:
            self._lib = ctypes.CDLL(str(private))
            self._entry = self._lib.DISCON
        except (OSError, AttributeError) as exc:
            self.close()
            raise TurbineError(f"{lib}: not a DISCON library that loads here ({exc})") from None
        self._entry.argtypes = [ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_int32), ctypes.c_char_p,
                                ctypes.c_char_p, ctypes.c_char_p]
        self.infile, self.dt, self.library = str(infile).encode(), float(dt), lib
        if not Path(infile).is_file():
            raise TurbineError(f"{infile}: no such controller input file")
        # each controller its own output name: the Fortran runtime the copies share keeps a file open
        # under that name until the controller's last call
        self.outname = str(Path(self._folder) / Path(outname).name if outname == "semisub" else outname).encode()
        self.swap = np.zeros(SWAP_SIZE, np.float32)
        self.swap[2], self.swap[60] = self.dt, blades
        self.swap[48], self.swap[49], self.swap[50] = MESSAGE_SIZE, len(self.infile), len(self.outname)
        self.status = 0

    def close(self) -> None:
        """The controller's last call (status −1: it closes its files), then the private copy unloaded
        and removed."""
        lib = getattr(self, "_lib", None)
        if lib is not None and self.status == 1:
            self.status = -1
            try:
                self._call()
            except TurbineError:
                pass
        if lib is not None:
            import _ctypes

            _ctypes.dlclose(lib._handle)
            self._lib = None
        shutil.rmtree(self._folder, ignore_errors=True)

    def __enter__(self) -> "Discon":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __call__(self, t: float, rotor_speed: float, gear_ratio: float, pitch: float, torque: float,
                 wind_speed: float, generator_efficiency: float = 1.0) -> tuple[float, float]:
        """One call at time ``t``: the measured state in, (blade pitch [rad], generator torque [N·m])
        commanded out; a library that reports a failure (aviFAIL < 0) is refused with its message."""
        s = self.swap
        s[0], s[1], s[2] = self.status, t, self.dt
        s[3] = s[32] = s[33] = pitch
        s[19], s[20] = rotor_speed * gear_ratio, rotor_speed
        s[22], s[26] = torque, wind_speed
        s[14] = rotor_speed * gear_ratio * torque * generator_efficiency
        s[52] = s[82] = 0.0
        self._call()
        self.status = 1
        return float(s[41]), float(s[46])

    def _call(self) -> None:
        """The library's entry, its own writes to standard output sent to standard error (stdout
        carries only what a command is asked for)."""
        s = self.swap
        s[0] = self.status
        fail = ctypes.c_int32(0)
        msg = ctypes.create_string_buffer(MESSAGE_SIZE)
        sys.stdout.flush()
        saved = os.dup(1)
        try:
            os.dup2(2, 1)
            self._entry(s.ctypes.data_as(ctypes.POINTER(ctypes.c_float)), ctypes.byref(fail), self.infile,
                        self.outname, msg)
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        text = msg.value.decode("utf-8", "replace").strip()
        if fail.value < 0:
            raise TurbineError(f"{self.library.name} with {self.infile.decode()}: the controller failed "
                               f"(aviFAIL = {fail.value}): {text or 'no message'}")


@dataclass(frozen=True)
class Settled:
    """Where the controller library holds the rotor in a steady wind, and how still it is there."""

    rotor_speed: float
    """[rad/s]"""
    pitch: float
    """[rad]"""
    generator_torque: float
    """[N·m]"""
    drift: float
    """the largest relative change of the rotor speed over the last tenth of the run"""


def settle(library: str | os.PathLike, infile: str | os.PathLike, table: PerformanceTable, radius: float,
           air_density: float, wind_speed: float, inertia: float, gear_ratio: float, *, start_speed: float,
           start_pitch: float = 0.0, gearbox_efficiency: float = 1.0, generator_efficiency: float = 1.0,
           dt: float = 0.01, duration: float = 300.0, outname: str | os.PathLike = "semisub") -> Settled:
    """The rotor under the controller library in a steady wind (module docstring), run for
    ``duration`` from ``start_speed`` [rad/s] and ``start_pitch`` [rad]: its state at the end; a rotor
    that leaves the table (it stalls or runs away) is refused."""
    with Discon(library, infile, dt, outname=outname) as ctrl:
        return _settle(ctrl, table, radius, air_density, wind_speed, inertia, gear_ratio, start_speed, start_pitch,
                       gearbox_efficiency, generator_efficiency, dt, duration)


def _settle(ctrl: Discon, table: PerformanceTable, radius: float, air_density: float, wind_speed: float,
            inertia: float, gear_ratio: float, start_speed: float, start_pitch: float, gearbox_efficiency: float,
            generator_efficiency: float, dt: float, duration: float) -> Settled:
    area = math.pi * radius**2
    omega, pitch, torque = float(start_speed), float(start_pitch), 0.0
    steps = int(round(duration / dt))
    history = np.empty(steps)
    for k in range(steps):
        pitch, torque = ctrl(k * dt, omega, gear_ratio, pitch, torque, wind_speed, generator_efficiency)
        lam = omega * radius / wind_speed
        if not table.within(lam, pitch):
            raise TurbineError(f"at {wind_speed:g} m/s the controller took the rotor to TSR {lam:.3g} and pitch "
                               f"{math.degrees(pitch):.3g}° at t = {k * dt:.1f} s, outside {table.source}: it does "
                               "not settle")
        q_aero = 0.5 * air_density * area * wind_speed**3 * table.coefficient("cp", lam, pitch) / omega
        omega += dt / inertia * (q_aero - gear_ratio * torque / gearbox_efficiency)
        history[k] = omega
    tail = history[-max(steps // 10, 1):]
    return Settled(float(omega), float(pitch), float(torque), float((tail.max() - tail.min()) / abs(tail.mean())))
