"""Build each stage from its configuration section (the data flow of ``docs/theory.md``).

This is the orchestration layer's entry: each function turns one validated configuration
section into the arguments of a numerics stage, calls it, and names the configuration key in
any error the stage raises about its own parameter (:func:`semisub.errors.keyed`).
:func:`segment_model` chains the stages up to the modal basis of one segment and attaches the
:class:`~semisub.settings.CaseSettings` that the design and the run read.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path as _Path

import numpy as np
from numpy.typing import NDArray

from .config import Config, HydrodynamicsConfig, PlatformConfig, SeaConfig, flat_values
from .conventions import RIGID_DOFS
from .dynamics import EquationsOfMotion, FirstOrderModel, equations_of_motion, state_space
from .errors import ConfigError, ModelError, SemisubError, keyed
from .hydro import FittedHydrodynamics, Hydrodynamics
from .modal import ModalBasis, modal_basis
from .sea import (
    Jonswap,
    Partition,
    bretschneider,
    equal_energy_partition,
    equal_frequency_partition,
    pierson_moskowitz,
)
from .sea.spectrum import Spectrum
from .settings import CaseSettings
from .structure import BeamModel, Platform, assemble_beam


SEA_KEYS = {k: f"sea.{k}" for k in ("significant_wave_height", "period", "peak_period", "peak_enhancement",
                                     "convention", "segments", "segment", "frequency_range")}
BEM_KEYS = {"bem_panel_size": "hydrodynamics.bem_panel_size", "mesh_file": "hydrodynamics.bem_mesh_file",
            "bem_frequencies": "hydrodynamics.bem_frequencies", "water_depth": "hydrodynamics.water_depth",
            "upper_diameter": "platform.upper_diameter", "lower_diameter": "platform.lower_diameter"}
BEAM_KEYS = {**{k: f"superstructure.{k}" for k in ("mass_matrix", "elements", "length", "mass_per_length",
                                                    "mount_height", "damping_ratio", "damping_model", "tip_mass",
                                                    "tip_offset", "tip_inertia", "youngs_modulus", "density")},
             "bending_stiffness": "superstructure bending stiffness"}


def steepness_limit(tp: float) -> float:
    """The largest sea-state steepness S_p = 2π Hs / (g Tp²) a sea can have before its waves break
    (DNV-RP-C205 §3.5.5.4): 1/15 for Tp ≤ 8 s, 1/25 for Tp ≥ 15 s, linear between."""
    return float(np.interp(tp, [8.0, 15.0], [1.0 / 15.0, 1.0 / 25.0]))


def steepness(hs: float, tp: float, g: float = 9.81) -> tuple[float, float]:
    """The sea state's steepness S_p = 2π Hs / (g Tp²) and its breaking limit (:func:`steepness_limit`)."""
    return 2 * np.pi * hs / (g * tp**2), steepness_limit(tp)


def steepness_warning(hs: float, tp: float, g: float = 9.81) -> str | None:
    """What to say of a sea steeper than the breaking limit (None: it is not); the caller says it,
    once for its own sea (:class:`semisub.plant.Plant`), once for a whole site (the sweep)."""
    sp, limit = steepness(hs, tp, g)
    if sp <= limit:
        return None
    return (f"the sea Hs = {hs:g} m, Tp = {tp:.3g} s is steeper than waves can be: S_p = 2πHs/(gTp²) = 1/{1 / sp:.3g} "
            f"beyond the breaking limit 1/{1 / limit:.3g} (DNV-RP-C205 §3.5.5.4); linear wave theory does not hold there")


def sea_warning(sea: SeaConfig, spectrum: Spectrum) -> str | None:
    """:func:`steepness_warning` of the configured sea (Tp the spectrum's peak period)."""
    return steepness_warning(sea.significant_wave_height, 2 * np.pi / spectrum.peak_frequency)


@keyed(**SEA_KEYS)
def build_spectrum(sea: SeaConfig) -> Spectrum:
    """The configured spectrum in the configured convention (its steepness: :func:`sea_warning`)."""
    if sea.spectrum == "bretschneider":
        return bretschneider(sea.significant_wave_height, sea.period, sea.convention)
    if sea.spectrum == "pierson_moskowitz":
        if sea.period is not None:
            raise ConfigError(
                f"sea.period = {sea.period!r} is not allowed with sea.spectrum = "
                "'pierson_moskowitz' (fully developed, set by Hs alone): remove it"
            )
        return pierson_moskowitz(sea.significant_wave_height, sea.convention)
    assert sea.peak_period is not None  # enforced by SeaConfig
    return Jonswap(sea.significant_wave_height, sea.peak_period, sea.peak_enhancement,
                   sea.convention)


@keyed(**SEA_KEYS)
def build_partition(sea: SeaConfig, spectrum: Spectrum) -> Partition:
    """Equal-energy (Eqs. 3.9–3.14) or equal-frequency partition."""
    if sea.partition == "equal_energy":
        return equal_energy_partition(spectrum, sea.segments)
    lo, hi = sea.frequency_range  # type: ignore[misc]
    return equal_frequency_partition(spectrum, sea.segments, lo, hi)


@keyed(**BEM_KEYS)
def build_geometry(cfg: PlatformConfig):
    """The Table 5.1 hull of ``[platform]`` (for the BEM)."""
    from .hydro.bem import HullGeometry

    return HullGeometry(cfg.upper_diameter, cfg.lower_diameter, cfg.upper_draft, cfg.lower_height,
                        cfg.center_of_gravity_above_base)


