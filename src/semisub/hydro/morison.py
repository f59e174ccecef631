r"""Slender members by the Morison equation, their viscous drag linearised stochastically.

A member is a straight cylinder between two points of the hull (its ends), of diameter D, cut into
strips of length ``dl`` below the still-water level (nothing above it is wetted: no stretching).
On each strip, with ``P = I − e eᵀ`` the projection across its axis ``e`` and ``v_r = u − ẋ_s``
the fluid's velocity relative to the strip's:

* **drag** (every member): ``f_D = ½ ρ C_D D dl |P v_r| P v_r`` (Morison, O'Brien, Johnson &
  Schaaf 1950); at a flat end (a heave plate) the axial drag ``½ ρ C_D,end (πD²/4) |v_a| v_a``
  with ``v_a = n·v_r`` along the end's normal, as HydroDyn's axial coefficients;
* **inertia** (members not in the potential-flow model, ``potential = false``): the
  Froude–Krylov and diffraction force across the axis ``ρ V (1 + C_a) P u̇``, along it the
  incident wave's dynamic pressure on each submerged end ``−p A n`` (n out of the member; for a
  fully submerged member ``≈ ρ V e eᵀ u̇``, and where it ends on another body the pressure the
  other body's model puts on the patch it covers is cancelled), the added mass ``ρ C_a V P`` and the
  buoyancy's restoring terms of the submerged volume (with the waterplane of a member that
  pierces the surface).  A member in the BEM (``potential = true``) has its inertia there.

**Stochastic (equivalent) linearisation.**  In an irregular sea the relative velocity of a strip
is a zero-mean Gaussian vector across its axis with covariance Σ; the linear force ``B v_r`` that
minimises the mean-square error against ``c |v| v`` (``c = ½ρ C_D D dl``) is
``B = c E[|v| I + v vᵀ/|v|]`` (Atalik & Utku 1976; Stein's lemma), in closed form by elliptic
integrals in Σ's principal axes (:func:`equivalent_drag`).  For a velocity in one direction it is Borgman's (1967)
``√(8/π) c σ``, the value RAFT and the OC4 frequency-domain codes use per direction.  The
strips' ``B`` give the platform a damping ``Σ Tᵀ P B P T`` and an excitation ``Σ Tᵀ P B P u``
(the fluid's own velocity drags the body), ``T = [I, −[r]×]`` the rigid-body velocity map at the
strip.  Σ depends on the response, which depends on B: :func:`semisub.loads.linearise_members`
iterates the two to a fixed point (as RAFT does).

**A quadratic drag on the platform itself** (OpenFAST HydroDyn's ``AddBQuad``,
``platform.quadratic_damping``): ``f_i = −Σ_j B_q,ij |ẋ_j| ẋ_j`` on the rigid DOFs' own velocity
about O (not relative to the fluid).  For a zero-mean Gaussian ẋ of covariance Σ, Stein's lemma
gives ``E[|ẋ_j| ẋ_j ẋᵀ] = 2 E|ẋ_j| Σ_j· = √(8/π) σ_j Σ_j·``, so the linear damping that minimises
the mean-square error is exactly ``B_eq = B_q diag(√(8/π) σ_j)`` (each column scaled by its own
DOF's RMS velocity, off-diagonal terms included), iterated with the members' in the same fixed point.

Conventions: waves of unit amplitude travelling along +x (heading 0) in depth h, semisub's
phase convention (``η = Im(e^{i(ωt − kx)})``, :mod:`semisub.hydro.coefficients`): the horizontal
velocity ``ω cosh k(z+h)/sinh kh η`` and the vertical ``iω sinh k(z+h)/sinh kh η``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray
from scipy import special

from ..errors import HydrodynamicsError
from .coefficients import Hydrodynamics

SQRT_8_PI = float(np.sqrt(8.0 / np.pi))


@dataclass(frozen=True)
class Member:
    """One slender cylinder of the hull.

    Attributes
    ----------
    end_a, end_b : (3,) [m]
        its ends in the hull's frame (z up, still-water level z = 0; the BEM mesh's).
    diameter : float [m]
    drag : float
        C_D across the axis.
    added_mass : float
        C_a across the axis (members outside the potential-flow model only).
    end_drag : (2,)
        axial C_D at end_a and at end_b (a flat end or a heave plate; 0: none).
    potential : bool
        True: the potential-flow model holds its inertia (only its drag is added).
    strip : float [m]
        largest strip length.
    name : str
    """

    end_a: tuple[float, float, float]
    end_b: tuple[float, float, float]
    diameter: float
    drag: float = 0.0
    added_mass: float = 0.0
    end_drag: tuple[float, float] = (0.0, 0.0)
    potential: bool = True
    strip: float = 1.0
    name: str = ""

    def __post_init__(self) -> None:
        a, b = np.asarray(self.end_a, float), np.asarray(self.end_b, float)
        what = self.name or "member"
        if a.shape != (3,) or b.shape != (3,) or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            raise HydrodynamicsError(f"{what}: end_a and end_b must be three finite coordinates [x, y, z] in m")
        if np.linalg.norm(b - a) <= 1e-9 * max(1.0, self.diameter):
            raise HydrodynamicsError(f"{what}: end_a = end_b = {list(map(float, a))}: a member needs a length")
        for key in ("diameter", "strip"):
            if not (np.isfinite(getattr(self, key)) and getattr(self, key) > 0):
                raise HydrodynamicsError(f"{what}: {key} = {getattr(self, key)!r} is not allowed: must be > 0")
        for key in ("drag", "added_mass"):
            if not (np.isfinite(getattr(self, key)) and getattr(self, key) >= 0):
                raise HydrodynamicsError(f"{what}: {key} = {getattr(self, key)!r} is not allowed: must be ≥ 0")

    @property
    def length(self) -> float:
        return float(np.linalg.norm(np.subtract(self.end_b, self.end_a)))


@dataclass(frozen=True)
class Strips:
    """The wetted strips and ends of a set of members (arrays over strips S and ends E)."""

    position: NDArray       # (S, 3) strip centres
    axis: NDArray           # (S, 3) unit axes
    length: NDArray         # (S,)
    diameter: NDArray       # (S,)
    drag: NDArray           # (S,)
    added_mass: NDArray     # (S,)
    inertia: NDArray        # (S,) bool: strip-theory inertia (not in the potential-flow model)
    member: NDArray         # (S,) index of the member
    end_position: NDArray   # (E, 3)
    end_normal: NDArray     # (E, 3)
    end_area: NDArray       # (E,)
    end_drag: NDArray       # (E,)
    waterplane: tuple = ()  # ((x, y, area), …) of members piercing the surface outside the BEM
    cap_position: NDArray = field(default_factory=lambda: np.zeros((0, 3)))  # submerged ends of
    cap_normal: NDArray = field(default_factory=lambda: np.zeros((0, 3)))    # strip-theory members,
    cap_area: NDArray = field(default_factory=lambda: np.zeros(0))           # normal out of the member

    @property
    def volume(self) -> NDArray:
        return np.pi * self.diameter**2 / 4 * self.length


def discretise(members: tuple[Member, ...]) -> Strips:
    """Cut each member's wetted part (z ≤ 0) into strips no longer than its ``strip``."""
    pos, ax, ln, dia, cd, ca, inert, idx = [], [], [], [], [], [], [], []
    epos, enorm, earea, ecd, wp = [], [], [], [], []
    cpos, cnorm, carea = [], [], []
    for m, mem in enumerate(members):
        a, b = np.asarray(mem.end_a, float), np.asarray(mem.end_b, float)
        e = (b - a) / np.linalg.norm(b - a)
        for end, point, sign in ((0, a, -1.0), (1, b, 1.0)):
            if mem.end_drag[end] > 0 and point[2] < 0:
                epos.append(point), enorm.append(sign * e), earea.append(np.pi * mem.diameter**2 / 4)
                ecd.append(mem.end_drag[end])
            if not mem.potential and point[2] < 0:
                cpos.append(point), cnorm.append(sign * e), carea.append(np.pi * mem.diameter**2 / 4)
        # the wetted part: s in [s0, s1] of a + s (b − a)
        za, zb = a[2], b[2]
        if za >= 0 and zb >= 0:
            continue
        s0, s1 = 0.0, 1.0
        if (za < 0) != (zb < 0):
            s_cut = za / (za - zb)
            s0, s1 = (0.0, s_cut) if za < 0 else (s_cut, 1.0)
            if not mem.potential:
                p = a + s_cut * (b - a)
                wp.append((float(p[0]), float(p[1]), float(np.pi * mem.diameter**2 / 4 / max(abs(e[2]), 1e-12))))
        wet = (s1 - s0) * mem.length
        n = max(1, int(np.ceil(wet / mem.strip - 1e-9)))
        s = s0 + (s1 - s0) * (np.arange(n) + 0.5) / n
        pos.extend(a + si * (b - a) for si in s)
        ax.extend([e] * n), ln.extend([wet / n] * n), dia.extend([mem.diameter] * n)
        cd.extend([mem.drag] * n), ca.extend([mem.added_mass] * n), inert.extend([not mem.potential] * n)
        idx.extend([m] * n)
    arr = lambda v, shape: np.asarray(v, float).reshape(shape)  # noqa: E731
    return Strips(arr(pos, (-1, 3)), arr(ax, (-1, 3)), arr(ln, (-1,)), arr(dia, (-1,)), arr(cd, (-1,)),
                  arr(ca, (-1,)), np.asarray(inert, bool), np.asarray(idx, int), arr(epos, (-1, 3)),
                  arr(enorm, (-1, 3)), arr(earea, (-1,)), arr(ecd, (-1,)), tuple(wp),
                  arr(cpos, (-1, 3)), arr(cnorm, (-1, 3)), arr(carea, (-1,)))


