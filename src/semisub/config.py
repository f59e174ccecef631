"""Configuration: TOML → frozen, validated models, one per pipeline stage.

Every key is documented in ``docs/config.md`` (name, unit, default, allowed range).  Any key
can be overridden with a dotted path, ``--set sea.segment=3`` on the command line or
:func:`apply_overrides` in code; values are parsed as TOML (``1e8``, ``true``, ``"text"``,
``[1, 2]``) and fall back to a bare string.
"""

from __future__ import annotations

import copy
import json
import math
import re
import tomllib
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .requests import ModeRequest, ObserverTarget, mode_settings_error, target_settings_error
from .conventions import EVALUATED, RIGID_DOFS, STRATEGIES, mesh_stations
from .fileio import is_number
from .errors import ConfigError
from .settings import (
    CaseSettings,
    ControlSettings,
    ObserverSettings,
    ScenarioSettings,
    SeaDescription,
    SimulationSettings,
    Thruster,
    dof_name_problems,
)


def _number_leaves(annotation: Any) -> set:
    """The leaf types of a field's annotation (inside Optional, unions and tuples), None left out."""
    import typing

    args = [a for a in typing.get_args(annotation) if a is not type(None) and a is not Ellipsis]
    if not args:
        return {annotation}
    return set().union(*(_number_leaves(a) for a in args))


def _is_number_field(annotation: Any) -> bool:
    """True for fields holding a float or int anywhere (also inside Optional or tuples), which must not
    take booleans."""
    return bool(_number_leaves(annotation) & {float, int})


def _is_pure_number_field(annotation: Any) -> bool:
    """True for fields that hold numbers only (float/int, tuples and matrices of them): text there is
    refused rather than converted ("1e5" would otherwise be read as 1e5)."""
    leaves = _number_leaves(annotation)
    return bool(leaves) and leaves <= {float, int}


def flat_values(value: Any) -> list:
    """Every entry of a value, lists of lists (a matrix's rows) flattened."""
    if not isinstance(value, (list, tuple)):
        return [value]
    return [x for v in value for x in flat_values(v)]


