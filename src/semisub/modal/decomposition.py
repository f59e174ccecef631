r"""Right and left eigenvectors and the real biorthonormal modal form (Section 4.2).

For ``ẋ = A x`` (Eq. 2.44) the right and left eigenproblems ``A x = λ x`` (Eq. 4.2) and
``Aᵀ y = λ y`` (Eq. 4.3) are combined into real modal matrices (Eq. 4.6)

.. math:: X = [a_1 \cdots a_p \;\; a_{p+1}\; b_{p+1} \cdots], \qquad
          Y^T X = I,\quad Y^T A X = \Lambda          \qquad (4.6)-(4.7)

with ``Λ`` block diagonal: ``α_r`` for real modes and ``[[α, ω], [−ω, α]]`` for complex pairs
``λ = α ± iω`` (Eq. 4.8), and ``P = L⁻ᵀX``, ``Q = L⁻ᵀY`` (Eq. 4.12).  With the normalisation
``yᵀx = 2`` of Eq. (4.4), ``Y = [½c_1 … c_{p+1}, −d_{p+1} …]`` is exactly ``X⁻ᵀ``; we compute it
so, which gives the biorthonormality to round-off for any well-conditioned A.

Conventions (``docs/conventions.md``):

* each complex eigenvector is rotated so that its displacement half is real in the
  least-squares sense (``θ = ½ arg Σ φ_k²``, errata on Eq. 4.51), then scaled so that
  ``xᴴx = 2``; real eigenvectors so that ``xᵀx = 2`` (Table 5.4's 1.4142 for the surge
  zero mode); the largest displacement entry is made positive;
* a mode is *rigid* when the mass-weighted displacement of its rigid DOFs exceeds that of the
  beam DOFs, *elastic* otherwise;
* modes are ordered rigid-real, rigid-complex, elastic-real, elastic-complex, each by
  increasing |λ| (Table 5.2's order), and numbered 1.. within their class.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from ..dynamics.statespace import FirstOrderModel
from ..errors import ModalError

ModeClass = Literal["rigid", "elastic"]
ModeKind = Literal["real", "complex"]

DEFECTIVE_CONDITION = 1e8
"""Eigenvalue condition number ``1/|yᴴx|`` (unit x, y) above which A is treated as defective."""


@dataclass(frozen=True)
class Mode:
    """One modal block of Λ (Eq. 4.8).

    Attributes
    ----------
    index : int
        0-based position among all modes (Table 5.2 row order).
    mode_class : {"rigid", "elastic"}
    number : int
        1-based number within its class (used by configs: ``rigid 3``, ``elastic 1``).
    kind : {"real", "complex"}
    eigenvalue : complex
        λ (Im ≥ 0 for complex pairs; the pair is λ, λ̄).
    columns : slice
        Columns of X (and entries of z) belonging to the mode.
    rigid_fraction : float
        Mass-weighted share of the rigid DOFs in the displacement shape.
    condition : float
        Eigenvalue condition number 1/|yᴴx| for unit x, y.
    dominant_dof : str or None
        Rigid modes: the rigid DOF with the largest mass-weighted share |φ_d|² M_dd of the
        displacement shape (so that ``mode = "pitch"`` names the pitch mode whatever other DOFs
        the model keeps).
    """

    index: int
    mode_class: ModeClass
    number: int
    kind: ModeKind
    eigenvalue: complex
    columns: slice
    rigid_fraction: float
    condition: float
    dominant_dof: str | None = None

    @property
    def label(self) -> str:
        """E.g. ``"rigid 3"``."""
        return f"{self.mode_class} {self.number}"

    @property
    def size(self) -> int:
        """1 for real, 2 for complex modes."""
        return self.columns.stop - self.columns.start

    @property
    def natural_frequency(self) -> float:
        """|λ| [rad/s]."""
        return float(abs(self.eigenvalue))

    @property
    def damping_ratio(self) -> float:
        """ζ = −Re λ/|λ| (NaN for λ = 0)."""
        mag = abs(self.eigenvalue)
        return float(-self.eigenvalue.real / mag) if mag > 0 else float("nan")

    @property
    def block(self) -> NDArray[np.float64]:
        """Λ_r of Eq. (4.8)."""
        a, w = self.eigenvalue.real, self.eigenvalue.imag
        if self.kind == "real":
            return np.array([[a]])
        return np.array([[a, w], [-w, a]])


@dataclass(frozen=True)
class ModalBasis:
    """Real modal form of one segment's state space.

    Attributes
    ----------
    x, y : (2N, 2N)
        real modal matrices X, Y (Eq. 4.6).
    lam : (2N, 2N)
        block-diagonal Λ (Eq. 4.8), built from the eigenvalues.
    p, q : (2N, 2N)
        P = L⁻ᵀX, Q = L⁻ᵀY (Eq. 4.12).
    modes : tuple of Mode
    residuals : dict
        ``biorthonormality`` ‖YᵀX − I‖, ``diagonalisation`` ‖(YᵀAX − Λ)V‖/‖A‖,
        ``reconstruction`` ‖(XΛYᵀ − A)V‖/‖A‖ (max-abs norms; V four random unit-variance vectors, an
        O(n²) check that a wrong basis fails as surely as the dense O(n³) product), ``condition`` cond(X).
    n_dof, n_rigid : int
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    lam: NDArray[np.float64]
    p: NDArray[np.float64]
    q: NDArray[np.float64]
    modes: tuple[Mode, ...]
    residuals: dict[str, float]
    n_dof: int
    n_rigid: int

    @property
    def eigenvalues(self) -> NDArray[np.complex128]:
        """All 2N eigenvalues, pairs as (λ, λ̄), in mode order."""
        out: list[complex] = []
        for m in self.modes:
            out.extend([m.eigenvalue] if m.kind == "real" else [m.eigenvalue, m.eigenvalue.conjugate()])
        return np.array(out)

    def match_eigenvalues(self, values: NDArray) -> NDArray[np.complex128]:
        """Eigenvalues of a modified system (closed loop, observer), one per open-loop
        eigenvalue, in mode order: each open-loop λ takes its nearest remaining value."""
        return _greedy_match(self.eigenvalues, np.asarray(values, complex))

    def with_block_eigenvalues(self, columns: list[int], block: NDArray) -> NDArray[np.complex128]:
        """The 2N eigenvalues, in mode order, of ``Λ + E`` whose perturbation E is non-zero only
        in the columns ``columns`` (or only in those rows): such a matrix is block triangular,
        its eigenvalues are those of ``block = (Λ + E)[columns, columns]`` and the open-loop ones
        of every other mode.  ``columns`` must hold whole modes.

        Each eigenvalue of the block goes to the mode whose modal coordinates carry most of its
        participation factors ``p_kj = |l̄_kj r_kj|/|lⱼᴴ rⱼ|`` (left and right eigenvectors together,
        as for a perturbation in the columns (a control) so in the rows (an observer); an assignment
        that maximises the total share, one slot per coordinate), not to the nearest open-loop
        eigenvalue: a strong design can move one mode's eigenvalue next
        to another's (the OC4 pitch mode controlled onto the heave frequency), and the nearest
        value would then swap the two modes' labels.  Within a pair the member with Im ≥ 0 comes
        first, as in :attr:`eigenvalues`."""
        out = self.eigenvalues.astype(complex)
        cols = list(columns)
        if not cols:
            return out
        values, left, right = linalg.eig(np.asarray(block), left=True, right=True)
        scale = np.sum(left.conj() * right, axis=0)  # lᴴr of each eigenvalue
        scale = np.where(np.abs(scale) > 0, scale, 1.0)
        participation = np.abs(left.conj() * right / scale)  # p_kj = |l̄_kj r_kj / lⱼᴴrⱼ|
        out[cols] = _assign_by_vectors(self.modes, cols, out[cols], values, participation)
        return out

    def find(self, label: str) -> Mode:
        """The mode a configuration label names: ``"rigid N"``, ``"elastic N"``, or a rigid DOF
        (``"pitch"``: the rigid mode that DOF dominates; of several, e.g. the zero and the
        decaying surge mode of an unmoored platform, the one with the largest |λ|)."""
        parts = label.split()
        if len(parts) == 2 and parts[0] in ("rigid", "elastic") and parts[1].isascii() and parts[1].isdigit():
            return self.mode(parts[0], int(parts[1]))
        same = [m for m in self.modes if m.dominant_dof == label]
        if not same:
            have = ", ".join(f"{m.label} ({m.dominant_dof})" for m in self.modes if m.mode_class == "rigid")
            raise ModalError(f"mode {label!r} does not exist: no rigid mode is dominated by {label}; "
                             f"the rigid modes are {have}")
        return max(same, key=lambda m: (abs(m.eigenvalue), -m.index))

    def mode(self, mode_class: str, number: int) -> Mode:
        """The mode ``number`` (1-based) of ``mode_class``; raises naming what exists."""
        same = [m for m in self.modes if m.mode_class == mode_class]
        for m in same:
            if m.number == number:
                return m
        raise ModalError(
            f"mode {mode_class} {number!r} does not exist: this model has {len(same)} "
            f"{mode_class} mode(s), numbered 1..{len(same)}"
        )

    @property
    def rigid_columns(self) -> slice:
        """Columns of the rigid-platform modes (subscript 1 of Eqs. 4.18–4.20)."""
        n = sum(m.size for m in self.modes if m.mode_class == "rigid")
        return slice(0, n)

    @property
    def elastic_columns(self) -> slice:
        """Columns of the elastic modes (subscript 2 of Eqs. 4.18–4.20)."""
        return slice(self.rigid_columns.stop, self.x.shape[1])

    def p_blocks(self) -> dict[str, NDArray[np.float64]]:
        """Sub-blocks P11 … P42 of Eq. (4.20).

        Rows: rigid velocities (1), elastic velocities (2), rigid displacements (3), elastic
        displacements (4); columns: rigid modes (1), elastic modes (2).
        """
        n, nr = self.n_dof, self.n_rigid
        rows = {"1": slice(0, nr), "2": slice(nr, n), "3": slice(n, n + nr), "4": slice(n + nr, 2 * n)}
        cols = {"1": self.rigid_columns, "2": self.elastic_columns}
        return {f"P{r}{c}": self.p[rows[r], cols[c]] for r in rows for c in cols}