def wavenumber(omega: NDArray, depth: float, g: float) -> NDArray:
    """k of ω² = g k tanh kh (Newton from the deep-water value; h = inf: k = ω²/g)."""
    w = np.atleast_1d(np.asarray(omega, float))
    k = w**2 / g
    if not np.isfinite(depth):
        return k
    k = np.maximum(k, w / np.sqrt(g * depth))  # start above the root for shallow water
    for _ in range(100):
        t = np.tanh(k * depth)
        f = g * k * t - w**2
        df = g * t + g * k * depth * (1 - t**2)
        step = f / df
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * k):
            break
    return k


def rigid_transform(points: NDArray) -> NDArray:
    """T (P, 3, 6): the velocity at each point from the six rigid velocities about O, ``v + θ̇ × r``."""
    p = np.atleast_2d(points)
    t = np.zeros((p.shape[0], 3, 6))
    t[:, :, :3] = np.eye(3)
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    # θ × r = −r × θ: rows of −[r]×
    t[:, 0, 4], t[:, 0, 5] = z, -y
    t[:, 1, 3], t[:, 1, 5] = -z, x
    t[:, 2, 3], t[:, 2, 4] = y, -x
    return t


def _wave_terms(omega: NDArray, points: NDArray, depth: float, g: float):
    """ω (C,), the elevation ``e^{−ikx}`` (C, P) and the depth terms ``e^{kz}``, ``e^{−k(z+2h)}`` and
    ``e^{−2kh}`` (zero in deep water) of a unit wave at the points (z ≤ 0, not below the sea bed)."""
    w = np.atleast_1d(np.asarray(omega, float))
    k = wavenumber(w, depth, g)[:, None]
    p = np.atleast_2d(points)
    if np.isfinite(depth) and np.any(p[:, 2] < -depth - 1e-9):
        raise HydrodynamicsError(f"a member reaches z = {p[:, 2].min():.4g} m, below the sea bed at "
                                 f"−{depth:g} m (hydrodynamics.water_depth)")
    z = np.minimum(p[None, :, 2], 0.0)
    up = np.exp(k * z)
    down, bed = (np.exp(-k * (z + 2 * depth)), np.exp(-2 * k * depth)) if np.isfinite(depth) else (0.0 * up, 0.0 * k)
    return w, np.exp(-1j * k * p[None, :, 0]), up, down, bed


