r"""Equations of motion of the platform with its flexible superstructure (Eqs. 2.13–2.38).

.. math:: [M^* + M_a^*]\,\ddot u^* + C^*\dot u^* + K^* u^* = F_e^* + F_c^*   \qquad (2.37)

with ``u* = [S; q]`` (Eq. 2.34a), S the kept rigid DOFs and q the beam DOFs.  The coupled
mass matrix follows from the kinetic energy of Eq. (2.13):

.. math:: M^* = \begin{bmatrix} M_R & \Phi \\ \Phi^T & \bar\phi \end{bmatrix}, \qquad
          \Phi_{\rm surge} = \phi^T,\ \Phi_{\rm pitch} = \tilde\phi^T

where ``M_R = diag(m, m, m, I_xx, I_yy, I_zz)`` restricted to the kept DOFs (``B = 0`` about the
centre of mass).  Eq. (2.34b) as printed has the signs of Eq. (2.32b) (multiplied through by
−1) and is not symmetric; the symmetric form is the one the kinetic energy gives and the one
Eq. (2.41) needs.  Added mass, damping and hydrostatic stiffness act on the rigid DOFs only
(Eq. 2.38); the beam has no structural damping in the text (``superstructure.damping_ratio``
adds it).  Beyond the text: the mooring, the weights of platform and superstructure, and the
superstructure's geometric stiffness (:func:`restoring_matrix`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..conventions import RIGID_DOFS
from ..errors import ModelError
from ..hydro.coefficients import Hydrodynamics
from ..structure.beam import BeamModel
from ..structure.platform import Platform


SYMMETRY_TOLERANCE = 1e-2
"""Largest relative asymmetry of tabulated added mass or damping accepted (both are then
symmetrised): BEM results obey reciprocity only to their discretisation (~1e-3 on coarse
meshes)."""


@dataclass(frozen=True)
class EquationsOfMotion:
    """Second-order matrices of Eq. (2.37) at one frequency.

    Attributes
    ----------
    mass, damping, stiffness : (N, N) arrays
        ``M* + M_a*``, ``C*``, ``K*`` over ``dof_names``.
    structural_mass : (N, N)
        M* alone (without added mass).
    excitation : (N,) complex
        Wave excitation per unit wave amplitude on each DOF [N/m, N·m/m] (zero on the beam).
    dof_names : tuple of str
        Kept rigid DOFs then ``q1 … q2n``.
    n_rigid : int
        Number of kept rigid DOFs.
    omega : float
        Frequency at which the hydrodynamics were evaluated [rad/s].
    """

    mass: NDArray[np.float64]
    damping: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    structural_mass: NDArray[np.float64]
    excitation: NDArray[np.complex128]
    dof_names: tuple[str, ...]
    n_rigid: int
    omega: float

    @property
    def n_dof(self) -> int:
        """N, the number of DOFs."""
        return len(self.dof_names)


def coupled_mass_matrix(platform: Platform, beam: BeamModel) -> NDArray[np.float64]:
    """M* of Eq. (2.34b) over the kept rigid DOFs and the beam DOFs (symmetric form).

    The rigid block is the platform's about O (plus the superstructure's own rigid-body matrix
    when the platform's mass properties leave it out); the coupling Φ is the beam's
    (``BeamModel.coupling``: φ on surge, φ̃ on pitch, and the tip body's rows).
    """
    rigid = platform.rigid_mass_matrix()
    if not platform.includes_superstructure:
        rigid = rigid + beam.rigid_mass
    return _coupled(platform.indices, rigid, beam.coupling, beam.mass)


def _coupled(idx: list[int], rigid: NDArray, coupling: NDArray, beam_block: NDArray) -> NDArray[np.float64]:
    """``[[rigid (kept DOFs), coupling], [couplingᵀ, beam]]`` (symmetric coupling)."""
    nr, nq = len(idx), beam_block.shape[0]
    out = np.zeros((nr + nq, nr + nq))
    out[:nr, :nr] = rigid[np.ix_(idx, idx)]
    out[nr:, nr:] = beam_block
    out[:nr, nr:] = coupling[idx]
    out[nr:, :nr] = coupling[idx].T
    return out


def restoring_matrix(platform: Platform, beam: BeamModel, hydrostatic: NDArray) -> NDArray[np.float64]:
    """K* of Eq. (2.37): the hydrostatic stiffness K_R (Eq. 2.17b) with the mooring and the weights
    of platform and superstructure on the rigid block, the beam's K_F, and the stiffness between
    them of the deflected superstructure's weight (``docs/theory.md``, beyond the text).

    Parameters
    ----------
    platform : Platform
        the rigid platform: its mass, centre of mass, mooring and kept DOFs.
    beam : BeamModel
        the superstructure: its stiffness and the weights along it.
    hydrostatic : (6, 6)
        the hydrodynamic source's hydrostatic stiffness about O.
    """
    rigid = np.asarray(hydrostatic, float) + platform.mooring() + platform.weight_stiffness()
    if not platform.includes_superstructure:
        rigid = rigid + platform.gravity * beam.rigid_gravity
    return _coupled(platform.indices, rigid, beam.gravity_coupling, beam.stiffness)


MAGNITUDE_BOUND = 1e4
"""Largest added-mass entry allowed, relative to the largest entry of the platform's mass matrix."""


def _check_matrix(name: str, mat: NDArray, names: tuple[str, ...], w: float, *, semi_definite: bool = False,
                  bound: float | None = None, bound_what: str = "", hint: str = "") -> None:
    """The same rules for every hydrodynamic matrix: symmetric (reciprocity; Eq. 2.41 needs it),
    positive semi-definite where it must not be an energy source, and of a plausible size; the
    refusal names the worst entry, and ``hint`` what in the data's source can cause it.

    Judged against the largest entry, unlike the configuration's platform matrices
    (:mod:`semisub.matrices`, pair by pair): a panel method's coefficients carry a discretisation
    error of that size in every entry (a near-zero heave damping of −940 N·s/m beside 1e9 in pitch,
    a 2.6 % surge–pitch asymmetry of a 10 m mesh), which the open-loop stability check weighs."""
    top = max(float(np.max(np.abs(mat))), 1e-300)
    diff = np.abs(mat - mat.T)
    i, j = np.unravel_index(int(np.argmax(diff)), diff.shape)
    if diff[i, j] / top > SYMMETRY_TOLERANCE:
        raise ModelError(
            f"hydrodynamics.{name} at ω = {w:.6g} rad/s is not symmetric: entry ({names[i]}, {names[j]}) = "
            f"{mat[i, j]:.6g} against ({names[j]}, {names[i]}) = {mat[j, i]:.6g} (relative asymmetry "
            f"{diff[i, j] / top:.3g} > {SYMMETRY_TOLERANCE:g}); reciprocity and Eq. (2.41) need it symmetric "
            "(data from a file: hydrodynamics.symmetric_part = true takes its symmetric part)" + hint
        )
    if semi_definite:
        ev, vec = np.linalg.eigh(0.5 * (mat + mat.T))
        if ev[0] < -SYMMETRY_TOLERANCE * top:
            k = int(np.argmax(np.abs(vec[:, 0])))
            raise ModelError(
                f"hydrodynamics.{name} at ω = {w:.6g} rad/s is not positive semi-definite: eigenvalue "
                f"{ev[0]:.6g}, mostly {names[k]} (diagonal {mat[k, k]:.6g}); a negative damping feeds energy "
                "into the platform (an unstable open loop)" + hint
            )
    if bound is not None and top > bound:
        i, j = np.unravel_index(int(np.argmax(np.abs(mat))), mat.shape)
        raise ModelError(
            f"hydrodynamics.{name} at ω = {w:.6g} rad/s has entry ({names[i]}, {names[j]}) = {mat[i, j]:.6g}, "
            f"more than {MAGNITUDE_BOUND:g} × {bound_what}: check the data's units"
        )


BEM_HINT = ("; from Capytaine's BEM this is the panel method's error, not the hull's: a coarse mesh "
            "(hydrodynamics.bem_panel_size) or a frequency grid interpolated across a sharp feature "
            "(hydrodynamics.bem_frequencies): refine them")
"""What a refusal of BEM data adds: the cause is the discretisation."""


def equations_of_motion(
    platform: Platform, beam: BeamModel, hydro: Hydrodynamics, omega: float
) -> EquationsOfMotion:
    """Assemble Eq. (2.37) with the hydrodynamics evaluated at ω [rad/s] (Eq. 3.16).

    Parameters
    ----------
    platform : Platform
        rigid mass properties and kept DOFs.
    beam : BeamModel
        the finite-element superstructure (Section 5.2).
    hydro : Hydrodynamics
        added mass, damping, stiffness and excitation.
    omega : float [rad/s]
        the segment's centre frequency Ω_i.

    Returns
    -------
    EquationsOfMotion

    Raises
    ------
    HydrodynamicsError
        ω outside the data, DOFs the data do not cover, or non-finite coefficients.
    ModelError
        Non-symmetric added mass (Eq. 2.41 needs M symmetric).
    """
    hydro.available(platform.dofs)
    w = hydro.check_frequency(omega)
    idx = platform.indices
    nr = len(idx)
    ms = coupled_mass_matrix(platform, beam)
    n = ms.shape[0]
    sel = np.ix_(idx, idx)
    ma = np.asarray(hydro.added_mass(w))[sel]
    ca = np.asarray(hydro.radiation_damping(w))[sel]
    kr = np.asarray(hydro.hydrostatic_stiffness)[sel]
    xe = np.asarray(hydro.excitation(w))[idx]
    for name, arr in (("added_mass", ma), ("radiation_damping", ca),
                      ("hydrostatic_stiffness", kr), ("excitation_force", xe)):
        if not np.all(np.isfinite(arr)):
            from ..errors import HydrodynamicsError

            raise HydrodynamicsError(
                f"hydrodynamics.{name} at ω = {w:.6g} rad/s contains NaN/inf: all "
                "coefficients must be finite"
            )
    names = tuple(platform.dofs)
    scale = float(np.max(np.abs(ms[:nr, :nr])))
    hint = BEM_HINT if getattr(hydro, "source", None) == "bem" else ""
    _check_matrix("added_mass", ma, names, w, bound=MAGNITUDE_BOUND * scale, bound_what="the platform's own mass matrix",
                  hint=hint)
    _check_matrix("radiation_damping", ca, names, w, semi_definite=True, hint=hint)
    _check_matrix("hydrostatic_stiffness", kr, names, w, semi_definite=False, hint=hint)
    ca = 0.5 * (ca + ca.T)
    mass = ms.copy()
    mass[:nr, :nr] += 0.5 * (ma + ma.T)
    damping = np.zeros((n, n))
    damping[:nr, :nr] = ca
    if hydro.viscous_damping is not None:  # the members' linearised drag (hydro/morison.py, beyond the text)
        damping[:nr, :nr] += np.asarray(hydro.viscous_damping, float)[sel]
    if beam.damping is not None:
        damping[nr:, nr:] = beam.damping  # structural damping of the clamped beam (beyond the text)
    damping += external_damping(platform, beam)  # a rotor's aerodynamic damping (semisub.sea.wind)
    full_kr = np.zeros((6, 6))
    full_kr[sel] = kr
    stiffness = restoring_matrix(platform, beam, full_kr)
    excitation = np.zeros(n, dtype=complex)
    excitation[:nr] = xe
    return EquationsOfMotion(
        mass=mass,
        damping=damping,
        stiffness=stiffness,
        structural_mass=ms,
        excitation=excitation,
        dof_names=tuple(platform.dofs) + beam.dof_names,
        n_rigid=nr,
        omega=w,
    )


__all__ = ["EquationsOfMotion", "coupled_mass_matrix", "equations_of_motion", "RIGID_DOFS"]


def external_damping(platform: Platform, beam: BeamModel) -> NDArray[np.float64]:
    """The damping from outside the hydrodynamics and the structure over the model's DOFs (kept
    rigid DOFs, then the superstructure's): the superstructure's ``external_damping`` (a rotor's
    aerodynamic damping) and the platform's added linear damping (``platform.added_damping``,
    HydroDyn's AddBLin); zeros without."""
    n = len(platform.indices) + len(beam.dof_names)
    out = np.zeros((n, n))
    nr = len(platform.indices)
    out[:nr, :nr] = platform.damping()[np.ix_(platform.indices, platform.indices)]
    if beam.external_damping is None:
        return out
    sel = list(platform.indices) + [6 + j for j in range(len(beam.dof_names))]
    return out + np.asarray(beam.external_damping, float)[np.ix_(sel, sel)]


def unmoored_dofs(stiffness: NDArray, n_rigid: int) -> list[int]:
    """The rigid DOFs nothing restores: a zero stiffness column (no force from any displacement
    of the DOF), as the Chapter 5 platform's surge."""
    return [j for j in range(n_rigid) if not np.any(np.asarray(stiffness)[:, j])]