def reference_point(platform: PlatformConfig) -> tuple[float, float, float]:
    """O in the hull frame (waterline z = 0): ``platform.reference_point`` or the Table 5.1 hull's
    centre of mass."""
    if platform.reference_point is not None:
        return tuple(float(v) for v in platform.reference_point)
    return build_geometry(platform).center_of_mass


def _columns(platform: PlatformConfig) -> list:
    from .hydro import bem

    return [bem.Column(c.x, c.y, c.upper_diameter, c.upper_draft, c.lower_diameter, c.lower_height)
            for c in platform.columns]


@keyed(**BEM_KEYS)
def build_mesh(cfg: HydrodynamicsConfig, platform: PlatformConfig):
    """The hull mesh: the user's file, the configured columns, or the Table 5.1 hull."""
    from .hydro import bem

    if cfg.bem_mesh_file:
        return bem.load_user_mesh(cfg.bem_mesh_file)
    if platform.columns:
        return bem.columns_mesh(_columns(platform), cfg.bem_panel_size)
    return bem.hull_mesh(build_geometry(platform), cfg.bem_panel_size)


def _wetted_area(cfg: HydrodynamicsConfig, platform: PlatformConfig) -> float:
    """Wetted area of the generated hull, with its lid if any [m²] (to estimate the panel count)."""
    cols = [(c.upper_diameter, c.upper_draft, c.lower_diameter or 0.0, c.lower_height) for c in platform.columns] or \
        [(platform.upper_diameter, platform.upper_draft, platform.lower_diameter, platform.lower_height)]
    area = 0.0
    for du, d, dl, h in cols:
        area += np.pi * du * d + np.pi * dl * h + np.pi / 4 * max(dl, du) ** 2 + np.pi / 4 * max(dl**2 - du**2, 0.0)
        area += np.pi / 4 * du**2 if cfg.bem_lid else 0.0
    return float(area)


@keyed(**BEM_KEYS)
def build_lid(cfg: HydrodynamicsConfig, platform: PlatformConfig, mesh):
    """The lid on the interior waterplane (``hydrodynamics.bem_lid``) of the hull ``build_mesh``
    gave: the generated hull's own, or Capytaine's ``generate_lid`` of a user's mesh."""
    from .hydro import bem

    if not cfg.bem_lid:
        return None
    if cfg.bem_mesh_file:
        return bem.generated_lid(mesh)
    if platform.columns:
        return bem.columns_lid(_columns(platform), cfg.bem_panel_size)
    return bem.hull_lid(build_geometry(platform), cfg.bem_panel_size)


@keyed(**BEM_KEYS)
def build_bem(cfg: HydrodynamicsConfig, platform: PlatformConfig, progress=None, solve: bool = True):
    """Mesh (generated or the user's), frequency grid and the (cached) BEM result, about O.

    Parameters
    ----------
    cfg : HydrodynamicsConfig
    platform : PlatformConfig
    progress : callable(k, n) or None
    solve : bool
        False: only what the cache holds (None if it does not).

    Returns
    -------
    BemResult or None
    """
    from pathlib import Path

    from .hydro import bem

    if not cfg.bem_mesh_file:  # the cost before the mesh is even generated (a fine one takes minutes)
        bem.check_bem_cost(int(_wetted_area(cfg, platform) / cfg.bem_panel_size**2), cfg.bem_frequencies[2])
    mesh = build_mesh(cfg, platform)
    deepest = -float(bem._faces_of(mesh)[0][:, 2].min())
    if deepest >= cfg.water_depth:
        raise ConfigError(f"hydrodynamics.water_depth = {cfg.water_depth:g} m is not allowed for this hull: its draft "
                          f"is {deepest:.4g} m, so it would reach the seabed; the water must be deeper than the draft")
    grid = bem.frequency_grid(*cfg.bem_frequencies)
    cache = Path(cfg.bem_cache_dir) if cfg.bem_cache_dir else bem.default_cache_dir()
    if cache.exists() and not cache.is_dir():  # refused before the solve, not after it
        raise ConfigError(f"hydrodynamics.bem_cache_dir = {str(cache)!r} is not allowed: it is a file, not a folder")
    return bem.bem_coefficients(mesh, grid, water_depth=cfg.water_depth, rho=cfg.water_density,
                                g=cfg.gravity, rotation_center=reference_point(platform),
                                mass=platform.mass, cache_dir=cache, lid=build_lid(cfg, platform, mesh),
                                progress=progress, solve=solve,
                                label=f"mesh_file {cfg.bem_mesh_file!r}" if cfg.bem_mesh_file else "the hull mesh")


