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


def _dof_name(value) -> str:
    """``Surge``, ``surge`` or a body-prefixed ``platform__Surge`` → ``surge``."""
    return str(value).split("__")[-1].lower()


def _dof_index(values) -> list[int]:
    bodies = {str(v).split("__")[0] for v in values if "__" in str(v)}
    if len(bodies) > 1:
        raise HydrodynamicsError(
            f"hydrodynamics file describes several bodies ({', '.join(sorted(bodies))}): semisub models one "
            "rigid platform; give a dataset of that body alone"
        )
    names = [_dof_name(v) for v in values]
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
    ds = _omega_dimension(ds).sortby("omega")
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


FREQUENCY_DIMS = ("omega", "freq", "period", "wavenumber", "wavelength")


def _omega_dimension(ds: xr.Dataset) -> xr.Dataset:
    """Capytaine's main frequency coordinate may be any of ``FREQUENCY_DIMS``; make it ω [rad/s]."""
    if "omega" in ds.dims:
        return ds
    dim = next((d for d in FREQUENCY_DIMS if d in ds.dims), None)
    if dim is None:
        raise HydrodynamicsError(f"hydrodynamics file has no frequency dimension: expected one of {', '.join(FREQUENCY_DIMS)}")
    if "omega" in ds.coords:
        omega = np.asarray(ds["omega"].values, float)
    elif dim == "freq":
        omega = 2 * np.pi * np.asarray(ds["freq"].values, float)
    elif dim == "period":
        omega = 2 * np.pi / np.asarray(ds["period"].values, float)
    else:
        raise HydrodynamicsError(f"hydrodynamics file is over {dim!r} without an 'omega' coordinate: the "
                                 "dispersion relation needs the depth; save the dataset with omega")
    out = ds.drop_vars([c for c in ("omega",) if c in ds.coords])
    return out.assign_coords(omega=(dim, omega)).swap_dims({dim: "omega"})


def rotation_center(ds: xr.Dataset) -> tuple[float, float, float] | None:
    """The dataset's ``rotation_center`` (Capytaine: over (body, space_coordinate)), or None."""
    if "rotation_center" not in ds.coords and "rotation_center" not in ds:
        return None
    rc = np.asarray(ds["rotation_center"].values, float).reshape(-1, 3)
    if not np.all(np.isfinite(rc[0])):
        return None
    return tuple(float(v) for v in rc[0])


def moved_to(h: TabulatedHydrodynamics, offset, *, rho: float, g: float, volume: float | None,
             weight_mass: float = 0.0) -> TabulatedHydrodynamics:
    """Coefficients about P moved to O, with ``offset`` = P − O [m].

    Radiation and excitation transform with the rigid shift J (``structure.rigid.shift_matrix``):
    ``A_O = Jᵀ A_P J``, ``X_O = Jᵀ X_P``.  The hydrostatic matrix does too for its waterplane terms,
    but the moment arm of the buoyancy ρgV (and of a weight m g held in the data) changes with
    the point: ``ΔC₄₄ = ΔC₅₅ = g (ρV − m) d_z``, ``ΔC₄₆ = −g (ρV − m) d_x``, ``ΔC₅₆ = −g (ρV − m) d_y``
    (``docs/theory.md``).  V is needed only when the data have a hydrostatic matrix.
    """
    from ..structure.rigid import shift_matrix

    d = np.asarray(offset, float)
    if np.allclose(d, 0.0):
        return h
    j = shift_matrix(d)
    am = np.einsum("ki,fkl,lj->fij", j, h.added_mass_table, j)
    bd = np.einsum("ki,fkl,lj->fij", j, h.damping_table, j)
    ex = h.excitation_table @ j
    k = j.T @ h.stiffness @ j
    if np.any(h.stiffness):
        if volume is None:
            raise HydrodynamicsError(
                "moving the hydrostatic stiffness to platform.reference_point needs the displaced volume: set "
                "platform.displaced_volume (or save the dataset with Capytaine's hydrostatics, disp_mass)"
            )
        net = g * (rho * volume - weight_mass)
        k[3, 3] += net * d[2]
        k[4, 4] += net * d[2]
        k[3, 5] -= net * d[0]
        k[4, 5] -= net * d[1]
    return type(h)(omega=h.omega, added_mass_table=am, damping_table=bd, excitation_table=ex, stiffness=k,
                   source=h.source, present=h.present)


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


def read_hydrodynamics(path: str | os.PathLike, *, move_to=None, rho: float = 1025.0, g: float = 9.81,
                       volume: float | None = None, weight_mass: float = 0.0) -> TabulatedHydrodynamics:
    """Load a NetCDF file of hydrodynamic coefficients; one-line errors on failure.

    ``move_to``: the model's reference point in the data's frame; the coefficients are moved there
    from the dataset's ``rotation_center`` (or the frame's origin) with :func:`moved_to`.  None:
    taken as they are.
    """
    p = Path(path)
    if not p.is_file():
        raise HydrodynamicsError(f"file = {str(p)!r} does not exist")
    try:
        with xr.open_dataset(p, engine="h5netcdf") as ds:
            ds.load()
            h = hydrodynamics_from_dataset(ds, source="file")
            centre = rotation_center(ds)
            if volume is None and "disp_volume" in ds:
                volume = float(np.asarray(ds["disp_volume"].values).ravel()[0])
            elif volume is None and "disp_mass" in ds:  # Capytaine's hydrostatics: ρV
                volume = float(np.asarray(ds["disp_mass"].values).ravel()[0]) / float(np.asarray(ds["rho"].values).ravel()[0])
    except HydrodynamicsError:
        raise
    except Exception as exc:  # noqa: BLE001 - any reader failure is a bad file
        raise HydrodynamicsError(
            f"file = {str(p)!r} is not a readable hydrodynamics NetCDF: {exc}"
        ) from None
    if move_to is None:
        return h
    offset = np.asarray(centre if centre is not None else (0.0, 0.0, 0.0)) - np.asarray(move_to, float)
    return moved_to(h, offset, rho=rho, g=g, volume=volume, weight_mass=weight_mass)


def write_hydrodynamics(h: TabulatedHydrodynamics, path: str | os.PathLike) -> Path:
    """Save tabulated coefficients as NetCDF (atomic write)."""
    return write_netcdf_atomic(dataset_from_hydrodynamics(h), path)
