r"""First-order state space through the Cholesky factor (Eqs. 2.39–2.45).

.. math::
   \mathcal M \dot x^* + \mathcal K x^* = X_e^* + X_c^*, \quad
   \mathcal M = \begin{bmatrix} M^*+M_a^* & 0\\ 0 & I\end{bmatrix},\quad
   \mathcal K = \begin{bmatrix} C^* & K^*\\ -I & 0\end{bmatrix},\quad
   x^* = \begin{bmatrix}\dot u^*\\ u^*\end{bmatrix}           \qquad (2.39)-(2.40)

:math:`\mathcal M = LL^T` (Eq. 2.41), ``x = Lᵀx*`` (Eq. 2.43) and

.. math:: \dot x = A x + P_e + P_c,\quad A = -L^{-1}\mathcal K L^{-T},\quad
          P_e = L^{-1}X_e^*,\quad P_c = L^{-1}X_c^*           \qquad (2.44)-(2.45)

The state ``x*`` holds all velocities first, then all displacements; ``L`` is block
diagonal ``diag(chol(M* + M_a*), I)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..errors import ModelError
from .eom import EquationsOfMotion


@dataclass(frozen=True)
class FirstOrderModel:
    """Eq. (2.44) for one segment: the first-order model through the Cholesky factor (not a
    general LTI system: the exported ones are python-control `StateSpace` objects, :mod:`semisub.export`).

    Attributes
    ----------
    a : (2N, 2N)
        A of Eq. (2.45a).
    cholesky : (2N, 2N)
        L of Eq. (2.41), lower triangular.
    big_mass, big_stiffness : (2N, 2N)
        :math:`\\mathcal M`, :math:`\\mathcal K` of Eq. (2.40).
    state_names : tuple
        ``("d/dt surge", …, "surge", …)`` for x*.
    eom : EquationsOfMotion
    """

    a: NDArray[np.float64]
    cholesky: NDArray[np.float64]
    big_mass: NDArray[np.float64]
    big_stiffness: NDArray[np.float64]
    state_names: tuple[str, ...]
    eom: EquationsOfMotion

    @property
    def omega(self) -> float:
        """Centre frequency Ω_i at which the model was built [rad/s]."""
        return self.eom.omega

    def to_physical(self, x: NDArray) -> NDArray:
        """x* = L⁻ᵀ x (Eq. 2.43 inverted); works on (2N,) or (2N, T)."""
        return linalg.solve_triangular(self.cholesky, x, trans="T", lower=True)

    def force_input(self) -> NDArray:
        """``L⁻¹[I; 0]`` (2N × N): the state derivative per unit physical force on each DOF (Eq. 2.45b)."""
        n = self.eom.n_dof
        return linalg.solve_triangular(self.cholesky, np.vstack([np.eye(n), np.zeros((n, n))]), lower=True)


def state_space(eom: EquationsOfMotion) -> FirstOrderModel:
    """Build A = −L⁻¹𝒦L⁻ᵀ from Eq. (2.37) (Eqs. 2.39–2.45).

    Raises
    ------
    ModelError
        If ``M* + M_a*`` is not positive definite (Cholesky fails), naming its smallest
        eigenvalue.
    """
    n = eom.n_dof
    m = eom.mass
    try:
        l11 = linalg.cholesky(m, lower=True)
    except linalg.LinAlgError:
        ev = linalg.eigvalsh(m)
        raise ModelError(
            f"mass matrix M* + M_a* is not positive definite (smallest eigenvalue "
            f"{ev[0]:.4g}): check the platform mass and inertias and the added mass"
        ) from None
    big_m = np.zeros((2 * n, 2 * n))
    big_m[:n, :n] = m
    big_m[n:, n:] = np.eye(n)
    big_k = np.zeros((2 * n, 2 * n))
    big_k[:n, :n] = eom.damping
    big_k[:n, n:] = eom.stiffness
    big_k[n:, :n] = -np.eye(n)
    chol = np.zeros((2 * n, 2 * n))
    chol[:n, :n] = l11
    chol[n:, n:] = np.eye(n)
    linv_k = linalg.solve_triangular(chol, big_k, lower=True)
    a = -linalg.solve_triangular(chol, linv_k.T, lower=True).T
    names = tuple(f"d/dt {d}" for d in eom.dof_names) + tuple(eom.dof_names)
    return FirstOrderModel(a=a, cholesky=chol, big_mass=big_m, big_stiffness=big_k,
                      state_names=names, eom=eom)
