"""Plain-data tables for the CLI, JSON and reports (no printing here)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..conventions import RIGID_DOFS
from ..modal import ModalBasis
from ..pipeline import SegmentModel
from ..reference import TABLE_5_2_OPEN_LOOP


def sorted_pairs(values: Sequence[complex]) -> list[list[float]]:
    """``[re, im]`` pairs sorted by |im| then re (the JSON convention of the CLI)."""
    vals = sorted((complex(v) for v in values), key=lambda z: (round(abs(z.imag), 12), z.real, z.imag))
    return [[float(v.real), float(v.imag)] for v in vals]


def relative_difference(value: complex, reference: complex) -> float:
    """``|value − ref| / |ref|``; the absolute difference when ref = 0."""
    ref = abs(reference)
    return float(abs(value - reference) / ref) if ref > 0 else float(abs(value - reference))


def matches_dissertation_layout(basis: ModalBasis) -> bool:
    """True when the model has Table 5.2's 11 modes (2 rigid DOFs, 4 beam elements)."""
    kinds = [(m.mode_class, m.kind) for m in basis.modes]
    expected = [("rigid", "real")] * 2 + [("rigid", "complex")] + [("elastic", "complex")] * 8
    return kinds == expected


def is_dissertation_model(model: SegmentModel) -> bool:
    """True when the model is Chapter 5's case: Table 5.2's layout, segment 2 of six equal-energy
    segments of the Hs = 4 m Bretschneider sea in the dissertation's convention, on the
    dissertation's own (fitted, Section 5.1) hydrodynamic coefficients.  Table 5.2 describes that
    case only: another segment (segment 5: "755 %") or sea is not compared with it."""
    sea = model.settings.sea
    return (matches_dissertation_layout(model.basis) and getattr(model.hydro, "source", "fitted") == "fitted"
            and model.partition.kind == "equal_energy" and model.partition.segments == 6 and model.segment == 2
            and sea.spectrum == "bretschneider" and sea.convention == "dissertation"
            and abs(sea.significant_wave_height - 4.0) < 1e-12)


def mode_rows(basis: ModalBasis, reference: Sequence[complex] | None = TABLE_5_2_OPEN_LOOP,
              eigenvalues: Sequence[complex] | None = None) -> list[dict[str, Any]]:
    """One row per mode: label, class, kind, λ, |λ|, ζ and (if comparable) Table 5.2.

    Parameters
    ----------
    basis : ModalBasis
    reference : sequence of complex or None
        Table 5.2's column to compare with.
    eigenvalues : sequence of complex or None
        per mode; None: the open loop.

    Returns
    -------
    list of dict
    """
    use_ref = reference is not None and matches_dissertation_layout(basis)
    rows = []
    for k, m in enumerate(basis.modes):
        lam = complex(eigenvalues[k]) if eigenvalues is not None else m.eigenvalue
        mag = abs(lam)
        row: dict[str, Any] = {
            "mode": m.label,
            "class": m.mode_class,
            "kind": m.kind,
            "dominant_dof": m.dominant_dof,
            "eigenvalue": [lam.real, lam.imag],
            "natural_frequency": mag,
            "damping_ratio": (-lam.real / mag) if mag > 0 else None,
            "rigid_fraction": m.rigid_fraction,
        }
        if use_ref:
            ref = complex(reference[k])  # type: ignore[index]
            row["dissertation"] = [ref.real, ref.imag]
            row["relative_difference"] = relative_difference(lam, ref)
        rows.append(row)
    return rows