@keyed(file="hydrodynamics.file")
def build_hydrodynamics(cfg: HydrodynamicsConfig, platform: PlatformConfig | None = None,
                        progress=None) -> Hydrodynamics:
    """The configured hydrodynamic source.

    Parameters
    ----------
    cfg : HydrodynamicsConfig
    platform : PlatformConfig or None
        the hull, for ``source = 'bem'``.
    progress : callable(k, n) or None

    Returns
    -------
    Hydrodynamics
    """
    if cfg.source == "fitted":
        return FittedHydrodynamics(
            surge_phase=np.deg2rad(cfg.surge_phase),
            pitch_phase=np.deg2rad(cfg.pitch_phase),
            frequency_max=cfg.frequency_max,
            water_depth=cfg.water_depth,
            rho=cfg.water_density,
            g=cfg.gravity,
        )
    platform = platform or PlatformConfig()
    weight = platform.mass if cfg.hydrostatics_include_weight else 0.0
    move = dict(rho=cfg.water_density, g=cfg.gravity, volume=platform.displaced_volume, weight_mass=weight)
    if cfg.source == "file":
        from .hydro.tabulated_io import read_hydrodynamics

        return _symmetric_if_asked(cfg, read_hydrodynamics(cfg.file, move_to=platform.reference_point, **move))  # type: ignore[arg-type]
    if cfg.source == "wamit":
        from .hydro.tabulated_io import moved_to
        from .hydro.wamit import read_wamit

        with keyed(length="hydrodynamics.wamit_length"):
            h = read_wamit(cfg.file, length=cfg.wamit_length, rho=cfg.water_density, g=cfg.gravity)
        if platform.reference_point is not None:
            h = moved_to(h, -np.asarray(platform.reference_point, float), **move)
        if cfg.wamit_drift != "none":
            from dataclasses import replace as _replace

            from .hydro.wamit import read_wamit_drift

            stem = _Path(cfg.file)
            stem = stem.with_suffix("") if stem.suffix in (".1", ".3", ".hst") else stem
            with keyed(length="hydrodynamics.wamit_length"):
                table = read_wamit_drift(stem.with_suffix(".8" if cfg.wamit_drift == "momentum" else ".9"),
                                         length=cfg.wamit_length, rho=cfg.water_density, g=cfg.gravity)
            h = _replace(h, drift_table=table)  # forces: the same about any reference point
        return _symmetric_if_asked(cfg, h)
    return _bem_hydrodynamics(cfg, platform, progress)


def _symmetric_if_asked(cfg: HydrodynamicsConfig, h):
    """``h`` with its symmetric parts where ``hydrodynamics.symmetric_part`` asks, saying what the
    file's largest asymmetry was."""
    if not cfg.symmetric_part:
        return h
    value, w, what = h.asymmetry()
    logging.getLogger("semisub").warning(
        "hydrodynamics.symmetric_part: %s's largest relative asymmetry %.3g (%s at %.4g rad/s) is removed",
        cfg.file, value, what, w)
    return h.symmetric()


def _bem_hydrodynamics(cfg: HydrodynamicsConfig, platform: PlatformConfig, progress=None) -> Hydrodynamics:
    """BEM hydrodynamics, kept in memory per (hydrodynamics, platform) configuration: every
    segment of one run reads the same solution (the on-disk cache is read once)."""
    key = (cfg, platform)
    if key not in _BEM_MEMO:
        from .hydro.bem import hydrodynamics_from_bem

        if len(_BEM_MEMO) >= 4:
            _BEM_MEMO.pop(next(iter(_BEM_MEMO)))
        _BEM_MEMO[key] = hydrodynamics_from_bem(build_bem(cfg, platform, progress).dataset)
    return _BEM_MEMO[key]


_BEM_MEMO: dict = {}


def is_table_5_1_hull(cfg: Config) -> bool:
    """The configured hull is the dissertation's (Table 5.1: no mesh file, no columns), the one
    the fitted curves of Section 5.1 describe."""
    return not (cfg.hydrodynamics.bem_mesh_file or cfg.platform.columns)


def comparison_hydrodynamics(cfg: Config, progress=None) -> tuple[Hydrodynamics | None, str]:
    """The second source the run's coefficient figures draw beside the model's, and a sentence
    saying what it is or why there is none (``hydrodynamics.bem_comparison``).

    Fitted curves get the BEM of the configured hull beside them (``"auto"``: if the BEM cache
    holds it; ``"solve"``: solved and cached if not); BEM gets the fitted curves (they describe the
    Table 5.1 hull); tabulated data get the BEM of a hull given by ``bem_mesh_file`` or
    ``platform.columns``.

    Returns
    -------
    (Hydrodynamics or None, str)
    """
    hy, mode = cfg.hydrodynamics, cfg.hydrodynamics.bem_comparison
    if mode == "off":
        return None, "hydrodynamics.bem_comparison = \"off\": the model's source alone."
    if hy.source == "bem":
        if not is_table_5_1_hull(cfg):
            return None, "the BEM alone (the fitted curves of Section 5.1 describe the Table 5.1 hull, not this one)."
        return (build_hydrodynamics(hy.model_copy(update={"source": "fitted"})),
                "the fitted curves of Section 5.1 (for the Table 5.1 hull) are dashed beside the BEM.")
    if hy.source in ("file", "wamit") and not (hy.bem_mesh_file or cfg.platform.columns):
        return None, ("no BEM beside the tabulated data: give the hull (hydrodynamics.bem_mesh_file or "
                      "platform.columns) to have it drawn.")
    try:
        res = build_bem(hy, cfg.platform, progress=progress, solve=(mode == "solve"))
    except SemisubError as exc:
        if mode == "solve":
            raise  # asked for: a bad hull or a missing Capytaine is the user's to fix
        return None, f"no BEM beside the {hy.source} curves: {exc}."
    if res is None:
        return None, (f"no BEM beside the {hy.source} curves: the BEM cache does not hold this hull's "
                      "solution; `semisub hydro CONFIG` solves and caches it, or set "
                      "hydrodynamics.bem_comparison = \"solve\".")
    from .hydro.bem import hydrodynamics_from_bem

    return (hydrodynamics_from_bem(res.dataset),
            f"the BEM (Capytaine, {hy.bem_panel_size:g} m panels, {res.dataset.attrs.get('semisub_lid_faces', 0)} "
            f"lid panels) of the configured hull is dashed beside the {hy.source} curves.")


