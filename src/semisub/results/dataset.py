"""The results of a run as an xarray Dataset (NetCDF), one variable per physical quantity with a
``dof`` (or ``rigid_dof``, ``sensor``) dimension, as Capytaine's datasets have.

Every variable and coordinate carries ``units`` and ``long_name`` (one attribute table, as
Capytaine does; a variable over DOFs of mixed units names each, ``"surge: m; pitch: rad; …"``,
and the ``*_unit`` coordinates hold them per DOF); CF ``Conventions``, ``source`` and ``history``;
the design and provenance go into ``attrs`` (JSON strings where structured).  Written with zlib
compression (:data:`ENCODING`).
"""

from __future__ import annotations

import datetime as _dt
import json
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from .._version import __version__
from ..conventions import dof_unit, force_unit, units_by_dof, velocity_unit
from ..run import SimulationResult


ENCODING = {"zlib": True, "complevel": 5, "shuffle": True}
"""Compression of every numeric variable of a results file."""

SINGLE = ("displacement", "velocity", "estimated_displacement", "estimated_velocity")
"""Response records stored in single precision, rounded to 14 mantissa bits (relative error
≤ 3.1e-5, far below any model error); the controller's inputs and outputs (measurements, force
estimates, control forces) stay in double precision, rounded to 36 bits (≤ 7.3e-12), so that an
exported controller replays them to 1e-9.  Rounding the bits that carry no information is what
lets zlib compress the records (Klöwer et al. 2021, "bit rounding")."""

KEEP_BITS = {"float32": 14, "float64": 36}


def bitround(x: NDArray, dtype: str) -> NDArray:
    """``x`` as ``dtype`` with its mantissa rounded to :data:`KEEP_BITS` bits (round to nearest)."""
    a = np.ascontiguousarray(x, dtype=dtype)
    drop = {"float32": 23, "float64": 52}[dtype] - KEEP_BITS[dtype]
    ui = a.view(np.uint32 if dtype == "float32" else np.uint64)
    one = ui.dtype.type(1)
    half = ui.dtype.type(1) << ui.dtype.type(drop - 1)
    mask = ~((one << ui.dtype.type(drop)) - one)
    finite = np.isfinite(a)
    out = np.where(finite, ((ui + half) & mask), ui).astype(ui.dtype)
    return out.view(a.dtype)


def dataset_encoding(ds: xr.Dataset) -> dict[str, dict[str, Any]]:
    """``encoding`` for ``to_netcdf``: :data:`ENCODING` on numeric variables, float32 for :data:`SINGLE`."""
    out = {}
    for v in list(ds.data_vars) + (["time"] if "time" in ds.variables else []):
        if ds[v].dtype.kind in "fiuc":
            out[v] = dict(ENCODING, **({"dtype": "float32"} if v in SINGLE else {}))
    return out


def _dissertation(design) -> bool:
    from .report import is_dissertation_run

    return bool(is_dissertation_run(design))