def _conditions_from_basis(modes, x: NDArray, y: NDArray) -> NDArray[np.float64]:
    """Each mode's eigenvalue condition number ``‖l‖‖r‖/|lᴴr|`` from the real biorthonormal basis
    (YᵀX = I): a real mode's ``‖y‖‖x‖``; a pair's, with ``r = x_re + i x_im`` and
    ``l = (y_re + i y_im)/2`` (so ``lᴴr = 1``), ``√(‖y_re‖² + ‖y_im‖²) √(‖x_re‖² + ‖x_im‖²) / 2``: the
    left eigenvectors LAPACK would have given, from X⁻¹ computed anyway (∞ where X is singular)."""
    out = np.empty(len(modes))
    for k, m in enumerate(modes):
        cols = x[:, m.columns], y[:, m.columns]
        nx, ny = (float(np.sqrt(np.sum(c**2))) for c in cols)
        out[k] = nx * ny / (2.0 if m.kind == "complex" else 1.0)
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(out), out, np.inf)


def _describe(ss: FirstOrderModel, vec: NDArray) -> str:
    n = ss.eom.n_dof
    disp = np.abs(vec[n:])
    return ss.eom.dof_names[int(np.argmax(disp))]


def _greedy_match(reference: NDArray, values: NDArray) -> NDArray[np.complex128]:
    """For each reference value in turn, the nearest of the values not yet taken."""
    pool = np.asarray(values, complex).copy()
    free = np.ones(pool.size, bool)
    out = np.empty(len(reference), complex)
    for i, lam in enumerate(np.asarray(reference, complex)):
        d = np.where(free, np.abs(pool - lam), np.inf)
        k = int(np.argmin(d))
        out[i] = pool[k]
        free[k] = False
    return out