@keyed(dofs="platform.dofs")
def build_members(cfg: Config):
    """The hull's members (``platform.members``) and the platform's own quadratic drag
    (``platform.quadratic_damping``) as a :class:`~semisub.hydro.morison.MorisonModel`, or None."""
    p = cfg.platform
    bq = None if p.quadratic_damping is None or not any(flat_values(p.quadratic_damping)) else mooring_matrix(p.quadratic_damping)
    if not p.members and bq is None:
        return None
    from .hydro.morison import MorisonModel

    h = cfg.hydrodynamics
    with keyed(member="platform.members"):
        return MorisonModel(tuple(m.member() for m in p.members), h.water_density, h.gravity,
                            h.water_depth, reference_point(p), cfg.current.velocity(), bq)


def linearisation_sea(cfg: Config, hydro: Hydrodynamics, spectrum: Spectrum) -> tuple[np.ndarray, np.ndarray]:
    """The sea the members' drag is linearised in: the truth sea's ``evaluation.truth_components``
    equal-frequency components over ``evaluation.truth_frequency_range`` within the hydrodynamic data
    (centres [rad/s], amplitudes [m])."""
    lo, hi = cfg.evaluation.truth_frequency_range
    hlo, hhi = hydro.frequency_range
    lo, hi = max(lo, hlo), min(hi, hhi)
    if not lo < hi:
        raise ConfigError(f"evaluation.truth_frequency_range = {list(cfg.evaluation.truth_frequency_range)} does not "
                          f"overlap the {hydro.source} hydrodynamic data [{hlo:.4g}, {hhi:.4g}] rad/s: the members' "
                          "drag is linearised in that sea")
    fine = equal_frequency_partition(spectrum, cfg.evaluation.truth_components, lo, hi)
    return fine.centres, fine.amplitudes


def build_platform(cfg: Config) -> Platform:
    """Rigid platform: mass properties about O, kept DOFs, mooring and the weight's terms."""
    p, hy = cfg.platform, cfg.hydrodynamics
    if p.mooring_stiffness is not None:
        # the lines' full matrix restricted to the kept DOFs: the entries wholly on DOFs the model holds
        # fixed are the constraint's; a coupling of a kept DOF to a held one is a force the model loses
        k = np.asarray(mooring_matrix(p.mooring_stiffness))
        kept = [j for j, d in enumerate(RIGID_DOFS) if d in p.dofs]
        lost = sorted({(RIGID_DOFS[i], RIGID_DOFS[j]) for i in kept for j in range(6) if j not in kept
                       and (k[i, j] != 0 or k[j, i] != 0)})
        if lost:
            logging.getLogger(__name__).warning(
                "platform.mooring_stiffness couples %s to DOFs platform.dofs %s does not keep: the model holds them "
                "fixed, so those couplings are left out", ", ".join(f"{a}–{b}" for a, b in lost), list(p.dofs))
    return Platform(p.mass, p.roll_inertia, p.pitch_inertia, p.yaw_inertia, p.dofs,
                    center_of_mass=tuple(p.center_of_mass), includes_superstructure=p.includes_superstructure,
                    mooring_stiffness=mooring_matrix(p.mooring_stiffness), added_damping=mooring_matrix(p.added_damping),
                    static_load=None if p.static_load is None else tuple(map(float, p.static_load)), gravity=hy.gravity,
                    hydrostatics_include_weight=hy.hydrostatics_include_weight and hy.source in ("file", "wamit"))


def mooring_matrix(value) -> tuple | None:
    """``platform.mooring_stiffness`` as a 6×6 matrix: six values are its diagonal (the shape is
    checked when the configuration loads, and again by :class:`Platform`)."""
    if value is None:
        return None
    k = np.asarray(value, float)
    return tuple(map(tuple, np.diag(k) if k.shape == (6,) else k))


@keyed(**BEAM_KEYS)
def build_beam(cfg: Config, dampers: tuple | None = None) -> BeamModel:
    """The superstructure: the uniform beam of Section 5.2, or a tower from its section table, with
    the tip body and (optionally) the weight's geometric stiffness."""
    from .structure.beam import MassDamper, TipBody, TowerProfile, assemble_tower

    s = cfg.superstructure
    tip = TipBody(s.tip_mass, tuple(s.tip_offset), tuple(s.tip_inertia)) if s.tip_mass or any(s.tip_inertia) else None
    g = cfg.hydrodynamics.gravity if s.gravity else None
    if dampers is None:  # the configured ones (a tuning study gives its own)
        dampers = tuple(MassDamper(d.mass, s.tower_length if d.height is None else d.height, d.spring(),
                                   d.dashpot(), d.stroke_limit, name, d.force_limit)
                        for d, name in zip(s.mass_dampers, s.damper_names()))
    if not s.sections:
        beam = assemble_beam(s.elements, s.length, s.bending_stiffness, s.mass_per_length, s.mount_height,
                             s.mass_matrix, s.damping_ratio, s.damping_model, tip=tip, gravity=g, dampers=dampers)
        return _with_wind(cfg, beam)
    if s.mass_matrix != "consistent":
        raise ConfigError("superstructure.mass_matrix = 'dissertation' is not allowed with a section table: the "
                          "printed entry (4,2) exists only for the uniform element")
    z = tuple(x.z for x in s.sections)
    if s.sections[0].diameter is not None:
        profile = TowerProfile(z, diameter=tuple(x.diameter for x in s.sections),
                               thickness=tuple(x.thickness for x in s.sections),
                               youngs_modulus=s.youngs_modulus, density=s.density)
    else:
        profile = TowerProfile(z, bending_stiffness=tuple(x.bending_stiffness for x in s.sections),
                               mass_per_length=tuple(x.mass_per_length for x in s.sections))
    return _with_wind(cfg, assemble_tower(profile, s.elements, s.mount_height, tip=tip, gravity=g,
                                           damping_ratio=s.damping_ratio, damping_model=s.damping_model,
                                           dampers=dampers))


