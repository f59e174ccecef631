r"""The controllers ``semisub evaluate`` compares, each a function of one effort scalar.

* **single_segment** — the dissertation's demonstration: one segment's IMSC gains and modal
  observer (Sections 4.3–4.4), unfiltered measurements.
* **all_segments** — the dissertation's scheme for a real sea (Fig. 3.2): every segment's gains
  and observer on band-filtered measurements, the forces summed.
* **whole_sea** — one owner per mode, one path, no filters.  Each controlled mode's IMSC gain
  (the per-mode Riccati designs of Eqs. 4.33–4.49) comes from the model of the frequency at
  which that mode does its work: a resonant rigid pair and the elastic modes from the model W
  built at the pair's own natural frequency (found by fixed-point iteration, so that the
  coefficients of Eq. 2.37 are those at which the resonance responds); a real rigid (drift)
  mode from the model at the centroid frequency of the sea's force on its DOF (it has no
  resonance: what it responds to is the force itself).  One observer estimates them: W's modal
  observer (Eqs. 4.53–4.60) for the resonant and elastic modes, and, for the drift modes, the
  Kalman predictor of W driven by the shaping filter of the whole sea's force
  (:mod:`semisub.sea.shaping`), both told the total applied force; the forces of all owners are
  summed in physical coordinates.
* **lqg** — the centralised baseline on the single segment's model, white force noise.
* **h2** — the bound: the H2-optimal controller on the truth plant itself, the same shaping
  filter as its disturbance model, the same sensors and noise, weighting the reported responses
  (each over its uncontrolled RMS) against the actuator forces (each over a reference force).

The effort scalar multiplies every IMSC weight together (R* and R22 of Eqs. 4.35, 4.38), or the
control weight r of the LQG and H2 designs; 1 is each strategy's default.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from .control.h2 import H2Problem, compensator, kalman_predictor_gain
from .control.multisegment import BandFilter, MultiSegmentController, build_controller
from .control import ImscDesign
from .design import SegmentDesign, design_gains, resolve_case
from .dynamics.lti import DiscreteSystem, zoh
from .errors import DesignError
from .observer import measurement_matrix
from .pipeline import SegmentModel
from .sea.shaping import ShapingFilter, van_loan
from .simulate.closed_loop import observer_transition


def scaled_design(d: SegmentDesign, scale: float) -> SegmentDesign:
    """``d`` with every controlled mode's weight multiplied by ``scale`` (the observer kept)."""
    if scale == 1.0:
        return d
    return replace(d, imsc=design_gains(d.model, scale, checked=True, base=d.imsc))


def imsc_controller(designs: list[SegmentDesign], filters: list[BandFilter], dt: float, integrator: str,
                    scale: float = 1.0) -> MultiSegmentController:
    """The summed (or single) IMSC controller of ``designs`` at effort ``scale``."""
    return build_controller([scaled_design(d, scale).segment_controller(dt, integrator) for d in designs],
                            filters, dt)


def resonant_frequency(build, omega0: float, lo: float, hi: float, label: str | None = None,
                       iterations: int = 12) -> tuple[SegmentModel, float]:
    """The model built at the natural frequency of one of its own rigid pairs.

    ``build(ω)`` returns the model with coefficients at ω; the iteration ω ← |λ_pair(ω)| is run
    until it moves less than 1e-6 rad/s, within the hydrodynamic data [lo, hi].  The pair is the
    mode ``label`` (a complex rigid mode), or the least-damped rigid pair; a model without one is
    built at ``omega0``.
    """
    omega = float(np.clip(omega0, lo, hi))  # a start outside the data (a pair below their first frequency) too
    m = build(omega)
    for _ in range(iterations):
        if label is not None:
            pair = m.basis.find(label)
            if pair.kind != "complex":
                return m, omega
        else:
            pairs = [md for md in m.basis.modes if md.mode_class == "rigid" and md.kind == "complex"]
            if not pairs:
                return m, omega
            pair = min(pairs, key=lambda md: md.damping_ratio)
        new = float(np.clip(abs(pair.eigenvalue), lo, hi))
        if abs(new - omega) < 1e-6:
            return m, omega
        omega = new
        m = build(omega)
    return m, omega


