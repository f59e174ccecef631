r"""Hydrodynamic coefficients from the boundary-element solver Capytaine (optional extra).

The dissertation takes its platform's added mass, damping and excitation from fitted curves
(Eqs. 5.1–5.2) of a reference it does not reproduce.  This module computes them from the hull
geometry of Table 5.1 (or from a user's mesh) with Capytaine 3.x, in finite water depth, for
the six rigid DOFs about the centre of mass O:

* the immersed hull of the two-cylinder platform is an axisymmetric profile — bottom disk of
  the lower cylinder, its side wall, the *annulus* where the upper cylinder sits on it, and the
  upper cylinder's wall up to the waterline (no stacked disks) — meshed with about
  ``panel_size`` metres per panel and kept as a :class:`capytaine.RotationSymmetricMesh`, so the
  solver uses the rotational symmetry;
* a *lid* on the interior waterplane (z = 0, the disk of the upper cylinder; Capytaine's
  ``lid_mesh``, the extended boundary-integral equation) removes the irregular frequencies at
  which the plain equation has no unique solution: for the Table 5.1 hull the first lies inside
  the BEM grid (a spike in the pitch damping at 1.55 rad/s on 4 m panels, see
  docs/validation.md); ``hydrodynamics.bem_lid = false`` solves without it;
* every mesh (generated or read) is checked: no panel above the free surface, no hole below the
  waterline (every edge below it is shared by exactly two panels), outward normals (positive
  displaced volume), no duplicated or degenerate panels;
* results are Capytaine's own Dataset (``omega``, ``radiating_dof``, ``influenced_dof``,
  ``added_mass``, ``radiation_damping``, ``excitation_force`` = Froude–Krylov + diffraction,
  plus ``hydrostatic_stiffness``), cached as NetCDF under a SHA-256 key of mesh, frequency grid,
  depth, density, gravity and rotation centre; a corrupt or mismatched cache file is detected
  and recomputed.

The hydrostatic stiffness about the centre of mass is Capytaine's
:math:`C_{ij} = \rho g \iint_S (n\cdot V_j)(w_i + z D_i)\,dS` with the rotation centre at O:
the weight acts at O, so it adds no moment there, and C is the whole restoring stiffness.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np
import xarray as xr

from ..conventions import GRAVITY, WATER_DENSITY
from ..errors import HydrodynamicsError
from ..fileio import write_netcdf_atomic
from .tabulated_io import hydrodynamics_from_dataset

LOG = logging.getLogger(__name__)

CAPYTAINE_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
CACHE_FORMAT = 2
"""Bumped whenever what is cached changes meaning."""
LID_HEIGHT = 0.0
"""z of the lid [m]: the interior free surface, as Capytaine's ``generate_lid`` default."""


def _capytaine():
    try:
        import capytaine as cpt
    except ImportError:  # pragma: no cover - exercised only without the extra
        raise HydrodynamicsError(
            "the BEM source needs Capytaine: install the extra with "
            "`pip install -e \".[bem]\"` (the README's commands do)"
        ) from None
    return cpt


@dataclass(frozen=True)
class HullGeometry:
    """The Table 5.1 platform: an upper cylinder on a lower one, waterline at z = 0.

    Attributes
    ----------
    upper_diameter, lower_diameter : float
        D1, D2 [m].
    upper_draft : float
        H1, underwater height of the upper cylinder [m].
    lower_height : float
        H2, height of the lower cylinder [m].
    center_of_gravity_above_base : float
        GK [m].
    """

    upper_diameter: float = 32.0
    lower_diameter: float = 52.0
    upper_draft: float = 15.0
    lower_height: float = 44.0
    center_of_gravity_above_base: float = 23.0

    def __post_init__(self) -> None:
        for k in ("upper_diameter", "lower_diameter", "upper_draft", "lower_height"):
            v = getattr(self, k)
            if not np.isfinite(v) or v <= 0:
                raise HydrodynamicsError(f"platform.{k} = {v!r} is not allowed: must be > 0")
        if self.upper_diameter > self.lower_diameter:
            raise HydrodynamicsError(
                f"upper_diameter = {self.upper_diameter!r} is not allowed: must not exceed "
                f"lower_diameter = {self.lower_diameter!r} (an upper cylinder on a lower one)"
            )

    @property
    def draft(self) -> float:
        """H1 + H2 [m]."""
        return self.upper_draft + self.lower_height

    @property
    def center_of_mass(self) -> tuple[float, float, float]:
        """O in the mesh frame (waterline z = 0) [m]."""
        return (0.0, 0.0, -self.draft + self.center_of_gravity_above_base)

    @property
    def displaced_volume(self) -> float:
        """Exact volume of the two cylinders below the waterline [m³]."""
        r1, r2 = self.upper_diameter / 2, self.lower_diameter / 2
        return float(np.pi * (r1**2 * self.upper_draft + r2**2 * self.lower_height))


