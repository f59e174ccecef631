"""Files of ``semisub export``: NetCDF (one group per system), MATLAB ``.mat`` and JSON.

NetCDF: groups ``plant``, ``plant_discrete``, ``controller`` (variables ``A (state, state_from)``,
``B (state, input)``, ``C (output, state)``, ``D (output, input)``; coordinates the signal names,
their units as ``*_units`` variables; ``dt`` = 0 for the continuous plant), ``radiation`` (BEMIO
layout) and the root (the closed-loop reference eigenvalues, the gains as JSON).  ``.mat``: one
struct per system with the same fields (``scipy.io.loadmat(..., simplify_cells=True)`` gives
dicts).  JSON: the same, arrays as nested lists.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .._version import __version__
from ..export import Export, NamedSystem
from ..fileio import atomic_path, write_json_atomic

FORMATS = ("netcdf", "mat", "json")
SUFFIX = {"netcdf": ".nc", "mat": ".mat", "json": ".json"}
CONVENTIONS = "CF-1.10"


def system_dataset(s: NamedSystem) -> xr.Dataset:
    """One named system as a Dataset (see the module docstring)."""
    ds = xr.Dataset(
        {"A": (("state", "state_from"), s.a), "B": (("state", "input"), s.b),
         "C": (("output", "state"), s.c), "D": (("output", "input"), s.d),
         "state_units": (("state",), np.array(s.state_units, dtype=object)),
         "input_units": (("input",), np.array(s.input_units, dtype=object)),
         "output_units": (("output",), np.array(s.output_units, dtype=object))},
        coords={"state": np.array(s.states, dtype=object), "state_from": np.array(s.states, dtype=object),
                "input": np.array(s.inputs, dtype=object), "output": np.array(s.outputs, dtype=object)})
    what = "discrete, x(k+1) = A x(k) + B u(k)" if s.dt is not None else "continuous, dx/dt = A x + B u"
    for v, ln in (("A", f"state matrix ({what})"), ("B", "input matrix"), ("C", "output matrix, y = C x + D u"),
                  ("D", "feedthrough matrix")):
        ds[v].attrs.update(long_name=ln, units="mixed: output unit / input unit (see *_units)")
    for v in ("state_units", "input_units", "output_units"):
        ds[v].attrs.update(long_name=f"unit of each {v.split('_')[0]}", units="1")
    for c in ("state", "state_from", "input", "output"):
        ds[c].attrs.update(long_name=f"{c.replace('_', ' ')} name", units="1")
    ds.attrs.update(name=s.name, dt=0.0 if s.dt is None else s.dt, description=s.description,
                    Conventions=CONVENTIONS)
    return ds


def _radiation_dataset(r: dict[str, Any]) -> xr.Dataset:
    ds = xr.Dataset(
        {"ss_A": (("dof_i", "dof_j", "rad_state", "rad_state_from"), r["ss_A"]),
         "ss_B": (("dof_i", "dof_j", "rad_state"), r["ss_B"]), "ss_C": (("dof_i", "dof_j", "rad_state"), r["ss_C"]),
         "ss_D": (("dof_i", "dof_j"), r["ss_D"]), "ss_O": (("dof_i", "dof_j"), r["ss_O"]),
         "M_inf": (("dof_i", "dof_j"), r["M_inf"])},
        coords={"dof_i": np.array(r["dofs"], dtype=object), "dof_j": np.array(r["dofs"], dtype=object)})
    for v, ln, u in (("ss_A", "radiation state matrix per DOF pair (BEMIO ss_A)", "1/s"),
                     ("ss_B", "radiation input vector per DOF pair (BEMIO ss_B), input: velocity of dof_j", "1"),
                     ("ss_C", "radiation output vector per DOF pair (BEMIO ss_C), output: force on dof_i", "mixed"),
                     ("ss_D", "radiation feedthrough per DOF pair (BEMIO ss_D)", "mixed"),
                     ("ss_O", "order of each pair's realisation (BEMIO ss_O)", "1"),
                     ("M_inf", "added mass at infinite frequency", "mixed: kg, kg·m, kg·m²")):
        ds[v].attrs.update(long_name=ln, units=u)
    for c in ("dof_i", "dof_j"):
        ds[c].attrs.update(long_name="rigid DOF", units="1")
    ds.attrs.update(r2_kernel=r["r2_kernel"], r2_damping=r["r2_damping"], Conventions=CONVENTIONS,
                    description="F_rad,i = −Σ_j C_ij ξ_ij, dξ_ij/dt = A_ij ξ_ij + B_ij u̇_j (Cummins, state space)")
    return ds


def _root(e: Export, config_json: str) -> xr.Dataset:
    ev = e.closed_loop_eigenvalues
    ds = xr.Dataset({"closed_loop_eigenvalue_real": (("eigenvalue",), ev.real),
                     "closed_loop_eigenvalue_imag": (("eigenvalue",), ev.imag)},
                    coords={"eigenvalue": np.arange(ev.size)})
    ds["closed_loop_eigenvalue_real"].attrs.update(units="1", long_name="discrete closed loop (plant + controller) eigenvalue, real part")
    ds["closed_loop_eigenvalue_imag"].attrs.update(units="1", long_name="discrete closed loop eigenvalue, imaginary part")
    ds["eigenvalue"].attrs.update(units="1", long_name="eigenvalue index")
    ds.attrs.update(title="semisub exported plant and controller", Conventions=CONVENTIONS,
                    source=f"semisub {__version__}", history=f"semisub export (semisub {__version__})",
                    time_step_s=e.time_step, gains_json=json.dumps(e.gains), config_json=config_json,
                    **{k: v for k, v in e.attrs.items()})
    return ds


def _cells(obj: Any) -> Any:
    """Lists of strings as MATLAB cell arrays (an object array), not a blank-padded char matrix."""
    if isinstance(obj, dict):
        return {k: _cells(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)) and obj and all(isinstance(v, str) for v in obj):
        cell = np.empty((len(obj),), dtype=object)
        cell[:] = list(obj)
        return cell
    return obj


def _mat_dict(e: Export, config_json: str = "{}") -> dict[str, Any]:
    out: dict[str, Any] = {k: _cells(s.as_dict()) for k, s in e.systems().items()}
    out["config_json"] = config_json
    out["attributes"] = {k: str(v) for k, v in e.attrs.items()}  # provenance: data files' SHA-256, …
    out["closed_loop_eigenvalues"] = e.closed_loop_eigenvalues
    out["time_step"] = e.time_step
    out["gains_json"] = json.dumps(e.gains)
    if e.radiation is not None:
        out["radiation"] = _cells(dict(e.radiation))
    return out


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        if np.iscomplexobj(obj):
            return {"real": obj.real.tolist(), "imag": obj.imag.tolist()}
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def write_export(e: Export, folder: Path, fmt: str = "netcdf", config_json: str = "{}") -> Path:
    """Write ``e`` as ``folder/export.<nc|mat|json>`` (atomically) and return the path."""
    path = Path(folder) / f"export{SUFFIX[fmt]}"
    if fmt == "netcdf":
        with atomic_path(path) as tmp:
            enc = lambda ds: {v: {"zlib": True, "complevel": 4} for v in ds.data_vars if ds[v].dtype != object}  # noqa: E731
            root = _root(e, config_json)
            root.to_netcdf(tmp, mode="w", engine="h5netcdf", encoding=enc(root))
            for name, s in e.systems().items():
                ds = system_dataset(s)
                ds.to_netcdf(tmp, mode="a", group=name, engine="h5netcdf", encoding=enc(ds))
            if e.radiation is not None:
                ds = _radiation_dataset(e.radiation)
                ds.to_netcdf(tmp, mode="a", group="radiation", engine="h5netcdf", encoding=enc(ds))
        return path
    if fmt == "mat":
        from scipy import io

        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:
                io.savemat(fh, _mat_dict(e, config_json), do_compression=True, long_field_names=True)
        return path
    return write_json_atomic(path, _jsonable(_mat_dict(e, config_json)))


def read_system(path: str | Path, name: str) -> NamedSystem:
    """A named system back from an ``export.nc`` (for checks; the formats are plain)."""
    with xr.open_dataset(path, group=name, engine="h5netcdf") as ds:
        dt = float(ds.attrs["dt"])
        return NamedSystem(name, ds["A"].values, ds["B"].values, ds["C"].values, ds["D"].values,
                           None if dt == 0 else dt, tuple(ds["state"].values), tuple(ds["input"].values),
                           tuple(ds["output"].values), tuple(ds["state_units"].values),
                           tuple(ds["input_units"].values), tuple(ds["output_units"].values),
                           ds.attrs.get("description", ""))
