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
from .tables import COEFFICIENTS, SOURCE_LABELS, coefficient


def new_axes(ax: Axes | None = None, figsize: tuple[float, float] = (8, 4.5), dpi: int = 110) -> tuple[Figure, Axes]:
    """``(figure, axes)``: the given axes' figure, or a new stand-alone Figure with one Axes.

    Parameters
    ----------
    ax : matplotlib Axes or None
    figsize : (width, height) [in]
    dpi : int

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
    spectrum : Spectrum
    partition : Partition
    highlight : int or None
        the segment to shade darker.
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
    t : (K,) [s]
    series : list of (y, label, colour, line width)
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
    t : (K,) [s]
    uncontrolled : (K,) or None
    controlled : (K,)
    title, ylabel : str
    ax : matplotlib Axes or None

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
    t : (K,) [s]
    measured, estimated : (K,)
    title, ylabel : str
    ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    return plot_overlay(t, [(measured, "measured (with noise)", "0.6", 0.6),
                            (estimated, "estimated (observer)", "C0", 1.0)], title, ylabel, ax)


def plot_coefficient(primary, entry, *, other=None, centres=(), designed: float | None = None,
                     ax: Axes | None = None) -> Figure:
    """One hydrodynamic coefficient against ω: the model's source solid, a second source dashed
    beside it (BEM beside the fitted curves, or the reverse), the segment centres marked and the
    designed segment's Ω in red; a coefficient spanning decades on a log axis.

    Parameters
    ----------
    primary : Hydrodynamics
        the source the model uses.
    entry : one item of :data:`COEFFICIENTS`
    other : Hydrodynamics or None
    centres : sequence of float [rad/s]
    designed : float or None [rad/s]
    ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    _, title, unit, kind, which = entry
    ranges = [h.frequency_range for h in (primary, other) if h is not None]
    w = np.linspace(max(min(r[0] for r in ranges), 1e-3), max(r[1] for r in ranges), 400)
    fig, ax = new_axes(ax, (7, 4), 110)
    drawn = []
    for h, style in ((primary, "k-"), (other, "C3--")):
        if h is None:
            continue
        y = np.array([np.nan if (v := coefficient(h, kind, which, x)) is None else v for x in w])
        if np.isfinite(y).any():
            ax.plot(w, y, style, label=SOURCE_LABELS.get(h.source, h.source))
            drawn.append(y[np.isfinite(y)])
    for k, c in enumerate(centres):
        ax.axvline(c, color="0.7", lw=0.6, label="segment centres Ω_i" if k == 0 else None)
    if designed is not None:
        ax.axvline(designed, color="C3", ls=":", lw=1.0, label=f"designed segment, Ω = {designed:.4f} rad/s")
    y = np.concatenate(drawn) if drawn else np.array([])
    if y.size and y.min() > 0 and np.mean(y < y.max() / 50) > 0.25:
        # a coefficient spanning decades (pitch damping) is flat on a linear axis over much of ω
        ax.set_yscale("log")
        ax.set_ylim(bottom=max(y.min(), y.max() * 1e-4) / 1.5)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel(f"{title.split(',')[0]} [{unit}]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    legend_below(ax, ncol=2)
    return fig


def plot_coefficients(primary, folder: Path, *, other=None, dofs: tuple[str, ...] = RIGID_DOFS,
                      centres=(), designed: float | None = None) -> list[Path]:
    """Write one PNG per coefficient of :data:`COEFFICIENTS` whose DOFs are all in ``dofs`` and
    which either source defines (see :func:`plot_coefficient`).

    Parameters
    ----------
    primary, other : Hydrodynamics (other may be None)
    folder : Path
    dofs : tuple of str
    centres : sequence of float [rad/s]
    designed : float or None [rad/s]

    Returns
    -------
    list of Path
    """
    out = []
    for entry in COEFFICIENTS:
        name, _, _, kind, which = entry
        if not all(d in dofs for d in which):
            continue
        lo, hi = primary.frequency_range
        probe = np.linspace(max(lo, 1e-3), hi, 5)
        if not any(coefficient(h, kind, which, x) is not None for h in (primary, other) if h is not None
                   for x in probe):
            continue
        fig = plot_coefficient(primary, entry, other=other, centres=centres, designed=designed)
        out.append(save_figure(fig, folder / f"{name}.png"))
    return out