def hull_profile(geom: HullGeometry, panel_size: float) -> np.ndarray:
    """The meridian (r, z), from the bottom centre to the waterline, about ``panel_size`` apart."""
    if not np.isfinite(panel_size) or panel_size <= 0:
        raise HydrodynamicsError(
            f"bem_panel_size = {panel_size!r} is not allowed: must be > 0 m"
        )
    r1, r2 = geom.upper_diameter / 2, geom.lower_diameter / 2
    t, h1 = geom.draft, geom.upper_draft

    def seg(a, b):
        n = max(1, int(np.ceil(np.hypot(b[0] - a[0], b[1] - a[1]) / panel_size)))
        s = np.linspace(0.0, 1.0, n + 1)[1:]
        return [(a[0] + (b[0] - a[0]) * x, a[1] + (b[1] - a[1]) * x) for x in s]

    corners = [(0.0, -t), (r2, -t), (r2, -h1), (r1, -h1), (r1, 0.0)]
    pts = [corners[0]]
    for a, b in zip(corners, corners[1:]):
        if b != a:
            pts.extend(seg(a, b))
    return np.array(pts)


def _revolved(profile: np.ndarray, n_theta: int, name: str):
    """A meridian polyline (r, z) revolved into a :class:`capytaine.RotationSymmetricMesh` of
    ``n_theta`` wedges (quadrilaterals between the profile and its copy one wedge on): normals
    outward for a profile walked outwards and up, downward for a radial line walked outwards."""
    cpt = _capytaine()
    c, s = np.cos(2 * np.pi / n_theta), np.sin(2 * np.pi / n_theta)
    pts = np.column_stack([profile[:, 0], np.zeros(len(profile)), profile[:, 1]])
    rot = pts @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]).T
    n = len(pts)
    faces = np.array([(i, i + n, i + 1 + n, i + 1) for i in range(n - 1)])
    wedge = cpt.Mesh(vertices=np.concatenate([pts, rot]), faces=faces,
                     name=f"{name}_wedge")
    return cpt.RotationSymmetricMesh(wedge=wedge, n=n_theta, name=name)


def _wedges(geom: HullGeometry, panel_size: float) -> int:
    return max(8, int(np.ceil(2 * np.pi * (geom.lower_diameter / 2) / panel_size)))


def hull_mesh(geom: HullGeometry, panel_size: float):
    """The immersed hull as a :class:`capytaine.RotationSymmetricMesh` with outward normals."""
    # Order (p_i, p_i', p_{i+1}', p_{i+1}) gives outward normals for a profile walked from the
    # bottom centre outwards and up (checked by check_immersed_mesh).
    return _revolved(hull_profile(geom, panel_size), _wedges(geom, panel_size), "semisub_hull")


def hull_lid(geom: HullGeometry, panel_size: float):
    """The lid of :func:`hull_mesh`: the disk of the upper cylinder at the waterline z = 0, with
    the hull's wedges (so the solver keeps the rotational symmetry) and ``panel_size`` radially."""
    r1 = geom.upper_diameter / 2
    n_r = max(1, int(np.ceil(r1 / panel_size)))
    profile = np.column_stack([np.linspace(0.0, r1, n_r + 1), np.full(n_r + 1, LID_HEIGHT)])
    return _revolved(profile, _wedges(geom, panel_size), "semisub_hull_lid")  # normals down, as Capytaine keeps them


@dataclass(frozen=True)
class Column:
    """A vertical column of a multi-column hull: an upper cylinder, optionally on a wider base.

    Attributes
    ----------
    x, y : float
        its axis in the hull frame [m].
    upper_diameter, upper_draft : float
        the upper cylinder's diameter and immersed height [m].
    lower_diameter, lower_height : float
        the base cylinder under it (0 height: none) [m].
    """

    x: float
    y: float
    upper_diameter: float
    upper_draft: float
    lower_diameter: float | None = None
    lower_height: float = 0.0

    def geometry(self) -> HullGeometry:
        """The column as a Table 5.1-shaped hull (a plain cylinder is two equal halves)."""
        if self.lower_height > 0:
            return HullGeometry(self.upper_diameter, self.lower_diameter or self.upper_diameter,
                                self.upper_draft, self.lower_height, 0.0)
        half = self.upper_draft / 2
        return HullGeometry(self.upper_diameter, self.upper_diameter, half, half, 0.0)

    @property
    def displaced_volume(self) -> float:
        return self.geometry().displaced_volume


def xoz_symmetric(columns: list[Column], tol: float = 1e-9) -> bool:
    """The layout is symmetric about the xOz plane (y = 0): every column off the plane has a twin
    of the same shape at (x, −y).  (OC4's is: the upwind column and the main column on the plane,
    the two downwind columns a pair.)"""
    def shape(c: Column) -> tuple:
        return (c.upper_diameter, c.upper_draft, c.lower_diameter or 0.0, c.lower_height)

    for c in columns:
        if abs(c.y) <= tol:
            continue
        twins = [d for d in columns if abs(d.x - c.x) <= tol and abs(d.y + c.y) <= tol and shape(d) == shape(c)]
        if len(twins) != 1:
            return False
    return True


