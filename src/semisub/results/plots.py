"""Matplotlib figures.

Every plot function draws into the ``ax`` it is given, or into a new
:class:`matplotlib.figure.Figure` (not pyplot's: no backend is selected, no global figure list
grows, a notebook's inline backend is left alone), and returns the Figure; :func:`save_figure`
writes a PNG atomically.  Only the CLI chooses a backend.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..conventions import RIGID_DOFS
from ..fileio import write_figure_atomic
from ..sea import Partition


def new_axes(ax: Axes | None = None, figsize: tuple[float, float] = (8, 4.5), dpi: int = 110) -> tuple[Figure, Axes]:
    """``(figure, axes)``: the given axes' figure, or a new stand-alone Figure with one Axes.

    Parameters
    ----------
    ax : matplotlib Axes or None
    figsize : (width, height) [in]; dpi : int

    Returns
    -------
    (Figure, Axes)
    """
    if ax is not None:
        return ax.figure, ax  # type: ignore[return-value]
    fig = Figure(figsize=figsize, dpi=dpi)
    return fig, fig.subplots()


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Lay out and write ``fig`` as PNG, atomically (write to a temporary name, then rename)."""
    fig.tight_layout()
    return write_figure_atomic(fig, path)


def plot_partition(spectrum, partition: Partition, highlight: int | None = None, ax: Axes | None = None) -> Figure:
    """The spectrum with its partition edges and centre frequencies (Figs. 3.1–3.2).

    Parameters
    ----------
    spectrum : Spectrum; partition : Partition
    highlight : int or None  the segment to shade darker.
    ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax, (8, 4.5), 120)
    finite = partition.edges[np.isfinite(partition.edges)]
    top = max(float(finite.max()) * 1.6, float(partition.centres.max()) * 1.5)
    w = np.linspace(1e-3, top, 2000)
    s = spectrum.density(w)
    ax.plot(w, s, color="k", lw=1.5, label=f"{getattr(spectrum, 'name', '')} ({spectrum.convention})")
    for k in range(partition.segments):
        lo, hi = partition.edges[k], min(partition.edges[k + 1], top)
        mask = (w >= lo) & (w <= hi)
        ax.fill_between(w[mask], s[mask], alpha=0.35 if highlight == k + 1 else 0.15,
                        color=f"C{k % 10}")
        ax.axvline(partition.centres[k], color=f"C{k % 10}", ls="--", lw=1.6 if highlight == k + 1 else 0.8)
        if partition.centres[k] < top:
            ax.text(partition.centres[k], 1.02, f"{k + 1}", transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=8, color=f"C{k % 10}",
                    fontweight="bold" if highlight == k + 1 else "normal")
    for e in finite[1:]:
        ax.axvline(e, color="0.4", lw=0.6)
        if e < top:
            ax.text(e, 0.97, f"{e:.3g}", transform=ax.get_xaxis_transform(), rotation=90, ha="right",
                    va="top", fontsize=7, color="0.3")
    if highlight is not None:
        lo, hi = partition.edges[highlight - 1], partition.edges[highlight]
        ax.plot([], [], color=f"C{(highlight - 1) % 10}", lw=6, alpha=0.5,
                label=f"segment {highlight} (designed): {lo:.3g}–{hi:.3g} rad/s, Ω = {partition.centres[highlight - 1]:.4g}")
    ax.set_xlabel("ω [rad/s]  (grey lines: segment edges; numbers on top: segments)")
    ax.set_ylabel("S(ω) [m²·s/rad]")
    ax.set_title(f"{partition.kind.replace('_', '-')} partition, M = {partition.segments} "
                 "(dashed: centre frequencies Ω_i)", pad=14)
    legend_below(ax, ncol=1)
    ax.set_xlim(0, top)
    return fig


def plot_overlay(t, series, title: str, ylabel: str, ax: Axes | None = None) -> Figure:
    """Time histories overlaid on one axis; ``series`` is ``[(y, label, colour, width), …]``.

    Parameters
    ----------
    t : (K,) [s]; series : list of (y, label, colour, line width)
    title, ylabel : str
    ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax, (9, 4), 110)
    for y, label, colour, width in series:
        ax.plot(t, y, color=colour, lw=width, label=label)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    legend_below(ax)
    return fig


