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


def _dof_index(values, where: str = "hydrodynamics file", coord: str = "DOF") -> list[int]:
    bodies = {str(v).split("__")[0] for v in values if "__" in str(v)}
    if len(bodies) > 1:
        raise HydrodynamicsError(
            f"{where} describes several bodies ({', '.join(sorted(bodies))}): semisub models one "
            "rigid platform; give a dataset of that body alone"
        )
    names = [_dof_name(v) for v in values]
    unknown = [n for n in names if n not in RIGID_DOFS]
    if unknown:
        raise HydrodynamicsError(
            f"{where} {coord} {unknown[0]!r} is not a rigid DOF: allowed are "
            f"{', '.join(RIGID_DOFS)}"
        )
    if len(set(names)) != len(names):
        twice = next(n for n in names if names.count(n) > 1)
        raise HydrodynamicsError(f"{where} {coord} lists {twice!r} twice")
    return [RIGID_DOFS.index(n) for n in names]


VARIABLES = {
    "added_mass": ("omega", "radiating_dof", "influenced_dof"),
    "radiation_damping": ("omega", "radiating_dof", "influenced_dof"),
    "excitation_force": ("omega", "influenced_dof"),
    "hydrostatic_stiffness": ("influenced_dof", "radiating_dof"),
}
"""Every variable a hydrodynamics dataset must hold, with its dimensions (any order)."""

HEADING_TOLERANCE = 1e-9
"""[rad] How close to 0 a dataset's ``wave_direction`` must be to be taken as the head sea."""


def _only_dims(var: xr.DataArray, name: str, dims: tuple[str, ...], where: str) -> xr.DataArray:
    """``var`` over exactly ``dims`` (extra dimensions of length 1 are squeezed, longer ones refused)."""
    extra = [d for d in var.dims if d not in dims]
    for d in extra:
        if var.sizes[d] != 1:
            raise HydrodynamicsError(f"{where}: {name} varies over {d!r} ({var.sizes[d]} values): semisub takes one "
                                     f"value of it; select one (ds.sel({d}=…)) and save that")
        var = var.isel({d: 0})
    missing = [d for d in dims if d not in var.dims]
    if missing:
        raise HydrodynamicsError(f"{where}: {name} has no {missing[0]!r} dimension (it is over {', '.join(var.dims)})")
    return var.transpose(*dims)


def _check_values(var: xr.DataArray, name: str, where: str) -> None:
    """Finite everywhere, or a one-line error naming the variable and the coordinates of the first gap."""
    vals = np.asarray(var.values)
    bad = ~np.isfinite(vals)
    if bad.any():
        at = np.argwhere(bad)[0]
        coords = ", ".join(f"{d} = {_coord_text(var[d].values[k])}" for d, k in zip(var.dims, at) if d in var.coords)
        raise HydrodynamicsError(f"{where}: {name} is NaN or infinite at {coords or 'an entry'} "
                                 f"({int(bad.sum())} entries): every coefficient must be given")


def _coord_text(v) -> str:
    return f"{float(v):.6g}" if np.issubdtype(np.asarray(v).dtype, np.number) else str(v)


def _head_sea(fx: xr.DataArray, where: str) -> xr.DataArray:
    if "wave_direction" not in fx.dims:
        return fx
    dirs = np.asarray(fx["wave_direction"].values, float)
    off = np.abs(np.angle(np.exp(1j * dirs)))
    if off.min() > HEADING_TOLERANCE:
        shown = ", ".join(f"{np.rad2deg(d):g}" for d in dirs[:8])
        raise HydrodynamicsError(f"{where} has no wave_direction 0 (head seas along +x): its directions are "
                                 f"{shown} deg; semisub's waves travel along +x: solve or save the data at 0")
    return fx.isel(wave_direction=int(np.argmin(off)))