def fluid_velocity(omega: NDArray, points: NDArray, depth: float, g: float) -> NDArray[np.complex128]:
    """The incident wave's velocity per unit amplitude (C, P, 3) at the points (z ≤ 0), module docstring:
    ``cosh k(z+h)/sinh kh`` and ``sinh k(z+h)/sinh kh`` written without overflow."""
    w, eta, up, down, bed = _wave_terms(omega, points, depth, g)
    out = np.zeros((w.size, eta.shape[1], 3), complex)
    out[:, :, 0] = w[:, None] * (up + down) / (1 - bed) * eta
    out[:, :, 2] = 1j * w[:, None] * (up - down) / (1 - bed) * eta
    return out


def fluid_pressure(omega: NDArray, points: NDArray, depth: float, g: float) -> NDArray[np.complex128]:
    """The incident wave's dynamic pressure per unit amplitude and ρg (C, P), ``cosh k(z+h)/cosh kh η``."""
    _, eta, up, down, bed = _wave_terms(omega, points, depth, g)
    return (up + down) / (1 + bed) * eta


def transverse_basis(axis: NDArray) -> NDArray:
    """(S, 2, 3): two unit vectors across each axis."""
    ref = np.where(np.abs(axis[:, 2:3]) < 0.9, np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 0.0]]))
    p1 = np.cross(axis, ref)
    p1 /= np.linalg.norm(p1, axis=1, keepdims=True)
    p2 = np.cross(axis, p1)
    return np.stack([p1, p2], axis=1)


