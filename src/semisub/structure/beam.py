r"""Hermite-cubic Euler–Bernoulli beam elements for the flexible superstructure (Section 5.2).

The superstructure is a vertical cantilever of length L, clamped at its base to the platform
at height ``z_E`` (``superstructure.mount_height``) above the centre of mass O, bending in the
x–z plane.  It is divided into n equal elements of length ``h = L/n``.  Nodes are numbered from
the tip down (node 1 is the tip, node n+1 the clamped base), as in Eq. (5.16a); beam DOF
``q_{2j-1}`` is the x-translation of node j and ``q_{2j}`` its rotation ``du/dz``.

Element matrices, with the local DOFs ``[u_a, θ_a, u_b, θ_b]`` of the lower (a) and upper (b)
node and ``t = s/h`` the local coordinate from a:

* shape functions (Eq. 5.4, re-parametrised from the tip-down ζ of Eq. 5.4f):
  ``N = [1 − 3t² + 2t³, h(t − 2t² + t³), 3t² − 2t³, h(−t² + t³)]``;
* consistent mass ``φ̄_i = ρ ∫ NᵀN ds`` (Eq. 5.12 with the errata's two corrections: entry
  (3,3) is 13/35 ρh, entry (4,2) −ρh³/140);
* stiffness ``K_i = EI ∫ N''ᵀN'' ds`` (Eq. 5.17);
* translation coupling ``φ_i = ρ ∫ N ds = ρ[h/2, h²/12, h/2, −h²/12]`` (Eq. 5.8);
* rotation coupling, the first moment about O, ``φ̃_i = ρ ∫ (z_a + s) N ds`` (Eqs. 5.13–5.15),
  ``= z_a φ_i + ρ[3h²/20, h³/30, 7h²/20, −h³/20]``.

The printed Eqs. (5.15)–(5.16c) do not follow from Eq. (5.14) (e.g. the tip entry should be
``h(23 + 37h/20)`` for ``z_E = 46`` m, not ``h(23 + 33h/20)``); we integrate Eq. (5.14) instead
(``docs/theory.md``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import ModelError


MassMatrixForm = str
"""``"consistent"`` (Eq. 5.12 corrected) or ``"dissertation"`` (entry (4,2) as printed)."""


def element_mass(rho: float, h: float, form: MassMatrixForm = "consistent") -> NDArray[np.float64]:
    """Consistent mass matrix φ̄_i of one element, Eq. (5.12) [kg, kg·m, kg·m²].

    ``form = "consistent"`` is Eq. (5.12) with the errata's corrections (the standard
    Hermite-cubic consistent mass).  ``form = "dissertation"`` keeps entry (4,2) = (2,4) as
    printed, ``−ρh²/140`` instead of ``−ρh³/140``: dimensionally wrong, but it reproduces
    Table 5.2's higher beam eigenvalues (77.8 … 448.5 rad/s) to within ~9 % where the correct
    matrix is up to 45 % off, so the dissertation's program most likely carried this typo
    (``docs/validation.md``).  Entry (3,3)'s printed 3/5 is an extraction error either way.

    Parameters
    ----------
    rho : float [kg/m]; h : float [m]
    form : {"consistent", "dissertation"}

    Returns
    -------
    (4, 4)
    """
    if form not in ("consistent", "dissertation"):
        raise ModelError(
            f"mass_matrix = {form!r} is not allowed: use 'consistent' or 'dissertation'"
        )
    m = _consistent_mass(rho, h)
    if form == "dissertation":
        m[3, 1] = m[1, 3] = -rho * h**2 / 140.0
    return m


def _consistent_mass(rho: float, h: float) -> NDArray[np.float64]:
    return rho * h / 420.0 * np.array(
        [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h**2, 13.0 * h, -3.0 * h**2],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h**2, -22.0 * h, 4.0 * h**2],
        ]
    )


def element_stiffness(ei: float, h: float) -> NDArray[np.float64]:
    """Bending stiffness matrix K_i of one element, Eq. (5.17) [N/m, N, N·m]."""
    return ei / h**3 * np.array(
        [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h**2, -6.0 * h, 2.0 * h**2],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h**2, -6.0 * h, 4.0 * h**2],
        ]
    )


def element_translation_coupling(rho: float, h: float) -> NDArray[np.float64]:
    """φ_i = ρ ∫ N ds, Eq. (5.8) [kg, kg·m]."""
    return rho * np.array([h / 2.0, h**2 / 12.0, h / 2.0, -(h**2) / 12.0])


def element_rotation_coupling(rho: float, h: float, z_lower: float) -> NDArray[np.float64]:
    """φ̃_i = ρ ∫ (z_a + s) N ds about O, Eqs. (5.13)–(5.14) [kg·m, kg·m²].

    ``z_lower`` is the height of the element's lower node above O [m].

    Parameters
    ----------
    rho : float [kg/m]; h : float [m]; z_lower : float [m]

    Returns
    -------
    (4,)
    """
    moment = rho * np.array([3.0 * h**2 / 20.0, h**3 / 30.0, 7.0 * h**2 / 20.0, -(h**3) / 20.0])
    return z_lower * element_translation_coupling(rho, h) + moment


@dataclass(frozen=True)
class BeamModel:
    """Assembled beam matrices with the clamped base removed.

    Attributes
    ----------
    mass : (2n, 2n)  φ̄, assembled consistent mass.
    stiffness : (2n, 2n)  K_F, assembled stiffness.
    translation_coupling : (2n,)  φ, Eq. (5.16a).
    rotation_coupling : (2n,)  φ̃, Eq. (5.16c).
    dof_names : tuple  ``("q1", …, "q2n")``.
    node_heights : (n,)  height of nodes 1..n above the beam base [m] (tip first).
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    translation_coupling: NDArray[np.float64]
    rotation_coupling: NDArray[np.float64]
    dof_names: tuple[str, ...]
    node_heights: NDArray[np.float64]
    length: float
    bending_stiffness: float
    mass_per_length: float
    mount_height: float
    damping: NDArray[np.float64] | None = None
    """C_F, structural damping of the base-clamped beam (2n × 2n); None: undamped (Chapter 5)."""

    @property
    def total_mass(self) -> float:
        """ρL [kg]."""
        return self.mass_per_length * self.length


