"""Matplotlib figures (PNG, Agg backend, written atomically)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fileio import write_figure_atomic
from ..sea import Partition


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def plot_partition(spectrum, partition: Partition, path: str | Path, highlight: int | None = None) -> Path:
    """The spectrum with its partition edges and centre frequencies (Figs. 3.1–3.2)."""
    plt = _pyplot()
    finite = partition.edges[np.isfinite(partition.edges)]
    top = max(float(finite.max()) * 1.6, float(partition.centres.max()) * 1.5)
    w = np.linspace(1e-3, top, 2000)
    s = spectrum.density(w)
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=120)
    ax.plot(w, s, color="k", lw=1.5, label=f"{getattr(spectrum, 'name', '')} ({spectrum.convention})")
    for k in range(partition.segments):
        lo, hi = partition.edges[k], min(partition.edges[k + 1], top)
        mask = (w >= lo) & (w <= hi)
        ax.fill_between(w[mask], s[mask], alpha=0.35 if highlight == k + 1 else 0.15,
                        color=f"C{k % 10}")
        ax.axvline(partition.centres[k], color=f"C{k % 10}", ls="--", lw=0.8)
    for e in finite[1:]:
        ax.axvline(e, color="0.4", lw=0.6)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("S(ω) [m²·s/rad]")
    ax.set_title(f"{partition.kind.replace('_', '-')} partition, M = {partition.segments} "
                 "(dashed: centre frequencies Ω_i)")
    ax.legend()
    ax.set_xlim(0, top)
    fig.tight_layout()
    out = write_figure_atomic(fig, path)
    plt.close(fig)
    return out


def plot_overlay(t, series, path, title: str, ylabel: str) -> Path:
    """Time histories overlaid on one axis; ``series`` is ``[(y, label, colour, width), …]``."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9, 4), dpi=110)
    for y, label, colour, width in series:
        ax.plot(t, y, color=colour, lw=width, label=label)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    fig.tight_layout()
    out = write_figure_atomic(fig, path)
    plt.close(fig)
    return out


def plot_time_history(t, uncontrolled, controlled, path, title: str, ylabel: str) -> Path:
    """Uncontrolled and controlled responses overlaid (Figs. 5.10–5.27)."""
    series = [] if uncontrolled is None else [(uncontrolled, "uncontrolled", "0.45", 0.9)]
    return plot_overlay(t, series + [(controlled, "controlled", "C3", 0.9)], path, title, ylabel)


def plot_estimate(t, measured, estimated, path, title: str, ylabel: str) -> Path:
    """Measured (noisy) against estimated velocity of one sensor."""
    return plot_overlay(t, [(measured, "measured (with noise)", "0.6", 0.6),
                            (estimated, "estimated (observer)", "C0", 1.0)], path, title, ylabel)


def plot_hydrodynamics(hydro, dofs: tuple[str, ...], centre: float, outdir: Path) -> list[Path]:
    """Damping and excitation curves like Figs. 5.3–5.8 (only those the data define)."""
    from ..conventions import RIGID_DOFS

    plt = _pyplot()
    lo, hi = hydro.frequency_range
    w = np.linspace(max(lo, 1e-3), min(hi, 1.3), 400)
    i = {d: RIGID_DOFS.index(d) for d in RIGID_DOFS}
    curves = [
        ("fig_5_3_surge_damping.png", "Longitudinal potential damping C_xx (Fig. 5.3)", "C_xx [N·s/m]",
         lambda x: hydro.radiation_damping(x)[i["surge"], i["surge"]], "surge"),
        ("fig_5_5_surge_pitch_damping.png", "Coupled potential damping C_xψ (Fig. 5.5)", "C_xψ [N·s]",
         lambda x: hydro.radiation_damping(x)[i["surge"], i["pitch"]], "pitch"),
        ("fig_5_6_pitch_damping.png", "Pitch potential damping C_ψψ (Fig. 5.6)", "C_ψψ [N·m·s]",
         lambda x: hydro.radiation_damping(x)[i["pitch"], i["pitch"]], "pitch"),
        ("fig_5_7_surge_excitation.png", "Longitudinal wave-excited force |F_x|/h (Fig. 5.7)", "|F_x|/h [N/m]",
         lambda x: abs(hydro.excitation(x)[i["surge"]]), "surge"),
        ("fig_5_8_pitch_excitation.png", "Wave-excited pitching moment |M_ψ|/h (Fig. 5.8)", "|M_ψ|/h [N·m/m]",
         lambda x: abs(hydro.excitation(x)[i["pitch"]]), "pitch"),
    ]
    if "heave" in dofs:
        curves.insert(1, ("fig_5_4_heave_damping.png", "Vertical potential damping C_zz (Fig. 5.4)", "C_zz [N·s/m]",
                          lambda x: hydro.radiation_damping(x)[i["heave"], i["heave"]], "heave"))
    out = []
    for name, title, ylabel, fn, _dof in curves:
        y = np.array([fn(x) for x in w])
        fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
        ax.plot(w, y, color="k")
        ax.axvline(centre, color="C3", ls="--", lw=0.8, label=f"Ω = {centre:.4f} rad/s")
        ax.set_xlabel("ω [rad/s]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title}, source: {hydro.source}")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        out.append(write_figure_atomic(fig, outdir / name))
        plt.close(fig)
    return out
