"""Controller and observer design of one segment from its configuration (Sections 4.3–4.4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .control import ImscDesign, ModeRequest, design_imsc
from .errors import DesignError
from .modal import Mode
from .observer import ObserverDesign, design_observer
from .pipeline import SegmentModel


@dataclass(frozen=True)
class SegmentDesign:
    """A segment's plant model with its IMSC gains and modal observer."""

    model: SegmentModel
    imsc: ImscDesign
    observer: ObserverDesign

    @property
    def observer_gain_model(self) -> np.ndarray:
        """The modal control the observer assumes (G_a or G, ``observer.control_model``)."""
        if self.model.config.observer.control_model == "applied":
            return self.imsc.modal_applied_gain
        return self.imsc.gain

    @property
    def controlled_modes(self) -> list[Mode]:
        """Modes with a designed gain (not the dependent partners)."""
        return [d.mode for d in self.imsc.modes]


def _mode(model: SegmentModel, label: str) -> Mode:
    cls, num = label.split()
    return model.basis.mode(cls, int(num))


def design_segment(model: SegmentModel, noise_rms: np.ndarray | None = None,
                   signal_rms: np.ndarray | None = None) -> SegmentDesign:
    """IMSC gains (Eqs. 4.28–4.52) and the modal observer (Eqs. 4.53–4.60) for ``model``.

    ``noise_rms`` (per sensor) is used by ``observer.method = "kalman"`` and, as the weights of
    ``observer.placement = "min_noise"``; where it is all zero (noiseless sensors) the sensors'
    signal RMS ``signal_rms`` weighs them instead, so that the gain still respects their scales.
    """
    cfg = model.config
    requests = [
        ModeRequest(m.mode.split()[0], int(m.mode.split()[1]), m.weight, m.closed_loop_eigenvalue,
                    m.target_real_part, m.target_damping_ratio)
        for m in cfg.control.modes
    ]
    ss = model.state_space
    imsc = design_imsc(model.basis, ss.a, ss.cholesky, requests, cfg.control.actuators,
                       model.eom.dof_names)
    oc = cfg.observer
    sensors = oc.sensors or model.eom.dof_names
    if oc.observed:
        observed = [_mode(model, lab) for lab in oc.observed]
    else:
        seen: dict[int, Mode] = {}
        for d in imsc.modes:
            seen[d.mode.index] = d.mode
            if d.partner is not None:
                seen[d.partner.index] = d.partner
        observed = [seen[k] for k in sorted(seen)]
    targets: dict[int, complex] = {}
    for t in oc.targets:
        m = _mode(model, t.mode)
        if m not in observed:
            raise DesignError(
                f"observer.targets names {t.mode!r}, which is not observed: observed modes are "
                f"{', '.join(x.label for x in observed) or 'none'} (observer.observed)"
            )
        targets[m.index] = complex(*t.eigenvalue)
    w_modal = v = None
    if oc.method == "kalman":
        n = model.eom.n_dof
        q_v = model.basis.q[:n]
        # Force noise on the platform DOFs (where the waves act), scaled by (|D_j| h)².
        w_phys = np.zeros((n, n))
        nr = model.eom.n_rigid
        amp = np.abs(model.eom.excitation[:nr]) * model.amplitude
        amp = np.where(amp > 0, amp, max(amp.max(), 1.0))
        w_phys[:nr, :nr] = np.diag(oc.process_noise_intensity * amp**2)
        w_modal = q_v.T @ w_phys @ q_v
        rms = np.ones(len(sensors)) if noise_rms is None else np.asarray(noise_rms, float)
        dt = cfg.simulation.time_step
        v = np.diag(np.maximum(rms, 1e-12 * max(rms.max(), 1e-30)) ** 2 * dt)
    weights = noise_rms
    if weights is None or not np.any(np.asarray(weights) > 0):
        weights = signal_rms
    # The observer's control term (Eq. 4.53's G z) is the modal projection of the force the plant
    # receives: the realised G_a ("applied", exact separation) or Eq. 4.56's modal G ("modal").
    g_model = imsc.modal_applied_gain if oc.control_model == "applied" else imsc.gain
    obs = design_observer(model.basis, model.eom.dof_names, tuple(sensors), observed, g_model,
                          imsc.modal_applied_gain, oc.method, targets, oc.placement, weights, w_modal, v)
    return SegmentDesign(model, imsc, obs)