def _column_part(c: Column, panel_size: float, lid: bool, wedges: int):
    """One column's hull (or its lid), revolved with ``wedges`` wedges and moved to its axis."""
    g = c.geometry()
    if lid:
        r1 = g.upper_diameter / 2
        n_r = max(1, int(np.ceil(r1 / panel_size)))
        profile = np.column_stack([np.linspace(0.0, r1, n_r + 1), np.full(n_r + 1, LID_HEIGHT)])
    else:
        profile = hull_profile(g, panel_size)
    return _revolved(profile, wedges, "semisub_column_lid" if lid else "semisub_column").merged().translated(
        (c.x, c.y, 0.0))


def _columns(columns: list[Column], panel_size: float, lid: bool, symmetric: bool | None):
    cpt = _capytaine()
    use = xoz_symmetric(columns) if symmetric is None else symmetric
    if use and not xoz_symmetric(columns):
        raise HydrodynamicsError("platform.columns are not symmetric about y = 0: solve them as one mesh")
    if not use:
        parts = [_column_part(c, panel_size, lid, _wedges(c.geometry(), panel_size)) for c in columns]
        return parts[0] if len(parts) == 1 else cpt.Mesh.join_meshes(*parts, name="semisub_columns")
    # the half y ≥ 0: the columns above the plane whole, those on it halved (an even number of wedges
    # from θ = 0 puts a wedge edge on the plane), mirrored by Capytaine's ReflectionSymmetricMesh
    parts = []
    for c in columns:
        if c.y < -1e-9:
            continue
        n = _wedges(c.geometry(), panel_size)
        n += n % 2
        m = _column_part(c, panel_size, lid, n)
        if abs(c.y) <= 1e-9:
            m = m.extract_faces(np.flatnonzero(m.faces_centers[:, 1] > 0))
        parts.append(m)
    half = parts[0] if len(parts) == 1 else cpt.Mesh.join_meshes(*parts)
    return cpt.ReflectionSymmetricMesh(half=half, plane="xOz",
                                       name="semisub_columns_lid" if lid else "semisub_columns")


def columns_mesh(columns: list[Column], panel_size: float, symmetric: bool | None = None):
    """A multi-column hull (a semisubmersible's columns; pontoons and braces left out) as one mesh:
    each column an axisymmetric profile like :func:`hull_mesh`, moved to its axis and joined.

    A layout symmetric about y = 0 (:func:`xoz_symmetric`, ``symmetric`` None) is kept as a
    :class:`capytaine.ReflectionSymmetricMesh` of its half (the columns on the plane with an even
    number of wedges), which Capytaine solves in about half the time (``benchmarks/bench_bem_symmetry.py``);
    ``symmetric=False`` gives the same panels as one plain mesh."""
    if not columns:
        raise HydrodynamicsError("platform.columns is empty: give at least one column")
    for a in range(len(columns)):
        for b in range(a + 1, len(columns)):
            ca, cb = columns[a], columns[b]
            ra = max(ca.upper_diameter, ca.lower_diameter or 0) / 2
            rb = max(cb.upper_diameter, cb.lower_diameter or 0) / 2
            if np.hypot(ca.x - cb.x, ca.y - cb.y) < ra + rb:
                raise HydrodynamicsError(f"platform.columns {a + 1} and {b + 1} overlap (axes "
                                         f"{np.hypot(ca.x - cb.x, ca.y - cb.y):.4g} m apart, radii {ra:g} + {rb:g} m): "
                                         "give such a hull as a mesh (hydrodynamics.bem_mesh_file)")
    return _columns(columns, panel_size, False, symmetric)


def columns_lid(columns: list[Column], panel_size: float, symmetric: bool | None = None):
    """The lids of :func:`columns_mesh`, one per column at its axis, with the same symmetry."""
    return _columns(columns, panel_size, True, symmetric)


def generated_lid(mesh):
    """Capytaine's lid of a user's hull (``generate_lid`` at z = 0), or None where the hull does
    not cut the free surface (a fully submerged body has no irregular frequencies of this kind)."""
    lid = mesh.generate_lid(z=LID_HEIGHT)
    return lid if lid.nb_faces > 0 else None


def load_user_mesh(path: str | os.PathLike):
    """A user's hull mesh in any format Capytaine reads (``.gdf``, Nemoh ``.dat``, ``.pnl``, ``.stl``,
    …) or meshio reads (``.msh``, ``.vtk``, ``.vtu``, ``.obj``, …).

    Capytaine 3.0 hands meshio the file's extension as the format name, which fails for Gmsh's
    ``.msh`` (meshio calls it ``gmsh``); such files are read with meshio first and the mesh passed
    on to Capytaine.
    """
    cpt = _capytaine()
    p = Path(path)
    if p.is_dir():
        raise HydrodynamicsError(f"mesh_file = {str(p)!r} is a folder: give the hull's mesh file")
    if not p.is_file():
        raise HydrodynamicsError(f"mesh_file = {str(p)!r} does not exist")
    try:
        return cpt.load_mesh(str(p))
    except Exception as exc:  # noqa: BLE001 - any reader failure is a bad file
        first = exc
    try:
        import meshio

        return cpt.load_mesh(meshio.read(str(p)))
    except ImportError:
        pass
    except Exception:  # noqa: BLE001 - report Capytaine's own reason
        pass
    raise HydrodynamicsError(f"mesh_file = {str(p)!r} cannot be read by Capytaine or meshio: "
                             f"{_reader_reason(first, p)}") from None