def modes_summary(model: SegmentModel) -> dict[str, Any]:
    """The ``semisub modes --json`` object."""
    b = model.basis
    blocks = b.p_blocks()
    norm = lambda a: float(np.linalg.norm(a)) if a.size else 0.0  # noqa: E731
    return {
        "segment": model.segment,
        "segments": model.partition.segments,
        "center_frequency": model.omega,
        "wave_amplitude": model.amplitude,
        "dofs": list(model.eom.dof_names),
        "eigenvalues": sorted_pairs(b.eigenvalues),
        "modes": mode_rows(b, TABLE_5_2_OPEN_LOOP if is_dissertation_model(model) else None),
        "p_norms": {k: norm(v) for k, v in blocks.items()},
        "p12_relative": norm(blocks["P12"]) / max(norm(blocks["P11"]), 1e-300),
        "p32_relative": norm(blocks["P32"]) / max(norm(blocks["P31"]), 1e-300),
        "residuals": b.residuals,
    }


def spectrum_summary(model_partition, spectrum) -> dict[str, Any]:
    """The ``semisub spectrum --json`` object."""
    p = model_partition
    edges = [float(e) if np.isfinite(e) else None for e in p.edges]
    return {
        "spectrum": getattr(spectrum, "name", type(spectrum).__name__),
        "convention": spectrum.convention,
        "total_energy": float(spectrum.total_energy),
        "partition": p.kind,
        "segments": p.segments,
        "edges": edges,
        "center_frequencies": [float(c) for c in p.centres],
        "energies": [float(e) for e in p.energies],
        "amplitudes": [float(a) for a in p.amplitudes],
    }


def beam_convergence(cfg, counts: Sequence[int], count: int) -> dict[str, Any]:
    """Clamped-base FE frequencies of the configured superstructure for several element counts.

    The exact Euler–Bernoulli frequencies are given beside them when they apply (a uniform beam
    without tip body, gravity or mass dampers); otherwise the finest count is the reference of the errors.

    Parameters
    ----------
    cfg : Config
    counts : sequence of int
        element counts.
    count : int
        frequencies compared.

    Returns
    -------
    dict
    """
    from scipy import linalg

    from ..errors import ModelError
    from ..pipeline import build_beam, check_buckling
    from ..structure import cantilever_frequencies

    s = cfg.superstructure
    uniform = (not s.sections and not s.tip_mass and not any(s.tip_inertia) and not s.gravity
               and not s.mass_dampers)
    cfgs = {n: cfg.model_copy(update={"superstructure": s.model_copy(update={"elements": n})}) for n in counts}
    beams = {n: build_beam(c) for n, c in cfgs.items()}
    check_buckling(cfgs[max(counts)], beams[max(counts)])  # a buckled tower has no frequencies to give
    freqs = {}
    for n, b in beams.items():
        lam = linalg.eigh(b.stiffness, b.mass, eigvals_only=True)
        if lam[0] <= 0:
            raise ModelError(f"superstructure with {n} elements has a stiffness that is not positive definite "
                             f"(ω² = {lam[0]:.3g}): its weight buckles it at that mesh; stiffen the tower or lighten "
                             "superstructure.tip_mass")
        freqs[n] = np.sqrt(lam)[:count]
    finest = max(counts)
    if uniform:
        exact = [float(e) for e in cantilever_frequencies(count, s.length, s.bending_stiffness, s.mass_per_length)]
    else:
        exact = [float(e) for e in freqs[finest]] + [None] * (count - freqs[finest].size)
    rows = []
    for n in counts:
        w = [float(x) for x in freqs[n]] + [None] * (count - freqs[n].size)
        errs = [float(abs(x - e) / e) if x is not None and e else None for x, e in zip(w, exact)]
        rows.append({"elements": n, "frequencies": w, "frequencies_hz": [x / (2 * np.pi) if x is not None else None
                                                                        for x in w],
                     "relative_errors": errs})
    b = beams[finest]
    return {"length": b.length, "bending_stiffness": b.bending_stiffness, "mass_per_length": b.mass_per_length,
            "tower_mass": float(b.total_mass - (b.tip.mass if b.tip else 0.0)),
            "tip_mass": float(b.tip.mass) if b.tip else 0.0, "gravity": b.gravity, "uniform": uniform,
            "reference": "Euler–Bernoulli" if uniform else f"{finest} elements",
            "exact": exact, "rows": rows}


