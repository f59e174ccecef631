r"""The members' quadratic drag in the time domain: the check of its stochastic linearisation.

The truth plant of a hull with members carries the drag linearised (:mod:`semisub.hydro.morison`):
the damping ``B`` and the excitation ``B u`` of the fluid's velocity, i.e. the linear force
``f_lin = Σ Tᵀ P B P v_r`` on the relative velocity ``v_r = u − T ẋ``.  Adding, at each sample,

.. math:: Δf = Σ_s Tᵀ\,[c_s\,|P v_r|\,P v_r − B_s P v_r]
           + Σ_e Tᵀ n\,[c_e\,|v_a|\,v_a − b_e v_a]

to the same plant's input gives the plant with the quadratic drag itself (Morison), the fluid's
velocity at every strip summed from the same sea components and phases as the wave force.  The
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
        self._basis = transverse_basis(st.axis) if st.position.size else np.zeros((0, 2, 3))
        tr = model.transform(st.position)[:, :, self.idx] if st.position.size else np.zeros((0, 3, len(idx)))
        self._map = np.einsum("ski,sia->ska", self._basis, tr)                 # (S, 2, nr)
        te = model.transform(st.end_position)[:, :, self.idx] if st.end_position.size else np.zeros((0, 3, len(idx)))
        self._emap = np.einsum("ei,eia->ea", st.end_normal, te)                 # (E, nr)
        self._c = 0.5 * model.rho * st.drag * st.diameter * st.length
        self._ce = 0.5 * model.rho * st.end_drag * st.end_area
        self._b, self._be = lin.strip, lin.end
        w = np.asarray(freqs, float)
        coef = (np.asarray(amps, float) * np.exp(1j * np.asarray(phases, float)))[:, None]
        ua = fluid_velocity(w, st.position, model.depth, model.g) if st.position.size else np.zeros((w.size, 0, 3))
        ue = fluid_velocity(w, st.end_position, model.depth, model.g) if st.end_position.size \
            else np.zeros((w.size, 0, 3))
        # per component, the transverse (S·2) and the normal (E) fluid velocity per unit e^{iωt}
        self._ua = (np.einsum("ski,csi->csk", self._basis, ua).reshape(w.size, -1) * coef)
        self._ue = np.einsum("ei,cei->ce", st.end_normal, ue) * coef
        self._w = w
        self._start = -(2 * _CHUNK)
        self._fa = self._fe = None

    def _chunk(self, k: int) -> None:
        """The fluid's velocities over the samples from k (``Im Σ U e^{i(ωt+p)}``)."""
        self._start = k
        e = np.exp(1j * np.outer(self._w, self.t[k:k + _CHUNK]))                 # (C, K')
        self._fa = (self._ua.T @ e).imag.T.reshape(-1, *self._map.shape[:2])     # (K', S, 2)
        self._fe = (self._ue.T @ e).imag.T                                       # (K', E)

    def force(self, k: int, velocity: NDArray) -> NDArray:
        """Δf (nr,) at sample k for the kept rigid DOFs' velocity (nr,)."""
        if not self._start <= k < self._start + _CHUNK:
            self._chunk(k)
        j = k - self._start
        v = self._fa[j] - self._map @ velocity                                    # (S, 2)
        speed = np.sqrt((v**2).sum(axis=1))
        f = (self._c * speed)[:, None] * v - np.einsum("skl,sl->sk", self._b, v)
        out = np.einsum("ska,sk->a", self._map, f)
        if self._ce.size:
            va = self._fe[j] - self._emap @ velocity
            out += self._emap.T @ ((self._ce * np.abs(va) - self._be) * va)
        return out