def _with_requests(model: SegmentModel, requests: tuple) -> SegmentModel:
    st = model.settings
    return replace(model, settings=replace(st, control=replace(st.control, requests=tuple(requests))))


def _is_real_rigid(model: SegmentModel, label: str) -> bool:
    m = model.basis.find(label)
    return m.kind == "real" and m.mode_class == "rigid"


@dataclass(frozen=True)
class WholeSeaImsc:
    """One owner per mode: each controlled mode's IMSC gain from the model of its own frequency,
    one modal observer on the resonance model W, no filters.

    Attributes
    ----------
    design : SegmentDesign
        the resonance model W, its gains and its modal observer (Eqs. 4.53–4.60).
    parts : tuple of (observer, SegmentModel, ImscDesign)
        Each owner model (with only the requests it owns), its gains at effort 1, and which
        observer estimates its modes (``"modal"``: W's modal observer; ``"force_model"``: the
        Kalman predictor with the sea's force): each resonant rigid pair on the model at its own
        natural frequency and the elastic modes on W (modal observer), each real rigid (drift)
        mode on the model at the centroid frequency of the sea's force on its DOF (force model).
    force_observer : ForceModelObserver
        the drift modes' estimator (W with the sea's force model).
    """

    design: SegmentDesign
    parts: tuple[tuple[str, SegmentModel, ImscDesign], ...]
    force_observer: "ForceModelObserver"

    @property
    def omega(self) -> float:
        """Frequency of the resonance model W [rad/s]."""
        return float(self.design.model.omega)

    def owners(self) -> dict[str, float]:
        """Controlled mode label → frequency of the model that owns it [rad/s]."""
        return {d.mode.label: float(m.omega) for _, m, imsc in self.parts for d in imsc.modes}

    def force_gain(self, scale: float = 1.0, observer: str | None = None) -> NDArray:
        """Force on every DOF per state x_W of W (N × 2N), summed over the owners (Eq. 4.51 each).

        An owner's force per its own state x_S becomes one per x_W through the physical state:
        ``x_S = L_Sᵀ x* = L_Sᵀ L_W⁻ᵀ x_W`` (Eq. 2.43 in both models)."""
        w = self.design.model
        l_w = w.state_space.cholesky
        total = np.zeros((w.eom.n_dof, l_w.shape[0]))
        for role, m, base in self.parts:
            if observer is not None and role != observer:
                continue
            imsc = base if scale == 1.0 else design_gains(m, scale, checked=True, base=base)
            k = imsc.physical_gain
            if m.state_space is not w.state_space:
                k = linalg.solve_triangular(l_w, (k @ m.state_space.cholesky.T).T, lower=True).T
            total += k
        return total

    def controller(self, scale: float = 1.0) -> DiscreteSystem:
        """The whole-sea controller as one discrete system (measured velocities → every DOF's force).

        One observer of the state ``[ẑ_W; x̂_W; ŝ]``: the resonant pairs and elastic modes are
        estimated by W's modal observer (gain μ, Eqs. 4.53–4.60, with the modal control the
        *total* applied force realises, Eq. 4.64), the drift modes by the Kalman predictor of W
        driven by the sea's force model (gain L, :class:`ForceModelObserver`), each told the total
        force; ``F = K_res X ẑ + K_drift x̂``.
        """
        w, fm = self.design.model, self.force_observer
        n, dt = w.eom.n_dof, fm.dt
        basis = w.basis
        kz = self.force_gain(scale, "modal") @ basis.x                # force per ẑ
        k_drift = self.force_gain(scale, "force_model")
        p_mod = basis.y.T @ w.state_space.force_input()               # modal force per physical force
        g_a = p_mod @ kz
        phi_z, gam_z = observer_transition(basis, g_a, g_a, dt, "exact")
        obs = self.design.observer
        mu, cs = obs.mu, obs.c_star
        if not np.any(k_drift):  # no mode on the force model: the modal observer alone
            return DiscreteSystem(phi_z - gam_z @ mu @ cs, gam_z @ mu, kz, np.zeros((n, cs.shape[0])), dt)
        if not np.any(kz):  # every mode on the force model: its Kalman predictor alone
            return fm.controller(k_drift)
        ks = np.zeros((n, fm.phi.shape[0]))
        ks[:, : 2 * n] = k_drift                                       # force per ŝ
        a = np.block([[phi_z - gam_z @ mu @ cs, gam_z @ p_mod @ ks],
                      [fm.gamma @ kz, fm.phi + fm.gamma @ ks - fm.gain @ fm.c]])
        b = np.vstack([gam_z @ mu, fm.gain])
        return DiscreteSystem(a, b, np.hstack([kz, ks]), np.zeros((n, b.shape[1])), dt)