def equivalent_drag(cov: NDArray) -> NDArray:
    """``E[|v| I + v vᵀ/|v|]`` (S, 2, 2) for zero-mean Gaussian v of covariance ``cov`` (S, 2, 2),
    the equivalent linear drag per unit ``c`` (module docstring).

    In Σ's principal axes (σ₁ ≥ σ₂, ``m = 1 − σ₂²/σ₁²``) with v = r(σ₁ cos φ, σ₂ sin φ), r Rayleigh
    and φ uniform, the expectations are complete elliptic integrals: ``E|v| = √(2/π) σ₁ E(m)``,
    ``E[v₁²/|v|] = √(2/π) σ₁ (E − (1 − m)K)/m``, ``E[v₂²/|v|] = √(2/π) (σ₂²/σ₁)(K − E)/m``; 1-D
    (m = 1): ``2 E|v₁| = √(8/π) σ₁``, Borgman's value; isotropic (m → 0): ``(3/2)√(π/2) σ``.
    """
    cov = 0.5 * (cov + np.swapaxes(cov, 1, 2))
    lam, q = np.linalg.eigh(cov)  # ascending
    s2, s1 = np.sqrt(np.maximum(lam[:, 0], 0.0)), np.sqrt(np.maximum(lam[:, 1], 0.0))
    pos = s1 > 0
    m = np.where(pos, 1.0 - np.divide(s2**2, s1**2, out=np.zeros_like(s1), where=pos), 1.0)
    ms = np.clip(m, 1e-6, 1.0)
    ee = special.ellipe(ms)
    kk = np.where(ms < 1.0, special.ellipk(np.minimum(ms, 1.0 - 1e-300)), 0.0)
    one_m_k = np.where(ms < 1.0, (1.0 - ms) * kk, 0.0)
    c = np.sqrt(2.0 / np.pi)
    speed = c * s1 * ee
    d1 = speed + c * s1 * (ee - one_m_k) / ms
    d2 = speed + np.where(s2 > 0, c * np.divide(s2**2, s1, out=np.zeros_like(s1), where=pos) * (kk - ee) / ms, 0.0)
    diag = np.zeros_like(cov)
    diag[:, 0, 0], diag[:, 1, 1] = d2, d1  # eigh's order: the smaller first
    return q @ diag @ np.swapaxes(q, 1, 2)


_GH_N = 48
_GH_X, _GH_W = np.polynomial.hermite_e.hermegauss(_GH_N)
_GH_W = _GH_W / _GH_W.sum()  # expectations over a standard normal


def _quadrature(mean: NDArray, cov: NDArray) -> tuple[NDArray, NDArray]:
    """Gauss–Hermite estimates of ``(E[|V|I + VVᵀ/|V|], E[|V|V])`` for V ~ N(mean, cov) (S, 2)."""
    lam, q = np.linalg.eigh(0.5 * (cov + np.swapaxes(cov, 1, 2)))
    s = np.sqrt(np.maximum(lam, 0.0))                                   # (S, 2)
    z1, z2 = np.meshgrid(_GH_X, _GH_X, indexing="ij")
    wts = np.outer(_GH_W, _GH_W)
    # V = mean + Q diag(s) z at every node: (S, N, N, 2)
    loc = np.stack([s[:, 0, None, None] * z1, s[:, 1, None, None] * z2], axis=-1)
    v = mean[:, None, None, :] + np.einsum("skl,sijl->sijk", q, loc)
    speed = np.sqrt((v**2).sum(axis=-1))
    safe = np.where(speed > 0, speed, 1.0)
    jac = (speed[..., None, None] * np.eye(2) + v[..., :, None] * v[..., None, :] / safe[..., None, None])
    b = np.einsum("ij,sijkl->skl", wts, jac)
    f = np.einsum("ij,sijk->sk", wts, speed[..., None] * v)
    return b, f


def equivalent_drag_with_mean(mean: NDArray, cov: NDArray) -> tuple[NDArray, NDArray]:
    """For V ~ N(mean, cov) across a strip (S, 2; S, 2, 2): the equivalent linear drag per unit c,
    ``E[|V|I + VVᵀ/|V|]`` (S, 2, 2), and the mean drag per unit c, ``E[|V|V]`` (S, 2) — a current
    under the waves.  By Gauss–Hermite quadrature (48² nodes) in Σ's principal axes, its error at the
    kink |V| = 0 taken out by the closed form at zero mean (:func:`equivalent_drag`): the quadrature's
    result less its own at zero mean plus the exact one."""
    mean = np.asarray(mean, float)
    cov = np.asarray(cov, float)
    b, f = _quadrature(mean, cov)
    b0, _ = _quadrature(np.zeros_like(mean), cov)
    return b - b0 + equivalent_drag(cov), f


