"""Read and write tabulated hydrodynamics in Capytaine's xarray conventions (NetCDF).

Variables: ``added_mass`` and ``radiation_damping`` over (``omega``, ``radiating_dof``,
``influenced_dof``), ``excitation_force`` over (``omega``, ``influenced_dof``) (optionally
``wave_direction``, of which 0 rad is taken), ``hydrostatic_stiffness`` over
(``influenced_dof``, ``radiating_dof``) or (``radiating_dof``, ``influenced_dof``).  DOF names are
Capytaine's ``Surge … Yaw`` (any case).  Complex excitation is stored split over a ``complex``
dimension (``re``, ``im``) as Capytaine's ``separate_complex_values`` does.

Capytaine's convention is a wave ``η = Re(a e^{−iωt})`` at the origin and a force
``F = Re(X a e^{−iωt})``; semisub's (Eqs. 3.1, 3.15) is a wave ``h sin(ωt + ρ)`` and a force
``|X| h sin(ωt + arg X + ρ)``, i.e. the phase of the force relative to the wave.  Writing the
wave as ``a = h e^{−i(ρ − π/2)}`` gives ``F = h|X_c| sin(ωt + ρ − arg X_c)``, so
``X_semisub = conj(X_capytaine)``.  A file written by :func:`write_hydrodynamics` carries
``attrs['excitation_convention'] = 'capytaine'`` too, so both read the same way.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from ..conventions import RIGID_DOFS
from ..errors import HydrodynamicsError
from ..fileio import write_netcdf_atomic
from .coefficients import TabulatedHydrodynamics

_CAPY_NAMES = {d: d.capitalize() for d in RIGID_DOFS}


def _merge_complex(ds: xr.Dataset) -> xr.Dataset:
    if "complex" in ds.dims:
        out = ds.copy()
        for name, var in ds.data_vars.items():
            if "complex" in var.dims:
                out[name] = var.sel(complex="re") + 1j * var.sel(complex="im")
        return out.drop_dims("complex") if "complex" in out.dims else out
    return ds


def _dof_index(values) -> list[int]:
    names = [str(v).lower() for v in values]
    unknown = [n for n in names if n not in RIGID_DOFS]
    if unknown:
        raise HydrodynamicsError(
            f"hydrodynamics file DOF {unknown[0]!r} is not a rigid DOF: allowed are "
            f"{', '.join(RIGID_DOFS)}"
        )
    return [RIGID_DOFS.index(n) for n in names]


def hydrodynamics_from_dataset(ds: xr.Dataset, source: str = "file") -> TabulatedHydrodynamics:
    """Convert a Capytaine-convention dataset into :class:`TabulatedHydrodynamics`.

    DOFs absent from the dataset are filled with zeros and left out of ``present``, so that
    :meth:`TabulatedHydrodynamics.available` refuses a model that asks for them.
    """
    ds = _merge_complex(ds)
    for name in ("added_mass", "radiation_damping", "excitation_force"):
        if name not in ds:
            raise HydrodynamicsError(f"hydrodynamics file has no variable {name!r}")
    ds = ds.sortby("omega")
    w = np.asarray(ds["omega"].values, dtype=float)
    nf = w.size
    ma = np.zeros((nf, 6, 6))
    ca = np.zeros((nf, 6, 6))
    ex = np.zeros((nf, 6), dtype=complex)
    kr = np.zeros((6, 6))
    am = ds["added_mass"].transpose("omega", "radiating_dof", "influenced_dof")
    rd = ds["radiation_damping"].transpose("omega", "radiating_dof", "influenced_dof")
    ri = _dof_index(am["radiating_dof"].values)
    ii = _dof_index(am["influenced_dof"].values)
    # Our matrices are indexed [influenced (equation), radiating (motion)].
    ma[np.ix_(range(nf), ii, ri)] = np.swapaxes(am.values, 1, 2).real
    ca[np.ix_(range(nf), ii, ri)] = np.swapaxes(rd.values, 1, 2).real
    fx = ds["excitation_force"]
    if "wave_direction" in fx.dims:
        fx = fx.sel(wave_direction=0.0, method="nearest")
    fx = fx.transpose("omega", "influenced_dof")
    ex[:, _dof_index(fx["influenced_dof"].values)] = np.conj(fx.values)
    if "hydrostatic_stiffness" in ds:
        hs = ds["hydrostatic_stiffness"]
        dims = [d for d in hs.dims if d in ("influenced_dof", "radiating_dof")]
        hs = hs.transpose(*dims)
        if dims == ["influenced_dof", "radiating_dof"]:
            kr[np.ix_(_dof_index(hs[dims[0]].values), _dof_index(hs[dims[1]].values))] = hs.values
        else:
            kr[np.ix_(_dof_index(hs[dims[1]].values), _dof_index(hs[dims[0]].values))] = hs.values.T
    have = set(ri) & set(ii)
    return TabulatedHydrodynamics(omega=w, added_mass_table=ma, damping_table=ca,
                                  excitation_table=ex, stiffness=kr, source=source,
                                  present=tuple(d for k, d in enumerate(RIGID_DOFS) if k in have))


def dataset_from_hydrodynamics(h: TabulatedHydrodynamics) -> xr.Dataset:
    """The inverse of :func:`hydrodynamics_from_dataset` (complex split for NetCDF)."""
    names = [_CAPY_NAMES[d] for d in RIGID_DOFS]
    capy_ex = np.conj(h.excitation_table)
    ds = xr.Dataset(
        {
            "added_mass": (("omega", "radiating_dof", "influenced_dof"),
                           np.swapaxes(h.added_mass_table, 1, 2)),
            "radiation_damping": (("omega", "radiating_dof", "influenced_dof"),
                                  np.swapaxes(h.damping_table, 1, 2)),
            "excitation_force": (("complex", "omega", "influenced_dof"),
                                 np.stack([capy_ex.real, capy_ex.imag])),
            "hydrostatic_stiffness": (("influenced_dof", "radiating_dof"), h.stiffness),
        },
        coords={"omega": h.omega, "radiating_dof": names, "influenced_dof": names,
                "complex": ["re", "im"]},
        attrs={"excitation_convention": "capytaine", "source": h.source},
    )
    ds["omega"].attrs.update(units="rad/s", long_name="angular frequency")
    ds["added_mass"].attrs.update(units="kg | kg·m | kg·m²", long_name="added mass")
    ds["radiation_damping"].attrs.update(units="N·s/m | N·s | N·m·s", long_name="radiation damping")
    ds["excitation_force"].attrs.update(units="N/m | N·m/m", long_name="excitation force per unit wave amplitude (Re(X e^{-iωt}))")
    ds["hydrostatic_stiffness"].attrs.update(units="N/m | N | N·m/rad", long_name="hydrostatic stiffness")
    return ds


def read_hydrodynamics(path: str | os.PathLike) -> TabulatedHydrodynamics:
    """Load a NetCDF file of hydrodynamic coefficients; one-line errors on failure."""
    p = Path(path)
    if not p.is_file():
        raise HydrodynamicsError(f"file = {str(p)!r} does not exist")
    try:
        with xr.open_dataset(p, engine="h5netcdf") as ds:
            ds.load()
            return hydrodynamics_from_dataset(ds, source="file")
    except HydrodynamicsError:
        raise
    except Exception as exc:  # noqa: BLE001 - any reader failure is a bad file
        raise HydrodynamicsError(
            f"file = {str(p)!r} is not a readable hydrodynamics NetCDF: {exc}"
        ) from None


def write_hydrodynamics(h: TabulatedHydrodynamics, path: str | os.PathLike) -> Path:
    """Save tabulated coefficients as NetCDF (atomic write)."""
    return write_netcdf_atomic(dataset_from_hydrodynamics(h), path)
