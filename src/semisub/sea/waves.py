r"""Wave elevation synthesis, Eq. (3.1).

.. math:: H_w(t) = \sum_{i=1}^{N} h_i \sin(\omega_i t + \phi_i)

with phases φ_i uniform on [0, 2π) from an explicit, seeded :class:`numpy.random.Generator`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def random_phases(count: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """``count`` phases uniform on [0, 2π) [rad] drawn from ``rng``."""
    return rng.uniform(0.0, 2.0 * np.pi, size=int(count))


def wave_elevation(
    t: ArrayLike,
    frequencies: ArrayLike,
    amplitudes: ArrayLike,
    phases: ArrayLike,
) -> NDArray[np.float64]:
    """Eq. (3.1): elevation [m] at times ``t`` [s] for components ω_i [rad/s], h_i [m], φ_i [rad].

    Computed in chunks of time so that memory stays ``O(len(t) + N)``-ish for long records.

    Parameters
    ----------
    t : (K,) [s]
    frequencies, amplitudes, phases : (N,)
        ω_i [rad/s], h_i [m], φ_i [rad].

    Returns
    -------
    (K,) [m]
    """
    tt = np.asarray(t, dtype=float)
    w = np.asarray(frequencies, dtype=float)[:, None]
    h = np.asarray(amplitudes, dtype=float)[:, None]
    p = np.asarray(phases, dtype=float)[:, None]
    out = np.empty(tt.size)
    flat = tt.ravel()
    step = max(1, 2_000_000 // max(1, w.shape[0]))
    for s in range(0, flat.size, step):
        out[s : s + step] = (h * np.sin(w * flat[None, s : s + step] + p)).sum(axis=0)
    return out.reshape(tt.shape)