def assemble_beam(
    elements: int,
    length: float,
    bending_stiffness: float,
    mass_per_length: float,
    mount_height: float,
    mass_matrix: MassMatrixForm = "consistent",
    damping_ratio: float = 0.0,
    damping_model: str = "modal",
) -> BeamModel:
    """Assemble n Hermite-cubic elements of a base-clamped cantilever (Section 5.2).

    Parameters
    ----------
    elements : int
        n ≥ 1.
    length : float
        L [m].
    bending_stiffness : float
        EI [N·m²].
    mass_per_length : float
        ρ [kg/m].
    mount_height : float
        z_E, height of the beam base above the centre of mass O [m].
    mass_matrix : {"consistent", "dissertation"}
        Element mass form, see :func:`element_mass`.
    damping_ratio : float
        ζ of the base-clamped beam's structural damping, in [0, 1) (beyond the text: 0 in
        Chapter 5, so Table 5.2 is unchanged); see :func:`structural_damping`.
    damping_model : {"modal", "rayleigh"}
    """
    if isinstance(elements, bool) or int(elements) != elements or elements < 1:
        raise ModelError(
            f"elements = {elements!r} is not allowed: must be an integer >= 1"
        )
    for key, val in (
        ("length", length),
        ("bending_stiffness (E·I)", bending_stiffness),
        ("mass_per_length", mass_per_length),
    ):
        if not np.isfinite(val) or val <= 0:
            raise ModelError(f"{key} = {val!r} is not allowed: must be a finite number > 0")
    if not np.isfinite(mount_height):
        raise ModelError(f"mount_height = {mount_height!r} must be finite")
    n = int(elements)
    h = length / n
    ndof = 2 * n
    full = 2 * (n + 1)  # including the base node, removed at the end
    mass = np.zeros((full, full))
    stiff = np.zeros((full, full))
    phi = np.zeros(full)
    phit = np.zeros(full)
    me = element_mass(mass_per_length, h, mass_matrix)
    ke = element_stiffness(bending_stiffness, h)
    pe = element_translation_coupling(mass_per_length, h)
    for e in range(1, n + 1):  # element e joins node e (upper) and node e+1 (lower)
        upper, lower = e, e + 1
        idx = [2 * (lower - 1), 2 * (lower - 1) + 1, 2 * (upper - 1), 2 * (upper - 1) + 1]
        z_lower = mount_height + (n - e) * h
        mass[np.ix_(idx, idx)] += me
        stiff[np.ix_(idx, idx)] += ke
        phi[idx] += pe
        phit[idx] += element_rotation_coupling(mass_per_length, h, z_lower)
    keep = slice(0, ndof)  # drop the clamped base node (the last two DOFs)
    m_f, k_f = mass[keep, keep], stiff[keep, keep]
    return BeamModel(
        mass=m_f,
        stiffness=k_f,
        translation_coupling=phi[keep],
        rotation_coupling=phit[keep],
        dof_names=tuple(f"q{k}" for k in range(1, ndof + 1)),
        node_heights=np.array([(n - j + 1) * h for j in range(1, n + 1)]),
        length=float(length),
        bending_stiffness=float(bending_stiffness),
        mass_per_length=float(mass_per_length),
        mount_height=float(mount_height),
        damping=structural_damping(m_f, k_f, damping_ratio, damping_model) if damping_ratio else None,
    )