def _assign_by_vectors(modes, cols: list[int], reference: NDArray, values: NDArray,
                       weights: NDArray) -> NDArray[np.complex128]:
    """The eigenvalues ``values`` (their participation ``weights`` ≥ 0 over the modal coordinates
    ``cols``, one column each) in the slots of ``cols``: each goes to a coordinate of the mode
    holding the largest share of its weight (:func:`scipy.optimize.linear_sum_assignment` over the
    slots), then, within each mode, nearest to its open-loop values (``reference``)."""
    from scipy.optimize import linear_sum_assignment

    owner = np.empty(len(cols), int)
    for k, c in enumerate(cols):
        owner[k] = next(i for i, m in enumerate(modes) if m.columns.start <= c < m.columns.stop)
    energy = np.asarray(weights, float)
    energy = energy / np.maximum(energy.sum(axis=0, keepdims=True), 1e-300)
    share = np.zeros((len(cols), len(values)))  # slot k (of mode owner[k]) × eigenvalue j
    for k in range(len(cols)):
        share[k] = energy[owner == owner[k]].sum(axis=0)
    slot, which = linear_sum_assignment(-share)
    taken = np.empty(len(cols), complex)
    taken[slot] = values[which]
    # a conjugate pair has equal shares everywhere: keep its members in one mode
    for k in range(len(cols)):
        z = taken[k]
        if z.imag <= 0:
            continue
        mate = np.flatnonzero(owner == owner[k])
        if np.any(np.isclose(taken[mate], z.conjugate(), rtol=1e-12, atol=0)):
            continue
        j = int(np.argmin(np.abs(taken - z.conjugate())))
        free = [m for m in mate if m != k and not np.isclose(taken[m], z, rtol=1e-12, atol=0)]
        if free:
            taken[free[0]], taken[j] = taken[j], taken[free[0]]
    out = np.empty(len(cols), complex)
    for i in np.unique(owner):
        k = np.flatnonzero(owner == i)
        out[k] = _greedy_match(reference[k], taken[k])
    return out


