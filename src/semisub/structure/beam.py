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

from ..conventions import mesh_stations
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
    rho : float [kg/m]
    h : float [m]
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
    rho : float [kg/m]
    h : float [m]
    z_lower : float [m]

    Returns
    -------
    (4,)
    """
    moment = rho * np.array([3.0 * h**2 / 20.0, h**3 / 30.0, 7.0 * h**2 / 20.0, -(h**3) / 20.0])
    return z_lower * element_translation_coupling(rho, h) + moment


@dataclass(frozen=True)
class TipBody:
    """A rigid body on the tower top (a rotor–nacelle assembly), beyond the text.

    Attributes
    ----------
    mass : float [kg]
    offset : (dx, dz) [m]
        its centre of mass from the tower top (x fore-aft, z up).
    inertia : (Ixx, Iyy, Izz) [kg·m²]
        about its own centre of mass; the fore-aft bending sees Iyy.
    """

    mass: float
    offset: tuple[float, float] = (0.0, 0.0)
    inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not np.isfinite(self.mass) or self.mass < 0:
            raise ModelError(f"tip_mass = {self.mass!r} is not allowed: must be a finite number >= 0")
        if any(not np.isfinite(v) for v in self.offset):
            raise ModelError(f"tip_offset = {list(self.offset)!r} is not allowed: must be finite [dx, dz] in m")
        if any(not np.isfinite(v) or v < 0 for v in self.inertia):
            raise ModelError(f"tip_inertia = {list(self.inertia)!r} is not allowed: three finite values >= 0 "
                             "(Ixx, Iyy, Izz about its centre of mass, kg·m²)")


@dataclass(frozen=True)
class MassDamper:
    """A mass on a spring and dashpot riding on the superstructure fore-aft (x), beyond the text:
    a tuned mass damper (TMD), or with a control force between mass and structure an active or
    hybrid mass damper (issue 24).

    Its DOF is the stroke ``s``, the mass's x-displacement relative to the structure at its
    height, so the mass moves by ``x_O + z ψ + u(z) + s`` (u the beam's deflection there, by the
    element's Hermite shape functions): kinetic energy ``½ m (ẋ_O + z ψ̇ + u̇(z) + ṡ)²`` (and the
    platform's heave), potential ``½ k s²``, dissipation ``½ c ṡ²``.  A control force F between
    mass and structure does the work ``F δs``: it is the generalised force on ``s`` alone.

    Attributes
    ----------
    mass : float [kg]
    height : float [m] above the superstructure's base (0 … length);
    stiffness : float [N/m]
    damping : float [N·s/m]
    stroke_limit : float or None [m];
    name : str
        the DOF's name (``d1``, ``d2``, …)
    force_limit : float or None [N]
        the active
    force's limit.
    """

    mass: float
    height: float
    stiffness: float
    damping: float = 0.0
    stroke_limit: float | None = None
    name: str = "d1"
    force_limit: float | None = None

    def __post_init__(self) -> None:
        for key, v, ok, rule in (("mass", self.mass, self.mass > 0, "> 0 kg"),
                                 ("stiffness", self.stiffness, self.stiffness > 0, "> 0 N/m"),
                                 ("damping", self.damping, self.damping >= 0, ">= 0 N·s/m")):
            if not np.isfinite(v) or not ok:
                raise ModelError(f"mass damper {self.name}: {key} = {v!r} is not allowed: must be finite and {rule}")

    @property
    def frequency(self) -> float:
        """Its own natural frequency on a fixed base, √(k/m) [rad/s]."""
        return float(np.sqrt(self.stiffness / self.mass))


@dataclass(frozen=True)
class BeamModel:
    """Assembled beam matrices with the clamped base removed.

    Attributes
    ----------
    mass : (2n, 2n)
        φ̄, assembled consistent mass (with the tip body's elastic block).
    stiffness : (2n, 2n)
        K_F, assembled bending stiffness (plus the geometric stiffness of the
        axial load when gravity is on).
    translation_coupling : (2n,)
        φ, Eq. (5.16a) (row surge of ``coupling``).
    rotation_coupling : (2n,)
        φ̃, Eq. (5.16c) (row pitch of ``coupling``).
    dof_names : tuple
        ``("q1", …, "q2n")``.
    node_heights : (n,)
        height of nodes 1..n above the beam base [m] (tip first).
    coupling : (6, 2n)
        the mass coupling of every rigid DOF with the beam DOFs (Eq. 2.34b's Φ).
    rigid_mass : (6, 6)
        the superstructure's own rigid-body mass matrix about O (added to the
        platform's when ``[platform]`` describes the platform alone).
    rigid_gravity : (6, 6)
        the restoring terms of the superstructure's weight about O, per unit g
        (``structure.rigid.gravity_stiffness`` with g = 1).
    gravity_coupling : (6, 2n)
        the stiffness between rigid DOFs and beam DOFs from the weight
        of the deflected superstructure (zero when gravity is off).
    base_moment : (2n,)
        q ↦ fore-aft bending moment at the clamped base [N·m], positive when
        the beam bends towards +x.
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
    coupling: NDArray[np.float64] | None = None
    rigid_mass: NDArray[np.float64] | None = None
    rigid_gravity: NDArray[np.float64] | None = None
    gravity_coupling: NDArray[np.float64] | None = None
    base_moment: NDArray[np.float64] | None = None
    tip: TipBody | None = None
    gravity: bool = False
    dampers: tuple[MassDamper, ...] = ()
    """Mass dampers, whose strokes are the last DOFs (``d1``, …) after the beam's ``q``."""
    external_damping: NDArray[np.float64] | None = None
    """A damping over the six rigid DOFs and the superstructure's (6 + N_s square) from what acts
    on it (a rotor's aerodynamic damping, :mod:`semisub.sea.wind`); None: none."""

    @property
    def n_beam(self) -> int:
        """The beam's own DOFs (q1 … q2n), before the dampers' strokes."""
        return len(self.dof_names) - len(self.dampers)

    @property
    def total_mass(self) -> float:
        """Mass of the superstructure (beam and tip body) [kg]."""
        return float(self.rigid_mass[0, 0]) if self.rigid_mass is not None else self.mass_per_length * self.length

    @property
    def top_height(self) -> float:
        """Height of the beam top above O [m]."""
        return self.mount_height + self.length


def _check_elements(elements) -> int:
    if isinstance(elements, bool) or int(elements) != elements or elements < 1:
        raise ModelError(
            f"elements = {elements!r} is not allowed: must be an integer >= 1"
        )
    return int(elements)


def assemble_beam(
    elements: int,
    length: float,
    bending_stiffness: float,
    mass_per_length: float,
    mount_height: float,
    mass_matrix: MassMatrixForm = "consistent",
    damping_ratio: float = 0.0,
    damping_model: str = "modal",
    tip: TipBody | None = None,
    gravity: float | None = None,
    dampers: tuple[MassDamper, ...] = (),
) -> BeamModel:
    """Assemble n Hermite-cubic elements of a uniform base-clamped cantilever (Section 5.2).

    The element matrices are the closed forms of Eqs. (5.8), (5.12)–(5.17).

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
        z_E, height of the beam base above the reference point O [m].
    mass_matrix : {"consistent", "dissertation"}
        Element mass form, see :func:`element_mass`.
    damping_ratio : float
        ζ of the base-clamped beam's structural damping, in [0, 1) (beyond the text: 0 in
        Chapter 5, so Table 5.2 is unchanged); see :func:`structural_damping`.
    damping_model : {"modal", "rayleigh"}
    tip : TipBody or None
        a rigid body on the top (beyond the text).
    gravity : float or None [m/s²]
        g for the weight's geometric stiffness (None: off, Chapter 5).
    dampers : tuple of MassDamper
        mass dampers on the beam (beyond the text; their strokes are DOFs).
    """
    n = _check_elements(elements)
    for key, val in (
        ("length", length),
        ("bending_stiffness (E·I)", bending_stiffness),
        ("mass_per_length", mass_per_length),
    ):
        if not np.isfinite(val) or val <= 0:
            raise ModelError(f"{key} = {val!r} is not allowed: must be a finite number > 0")
    h = length / n
    me = element_mass(mass_per_length, h, mass_matrix)
    ke = element_stiffness(bending_stiffness, h)
    pe = element_translation_coupling(mass_per_length, h)

    def element(za: float, zb: float) -> _Element:
        return _Element(me, ke, pe, element_rotation_coupling(mass_per_length, h, mount_height + za),
                        _gauss_points(za, zb, lambda s: (np.full_like(s, bending_stiffness),
                                                         np.full_like(s, mass_per_length))))

    profile = TowerProfile.uniform(length, bending_stiffness, mass_per_length)
    return _assemble(np.linspace(0.0, length, n + 1), element, profile, mount_height, tip, gravity,
                     damping_ratio, damping_model, bending_stiffness, mass_per_length, dampers)


@dataclass(frozen=True)
class TowerProfile:
    """A tower's properties along its height, varying linearly between stations (beyond the text).

    Either a steel tube (outer ``diameter`` and wall ``thickness`` linear between stations, with
    ``youngs_modulus`` and ``density``: ``EI = E π (D⁴ − (D − 2t)⁴)/64``, ``m = ρ π (D − t) t``), or
    ``bending_stiffness`` and ``mass_per_length`` given directly (linear between stations).

    Attributes
    ----------
    z : (k,)
        station heights above the tower base, increasing from 0 [m].
    """

    z: tuple[float, ...]
    bending_stiffness: tuple[float, ...] | None = None
    mass_per_length: tuple[float, ...] | None = None
    diameter: tuple[float, ...] | None = None
    thickness: tuple[float, ...] | None = None
    youngs_modulus: float | None = None
    density: float | None = None

    def __post_init__(self) -> None:
        z = np.asarray(self.z, float)
        if z.ndim != 1 or z.size < 2 or z[0] != 0.0 or np.any(np.diff(z) <= 0) or not np.all(np.isfinite(z)):
            raise ModelError(f"sections z = {list(self.z)!r} is not allowed: at least two stations, "
                             "the first at 0 (the tower base), strictly increasing, in m")
        tube = self.diameter is not None
        pairs = ((("diameter", self.diameter), ("thickness", self.thickness)) if tube else
                 (("bending_stiffness", self.bending_stiffness), ("mass_per_length", self.mass_per_length)))
        for key, vals in pairs:
            if vals is None or len(vals) != z.size or any(not np.isfinite(v) or v <= 0 for v in vals):
                raise ModelError(f"sections {key} = {vals!r} is not allowed: one finite value > 0 per station")
        if tube:
            for d, t in zip(self.diameter, self.thickness):
                if 2 * t > d:
                    raise ModelError(f"sections thickness {t!r} is not allowed with diameter {d!r}: a tube's "
                                     "wall must be at most half its outer diameter")
            for key in ("youngs_modulus", "density"):
                v = getattr(self, key)
                if v is None or not np.isfinite(v) or v <= 0:
                    raise ModelError(f"{key} = {v!r} is not allowed: a tube section table needs it > 0")

    @classmethod
    def uniform(cls, length: float, bending_stiffness: float, mass_per_length: float) -> "TowerProfile":
        return cls((0.0, float(length)), (bending_stiffness,) * 2, (mass_per_length,) * 2)

    @property
    def length(self) -> float:
        return float(self.z[-1])

    def at(self, s: NDArray) -> tuple[NDArray, NDArray]:
        """(EI [N·m²], m [kg/m]) at heights ``s`` above the base."""
        s = np.asarray(s, float)
        z = np.asarray(self.z, float)
        if self.diameter is not None:
            d = np.interp(s, z, self.diameter)
            t = np.interp(s, z, self.thickness)
            ei = self.youngs_modulus * np.pi * (d**4 - (d - 2 * t) ** 4) / 64.0
            return ei, self.density * np.pi * (d - t) * t
        return np.interp(s, z, self.bending_stiffness), np.interp(s, z, self.mass_per_length)

    def mass(self) -> float:
        """∫ m dz [kg] (exact for the quadratic m of a tube with linear D and t)."""
        return float(sum(np.sum(p.w * p.m) for p in (_gauss_points(a, b, self.at)
                                                     for a, b in zip(self.z[:-1], self.z[1:]))))


GAUSS = np.polynomial.legendre.leggauss(6)
"""Six Gauss–Legendre points: exact for the tube's polynomial integrands (degree ≤ 11)."""


@dataclass(frozen=True)
class _Points:
    s: NDArray  # heights above the base
    w: NDArray  # weights (sum h)
    t: NDArray  # local coordinate in [0, 1]
    ei: NDArray
    m: NDArray


def _gauss_points(za: float, zb: float, props, breaks=()) -> _Points:
    """Six Gauss points on each piece of ``[za, zb]`` cut at the stations ``breaks`` inside it: the
    properties are linear between stations, so each piece's integrands are polynomials and the rule
    is exact over an element that holds a station (a step in the table, two stations a millimetre
    apart, inside an element of the beam's own size)."""
    x, w = GAUSS
    inner = [b for b in breaks if za < b < zb]
    cuts = [za, *inner, zb]
    s = np.concatenate([a + (b - a) * 0.5 * (x + 1.0) for a, b in zip(cuts[:-1], cuts[1:])])
    ww = np.concatenate([0.5 * (b - a) * w for a, b in zip(cuts[:-1], cuts[1:])])
    ei, m = props(s)
    return _Points(s, ww, (s - za) / (zb - za), np.asarray(ei, float), np.asarray(m, float))


def _shape(t: NDArray, h: float) -> tuple[NDArray, NDArray, NDArray]:
    """N, dN/ds, d²N/ds² of the Hermite cubic at local coordinates t (rows: points)."""
    n = np.stack([1 - 3 * t**2 + 2 * t**3, h * (t - 2 * t**2 + t**3), 3 * t**2 - 2 * t**3, h * (-(t**2) + t**3)], 1)
    d1 = np.stack([(-6 * t + 6 * t**2) / h, 1 - 4 * t + 3 * t**2, (6 * t - 6 * t**2) / h, -2 * t + 3 * t**2], 1)
    d2 = np.stack([(-6 + 12 * t) / h**2, (-4 + 6 * t) / h, (6 - 12 * t) / h**2, (-2 + 6 * t) / h], 1)
    return n, d1, d2


@dataclass(frozen=True)
class _Element:
    mass: NDArray
    stiffness: NDArray
    translation: NDArray
    rotation: NDArray
    points: _Points


def _split_elements(z: NDArray, elements: int) -> NDArray:
    """Node heights: ``elements`` elements spread over the sections in proportion to their length
    (largest remainder, at least one each), so that every station is a node, except a station
    closer to the last node than a tenth of the mean element (:func:`semisub.conventions.mesh_stations`): the mesh
    follows the beam, not the table's steps."""
    z = np.array(mesh_stations([float(x) for x in z], elements))
    lengths = np.diff(z)
    if elements < lengths.size:
        raise ModelError(f"elements = {elements} is not allowed: a section table of {lengths.size} sections "
                         f"needs at least {lengths.size} elements (one per section)")
    share = lengths / lengths.sum() * elements
    count = np.maximum(1, np.floor(share).astype(int))
    while count.sum() < elements:
        count[np.argmax(share - count)] += 1
    while count.sum() > elements:
        count[np.argmax(np.where(count > 1, count - share, -np.inf))] -= 1
    nodes = [z[0]]
    for a, b, c in zip(z[:-1], z[1:], count):
        nodes.extend(np.linspace(a, b, c + 1)[1:])
    return np.array(nodes)


def assemble_tower(
    profile: TowerProfile,
    elements: int,
    mount_height: float,
    tip: TipBody | None = None,
    gravity: float | None = None,
    damping_ratio: float = 0.0,
    damping_model: str = "modal",
    dampers: tuple[MassDamper, ...] = (),
) -> BeamModel:
    """A tapered base-clamped tower from a section table, by Gauss quadrature (beyond the text).

    Each element's ``∫ m NᵀN``, ``∫ EI N''ᵀN''``, ``∫ m N`` and ``∫ m z N`` (the integrals of
    Eqs. 5.8, 5.12–5.17 with m and EI varying along the element) are integrated with six
    Gauss–Legendre points, exact for a tube whose diameter and wall vary linearly.  For
    uniform properties the result equals :func:`assemble_beam`'s closed forms (tested).

    Parameters
    ----------
    profile : TowerProfile
    elements : int
        n ≥ the number of sections; every station is a node.
    mount_height : float
        height of the tower base above O [m].
    tip, gravity, damping_ratio, damping_model, dampers : see :func:`assemble_beam`.
    """
    n = _check_elements(elements)
    nodes = _split_elements(np.asarray(profile.z, float), n)

    def element(za: float, zb: float) -> _Element:
        h = zb - za
        p = _gauss_points(za, zb, profile.at, profile.z)
        sh, _, d2 = _shape(p.t, h)
        wm = p.w * p.m
        return _Element(np.einsum("k,ki,kj->ij", wm, sh, sh), np.einsum("k,ki,kj->ij", p.w * p.ei, d2, d2),
                        wm @ sh, (wm * (mount_height + p.s)) @ sh, p)

    ei0, m0 = profile.at(np.array([0.0]))
    return _assemble(nodes, element, profile, mount_height, tip, gravity, damping_ratio, damping_model,
                     float(ei0[0]), float(m0[0]), dampers)


def _assemble(nodes: NDArray, element, profile: TowerProfile, mount_height: float, tip: TipBody | None,
              gravity: float | None, damping_ratio: float, damping_model: str, ei_base: float,
              m_base: float, dampers: tuple[MassDamper, ...] = ()) -> BeamModel:
    """The one assembly loop: elements bottom-up, nodes renumbered from the tip (Eq. 5.16a); the
    mass dampers' strokes appended after the beam's DOFs (:class:`MassDamper`)."""
    from .rigid import gravity_stiffness, rigid_body_mass

    if not np.isfinite(mount_height):
        raise ModelError(f"mount_height = {mount_height!r} must be finite")
    if gravity is not None and (not np.isfinite(gravity) or gravity <= 0):
        raise ModelError(f"gravity = {gravity!r} is not allowed: must be > 0 m/s²")
    g = float(gravity) if gravity is not None else 0.0  # used only with gravity on
    n = nodes.size - 1
    length = float(nodes[-1])
    _check_dampers(dampers, length)
    nd = len(dampers)
    full = 2 * (n + 1) + nd  # the beam's nodes (the base's two last among them), then the strokes
    # index of node j (tip = 1 … base = n+1) for the element between bottom-up nodes k and k+1
    node_of = lambda k: n + 1 - k  # noqa: E731  (bottom-up k = 0 is the base, node n+1)
    mass, stiff, geo = (np.zeros((full, full)) for _ in range(3))
    coupling = np.zeros((6, full))
    rigid = np.zeros((6, 6))
    rgrav = np.zeros((6, 6))
    tip_mass = tip.mass if tip is not None else 0.0
    elems = [element(nodes[k], nodes[k + 1]) for k in range(n)]
    above = np.concatenate([np.cumsum([np.sum(e.points.w * e.points.m) for e in elems][::-1])[::-1][1:], [0.0]])
    for k, e in enumerate(elems):
        lower, upper = node_of(k), node_of(k + 1)
        idx = [2 * (lower - 1), 2 * (lower - 1) + 1, 2 * (upper - 1), 2 * (upper - 1) + 1]
        ix = np.ix_(idx, idx)
        mass[ix] += e.mass
        stiff[ix] += e.stiffness
        coupling[0, idx] += e.translation
        coupling[4, idx] += e.rotation
        p = e.points
        for mk, sk in zip(p.w * p.m, p.s):
            rigid += rigid_body_mass(mk, (0.0, 0.0, mount_height + sk))
            rgrav += gravity_stiffness(mk, (0.0, 0.0, mount_height + sk), 1.0)
        if gravity is not None:
            # P(s) = g (tip mass + ∫_s^L m): compressive axial load; K_G = −∫ P N'ᵀN' ds
            zb = nodes[k + 1]
            inner = np.array([np.sum(q.w * q.m) for q in (_gauss_points(s, zb, profile.at, profile.z) for s in p.s)])
            carried = np.array([sum(d.mass for d in dampers if d.height > sk) for sk in p.s])
            load = g * (tip_mass + above[k] + inner + carried)
            _, d1, _ = _shape(p.t, zb - nodes[k])
            geo[ix] -= np.einsum("k,ki,kj->ij", p.w * load, d1, d1)
    grav_coupling = np.zeros((6, full))
    if gravity is not None:
        grav_coupling[4] = -g * coupling[0]  # the weight of the deflected beam about O (docs/theory.md)
    if tip is not None and tip.mass + sum(tip.inertia) > 0:
        dx, dz = tip.offset
        m = tip.mass
        xc, zc = dx, mount_height + length + dz
        u, th = 0, 1  # node 1 (the tip) is first
        e_x = np.zeros(6 + full)
        e_x[[0, 4, 6 + u, 6 + th]] = [1.0, zc, 1.0, dz]
        e_z = np.zeros(6 + full)
        e_z[[2, 4, 6 + th]] = [1.0, -xc, -dx]
        e_r = np.zeros(6 + full)
        e_r[[4, 6 + th]] = 1.0
        block = m * np.outer(e_x, e_x) + m * np.outer(e_z, e_z) + tip.inertia[1] * np.outer(e_r, e_r)
        mass += block[6:, 6:]
        coupling += block[:6, 6:]
        rigid += rigid_body_mass(m, (xc, 0.0, zc), tip.inertia)
        rgrav += gravity_stiffness(m, (xc, 0.0, zc), 1.0)
        if gravity is not None:
            geo[th, th] += -g * m * dz  # the offset weight as a pendulum on the top rotation
            grav_coupling[4, [u, th]] += [-g * m, -g * m * dz]
    for j, d in enumerate(dampers):
        k, t, h = _element_at(nodes, d.height)
        lower, upper = node_of(k), node_of(k + 1)
        idx = [2 * (lower - 1), 2 * (lower - 1) + 1, 2 * (upper - 1), 2 * (upper - 1) + 1]
        sh, d1, _ = _shape(np.array([t]), h)
        si = 2 * (n + 1) + j  # the stroke's index
        z_abs = mount_height + d.height
        e_x = np.zeros(6 + full)  # ẋ of the damper's mass per generalised velocity
        e_x[[0, 4]] = [1.0, z_abs]
        e_x[[6 + i for i in idx]] += sh[0]
        e_x[6 + si] = 1.0
        e_z = np.zeros(6 + full)
        e_z[2] = 1.0  # on the axis: heave only
        block = d.mass * (np.outer(e_x, e_x) + np.outer(e_z, e_z))
        mass += block[6:, 6:]
        coupling += block[:6, 6:]
        rigid += rigid_body_mass(d.mass, (0.0, 0.0, z_abs))
        rgrav += gravity_stiffness(d.mass, (0.0, 0.0, z_abs), 1.0)
        stiff[si, si] += d.stiffness
        if gravity is not None:
            # its weight about O as the mass moves with the deflection and the stroke (−g m on
            # pitch × x, as the beam's own), and the rail tilting with the beam's slope there
            grav_coupling[4] += -g * block[0, 6:]
            geo[si, idx] += -g * d.mass * d1[0]
            geo[idx, si] += -g * d.mass * d1[0]
    ndof = 2 * n
    beam_keep = np.arange(ndof)  # drop the clamped base node (its two DOFs)
    keep = np.concatenate([beam_keep, 2 * (n + 1) + np.arange(nd)]).astype(int)
    k_total = stiff + geo
    m_f, k_f = mass[np.ix_(keep, keep)], k_total[np.ix_(keep, keep)]
    # The clamp's reaction moment K[θ_base, free] q; the bending moment in the base is its negative.
    base_moment = -k_total[2 * (n + 1) - 1, keep]
    heights = nodes[::-1][:n]
    # the tower's structural damping over its own DOFs (its mass block holds the dampers' masses
    # as if their strokes were locked), the dampers' dashpots on their strokes
    damping = None
    if damping_ratio or any(d.damping for d in dampers):
        damping = np.zeros((ndof + nd, ndof + nd))
        if damping_ratio:
            damping[:ndof, :ndof] = structural_damping(m_f[:ndof, :ndof], k_f[:ndof, :ndof], damping_ratio,
                                                       damping_model)
        for j, d in enumerate(dampers):
            damping[ndof + j, ndof + j] += d.damping
    return BeamModel(
        mass=m_f,
        stiffness=k_f,
        translation_coupling=coupling[0, keep].copy(),
        rotation_coupling=coupling[4, keep].copy(),
        dof_names=tuple(f"q{k}" for k in range(1, ndof + 1)) + tuple(d.name for d in dampers),
        node_heights=np.asarray(heights, float),
        length=length,
        bending_stiffness=float(ei_base),
        mass_per_length=float(m_base),
        mount_height=float(mount_height),
        damping=damping,
        coupling=coupling[:, keep].copy(),
        rigid_mass=rigid,
        rigid_gravity=rgrav,
        gravity_coupling=grav_coupling[:, keep].copy(),
        base_moment=base_moment,
        tip=tip,
        gravity=gravity is not None,
        dampers=tuple(dampers),
    )


def attachment_row(beam: BeamModel, height: float, derivative: int = 0) -> NDArray[np.float64]:
    """The beam DOFs' contribution to the fore-aft displacement at ``height`` above the base,
    ``u(z) = N(z)·q`` by the element's Hermite shape functions (over the beam's DOFs; zero on the
    dampers' strokes); ``derivative = 1``: its slope ``u'(z) = N'(z)·q``."""
    n = beam.node_heights.size
    nodes = np.concatenate([[0.0], beam.node_heights[::-1]])
    if not 0.0 <= height <= nodes[-1] + 1e-9:
        raise ModelError(f"height = {height!r} is not allowed: within 0 … {nodes[-1]:g} m")
    k, t, h = _element_at(nodes, min(height, nodes[-1]))
    sh = _shape(np.array([t]), h)[derivative][0]
    row = np.zeros(len(beam.dof_names))
    lower, upper = n + 1 - k, n - k  # nodes tip = 1 … base = n + 1
    for node, (a, b) in ((lower, sh[:2]), (upper, sh[2:])):
        if node <= n:  # the base node is clamped
            row[2 * (node - 1)] += a
            row[2 * (node - 1) + 1] += b
    return row


def fore_aft_row(beam: BeamModel, height: float, above: float = 0.0) -> NDArray[np.float64]:
    """The fore-aft displacement of a point ``above`` [m] over the superstructure's section at
    ``height`` above its base (rigidly carried by it: a hub over the tower top), over the six rigid
    DOFs and the superstructure's (6 + N_s): ``surge + z·pitch + u(height) + above·u'(height)``,
    z the point's height above O."""
    row = np.zeros(6 + len(beam.dof_names))
    row[0] = 1.0
    row[4] = beam.mount_height + height + above
    row[6:] = attachment_row(beam, height) + above * attachment_row(beam, height, derivative=1)
    return row


def _check_dampers(dampers: tuple[MassDamper, ...], length: float) -> None:
    names = [d.name for d in dampers]
    for d in dampers:
        if not np.isfinite(d.height) or not 0.0 <= d.height <= length:
            raise ModelError(f"mass damper {d.name}: height = {d.height!r} is not allowed: within 0 … {length:g} m "
                             "(above the superstructure's base)")
    dup = sorted({x for x in names if names.count(x) > 1})
    if dup:
        raise ModelError(f"mass damper names {dup} are given twice")


def _element_at(nodes: NDArray, z: float) -> tuple[int, float, float]:
    """(bottom-up element index, local coordinate t ∈ [0, 1], element length) at height z."""
    k = int(np.clip(np.searchsorted(nodes, z, side="right") - 1, 0, nodes.size - 2))
    h = float(nodes[k + 1] - nodes[k])
    return k, float((z - nodes[k]) / h), h


def structural_damping(mass: NDArray, stiffness: NDArray, damping_ratio: float,
                       model: str = "modal") -> NDArray[np.float64]:
    """Structural damping matrix C_F of the base-clamped beam for a damping ratio ζ.

    ``"modal"``: every mode of ``K φ = ω² M φ`` (mass-normalised, ``ΦᵀMΦ = I``) gets ζ,
    ``C = M Φ diag(2ζω) Φᵀ M`` (e.g. Chopra, *Dynamics of Structures*, §11.4).
    ``"rayleigh"``: ``C = αM + βK`` with ζ at the first two modes, ``α = 2ζω₁ω₂/(ω₁+ω₂)``,
    ``β = 2ζ/(ω₁+ω₂)`` (the other modes get ``(α/ω + βω)/2``).

    Parameters
    ----------
    mass, stiffness : (2n, 2n)
        φ̄ and K_F of the clamped beam.
    damping_ratio : float
        in [0, 1).
    model : {"modal", "rayleigh"}

    Returns
    -------
    (2n, 2n)
        symmetric positive semi-definite.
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
    length : float [m]
    bending_stiffness : float [N·m²]
    mass_per_length : float [kg/m]

    Returns
    -------
    (count,) [rad/s]
    """
    roots = list(CANTILEVER_BETA_L) + [(2 * k - 1) * np.pi / 2 for k in range(6, count + 1)]
    bl = np.array(roots[:count])
    return bl**2 * np.sqrt(bending_stiffness / (mass_per_length * length**4))