def axial_drag_with_mean(mean: NDArray, sigma: NDArray) -> tuple[NDArray, NDArray]:
    """For V ~ N(μ, σ²) along an end's normal: ``E[2|V|]`` and ``E[|V|V]`` in closed form (per unit c):
    with ``a = μ/σ``, ``E|V| = σ√(2/π)e^{−a²/2} + μ(1 − 2Φ(−a))`` and
    ``E[|V|V] = (μ² + σ²)(1 − 2Φ(−a)) + μσ√(2/π)e^{−a²/2}``; zero mean: ``√(8/π)σ`` and 0."""
    mu, sg = np.asarray(mean, float), np.asarray(sigma, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(sg > 0, mu / np.where(sg > 0, sg, 1.0), np.sign(mu) * np.inf)
    phi = np.exp(-0.5 * np.where(np.isfinite(a), a, 0.0) ** 2) * np.isfinite(a)
    erf = 1 - 2 * special.ndtr(-a)
    e_abs = sg * np.sqrt(2 / np.pi) * phi + mu * erf
    e_vv = (mu**2 + sg**2) * erf + mu * sg * np.sqrt(2 / np.pi) * phi
    return 2 * e_abs, e_vv


@dataclass(frozen=True)
class MorisonModel:
    """The members of a hull in water of density ``rho``, depth ``depth`` (module docstring); their
    coordinates in the hull's frame (z up, still-water level z = 0), the rigid DOFs about ``origin``."""

    members: tuple[Member, ...]
    rho: float
    g: float
    depth: float
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """O, the point the rigid DOFs are about, in the members' frame (the hull's: still-water level z = 0)."""
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """A uniform current's velocity [m/s] under the still-water level (its mean relative velocity)."""
    quadratic_damping: tuple[tuple[float, ...], ...] | None = None
    """B_q (6×6) of the platform's own quadratic drag ``−B_q |ẋ| ẋ`` about O (module docstring;
    HydroDyn's AddBQuad) [N·s²/m², N·s², N·m·s²/rad²]; None: none."""
    strips: Strips = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "strips", discretise(self.members))
        if self.quadratic_damping is not None:
            bq = np.asarray(self.quadratic_damping, float)
            if bq.shape != (6, 6) or not np.all(np.isfinite(bq)):
                raise HydrodynamicsError(f"platform.quadratic_damping has shape {bq.shape}: it must be a finite 6×6 "
                                         "matrix or six diagonal values (surge … yaw)")
        if np.isfinite(self.depth):
            for i, m in enumerate(self.members):
                z = min(m.end_a[2], m.end_b[2])
                if z < -self.depth - 1e-9:
                    what = f"platform.members[{i + 1}]" + (f" {m.name!r}" if m.name else "")
                    raise HydrodynamicsError(f"{what} reaches z = {z:g} m, below the sea bed at −{self.depth:g} m "
                                             "(hydrodynamics.water_depth)")

    def transform(self, points: NDArray) -> NDArray:
        """T (P, 3, 6) at points of the hull's frame (:func:`rigid_transform` about O)."""
        return rigid_transform(np.atleast_2d(points) - np.asarray(self.origin, float))

    # -- the inertia of the strip-theory members ------------------------------------------------
    def _inertia_parts(self) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """The strip-theory strips' projections P (S', 3, 3), volumes, C_a and axes."""
        st = self.strips
        e = st.axis[st.inertia]
        proj = np.eye(3)[None] - e[:, :, None] * e[:, None, :]
        return proj, st.volume[st.inertia], st.added_mass[st.inertia], e

    @property
    def added_mass(self) -> NDArray:
        """6×6 added mass ``Σ Tᵀ ρ C_a V P T`` of the strip-theory members [kg, kg·m, kg·m²]."""
        st = self.strips
        proj, vol, ca, _ = self._inertia_parts()
        t = self.transform(st.position[st.inertia])
        m3 = self.rho * (ca * vol)[:, None, None] * proj
        return np.einsum("sia,sij,sjb->ab", t, m3, t)

    def inertia_excitation(self, omega: NDArray) -> NDArray[np.complex128]:
        """Froude–Krylov and diffraction force (C, 6) per unit amplitude: ``Σ Tᵀ ρV(1+C_a)P u̇`` over
        the strips and ``−Σ Tᵀ p A n`` over the submerged ends (module docstring)."""
        st = self.strips
        w = np.atleast_1d(np.asarray(omega, float))
        out = np.zeros((w.size, 6), complex)
        strip_map, cap_map = self._excitation_maps
        if st.inertia.any():
            acc = 1j * w[:, None, None] * fluid_velocity(w, st.position[st.inertia], self.depth, self.g)
            out += np.einsum("sja,csj->ca", strip_map, acc)
        if st.cap_area.size:
            p = self.rho * self.g * fluid_pressure(w, st.cap_position, self.depth, self.g)  # (C, E)
            out -= p @ cap_map
        return out

    @cached_property
    def _excitation_maps(self) -> tuple[NDArray, NDArray]:
        """The geometry of :meth:`inertia_excitation`, computed once: ``Tᵀ ρV(1+C_a)P`` per strip
        (S', 3, 6) and ``Tᵀ A n`` per submerged end (E, 6)."""
        st = self.strips
        strip_map = np.zeros((0, 3, 6))
        if st.inertia.any():
            proj, vol, ca, _ = self._inertia_parts()
            m3 = self.rho * (vol * (1 + ca))[:, None, None] * proj
            strip_map = np.einsum("sia,sij->sja", self.transform(st.position[st.inertia]), m3)
        cap_map = np.einsum("eia,ei->ea", self.transform(st.cap_position), st.cap_area[:, None] * st.cap_normal) \
            if st.cap_area.size else np.zeros((0, 6))
        return strip_map, cap_map

    @property
    def hydrostatic_stiffness(self) -> NDArray:
        """6×6 restoring of the strip-theory members' buoyancy ``ρ g V`` at their strips (roll and
        pitch ``ρgVz``, the yaw couplings ``−ρgVx``, ``−ρgVy``) and their waterplanes (a point
        area ``πD²/4 / |e_z|`` at each piercing point, its own second moment πD⁴/64 left out), about O
        (x, y, z from O)."""
        st = self.strips
        k = np.zeros((6, 6))
        rg = self.rho * self.g
        o = np.asarray(self.origin, float)
        for (x, y, z), v in zip(st.position[st.inertia] - o, st.volume[st.inertia]):
            k[3, 3] += rg * v * z
            k[4, 4] += rg * v * z
            k[3, 5] -= rg * v * x
            k[4, 5] -= rg * v * y
        for x, y, a in ((x - o[0], y - o[1], a) for x, y, a in st.waterplane):
            k[2, 2] += rg * a
            k[2, 3] += rg * a * y
            k[2, 4] -= rg * a * x
            k[3, 3] += rg * a * y**2
            k[4, 4] += rg * a * x**2
            k[3, 4] -= rg * a * x * y
        k[3, 2], k[4, 2], k[4, 3] = k[2, 3], k[2, 4], k[3, 4]
        return k

    # -- drag -----------------------------------------------------------------------------------
    def fluid_relative_velocity(self, omega: NDArray) -> tuple[NDArray, NDArray]:
        """Per unit amplitude, the incident wave's velocity ``u`` across each strip (C, S, 2) and along
        each end's normal (C, E): :meth:`relative_velocity` of a platform at rest, which depends on the
        frequencies only (a fixed point over the motion computes it once)."""
        st = self.strips
        w = np.atleast_1d(np.asarray(omega, float))
        across = np.einsum("ski,csi->csk", self._bases, fluid_velocity(w, st.position, self.depth, self.g)) \
            if st.position.size else np.zeros((w.size, 0, 2))
        along = np.einsum("ei,cei->ce", st.end_normal, fluid_velocity(w, st.end_position, self.depth, self.g)) \
            if st.end_position.size else np.zeros((w.size, 0))
        return across, along

    def relative_velocity(self, omega: NDArray, rigid_velocity: NDArray,
                          fluid: tuple[NDArray, NDArray] | None = None) -> tuple[NDArray, NDArray]:
        """Per unit amplitude, the relative velocity ``u − T ẋ`` across each strip (C, S, 2) and along
        each end's normal (C, E); ``rigid_velocity`` (C, 6) complex; ``fluid`` the
        :meth:`fluid_relative_velocity` at ``omega`` if already known."""
        w = np.atleast_1d(np.asarray(omega, float))
        xd = np.asarray(rigid_velocity, complex).reshape(w.size, 6)
        across, along = self.fluid_relative_velocity(w) if fluid is None else fluid
        sm, em = self._drag_maps
        return across - np.einsum("ska,ca->csk", sm, xd), along - xd @ em.T

    def current_velocity(self) -> tuple[NDArray, NDArray]:
        """The current's velocity across each strip (S, 2) and along each end's normal (E,)."""
        st = self.strips
        u = np.asarray(self.current, float)
        across = np.einsum("ski,i->sk", self._bases, u) if st.position.size else np.zeros((0, 2))
        return across, st.end_normal @ u if st.end_area.size else np.zeros(0)

    @property
    def quadratic(self) -> NDArray:
        """B_q (6×6) of :attr:`quadratic_damping` (zeros without it)."""
        return np.zeros((6, 6)) if self.quadratic_damping is None else np.asarray(self.quadratic_damping, float)

    def linearise(self, amps: NDArray, omega: NDArray, rigid_velocity: NDArray,
                  fluid: tuple[NDArray, NDArray] | None = None) -> "DragLinearisation":
        """The equivalent linear drag of the strips, the ends and the platform's own quadratic drag
        for the sea of component amplitudes ``amps`` (C,) at ``omega`` [rad/s] and the platform's
        rigid velocity per unit amplitude there (C, 6) (:meth:`drag_coefficients`; ``fluid`` as in
        :meth:`relative_velocity`)."""
        return self.drag_coefficients(amps, *self.relative_velocity(omega, rigid_velocity, fluid), rigid_velocity)

    def drag_coefficients(self, amps: NDArray, across: NDArray, along: NDArray,
                          rigid_velocity: NDArray | None = None) -> "DragLinearisation":
        """The strips' and ends' equivalent linear drag for the sea of component amplitudes ``amps``
        (C,) and their relative velocities per unit amplitude (:meth:`relative_velocity`), about the
        current's mean relative velocity (:attr:`current`; its mean drag with it); with
        :attr:`quadratic_damping`, its ``B_eq = B_q diag(√(8/π) σ_j)`` at the RMS of the rigid
        velocity ``rigid_velocity`` (C, 6) per unit amplitude (module docstring; None: at rest)."""
        st = self.strips
        a2 = 0.5 * np.asarray(amps, float) ** 2
        sig_rigid = np.zeros(6) if rigid_velocity is None else np.sqrt(
            np.einsum("c,ca->a", a2, np.abs(np.asarray(rigid_velocity, complex).reshape(-1, 6)) ** 2))
        rigid = self.quadratic * (SQRT_8_PI * sig_rigid)[None, :]
        cov = np.einsum("c,csk,csl->skl", a2, across, across.conj()).real
        c = 0.5 * self.rho * st.drag * st.diameter * st.length
        sig_end = np.sqrt(np.einsum("c,ce->e", a2, np.abs(along) ** 2))
        ce = 0.5 * self.rho * st.end_drag * st.end_area
        mu_s, mu_e = self.current_velocity()
        if not np.any(self.current):
            b_strip = c[:, None, None] * equivalent_drag(cov)
            b_end = ce * SQRT_8_PI * sig_end
            f_strip, f_end = np.zeros((c.size, 2)), np.zeros(ce.size)
        else:
            bs, fs = equivalent_drag_with_mean(mu_s, cov) if c.size else (np.zeros((0, 2, 2)), np.zeros((0, 2)))
            be, fe = axial_drag_with_mean(mu_e, sig_end)
            b_strip, f_strip = c[:, None, None] * bs, c[:, None] * fs
            b_end, f_end = ce * be, ce * fe
        return DragLinearisation(b_strip, b_end, np.sqrt(np.maximum(np.trace(cov, axis1=1, axis2=2), 0.0)), sig_end,
                                 f_strip, f_end, rigid, sig_rigid)

    def mean_force(self, lin: "DragLinearisation") -> NDArray:
        """(6,) the current's mean drag on the platform, ``Σ Tᵀ P F̄_s`` and the ends' [N, N·m]."""
        if lin.strip_mean is None:
            return np.zeros(6)
        sm, em = self._drag_maps
        return np.einsum("ska,sk->a", sm, lin.strip_mean) + em.T @ lin.end_mean

    @cached_property
    def _bases(self) -> NDArray:
        """(S, 2, 3) :func:`transverse_basis` of the strips' axes (geometry: computed once)."""
        return transverse_basis(self.strips.axis) if self.strips.position.size else np.zeros((0, 2, 3))

    @cached_property
    def _drag_maps(self) -> tuple[NDArray, NDArray]:
        """(S, 2, 6) the transverse components of T at the strips; (E, 6) the normal one at the ends
        (geometry: computed once per model)."""
        st = self.strips
        strip_map = np.einsum("ski,sia->ska", self._bases, self.transform(st.position)) \
            if st.position.size else np.zeros((0, 2, 6))
        end_map = np.einsum("ei,eia->ea", st.end_normal, self.transform(st.end_position)) \
            if st.end_position.size else np.zeros((0, 6))
        return strip_map, end_map

    def damping(self, lin: "DragLinearisation") -> NDArray:
        """6×6 ``Σ Tᵀ P B P T`` of the linearised drag [N·s/m, N·s, N·m·s], with the platform's own
        (``B_eq`` of :attr:`quadratic_damping`)."""
        sm, em = self._drag_maps
        pb = np.einsum("ska,skl->sla", sm, lin.strip).reshape(-1, 6)  # rows (strip, l): the sum over strips as one product
        return pb.T @ sm.reshape(-1, 6) + (em.T * lin.end) @ em + lin.rigid

    def drag_excitation(self, omega: NDArray, lin: "DragLinearisation",
                        fluid: tuple[NDArray, NDArray] | None = None) -> NDArray[np.complex128]:
        """(C, 6) the linearised drag of the fluid's own velocity per unit amplitude, ``Σ Tᵀ P B P u``
        (``fluid`` as in :meth:`relative_velocity`)."""
        across, along = self.fluid_relative_velocity(omega) if fluid is None else fluid
        sm, em = self._drag_maps
        pb = np.einsum("ska,skl->sla", sm, lin.strip).reshape(-1, 6)
        return across.reshape(across.shape[0], -1) @ pb + (along * lin.end) @ em


