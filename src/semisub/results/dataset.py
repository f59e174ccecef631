"""The results of a run as an xarray Dataset (NetCDF), one variable per physical quantity.

Every variable carries ``units`` and ``long_name`` (one attribute table, as Capytaine does);
the design and provenance go into ``attrs`` (JSON strings where structured).
"""

from __future__ import annotations

import datetime as _dt
import json
from typing import Any

import numpy as np
import xarray as xr

from .._version import __version__
from ..conventions import dof_long_name, dof_unit, force_unit, velocity_unit
from ..run import SimulationResult


def run_dataset(result: SimulationResult, design_info: dict[str, Any], summary: dict[str, Any],
                config_json: str = "{}") -> xr.Dataset:
    """Time series of both runs, estimates, measurements, forces; design and configuration in attrs.

    Parameters
    ----------
    result : SimulationResult
    design_info, summary : dict  design and run summaries (stored as JSON attributes).
    config_json : str  the configuration that produced the run.

    Returns
    -------
    xarray.Dataset
    """
    d = result.design
    m = d.model
    names = m.eom.dof_names
    t = result.forces.t
    case = ["uncontrolled", "controlled"]
    data: dict[str, Any] = {}
    attrs: dict[str, dict[str, str]] = {}
    for k, dof in enumerate(names):
        disp = np.stack([result.displacement[c][k] for c in case])
        vel = np.stack([result.velocity[c][k] for c in case])
        data[dof] = (("case", "time"), disp)
        attrs[dof] = {"units": dof_unit(dof), "long_name": f"{dof_long_name(dof)} displacement"}
        data[f"{dof}_velocity"] = (("case", "time"), vel)
        attrs[f"{dof}_velocity"] = {"units": velocity_unit(dof), "long_name": f"{dof_long_name(dof)} velocity"}
        data[f"{dof}_estimated"] = (("time",), result.estimated_displacement[k])
        attrs[f"{dof}_estimated"] = {"units": dof_unit(dof), "long_name": f"observer estimate of {dof} displacement (controlled run)"}
        data[f"{dof}_velocity_estimated"] = (("time",), result.estimated_velocity_states[k])
        attrs[f"{dof}_velocity_estimated"] = {"units": velocity_unit(dof), "long_name": f"observer estimate of {dof} velocity (controlled run)"}
        data[f"control_force_{dof}"] = (("time",), result.control_force[k])
        attrs[f"control_force_{dof}"] = {"units": force_unit(dof), "long_name": f"control force on {dof} (controlled run)"}
        if k < m.eom.n_rigid:
            data[f"excitation_estimated_{dof}"] = (("time",), result.forces.estimated[k])
            attrs[f"excitation_estimated_{dof}"] = {"units": force_unit(dof), "long_name": f"estimated wave force on {dof} (Eq. 3.15)"}
            data[f"excitation_actual_{dof}"] = (("time",), result.forces.actual[k])
            attrs[f"excitation_actual_{dof}"] = {"units": force_unit(dof), "long_name": f"actual force on {dof}: estimated + unmodelled (Eq. 3.16)"}
    for k, s in enumerate(d.observer.sensors):
        data[f"measured_{s}_velocity"] = (("time",), result.measured[k])
        attrs[f"measured_{s}_velocity"] = {"units": velocity_unit(s), "long_name": f"measured {s} velocity with noise (controlled run)"}
        data[f"estimated_{s}_velocity"] = (("time",), result.estimated_measurement[k])
        attrs[f"estimated_{s}_velocity"] = {"units": velocity_unit(s), "long_name": f"observer estimate of the {s} velocity measurement"}
    data["wave_elevation"] = (("time",), result.forces.wave_elevation)
    attrs["wave_elevation"] = {"units": "m", "long_name": "wave elevation of the simulated segment (Eq. 3.1)"}
    ds = xr.Dataset(data, coords={"time": t, "case": case})
    ds["time"].attrs.update(units="s", long_name="time")
    ds["case"].attrs.update(long_name="uncontrolled or controlled run (same random draws)")
    for name, a in attrs.items():
        ds[name].attrs.update(a)
    ds.attrs.update({
        "title": "semisub single-segment IMSC simulation (dissertation Section 5.3)",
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