def build_rotor(cfg: Config, beam: BeamModel):
    """The rotor's thrust in the configured wind (``[wind]``), its hub's fore-aft row over the six
    rigid DOFs and the superstructure's (:func:`semisub.structure.beam.fore_aft_row`) and the hub's
    height above the still-water level; None without wind or without a rotor."""
    w = cfg.wind
    if w.mean_speed == 0 or w.rotor_diameter is None:
        return None
    from .sea.wind import RotorThrust
    from .structure.beam import fore_aft_row

    row = fore_aft_row(beam, beam.length, w.hub_above_top)
    z0 = float(reference_point(cfg.platform)[2])
    z_hub = z0 + beam.mount_height + beam.length + w.hub_above_top
    if z_hub <= 0:
        terms = {"superstructure.mount_height": beam.mount_height, "wind.hub_above_top": w.hub_above_top,
                 "platform.reference_point (its height above the water)": z0}
        key = min(terms, key=terms.get)  # the most negative part puts the hub under water
        raise ConfigError(f"{key} = {terms[key]:g} puts the hub at z = {z_hub:.4g} m, not above the still-water "
                          f"level (reference point {z0:.4g} m + superstructure.mount_height {beam.mount_height:g} m + "
                          f"the tower, {beam.length:g} m tall, + wind.hub_above_top {w.hub_above_top:g} m)")
    if w.rotor_diameter / 2 >= z_hub:
        raise ConfigError(f"wind.rotor_diameter = {w.rotor_diameter:g} is not allowed with the hub at z = {z_hub:.4g} m "
                          f"(the superstructure's top plus wind.hub_above_top = {w.hub_above_top:g}): its blades, of radius "
                          f"{w.rotor_diameter / 2:.4g} m, would reach below the still-water level; at most "
                          f"{2 * z_hub:.4g} m at this hub height")
    u_hub = _wind_speed(cfg, z_hub, "the hub")
    if cfg.rotor.given:
        op = rotor_operating_point(cfg, u_hub)
        logging.getLogger(__name__).info("the rotor at %.4g m/s at the hub: region %s, %.4g rpm, pitch %.3g°, C_T %.4g, thrust %.4g N, "
                 "dT/dU %.4g N·s/m at its speed and pitch (%.4g along the controller's schedule)", u_hub, op.region,
                 op.rotor_speed * 30 / np.pi, np.degrees(op.pitch), op.ct, op.thrust, op.dthrust_dwind,
                 op.regulated_dthrust_dwind)
        thrust = RotorThrust(float(u_hub), op.thrust, op.dthrust_dwind, float(np.pi * w.rotor_diameter**2 / 4))
    else:
        thrust = RotorThrust.from_coefficient(w.rotor_diameter, w.thrust_coefficient, u_hub, w.air_density,
                                              w.thrust_derivative)
    return thrust, row, z_hub


def rotor_schedule(cfg: Config):
    """``[rotor]``'s performance table and its controller's steady schedule
    (:mod:`semisub.turbine`): from the ROSCO controller input it names, or from its keys."""
    from .turbine.rosco import performance_file, read_discon, read_performance_table, schedule_from_discon
    from .turbine.rotor import Schedule

    r = cfg.rotor
    if r.controller is not None:
        discon = read_discon(r.controller)
        table = read_performance_table(*performance_file(discon))
        if "we_bladeradius" in discon.lines and cfg.wind.rotor_diameter is not None:
            blade = discon.number("WE_BladeRadius")
            if not math.isclose(blade, cfg.wind.rotor_diameter / 2, rel_tol=0.01):
                raise ConfigError(f"wind.rotor_diameter = {cfg.wind.rotor_diameter:g} m is not the controller's rotor: "
                                  f"{discon.where('WE_BladeRadius')} = {blade:g} m, a diameter of {2 * blade:g} m (its "
                                  "performance table is that rotor's)")
        with keyed(**{"gearbox efficiency": "rotor.gearbox_efficiency"}):
            return table, schedule_from_discon(discon, gearbox_efficiency=r.gearbox_efficiency, cut_in=r.cut_in,
                                               cut_out=r.cut_out)
    table = read_performance_table(r.performance_table)
    omega = r.rated_speed * np.pi / 30
    with keyed(rated_speed="rotor.rated_speed", minimum_speed="rotor.minimum_speed",
               schedule="[rotor]"):
        schedule = Schedule(rated_speed=omega, rated_torque=r.rated_power / (r.generator_efficiency * r.gearbox_efficiency
                                                                              * omega),
                            minimum_speed=r.minimum_speed * np.pi / 30, optimal_tsr=r.optimal_tsr,
                            minimum_pitch=float(np.radians(r.minimum_pitch)), cut_in=r.cut_in, cut_out=r.cut_out,
                            peak_shaving=((tuple(r.peak_shaving_wind_speeds),
                                           tuple(float(np.radians(p)) for p in r.peak_shaving_pitch))
                                          if r.peak_shaving_wind_speeds else None),
                            source="[rotor]")
    return table, schedule


