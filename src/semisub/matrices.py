"""Checks of a physical matrix whose DOFs carry different units (N/m, N, N·m/rad): each entry is
judged on its own two DOFs' scale, never against the largest entry of the matrix.

* Symmetry: ``|K_ij − K_ji|`` against ``√(|K_ii K_jj|)`` (or the pair's own larger entry where a
  diagonal is zero): a 10 % asymmetry of a surge–pitch pair is 1e-4 of pitch's diagonal in another
  unit, and would pass a check against the largest entry.
* Definiteness: the eigenvalues of ``D^{-1/2} K D^{-1/2}`` (``D`` its diagonal), a congruence, so
  the same signature as K in any units; a DOF with a zero diagonal needs a zero row and column.

numpy only: the configuration imports it to refuse a file quickly.
"""

from __future__ import annotations

import numpy as np


def pair_asymmetry(a) -> tuple[float, int, int]:
    """The largest ``|a_ij − a_ji| / √(|a_ii a_jj|)`` (the pair's own larger entry where that is zero)
    and where it lies: ``(relative asymmetry, i, j)``."""
    a = np.asarray(a, float)
    d = np.sqrt(np.abs(np.diag(a)))
    own = np.maximum(np.outer(d, d), np.maximum(np.abs(a), np.abs(a.T)))
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(own > 0, np.abs(a - a.T) / own, 0.0)
    i, j = np.unravel_index(int(np.argmax(rel)), rel.shape)
    return float(rel[i, j]), int(i), int(j)


def indefinite_direction(a, tol: float = 1e-9) -> tuple[str, int, float] | None:
    """Why the symmetric part of ``a`` is not positive semi-definite, or None when it is:
    ``("diagonal", k, a_kk)`` for a negative diagonal, ``("coupled", k, j)`` for a zero diagonal
    whose row is not zero, or ``("eigenvalue", k, λ)``: the scaled matrix's negative eigenvalue
    (below −``tol``) and the DOF its eigenvector moves most."""
    s = 0.5 * (np.asarray(a, float) + np.asarray(a, float).T)
    diag = np.diag(s)
    neg = np.flatnonzero(diag < 0)
    if neg.size:
        return "diagonal", int(neg[0]), float(diag[neg[0]])
    for k in np.flatnonzero(diag == 0):
        j = np.flatnonzero(s[k] != 0)
        if j.size:
            return "coupled", int(k), int(j[0])
    live = np.flatnonzero(diag > 0)
    if not live.size:
        return None
    d = np.sqrt(diag[live])
    lam, vec = np.linalg.eigh(s[np.ix_(live, live)] / np.outer(d, d))
    if lam[0] < -tol:
        return "eigenvalue", int(live[int(np.argmax(np.abs(vec[:, 0])))]), float(lam[0])
    return None