def in_degrees(value: float | None, unit: str) -> str:
    """``value`` with its unit, and in degrees beside a radian (``0.04392 rad (2.52°)``): SI in the
    data files, degrees for the reader."""
    if value is None:
        return "—"
    if unit in ("rad", "rad/s"):
        return f"{value:.4g} ({np.degrees(value):.3g}°{'/s' if unit == 'rad/s' else ''})"
    return f"{value:.4g}"


def md_cell(text: str) -> str:
    """Text for a Markdown table cell: a literal ``|`` (as in ``|F_x|``) escaped."""
    return str(text).replace("|", "\\|")


COEFFICIENTS: tuple[tuple[str, str, str, str, Any], ...] = (
    ("fig_5_3_surge_damping", "C_xx, surge radiation damping (Fig. 5.3)", "N·s/m", "radiation_damping", ("surge", "surge")),
    ("fig_5_4_heave_damping", "C_zz, heave radiation damping (Fig. 5.4)", "N·s/m", "radiation_damping", ("heave", "heave")),
    ("fig_5_5_surge_pitch_damping", "C_xψ, surge–pitch radiation damping (Fig. 5.5)", "N·s", "radiation_damping", ("surge", "pitch")),
    ("fig_5_6_pitch_damping", "C_ψψ, pitch radiation damping (Fig. 5.6)", "N·m·s", "radiation_damping", ("pitch", "pitch")),
    ("fig_5_7_surge_excitation", "|F_x|/h, surge excitation (Fig. 5.7)", "N/m", "excitation", ("surge",)),
    ("fig_5_8_pitch_excitation", "|M_ψ|/h, pitch excitation (Fig. 5.8)", "N·m/m", "excitation", ("pitch",)),
    ("added_mass_surge", "M_axx, surge added mass", "kg", "added_mass", ("surge", "surge")),
    ("added_mass_surge_pitch", "M_axψ, surge–pitch added mass", "kg·m", "added_mass", ("surge", "pitch")),
    ("added_mass_pitch", "M_aψψ, pitch added mass", "kg·m²", "added_mass", ("pitch", "pitch")),
)
"""``(file stem, title, unit, kind, DOFs)`` of the hydrodynamic coefficients drawn and tabulated:
the damping and excitation of Figs. 5.3–5.8 and the added mass (constant in Section 5.1)."""

SOURCE_LABELS = {"fitted": "fitted (Eqs. 5.1–5.2, Table 5.1 hull)", "bem": "BEM (Capytaine)",
                 "file": "tabulated (hydrodynamics.file)", "wamit": "WAMIT (hydrodynamics.file)"}


def coefficient(h, kind: str, which: tuple[str, ...], omega: float) -> float | None:
    """One coefficient of ``h`` at ω (excitation as a magnitude), or None where the source does
    not define it (outside its frequency range, or a DOF the fitted curves do not have).

    Parameters
    ----------
    h : Hydrodynamics
    kind, which : the entry of :data:`COEFFICIENTS`.
    omega : float [rad/s]

    Returns
    -------
    float or None
    """
    i = {d: k for k, d in enumerate(RIGID_DOFS)}
    if getattr(h, "source", "") == "fitted" and any(d not in ("surge", "pitch") for d in which):
        return None
    try:
        if kind == "excitation":
            return float(abs(h.excitation(omega)[i[which[0]]]))
        return float(getattr(h, kind)(omega)[i[which[0]], i[which[1]]])
    except Exception:  # noqa: BLE001 - outside a source's range
        return None


def signed_percent(change: float) -> str:
    """A relative change as a signed percentage, with a true minus sign (``−3.2 %``, ``+1.0 %``)."""
    return f"{100 * change:+.1f} %".replace("-", "−")
