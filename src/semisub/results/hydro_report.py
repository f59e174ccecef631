"""`semisub hydro`: BEM coefficients against the fitted curves (Figs. 5.3–5.8) and a table."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..conventions import RIGID_DOFS
from .plots import legend_below, new_axes, save_figure
from .tables import md_cell
from ..hydro.coefficients import Hydrodynamics

I = {d: k for k, d in enumerate(RIGID_DOFS)}

COEFFICIENTS: tuple[tuple[str, str, str, str, Any], ...] = (
    ("fig_5_3_surge_damping", "C_xx, surge radiation damping (Fig. 5.3)", "N·s/m", "radiation_damping", ("surge", "surge")),
    ("fig_5_4_heave_damping", "C_zz, heave radiation damping (Fig. 5.4)", "N·s/m", "radiation_damping", ("heave", "heave")),
    ("fig_5_5_surge_pitch_damping", "C_xψ, surge–pitch radiation damping (Fig. 5.5)", "N·s", "radiation_damping", ("surge", "pitch")),
    ("fig_5_6_pitch_damping", "C_ψψ, pitch radiation damping (Fig. 5.6)", "N·m·s", "radiation_damping", ("pitch", "pitch")),
    ("fig_5_7_surge_excitation", "|F_x|/h, surge excitation (Fig. 5.7)", "N/m", "excitation", "surge"),
    ("fig_5_8_pitch_excitation", "|M_ψ|/h, pitch excitation (Fig. 5.8)", "N·m/m", "excitation", "pitch"),
    ("added_mass_surge", "M_axx, surge added mass", "kg", "added_mass", ("surge", "surge")),
    ("added_mass_surge_pitch", "M_axψ, surge–pitch added mass", "kg·m", "added_mass", ("surge", "pitch")),
    ("added_mass_pitch", "M_aψψ, pitch added mass", "kg·m²", "added_mass", ("pitch", "pitch")),
)


def coefficient(h: Hydrodynamics, kind: str, which, omega: float) -> float | None:
    """One coefficient of ``h`` at ω, or None where the source does not define it.

    Parameters
    ----------
    h : Hydrodynamics
    kind, which : the entry of :data:`COEFFICIENTS`.
    omega : float [rad/s]

    Returns
    -------
    float or None
    """
    try:
        if kind == "excitation":
            if getattr(h, "source", "") == "fitted" and which not in ("surge", "pitch"):
                return None
            return float(abs(h.excitation(omega)[I[which]]))
        if getattr(h, "source", "") == "fitted" and ("heave" in which or "yaw" in which) and kind == "radiation_damping":
            return None
        m = getattr(h, kind)(omega)
        return float(m[I[which[0]], I[which[1]]])
    except Exception:  # noqa: BLE001 - outside a source's range
        return None


def comparison_table(bem: Hydrodynamics, fitted: Hydrodynamics, omegas) -> list[dict[str, Any]]:
    """Every coefficient at the given frequencies from both sources, with the ratio.

    Parameters
    ----------
    bem, fitted : Hydrodynamics
    omegas : sequence of float [rad/s]

    Returns
    -------
    list of dict
    """
    rows = []
    for name, title, unit, kind, which in COEFFICIENTS:
        for w in omegas:
            b, f = coefficient(bem, kind, which, w), coefficient(fitted, kind, which, w)
            rows.append({"coefficient": title, "unit": unit, "omega": float(w), "bem": b, "fitted": f,
                         "ratio": (b / f) if (b is not None and f not in (None, 0.0)) else None})
    return rows


def plot_comparison(bem: Hydrodynamics, fitted: Hydrodynamics, folder: Path, centres) -> list[Path]:
    """One PNG per coefficient: BEM against the fitted curve, segment centres marked.

    Parameters
    ----------
    bem, fitted : Hydrodynamics
    folder : Path
    centres : sequence of float [rad/s]

    Returns
    -------
    list of Path
    """
    lo, hi = bem.frequency_range
    w = np.linspace(lo, hi, 300)
    out = []
    for name, title, unit, kind, which in COEFFICIENTS:
        yb = np.array([coefficient(bem, kind, which, x) for x in w], dtype=float)
        yf = [coefficient(fitted, kind, which, x) for x in w]
        fig, ax = new_axes(None, (7, 4), 110)
        ax.plot(w, yb, "k-", label="BEM (Capytaine)")
        if any(v is not None for v in yf):
            ax.plot(w, [np.nan if v is None else v for v in yf], "C3--", label="fitted (Section 5.1)")
        for k, c in enumerate(centres):
            ax.axvline(c, color="0.7", lw=0.6, label="segment centres Ω_i" if k == 0 else None)
        finite = yb[np.isfinite(yb) & (yb > 0)]
        if finite.size and np.all(yb[np.isfinite(yb)] >= 0) and finite.max() > 100 * np.median(finite):
            ax.set_yscale("log")  # a coefficient spanning decades (pitch damping) is flat on a linear axis
        ax.set_xlabel("ω [rad/s]")
        ax.set_ylabel(f"[{unit}]")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        legend_below(ax, ncol=3)
        out.append(save_figure(fig, folder / f"{name}.png"))
    return out


def render_hydro_report(rows, info: dict[str, Any]) -> str:
    """Markdown: mesh, cache and the table at the segment centres."""
    L = ["# semisub: BEM hydrodynamics against the fitted curves\n",
         f"Mesh: {info['faces']} panels (panel size {info['panel_size']} m), displaced volume "
         f"{info['volume']:.1f} m³ (exact {info['exact_volume']:.1f} m³; Table 5.1: 105,500 m³); "
         f"water depth {info['water_depth']} m; {info['frequencies']} frequencies "
         f"{info['omega_min']:.3g}–{info['omega_max']:.3g} rad/s; "
         f"{'loaded from the cache' if info['from_cache'] else 'solved'} (`{info['cache']}`). "
         f"Reciprocity defect of the raw BEM matrices: added mass {info['symmetry']['added_mass']:.2e}, "
         f"damping {info['symmetry']['radiation_damping']:.2e} (symmetrised before use).\n",
         f"Hydrostatic stiffness about O: heave {info['k_heave']:.4g} N/m (fitted 8.24e6), pitch "
         f"{info['k_pitch']:.4g} N·m/rad (fitted 3.1e9).\n",
         "## How to read this report\n",
         "- **BEM**: Capytaine's boundary-element solution on the mesh above; **fitted**: the "
         "dissertation's curves of Eqs. (5.1)–(5.2), defined for ω ≤ 0.834 rad/s (beyond, '—').",
         "- **BEM/fitted** is the ratio at each segment centre Ω_i; 1 is agreement. Excitation is "
         "per unit wave amplitude h (|F_x|/h, |M_ψ|/h).",
         "- The reciprocity defect measures how far the raw BEM matrices are from symmetric (a "
         "mesh-convergence indicator); irregular frequencies of the mesh show as isolated spikes.\n",
         "| coefficient | unit | ω [rad/s] | BEM | fitted | BEM/fitted |", "|---|---|---|---|---|---|"]
    for r in rows:
        f = "—" if r["fitted"] is None else f"{r['fitted']:.4g}"
        q = "—" if r["ratio"] is None else f"{r['ratio']:.3f}"
        b = "—" if r["bem"] is None else f"{r['bem']:.4g}"
        L.append(f"| {md_cell(r['coefficient'])} | {r['unit']} | {r['omega']:.5f} | {b} | {f} | {q} |")
    return "\n".join(L) + "\n"
