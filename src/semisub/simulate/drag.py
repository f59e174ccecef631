r"""The members' quadratic drag in the time domain: the check of its stochastic linearisation.

The truth plant of a hull with members carries the drag linearised (:mod:`semisub.hydro.morison`):
the damping ``B`` and the excitation ``B u`` of the fluid's velocity, i.e. the linear force
``f_lin = Σ Tᵀ P B P v_r`` on the relative velocity ``v_r = u − T ẋ``.  Adding, at each sample,

.. math:: Δf = Σ_s Tᵀ\,[c_s\,|P v_r|\,P v_r − B_s P v_r]
           + Σ_e Tᵀ n\,[c_e\,|v_a|\,v_a − b_e v_a]

to the same plant's input gives the plant with the quadratic drag itself (Morison), the fluid's
velocity at every strip summed from the same sea components and phases as the wave force.  With a
current U the quadratic term takes ``U + v_r`` and the linear one the fluctuation alone, less the
current's mean drag F̄ (which the plant's statics carry, not its time-domain input).  The
platform's own quadratic drag (``platform.quadratic_damping``, :mod:`semisub.hydro.morison`) adds
``−B_q |ẋ| ẋ + B_eq ẋ`` on its rigid velocity.  The
force is held over each sample (explicit): the drag's own time scale (the platform's mass over
its linear drag, minutes) is far longer than a sample.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..hydro.morison import DragLinearisation, MorisonModel, fluid_velocity, transverse_basis

_CHUNK = 2048


class QuadraticDrag:
    """``Δf`` of the module docstring on the kept rigid DOFs ``idx``, for the sea of components
    ``amps`` [m] at ``freqs`` [rad/s] with ``phases`` [rad] (η = Σ a sin(ωt + p)), at the sample
    times ``t`` [s]."""

    def __init__(self, model: MorisonModel, lin: DragLinearisation, idx: list[int], freqs: NDArray,
                 amps: NDArray, phases: NDArray, t: NDArray) -> None:
        st = model.strips
        self.idx = list(idx)
        self.t = np.asarray(t, float)
        basis = transverse_basis(st.axis) if st.position.size else np.zeros((0, 2, 3))
        tr = model.transform(st.position)[:, :, self.idx] if st.position.size else np.zeros((0, 3, len(idx)))
        across = np.einsum("ski,sia->ska", basis, tr)                           # (S, 2, nr)
        self._strips = across.shape[0]
        self._map_flat = np.ascontiguousarray(across.reshape(-1, len(idx)))     # (2S, nr)
        self._map_t1 = np.ascontiguousarray(across[:, 0, :].T)                  # (nr, S)
        self._map_t2 = np.ascontiguousarray(across[:, 1, :].T)
        te = model.transform(st.end_position)[:, :, self.idx] if st.end_position.size else np.zeros((0, 3, len(idx)))
        self._emap = np.einsum("ei,eia->ea", st.end_normal, te)                 # (E, nr)
        self._c = 0.5 * model.rho * st.drag * st.diameter * st.length
        self._ce = 0.5 * model.rho * st.end_drag * st.end_area
        self._b, self._be = lin.strip, lin.end
        sel = np.ix_(self.idx, self.idx)
        self._bq, self._beq = model.quadratic[sel], np.asarray(lin.rigid, float)[sel]
        self._rigid = bool(np.any(self._bq))
        # a current: the mean relative velocity and the mean drag the linear plant leaves to the statics
        self._mu, self._mue = model.current_velocity()
        self._fs = lin.strip_mean if lin.strip_mean is not None else np.zeros((st.position.shape[0], 2))
        self._fem = lin.end_mean if lin.end_mean is not None else np.zeros(st.end_area.size)
        w = np.asarray(freqs, float)
        coef = (np.asarray(amps, float) * np.exp(1j * np.asarray(phases, float)))[:, None]
        ua = fluid_velocity(w, st.position, model.depth, model.g) if st.position.size else np.zeros((w.size, 0, 3))
        ue = fluid_velocity(w, st.end_position, model.depth, model.g) if st.end_position.size \
            else np.zeros((w.size, 0, 3))
        # per component, the transverse (S·2) and the normal (E) fluid velocity per unit e^{iωt}
        u_across = np.einsum("ski,csi->csk", basis, ua).reshape(w.size, -1) * coef
        u_along = np.einsum("ei,cei->ce", st.end_normal, ue) * coef
        # components that carry nothing at any strip are left out (below 1e-6 of the largest amplitude)
        mag = np.maximum(np.abs(u_across).max(axis=1, initial=0.0), np.abs(u_along).max(axis=1, initial=0.0))
        keep = mag > 1e-6 * max(float(mag.max(initial=0.0)), 1e-300)
        self._w = w[keep]
        self._ua_re, self._ua_im = np.ascontiguousarray(u_across[keep].real.T), np.ascontiguousarray(u_across[keep].imag.T)
        self._ue_re, self._ue_im = np.ascontiguousarray(u_along[keep].real.T), np.ascontiguousarray(u_along[keep].imag.T)
        self._start = -(2 * _CHUNK)
        self._fa = self._fe = None

    def _chunk(self, k: int) -> None:
        """The fluid's velocities over the samples from k: ``Im Σ U e^{iωt} = Σ Re U sin ωt + Im U cos ωt``."""
        self._start = k
        ph = np.outer(self._w, self.t[k:k + _CHUNK])                              # (C, K')
        sn, cs = np.sin(ph), np.cos(ph)
        self._fa = (self._ua_re @ sn + self._ua_im @ cs).T.reshape(ph.shape[1], self._strips, 2)  # (K', S, 2)
        self._fe = (self._ue_re @ sn + self._ue_im @ cs).T                                      # (K', E)

    def force(self, k: int, velocity: NDArray) -> NDArray:
        """Δf (nr,) at sample k for the kept rigid DOFs' velocity (nr,)."""
        if not self._start <= k < self._start + _CHUNK:
            self._chunk(k)
        j = k - self._start
        fa = self._fa[j]
        body = self._map_flat @ velocity
        w1, w2 = fa[:, 0] - body[0::2], fa[:, 1] - body[1::2]      # the fluctuating relative velocity
        v1, v2 = w1 + self._mu[:, 0], w2 + self._mu[:, 1]          # with the current's mean
        cs = self._c * np.sqrt(v1 * v1 + v2 * v2)
        b = self._b
        f1 = cs * v1 - (b[:, 0, 0] * w1 + b[:, 0, 1] * w2) - self._fs[:, 0]
        f2 = cs * v2 - (b[:, 1, 0] * w1 + b[:, 1, 1] * w2) - self._fs[:, 1]
        out = self._map_t1 @ f1 + self._map_t2 @ f2
        if self._ce.size:
            wa = self._fe[j] - self._emap @ velocity
            va = wa + self._mue
            out += self._emap.T @ (self._ce * np.abs(va) * va - self._be * wa - self._fem)
        if self._rigid:
            out += self._beq @ velocity - self._bq @ (np.abs(velocity) * velocity)
        return out