def _reader_reason(exc: BaseException, path: Path) -> str:
    """A reader's error on one line; numpy's ``Line #k`` of a ``.gdf`` counts from after its 4-line
    header, so it is given as the file's own line number."""
    import re

    reason = " ".join(str(exc).split()) or type(exc).__name__
    if path.suffix.lower() == ".gdf":
        reason = re.sub(r"Line #(\d+)", lambda m: f"line {int(m.group(1)) + 4}", reason)
    return reason


def _faces_of(mesh) -> tuple[np.ndarray, list[list[int]]]:
    full = mesh.merged() if hasattr(mesh, "merged") else mesh
    verts = np.asarray(full.vertices, float)
    faces = [list(f) for f in np.asarray(full.faces)]
    return verts, faces


@dataclass(frozen=True)
class MeshReport:
    """What :func:`check_immersed_mesh` measured."""

    faces: int
    volume: float
    wetted_area: float
    max_panel_size: float


def check_immersed_mesh(mesh, label: str = "mesh", tol: float = 1e-6) -> MeshReport:
    """Refuse meshes Capytaine would get wrong, with a one-line reason.

    Checks: no vertex above the free surface z = 0; no boundary edge below it (a hole: not
    watertight); no duplicated or zero-area panel; every panel oriented like its neighbours (each
    shared edge traversed once each way); positive displaced volume ``∫ z n_z dS`` (outward normals).

    Parameters
    ----------
    mesh : capytaine Mesh
    label : str
        how messages name the mesh.
    tol : float [m]
        geometric tolerance.

    Returns
    -------
    MeshReport
    """
    verts, faces = _faces_of(mesh)
    if len(faces) == 0:
        raise HydrodynamicsError(f"{label} has no panels")
    scale = max(np.abs(verts).max(), 1.0)
    ztop = float(verts[:, 2].max())
    if ztop > tol * scale:
        raise HydrodynamicsError(
            f"{label} has panels above the free surface (max z = {ztop:.4g} m): give the "
            "immersed part only (clip at z = 0)"
        )
    key = np.round(verts / (tol * scale)).astype(np.int64)
    ids = {tuple(k): i for i, k in enumerate(key)}
    canon = np.array([ids[tuple(k)] for k in key])
    edges: dict[tuple[int, int], int] = {}
    directed: dict[tuple[int, int], int] = {}
    against: list[int] = []  # panels traversing a shared edge the way their neighbour does
    centres = []
    areas = []
    normals = []
    for f in faces:
        cf = [int(canon[v]) for v in f]
        uniq = list(dict.fromkeys(cf))
        if len(uniq) < 3:
            raise HydrodynamicsError(f"{label} has a degenerate panel (fewer than 3 distinct vertices)")
        # Area vector of a planar polygon (Newell's method).
        poly = verts[list(f)]
        area_vec = 0.5 * np.sum(np.cross(poly, np.roll(poly, -1, axis=0)), axis=0)
        a = float(np.linalg.norm(area_vec))
        if a <= (tol * scale) ** 2:
            raise HydrodynamicsError(f"{label} has a zero-area panel near {poly.mean(axis=0).round(3).tolist()}")
        areas.append(a)
        normals.append(area_vec / a)
        centres.append(poly.mean(axis=0))
        for k in range(len(cf)):
            u, v = cf[k], cf[(k + 1) % len(cf)]
            if u != v:
                e = (min(u, v), max(u, v))
                edges[e] = edges.get(e, 0) + 1
                if (u, v) in directed:
                    against.append(len(areas) - 1)
                directed[(u, v)] = len(areas) - 1
    cen = np.round(np.array(centres) / (1e-4 * scale)).astype(np.int64)
    if len({tuple(c) for c in cen}) != len(cen):
        raise HydrodynamicsError(f"{label} has duplicated or overlapping panels (same centre)")
    for (u, v), count in edges.items():
        zmid = 0.5 * (verts[u, 2] + verts[v, 2])
        if count == 1 and zmid < -tol * scale * 10 and not (
                abs(verts[u, 2]) < tol * scale * 10 and abs(verts[v, 2]) < tol * scale * 10):
            raise HydrodynamicsError(
                f"{label} has a hole below the waterline (an edge of one panel only at "
                f"z = {zmid:.4g} m, near {verts[u].round(3).tolist()})"
            )
        if count > 2:
            raise HydrodynamicsError(
                f"{label} has an edge shared by {count} panels near {verts[u].round(3).tolist()}: "
                "overlapping or stacked panels"
            )
    if against:
        where = np.array(centres)[against[0]].round(3).tolist()
        raise HydrodynamicsError(
            f"{label} has {len(set(against))} panel(s) oriented against a neighbour (normals not consistent over "
            f"the immersed surface; first near {where}): reorder their vertices so every normal points out")
    areas_a = np.array(areas)
    normals_a = np.array(normals)
    _check_overlaps(verts, faces, np.array(centres), normals_a, areas_a, label, tol * scale)
    volume = float(np.sum(np.array(centres)[:, 2] * normals_a[:, 2] * areas_a))
    if volume <= 0:
        raise HydrodynamicsError(
            f"{label} has inward normals (displaced volume ∫ z n_z dS = {volume:.4g} m³ ≤ 0): "
            "flip the panel orientation"
        )
    return MeshReport(len(faces), volume, float(areas_a.sum()), float(np.sqrt(areas_a.max())))