def rotor_operating_point(cfg: Config, hub_speed: float):
    """The rotor's steady operating point at the mean hub speed (:func:`semisub.turbine.operating_point`),
    an operating point the turbine does not have refused naming ``wind.mean_speed``."""
    from .turbine.rotor import TurbineError, operating_point

    table, schedule = rotor_schedule(cfg)
    try:
        op = operating_point(table, schedule, cfg.wind.rotor_diameter / 2, cfg.wind.air_density, hub_speed)
    except TurbineError as exc:
        raise ConfigError(f"wind.mean_speed = {cfg.wind.mean_speed:g} m/s ({hub_speed:.4g} m/s at the hub) has no "
                          f"operating point of [rotor]: {exc}") from None
    ps = schedule.peak_shaving
    if ps is not None and not ps[0][0] <= hub_speed <= ps[0][-1] and (
            (hub_speed > ps[0][-1] and schedule.cut_out is None) or (hub_speed < ps[0][0] and schedule.cut_in is None)):
        logging.getLogger(__name__).warning(
            "wind.mean_speed = %g m/s (%.4g m/s at the hub) is outside the controller's schedule (its peak shaving "
            "runs %g–%g m/s): the turbine may be %s there; rotor.%s says where", cfg.wind.mean_speed, hub_speed,
            ps[0][0], ps[0][-1], "parked" if hub_speed > ps[0][-1] else "idle",
            "cut_out" if hub_speed > ps[0][-1] else "cut_in")
    return op


def _wind_speed(cfg: Config, z: float, what: str) -> float:
    """U(z) of the profile, refused above 100 m/s."""
    from .sea.wind import power_law

    w = cfg.wind
    u = float(power_law(z, w.mean_speed, w.reference_height, w.shear_exponent))
    if u > 100.0:
        raise ConfigError(f"wind.mean_speed = {w.mean_speed} m/s at wind.reference_height = {w.reference_height} m with "
                          f"wind.shear_exponent = {w.shear_exponent} gives {u:.4g} m/s at {what} ({z:.4g} m): "
                          "not allowed above 100 m/s")
    return u


@dataclass(frozen=True)
class WindLoads:
    """The wind on the superstructure over the six rigid DOFs and its own (6 + N_s), its fore-aft part
    where it blows at ``wind.direction`` to the platform's x axis (× cos θ, the damping × cos² θ): the mean force
    (the rotor's thrust at its hub, the sections' drag ``½ρ_a C_D D U(z)² dz``), the aerodynamic
    damping ``(dT/dU) r_hub r_hubᵀ + Σ ρ_a C_D D U dz r rᵀ``, and the force per unit fluctuation u of
    the wind ``(dT/dU) r_hub + Σ ρ_a C_D D U dz r`` (the turbulence taken fully coherent over the
    height, conservative); ``height`` [m] above the still-water level where the turbulence is taken
    (the hub, or the superstructure's top) and the mean speed there."""

    mean: NDArray
    damping: NDArray
    per_speed: NDArray
    height: float
    speed: float


TOWER_STRIPS_PER_ELEMENT = 4


def build_wind(cfg: Config, beam: BeamModel) -> WindLoads | None:
    """:class:`WindLoads` of the configured wind on the rotor and the superstructure's sections; None
    without wind."""
    w = cfg.wind
    if w.mean_speed == 0:
        return None
    from .structure.beam import fore_aft_row

    n = 6 + len(beam.dof_names)
    mean, damping, per_u = np.zeros(n), np.zeros((n, n)), np.zeros(n)
    rotor = build_rotor(cfg, beam)
    z0 = float(reference_point(cfg.platform)[2]) + beam.mount_height
    if rotor is not None:
        thrust, row, z_hub = rotor
        mean += thrust.mean_thrust * row
        damping += thrust.derivative * np.outer(row, row)
        per_u += thrust.derivative * row
        height, speed = z_hub, thrust.hub_speed
    else:
        height = z0 + beam.length
        speed = _wind_speed(cfg, max(height, 1e-9), "the superstructure's top") if height > 0 else 0.0
    if w.tower_drag_coefficient > 0:
        s = cfg.superstructure
        if s.sections and s.sections[0].diameter is None:
            raise ConfigError("wind.tower_drag_coefficient needs the superstructure's diameters: its section table "
                              "gives bending_stiffness and mass_per_length only")
        nodes = np.concatenate([[0.0], beam.node_heights[::-1]])
        k = TOWER_STRIPS_PER_ELEMENT
        t = (np.arange(k) + 0.5) / k
        zs = np.concatenate([a + (b - a) * t for a, b in zip(nodes[:-1], nodes[1:])])
        dz = np.concatenate([np.full(k, (b - a) / k) for a, b in zip(nodes[:-1], nodes[1:])])
        dia = (np.interp(zs, [x.z for x in s.sections], [x.diameter for x in s.sections]) if s.sections
               else np.full(zs.size, s.section_width))
        for z, h, d in zip(zs, dz, dia):
            za = z0 + z
            if za <= 0:
                continue  # below the still-water level: no wind
            u = _wind_speed(cfg, za, "the superstructure")
            r = fore_aft_row(beam, float(z))
            c = w.air_density * w.tower_drag_coefficient * d * h
            mean += 0.5 * c * u**2 * r
            damping += c * u * np.outer(r, r)
            per_u += c * u * r
    # a wind blowing at θ to the platform's x axis, the rotor facing it: the thrust and the drag along
    # the wind, their fore-aft part × cos θ; a fore-aft velocity changes the wind along it × cos θ, so
    # the fore-aft damping × cos² θ; the side-to-side part is not in the fore-aft model
    along = math.cos(math.radians(w.direction))
    return WindLoads(along * mean, along**2 * damping, along * per_u, float(height), float(speed))