def _refuse_defective(ss: FirstOrderModel, w: NDArray, vr: NDArray, cond: NDArray) -> None:
    bad = np.flatnonzero(~np.isfinite(cond) | (cond > DEFECTIVE_CONDITION))
    if bad.size:
        shown = ", ".join(f"{w[k].real:.6g}{w[k].imag:+.6g}i" for k in bad[:4])
        dofs = sorted({_describe(ss, vr[:, k]) for k in bad})
        raise ModalError(
            f"state matrix A is defective or ill-conditioned at ω = {ss.omega:.6g} rad/s: "
            f"eigenvalues {shown} (condition > {DEFECTIVE_CONDITION:.0e}) involve DOF(s) "
            f"{', '.join(dofs)}: an unmoored DOF with zero stiffness needs damping > 0 for a "
            "modal basis; use hydrodynamics with radiation damping at this frequency "
            "(hydrodynamics.source = 'bem'), or add a mooring stiffness to that DOF"
        )


def _normalised(v: NDArray, lam: complex, n: int) -> NDArray[np.complex128]:
    """The eigenvector in the phase and scale conventions of the module docstring."""
    v = v.astype(complex)
    phi = v[n:]  # displacement half: L is the identity there (Eq. 2.43)
    if lam.imag > 0:
        v = v * np.exp(-0.5j * np.angle(np.sum(phi**2)))
    else:
        v = v.real.astype(complex)
    phi = v[n:]
    if phi.real[int(np.argmax(np.abs(phi.real)))] < 0:
        v = -v
    return v * np.sqrt(2.0) / np.linalg.norm(v)