def _check_overlaps(verts, faces, centres, normals, areas, label, tol) -> None:
    """Refuse coplanar panels that overlap (e.g. two stacked disks where cylinders meet).

    A panel's centre lying inside another, parallel and coplanar panel means the surfaces
    overlap; a proper mesh has none (neighbours share edges only).
    """
    from scipy.spatial import cKDTree

    radius = np.array([np.max(np.linalg.norm(verts[f] - c, axis=1)) for f, c in zip(faces, centres)])
    tree = cKDTree(centres)
    for j, cj in enumerate(centres):
        for i in tree.query_ball_point(cj, r=float(radius.max())):
            if i == j or np.linalg.norm(cj - centres[i]) > radius[i]:
                continue
            ni = normals[i]
            if abs(np.dot(ni, normals[j])) < 0.999 or abs(np.dot(ni, cj - centres[i])) > 10 * tol + 1e-6 * radius[i]:
                continue
            # point-in-convex-polygon in the plane of panel i
            poly = verts[faces[i]]
            inside = True
            for k in range(len(poly)):
                a, b = poly[k], poly[(k + 1) % len(poly)]
                if np.linalg.norm(b - a) <= tol:
                    continue
                if np.dot(np.cross(b - a, cj - a), ni) < -1e-9 * radius[i] ** 2:
                    inside = False
                    break
            if inside:
                raise HydrodynamicsError(
                    f"{label} has duplicated or overlapping panels near {cj.round(3).tolist()} "
                    "(coplanar panels covering the same area, e.g. stacked disks where two "
                    "cylinders meet: the junction must be an annulus); Capytaine returns NaN on these"
                )


def frequency_grid(omega_min: float, omega_max: float, count: int) -> np.ndarray:
    """A validated, evenly spaced grid [rad/s].

    Parameters
    ----------
    omega_min, omega_max : float [rad/s]
    count : int
        ≥ 2.

    Returns
    -------
    (count,) [rad/s]
    """
    if (isinstance(count, bool) or int(count) != count or count < 1 or not np.isfinite(omega_min)
            or not np.isfinite(omega_max) or omega_min <= 0 or omega_max < omega_min
            or (count > 1 and omega_max == omega_min)):
        raise HydrodynamicsError(
            f"bem_frequencies = [{omega_min!r}, {omega_max!r}, {count!r}] is not "
            "allowed: use [min > 0, max > min, count >= 2] (or [w, w, 1]) in rad/s"
        )
    return np.linspace(float(omega_min), float(omega_max), int(count))


def cache_key(mesh, omegas: np.ndarray, water_depth: float, rho: float, g: float,
              rotation_center: tuple[float, float, float], lid=None) -> str:
    """SHA-256 of everything the coefficients depend on.

    Parameters
    ----------
    mesh : capytaine Mesh
    omegas : (F,) [rad/s]
    water_depth, rho, g : float [m], [kg/m³], [m/s²]
    rotation_center : (x, y, z) [m]
    lid : capytaine Mesh or None
        the lid (None: a key identical to a solve without one).

    Returns
    -------
    str
        hexadecimal digest.
    """
    import capytaine as cpt

    verts, faces = _faces_of(mesh)
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(np.round(verts, 9)).tobytes())
    h.update(json.dumps([list(map(int, f)) for f in faces]).encode())
    h.update(np.ascontiguousarray(np.asarray(omegas, float)).tobytes())
    h.update(json.dumps({"depth": water_depth, "rho": rho, "g": g, "rc": list(rotation_center),
                         "fmt": CACHE_FORMAT, "capytaine": cpt.__version__}).encode())
    if lid is not None:
        lverts, lfaces = _faces_of(lid)
        h.update(b"lid")
        h.update(np.ascontiguousarray(np.round(lverts, 9)).tobytes())
        h.update(json.dumps([list(map(int, f)) for f in lfaces]).encode())
    return h.hexdigest()


Progress = Callable[[int, int], None]