def hydrodynamics_from_dataset(ds: xr.Dataset, source: str = "file", where: str | None = None) -> TabulatedHydrodynamics:
    """Convert a Capytaine-convention dataset into :class:`TabulatedHydrodynamics`, completely or not at all.

    Every variable of :data:`VARIABLES` is required and must be finite; a DOF coordinate may not
    repeat; added mass and damping must be over the same DOFs; the excitation must cover every
    DOF radiated; a ``wave_direction`` of 0 must be present (head seas); a frequency may not repeat.
    DOFs absent from the dataset are left out of ``present``, so that
    :meth:`TabulatedHydrodynamics.available` refuses a model that asks for them.

    ``where`` names the data in messages (the file); each error is one line.
    """
    where = where or "hydrodynamics file"
    ds = _merge_complex(ds)
    for name in VARIABLES:
        if name not in ds:
            raise HydrodynamicsError(f"{where} has no variable {name!r}"
                                     + (": without it the platform would have no restoring"
                                        if name == "hydrostatic_stiffness" else ""))
    ds = _omega_dimension(ds, where)
    w = np.asarray(ds["omega"].values, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise HydrodynamicsError(f"{where}: its frequencies must be finite and > 0 (found {w[~(np.isfinite(w) & (w > 0))][0]:g} rad/s)")
    if np.unique(w).size != w.size:
        raise HydrodynamicsError(f"{where} gives frequency {w[np.argmax(np.bincount(np.unique(w, return_inverse=True)[1]))]:g} "
                                 "rad/s twice: each frequency once")
    ds = ds.sortby("omega")
    w = np.asarray(ds["omega"].values, dtype=float)
    nf = w.size
    ma = np.zeros((nf, 6, 6))
    ca = np.zeros((nf, 6, 6))
    ex = np.zeros((nf, 6), dtype=complex)
    kr = np.zeros((6, 6))
    am = _only_dims(ds["added_mass"], "added_mass", VARIABLES["added_mass"], where)
    rd = _only_dims(ds["radiation_damping"], "radiation_damping", VARIABLES["radiation_damping"], where)
    fx = _only_dims(_head_sea(ds["excitation_force"], where), "excitation_force", VARIABLES["excitation_force"], where)
    hs = _only_dims(ds["hydrostatic_stiffness"], "hydrostatic_stiffness", VARIABLES["hydrostatic_stiffness"], where)
    for name, var in (("added_mass", am), ("radiation_damping", rd), ("excitation_force", fx),
                      ("hydrostatic_stiffness", hs)):
        _check_values(var, name, where)
    ri = _dof_index(am["radiating_dof"].values, where, "radiating_dof")
    ii = _dof_index(am["influenced_dof"].values, where, "influenced_dof")
    if (_dof_index(rd["radiating_dof"].values, where, "radiating_dof") != ri
            or _dof_index(rd["influenced_dof"].values, where, "influenced_dof") != ii):
        raise HydrodynamicsError(f"{where}: added_mass and radiation_damping are over different DOFs")
    # Our matrices are indexed [influenced (equation), radiating (motion)].
    ma[np.ix_(range(nf), ii, ri)] = np.swapaxes(am.values, 1, 2).real
    ca[np.ix_(range(nf), ii, ri)] = np.swapaxes(rd.values, 1, 2).real
    fi = _dof_index(fx["influenced_dof"].values, where, "excitation_force influenced_dof")
    have = set(ri) & set(ii)
    lacking = [RIGID_DOFS[d] for d in sorted(have) if d not in fi]
    if lacking:
        raise HydrodynamicsError(f"{where}: excitation_force lacks {', '.join(lacking)}, which the radiation data "
                                 "describe")
    ex[:, fi] = np.conj(fx.values)
    kr[np.ix_(_dof_index(hs["influenced_dof"].values, where, "hydrostatic_stiffness influenced_dof"),
              _dof_index(hs["radiating_dof"].values, where, "hydrostatic_stiffness radiating_dof"))] = hs.values.real
    return TabulatedHydrodynamics(omega=w, added_mass_table=ma, damping_table=ca,
                                  excitation_table=ex, stiffness=kr, source=source,
                                  present=tuple(d for k, d in enumerate(RIGID_DOFS) if k in have))


FREQUENCY_DIMS = ("omega", "freq", "period", "wavenumber", "wavelength")


def _omega_dimension(ds: xr.Dataset, where: str = "hydrodynamics file") -> xr.Dataset:
    """Capytaine's main frequency coordinate may be any of ``FREQUENCY_DIMS``; make it ω [rad/s]."""
    if "omega" in ds.dims:
        return ds
    dim = next((d for d in FREQUENCY_DIMS if d in ds.dims), None)
    if dim is None:
        raise HydrodynamicsError(f"{where} has no frequency dimension: expected one of {', '.join(FREQUENCY_DIMS)}")
    if "omega" in ds.coords:
        omega = np.asarray(ds["omega"].values, float)
    elif dim == "freq":
        omega = 2 * np.pi * np.asarray(ds["freq"].values, float)
    elif dim == "period":
        omega = 2 * np.pi / np.asarray(ds["period"].values, float)
    else:
        raise HydrodynamicsError(f"{where} is over {dim!r} without an 'omega' coordinate: the "
                                 "dispersion relation needs the depth; save the dataset with omega")
    out = ds.drop_vars([c for c in ("omega",) if c in ds.coords])
    return out.assign_coords(omega=(dim, omega)).swap_dims({dim: "omega"})


def rotation_center(ds: xr.Dataset, where: str = "hydrodynamics file") -> tuple[float, float, float] | None:
    """The dataset's ``rotation_center`` (Capytaine: over (body, space_coordinate)), or None when it has none.

    A centre that is present but not three finite numbers is refused: taking it as the origin
    would move the data by that distance without a word.
    """
    if "rotation_center" not in ds.coords and "rotation_center" not in ds:
        return None
    rc = np.asarray(ds["rotation_center"].values, float).ravel()
    if rc.size != 3 or not np.all(np.isfinite(rc)):
        raise HydrodynamicsError(f"{where}: rotation_center = {rc.tolist()} is not allowed: it must be three finite "
                                 "coordinates [m] (the point the coefficients are about)")
    return tuple(float(v) for v in rc)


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
    """Load a NetCDF file of hydrodynamic coefficients; one-line errors naming the file on failure.

    ``move_to``: the model's reference point in the data's frame; the coefficients are moved there
    from the dataset's ``rotation_center`` with :func:`moved_to`; a dataset without one is refused
    (the point its coefficients are about is unknown).  None: taken as they are.
    """
    p = Path(path)
    if p.is_dir():
        raise HydrodynamicsError(f"file = {str(p)!r} is a folder: give the coefficients' file (.nc)")
    if not p.is_file():
        raise HydrodynamicsError(f"file = {str(p)!r} does not exist")
    where = f"hydrodynamics.file {str(p)!r}"
    try:
        with xr.open_dataset(p, engine="h5netcdf") as ds:
            ds.load()
    except Exception as exc:  # noqa: BLE001 - any reader failure is a bad file
        raise HydrodynamicsError(
            f"file = {str(p)!r} is not a readable hydrodynamics NetCDF: {str(exc).splitlines()[0][:120] if str(exc) else type(exc).__name__}"
        ) from None
    h = hydrodynamics_from_dataset(ds, source="file", where=where)
    centre = rotation_center(ds, where)
    if volume is None and "disp_volume" in ds:
        volume = float(np.asarray(ds["disp_volume"].values).ravel()[0])
    elif volume is None and "disp_mass" in ds and "rho" in ds:  # Capytaine's hydrostatics: ρV
        volume = float(np.asarray(ds["disp_mass"].values).ravel()[0]) / float(np.asarray(ds["rho"].values).ravel()[0])
    if volume is not None and not (np.isfinite(volume) and volume > 0):
        raise HydrodynamicsError(f"{where}: its displaced volume {volume:g} m³ is not allowed: must be finite and > 0")
    if move_to is None:
        return h
    if centre is None:
        raise HydrodynamicsError(
            f"{where} has no rotation_center: the point its coefficients are about is unknown, so they cannot be "
            "moved to platform.reference_point; save the dataset with its rotation_center, or leave "
            "platform.reference_point unset to take the coefficients as they are")
    offset = np.asarray(centre) - np.asarray(move_to, float)
    return moved_to(h, offset, rho=rho, g=g, volume=volume, weight_mass=weight_mass)


def write_hydrodynamics(h: TabulatedHydrodynamics, path: str | os.PathLike, rotation_center=None) -> Path:
    """Save tabulated coefficients as NetCDF (atomic write), with the point they are about if given."""
    ds = dataset_from_hydrodynamics(h)
    if rotation_center is not None:
        ds = ds.assign_coords(rotation_center=("space_coordinate", np.asarray(rotation_center, float)),
                              space_coordinate=["x", "y", "z"])
        ds["rotation_center"].attrs.update(units="m", long_name="point the coefficients are about")
    return write_netcdf_atomic(ds, path)
