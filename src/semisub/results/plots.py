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
