"""`semisub hydro`: the table and report of BEM coefficients against the fitted curves (its figures: `results.plots.plot_coefficients`)."""

from __future__ import annotations

from typing import Any

from ..hydro.coefficients import Hydrodynamics
from .tables import COEFFICIENTS, coefficient, md_cell


def comparison_table(bem: Hydrodynamics, fitted: Hydrodynamics | None, omegas) -> list[dict[str, Any]]:
    """Every coefficient at the given frequencies from both sources, with the ratio (``fitted`` None:
    the BEM alone, ``fitted`` and ``ratio`` None in every row).

    Parameters
    ----------
    bem : Hydrodynamics
    fitted : Hydrodynamics or None
    omegas : sequence of float [rad/s]

    Returns
    -------
    list of dict
    """
    rows = []
    for name, title, unit, kind, which in COEFFICIENTS:
        for w in omegas:
            b = coefficient(bem, kind, which, w)
            f = None if fitted is None else coefficient(fitted, kind, which, w)
            rows.append({"coefficient": title, "unit": unit, "omega": float(w), "bem": b, "fitted": f,
                         "ratio": (b / f) if (b is not None and f not in (None, 0.0)) else None})
    return rows


def render_hydro_report(rows, info: dict[str, Any], figures: list[str] | None = None) -> str:
    """Markdown: mesh, cache, the table at the segment centres and the ``figures`` written (PNG
    names under ``figures/``)."""
    ours = info.get("table_5_1_hull", True)
    L = ["# semisub: BEM hydrodynamics" + (" against the fitted curves" if ours else " of the configured hull") + "\n",
         f"Mesh: {info['faces']} panels (panel size {info['panel_size']} m) and "
         + (f"a lid of {info['lid_faces']} panels on the interior waterplane (no irregular frequencies)"
            if info.get("lid_faces") else "no lid (hydrodynamics.bem_lid = false: irregular frequencies may show)")
         + f", displaced volume {info['volume']:.1f} m³ (exact {info['exact_volume']:.1f} m³"
         + ("; Table 5.1: 105,500 m³" if ours else "") + "); "
         f"water depth {info['water_depth']} m; {info['frequencies']} frequencies "
         f"{info['omega_min']:.3g}–{info['omega_max']:.3g} rad/s; "
         f"{'loaded from the cache' if info['from_cache'] else 'solved'} (`{info['cache']}`). "
         f"Reciprocity defect of the raw BEM matrices: added mass {info['symmetry']['added_mass']:.2e}, "
         f"damping {info['symmetry']['radiation_damping']:.2e} (symmetrised before use).\n",
         f"Hydrostatic stiffness about O: heave {info['k_heave']:.4g} N/m"
         + (" (fitted 8.24e6)" if ours else "") + f", pitch {info['k_pitch']:.4g} N·m/rad"
         + (" (fitted 3.1e9)" if ours else "") + ".\n",
         "## How to read this report\n"]
    if ours:
        L += ["- **BEM**: Capytaine's boundary-element solution on the mesh above; **fitted**: the "
              "dissertation's curves of Eqs. (5.1)–(5.2), defined for ω ≤ 0.834 rad/s (beyond, '—').",
              "- **BEM/fitted** is the ratio at each segment centre Ω_i; 1 is agreement. Excitation is "
              "per unit wave amplitude h (|F_x|/h, |M_ψ|/h)."]
    else:
        L += ["- **BEM**: Capytaine's boundary-element solution on the mesh above, at each segment centre Ω_i. "
              "The dissertation's fitted curves (Eqs. 5.1–5.2) describe the Table 5.1 hull, not this one, so "
              "nothing is set beside it. Excitation is per unit wave amplitude h."]
    L += ["- The reciprocity defect measures how far the raw BEM matrices are from symmetric (a "
          "mesh-convergence indicator). Without a lid, irregular frequencies of the boundary-integral "
          "equation show as isolated spikes; the lid removes them.\n"]
    L += (["| coefficient | unit | ω [rad/s] | BEM | fitted | BEM/fitted |", "|---|---|---|---|---|---|"] if ours
          else ["| coefficient | unit | ω [rad/s] | BEM |", "|---|---|---|---|"])
    for r in rows:
        f = "—" if r["fitted"] is None else f"{r['fitted']:.4g}"
        q = "—" if r["ratio"] is None else f"{r['ratio']:.3f}"
        b = "—" if r["bem"] is None else f"{r['bem']:.4g}"
        L.append(f"| {md_cell(r['coefficient'])} | {r['unit']} | {r['omega']:.5f} | {b} |"
                 + (f" {f} | {q} |" if ours else ""))
    if figures:
        L.append("\n## Figures\n")
        L.append("Each coefficient against ω, " + ("the BEM solid and the fitted curves dashed" if ours else "the BEM")
                 + ", the segment centres marked: " + ", ".join(f"`figures/{f}`" for f in figures) + ".")
    return "\n".join(L) + "\n"