def _with_wind(cfg: Config, beam: BeamModel) -> BeamModel:
    """The superstructure with the wind's aerodynamic damping (:class:`WindLoads`; ``semisub.sea.wind``)."""
    loads = build_wind(cfg, beam)
    if loads is None:
        return beam
    from dataclasses import replace

    return replace(beam, external_damping=loads.damping)


@dataclass(frozen=True)
class SegmentModel:
    """Everything up to the modal basis for one segment of the spectrum."""

    spectrum: Spectrum
    partition: Partition
    segment: int
    omega: float
    amplitude: float
    hydro: Hydrodynamics
    platform: Platform
    beam: BeamModel
    eom: EquationsOfMotion
    state_space: FirstOrderModel
    basis: ModalBasis
    settings: CaseSettings = CaseSettings()


REMEDY = {
    "fitted": "use hydrodynamics.source = 'bem' (defined over hydrodynamics.bem_frequencies)",
    "bem": "widen hydrodynamics.bem_frequencies",
    "file": "use a hydrodynamics.file whose frequencies cover it",
    "wamit": "use WAMIT output whose periods cover it",
}
"""What to do when the hydrodynamic data do not cover a frequency, per source (a full phrase)."""


def _check_segment_frequency(cfg: Config, hydro: Hydrodynamics, segment: int, omega: float,
                             centre: bool = True) -> None:
    """Refuse a segment centre (or, ``centre`` False, another frequency a model is asked for)
    outside the hydrodynamic data, saying where Ω comes from."""
    lo, hi = hydro.frequency_range
    if lo <= omega <= hi:
        return
    why = getattr(hydro, "range_note", "")
    data = (f"the {hydro.source} hydrodynamic data range [{lo:.6g}, {hi:.6g}] rad/s"
            f"{' (' + why + ')' if why else ''}")
    if not centre:
        raise ConfigError(f"a model of segment {segment} at ω = {omega:.6g} rad/s is asked for, outside {data}: "
                          f"{REMEDY.get(hydro.source, 'use hydrodynamics covering it')}")
    raise ConfigError(
        f"sea.segment = {segment} is not allowed: its centre frequency Ω{segment} = {omega:.6g} rad/s "
        f"(Eq. 3.11, {cfg.sea.spectrum}, Hs = {cfg.sea.significant_wave_height:g} m) is outside "
        f"{data}: choose another segment or sea, or {REMEDY.get(hydro.source, 'use hydrodynamics covering it')}"
    )


def model_overflow(segment: int, exc: Exception) -> ModelError:
    return ModelError(f"the model of segment {segment} overflowed or produced an invalid number ({exc}): an input "
                      "is outside the range where the numerics hold (see docs/config.md)")


def model_from_stages(cfg: Config, platform: Platform, beam: BeamModel, spec: Spectrum, part: Partition,
                      hydro: Hydrodynamics, segment: int, omega: float | None,
                      settings: CaseSettings) -> SegmentModel:
    """The segment model from built stages: equations of motion at ω (default the segment's centre
    Ω_i, Eq. 3.11), state space (Eq. 2.43) and modal basis, each checked."""
    # Overflow or an invalid operation while building the model means an input outside the range
    # where the numerics hold: refuse it rather than return wrong modes (issue 11).
    try:
        with np.errstate(over="raise", invalid="raise"):
            with keyed(segment="sea.segment"):
                _, _, centre, amp = part.segment(segment)
            at_centre = omega is None
            omega = centre if omega is None else float(omega)
            _check_segment_frequency(cfg, hydro, segment, omega, at_centre)
            with keyed(dofs="platform.dofs"):
                eom = equations_of_motion(platform, beam, hydro, omega)
            ss = state_space(eom)
            basis = modal_basis(ss)
    except FloatingPointError as exc:
        raise model_overflow(segment, exc) from None
    try:
        check_open_loop_stability(basis, eom, omega)
    except ModelError as exc:
        raise ModelError(str(exc) + negative_damping_hint(cfg)) from None
    return SegmentModel(spec, part, segment, omega, amp, hydro, platform, beam, eom, ss, basis, settings)