def _logged_progress(panels: int) -> Progress:
    """Progress of a BEM solve as log lines when no one else shows it (a cold solve takes minutes):
    the size first, the estimate after the second frequency, then each quarter."""
    import time

    start = time.perf_counter()
    first = {}

    def say(k: int, n: int) -> None:
        now = time.perf_counter()
        if k == 0:
            LOG.info("solving the BEM (Capytaine): %d panels × %d frequencies (the result is cached)", panels, n)
        elif k == 1:
            first["t"] = now
        elif k == 2 and n > 2:  # the first frequency carries the set-up: the second sets the pace
            LOG.info("BEM: about %.0f s left", (now - first["t"]) * (n - 2))
        elif k == n or k % max(1, n // 4) == 0:
            LOG.info("BEM: %d of %d frequencies (%.0f s)", k, n, now - start)

    return say


KOCHIN_THETA = np.linspace(-np.pi / 36, 2 * np.pi + np.pi / 36, 147)
"""The angles [rad] of the Kochin functions each solve keeps (every 2.5°, a step beyond [0, 2π]
on each side), the far field the mean drift forces are computed from (:mod:`semisub.hydro.drift`)."""


def solve_bem(mesh, omegas: np.ndarray, *, water_depth: float, rho: float = WATER_DENSITY,
              g: float = GRAVITY, rotation_center=(0.0, 0.0, 0.0), mass: float | None = None,
              lid=None, progress: Progress | None = None) -> xr.Dataset:
    """Radiation and diffraction over ``omegas`` for the six rigid DOFs (Capytaine Dataset), with
    the Kochin functions over :data:`KOCHIN_THETA`; with a ``lid`` (a mesh of the interior
    waterplane) without irregular frequencies."""
    cpt = _capytaine()
    if not np.isfinite(water_depth) or water_depth <= 0:
        raise HydrodynamicsError(
            f"water_depth = {water_depth!r} is not allowed: must be > 0 m"
        )
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=rotation_center),
                            center_of_mass=rotation_center, mass=mass, name="platform")
    from capytaine.io.xarray import assemble_dataset, kochin_data_array, problems_from_dataset

    solver = cpt.BEMSolver()
    say = progress or _logged_progress(len(_faces_of(mesh)[1]) + (0 if lid is None else len(_faces_of(lid)[1])))
    if progress is None:
        say(0, len(omegas))
    # Capytaine's fill_dataset per frequency (for the progress), but with its dataset assembled once
    # at the end: the assembly has a fixed cost per call (about 0.09 s, 12 % of a coarse mesh's
    # solve).  The Kochin functions are taken per frequency, and each solve's sources are then
    # dropped, so a fine mesh over many frequencies keeps no more than one frequency's detail.
    results, kochin = [], []
    attrs = {"start_of_computation": datetime.now().isoformat(), **solver.exportable_settings}
    for k, w in enumerate(np.asarray(omegas, float)):
        test = xr.Dataset(coords={"omega": [w], "radiating_dof": list(CAPYTAINE_DOFS),
                                  "wave_direction": [0.0], "water_depth": [water_depth],
                                  "rho": [rho], "g": [g], "theta": KOCHIN_THETA})
        solved = solver.solve_all(problems_from_dataset(test, body), keep_details=True, progress_bar=False)
        kochin.append(kochin_data_array(solved, test.coords["theta"]))
        for r in solved:
            r.sources = r.potential = r.pressure = None
        results += solved
        say(k + 1, len(omegas))
    ds = assemble_dataset(results, attrs=attrs, hydrostatics=False)
    ds.update(xr.concat(kochin, dim="omega") if len(kochin) > 1 else kochin[0])
    ds = ds.sel(omega=np.asarray(omegas, float))  # in the order asked (assemble_dataset sorts)
    stiff = body.compute_hydrostatic_stiffness(rho=rho, g=g)
    ds["hydrostatic_stiffness"] = stiff.rename({d: ("influenced_dof" if "influenced" in d else "radiating_dof")
                                                for d in stiff.dims})
    for name in ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness"):
        if name in ds and not np.all(np.isfinite(np.asarray(ds[name].values))):
            raise HydrodynamicsError(
                f"Capytaine returned NaN/inf in {name}: the mesh probably has overlapping panels"
            )
    return ds


def _clean_for_netcdf(ds: xr.Dataset) -> xr.Dataset:
    from capytaine.io.xarray import separate_complex_values

    out = separate_complex_values(ds)
    for c in list(out.coords):
        if out[c].dtype == object:
            out[c] = out[c].astype(str)
    for k, v in list(out.attrs.items()):
        if not isinstance(v, (str, int, float)):
            out.attrs[k] = str(v)
    return out


REQUIRED = ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness")