OBSERVER_ROLES = ("mixed", "force_model", "modal")
"""Which observer estimates which modes in the whole-sea IMSC: ``mixed`` the drift (real rigid)
modes by the force-model Kalman predictor and the rest by the modal observer; ``force_model`` every
mode by the Kalman predictor (it models the whole sea's force, where the modal observer models
none); ``modal`` every mode by the modal observer (Eqs. 4.53–4.60)."""


def whole_sea_imsc(resonance: SegmentModel, owner_model, shaping: ShapingFilter, noise_rms: NDArray,
                   signal_rms: NDArray, dt: float, observer: str = "mixed") -> WholeSeaImsc:
    """Build the whole-sea IMSC (module docstring).

    Parameters
    ----------
    resonance : SegmentModel
        W, at its least-damped rigid pair's natural frequency, with the case's settings.
    owner_model : callable
        ``owner_model(label) -> SegmentModel``: a rigid mode's owner (W itself
        where W is the owner).
    shaping : ShapingFilter
        the whole sea's force on the rigid DOFs.
    noise_rms, signal_rms : (ℓ,)
        as for :func:`semisub.design.design_segment`.
    dt : float [s]
        sampling interval.
    observer : one of :data:`OBSERVER_ROLES`.
    """
    from .design import design_segment

    if observer not in OBSERVER_ROLES:
        raise DesignError(f"observer = {observer!r} is not allowed: use one of {', '.join(OBSERVER_ROLES)}")

    design = design_segment(resonance, noise_rms, signal_rms)
    groups: dict[tuple[str, int], tuple[SegmentModel, list]] = {}
    for r in resonance.settings.control.requests:
        mode = resonance.basis.find(r.label)
        m = resonance if mode.mode_class != "rigid" else owner_model(r.label)
        other = m.basis.find(r.label) if m is not resonance else mode
        if other.kind != mode.kind or other.dominant_dof != mode.dominant_dof:
            m = resonance  # the mode is another one at that frequency: keep it on W
        drift = mode.mode_class == "rigid" and mode.kind == "real"
        role = {"mixed": "force_model" if drift else "modal", "force_model": "force_model",
                "modal": "modal"}[observer]
        groups.setdefault((role, id(m.state_space)), (m, []))[1].append(r)
    parts: list[tuple[str, SegmentModel, ImscDesign]] = []
    for (role, _), (m, reqs) in groups.items():
        sub = _with_requests(m, reqs)
        resolve_case(sub)
        parts.append((role, sub, design_gains(sub, checked=True)))
    fm = force_model_observer(resonance, shaping, design.observer.sensors, noise_rms, dt)
    return WholeSeaImsc(design, tuple(parts), fm)


@dataclass(frozen=True)
class ForceModelObserver:
    """The alternative observer of the whole-sea IMSC: W augmented with the sea's force model.

    The predictor Kalman filter of ``[x_W; s]`` (the design model driven by the shaping filter's
    force, :mod:`semisub.sea.shaping`) for the sensors' noise: it models the total wave force,
    where the modal observer models none.
    """

    phi: NDArray
    gamma: NDArray
    c: NDArray
    gain: NDArray
    dt: float

    def controller(self, force_gain: NDArray) -> DiscreteSystem:
        """Compensator with ``F = K x̂_W`` (``force_gain`` K per x_W)."""
        k = np.zeros((force_gain.shape[0], self.phi.shape[0]))
        k[:, : force_gain.shape[1]] = force_gain
        return compensator(self.phi, self.gamma, self.c, -k, self.gain, self.dt)