def critical_load_factor(cfg: Config, beam: BeamModel) -> float | None:
    """λ_cr: the factor on the superstructure's own weight (and tip body) at which it buckles, from
    the clamped stiffness with and without the weight's geometric stiffness, ``(K_E + λ K_G) φ = 0``;
    None with gravity off (no axial load) or no compressive load."""
    from scipy import linalg

    if not cfg.superstructure.gravity:
        return None
    elastic = build_beam(cfg.model_copy(update={"superstructure": cfg.superstructure.model_copy(
        update={"gravity": False})})).stiffness
    kg = beam.stiffness - elastic
    mu = linalg.eigh(-0.5 * (kg + kg.T), 0.5 * (elastic + elastic.T), eigvals_only=True)
    return float(1.0 / mu.max()) if mu.max() > 0 else None


def check_buckling(cfg: Config, beam: BeamModel) -> None:
    """Refuse a superstructure that buckles under its weight (λ_cr ≤ 1), with the critical load beside
    the applied one; it would otherwise show as a "0.00000 Hz" mode."""
    lam = critical_load_factor(cfg, beam)
    if lam is not None and lam <= 1.0:
        s = cfg.superstructure
        tip, dampers = float(s.tip_mass), float(sum(d.mass for d in s.mass_dampers))
        own = float(beam.total_mass) - tip - dampers
        # the key that loads it most (the tip body at the top weighs most per kilogram)
        parts = {"superstructure.tip_mass": tip, "superstructure.mass_dampers (their mass)": dampers,
                 "its own weight (superstructure.sections, density)": 0.5 * own}
        cause = max(parts, key=parts.get)
        raise ModelError(f"superstructure buckles under its weight: the critical load is {lam:.3g} × the applied one "
                         f"(tower {own:.4g} kg, tip body {tip:.4g} kg, mass dampers {dampers:.4g} kg, "
                         f"{beam.total_mass * cfg.hydrodynamics.gravity:.4g} N in all); it must exceed 1: most of the "
                         f"load is {cause}: lighten it, or stiffen the tower (superstructure.youngs_modulus, sections)")


STABILITY_TOLERANCE = 1e-7
"""Re λ above this share of max |λ| is an unstable open-loop mode (an unmoored DOF's λ = 0 is not)."""


def negative_damping_hint(cfg: Config) -> str:
    """What a configuration adds to a refusal for instability: a negative aerodynamic damping."""
    w = cfg.wind
    if w.mean_speed > 0 and w.thrust_derivative is not None and w.thrust_derivative < 0:
        return (f"; wind.thrust_derivative = {w.thrust_derivative} N·s/m is a negative aerodynamic damping on the "
                "hub's fore-aft velocity, which this model does not survive")
    return ""


def check_open_loop_stability(basis: ModalBasis, eom: EquationsOfMotion, omega: float) -> None:
    """Refuse an open-loop model with a growing mode, naming it: a statically unstable platform (a
    negative restoring eigenvalue), or negative damping in the data; the design would otherwise
    blame its own targets."""
    lam = basis.eigenvalues
    scale = float(np.abs(lam).max()) or 1.0
    bad = [m for m in basis.modes if m.eigenvalue.real > STABILITY_TOLERANCE * scale]
    if not bad:
        return
    m = max(bad, key=lambda x: x.eigenvalue.real)
    what = f"{m.mode_class} {m.number}" + (f" (mostly {m.dominant_dof})" if m.dominant_dof else "")
    n = eom.n_rigid
    k = eom.stiffness[:n, :n]
    kl = np.linalg.eigvals(0.5 * (k + k.T)).real if n else np.array([])
    if m.kind == "real" and kl.size and kl.min() < 0:
        j = int(np.argmin(kl))
        raise ModelError(f"the platform is statically unstable: open-loop mode {what} grows (λ = {m.eigenvalue.real:+.4g} "
                         f"1/s at ω = {omega:.4g} rad/s); its restoring matrix has the eigenvalue {kl[j]:.4g} < 0 "
                         "(the weight's overturning moment exceeds the waterplane's and mooring's restoring): check "
                         "platform.center_of_mass, the hydrostatic data and the mooring")
    raise ModelError(f"the open-loop model is unstable: mode {what} grows (λ = {m.eigenvalue:.4g} 1/s at ω = {omega:.4g} "
                     "rad/s): check the damping (negative radiation damping in the data?) and the stiffness")


def data_files(cfg: Config) -> list:
    """The files the configured model reads: the hydrodynamic data (a NetCDF, or WAMIT's .1, .3 and
    .hst) or the BEM mesh."""
    hy = cfg.hydrodynamics
    if hy.source == "file":
        return [_Path(hy.file)]
    if hy.source == "wamit":
        stem = _Path(hy.file)
        stem = stem.with_suffix("") if stem.suffix in (".1", ".3", ".hst") else stem
        return [stem.with_suffix(e) for e in (".1", ".3", ".hst")]
    if hy.source == "bem" and hy.bem_mesh_file:
        return [_Path(hy.bem_mesh_file)]
    return []


def file_digest(path) -> str:
    """SHA-256 of a file's bytes (read in 1 MiB blocks)."""
    import hashlib

    h = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def data_file_digests(cfg: Config) -> dict[str, str]:
    """{path: SHA-256} of :func:`data_files` (a missing file is left for its reader to refuse)."""
    return {str(p): file_digest(p) for p in data_files(cfg) if p.is_file()}


def provenance_attrs(cfg: Config) -> dict[str, str]:
    """Dataset attributes naming the data files a result used, with their SHA-256 (JSON)."""
    import json

    return {"data_files_sha256": json.dumps(data_file_digests(cfg))}