def run_dataset(result: SimulationResult, design_info: dict[str, Any], summary: dict[str, Any],
                config_json: str = "{}") -> xr.Dataset:
    """Time series of both runs, estimates, measurements, forces; design and configuration in attrs.

    Parameters
    ----------
    result : SimulationResult
    design_info, summary : dict
        design and run summaries (stored as JSON attributes).
    config_json : str
        the configuration that produced the run.

    Returns
    -------
    xarray.Dataset
    """
    d = result.design
    m = d.model
    names = m.eom.dof_names
    nr = m.eom.n_rigid
    sensors = d.observer.sensors
    t = result.forces.t
    case = ["uncontrolled", "controlled"]

    data: dict[str, Any] = {
        "displacement": (("case", "dof", "time"), np.stack([result.displacement[c] for c in case])),
        "velocity": (("case", "dof", "time"), np.stack([result.velocity[c] for c in case])),
        "estimated_displacement": (("dof", "time"), result.estimated_displacement),
        "estimated_velocity": (("dof", "time"), result.estimated_velocity_states),
        "control_force": (("dof", "time"), result.control_force),
        "excitation_estimated": (("rigid_dof", "time"), result.forces.estimated[:nr]),
        "excitation_actual": (("rigid_dof", "time"), result.forces.actual[:nr]),
        "measured_velocity": (("sensor", "time"), result.measured),
        "wave_elevation": (("time",), result.forces.wave_elevation),
    }
    attrs = {
        "displacement": (units_by_dof(dof_unit, names), "displacement of each DOF"),
        "velocity": (units_by_dof(velocity_unit, names), "velocity of each DOF"),
        "estimated_displacement": (units_by_dof(dof_unit, names), "observer estimate of each DOF's displacement (controlled run)"),
        "estimated_velocity": (units_by_dof(velocity_unit, names), "observer estimate of each DOF's velocity (controlled run)"),
        "control_force": (units_by_dof(force_unit, names), "control force on each DOF (controlled run)"),
        "excitation_estimated": (units_by_dof(force_unit, names[:nr]), "estimated wave force on each rigid DOF (Eq. 3.15): the controller's force-estimate input"),
        "excitation_actual": (units_by_dof(force_unit, names[:nr]), "actual force on each rigid DOF: estimated + unmodelled (Eq. 3.16)"),
        "measured_velocity": (units_by_dof(velocity_unit, sensors), "measured velocity with noise (controlled run): the controller's measurement input"),
        "wave_elevation": ("m", "wave elevation of the simulated segment (Eq. 3.1)"),
    }
    acts = result.actuators
    if all(a.kind == "force" and a.ideal and a.force_limit is None and a.rate_limit is None for a in acts):
        acts = ()  # ideal forces on DOFs: their record is control_force itself
    coords_extra: dict[str, Any] = {}
    if acts:  # each actuator's force as delivered (after its dynamics and limits when simulated)
        b = np.column_stack([a.column for a in acts])
        u = result.delivered_force
        a_units = [force_unit(a.name) if a.kind == "force" else "N" for a in acts]
        data["actuator_force"] = (("actuator", "time"), u)
        attrs["actuator_force"] = (units_by_dof(lambda k: a_units[[a.name for a in acts].index(k)], [a.name for a in acts]),
                                   "force each actuator delivered (controlled run; after its dead time, bandwidth and "
                                   "limits)")
        data["actuator_column"] = (("dof", "actuator"), b)
        attrs["actuator_column"] = ("mixed: N/N on a translation, N·m/N on a rotation",
                                    "generalised force on each DOF per newton of each actuator (B)")
        nan = float("nan")
        for key, ln, unit in (("force_limit", "actuator force limit (NaN: none)", "N"),
                              ("rate_limit", "actuator rate limit (NaN: none)", "N/s"),
                              ("bandwidth", "actuator first-order bandwidth (NaN: instantaneous)", "rad/s"),
                              ("dead_time", "actuator dead time (control.dead_time and its own)", "s")):
            data[f"actuator_{key}"] = (("actuator",), np.array([nan if getattr(a, key) is None else float(getattr(a, key))
                                                                for a in acts]))
            attrs[f"actuator_{key}"] = (unit, ln)
        for key, values, ln in (("at_force_limit", result.at_force_limit, "fraction of the run at the force limit"),
                                ("at_rate_limit", result.at_rate_limit, "fraction of the run at the rate limit")):
            if values is not None:
                data[f"actuator_{key}"] = (("actuator",), np.asarray(values, float))
                attrs[f"actuator_{key}"] = ("1", ln)
        coords_extra = {"actuator": [a.name for a in acts], "actuator_kind": ("actuator", [a.kind for a in acts])}
    ds = xr.Dataset(data, coords={**coords_extra,
        "time": t, "case": case, "dof": list(names), "rigid_dof": list(names[:nr]), "sensor": list(sensors),
        "displacement_unit": ("dof", [dof_unit(x) for x in names]),
        "velocity_unit": ("dof", [velocity_unit(x) for x in names]),
        "force_unit": ("dof", [force_unit(x) for x in names])})
    for name in ds.data_vars:
        if ds[name].dtype.kind == "f":
            ds[name] = (ds[name].dims, bitround(ds[name].values, "float32" if name in SINGLE else "float64"))
    for name, (unit, ln) in attrs.items():
        ds[name].attrs.update(units=unit, long_name=ln)
    ds["time"].attrs.update(units="s", long_name="time", standard_name="time")
    ds["case"].attrs.update(units="1", long_name="uncontrolled or controlled run (same random draws)")
    if acts:
        ds["actuator"].attrs.update(units="1", long_name="actuator (a DOF force, a mass damper's stroke, a thruster)")
        ds["actuator_kind"].attrs.update(units="1", long_name="kind of each actuator")
    for c, ln in (("dof", "degree of freedom"), ("rigid_dof", "rigid degree of freedom (wave force)"),
                  ("sensor", "measured DOF velocity"), ("displacement_unit", "unit of each DOF's displacement"),
                  ("velocity_unit", "unit of each DOF's velocity"), ("force_unit", "unit of each DOF's force")):
        ds[c].attrs.update(units="1", long_name=ln)
    ds.attrs.update({
        "title": "semisub single-segment IMSC simulation" + (" (dissertation Section 5.3)" if _dissertation(d) else ""),
        "Conventions": "CF-1.10",
        "source": f"semisub {__version__}: design model of segment {m.segment}, modal observer and IMSC (Chapters 2-4)",
        "history": f"{_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')} semisub run (semisub {__version__})",
        "semisub_version": __version__,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "segment": m.segment,
        "center_frequency_rad_per_s": m.omega,
        "wave_amplitude_m": m.amplitude,
        "random_phase_rad": result.forces.random_phase,
        "seed": m.settings.seed,
        "time_step_s": result.time_step,
        "config_json": config_json,
        "design_json": json.dumps(design_info),
        "summary_json": json.dumps(summary),
    })
    return ds