def _classified_modes(ss: FirstOrderModel, w: NDArray, vr: NDArray, cond: NDArray) -> tuple[list[Mode], NDArray]:
    """Modes in Table 5.2's order and the real modal matrix X (Eq. 4.6a)."""
    n, nr = ss.eom.n_dof, ss.eom.n_rigid
    m_rr = ss.eom.mass[:nr, :nr]
    m_qq = ss.eom.mass[nr:, nr:]
    kept = np.flatnonzero(w.imag >= 0)  # a conjugate partner is handled with its λ (LAPACK pairs them exactly)
    # the kinetic energy in the rigid and the elastic DOFs of each mode shape, all modes in one
    # product (their ratio does not depend on the eigenvector's scale or phase)
    phi = vr[n:, kept]
    er = np.abs(np.einsum("ik,ik->k", phi[:nr].conj(), m_rr @ phi[:nr]))
    eq = np.abs(np.einsum("ik,ik->k", phi[nr:].conj(), m_qq @ phi[nr:])) if n > nr else np.zeros(kept.size)
    entries = []
    for j, k in enumerate(kept):
        lam = complex(w[k])
        v = _normalised(vr[:, k], lam, n)
        frac = float(er[j] / (er[j] + eq[j])) if er[j] + eq[j] > 0 else 1.0
        cls: ModeClass = "rigid" if frac >= 0.5 else "elastic"
        kind: ModeKind = "real" if lam.imag == 0 else "complex"
        share = np.abs(v[n:][:nr]) ** 2 * np.diag(m_rr)
        dom = ss.eom.dof_names[int(np.argmax(share))] if cls == "rigid" and nr else None
        entries.append((cls, kind, lam, v, frac, float(cond[k]), dom))
    order = {("rigid", "real"): 0, ("rigid", "complex"): 1, ("elastic", "real"): 2, ("elastic", "complex"): 3}
    entries.sort(key=lambda e: (order[(e[0], e[1])], abs(e[2]), e[2].real))
    cols: list[NDArray] = []
    modes: list[Mode] = []
    counters = {"rigid": 0, "elastic": 0}
    for idx, (cls, kind, lam, v, frac, c, dom) in enumerate(entries):
        counters[cls] += 1
        start = len(cols)
        cols.extend([v.real] if kind == "real" else [v.real, v.imag])
        modes.append(Mode(idx, cls, counters[cls], kind, lam, slice(start, len(cols)), frac, c, dom))
    return modes, np.column_stack(cols)


def modal_basis(ss: FirstOrderModel) -> ModalBasis:
    """Compute the real biorthonormal modal form of ``ss.a`` (Eqs. 4.2–4.12).

    Parameters
    ----------
    ss : FirstOrderModel

    Returns
    -------
    ModalBasis

    Raises
    ------
    ModalError
        If A is defective or too ill-conditioned (an eigenvalue condition number above
        :data:`DEFECTIVE_CONDITION`), naming the eigenvalues and the DOFs involved; e.g. an
        unmoored rigid DOF with neither stiffness nor damping gives a double zero eigenvalue
        with a single eigenvector.
    """
    a = ss.a
    w, vr = linalg.eig(a, left=False, right=True)  # the left vectors come with Y = X⁻ᵀ (Eq. 4.6b)
    modes, x = _classified_modes(ss, w, vr, np.full(w.size, np.nan))
    if x.shape != a.shape:
        raise ModalError(f"modal matrix X has shape {x.shape} but should be {a.shape}")
    try:
        y = linalg.inv(x).T
    except linalg.LinAlgError:
        y = np.full(a.shape, np.inf)  # a singular X: defective, refused below
    cond = _conditions_from_basis(modes, x, y)
    _refuse_defective(ss, np.array([m.eigenvalue for m in modes]),
                      np.array([x[:, m.columns.start] for m in modes]).T, cond)
    from dataclasses import replace

    modes = [replace(m, condition=float(c)) for m, c in zip(modes, cond)]
    lam_mat = linalg.block_diag(*[m.block for m in modes])
    scale = max(np.max(np.abs(a)), np.finfo(float).tiny)
    probe = np.random.default_rng(0).standard_normal((a.shape[0], 4))  # reconstruction on 4 vectors
    residuals = {
        "biorthonormality": float(np.max(np.abs(y.T @ x - np.eye(a.shape[0])))),
        "diagonalisation": float(np.max(np.abs(y.T @ (a @ (x @ probe)) - lam_mat @ probe))
                                 / (scale * np.max(np.abs(probe)))),
        "reconstruction": float(np.max(np.abs(x @ (lam_mat @ (y.T @ probe)) - a @ probe))
                                / (scale * np.max(np.abs(probe)))),
        "condition": float(np.linalg.norm(x) * np.linalg.norm(y)),  # Frobenius: ≥ the 2-norm condition
    }
    return ModalBasis(x=x, y=y, lam=lam_mat, p=ss.to_physical(x), q=ss.to_physical(y), modes=tuple(modes),
                      residuals=residuals, n_dof=ss.eom.n_dof, n_rigid=ss.eom.n_rigid)
