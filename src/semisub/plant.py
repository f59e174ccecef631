"""The plant, built once per command from the configuration.

Every command needs the same stages — platform, superstructure, hydrodynamics, the sea's
partition — and then segment models at several frequencies (the whole-sea design asks for up to
a dozen per mode while it looks for a resonance).  :class:`Plant` builds the stages once, reads
the data files once, and keeps each segment model it has built, so a model at the same
(segment, ω) is never built twice and no configuration is re-validated on the way.
"""

from __future__ import annotations

from dataclasses import replace
import logging
from typing import Any

import numpy as np

from pydantic import ValidationError

from .config import Config, SeaConfig, format_error
from .errors import ConfigError
from .pipeline import (SegmentModel, build_beam, build_hydrodynamics, build_members, build_partition,
                       build_platform, build_spectrum, check_buckling, linearisation_sea, model_from_stages,
                       model_overflow, sea_warning)
from .settings import CaseSettings

_LOG = logging.getLogger(__name__)


def without_dampers(cfg: Config) -> Config:
    """The configuration with ``superstructure.mass_dampers`` emptied (and their strokes taken out
    of ``control.actuators``: the plant without them is only ever run uncontrolled)."""
    strokes = set(cfg.superstructure.damper_names())
    control = cfg.control.model_copy(update={"actuators": tuple(a for a in cfg.control.actuators if a not in strokes)})
    return cfg.model_copy(update={"superstructure": cfg.superstructure.model_copy(update={"mass_dampers": ()}),
                                  "control": control})


