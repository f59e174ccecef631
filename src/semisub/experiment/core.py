"""The truth-plant experiment of one plant (:class:`Experiment`): built once, then any sea state and
any strategy."""

from __future__ import annotations

import logging
from dataclasses import replace
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..config import Config
from ..conventions import EVALUATED
from ..design import actuator_set, check_dead_times
from ..errors import DesignError, ModelError
from ..pipeline import negative_damping_hint
from ..plant import Plant
from .records import StatisticsSettings, base_moment_del
from ..scenario import noise_rms_rule
from ..sea import equal_frequency_partition
from ..simulate.devices import device_block, end_stops, input_matrix
from ..simulate.discrete import DiscreteSystem, zoh
from ..simulate.frequency import grid_resolution, sinusoid_covariance, sinusoid_response, static_state
from ..strategies import performance_rows
from .truth import (TruthSystem, check_truth_grid, check_truth_range, check_memory, loop_margin, sea_phasors,
                    tower_base_row, truth_loop, truth_partition, truth_system)
from .sea_state import Designs, Load, LoadStatistics, LoopStatistics, SeaState, wave_loop, loop_statistics


MAX_REFINEMENTS = 16
"""How many resonances of the uncontrolled truth plant the truth grid is refined around, at most."""
MAX_TRUTH_COMPONENTS = 20000
"""The most components refinement may bring the truth sea to (``evaluation.truth_components``' own
upper limit): beyond it the resonance is left unresolved, and said."""