def legend_below(ax: Axes, ncol: int | None = None) -> None:
    """The legend under the axes, outside the data (it hides no peak)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False,
                  ncol=ncol or min(len(handles), 4), fontsize=8)


def plot_time_history(t, uncontrolled, controlled, title: str, ylabel: str, ax: Axes | None = None) -> Figure:
    """Uncontrolled and controlled responses overlaid (Figs. 5.10–5.27).

    Parameters
    ----------
    t : (K,) [s]; uncontrolled : (K,) or None; controlled : (K,)
    title, ylabel : str; ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    series = [] if uncontrolled is None else [(uncontrolled, "uncontrolled", "0.45", 0.9)]
    return plot_overlay(t, series + [(controlled, "controlled", "C3", 0.9)], title, ylabel, ax)


def plot_estimate(t, measured, estimated, title: str, ylabel: str, ax: Axes | None = None) -> Figure:
    """Measured (noisy) against estimated velocity of one sensor.

    Parameters
    ----------
    t : (K,) [s]; measured, estimated : (K,)
    title, ylabel : str; ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    return plot_overlay(t, [(measured, "measured (with noise)", "0.6", 0.6),
                            (estimated, "estimated (observer)", "C0", 1.0)], title, ylabel, ax)


def hydrodynamic_curves(hydro, dofs: tuple[str, ...]) -> list[tuple[str, str, str, object]]:
    """``(file name, title, y label, ω ↦ value)`` of Figs. 5.3–5.8 that the model's DOFs define."""
    i = {d: RIGID_DOFS.index(d) for d in RIGID_DOFS}
    curves = [
        ("fig_5_3_surge_damping.png", "Longitudinal potential damping C_xx (Fig. 5.3)", "C_xx [N·s/m]",
         lambda x: hydro.radiation_damping(x)[i["surge"], i["surge"]], ("surge",)),
        ("fig_5_4_heave_damping.png", "Vertical potential damping C_zz (Fig. 5.4)", "C_zz [N·s/m]",
         lambda x: hydro.radiation_damping(x)[i["heave"], i["heave"]], ("heave",)),
        ("fig_5_5_surge_pitch_damping.png", "Coupled potential damping C_xψ (Fig. 5.5)", "C_xψ [N·s]",
         lambda x: hydro.radiation_damping(x)[i["surge"], i["pitch"]], ("surge", "pitch")),
        ("fig_5_6_pitch_damping.png", "Pitch potential damping C_ψψ (Fig. 5.6)", "C_ψψ [N·m·s]",
         lambda x: hydro.radiation_damping(x)[i["pitch"], i["pitch"]], ("pitch",)),
        ("fig_5_7_surge_excitation.png", "Longitudinal wave-excited force |F_x|/h (Fig. 5.7)", "|F_x|/h [N/m]",
         lambda x: abs(hydro.excitation(x)[i["surge"]]), ("surge",)),
        ("fig_5_8_pitch_excitation.png", "Wave-excited pitching moment |M_ψ|/h (Fig. 5.8)", "|M_ψ|/h [N·m/m]",
         lambda x: abs(hydro.excitation(x)[i["pitch"]]), ("pitch",)),
    ]
    return [(n, t, y, f) for n, t, y, f, need in curves if all(d in dofs for d in need)]


def plot_hydrodynamic_curve(hydro, fn, title: str, ylabel: str, centre: float, ax: Axes | None = None) -> Figure:
    """One coefficient against ω over the data's range, the segment's centre Ω marked.

    Parameters
    ----------
    hydro : Hydrodynamics; fn : callable ω ↦ value
    title, ylabel : str; centre : float [rad/s]; ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax, (7, 4), 110)
    lo, hi = hydro.frequency_range
    w = np.linspace(max(lo, 1e-3), min(hi, 1.3), 400)
    ax.plot(w, [fn(x) for x in w], color="k")
    ax.axvline(centre, color="C3", ls="--", lw=0.8, label=f"Ω = {centre:.4f} rad/s")
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title}, source: {hydro.source}")
    ax.grid(alpha=0.3)
    legend_below(ax)
    return fig


def plot_hydrodynamics(hydro, dofs: tuple[str, ...], centre: float, outdir: Path) -> list[Path]:
    """Write the damping and excitation curves like Figs. 5.3–5.8 (only those the DOFs define).

    Parameters
    ----------
    hydro : Hydrodynamics; dofs : tuple of str
    centre : float [rad/s]; outdir : Path

    Returns
    -------
    list of Path
    """
    return [save_figure(plot_hydrodynamic_curve(hydro, fn, title, ylabel, centre), outdir / name)
            for name, title, ylabel, fn in hydrodynamic_curves(hydro, dofs)]