def data_checksum(ds: xr.Dataset) -> str:
    """SHA-256 of every numeric data variable of the dataset as stored (names, shapes, values)."""
    h = hashlib.sha256()
    for name in sorted(ds.data_vars):
        values = np.asarray(ds[name].values)
        if values.dtype.kind not in "biufc":
            continue
        h.update(name.encode())
        h.update(str(values.shape).encode())
        h.update(np.ascontiguousarray(values, dtype=np.complex128 if values.dtype.kind == "c" else np.float64).tobytes())
    return h.hexdigest()


def read_cache(path: Path, key: str) -> xr.Dataset | None:
    """The cached Dataset if ``path`` holds a complete, finite result for ``key`` whose data
    still match the checksum stored with them; else None (and one warning line)."""
    if not path.is_file():
        return None
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds.load()
    except Exception as exc:  # noqa: BLE001
        LOG.warning("BEM cache %s is unreadable (%s): recomputing", path, exc)
        return None
    if ds.attrs.get("semisub_cache_key") != key:
        LOG.warning("BEM cache %s does not match this geometry/grid: recomputing", path)
        return None
    if ds.attrs.get("semisub_data_sha256") != data_checksum(ds):
        LOG.warning("BEM cache %s fails its checksum (its data were changed since it was written): recomputing", path)
        return None
    for name in REQUIRED:
        if name not in ds or not np.all(np.isfinite(ds[name].values)):
            LOG.warning("BEM cache %s lacks finite %s: recomputing", path, name)
            return None
    from capytaine.io.xarray import merge_complex_values

    return merge_complex_values(ds)


@dataclass(frozen=True)
class BemResult:
    """A BEM Dataset with where it came from."""

    dataset: xr.Dataset
    key: str
    cache_path: Path | None
    from_cache: bool
    mesh_report: MeshReport


def default_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/semisub/bem`` (``~/.cache/semisub/bem``)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "semisub" / "bem"


BEM_BYTES_PER_PANEL2 = 48
"""[bytes] Dense BEM memory per panel pair: the complex S and D matrices and a factorisation."""
ANNOUNCE_PANELS = 3000
"""Panels (hull and lid) above which the solve's size is said before it starts."""


def physical_memory() -> float:
    """Total physical memory [bytes] (the machine's, not the free share)."""
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return float("inf")


def check_bem_cost(panels: int, frequencies: int) -> None:
    """Refuse a solve whose dense matrices cannot fit in memory, and say the size of a large one, before it
    starts (a 0.5 m panel size on the Table 5.1 hull is 62,130 panels, ~185 GB)."""
    need = BEM_BYTES_PER_PANEL2 * float(panels) ** 2
    ram = physical_memory()
    if need > 0.8 * ram:
        raise HydrodynamicsError(
            f"bem_panel_size gives {panels} panels (hull and lid), whose BEM needs about {need / 2**30:.3g} GiB; "
            f"this machine has {ram / 2**30:.3g} GiB: use larger panels (memory grows as 1/size⁴)")
    if panels > ANNOUNCE_PANELS:
        LOG.warning("BEM: %d panels (hull and lid), about %.2g GiB, %d frequencies: the solve takes a while "
                    "(cached afterwards)", panels, need / 2**30, frequencies)