class _Section(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    @model_validator(mode="before")
    @classmethod
    def _no_booleans_for_numbers(cls, data: Any) -> Any:
        """TOML ``true`` is not a number: pydantic would read it as 1 (``elements = true``)."""
        if isinstance(data, dict):
            for name, field in cls.model_fields.items():
                value = data.get(name)
                if _is_number_field(field.annotation) and any(isinstance(v, bool) for v in flat_values(value)):
                    shown = json.dumps(value)
                    raise ValueError(f"{cls._where()}{name} = {shown} is not allowed: must be a number")
                if _is_pure_number_field(field.annotation) and any(isinstance(v, str) for v in flat_values(value)):
                    shown = json.dumps(value, ensure_ascii=False)
                    text = [v for v in flat_values(value) if isinstance(v, str)]
                    numeric = all(is_number(v) for v in text)
                    raise ValueError(f"{cls._where()}{name} = {shown} is not allowed: must be a number, "
                                     + ("not text (write it without quotes)" if numeric else
                                        f"and {text[0]!r} is none (give the number alone, "
                                        "in SI units, without a unit or quotes)"))
        return data

    @classmethod
    def _where(cls) -> str:
        """The key prefix of this table in a message: its section's, or "@" for a nested table (an
        array entry), which the error's location names (:func:`format_error`)."""
        return cls._section_key() or "@"

    @classmethod
    def _section_key(cls) -> str:
        for key, model in SECTIONS.items():
            if model is cls:
                return f"{key}."
        return ""


class SeaConfig(_Section):
    """Sea state and its partition (Chapter 3)."""

    spectrum: Literal["bretschneider", "pierson_moskowitz", "jonswap"] = "bretschneider"
    convention: Literal["dissertation", "standard"] = "dissertation"
    significant_wave_height: float = Field(4.0, gt=0, le=30)
    period: float | None = Field(None, ge=1, le=40)
    peak_period: float | None = Field(None, ge=1, le=40)
    peak_enhancement: float = Field(3.3, ge=1, le=10)
    segments: int = Field(6, ge=1, le=1000)
    segment: int = Field(2, ge=1)
    partition: Literal["equal_energy", "equal_frequency"] = "equal_energy"
    frequency_range: tuple[float, float] | None = None
    seed: int = Field(20261212, ge=0, le=2**63 - 1)

    @model_validator(mode="after")
    def _segment_in_range(self) -> "SeaConfig":
        if self.segment > self.segments:
            raise ValueError(
                f"sea.segment = {self.segment} is not allowed: must be within 1..{self.segments}"
                " (sea.segments)"
            )
        if self.spectrum == "jonswap" and self.peak_period is None:
            raise ValueError("sea.peak_period is required when sea.spectrum = 'jonswap'")
        if self.partition == "equal_frequency" and self.frequency_range is None:
            raise ValueError(
                "sea.frequency_range = [min, max] [rad/s] is required when "
                "sea.partition = 'equal_frequency'"
            )
        return self


class HydrodynamicsConfig(_Section):
    """Where the added mass, damping, stiffness and excitation come from."""

    source: Literal["fitted", "bem", "file", "wamit"] = "fitted"
    file: str | None = None
    wamit_length: float = Field(1.0, gt=0, le=1e4)
    """ULEN [m] of WAMIT's nondimensional output (source = 'wamit')."""
    wamit_drift: Literal["none", "momentum", "pressure"] = "none"
    """WAMIT's mean drift force to read beside the .1/.3/.hst: the .8 (momentum) or .9 (pressure)
    file; its coefficients are WAMIT's for its own body's motion (source = 'wamit')."""
    symmetric_part: bool = False
    """True: take the symmetric parts of the file's added mass and damping (reciprocity makes them
    symmetric; a panel method only to its discretisation), saying the largest asymmetry on stderr;
    false: a matrix more than 1 % asymmetric is refused (source = 'file' or 'wamit')."""
    hydrostatics_include_weight: bool = False
    """True: the file's hydrostatic stiffness already holds the platform's weight terms (−m g z_G, as
    WAMIT's .hst and Capytaine's with the body's mass do); false: buoyancy only, semisub adds the weight."""
    water_depth: float = Field(100.0, gt=0, le=12000)
    water_density: float = Field(1025.0, ge=500, le=2000)
    gravity: float = Field(9.81, ge=1, le=30)
    bem_panel_size: float = Field(4.0, gt=0, le=100)
    bem_frequencies: tuple[float, float, int] = (0.1, 2.0, 39)
    bem_mesh_file: str | None = None
    bem_lid: bool = True
    """A lid on the interior waterplane removes the BEM's irregular frequencies (Capytaine's
    ``lid_mesh``); false solves the plain boundary-integral equation."""
    bem_comparison: Literal["auto", "solve", "off"] = "auto"
    """What `semisub run` draws beside the model's coefficient curves: "auto" the BEM if cached
    (fitted source) or the fitted curves (BEM source), "solve" the BEM solved if need be, "off" none."""
    bem_cache_dir: str | None = None
    surge_phase: float = Field(0.0, ge=-360, le=360, description="[deg]")
    pitch_phase: float = Field(0.0, ge=-360, le=360, description="[deg]")
    frequency_max: float = Field(0.834, gt=0, le=0.834)

    @model_validator(mode="after")
    def _file_given(self) -> "HydrodynamicsConfig":
        if self.source in ("file", "wamit") and not self.file:
            raise ValueError(f"hydrodynamics.file is required when hydrodynamics.source = '{self.source}'"
                             + (" (the path without .1/.3/.hst)" if self.source == "wamit" else ""))
        if self.file and self.source in ("file", "wamit"):
            if Path(self.file).is_dir():
                raise ValueError(f"hydrodynamics.file = {self.file!r} is a folder: give "
                                 + ("the coefficients' file (.nc)" if self.source == "file" else
                                    "the WAMIT files' path without .1/.3/.hst (e.g. HydroData/hull)"))
        if self.bem_mesh_file:
            mesh = Path(self.bem_mesh_file)
            if mesh.is_dir():
                raise ValueError(f"hydrodynamics.bem_mesh_file = {self.bem_mesh_file!r} is a folder: give the hull's mesh "
                                 "file (.gdf, .dat, .pnl, .stl, .msh, .vtk, …)")
            if not mesh.is_file():
                raise ValueError(f"hydrodynamics.bem_mesh_file = {self.bem_mesh_file!r} does not exist")
            if self.source != "bem" and self.bem_comparison == "off":
                raise ValueError(f"hydrodynamics.bem_mesh_file is not allowed with hydrodynamics.source = "
                                 f"'{self.source}' and bem_comparison = 'off': nothing reads the mesh (the BEM solves "
                                 "it with source = 'bem', or draws it beside the curves with bem_comparison); remove "
                                 "it or use it")
        ignored = [k for k, used in IGNORED_BY_SOURCE.items()
                   if getattr(self, k) != type(self).model_fields[k].default and self.source not in used]
        if ignored:
            k = ignored[0]
            raise ValueError(f"hydrodynamics.{k} is not allowed with hydrodynamics.source = '{self.source}': that "
                             f"source ignores it (it is read with source {' or '.join(map(repr, IGNORED_BY_SOURCE[k]))}); "
                             "remove it or change the source")
        return self


IGNORED_BY_SOURCE = {
    "file": ("file", "wamit"),
    "wamit_length": ("wamit",),
    "wamit_drift": ("wamit",),
    "hydrostatics_include_weight": ("file", "wamit"),
    "symmetric_part": ("file", "wamit"),
}
"""Keys of [hydrodynamics] that only some sources read: set with another source, they are refused
(a key silently ignored is a number the user believes is in the model)."""


class PlatformConfig(_Section):
    """Rigid platform (Table 5.1): mass properties about the centre of mass O."""

    mass: float = Field(1.1e8, gt=0, le=1e12)
    upper_diameter: float = Field(32.0, gt=0, le=1000)
    lower_diameter: float = Field(52.0, gt=0, le=1000)
    upper_draft: float = Field(15.0, gt=0, le=1000)
    lower_height: float = Field(44.0, gt=0, le=1000)
    center_of_gravity_above_base: float = Field(23.0, ge=0, le=1000)
    roll_inertia: float = Field(4.3e10, gt=0, le=1e18)
    pitch_inertia: float = Field(4.3e10, gt=0, le=1e18)
    yaw_inertia: float = Field(2.6e10, gt=0, le=1e18)
    dofs: tuple[str, ...] = ("surge", "pitch")
    center_of_mass: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """The platform's centre of mass relative to the reference point O [m]."""
    includes_superstructure: bool = True
    """True: mass, inertias and centre of mass are the whole structure's (Table 5.1); false: the
    platform's alone, and the tower's and tip body's are added."""
    reference_point: tuple[float, float, float] | None = None
    """O in the hull's frame (waterline z = 0) [m] for the BEM and for data given about another
    point; None: the Table 5.1 hull's centre of mass."""
    mooring_stiffness: tuple[tuple[float, ...], ...] | tuple[float, ...] | None = None
    """Linear mooring stiffness about O: six diagonal values or a 6×6 matrix [N/m, N, N·m/rad]."""
    added_damping: tuple[tuple[float, ...], ...] | tuple[float, ...] | None = None
    """A linear damping on the platform about O beside the radiation's and the members' (OpenFAST's
    HydroDyn AddBLin): six diagonal values or a 6×6 matrix [N·s/m, N·s, N·m·s/rad]; None: none."""
    quadratic_damping: tuple[tuple[float, ...], ...] | tuple[float, ...] | None = None
    """A quadratic drag on the platform's own velocity about O, ``f_i = −Σ_j B_ij |ẋ_j| ẋ_j``
    (OpenFAST's HydroDyn AddBQuad): six diagonal values or a 6×6 matrix [N·s²/m², N·s², N·m·s²/rad²],
    linearised stochastically per sea state with the members' drag (``semisub.hydro.morison``), the
    quadratic drag itself in the time-domain check; None: none."""
    static_load: tuple[float, float, float, float, float, float] | None = None
    """The net static load on the structure at rest about O, ``[F_x, F_y, F_z, M_x, M_y, M_z]``
    [N, N, N, N·m, N·m, N·m]: buoyancy less every weight, the lines' pretension and any preload
    (OpenFAST's HydroDyn AddF0); ``semisub import-openfast`` writes the deck's.  A mean load on the
    rigid DOFs, giving the mean offset and tilt ``K⁻¹F`` in ``evaluate`` and ``sweep``; None: the
    hull in balance at rest (semisub's model is linear about the undisplaced platform).  The tip
    body's offset weight moment ``m_tip g x_tip`` is part of the net ``M_y`` here; its elastic share,
    which bends the tower whatever balances the hull, is on the superstructure's DOFs always
    (:func:`semisub.experiment.static_load`)."""
    displaced_volume: float | None = Field(None, gt=0, le=1e9)
    """V [m³], needed only to move hydrostatic data to another reference height."""
    columns: tuple["ColumnConfig", ...] = ()
    """The hull as vertical columns (each an upper cylinder on a lower one); () : the Table 5.1 hull."""
    members: tuple["MemberConfig", ...] = ()
    """Slender members (pontoons, braces, the columns' drag, heave plates) by the Morison equation,
    their drag linearised per sea state (``semisub.hydro.morison``); () : none."""

    @field_validator("members")
    @classmethod
    def _member_names(cls, v: tuple) -> tuple:
        names = [m.name for m in v if m.name]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"platform.members name {dup[0]!r} twice: give each member its own name")
        seen: dict = {}
        for k, m in enumerate(v, start=1):
            key = (tuple(sorted((tuple(m.end_a), tuple(m.end_b)))), m.diameter)
            if key in seen:
                raise ValueError(f"platform.members[{k}] repeats platform.members[{seen[key]}] (the same ends and "
                                 f"diameter {m.diameter} m): its drag would count twice")
            seen[key] = k
        strips = sum(m.strips() for m in v)
        if strips > MAX_STRIPS:
            raise ValueError(f"platform.members give {strips} strips, more than {MAX_STRIPS}: raise their "
                             "strip_length (1 m is HydroDyn's) or merge members")
        return v

    @field_validator("mooring_stiffness", "added_damping", "quadratic_damping", mode="before")
    @classmethod
    def _six_or_six_by_six(cls, v, info):
        """Six numbers or six rows of six, said in those words (not pydantic's type text)."""
        key = f"platform.{info.field_name}"
        if v is not None and not isinstance(v, (list, tuple)):
            raise ValueError(f"{key} = {v!r} is not allowed: give six diagonal values (surge … yaw) or a 6×6 matrix, "
                             "six rows of six")
        if v is None:
            return v
        rows = [isinstance(x, (list, tuple)) for x in v]
        if any(rows) and not all(rows):
            k = rows.index(False) if rows[0] else rows.index(True)
            raise ValueError(f"{key} mixes numbers and rows (entry {k + 1} is {v[k]!r}): give six diagonal values "
                             "(surge … yaw) or a 6×6 matrix, six rows of six")
        if all(rows) and v:
            lengths = [len(r) for r in v]
            if len(v) != 6:
                raise ValueError(f"{key} has {len(v)} rows: a 6×6 matrix needs six rows of six values (or give six "
                                 "diagonal values, surge … yaw)")
            bad = next((k for k, n in enumerate(lengths) if n != 6), None)
            if bad is not None:
                raise ValueError(f"{key} row {bad + 1} has {lengths[bad]} values: a 6×6 matrix needs six in each row")
        return v

    @field_validator("static_load")
    @classmethod
    def _plausible_static_load(cls, v: tuple | None) -> tuple | None:
        if v is None:
            return v
        for d, x in zip(RIGID_DOFS, v):
            if not math.isfinite(x) or abs(x) > MAX_STATIC_LOAD:
                unit = "N" if RIGID_DOFS.index(d) < 3 else "N·m"
                raise ValueError(f"platform.static_load {d} = {x!r} {unit} is not allowed: a finite load of magnitude "
                                 f"at most {MAX_STATIC_LOAD:g} (a 15-MW semisubmersible's buoyancy is 2e8 N)")
        return v

    @field_validator("dofs")
    @classmethod
    def _known_dofs(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        if not v:
            raise ValueError("platform.dofs = [] is not allowed: keep at least one rigid DOF")
        for d in v:
            if d not in RIGID_DOFS:
                raise ValueError(
                    f"platform.dofs contains {d!r}: allowed are {', '.join(RIGID_DOFS)}"
                )
        if len(set(v)) != len(v):
            raise ValueError(f"platform.dofs = {list(v)!r} has duplicates")
        return tuple(d for d in RIGID_DOFS if d in v)


class ColumnConfig(_Section):
    """One vertical column of a multi-column hull (the BEM mesh), waterline at z = 0."""

    x: float = Field(0.0, ge=-1e4, le=1e4)
    y: float = Field(0.0, ge=-1e4, le=1e4)
    upper_diameter: float = Field(gt=0, le=1000)
    upper_draft: float = Field(gt=0, le=1000)
    lower_diameter: float | None = Field(None, gt=0, le=1000)
    lower_height: float = Field(0.0, ge=0, le=1000)

    @model_validator(mode="after")
    def _base(self) -> "ColumnConfig":
        if self.lower_height > 0 and self.lower_diameter is None:
            raise ValueError("platform.columns: lower_diameter is required with lower_height > 0")
        if self.lower_diameter is not None and self.lower_height == 0:
            raise ValueError(f"platform.columns lower_diameter = {self.lower_diameter} is not allowed without "
                             "lower_height > 0: a base column needs its height (it would be ignored)")
        if self.lower_diameter is not None and self.lower_diameter < self.upper_diameter:
            raise ValueError(f"platform.columns lower_diameter = {self.lower_diameter} is not allowed: must not be "
                             f"less than upper_diameter = {self.upper_diameter} (a base column under an upper one)")
        return self


MAX_STRIPS = 20000
"""Most strips all members may give (the linearisation holds strips × sea components arrays)."""


class MemberConfig(_Section):
    """One slender cylinder of the hull (``[[platform.members]]``), in the hull's frame (z up, the
    still-water level z = 0, as ``platform.columns`` and the mesh; O is ``platform.reference_point``): its drag always; its inertia, buoyancy and waterplane too unless the
    potential-flow model already holds it (``potential_flow = true``)."""

    name: str | None = Field(None, min_length=1, max_length=64)
    end_a: tuple[float, float, float]
    """[m] one end."""
    end_b: tuple[float, float, float]
    """[m] the other end."""
    diameter: float = Field(gt=0, le=200)
    """[m]"""
    drag_coefficient: float = Field(0.0, ge=0, le=20)
    """C_D across the axis (OC4: 0.56 main column, 0.61 upper columns, 0.68 base columns, 0.63 pontoons)."""
    end_drag_coefficients: tuple[float, float] = (0.0, 0.0)
    """Axial C_D of the flat ends at end_a and end_b on the area πD²/4 (OC4's heave plates: 9.6 under
    the base columns)."""
    added_mass_coefficient: float | None = Field(None, ge=0, le=10)
    """C_a across the axis (default 1, a circular cylinder's); only for a member outside the
    potential-flow model."""
    potential_flow: bool = False
    """true: the member is part of the potential-flow hull (a column of ``platform.columns``, or in
    the WAMIT/file data), so only its drag is added."""
    strip_length: float = Field(1.0, gt=0, le=100)
    """[m] the largest strip of the discretisation (HydroDyn's MDivSize)."""

    @field_validator("end_a", "end_b")
    @classmethod
    def _finite_end(cls, v: tuple[float, float, float], info) -> tuple[float, float, float]:
        if not all(math.isfinite(x) and abs(x) <= 1e4 for x in v):
            raise ValueError(f"platform.members.{info.field_name} = {list(v)} is not allowed: three finite "
                             "coordinates [x, y, z] in m within ±10 km")
        return v

    @field_validator("end_drag_coefficients")
    @classmethod
    def _end_drag(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not all(math.isfinite(x) and 0 <= x <= 50 for x in v):
            raise ValueError(f"platform.members.end_drag_coefficients = {list(v)} is not allowed: two axial drag "
                             "coefficients in [0, 50] (end_a, end_b)")
        return v

    def strips(self) -> int:
        """The number of strips its wetted part is cut into (as ``hydro.morison.discretise``)."""
        za, zb = self.end_a[2], self.end_b[2]
        if za >= 0 and zb >= 0:
            return 0
        length = math.dist(self.end_a, self.end_b)
        wet = length if za < 0 and zb < 0 else length * (-min(za, zb)) / abs(za - zb)
        return max(1, math.ceil(wet / self.strip_length - 1e-9))

    @model_validator(mode="after")
    def _member(self) -> "MemberConfig":
        what = f"platform.members {self.name!r}" if self.name else f"platform.members (end_a = {list(self.end_a)})"
        length = math.dist(self.end_a, self.end_b)
        if length < 1e-6:
            raise ValueError(f"{what}: end_a = end_b = {list(self.end_a)}: a member needs a length")
        if length > 1000:
            raise ValueError(f"{what}: its length {length:.4g} m is not allowed: a hull's member is at most 1000 m")
        za, zb = self.end_a[2], self.end_b[2]
        ez = abs(za - zb) / length
        top = max(za, zb)
        if top < 0 and top + 0.5 * self.diameter * math.sqrt(max(1 - ez**2, 0.0)) > 0:
            raise ValueError(f"{what}: its surface reaches above the still-water level (axis at z = {top:g} m, "
                             f"diameter {self.diameter} m) while both ends are under it: a member is wholly under "
                             "water or crosses the surface")
        if (za < 0) != (zb < 0) and not self.potential_flow and ez < 0.5:
            raise ValueError(f"{what}: it crosses the surface {math.degrees(math.acos(ez)):.0f}° from the vertical: "
                             "its waterplane is taken as a point area πD²/4/|e_z|, which needs it within 60° of the "
                             "vertical; split it at the surface, or set potential_flow = true if the BEM holds it")
        if not self.potential_flow and self.diameter > length:
            raise ValueError(f"{what}: diameter {self.diameter} m exceeds its length {length:.4g} m: strip theory "
                             "needs a slender member (give a short, wide body as potential_flow = true, its drag "
                             "as end_drag_coefficients)")
        for k, (cd, z) in enumerate(zip(self.end_drag_coefficients, (za, zb))):
            if cd > 0 and z >= 0:
                raise ValueError(f"{what}: end_drag_coefficients[{k + 1}] = {cd} at end_{'ab'[k]} (z = {z:g} m) is not "
                                 "allowed: that end is dry")
        if self.potential_flow and self.added_mass_coefficient is not None:
            raise ValueError(f"{what}: added_mass_coefficient = {self.added_mass_coefficient} is not allowed with "
                             "potential_flow = true: the potential-flow model holds its added mass")
        if min(self.end_a[2], self.end_b[2]) >= 0:
            raise ValueError(f"{what}: both ends at or above the still-water level (z = {self.end_a[2]}, "
                             f"{self.end_b[2]}): nothing of it is wetted")
        if self.potential_flow and self.drag_coefficient == 0 and not any(self.end_drag_coefficients):
            raise ValueError(f"{what}: potential_flow = true with no drag_coefficient or end_drag_coefficients adds "
                             "nothing: give its drag or remove it")
        return self

    def member(self):
        """The numerics' :class:`~semisub.hydro.morison.Member`."""
        from .hydro.morison import Member

        ca = 0.0 if self.potential_flow else (1.0 if self.added_mass_coefficient is None
                                              else self.added_mass_coefficient)
        return Member(self.end_a, self.end_b, self.diameter, self.drag_coefficient, ca, self.end_drag_coefficients,
                      self.potential_flow, self.strip_length, self.name or "")


class SectionConfig(_Section):
    """One station of the tower's section table (z above the tower base)."""

    z: float = Field(ge=0, le=1000)
    diameter: float | None = Field(None, gt=0, le=100)
    thickness: float | None = Field(None, gt=0, le=10)
    bending_stiffness: float | None = Field(None, gt=0, le=1e16)
    mass_per_length: float | None = Field(None, gt=0, le=1e7)

    @model_validator(mode="after")
    def _one_kind(self) -> "SectionConfig":
        tube = self.diameter is not None and self.thickness is not None
        direct = self.bending_stiffness is not None and self.mass_per_length is not None
        if tube == direct:
            raise ValueError(f"superstructure.sections at z = {self.z}: give either diameter and thickness (a steel "
                             "tube) or bending_stiffness and mass_per_length, not both or neither")
        if tube and 2 * self.thickness > self.diameter:
            raise ValueError(f"@thickness = {self.thickness:g} is not allowed with diameter = {self.diameter:g} (z = "
                             f"{self.z:g} m): a tube's wall is at most half its outer diameter [m]")
        return self


class MassDamperConfig(_Section):
    """A mass damper on the superstructure, fore-aft (``[[superstructure.mass_dampers]]``): a
    tuned mass damper, or with an actuator on its stroke (``control.actuators``) an active or
    hybrid one.  Its stroke is a DOF of the model named ``name``."""

    name: str | None = None
    """The stroke's DOF name, ``d1``, ``d2``, … (default: by position)."""
    mass: float = Field(gt=0, le=1e8)
    """[kg]"""
    height: float | None = Field(None, ge=0, le=1000)
    """[m] above the superstructure's base (default: its top)."""
    frequency: float | None = Field(None, gt=0, le=100)
    """[Hz] its own natural frequency on a fixed base, √(k/m)/2π; or give ``stiffness``."""
    stiffness: float | None = Field(None, gt=0, le=1e12)
    """[N/m]"""
    damping_ratio: float | None = Field(None, ge=0, lt=1)
    """c / (2 √(k m)); or give ``damping`` (default: undamped)."""
    damping: float | None = Field(None, ge=0, le=1e12)
    """[N·s/m]"""
    stroke_limit: float | None = Field(None, gt=0, le=100)
    """[m] the end stops, ± from the rest position (reported against; the saturated run's stops)."""
    force_limit: float | None = Field(None, gt=0, le=1e9)
    """[N] the largest force between mass and structure when the damper is active (its stroke named
    in ``control.actuators``); reported against, and clipped in the saturated time-domain run."""

    @field_validator("name")
    @classmethod
    def _name(cls, v: str | None) -> str | None:
        if v is not None and not re.fullmatch(r"d[1-9][0-9]{0,2}", v):
            raise ValueError(f"superstructure.mass_dampers.name = {v!r} is not allowed: use d1, d2, … d999")
        return v

    @model_validator(mode="after")
    def _one_each(self) -> "MassDamperConfig":
        if (self.frequency is None) == (self.stiffness is None):
            raise ValueError("@frequency / stiffness: give exactly one of frequency [Hz] and stiffness [N/m] "
                             f"(got {'both' if self.frequency is not None else 'neither'})")
        if self.damping_ratio is not None and self.damping is not None:
            raise ValueError("@damping_ratio / damping: give at most one of damping_ratio and damping (got both)")
        return self

    def spring(self) -> float:
        """k [N/m]."""
        return self.stiffness if self.stiffness is not None else self.mass * (2 * math.pi * self.frequency) ** 2

    def dashpot(self) -> float:
        """c [N·s/m]."""
        if self.damping is not None:
            return self.damping
        return 2.0 * (self.damping_ratio or 0.0) * math.sqrt(self.spring() * self.mass)


class SuperstructureConfig(_Section):
    """Flexible cantilever (Section 5.2, Table 5.1)."""

    elements: int = Field(4, ge=1, le=500)
    length: float = Field(10.0, gt=0, le=1000)
    youngs_modulus: float = Field(1.718e11, ge=1e6, le=1e13)
    section_width: float = Field(0.05, gt=0, le=100)
    section_depth: float = Field(0.1, gt=0, le=100)
    second_moment_of_area: float | None = Field(None, gt=0, le=1e4)
    mass_per_length: float = Field(39.3, gt=0, le=1e7)
    mount_height: float = Field(46.0, ge=-1000, le=1000)
    mass_matrix: Literal["consistent", "dissertation"] = "consistent"
    damping_ratio: float = Field(0.0, ge=0, lt=1)
    damping_model: Literal["modal", "rayleigh"] = "modal"
    sections: tuple[SectionConfig, ...] = ()
    """Section table along the height (linear between stations); () : the uniform beam above."""
    density: float | None = Field(None, gt=0, le=1e5)
    """Material density of a tube section table [kg/m³] (effective, with paint, bolts, flanges)."""
    tip_mass: float = Field(0.0, ge=0, le=1e9)
    tip_offset: tuple[float, float] = (0.0, 0.0)
    """[dx, dz] of the tip body's centre of mass from the top [m]."""
    tip_inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Ixx, Iyy, Izz of the tip body about its centre of mass [kg·m²]."""
    gravity: bool = False
    """The weight's geometric stiffness of the superstructure (axial load) and its P-delta coupling."""
    mass_dampers: tuple[MassDamperConfig, ...] = ()
    """Mass dampers riding on the superstructure (their strokes are DOFs ``d1``, …)."""

    def damper_names(self) -> tuple[str, ...]:
        """The strokes' DOF names, in order."""
        return tuple(d.name or f"d{k + 1}" for k, d in enumerate(self.mass_dampers))

    @model_validator(mode="after")
    def _dampers(self) -> "SuperstructureConfig":
        names = self.damper_names()
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"superstructure.mass_dampers name {dup[0]!r} twice: give each damper its own name")
        top = self.sections[-1].z if self.sections else self.length
        for d, n in zip(self.mass_dampers, names):
            if d.height is not None and d.height > top:
                raise ValueError(f"superstructure.mass_dampers {n}: height = {d.height} is not allowed: within 0 … "
                                 f"{top:g} m (the superstructure's base to its top)")
        return self

    @model_validator(mode="after")
    def _sections(self) -> "SuperstructureConfig":
        if not self.sections:
            return self
        kinds = {s.diameter is not None for s in self.sections}
        if len(kinds) > 1:
            raise ValueError("superstructure.sections mixes tube stations and EI/mass stations: use one kind")
        zs = [s.z for s in self.sections]
        if len(zs) < 2 or zs[0] != 0 or any(b <= a for a, b in zip(zs, zs[1:])):
            raise ValueError(f"superstructure.sections z = {zs} is not allowed: at least two stations, the first "
                             "at 0 (the tower base), strictly increasing [m]")
        if "length" in self.model_fields_set and abs(self.length - zs[-1]) > 1e-9 * zs[-1]:
            raise ValueError(f"superstructure.length = {self.length} disagrees with the last section station "
                             f"z = {zs[-1]}: remove length (the table sets it)")
        if self.sections[0].diameter is not None and self.density is None:
            raise ValueError("superstructure.density [kg/m³] is required with a tube section table")
        spans = len(mesh_stations(zs, self.elements)) - 1  # a table's steps are not spans (conventions)
        if spans > self.elements:
            raise ValueError(f"superstructure.elements = {self.elements} is not allowed: the section table has "
                             f"{spans} sections and needs at least one element each")
        if "length" not in self.model_fields_set:
            # the table sets it: so that the resolved configuration, dumped and read again (a sweep's
            # worker, a segment override), holds the length the table gives, not the default 10 m
            return self.model_copy(update={"length": zs[-1]})
        return self

    @property
    def tower_length(self) -> float:
        """L [m]: the section table's top, or ``length``."""
        return self.sections[-1].z if self.sections else self.length

    @property
    def area_moment(self) -> float:
        """I_yy [m⁴]: given, or ``depth·width³/12`` (Table 5.1: L_y L_x³/12)."""
        if self.second_moment_of_area is not None:
            return self.second_moment_of_area
        return self.section_depth * self.section_width**3 / 12.0

    @property
    def bending_stiffness(self) -> float:
        """EI [N·m²]."""
        return self.youngs_modulus * self.area_moment


def _mode_label(v: str, key: str) -> str:
    if str(v) in RIGID_DOFS:
        return str(v)
    parts = str(v).split()
    if (len(parts) != 2 or parts[0] not in ("rigid", "elastic") or not (parts[1].isascii() and parts[1].isdigit())
            or int(parts[1]) < 1):
        raise ValueError(
            f"{key} = {v!r} is not allowed: use 'rigid N', 'elastic N' (N >= 1, see `semisub modes`) "
            f"or a rigid DOF ({', '.join(RIGID_DOFS)}) for the rigid mode it dominates"
        )
    return f"{parts[0]} {int(parts[1])}"


class ControlModeConfig(_Section):
    """One controlled mode: exactly one of the ways to set its weight (absolute or relative)."""

    mode: str
    weight: float | None = Field(None, description="R* (real) or R22 (complex)")
    closed_loop_eigenvalue: float | None = None
    closed_loop_ratio: float | None = None
    target_real_part: float | None = None
    real_part_shift: float | None = None
    target_damping_ratio: float | None = None
    added_damping_ratio: float | None = None

    @field_validator("mode")
    @classmethod
    def _label(cls, v: str) -> str:
        return _mode_label(v, "control.modes.mode")

    @model_validator(mode="after")
    def _one(self) -> "ControlModeConfig":
        problem = mode_settings_error(self.mode, self)
        if problem:
            raise ValueError(problem)
        return self


class ThrusterConfig(_Section):
    """A thruster on the platform (``[[control.thrusters]]``): a force at a point of the hull along a
    direction, with a first-order bandwidth, a force limit, a rate limit and a dead time."""

    name: str | None = None
    """``t1``, ``t2``, … (default: by position); name it in ``control.actuators``."""
    position: tuple[float, float, float]
    """[m] from the platform's reference point O (x forward, z up)."""
    direction: Literal["surge", "sway", "heave"] | tuple[float, float, float] = "surge"
    """The axis it pushes along, or a vector [x, y, z] (normalised)."""
    bandwidth: float | None = Field(None, gt=0, le=100)
    """[Hz] first-order corner frequency (default: instantaneous)."""
    force_limit: float | None = Field(None, gt=0, le=1e9)
    """[N]"""
    rate_limit: float | None = Field(None, gt=0, le=1e10)
    """[N/s]"""
    dead_time: float = Field(0.0, ge=0, le=10)
    """[s] its own, beyond ``control.dead_time``."""

    @field_validator("name")
    @classmethod
    def _name(cls, v: str | None) -> str | None:
        if v is not None and not re.fullmatch(r"t[1-9][0-9]{0,2}", v):
            raise ValueError(f"control.thrusters.name = {v!r} is not allowed: use t1, t2, … t999")
        return v

    @field_validator("position")
    @classmethod
    def _position(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if not all(math.isfinite(x) and abs(x) <= 1000 for x in v):
            raise ValueError(f"control.thrusters.position = {list(v)} is not allowed: three finite coordinates "
                             "within ±1000 m of the reference point")
        return v

    @field_validator("direction")
    @classmethod
    def _direction(cls, v):
        if isinstance(v, str):
            return v
        big = max((abs(x) for x in v), default=0.0) if all(math.isfinite(x) for x in v) else math.nan
        if not math.isfinite(big) or big == 0 or not math.isfinite(sum((x / big) ** 2 for x in v)):
            raise ValueError(f"control.thrusters.direction = {list(v)} is not allowed: a finite, non-zero vector "
                             "[x, y, z] (or surge, sway, heave)")
        return v

    def unit_direction(self) -> tuple[float, float, float]:
        """The direction as a unit vector."""
        if isinstance(self.direction, str):
            return {"surge": (1.0, 0.0, 0.0), "sway": (0.0, 1.0, 0.0), "heave": (0.0, 0.0, 1.0)}[self.direction]
        big = max(abs(x) for x in self.direction)  # scaled first: no underflow or overflow
        scaled = [x / big for x in self.direction]
        norm = math.sqrt(sum(x * x for x in scaled))
        return tuple(x / norm for x in scaled)


class ControlConfig(_Section):
    """Independent Modal-Space Control (Section 4.3) and the actuators that realise it."""

    modes: tuple[ControlModeConfig, ...] = ()
    actuators: tuple[str, ...] = ()
    """DOF names (a force on the DOF, or a mass damper's stroke ``d1``) and thruster names (``t1``);
    empty: the thrusters if any, else a force on every DOF but the dampers' strokes."""
    thrusters: tuple[ThrusterConfig, ...] = ()
    dead_time: float = Field(0.0, ge=0, le=10)
    """[s] from measurement to force, every actuator (computation, communication)."""

    def thruster_names(self) -> tuple[str, ...]:
        """The thrusters' names, in order."""
        return tuple(t.name or f"t{k + 1}" for k, t in enumerate(self.thrusters))

    @model_validator(mode="after")
    def _thrusters(self) -> "ControlConfig":
        names = self.thruster_names()
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"control.thrusters name {dup[0]!r} twice: give each thruster its own name")
        if self.actuators:
            left = [n for n in names if n not in self.actuators]
            if left:
                raise ValueError(f"control.thrusters {', '.join(left)} is not in control.actuators = "
                                 f"{list(self.actuators)}: name every thruster there (or leave control.actuators "
                                 "empty: the thrusters alone)")
        return self


class ObserverTargetConfig(_Section):
    """One mode's observer eigenvalue: absolute ``eigenvalue = [re, im]`` [1/s] (pairs by their
    Im ≥ 0 member) or relative to the open loop, ``shift = [Δre, Δim]`` or
    ``added_damping_ratio``."""

    mode: str
    eigenvalue: tuple[float, float] | None = None
    shift: tuple[float, float] | None = None
    added_damping_ratio: float | None = None

    @field_validator("mode")
    @classmethod
    def _label(cls, v: str) -> str:
        return _mode_label(v, "observer.targets.mode")

    @model_validator(mode="after")
    def _one(self) -> "ObserverTargetConfig":
        problem = target_settings_error(self.mode, self)
        if problem:
            raise ValueError(problem)
        return self


class ObserverConfig(_Section):
    """Modal observer (Section 4.4) and the velocity measurements it uses."""

    method: Literal["place", "kalman"] = "place"
    placement: Literal["min_noise", "decoupled", "full"] = "min_noise"
    control_model: Literal["applied", "modal"] = "applied"
    sensors: tuple[str, ...] = ()
    observed: tuple[str, ...] = ()
    targets: tuple[ObserverTargetConfig, ...] = ()
    noise_fraction: float = Field(0.01, ge=0, le=10)
    noise_rms: tuple[float, ...] = ()
    process_noise_intensity: float = Field(1.0, gt=0, description='[s]')

    @field_validator("observed")
    @classmethod
    def _labels(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        return tuple(_mode_label(x, "observer.observed") for x in v)

    @field_validator("noise_rms")
    @classmethod
    def _nonneg(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        for x in v:
            if x < 0:
                raise ValueError(f"observer.noise_rms contains {x!r}: must be >= 0")
        return v


class SimulationConfig(_Section):
    """Discrete-time simulation (Section 4.5)."""

    duration: float = Field(120.0, gt=0, le=1e5)
    time_step: float = Field(0.01, gt=0, le=10)
    integrator: Literal["exact", "euler"] = "exact"
    initial_state: Literal["rest"] = "rest"


class ScenarioConfig(_Section):
    """The Section 5.3 scenario: what the plant feels beyond the estimated force."""

    unmodelled: Literal["band_random", "band_difference", "white", "none"] = "band_random"
    unmodelled_fraction: float = Field(0.25, ge=0, le=10)
    band_components: int = Field(20, ge=1, le=10000)


class SegmentOverrideConfig(_Section):
    """Overrides for one segment's design (dotted keys, as with --set)."""

    segment: int = Field(ge=1)
    set: tuple[str, ...] = ()


class CurrentConfig(_Section):
    """A uniform current under the still-water level (``[current]``): its mean drag on the members
    (``platform.members``, relative velocity) and the drag linearised about it."""

    speed: float = Field(0.0, ge=0, le=10)
    """[m/s]; 0: none."""
    heading: float = Field(0.0, ge=-360, le=360)
    """[deg] the direction it flows towards, from +x (the waves' direction) towards +y."""

    def velocity(self) -> tuple[float, float, float]:
        h = math.radians(self.heading)
        return (self.speed * math.cos(h), self.speed * math.sin(h), 0.0)


class WindConfig(_Section):
    """Wind on a rotor at the superstructure's top (``[wind]``, ``semisub.sea.wind``): its mean
    thrust, its aerodynamic damping and its turbulent thrust, in the design model (the damping)
    and on the truth plant (all three)."""

    mean_speed: float = Field(0.0, ge=0, le=80)
    """[m/s] the one-hour mean at ``reference_height``; 0: no wind."""
    reference_height: float = Field(10.0, ge=1, le=1000)
    """[m] above the still-water level."""
    shear_exponent: float = Field(0.14, ge=0, le=1)
    """α of the power-law profile (IEC 61400-3: 0.14 offshore)."""
    air_density: float = Field(1.225, gt=0, le=5)
    """[kg/m³]"""
    spectrum: Literal["kaimal", "froya", "none"] = "kaimal"
    """The turbulence at the hub: Kaimal (IEC 61400-1, for a rotor), Frøya (NORSOK N-003 / ISO
    19901-1, for platforms and superstructures) or none (the mean wind alone)."""
    turbulence_intensity: float | None = Field(None, gt=0, le=1)
    """σ_u / U at the hub for Kaimal (required with it); Frøya has its own."""
    rotor_diameter: float | None = Field(None, gt=0, le=500)
    """[m] the rotor's diameter (NREL 5-MW: 126)."""
    direction: float = Field(0.0, ge=-180, le=180)
    """[deg] Where the wind blows toward, from the platform's +x axis (OpenFAST's InflowWind
    ``PropagationDir``); the rotor faces it (yawed into the wind). Its fore-aft part acts on
    semisub's fore-aft model: the mean thrust and drag and the turbulent force times cos θ, the
    aerodynamic damping times cos² θ; the side-to-side part (sway, roll) is left out."""
    hub_above_top: float = Field(0.0, ge=-50, le=50)
    """[m] the hub centre above the superstructure's top (NREL 5-MW on OC4: 90 − 87.6 = 2.4)."""
    thrust_coefficient: float | None = Field(None, ge=0, le=3)
    """C_T at the mean hub speed (operating NREL 5-MW near rated ≈ 0.75; a parked, feathered rotor
    ≈ 0.05–0.1)."""
    thrust_derivative: float | None = Field(None, ge=-1e8, le=1e8)
    """dT/dU [N·s/m] at the operating point (an operating rotor's controller makes it differ from
    ρ_a A C_T U, even negative above rated); default ρ_a A C_T U."""
    tower_drag_coefficient: float = Field(0.0, ge=0, le=3)
    """C_D of the superstructure's sections across the wind (a tube ≈ 0.5–0.7; 0: no tower drag), on
    its diameters (``superstructure.sections``) or the uniform beam's ``section_width``."""
    components: int = Field(2000, ge=10, le=100000)
    """Sinusoids carrying the turbulence on the truth plant, log-spaced over ``frequency_range``."""
    frequency_range: tuple[float, float] = (0.001, 20.0)
    """[rad/s] of the turbulent thrust's components, within [1e-5, 1000]."""

    @model_validator(mode="before")
    @classmethod
    def _renamed(cls, data: Any) -> Any:
        if isinstance(data, dict) and "hub_height" in data:
            raise ValueError(f"wind.hub_height = {data['hub_height']!r} is renamed wind.hub_above_top: the hub "
                             "centre's height above the superstructure's top, not above the water (NREL 5-MW: 2.4)")
        return data

    @model_validator(mode="after")
    def _wind(self) -> "WindConfig":
        if self.mean_speed == 0:
            if self.rotor_diameter is not None or self.tower_drag_coefficient > 0:
                import logging

                logging.getLogger("semisub").warning(
                    "wind.mean_speed = 0: no wind, so the rotor and the tower drag of [wind] act on nothing "
                    "(give wind.mean_speed for them to)")
            return self
        if self.rotor_diameter is None and self.thrust_coefficient is not None:
            raise ValueError("wind.thrust_coefficient needs wind.rotor_diameter (the rotor it is the coefficient of)")
        if self.rotor_diameter is None and self.tower_drag_coefficient == 0:
            raise ValueError(f"wind.mean_speed = {self.mean_speed} needs something for it to act on: "
                             "wind.rotor_diameter and wind.thrust_coefficient (a rotor) or wind.tower_drag_coefficient")
        if self.rotor_diameter is None and (self.thrust_derivative is not None or self.hub_above_top != 0):
            raise ValueError("wind.thrust_derivative and wind.hub_above_top are not allowed without a rotor "
                             "(wind.rotor_diameter)")
        if self.spectrum == "kaimal" and self.turbulence_intensity is None:
            raise ValueError("wind.spectrum = 'kaimal' needs wind.turbulence_intensity (σ_u/U at the hub, e.g. "
                             "IEC class B: 0.14 (0.75 U + 5.6)/U), or spectrum = 'froya' or 'none'")
        if self.spectrum != "kaimal" and self.turbulence_intensity is not None:
            raise ValueError(f"wind.turbulence_intensity is not allowed with wind.spectrum = {self.spectrum!r}: "
                             "only Kaimal's spectrum reads it")
        lo, hi = self.frequency_range
        if not (1e-5 <= lo < hi <= 1000.0):
            raise ValueError(f"wind.frequency_range = {list(self.frequency_range)} is not allowed: use [min, max] "
                             "in rad/s with 1e-5 ≤ min < max ≤ 1000")
        return self


class RotorConfig(_Section):
    """The operating rotor as its controller runs it (``[rotor]``, issue 42, ``semisub.turbine``): the
    steady operating point at the wind's mean hub speed (rotor speed, blade pitch, thrust) from the
    rotor's performance table and the controller's schedule, instead of a fixed
    ``wind.thrust_coefficient``.  Either ``controller`` (a ROSCO DISCON.IN: its PerfFileName table,
    its torque law, rated speed and torque, minimum pitch and peak shaving) or the table and the
    schedule by keys."""

    controller: str | None = None
    """A ROSCO controller input (DISCON.IN); its rotor performance table is the one it names."""
    performance_table: str | None = None
    """A ROSCO rotor performance table (Cp_Ct_Cq), without ``controller``."""
    rated_speed: float | None = Field(None, gt=0, le=100)
    """[rpm] the rotor's rated speed (without ``controller``)."""
    minimum_speed: float = Field(0.0, ge=0, le=100)
    """[rpm] the rotor's minimum speed (region 1½)."""
    optimal_tsr: float | None = Field(None, gt=0, le=100)
    """λ* the torque law tracks below rated (without ``controller``)."""
    rated_power: float | None = Field(None, gt=0, le=1e9)
    """[W] the electrical rated power (without ``controller``); the rotor's above rated is
    rated_power / generator_efficiency, at rated speed."""
    generator_efficiency: float = Field(1.0, gt=0, le=1)
    """Of the generator (ROSCO's VS_GenEff / 100), without ``controller``."""
    minimum_pitch: float = Field(0.0, ge=-90, le=90)
    """[deg] the blades' pitch below rated (without ``controller``)."""
    peak_shaving_wind_speeds: tuple[float, ...] = ()
    """[m/s] rising hub wind speeds of the minimum-pitch schedule (peak shaving; without ``controller``)."""
    peak_shaving_pitch: tuple[float, ...] = ()
    """[deg] the minimum pitch at each of ``peak_shaving_wind_speeds`` (linear between, flat beyond)."""
    gearbox_efficiency: float = Field(1.0, gt=0, le=1)
    """Of the gearbox (ElastoDyn's GBoxEff / 100; DISCON.IN does not hold it)."""
    cut_in: float | None = Field(None, gt=0, le=80)
    """[m/s] at the hub: below it the rotor idles (refused: not an operating point)."""
    cut_out: float | None = Field(None, gt=0, le=80)
    """[m/s] at the hub: above it the rotor is parked (refused: not an operating point)."""

    @model_validator(mode="after")
    def _one_source(self) -> "RotorConfig":
        keys = ("performance_table", "rated_speed", "optimal_tsr", "rated_power")
        own = ("performance_table", "rated_speed", "minimum_speed", "optimal_tsr", "rated_power",
               "generator_efficiency", "minimum_pitch", "peak_shaving_wind_speeds", "peak_shaving_pitch")
        given = [k for k in own if getattr(self, k) != type(self).model_fields[k].default]
        if self.controller is not None and given:
            raise ValueError(f"rotor.{given[0]} is not allowed with rotor.controller: the controller input sets "
                             "the table and the schedule (give one or the other)")
        u, p = self.peak_shaving_wind_speeds, self.peak_shaving_pitch
        if len(u) != len(p):
            raise ValueError(f"rotor.peak_shaving_wind_speeds has {len(u)} values and rotor.peak_shaving_pitch "
                             f"{len(p)}: one pitch per wind speed")
        if u and (u[0] < 0 or any(b <= a for a, b in zip(u, u[1:])) or not all(math.isfinite(x) for x in u)):
            raise ValueError(f"rotor.peak_shaving_wind_speeds = {list(u)} is not allowed: finite, rising from ≥ 0 m/s")
        if any(not (math.isfinite(x) and abs(x) <= 90) for x in p):
            raise ValueError(f"rotor.peak_shaving_pitch = {list(p)} is not allowed: within ±90°")
        if self.controller is None and given:
            missing = [k for k in keys if getattr(self, k) is None]
            if missing:
                raise ValueError(f"rotor.{given[0]} = {getattr(self, given[0])!r} needs rotor.{missing[0]}: without "
                                 "rotor.controller give " + ", ".join(f"rotor.{k}" for k in keys))
        if self.minimum_speed > (self.rated_speed or math.inf):
            raise ValueError(f"rotor.minimum_speed = {self.minimum_speed} rpm is not allowed: above rotor.rated_speed "
                             f"= {self.rated_speed} rpm")
        if self.cut_in is not None and self.cut_out is not None and not self.cut_in < self.cut_out:
            raise ValueError(f"rotor.cut_in = {self.cut_in} is not allowed with rotor.cut_out = {self.cut_out} m/s: "
                             "cut-in must be below cut-out")
        return self

    @property
    def given(self) -> bool:
        """Whether the section describes a rotor."""
        return self.controller is not None or self.performance_table is not None


EVALUABLE = tuple(s for s in EVALUATED if s != "uncontrolled")
"""The strategies ``evaluation.strategies`` may name (``evaluate`` always runs the uncontrolled one)."""


class EvaluationConfig(_Section):
    """Whole-spectrum evaluation on the independent truth plant (``semisub evaluate``)."""

    segments: tuple[int, ...] = ()
    single_segment: int | None = Field(None, ge=1)
    filter_type: Literal["butter", "cheby1", "bessel"] = "butter"
    filter_order: int = Field(2, ge=1, le=8)
    truth_components: int = Field(300, ge=1, le=20000)
    truth_refinement: bool = True
    """Refine the truth sea's equal bins around each resonance of the uncontrolled truth plant they
    do not resolve (false: the equal bins alone, e.g. a record of whole difference periods that
    must equal the frequency domain exactly)."""
    truth_frequency_range: tuple[float, float] = (0.15, 1.9)
    radiation_order: int = Field(16, ge=1, le=40)
    duration: float = Field(300.0, gt=0, le=1e5)
    time_step: float = Field(0.02, gt=0, le=10)
    lqr_control_weight: float = Field(1e3, ge=1e-12, le=1e12)
    seed: int = Field(7, ge=0, le=2**63 - 1)
    segment_overrides: tuple[SegmentOverrideConfig, ...] = ()
    warmup: float = Field(0.0, ge=0, le=1e5)
    """Start of the time-domain statistics [s] (the start-up transient is left out)."""
    whole_sea_frequency: float | None = Field(None, gt=0)
    """Frequency of the whole-sea design model [rad/s]; None: the resonance of its least-damped rigid pair."""
    whole_sea_effort: float | None = Field(None, ge=1e-6, le=1e6)
    """The whole-sea IMSC's effort scalar; None: the one that spends the single-segment IMSC's
    RMS pitch moment (or its last rigid DOF's force), so the default comparison is at equal effort."""
    whole_sea_observer: Literal["mixed", "force_model", "modal"] = "mixed"
    """Which observer estimates the whole-sea IMSC's modes: "mixed" the drift modes by the Kalman
    predictor with the sea's force model and the rest by the modal observer; "force_model" every mode
    by that predictor; "modal" every mode by the modal observer (Eqs. 4.53–4.60)."""
    loads_in_design: bool = True
    """Whether the whole-sea IMSC's force-model observer and the H2 bound model the loads beside the
    waves (the wind's turbulence, the slow drift: ``[wind]``, the members' drift) as well as the waves'
    force, and the H2 bound weights each response by its uncontrolled RMS with them (false: the waves
    alone, as the dissertation; the loads still act on the truth plant)."""
    h2_control_weight: float = Field(1.0, ge=1e-12, le=1e12)
    """r of the H2 bound's weighting (responses over their uncontrolled RMS, forces over a reference)."""
    shaping_resonators: int = Field(16, ge=2, le=64)
    effort_points: int = Field(9, ge=0, le=200)
    """Points of each strategy's effort sweep (0: no trade-off curves)."""
    effort_range: tuple[float, float] = (0.01, 100.0)
    """The effort scalar's range (multiplies every IMSC weight, or r of LQG and H2)."""
    strategies: tuple[Literal[EVALUABLE], ...] | None = None  # type: ignore[valid-type]
    """The strategies ``semisub evaluate`` runs beside the uncontrolled reference (which it always
    runs): any of single_segment, all_segments, whole_sea, lqg, h2; None: every one; []: the
    uncontrolled response alone."""
    workers: int = Field(2, ge=1, le=256)
    """Local worker processes for the strategies' trade-off curves, matches and drag about their
    own loops, used where those would take several times what a worker takes to build the plant
    (1: all in this process).  The numbers do not depend on it."""


SWEPT = tuple(s for s in STRATEGIES if s != "uncontrolled")
"""The strategies ``sweep.strategies`` may name (every sweep runs the uncontrolled reference)."""


class SweepConfig(_Section):
    """A site: a scatter diagram of sea states × strategies × seeds (``semisub sweep``)."""

    hs: tuple[float, ...] = ()
    """Significant wave heights of the scatter diagram's rows [m]."""
    tp: tuple[float, ...] = ()
    """Peak periods of its columns [s]."""
    probability: tuple[tuple[float, ...], ...] = ()
    """Occurrence probability of each (hs, tp) sea state, rows hs, columns tp."""
    scatter_file: str | None = None
    """A CSV of ``hs,tp,probability`` rows instead of the three keys above."""
    spectrum: Literal["jonswap"] = "jonswap"
    peak_enhancement: float = Field(3.3, ge=1, le=10)
    """JONSWAP γ of every sea state (1: the Pierson–Moskowitz shape at Tp)."""
    strategies: tuple[Literal[SWEPT], ...] = ("whole_sea", "whole_sea_fixed")  # type: ignore[valid-type]
    """Beside the uncontrolled reference, any of the strategies (semisub.conventions.STRATEGIES):
    whole_sea designed for each sea state; whole_sea_fixed designed once at [sea] and evaluated
    everywhere; single_segment, the dissertation's IMSC per sea state; all_segments, every segment's IMSC
    band-filtered; lqg, the centralised baseline; h2, the bound; and with mass dampers configured
    without_dampers, the plant without them, uncontrolled (the passive dampers' reference)."""
    seeds: tuple[int, ...] = (1,)
    duration: float = Field(10800.0, gt=0, le=1e7)
    """Duration of the statistics: expected maxima and damage-equivalent loads [s] (3 h)."""
    wohler_exponent: float = Field(4.0, ge=1, le=20)
    """m of the S–N curve for the tower-base damage-equivalent load."""
    equivalent_frequency: float = Field(1.0, gt=0, le=100)
    """[Hz] N_eq = equivalent_frequency × duration cycles of the damage-equivalent load."""
    time_domain: tuple[tuple[float, float], ...] | None = None
    """[hs, tp] sea states also simulated (every strategy and seed) to check the frequency domain and
    count rainflow cycles; None: the most probable one; []: none."""
    time_domain_duration: float | None = Field(None, gt=0, le=1e6)
    """Length of those records [s]; None: one difference period 2π/Δω of the truth sea."""
    workers: int = Field(2, ge=1, le=256)
    """Local worker processes (without --scheduler)."""
    scheduler_timeout: float = Field(10.0, gt=0, le=3600)
    """[s] How long to try to reach a --scheduler before refusing it."""


class Config(_Section):
    """The whole configuration; each stage reads its own section."""

    def case_settings(self) -> CaseSettings:
        """The plain settings the design and the run of one segment read."""
        c, o, s, sc = self.control, self.observer, self.simulation, self.scenario
        requests = tuple(
            ModeRequest.of(m.mode, weight=m.weight,
                        closed_loop_eigenvalue=m.closed_loop_eigenvalue, target_real_part=m.target_real_part,
                        target_damping_ratio=m.target_damping_ratio, closed_loop_ratio=m.closed_loop_ratio,
                        real_part_shift=m.real_part_shift, added_damping_ratio=m.added_damping_ratio)
            for m in c.modes)
        return CaseSettings(
            control=ControlSettings(requests, tuple(c.actuators) or c.thruster_names(), tuple(
                Thruster(name, tuple(t.position), t.unit_direction(),
                         None if t.bandwidth is None else 2 * math.pi * t.bandwidth, t.force_limit, t.rate_limit,
                         t.dead_time) for t, name in zip(c.thrusters, c.thruster_names())), c.dead_time),
            observer=ObserverSettings(
                method=o.method, placement=o.placement, control_model=o.control_model,
                sensors=tuple(o.sensors), observed=tuple(o.observed),
                targets=tuple(ObserverTarget(tg.mode, None if tg.eigenvalue is None else complex(*tg.eigenvalue),
                                             None if tg.shift is None else complex(*tg.shift),
                                             tg.added_damping_ratio) for tg in o.targets),
                noise_fraction=o.noise_fraction, noise_rms=tuple(o.noise_rms),
                process_noise_intensity=o.process_noise_intensity),
            simulation=SimulationSettings(s.duration, s.time_step, s.integrator, s.initial_state),
            scenario=ScenarioSettings(sc.unmodelled, sc.unmodelled_fraction, sc.band_components),
            sea=SeaDescription(self.sea.spectrum, self.sea.convention, self.sea.significant_wave_height),
            seed=self.sea.seed,
        )

    @model_validator(mode="after")
    def _cross_keys(self) -> "Config":
        """Every check that involves more than one key, all reported at once, at load time."""
        problems = _cross_key_problems(self)
        if problems:
            raise ValueError("; ".join(problems))
        return self

    sea: SeaConfig = SeaConfig()
    hydrodynamics: HydrodynamicsConfig = HydrodynamicsConfig()
    platform: PlatformConfig = PlatformConfig()
    superstructure: SuperstructureConfig = SuperstructureConfig()
    control: ControlConfig = ControlConfig()
    observer: ObserverConfig = ObserverConfig()
    simulation: SimulationConfig = SimulationConfig()
    scenario: ScenarioConfig = ScenarioConfig()
    evaluation: EvaluationConfig = EvaluationConfig()
    sweep: SweepConfig = SweepConfig()
    wind: WindConfig = WindConfig()
    rotor: RotorConfig = RotorConfig()
    current: CurrentConfig = CurrentConfig()


MAX_BEM_FREQUENCIES = 400
"""Most BEM frequencies per solve (a 2 m mesh takes ~0.5 s per frequency here)."""
MIN_STEPS = 10
"""Fewest samples a simulated record may have (RMS, maxima and the report need a record)."""
MAX_STEPS = 2_000_000
"""Most samples a simulated record may have (about 0.6 GiB per 40 recorded signals)."""


def _model_dofs(cfg: "Config") -> list[str]:
    """The DOF names the configured model will have (rigid DOFs kept, then q1 … q2n, then the mass
    dampers' strokes)."""
    return (list(cfg.platform.dofs) + [f"q{k}" for k in range(1, 2 * cfg.superstructure.elements + 1)]
            + list(cfg.superstructure.damper_names()))


def _cross_key_problems(cfg: "Config") -> list[str]:
    """Every problem between keys a single key's validation cannot see, each one line naming its key."""
    return (_sea_problems(cfg) + _record_problems(cfg) + _matrix_problems(cfg) + _model_key_problems(cfg)
            + _evaluation_problems(cfg) + _sweep_problems(cfg) + _rotor_problems(cfg))


def _rotor_problems(cfg: "Config") -> list[str]:
    """A rotor is one of a fixed thrust coefficient and a regulated ``[rotor]``; its files exist."""
    w, r = cfg.wind, cfg.rotor
    out: list[str] = []
    if r.given and w.thrust_coefficient is not None:
        out.append(f"wind.thrust_coefficient = {w.thrust_coefficient} is not allowed with [rotor]: the rotor's "
                   "operating point gives it (remove one)")
    if r.given and w.thrust_derivative is not None:
        out.append(f"wind.thrust_derivative = {w.thrust_derivative} is not allowed with [rotor]: the rotor's "
                   "operating point gives it")
    if r.given and w.rotor_diameter is None:
        out.append("[rotor] needs wind.rotor_diameter (the performance table's rotor)")
    if w.mean_speed > 0 and w.rotor_diameter is not None and w.thrust_coefficient is None and not r.given:
        out.append("wind.rotor_diameter needs the rotor's thrust: wind.thrust_coefficient (a fixed C_T) or [rotor] "
                   "(the operating point from its controller)")
    for key in ("controller", "performance_table"):
        path = getattr(r, key)
        if path is not None and not Path(path).is_file():
            out.append(f"rotor.{key} = {path!r}: " + ("a folder, not a file" if Path(path).is_dir() else "no such file"))
    return out


def _sea_problems(cfg: "Config") -> list[str]:
    """The current against the members, the sea's and the BEM's frequencies, the hull's shape."""
    out: list[str] = []
    if cfg.current.speed > 0 and not any(m.drag_coefficient > 0 or any(m.end_drag_coefficients)
                                         for m in cfg.platform.members):
        out.append(f"current.speed = {cfg.current.speed} needs platform.members with a drag coefficient: the "
                   "current acts through the members' drag (give the columns as members with potential_flow = true)")
    sea, hy, ev, sim = cfg.sea, cfg.hydrodynamics, cfg.evaluation, cfg.simulation
    if sea.frequency_range is not None:
        lo, hi = sea.frequency_range
        if not 0 <= lo < hi:
            out.append(f"sea.frequency_range = [{lo}, {hi}] is not allowed: use [min >= 0, max > min] in rad/s")
    w0, w1, count = hy.bem_frequencies
    if not (w0 > 0 and (w1 > w0 and 2 <= count <= MAX_BEM_FREQUENCIES or w1 == w0 and count == 1)):
        out.append(f"hydrodynamics.bem_frequencies = [{w0}, {w1}, {count}] is not allowed: use "
                   f"[min > 0, max > min, 2 <= count <= {MAX_BEM_FREQUENCIES}] (or [w, w, 1]) in rad/s")
    if cfg.platform.upper_diameter > cfg.platform.lower_diameter:
        out.append(f"platform.upper_diameter = {cfg.platform.upper_diameter} is not allowed: must not exceed "
                   f"platform.lower_diameter = {cfg.platform.lower_diameter} (an upper cylinder on a lower one)")
    return out


def _record_problems(cfg: "Config") -> list[str]:
    """Each record's length against its time step."""
    out: list[str] = []
    sim, ev = cfg.simulation, cfg.evaluation
    for key, step, length in (("simulation", sim.time_step, sim.duration), ("evaluation", ev.time_step, ev.duration)):
        if length < MIN_STEPS * step:
            out.append(f"{key}.duration = {length} is not allowed: it must hold at least {MIN_STEPS} samples of "
                       f"{key}.time_step = {step} s (≥ {MIN_STEPS * step:g} s)")
        elif length / step > MAX_STEPS:
            out.append(f"{key}.duration / {key}.time_step = {length / step:.3g} samples is not allowed: at most "
                       f"{MAX_STEPS:.0e} (a record of that length needs {length / step * 8 * 40 / 2**30:.3g} GiB "
                       "or more)")
    return out


def _matrix_problems(cfg: "Config") -> list[str]:
    """The platform's matrices: shape, magnitude, definiteness, DOFs the model keeps."""
    out: list[str] = []
    for key, value, units, why, symmetric in (
            ("platform.mooring_stiffness", cfg.platform.mooring_stiffness, "N/m, N, N·m/rad",
             "a mooring restores, it does not push the platform away", True),
            ("platform.added_damping", cfg.platform.added_damping, "N·s/m, N·s, N·m·s/rad",
             "a damping dissipates, it does not feed energy in", False),
            ("platform.quadratic_damping", cfg.platform.quadratic_damping, "N·s²/m², N·s², N·m·s²/rad²",
             "a drag dissipates, it does not feed energy in (and one on the platform's own velocity is symmetric, "
             "as HydroDyn's AddBQuad of a real hull is)", True)):
        if value is None:
            continue
        flat = all(isinstance(v, (int, float)) for v in value)
        ragged = [k for k, r in enumerate(value, start=1) if not flat and len(r) != 6]
        if ragged and len(value) == 6:
            k = ragged[0]
            out.append(f"{key} row {k} has {len(value[k - 1])} values: a 6×6 matrix needs six in each row [{units}]")
            continue
        shape = (len(value),) if flat else (len(value), *sorted({len(r) for r in value}))
        if shape not in ((6,), (6, 6)):
            out.append(f"{key} has shape {shape}: give six diagonal values (surge … yaw) or a 6×6 matrix [{units}]")
            continue
        big = max(abs(float(x)) for x in flat_values(value)) if value else 0.0
        if key != "platform.quadratic_damping" and big > MAX_PLATFORM_MATRIX:
            out.append(f"{key} has an entry of magnitude {big:.3g} [{units}]: at most {MAX_PLATFORM_MATRIX:g} (a "
                       "15-MW semisubmersible's largest is about 1e10; a fixed foundation's 1e12)")
            continue
        out += mooring_problems(value, key, why, symmetric=symmetric)
        if key != "platform.mooring_stiffness":  # a damping on a DOF the model does not keep would be lost
            full = six_by_six(value)
            lost = [(i, j) for i in range(6) for j in range(6) if full[i][j] != 0
                    and (RIGID_DOFS[i] not in cfg.platform.dofs or RIGID_DOFS[j] not in cfg.platform.dofs)]
            if lost:
                i, j = lost[0]
                gone = RIGID_DOFS[i] if RIGID_DOFS[i] not in cfg.platform.dofs else RIGID_DOFS[j]
                out.append(f"{key} {RIGID_DOFS[i]}–{RIGID_DOFS[j]} entry = {full[i][j]:g} is not allowed: "
                           f"platform.dofs {list(cfg.platform.dofs)} does not keep {gone}, so it would be dropped "
                           f"(give 0 in the rows and columns of {gone}, or keep {gone})")
        if key == "platform.quadratic_damping":
            entries = [abs(float(x)) for x in flat_values(value) if x != 0]
            bad = [x for x in entries if not QUADRATIC_DAMPING_RANGE[0] <= x <= QUADRATIC_DAMPING_RANGE[1]]
            if bad:
                out.append(f"{key} has an entry of magnitude {bad[0]:.3g} [{units}]: nonzero entries must lie within "
                           f"[{QUADRATIC_DAMPING_RANGE[0]:g}, {QUADRATIC_DAMPING_RANGE[1]:g}] (a 15-MW semisubmersible's "
                           "largest is 4.8e10)")
    return out


def _model_key_problems(cfg: "Config") -> list[str]:
    """The static load, sensors, actuators and noise against the model's DOFs."""
    out: list[str] = []
    if cfg.platform.static_load is not None:
        for d, x in zip(RIGID_DOFS, cfg.platform.static_load):
            if x != 0 and d not in cfg.platform.dofs:
                unit = "N" if RIGID_DOFS.index(d) < 3 else "N·m"
                out.append(f"platform.static_load {d} = {x:g} {unit} is not allowed: platform.dofs "
                           f"{list(cfg.platform.dofs)} does not keep {d}, so the load would be dropped (give 0, or "
                           f"keep {d})")
    dofs = _model_dofs(cfg)
    for key, names, have in (("observer.sensors", cfg.observer.sensors, dofs),
                             ("control.actuators", cfg.control.actuators, dofs + list(cfg.control.thruster_names()))):
        out += dof_name_problems(key, names, have)
    n_sensors = len(cfg.observer.sensors) or len(dofs)
    if cfg.observer.noise_rms and len(cfg.observer.noise_rms) != n_sensors:
        out.append(f"observer.noise_rms has {len(cfg.observer.noise_rms)} values: it needs one per sensor "
                   f"({n_sensors}, observer.sensors)")
    return out


def _evaluation_problems(cfg: "Config") -> list[str]:
    """The evaluation's frequency and effort ranges, warm-up, segments and overrides."""
    out: list[str] = []
    sea, ev = cfg.sea, cfg.evaluation
    lo, hi = ev.truth_frequency_range
    if not 0 < lo < hi:
        out.append(f"evaluation.truth_frequency_range = [{lo}, {hi}] is not allowed: use [min > 0, max > min] in rad/s")
    if ev.strategies is not None and len(set(ev.strategies)) != len(ev.strategies):
        out.append(f"evaluation.strategies {list(ev.strategies)} lists an entry twice")
    elo, ehi = ev.effort_range
    if not 0 < elo <= ehi:
        out.append(f"evaluation.effort_range = [{elo}, {ehi}] is not allowed: use [min > 0, max ≥ min]")
    if ev.effort_points == 1 or (ev.effort_points > 1 and elo == ehi):
        out.append(f"evaluation.effort_points = {ev.effort_points} is not allowed with effort_range [{elo}, {ehi}]: "
                   "a curve needs ≥ 2 points over a range with max > min (0: no curves)")
    if ev.warmup >= ev.duration:
        out.append(f"evaluation.warmup = {ev.warmup} is not allowed: must be < evaluation.duration = {ev.duration} s")
    segs = list(ev.segments) or list(range(1, sea.segments + 1))
    if len(set(segs)) != len(segs):
        out.append(f"evaluation.segments = {segs} lists a segment twice (overlapping bands)")
    bad = [s for s in segs if not 1 <= s <= sea.segments]
    if bad:
        out.append(f"evaluation.segments contains {bad[0]}: segments are 1..{sea.segments} (sea.segments)")
    single = ev.single_segment or sea.segment
    if single not in segs:
        out.append(f"evaluation.single_segment = {single} is not among evaluation.segments {segs}")
    for o in ev.segment_overrides:
        if o.segment not in segs:
            out.append(f"evaluation.segment_overrides names segment {o.segment}, which is not controlled ({segs})")
    return out


def _sweep_problems(cfg: "Config") -> list[str]:
    """The site's scatter diagram, seeds, strategies and time-domain records."""
    out: list[str] = []
    ev = cfg.evaluation
    sw = cfg.sweep
    if sw.probability and (len(sw.probability) != len(sw.hs) or any(len(r) != len(sw.tp) for r in sw.probability)):
        out.append(f"sweep.probability is {len(sw.probability)} rows of {sorted({len(r) for r in sw.probability})} "
                   f"values: it needs one row per sweep.hs ({len(sw.hs)}) of one value per sweep.tp ({len(sw.tp)})")
    elif sw.probability and any(p < 0 for r in sw.probability for p in r):
        i, j = next((i, j) for i, r in enumerate(sw.probability) for j, p in enumerate(r) if p < 0)
        out.append(f"sweep.probability row {i + 1}, column {j + 1} (Hs {sw.hs[i]:g} m, Tp {sw.tp[j]:g} s) = "
                   f"{sw.probability[i][j]:g} is not allowed: a probability is >= 0")
    elif sw.probability and sum(map(sum, sw.probability)) <= 0:
        out.append("sweep.probability is not allowed: every value is 0; the sum must be positive")
    if any(h <= 0 for h in sw.hs) or any(t <= 0 for t in sw.tp):
        out.append(f"sweep.hs = {list(sw.hs)} / sweep.tp = {list(sw.tp)} are not allowed: must be > 0 (m, s)")
    if sw.scatter_file and (sw.hs or sw.tp or sw.probability):
        out.append("sweep.scatter_file is not allowed together with sweep.hs/tp/probability: give one of them")
    if not sw.seeds:
        out.append("sweep.seeds = [] is not allowed: give at least one seed")
    bad_seed = [x for x in sw.seeds if not 0 <= x <= 2**63 - 1]
    if bad_seed:
        out.append(f"sweep.seeds contains {bad_seed[0]}: seeds are integers 0 … 2⁶³ − 1")
    dw = (ev.truth_frequency_range[1] - ev.truth_frequency_range[0]) / ev.truth_components  # the bins of the truth sea
    record = sw.time_domain_duration if sw.time_domain_duration is not None else 2 * math.pi / dw if dw > 0 else 0.0
    key = "sweep.time_domain_duration" if sw.time_domain_duration is not None else \
        "sweep.time_domain_duration (unset: one difference period 2π/Δω of the truth sea)"
    if sw.time_domain != () and record / ev.time_step > MAX_STEPS:
        out.append(f"{key} = {record:.6g} s is not allowed: {record / ev.time_step:.3g} samples of evaluation.time_step "
                   f"= {ev.time_step} s, at most {MAX_STEPS:.0e} (the record would need "
                   f"{record / ev.time_step * 8 * 60 / 2**30:.3g} GiB or more)")
    elif sw.time_domain != () and record < MIN_STEPS * ev.time_step:
        out.append(f"{key} = {record:.6g} s is not allowed: a time-domain check needs at least {MIN_STEPS} samples of "
                   f"evaluation.time_step = {ev.time_step} s (≥ {MIN_STEPS * ev.time_step:g} s)")
    if "without_dampers" in sw.strategies and not cfg.superstructure.mass_dampers:
        out.append("sweep.strategies names 'without_dampers', but superstructure.mass_dampers is empty: there is no "
                   "damper to leave out")
    if len(set(sw.seeds)) != len(sw.seeds) or len(set(sw.strategies)) != len(sw.strategies):
        out.append(f"sweep.seeds {list(sw.seeds)} / sweep.strategies {list(sw.strategies)} list an entry twice")
    return out


MAX_STATIC_LOAD = 1e12
"""The largest magnitude an entry of ``platform.static_load`` may have [N, N·m]."""


MAX_PLATFORM_MATRIX = 1e13
"""The largest magnitude an entry of ``platform.mooring_stiffness`` or ``added_damping`` may have [SI]."""


MOORING_SYMMETRY = 1e-3
"""Largest |K_ij − K_ji| / √(|K_ii K_jj|) a mooring stiffness (or a quadratic damping) may have: a
linearised mooring is symmetric, each pair judged on its own two DOFs' scale."""


QUADRATIC_DAMPING_RANGE = (1e-6, 1e14)
"""The magnitudes a nonzero entry of ``platform.quadratic_damping`` may have [SI]: the IEA 15-MW
semisubmersible's AddBQuad runs from 9.2e5 (surge) to 4.8e10 (yaw)."""


def six_by_six(value) -> list[list[float]]:
    """A platform matrix key's value (six diagonal values or six rows of six) as its 6×6 rows."""
    if all(isinstance(v, (int, float)) for v in value):
        return [[float(value[i]) if i == j else 0.0 for j in range(6)] for i in range(6)]
    return [[float(v) for v in row] for row in value]


def mooring_problems(k, key: str = "platform.mooring_stiffness",
                     why: str = "a mooring restores, it does not push the platform away",
                     symmetric: bool = True) -> list[str]:
    """A mooring stiffness (six diagonal values or 6×6) must be symmetric and positive semi-definite: a
    negative eigenvalue is a mooring that pushes the platform away (not a mooring).  With ``key`` another
    matrix of that form (a damping: its symmetric part positive semi-definite, ``symmetric`` False)."""
    import numpy as np

    a = np.array(six_by_six(k))
    if not np.all(np.isfinite(a)):
        return [f"{key} is not allowed: every entry must be a finite number"]
    if float(np.abs(a).max()) == 0.0:
        return []
    from .matrices import indefinite_direction, pair_asymmetry

    asym, i, j = pair_asymmetry(a)
    if symmetric and asym > MOORING_SYMMETRY:
        return [f"{key} is not allowed: it is not symmetric ({RIGID_DOFS[i]}–{RIGID_DOFS[j]} = {a[i, j]:.6g}, "
                f"{RIGID_DOFS[j]}–{RIGID_DOFS[i]} = {a[j, i]:.6g}; |K_ij − K_ji| / √(|K_ii K_jj|) = {asym:.2g} > "
                f"{MOORING_SYMMETRY:g})"]
    why_not = indefinite_direction(a)
    if why_not is None:
        return []
    kind, k, x = why_not
    if kind == "diagonal":
        what = f"its {RIGID_DOFS[k]} diagonal entry is {x:.6g}"
    elif kind == "coupled":
        what = f"{RIGID_DOFS[k]} has a zero diagonal but couples to {RIGID_DOFS[x]} ({a[k, x]:.6g})"
    else:
        what = f"eigenvalue {x:.3g} of the matrix scaled by its diagonal, mostly {RIGID_DOFS[k]}"
    return [f"{key} is not allowed: it is not positive semi-definite ({what}): {why}"]


PlatformConfig.model_rebuild()

SECTIONS = {
    "sea": SeaConfig,
    "wind": WindConfig,
    "current": CurrentConfig,
    "hydrodynamics": HydrodynamicsConfig,
    "platform": PlatformConfig,
    "superstructure": SuperstructureConfig,
    "control": ControlConfig,
    "observer": ObserverConfig,
    "simulation": SimulationConfig,
    "scenario": ScenarioConfig,
    "evaluation": EvaluationConfig,
    "sweep": SweepConfig,
}


def _parse_value(text: str) -> Any:
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _known_paths(model: type[BaseModel], prefix: str = "") -> list[str]:
    out = []
    for name, field in model.model_fields.items():
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            out.extend(_known_paths(ann, f"{prefix}{name}."))
        else:
            out.append(f"{prefix}{name}")
    return out


ENTRY_KEYS = {"control.modes": "mode", "observer.targets": "mode", "evaluation.segment_overrides": "segment"}
"""The field that names an entry of an array of tables in ``section.array[label].key=value``
(any other array's entries are picked by their 1-based position, ``[N]``)."""

EXCLUSIVE = {"control.modes": ("weight", "closed_loop_eigenvalue", "closed_loop_ratio", "target_real_part",
                                "real_part_shift", "target_damping_ratio", "added_damping_ratio"),
             "observer.targets": ("eigenvalue", "shift", "added_damping_ratio")}
"""Keys of which an entry holds exactly one: setting one of them replaces the entry's other."""


def _split_path(path: str, source: str) -> list[tuple[str, str | None]]:
    """``control.modes[elastic 1].weight`` → [("control", None), ("modes", "elastic 1"), ("weight", None)]."""
    import re

    out = []
    for part in re.split(r"\.(?![^\[]*\])", path.strip()):
        m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[([^\[\]]+)\])?", part.strip())
        if m is None:
            raise ConfigError(f"{source} {path!r} is not allowed: use section.key=value or "
                              "section.array[entry].key=value")
        out.append((m.group(1), None if m.group(2) is None else m.group(2).strip()))
    return out


def _same_label(array: str, a: Any, b: str) -> bool:
    if array.endswith(".modes") or array.endswith(".targets"):
        try:
            return _mode_label(str(a), array) == _mode_label(b, array)
        except ValueError:
            return str(a) == b
    return str(a) == b


def _entry(node: list, array: str, label: str, source: str, path: str) -> dict:
    """The one entry of ``array`` that ``label`` names (by its ENTRY_KEYS field, or its position)."""
    key = ENTRY_KEYS.get(array)
    entries = [e for e in node if isinstance(e, dict)]
    if key is not None:
        hits = [e for e in entries if key in e and _same_label(array, e[key], label)]
        have = ", ".join(str(e.get(key)) for e in entries) or "none"
        if not hits:
            raise ConfigError(f"{source} {path!r}: no entry of {array} has {key} = {label!r} (entries: {have}); "
                              f"give the whole array to add one")
        if len(hits) > 1:
            raise ConfigError(f"{source} {path!r}: {len(hits)} entries of {array} have {key} = {label!r}")
        return hits[0]
    if not (label.isascii() and label.isdigit()) or not 1 <= int(label) <= len(entries):
        raise ConfigError(f"{source} {path!r}: {array} entries are picked by position here, 1 … {len(entries)} "
                          f"(got {label!r})")
    return entries[int(label) - 1]


def apply_overrides(raw: dict[str, Any], overrides: list[str], source: str = "--set") -> dict[str, Any]:
    """Apply ``section.key=value`` overrides to a raw (unvalidated) config dict (a copy).

    One entry of an array of tables is ``section.array[label].key=value``: the entry whose naming
    field (:data:`ENTRY_KEYS`: ``control.modes[pitch]``, ``observer.targets[elastic 1]``,
    ``evaluation.segment_overrides[3]``) equals ``label``, or, for other arrays, the ``label``-th
    entry (1-based: ``superstructure.sections[2].diameter``).  Setting one of the keys of which an
    entry holds exactly one (:data:`EXCLUSIVE`, e.g. a mode's ``weight`` or ``real_part_shift``)
    replaces the entry's other.

    ``source`` names where the overrides came from in messages (``--set``, or e.g.
    ``evaluation.segment_overrides.set``).
    """
    data = copy.deepcopy(raw)
    if isinstance(overrides, str):
        raise ConfigError(f"{source}: give a list of 'section.key=value' strings, not one string ({overrides!r})")
    for item in overrides:
        if not isinstance(item, str):
            raise ConfigError(f"{source} {item!r} is not allowed: each override is a 'section.key=value' string")
        if "\n" in item or "\r" in item:
            raise ConfigError(f"{source} {item.splitlines()[0]!r}…: one override per --set (the value holds a line break)")
        if "=" not in item:
            raise ConfigError(f"{source} {item!r} is not allowed: use section.key=value")
        path, text = item.split("=", 1)
        path = path.strip()
        keys = _split_path(path, source)
        if len(keys) < 2 or keys[0][0] not in _top_level() or keys[0][1] is not None:
            raise ConfigError(
                f"{source} {path!r} is not a known key{_did_you_mean(keys[0][0], list(_top_level()))}: "
                f"use section.key with section one of {', '.join(_top_level())}"
            )
        node: Any = data
        done: list[str] = []
        for k, label in keys[:-1]:
            done.append(k)
            if label is None:
                node = node.setdefault(k, {})
                if not isinstance(node, dict):
                    raise ConfigError(f"{source} {path!r}: {k!r} is not a section")
                continue
            array = ".".join(done)
            items = node.get(k) if isinstance(node, dict) else None
            if not isinstance(items, list):
                raise ConfigError(f"{source} {path!r}: {array} is not an array of tables in this configuration"
                                  + (" (it has no entries: give the whole array)" if items is None else ""))
            node = _entry(items, array, label, source, path)
            last = keys[-1][0]
            if last in EXCLUSIVE.get(array, ()):
                for other in EXCLUSIVE[array]:
                    node.pop(other, None)
        if keys[-1][1] is not None:
            raise ConfigError(f"{source} {path!r}: name a key of the entry, e.g. {path}.weight=…")
        picked = [".".join(k for k, _ in keys[:i + 1]) for i, (_, lab) in enumerate(keys) if lab is not None]
        if picked and ENTRY_KEYS.get(picked[-1]) == keys[-1][0] and keys[-2][1] is not None:
            raise ConfigError(f"{source} {path!r}: the entry is named by its {keys[-1][0]}, which --set cannot "
                              f"change; give the whole {picked[-1]} array")
        node[keys[-1][0]] = _parse_value(text.strip())
    return data


def _top_level() -> list[str]:
    return list(Config.model_fields)


def _user_path(loc: tuple, data: Any) -> str:
    """A validation location as the user writes it: an entry of an array of tables by its label
    (``control.modes[pitch].weight``) or its 1-based position (``superstructure.sections[2].z``),
    as ``--set`` takes them, instead of pydantic's 0-based ``control.modes.1.weight``."""
    out: list[str] = []
    node = data
    for part in loc:
        if isinstance(part, str) and ("[" in part or part.startswith(("literal", "tuple", "list", "float", "int"))) \
                and out and not (isinstance(node, dict) and part in node):
            continue  # a tag of pydantic's union members (``tuple[float, ...]``, ``literal['surge', …]``)
        if isinstance(part, int) and out:
            array = ".".join(p.split("[")[0] for p in out)
            entry = node[part] if isinstance(node, list) and 0 <= part < len(node) else None
            key = ENTRY_KEYS.get(array)
            label = entry.get(key) if isinstance(entry, dict) and key else None
            out[-1] += f"[{label}]" if label is not None else f"[{part + 1}]"
            node = entry
            continue
        out.append(str(part))
        node = node.get(part) if isinstance(node, dict) else None
    return ".".join(out)


def _did_you_mean(name: str, known: list[str]) -> str:
    """`` (did you mean 'workers'?)`` for the known name closest to a mistyped one, else ``""``."""
    import difflib

    close = difflib.get_close_matches(name, known, n=1, cutoff=0.75)
    return f" (did you mean {close[0]!r}?)" if close else ""


def format_error(err: ValidationError, data: dict[str, Any]) -> str:
    e = err.errors()[0]
    loc = _user_path(tuple(e["loc"]), data)
    msg = e["msg"]
    if msg.startswith("Value error, "):
        text = msg[len("Value error, "):]
        return (f"{loc}." if loc else "") + text[1:] if text.startswith("@") else text
    if e["type"] == "extra_forbidden":
        model = _model_at(e["loc"][:-1])
        allowed = ", ".join(model.model_fields) if model else ""
        guess = _did_you_mean(str(e["loc"][-1]), list(model.model_fields) if model else [])
        return f"unknown config key {loc!r}{guess}: allowed keys here are {allowed}"
    value = e.get("input")
    if e["type"] == "missing" and e["loc"] and isinstance(e["loc"][-1], int) and isinstance(value, (list, tuple)):
        # a fixed-length list one short: name the list and its length, not pydantic's missing index
        loc = _user_path(tuple(e["loc"][:-1]), data)
        want = _tuple_length(e["loc"][:-1])
        return (f"{loc} = {list(value)!r} is not allowed: give {want if want else 'more'} values "
                f"(it has {len(value)})")
    if e["type"] == "too_long" and isinstance(value, (list, tuple)) and _tuple_length(tuple(e["loc"])):
        return (f"{loc} = {list(value)!r} is not allowed: give {_tuple_length(tuple(e['loc']))} values "
                f"(it has {len(value)})")
    if isinstance(value, dict):
        value = "{…}"
    return f"{loc} = {value!r} is not allowed: {msg[0].lower() + msg[1:]}"


def _tuple_length(loc: tuple) -> int | None:
    """The fixed length of the tuple field at a validation location (None: not a fixed-length tuple)."""
    import typing

    model = _model_at(loc[:-1]) if loc else None
    field = model.model_fields.get(str(loc[-1])) if model is not None else None
    if field is None:
        return None
    for ann in [field.annotation, *typing.get_args(field.annotation)]:
        args = typing.get_args(ann)
        if typing.get_origin(ann) is tuple and args and Ellipsis not in args:
            return len(args)
    return None


def _model_at(loc: tuple) -> type[BaseModel] | None:
    """The pydantic model a validation location points into (``control.modes.0`` → ControlModeConfig)."""
    import typing

    model: type[BaseModel] | None = Config
    for part in loc:
        if model is None or isinstance(part, int):
            continue
        field = model.model_fields.get(str(part))
        if field is None:
            return model
        candidates = [field.annotation, *typing.get_args(field.annotation)]
        model = next((c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)), None)
    return model


def config_from_dict(data: dict[str, Any]) -> Config:
    """Validate a raw dict into a frozen :class:`Config`; one-line :class:`ConfigError`."""
    _reject_nonfinite(data)
    try:
        return Config.model_validate(data)
    except ValidationError as err:
        raise ConfigError(format_error(err, data)) from None


def _reject_nonfinite(data: Any, prefix: str = "") -> None:
    """Refuse NaN and ±inf anywhere, naming the key as ``--set`` takes it: an entry of an array of
    tables by its label or 1-based position (``control.thrusters[2].rate_limit``)."""
    if isinstance(data, dict):
        for k, v in data.items():
            _reject_nonfinite(v, f"{prefix}{k}.")
    elif isinstance(data, list):
        tables = any(isinstance(v, dict) for v in data)
        for k, v in enumerate(data):
            if tables and isinstance(v, dict):
                key = ENTRY_KEYS.get(".".join(p.split("[")[0] for p in prefix[:-1].split(".")))
                label = v.get(key) if key else None
                _reject_nonfinite(v, f"{prefix[:-1]}[{label if label is not None else k + 1}].")
            else:
                _reject_nonfinite(v, prefix)
    elif isinstance(data, float) and not math.isfinite(data):
        raise ConfigError(f"{prefix[:-1]} = {data!r} is not allowed: must be finite")


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read a TOML file into a dict; one-line :class:`ConfigError` on failure."""
    p = Path(path)
    try:
        with p.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError(f"config file {str(p)!r} does not exist") from None
    except IsADirectoryError:
        raise ConfigError(f"config file {str(p)!r} is a directory: give a TOML file") from None
    except PermissionError:
        raise ConfigError(f"config file {str(p)!r} is not readable (permission denied)") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"config file {str(p)!r} is not UTF-8 text (byte {exc.start}): TOML must be UTF-8") from None
    except tomllib.TOMLDecodeError as exc:
        header = _unclosed_header(p)
        raise ConfigError(f"config file {str(p)!r} is not valid TOML: "
                          + (header or str(exc).splitlines()[0])) from None


def _unclosed_header(p: Path) -> str | None:
    """A table header without its closing bracket (``[sea``), which TOML's own message names as
    something else ("Cannot declare ('sea',) twice")."""
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return None
    for k, line in enumerate(lines, start=1):
        text = line.split("#", 1)[0].strip()
        if text.startswith("[") and not text.endswith("]") and "=" not in text:
            return f"line {k}: the table header {text!r} has no closing ']'"
    return None


PATH_KEYS = (("hydrodynamics", "file"), ("hydrodynamics", "bem_mesh_file"), ("hydrodynamics", "bem_cache_dir"),
             ("sweep", "scatter_file"), ("rotor", "controller"), ("rotor", "performance_table"))
"""The keys that name a file or folder: relative paths in a configuration file are relative to that
file's folder (as ``include`` paths are in any tool); in ``--set`` they are relative to the working
directory, where the command is typed."""


def resolve_paths(raw: dict[str, Any], folder: Path) -> dict[str, Any]:
    data = copy.deepcopy(raw)
    for section, key in PATH_KEYS:
        node = data.get(section)
        if isinstance(node, dict) and isinstance(node.get(key), str) and node[key]:
            p = Path(node[key]).expanduser()
            node[key] = str(p if p.is_absolute() else (folder / p).resolve())
    return data


def load_config(path: str | Path | None = None, overrides: list[str] | None = None) -> Config:
    """Read, override and validate a configuration (defaults when ``path`` is None).

    Relative paths in the file (:data:`PATH_KEYS`) are taken relative to the file's folder.

    Parameters
    ----------
    path : str, Path or None
        The TOML file; None: every default.
    overrides : list of str or None
        ``section.key=value`` overrides, or one array entry (``control.modes[pitch].weight=5``),
        applied in order after the file.

    Returns
    -------
    Config
        The validated configuration (a one-line :class:`ConfigError` naming the key otherwise).
    """
    raw = resolve_paths(read_toml(path), Path(path).resolve().parent) if path is not None else {}
    return config_from_dict(apply_overrides(raw, list(overrides or [])))


def known_keys() -> list[str]:
    """Every dotted key the configuration accepts."""
    return _known_paths(Config)