def structural_damping(mass: NDArray, stiffness: NDArray, damping_ratio: float,
                       model: str = "modal") -> NDArray[np.float64]:
    """Structural damping matrix C_F of the base-clamped beam for a damping ratio ζ.

    ``"modal"``: every mode of ``K φ = ω² M φ`` (mass-normalised, ``ΦᵀMΦ = I``) gets ζ,
    ``C = M Φ diag(2ζω) Φᵀ M`` (e.g. Chopra, *Dynamics of Structures*, §11.4).
    ``"rayleigh"``: ``C = αM + βK`` with ζ at the first two modes, ``α = 2ζω₁ω₂/(ω₁+ω₂)``,
    ``β = 2ζ/(ω₁+ω₂)`` (the other modes get ``(α/ω + βω)/2``).

    Parameters
    ----------
    mass, stiffness : (2n, 2n)  φ̄ and K_F of the clamped beam.
    damping_ratio : float  in [0, 1).
    model : {"modal", "rayleigh"}

    Returns
    -------
    (2n, 2n)  symmetric positive semi-definite.
    """
    from scipy import linalg

    z = float(damping_ratio)
    if not np.isfinite(z) or not 0.0 <= z < 1.0:
        raise ModelError(f"damping_ratio = {damping_ratio!r} is not allowed: must be within [0, 1)")
    if model not in ("modal", "rayleigh"):
        raise ModelError(f"damping_model = {model!r} is not allowed: use modal or rayleigh")
    w2, phi = linalg.eigh(stiffness, mass)
    w = np.sqrt(np.maximum(w2, 0.0))
    if model == "modal":
        mp = mass @ phi
        return mp @ np.diag(2.0 * z * w) @ mp.T
    w1, w2_ = (w[0], w[1]) if w.size > 1 else (w[0], w[0])
    alpha, beta = 2.0 * z * w1 * w2_ / (w1 + w2_), 2.0 * z / (w1 + w2_)
    return alpha * mass + beta * stiffness


CANTILEVER_BETA_L = (1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349, 14.1371683910)
"""Roots of ``1 + cos βL cosh βL = 0`` (clamped–free Euler–Bernoulli beam)."""


def cantilever_frequencies(
    count: int, length: float, bending_stiffness: float, mass_per_length: float
) -> NDArray[np.float64]:
    r"""Exact Euler–Bernoulli clamped–free natural frequencies [rad/s].

    .. math:: \omega_k = (\beta_k L)^2 \sqrt{EI/(\rho L^4)}

    with ``β_k L`` the roots of ``1 + cos βL cosh βL = 0`` (asymptotically ``(2k−1)π/2``).

    Parameters
    ----------
    count : int
    length : float [m]; bending_stiffness : float [N·m²]; mass_per_length : float [kg/m]

    Returns
    -------
    (count,) [rad/s]
    """
    roots = list(CANTILEVER_BETA_L) + [(2 * k - 1) * np.pi / 2 for k in range(6, count + 1)]
    bl = np.array(roots[:count])
    return bl**2 * np.sqrt(bending_stiffness / (mass_per_length * length**4))