@dataclass(frozen=True)
class DragLinearisation:
    """Equivalent linear drag of each strip (S, 2, 2) [N·s/m] across its axis and each end (E,)
    along its normal, with the RMS relative speeds they were linearised at [m/s]."""

    strip: NDArray
    end: NDArray
    strip_rms: NDArray
    end_rms: NDArray
    strip_mean: NDArray | None = None
    """(S, 2) the current's mean drag across each strip [N] (None: no current)."""
    end_mean: NDArray | None = None
    """(E,) the same along each end's normal."""
    rigid: NDArray = field(default_factory=lambda: np.zeros((6, 6)))
    """(6, 6) ``B_eq`` of the platform's own quadratic drag about O [N·s/m, N·s, N·m·s] (zeros: none)."""
    rigid_rms: NDArray = field(default_factory=lambda: np.zeros(6))
    """(6,) the RMS rigid velocities it was linearised at [m/s, rad/s]."""

    def largest(self) -> float:
        """The largest coefficient of any strip or end (the scale of :meth:`change`)."""
        return max(float(np.abs(self.strip).max(initial=0.0)), float(np.abs(self.end).max(initial=0.0)), 1e-300)

    def change(self, other: "DragLinearisation", scale: float) -> float:
        """The largest change of any strip's or end's coefficient from ``other``, over ``scale``, or
        of a column of the platform's own ``B_eq`` over that column's largest (whichever is larger)."""
        members = max(float(np.abs(self.strip - other.strip).max(initial=0.0)),
                      float(np.abs(self.end - other.end).max(initial=0.0))) / scale
        col = np.maximum(np.abs(self.rigid).max(axis=0), np.abs(other.rigid).max(axis=0))
        d = np.abs(self.rigid - other.rigid).max(axis=0)
        rigid = float(np.max(np.divide(d, col, out=np.zeros(6), where=col > 0)))
        return max(members, rigid)

    def toward(self, new: "DragLinearisation", relax: float) -> "DragLinearisation":
        """A relaxed step of a fixed-point iteration: the coefficients ``relax`` of the way to ``new``'s,
        with ``new``'s speeds and mean drag."""
        return DragLinearisation(self.strip + relax * (new.strip - self.strip), self.end + relax * (new.end - self.end),
                                 new.strip_rms, new.end_rms, new.strip_mean, new.end_mean,
                                 self.rigid + relax * (new.rigid - self.rigid), new.rigid_rms)