class Plant:
    """Platform, superstructure, hydrodynamics and the sea's partition of one configuration.

    The cheap stages are built (and checked: buckling) at construction; the hydrodynamics, which
    may be a BEM solve, when first needed.  :meth:`with_sea` gives the plant in another sea state
    sharing all of them.

    Parameters
    ----------
    cfg : Config
        The whole configuration.
    share : Plant or None
        A plant of the same platform and hydrodynamic source whose stages this one shares (another
        sea state, or the same plant without its dampers); None: built from ``cfg``.
    beam : BeamModel or None
        The superstructure, where it differs from ``share``'s (the plant without its dampers).
    """

    def __init__(self, cfg: Config, share: "Plant | None" = None, beam=None) -> None:
        self.cfg = cfg
        try:
            with np.errstate(over="raise", invalid="raise"):
                self.platform = build_platform(cfg) if share is None else share.platform
                self.beam = beam if beam is not None else build_beam(cfg) if share is None else share.beam
                self.spectrum = build_spectrum(cfg.sea)
                self.partition = build_partition(cfg.sea, self.spectrum)
        except FloatingPointError as exc:
            raise model_overflow(cfg.sea.segment, exc) from None
        if share is None:
            check_buckling(cfg, self.beam)
            said = sea_warning(cfg.sea, self.spectrum)  # the configuration's own sea; a site's are the sweep's
            if said:
                _LOG.warning("%s", said)
        self._share = share
        self._base = None
        self._members = build_members(cfg) if share is None else share._members
        self._hydro = None
        self._models: dict[tuple[int, float | None], SegmentModel] = {}
        self._settings: CaseSettings | None = None

    @property
    def base_hydro(self):
        """The configured hydrodynamic source, read or solved once (shared by every sea state)."""
        if self._base is None:
            if self._share is not None:
                self._base = self._share.base_hydro
            else:
                self._base = build_hydrodynamics(self.cfg.hydrodynamics, self.cfg.platform)
        return self._base

    @property
    def hydro(self):
        """The hydrodynamics of this plant in its sea: the source, and with ``platform.members`` the
        members added, their drag linearised in this sea (:func:`semisub.loads.linearise_members`)."""
        if self._hydro is None:
            base = self.base_hydro
            if self._members is None:
                self._hydro = base
            else:
                from .loads import linearise_members

                freqs, amps = linearisation_sea(self.cfg, base, self.spectrum)
                self._hydro = linearise_members(self.platform, self.beam, base, self._members, freqs, amps)
                lin = self._hydro.linearisation
                what = (["members' drag"] if self._members.members else []) + \
                    (["the platform's quadratic drag"] if np.any(self._members.quadratic) else [])
                speed = [f"RMS relative speed up to {float(np.max(lin.strip_rms, initial=0.0)):.3g} m/s"] \
                    if self._members.members else []
                if what:
                    _LOG.info("%s linearised in %d steps%s", " and ".join(what), self._hydro.iterations,
                              f" ({speed[0]})" if speed else "")
        return self._hydro

    @property
    def wind_load(self) -> tuple | None:
        """The wind on the superstructure over the model's DOFs (``[wind]``, :func:`semisub.pipeline.build_wind`):
        the mean force (N,), and the turbulent part ``f_u u`` as independent sinusoids, their
        frequencies (Q,) [rad/s] and force amplitudes (Q, N); None without wind."""
        from .pipeline import build_wind

        wl = build_wind(self.cfg, self.beam)
        if wl is None:
            return None
        from .sea.wind import froya, kaimal, power_law, turbulence_components

        sel = list(self.platform.indices) + [6 + j for j in range(len(self.beam.dof_names))]
        w = self.cfg.wind
        mean, per_u = wl.mean[sel], wl.per_speed[sel]
        if w.spectrum == "none" or wl.speed <= 0:
            return mean, np.zeros(0), np.zeros((0, per_u.size))
        omega = np.geomspace(*w.frequency_range, w.components)
        if w.spectrum == "kaimal":
            s = kaimal(omega, wl.speed, w.turbulence_intensity * wl.speed, wl.height)
        else:
            u10 = float(power_law(10.0, w.mean_speed, w.reference_height, w.shear_exponent))
            s = froya(omega, u10, wl.height)
        amp = turbulence_components(s, omega)
        return mean, omega, amp[:, None] * per_u[None, :]

    @property
    def settings(self) -> CaseSettings:
        """The configuration's design and run settings."""
        if self._settings is None:
            self._settings = self.cfg.case_settings()
        return self._settings

    def model(self, segment: int | None = None, omega: float | None = None,
              settings: CaseSettings | None = None) -> SegmentModel:
        """The segment model of ``segment`` (default ``sea.segment``), its coefficients at ``omega``
        (default the segment's centre Ω_i), Eq. (3.16); built once per (segment, ω)."""
        i = self.cfg.sea.segment if segment is None else int(segment)
        key = (i, None if omega is None else float(omega))
        if key not in self._models:
            self._models[key] = model_from_stages(self.cfg, self.platform, self.beam, self.spectrum, self.partition,
                                                  self.hydro, i, omega, self.settings)
        m = self._models[key]
        return m if settings is None else replace(m, settings=settings)

    def with_sea(self, sea: SeaConfig) -> "Plant":
        """This plant in the sea ``sea`` (the platform, superstructure and hydrodynamics shared)."""
        return Plant(self.cfg.model_copy(update={"sea": sea}), share=self)

    def without_dampers(self) -> "Plant":
        """This plant with its superstructure's mass dampers taken off (the platform and the
        hydrodynamics shared): the reference a passive damper is judged against."""
        if not self.cfg.superstructure.mass_dampers:
            return self
        cfg = without_dampers(self.cfg)
        return Plant(cfg, share=self, beam=build_beam(cfg))

    def sea_state(self, hs: float, tp: float, peak_enhancement: float) -> "Plant":
        """The plant in the JONSWAP sea state (Hs, Tp, γ) of a scatter diagram (standard convention)."""
        data: dict[str, Any] = self.cfg.sea.model_dump()
        data.update(spectrum="jonswap", convention="standard", significant_wave_height=hs, peak_period=tp,
                    peak_enhancement=peak_enhancement, period=None)
        try:
            sea = SeaConfig.model_validate(data)
        except ValidationError as err:
            raise ConfigError("sea." + format_error(err, data)) from None
        return self.with_sea(sea)


def segment_model(cfg: Config, segment: int | None = None, settings: CaseSettings | None = None,
                  omega: float | None = None) -> SegmentModel:
    """Chain the stages for segment ``segment`` (default ``cfg.sea.segment``), Eq. (3.16).

    One model from a configuration; a command that needs several builds a
    :class:`Plant` once and asks it (the stages and data files are then shared).

    Parameters
    ----------
    cfg : Config
    segment : int or None
        1-based segment of the partition.
    settings : CaseSettings or None
        design and run settings; None: ``cfg.case_settings()``.
    omega : float or None [rad/s]
        Build the coefficients at this frequency instead of the segment's centre Ω_i (the
        whole-sea design model at a mode's resonance); the segment still gives the amplitude.

    Returns
    -------
    SegmentModel
    """
    return Plant(cfg).model(segment, omega, settings)