def force_model_observer(model: SegmentModel, shaping: ShapingFilter, sensors: tuple[str, ...],
                         noise_rms: NDArray, dt: float) -> ForceModelObserver:
    """The Kalman predictor of ``model`` with the shaping filter's force (:class:`ForceModelObserver`).

    Parameters
    ----------
    model : SegmentModel
        the design model W.
    shaping : ShapingFilter
        the whole sea's force on the rigid DOFs.
    sensors : tuple of str
        measured velocities
    noise_rms : (ℓ,)
        their noise RMS.
    dt : float [s]
    """
    ss = model.state_space
    n, nr = model.eom.n_dof, model.eom.n_rigid
    a, b, x_of = ss.a, ss.force_input(), ss.to_physical(np.eye(2 * n))
    ns = shaping.order
    aa, bu, bw = shaping.driving(a, b)
    phi, gam = zoh(aa, dt)
    _, qd = van_loan(aa, bw, dt)
    c = np.hstack([measurement_matrix(model.eom.dof_names, sensors) @ x_of, np.zeros((len(sensors), ns))])
    v = noise_variance(noise_rms)
    free = [j for j in range(nr) if not np.any(model.eom.stiffness[:, j])]
    unseen = np.array([np.concatenate([x_of[n + j], np.zeros(ns)]) for j in free]) if free else None
    gain = kalman_predictor_gain(phi, c, qd, v, unseen=unseen)
    return ForceModelObserver(phi, gam @ bu, c, gain, float(dt))


def noise_variance(noise_rms: NDArray) -> NDArray:
    """Per-sample measurement-noise covariance diag(σ²), a noiseless sensor floored at 1e-12 of the largest σ."""
    rms = np.asarray(noise_rms, float)
    return np.diag(np.maximum(rms, 1e-12 * max(float(np.max(rms)), 1e-30)) ** 2)


def performance_rows(names: tuple[str, ...], n_rigid: int, free: list[int], wf_index: dict[int, int],
                     tip: str | None) -> list[tuple[str, int]]:
    """The responses the H2 bound weights and the trade-off reports, as (quantity, truth row).

    Truth rows index the augmented truth state ``[u̇; u; ξ; wave-frequency filters]``:
    each rigid DOF's displacement (the wave-frequency part for an unmoored one), and the beam
    tip's displacement and velocity.
    """
    n = len(names)
    rows = []
    for j in range(n_rigid):
        if j in free:
            rows.append((f"{names[j]}_wave_frequency", wf_index[j]))
        else:
            rows.append((names[j], n + j))
    if tip is not None:
        k = names.index(tip)
        rows += [(tip, n + k), (f"{tip}_velocity", k)]
    return rows


def h2_problem(a_t: NDArray, b_t: NDArray, shaping: ShapingFilter, c_meas: NDArray,
               noise_rms: NDArray, c_z: NDArray, z_scale: NDArray, force_ref: NDArray, r: float) -> H2Problem:
    """The truth plant with the shaping filter of the sea's force, for
    :class:`semisub.control.h2.H2Synthesis` (its compensator over the effort scales).

    Parameters
    ----------
    a_t, b_t : the (augmented) truth plant, force input per DOF.
    shaping : ShapingFilter
        the disturbance's model: the sea's force on the rigid DOFs, with the
        loads' on every DOF where the design sees them (:func:`semisub.sea.shaping.combined`).
    c_meas : (ℓ, n_t)
        measured velocities
    noise_rms : (ℓ,)
    c_z : (q, n_t)
        weighted responses
    z_scale : (q,)
        their uncontrolled RMS.
    force_ref : (N,)
        reference force per actuator
    r : float
        the control weight.
    """
    ns = shaping.order
    a, b_u, b_w = shaping.driving(a_t, b_t)
    c_y = np.hstack([c_meas, np.zeros((c_meas.shape[0], ns))])
    cz = np.hstack([c_z, np.zeros((c_z.shape[0], ns))])
    if not np.all(np.asarray(z_scale) > 0):
        raise DesignError("a weighted response of the H2 bound is zero without control: nothing to weight")
    return H2Problem(a, b_u, b_w, c_y, noise_variance(noise_rms), cz, np.diag(1.0 / np.asarray(z_scale) ** 2),
                     r * np.diag(1.0 / np.asarray(force_ref) ** 2))