def _writable_folder(folder: Path) -> bool:
    """``folder`` exists (created if need be) and a file can be made in it."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK | os.X_OK)


def bem_coefficients(mesh, omegas: np.ndarray, *, water_depth: float, rho: float, g: float,
                     rotation_center, mass: float | None = None, cache_dir: Path | None = None,
                     lid=None, progress: Progress | None = None, solve: bool = True,
                     label: str = "the hull mesh") -> BemResult | None:
    """Check the mesh (messages name it ``label``), then load the coefficients from the cache or solve
    and cache them (``solve = False``: None where the cache does not hold them)."""
    report = check_immersed_mesh(mesh, label)
    key = cache_key(mesh, omegas, water_depth, rho, g, tuple(rotation_center), lid)
    path = None
    if cache_dir is not None:
        path = Path(cache_dir) / f"bem_{key[:24]}.nc"
        cached = read_cache(path, key)
        if cached is not None:
            return BemResult(cached, key, path, True, report)
    if not solve:
        return None
    check_bem_cost(report.faces + (0 if lid is None else len(_faces_of(lid)[1])), len(omegas))
    if path is not None and not _writable_folder(path.parent):
        LOG.warning("BEM cache %s is not writable: solving anyway, the result is kept in memory only", path.parent)
        path = None
    ds = solve_bem(mesh, omegas, water_depth=water_depth, rho=rho, g=g,
                   rotation_center=rotation_center, mass=mass, lid=lid, progress=progress)
    ds.attrs["semisub_cache_key"] = key
    ds.attrs["semisub_mesh_faces"] = report.faces
    ds.attrs["semisub_lid_faces"] = 0 if lid is None else len(_faces_of(lid)[1])
    if path is not None:
        clean = _clean_for_netcdf(ds)
        clean.attrs["semisub_data_sha256"] = data_checksum(clean)
        write_netcdf_atomic(clean, path)
    return BemResult(ds, key, path, False, report)


UNITS = {
    "added_mass": ("kg | kg·m | kg·m² (translation/rotation pairs)", "added mass"),
    "radiation_damping": ("N·s/m | N·s | N·m·s", "radiation damping"),
    "excitation_force": ("N/m | N·m/m (per unit wave amplitude)", "excitation force, Froude–Krylov + diffraction (Capytaine: Re(X e^{-iωt}))"),
    "diffraction_force": ("N/m | N·m/m", "diffraction force"),
    "Froude_Krylov_force": ("N/m | N·m/m", "Froude–Krylov force"),
    "hydrostatic_stiffness": ("N/m | N | N·m/rad", "hydrostatic stiffness (buoyancy) about the rotation centre"),
    "inertia_matrix": ("kg | kg·m | kg·m²", "rigid-body inertia matrix"),
    "center_of_buoyancy": ("m", "centre of buoyancy"), "draught": ("m", "draught"), "disp_mass": ("kg", "displaced mass"),
    "disp_volume": ("m³", "displaced volume"), "waterplane_area": ("m²", "waterplane area"),
    "rotation_center": ("m", "rotation centre of the rigid DOFs"), "center_of_mass": ("m", "centre of mass"),
    "g": ("m/s²", "gravity"), "rho": ("kg/m³", "water density"), "water_depth": ("m", "water depth"),
    "forward_speed": ("m/s", "forward speed"), "wave_direction": ("rad", "wave direction"),
    "omega": ("rad/s", "angular frequency"), "freq": ("Hz", "frequency"), "period": ("s", "period"),
    "wavenumber": ("rad/m", "wave number"), "wavelength": ("m", "wavelength"),
    "influenced_dof": ("1", "DOF of the force"), "radiating_dof": ("1", "DOF of the motion"),
    "kochin_diffraction": ("m", "Kochin function of the diffraction problem (Capytaine's far-field source sum)"),
    "kochin_radiation": ("m | 1 (translation/rotation)", "Kochin function of each radiation problem, per unit "
                                                          "motion"),
    "theta": ("rad", "direction of the far field (Kochin functions)"),
    "space_coordinate": ("1", "x, y, z"), "body": ("1", "body"), "complex": ("1", "real and imaginary part"),
}
"""Units and long names of a Capytaine dataset's variables and coordinates (hydro.nc)."""


def write_bem_dataset(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Save a BEM Dataset as NetCDF (complex values split, atomic), every known variable and
    coordinate with ``units`` and ``long_name``."""
    out = _clean_for_netcdf(ds)
    for name, var in out.variables.items():
        if name in UNITS:
            units, long = UNITS[name]
            var.attrs.setdefault("units", units)
            var.attrs.setdefault("long_name", long)
    return write_netcdf_atomic(out, path)


def symmetry_defect(ds: xr.Dataset) -> dict[str, float]:
    """max |A − Aᵀ| / max |A| of added mass and damping (reciprocity: zero up to discretisation)."""
    out = {}
    for name in ("added_mass", "radiation_damping"):
        a = ds[name].transpose("omega", "radiating_dof", "influenced_dof").values.real
        out[name] = float(np.abs(a - np.swapaxes(a, 1, 2)).max() / max(np.abs(a).max(), 1e-300))
    return out


def hydrodynamics_from_bem(ds: xr.Dataset):
    """:class:`TabulatedHydrodynamics` from a Capytaine Dataset (source ``"bem"``).

    Added mass and damping are symmetric by reciprocity; a BEM solution is so only up to its
    discretisation (~1 % on a coarse mesh, see :func:`symmetry_defect`), and Eq. (2.41) needs
    a symmetric mass matrix, so both are replaced by their symmetric parts.
    """
    from .drift import far_field_from_dataset

    h = hydrodynamics_from_dataset(ds, source="bem")
    sym = lambda a: 0.5 * (a + np.swapaxes(a, 1, 2))  # noqa: E731
    return type(h)(omega=h.omega, added_mass_table=sym(h.added_mass_table),
                   damping_table=sym(h.damping_table), excitation_table=h.excitation_table,
                   stiffness=0.5 * (h.stiffness + h.stiffness.T), source="bem", far_field=far_field_from_dataset(ds))


def write_gdf(mesh, path: str | os.PathLike, *, faces_override: list[list[int]] | None = None,
              vertices_override: np.ndarray | None = None) -> Path:
    """Write a mesh as a WAMIT ``.gdf`` file (readable by Capytaine and WAMIT), atomically."""
    from ..fileio import write_text_atomic

    verts, faces = _faces_of(mesh)
    if vertices_override is not None:
        verts = np.asarray(vertices_override, float)
    if faces_override is not None:
        faces = faces_override
    lines = ["semisub hull mesh", f"1.0 {GRAVITY}", "0 0", str(len(faces))]
    for f in faces:
        quad = list(f) + [f[-1]] * (4 - len(f))
        for v in quad:
            lines.append(" ".join(f"{c:.9g}" for c in verts[v]))
    return write_text_atomic(path, "\n".join(lines) + "\n")