class MemberHydrodynamics(Hydrodynamics):
    """A hydrodynamic source with a hull's members added (module docstring): the added mass, the
    hydrostatics and the excitation of the strip-theory members, the linearised drag's excitation,
    and its damping as :attr:`viscous_damping` (constant in ω, kept apart from the radiation
    damping so that the truth plant's radiation memory is fitted to radiation alone)."""

    def __init__(self, base: Hydrodynamics, model: MorisonModel, lin: DragLinearisation,
                 iterations: int = 0) -> None:
        self.base, self.model, self.linearisation, self.iterations = base, model, lin, iterations
        self.source = base.source
        self.dofs = base.dofs
        self.far_field = getattr(base, "far_field", None)
        self.drift_table = getattr(base, "drift_table", None)
        self._added = model.added_mass
        self._stiff = np.asarray(base.hydrostatic_stiffness, float) + model.hydrostatic_stiffness
        self.viscous_damping = model.damping(lin)
        self.current_force = model.mean_force(lin)
        """(6,) the current's mean drag on the members [N, N·m] (zero without a current)."""

    @property
    def frequency_range(self) -> tuple[float, float]:
        return self.base.frequency_range

    @property
    def hydrostatic_stiffness(self) -> NDArray:
        return self._stiff

    def added_mass(self, omega: float) -> NDArray:
        return np.asarray(self.base.added_mass(omega), float) + self._added

    def radiation_damping(self, omega: float) -> NDArray:
        return self.base.radiation_damping(omega)

    def excitation(self, omega: float) -> NDArray[np.complex128]:
        return np.asarray(self.base.excitation(omega), complex) + self.member_excitation(omega)[0]

    def member_excitation(self, omega) -> NDArray[np.complex128]:
        """(C, 6) the members' part of the excitation: inertia and linearised drag."""
        return self.model.inertia_excitation(omega) + self.model.drag_excitation(omega, self.linearisation)

    def available(self, dofs: tuple[str, ...]) -> None:
        self.base.available(dofs)

    def check_frequency(self, omega: float) -> float:
        return self.base.check_frequency(omega)