class Experiment:
    """The truth-plant experiment of one plant: built once, then any sea state and any strategy.

    Parameters
    ----------
    plant : Plant
    """

    def __init__(self, plant: Plant) -> None:
        self.plant = plant
        cfg = plant.cfg
        ev = cfg.evaluation
        check_truth_grid(cfg, plant.partition)  # before the hydrodynamics (a BEM solve) are computed
        if cfg.hydrodynamics.source == "bem":  # the BEM's range is its configured grid
            check_truth_range(cfg, "bem", *cfg.hydrodynamics.bem_frequencies[:2])
        # the wave-frequency cut-off: a quarter of the truth grid's first component (the grid's
        # centres depend on its range and count only, so every sea state shares the plant)
        first = equal_frequency_partition(plant.spectrum, ev.truth_components, *ev.truth_frequency_range).centres[0]
        self.cutoff = float(first / 4.0)
        check_truth_range(cfg, plant.hydro.source, *plant.hydro.frequency_range)  # before the radiation fit
        try:
            self.truth = truth_system(cfg, plant.platform, plant.beam, plant.hydro, self.cutoff)
        except ModelError as exc:
            raise ModelError(str(exc) + negative_damping_hint(cfg)) from None
        t = self.truth.plant
        self.names = t.dof_names
        self.n, self.n_rigid = t.n_dof, t.n_rigid
        self.nx = self.truth.discrete.a.shape[0]
        check_memory(cfg, self.nx + self.n)
        self.performance = performance_rows(self.names, self.n_rigid, self.truth.free, self.truth.wf_rows,
                                            "q1" if "q1" in self.names else None)
        self.base_row = tower_base_row(plant.beam, self.n, self.n_rigid, self.nx)
        rows = [self.row(r) for _, r in self.performance] + [self.row(self.nx + k) for k in range(self.n)]
        self.reported_rows = np.array(rows + ([self.base_row] if self.base_row is not None else []))
        """The statistics the reports give (the performance quantities, every force, the tower-base
        moment): a loop whose noise covariance makes one of them negative has none (:func:`check_positive`)."""
        self.statistics_settings = StatisticsSettings.from_config(cfg)
        """The statistics duration, Wöhler exponent and equivalent frequency of every measurement."""
        chosen = ev.strategies
        self.evaluated: tuple[str, ...] = tuple(s for s in EVALUATED if s == "uncontrolled" or chosen is None
                                                or s in chosen)
        """The strategies ``semisub evaluate`` runs, uncontrolled first (every one it can,
        :data:`semisub.conventions.EVALUATED`, or those ``evaluation.strategies`` names)."""
        rigid = self.names[: self.n_rigid]
        design_model = plant.model(cfg.evaluation.single_segment or cfg.sea.segment)
        self.actuators = actuator_set(design_model)
        check_dead_times(self.actuators, ev.time_step)
        """The actuators every strategy's forces go through (:mod:`semisub.simulate.devices`)."""
        self.actuator_inverse = np.linalg.pinv(input_matrix(self.actuators, self.n))
        """B⁺ (m × N): each actuator's force from the force on the DOFs it delivers."""
        self.devices = device_block(self.actuators, self.n, ev.time_step)
        """Their delay and lag as one discrete system in series with every controller (None: ideal)."""
        self.stops = end_stops(plant.beam.dampers, self.names, ev.time_step)
        self.named_rows = self._named_rows()
        """The one table of quantities, rows of ``[truth state; force]`` by name (``st.rms("pitch")``,
        :class:`semisub.experiment.records.LoopRecord`): every DOF's displacement by its name (a mass damper's is
        its stroke), its velocity ``<dof>_velocity``, an unmoored DOF's wave-frequency part
        ``<dof>_wave_frequency``, the force on every DOF ``force_<dof>``, every actuator's force
        ``actuator_<name>`` and the ``tower_base_moment``; the performance quantities among them."""
        # the DOF whose RMS force the strategies are compared at: the pitch moment, or with named
        # actuators the pitch among them, else the first's (an active mass damper: its stroke's
        # force; a thruster: the axis it pushes along)
        acts = tuple(design_model.settings.control.actuators)
        if "pitch" in acts or not acts:
            self.effort_dof = "pitch" if "pitch" in rigid else rigid[-1]
        else:
            col = np.abs(self.actuators[0].column)
            axes = [k for k, d in enumerate(self.names) if d in ("surge", "sway", "heave") and col[k] > 0]
            self.effort_dof = self.names[max(axes, key=lambda k: col[k]) if axes else int(np.argmax(col))]
        self._states: dict[str, SeaState] = {}

    def _named_rows(self) -> dict[str, NDArray]:
        n, nx, names = self.n, self.nx, self.names
        rows = {**{d: self.row(n + k) for k, d in enumerate(names)},
                **{f"{d}_velocity": self.row(k) for k, d in enumerate(names)},
                **{f"{names[j]}_wave_frequency": self.row(r) for j, r in self.truth.wf_rows.items()},
                **{f"force_{d}": self.row(nx + k) for k, d in enumerate(names)},
                **{f"actuator_{a.name}": self.actuator_row(j) for j, a in enumerate(self.actuators)},
                **({"tower_base_moment": self.base_row} if self.base_row is not None else {})}
        for q, r in self.performance:  # the performance quantities are the table's, under the same names
            if q not in rows or not np.array_equal(rows[q], self.row(r)):
                raise ModelError(f"the performance quantity {q!r} is not the quantity of that name")
        return rows

    @property
    def cfg(self) -> Config:
        return self.plant.cfg

    @cached_property
    def without_dampers(self) -> "Experiment":
        """The same experiment on the plant without its mass dampers (:meth:`Plant.without_dampers`;
        this one where there are none), built once: the reference a passive damper is judged against."""
        bare = self.plant.without_dampers()
        return self if bare is self.plant else Experiment(bare)

    def sea_state(self, plant: Plant | None = None) -> SeaState:
        """The sea state of ``plant`` (default: the configuration's own sea), built once."""
        plant = plant or self.plant
        key = plant.cfg.sea.model_dump_json()
        if key not in self._states:
            self._states[key] = self._build_state(plant)
        return self._states[key]

    def _build_state(self, plant: Plant) -> SeaState:
        """The sea state, its truth grid refined around each resonance of the uncontrolled truth plant
        that its equal bins do not resolve (:func:`semisub.sea.refine_partition`, until every one is
        or the grid holds :data:`MAX_TRUTH_COMPONENTS`): the baseline every strategy is judged
        against then has the continuous sea's statistics there, not its grid's."""
        from ..sea.partition import refine_partition
        from ..simulate.frequency import resolving_spacing

        cfg = plant.cfg
        part = truth_partition(cfg, plant.hydro, plant.spectrum, plant.partition)
        refined: list[tuple[float, float, int]] = []
        while True:
            freqs, amps = part.centres, part.amplitudes
            exc, phasors = sea_phasors(plant.hydro, plant.platform, self.n, freqs, amps)
            empty = SeaState(plant, freqs, amps, exc, phasors, np.zeros(0), np.zeros(len(self.truth.sensors)),
                             LoopStatistics(0.0, 0.0, None, None), cutoff=self.cutoff, widths=np.diff(part.edges),
                             refined=tuple(refined))
            unc = loop_statistics(self.truth, empty, None, self.reported_rows)
            if unc.grid is None or len(refined) >= MAX_REFINEMENTS or not cfg.evaluation.truth_refinement:
                break
            _, wr, sigma, _ = unc.grid
            finer = refine_partition(plant.spectrum, part, wr, sigma, resolving_spacing(sigma))
            if finer.centres.size > MAX_TRUTH_COMPONENTS or finer.centres.size == part.centres.size:
                break
            refined.append((wr, sigma, int(finer.centres.size - part.centres.size)))
            part = finer
        if refined:
            logging.getLogger(__name__).info(
                "the truth sea's %d equal bins refined around the uncontrolled plant's resonance%s at %s rad/s "
                "(%d components in all)", cfg.evaluation.truth_components, "s" if len(refined) > 1 else "",
                ", ".join(f"{w:.4g}" for w, _, _ in refined), freqs.size)
        sd = unc.std()
        if sd is None:  # the open-loop model was checked stable; the truth plant must be too
            raise DesignError(f"the uncontrolled truth plant is unstable (margin {unc.stability_margin:.3g} 1/s): "
                              "check the radiation fit (evaluation.radiation_order)")
        c = self.truth.c_meas
        clean = np.sqrt(np.maximum(np.diag(c @ unc.covariance[: self.nx, : self.nx] @ c.T), 0.0))
        o = cfg.observer
        noise = noise_rms_rule(o.noise_rms, o.noise_fraction, self.truth.sensors, clean)
        return replace(empty, clean_rms=clean, noise_rms=noise, uncontrolled=unc, designs=Designs())

    def statistics(self, state: SeaState, ctrl: DiscreteSystem | None, name: str = "a loop",
                   resolution: bool = False) -> LoopStatistics:
        """:func:`loop_statistics` of ``ctrl`` (None: uncontrolled) in ``state``; ``name`` (the
        strategy) names it in a warning; ``resolution``: also judge the sea's grid against the loop's
        resonances (:attr:`LoopStatistics.grid`; the uncontrolled loop's is always judged), which the
        effort sweeps' many loops do not need."""
        if ctrl is None:
            return replace(state.uncontrolled, quantities=self.named_rows)
        delayed = [a for a in self.actuators if a.dead_time > 0]
        remedy = ("a shorter control.dead_time (its delay lines are "
                  f"{sum(a.delay_samples(self.cfg.evaluation.time_step) for a in delayed)} of the states) or fewer "
                  "actuators make the loop smaller" if delayed else
                  "fewer actuators (control.actuators) or observed modes (observer.targets) make the loop smaller")
        return replace(loop_statistics(self.truth, state, ctrl, self.reported_rows, resolution, label=f"strategy {name}",
                                       remedy=remedy), quantities=self.named_rows)

    def load_statistics(self, state: SeaState, ctrl: DiscreteSystem | None, load: "Load",
                        resolution: bool = False) -> "LoadStatistics | None":
        """A load beside the first-order waves (:attr:`SeaState.loads`) through the loop of ``ctrl``
        (None: uncontrolled): the mean of ``[truth state; force]`` under its mean force (the loop's
        static gain; None where a loaded DOF has no restoring) and the covariance of the response to
        its fluctuating part (independent sinusoids).  None: an unstable loop."""
        n = self.n
        if ctrl is None:
            sys, ell = self.truth.discrete, 0
        else:
            sys, ell = truth_loop(self.truth.discrete, ctrl, self.truth.c_meas), self.truth.c_meas.shape[0]
        ev = linalg.eigvals(sys.a)
        if loop_margin(sys.a, sys.dt, ev)[0] <= 0:
            return None
        mean = None
        free = set(self.truth.free)
        if not any(abs(load.mean[j]) > 0 for j in free):
            u = np.concatenate([load.mean, np.zeros(ell)])
            s0 = static_state(sys, u, [n + j for j in sorted(free)])  # a free DOF's position held at zero
            if s0 is not None:
                mean = sys.c @ s0 + sys.d @ u
                if ctrl is None:
                    mean = np.concatenate([mean, np.zeros(n)])
        if load.frequencies.size:
            amp = np.hstack([load.amplitudes.astype(complex), np.zeros((load.frequencies.size, ell))])
            resp = sinusoid_response(sys, load.frequencies, amp)
        else:
            resp = np.zeros((0, sys.c.shape[0]), complex)
        if ctrl is None:
            resp = np.hstack([resp, np.zeros((resp.shape[0], n))])
        cov = sinusoid_covariance(resp)
        rows = self.reported_rows
        amp_in = np.hstack([load.amplitudes.astype(complex), np.zeros((load.frequencies.size, ell))])
        # judged against what a reader sees of each statistic: the load's variance beside the waves'
        # (the uncontrolled sea's): a resonance the load barely drives is no error worth a word
        var = np.einsum("ij,jk,ik->i", rows, cov, rows)
        unc = state.uncontrolled.covariance
        if unc is not None and unc.shape == cov.shape:
            var = var + np.einsum("ij,jk,ik->i", rows, unc, rows)
        grid = grid_resolution(sys, ev, load.frequencies, amp_in, rows, var) \
            if resolution and load.frequencies.size else None
        return LoadStatistics(mean, cov, resp, grid)

    def with_drag(self, state: SeaState, lin, fluid=None) -> tuple["TruthSystem", SeaState]:
        """The truth system and sea state with the members' drag linearised as ``lin`` in place of
        the plant's (:class:`semisub.hydro.morison.DragLinearisation`): the damping ``Σ TᵀPBPT`` in
        the truth plant's velocity block (``−M⁻¹ΔC``) and the drag's excitation in the sea's phasors;
        the radiation memory, the mass and the stiffness are the plant's (``fluid``: the model's
        ``fluid_relative_velocity`` at the sea's frequencies, if already known)."""
        h = self.plant.hydro
        model, idx, nr, n = h.model, self.plant.platform.indices, self.n_rigid, self.n
        sel = np.ix_(idx, idx)
        dc = np.zeros((n, n))
        dc[:nr, :nr] = (model.damping(lin) - h.viscous_damping)[sel]
        minv = np.linalg.inv(self.truth.plant.mass)
        a = self.truth.a.copy()
        a[:n, :n] -= minv @ dc
        phi, gam = zoh(a, self.cfg.evaluation.time_step)
        d = self.truth.discrete
        truth = self.truth._replace(a=a, discrete=DiscreteSystem(phi, gam @ self.truth.b, d.c, d.d, d.dt))
        fluid = model.fluid_relative_velocity(state.freqs) if fluid is None else fluid
        dx = (model.drag_excitation(state.freqs, lin, fluid) - model.drag_excitation(state.freqs, h.linearisation, fluid))[:, idx]
        exc = state.excitation + dx
        phasors = state.phasors.copy()
        phasors[:, :nr] = exc * state.amps[:, None]
        return truth, replace(state, excitation=exc, phasors=phasors, designs=state.designs)

    def _rigid_velocity(self, state: SeaState, resp: NDArray) -> NDArray:
        """(C, 6) the platform's rigid velocity per unit wave amplitude from a loop's phasors ``resp``
        of ``[truth state; force]`` (the kept DOFs' velocities lead the state; zero where a
        component has no amplitude)."""
        vel = np.zeros((state.freqs.size, 6), complex)
        amp = np.where(state.amps > 0, state.amps, 1.0)[:, None]  # per unit amplitude, semisub's phasors
        vel[:, self.plant.platform.indices] = np.where(state.amps[:, None] > 0, resp[:, :self.n_rigid] / amp, 0.0)
        return vel

    def self_consistent_drag(self, state: SeaState, ctrl: DiscreteSystem | None, *, tol: float = 1e-3,
                             max_iter: int = 60, relax: float = 0.5):
        """The members' drag linearised about the loop of ``ctrl``'s own response on the truth plant
        (not the uncontrolled one's): a fixed point of the equivalent drag
        (:meth:`semisub.hydro.morison.MorisonModel.drag_coefficients`) and the closed loop's rigid
        velocities in the truth sea, from the plant's linearisation.  Returns ``(statistics of the
        loop with it, its DragLinearisation, steps)``; None where the plant has no members or the
        loop has no statistics on the way (unstable)."""
        h = self.plant.hydro
        model = getattr(h, "model", None)
        if model is None:
            return None
        lin = h.linearisation
        st = self.statistics(state, ctrl)
        if not st.stable:
            return None
        resp = st.response
        scale = lin.largest()
        fluid = model.fluid_relative_velocity(state.freqs)  # the same in every step
        for it in range(1, max_iter + 1):
            # the iteration needs the waves' phasors only; the noise's steady state once, at the end
            new = model.linearise(state.amps, state.freqs, self._rigid_velocity(state, resp), fluid)
            change = new.change(lin, scale)
            lin = lin.toward(new, relax)
            truth, sea = self.with_drag(state, lin, fluid)
            _, _, _, resp, _ = wave_loop(truth, sea, ctrl)
            if resp is None:
                return None
            if change <= tol:
                st = loop_statistics(truth, sea, ctrl, self.reported_rows if ctrl is not None else None,
                                     resolution=False)
                return (st, lin, it) if st.stable else None
        raise DesignError(f"the members' drag linearised about this loop did not settle in {max_iter} steps "
                          f"(last relative change {change:.3g})")

    def drag_harmonics(self, state: SeaState, ctrl: DiscreteSystem | None, lin=None) -> NDArray | None:
        """The covariance of ``[truth state; force]`` that the quadratic drag's second- and third-order
        terms (and its ends' fifth order and up) (:mod:`semisub.hydro.harmonics`, what its linearisation leaves out) add through the loop
        of ``ctrl`` (None: uncontrolled), the drag linearised as ``lin`` (None: the plant's, about the
        uncontrolled response; else :meth:`with_drag`'s truth plant with it) and the platform moving
        as that loop makes it.  None: no members or quadratic drag, or an unstable loop."""
        from ..hydro.harmonics import harmonic_force

        h = self.plant.hydro
        model = getattr(h, "model", None)
        if model is None:
            return None
        truth, sea = (self.truth, state) if lin is None else self.with_drag(state, lin)
        sys, _, _, resp, (form, _) = wave_loop(truth, sea, ctrl)
        if resp is None:
            return None
        idx, nr, n = self.plant.platform.indices, self.n_rigid, self.n
        hf = harmonic_force(model, sea.freqs, sea.amps, self._rigid_velocity(sea, resp), idx)
        p = resp.shape[1]
        if not hf.frequency.size:
            return np.zeros((p, p))
        ell = sys.b.shape[1] - n
        unit = np.zeros((nr, n + ell))
        unit[:, :nr] = np.eye(nr)
        gain = sinusoid_response(sys, np.repeat(hf.frequency, nr), np.tile(unit, (hf.frequency.size, 1)), form)
        gain = gain.reshape(hf.frequency.size, nr, -1)                         # (B, nr, outputs)
        if ctrl is None:
            gain = np.concatenate([gain, np.zeros((*gain.shape[:2], n))], axis=2)  # no control force
        # Σ_b G_bᵀ P_b Ḡ_b as one product over (frequency, force) pairs (a three-operand einsum
        # would loop over p² for every pair)
        weighted = np.einsum("bac,bcq->baq", hf.power, gain.conj()).reshape(-1, gain.shape[2])
        return (gain.reshape(-1, gain.shape[2]).T @ weighted).real

    def row(self, index: int) -> NDArray:
        """The unit row selecting entry ``index`` of ``[truth state; force]``."""
        r = np.zeros(self.nx + self.n)
        r[index] = 1.0
        return r

    def actuator_row(self, j: int) -> NDArray:
        """Actuator j's force as a row over ``[truth state; force]``: ``(B⁺)_j F`` of the applied
        force (exact where the force is the actuators', :mod:`semisub.simulate.devices`)."""
        r = np.zeros(self.nx + self.n)
        r[self.nx:] = self.actuator_inverse[j]
        return r

    def loads_through(self, state: SeaState, ctrl: DiscreteSystem | None, st: LoopStatistics,
                      rows: dict[str, NDArray]) -> dict[str, Any] | None:
        """Every load of ``state`` through the loop of ``ctrl`` together (a sweep's case): their summed
        mean (None where one has none) and fluctuating RMS of each of ``rows``, the RMS with the waves'
        (√(waves² + loads²)) and the tower-base DEL of waves and loads together; None without loads or
        for a loop without statistics."""
        if not state.loads or not st.stable:
            return None
        parts = []
        for load in state.loads.values():
            ls = self.load_statistics(state, ctrl, load)
            if ls is None:
                return None
            parts.append((load.frequencies, ls))
        cov = sum(ls.covariance for _, ls in parts)
        out: dict[str, Any] = {"names": list(state.loads), "rms": {}, "mean": {}, "rms_with_waves": {}}
        for q, row in rows.items():
            var = max(float(row @ cov @ row), 0.0)
            out["rms"][q] = float(np.sqrt(var))
            means = [ls.mean_of(row) for _, ls in parts]
            out["mean"][q] = None if any(m is None for m in means) else float(sum(means))
            w = st.rms(row)
            out["rms_with_waves"][q] = None if w is None else float(np.sqrt(w**2 + var))
        out["tower_base_del"] = base_moment_del(self, state.freqs, st, self.statistics_settings, tuple(parts))
        return out
