"""Outputs of ``semisub evaluate``: Dataset, figures and the report."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from scipy import signal

from .._version import __version__
from ..conventions import dof_long_name, dof_unit, force_unit, velocity_unit
from ..evaluate import Evaluation
from .plots import new_axes, save_figure

LABELS = {"uncontrolled": "uncontrolled", "single_segment": "single-segment IMSC",
          "all_segments": "all-segment IMSC (dissertation)", "whole_sea": "whole-sea IMSC",
          "lqg": "centralised LQG", "h2": "H2 bound"}


def evaluation_dataset(e: Evaluation, cfg_json: str) -> xr.Dataset:
    """Every strategy's records (strategy × time) with units and long names."""
    strategies = list(e.displacement)
    data, attrs = {}, {}
    for k, dof in enumerate(e.dof_names):
        for kind, rec, unit in (("", e.displacement, dof_unit(dof)), ("_velocity", e.velocity, velocity_unit(dof))):
            data[f"{dof}{kind}"] = (("strategy", "time"), np.stack([rec[s][k] for s in strategies]))
            attrs[f"{dof}{kind}"] = {"units": unit, "long_name": f"{dof_long_name(dof)} {'velocity' if kind else 'displacement'} on the truth plant"}
        data[f"control_force_{dof}"] = (("strategy", "time"), np.stack([e.force[s][k] for s in strategies]))
        attrs[f"control_force_{dof}"] = {"units": force_unit(dof), "long_name": f"control force on {dof}"}
        if k < e.truth.n_rigid:
            data[f"wave_force_{dof}"] = (("time",), e.wave_force[k])
            attrs[f"wave_force_{dof}"] = {"units": force_unit(dof), "long_name": f"truth wave excitation on {dof}"}
    ds = xr.Dataset(data, coords={"time": e.t, "strategy": strategies})
    ds["time"].attrs.update(units="s", long_name="time")
    ds["strategy"].attrs.update(long_name="control strategy (same sea, same noise)")
    for name, a in attrs.items():
        ds[name].attrs.update(a)
    ds.attrs.update({"title": "semisub whole-spectrum evaluation on the Cummins truth plant",
                     "semisub_version": __version__, "config_json": cfg_json,
                     "metrics_json": json.dumps(e.metrics)})
    return ds


def plot_response_psd(e: Evaluation, dof: str, ax=None):
    """Welch spectra of one DOF's response under every strategy (two half-record Hann segments).

    Parameters
    ----------
    e : Evaluation; dof : str; ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax, (8, 4.5), 110)
    k = e.dof_names.index(dof)
    dt = e.t[1] - e.t[0]
    top = 0.0
    for s, rec in e.displacement.items():
        if not np.all(np.isfinite(rec[k])):
            continue
        # two half-overlapping Hann segments of half the record: Δω ≈ 4π/duration
        f, p = signal.welch(rec[k], fs=1 / dt, nperseg=max(16, rec[k].size // 2))
        ax.semilogy(2 * np.pi * f, p / (2 * np.pi), label=LABELS[s])
        top = max(top, float(np.max(p / (2 * np.pi))))
    ax.set_xlim(0, 3.0)
    if top > 0:
        ax.set_ylim(top * 1e-8, top * 3)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel(f"PSD of {dof} [{dof_unit(dof)}²·s/rad]")
    ax.set_title(f"Response spectrum of {dof_long_name(dof)}")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def plot_response_time(e: Evaluation, dof: str, ax=None):
    """One DOF's time history under every strategy.

    Parameters
    ----------
    e : Evaluation; dof : str; ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax, (9, 4), 110)
    k = e.dof_names.index(dof)
    for s, rec in e.displacement.items():
        if np.all(np.isfinite(rec[k])):
            ax.plot(e.t, rec[k], lw=0.8, label=LABELS[s])
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(f"{dof} [{dof_unit(dof)}]")
    ax.set_title(f"{dof_long_name(dof)} on the truth plant")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    return fig


def plot_filter_bank(e: Evaluation, ax=None):
    """Gain of each segment's measurement filter."""
    fig, ax = new_axes(ax, (8, 4.5), 110)
    w = np.linspace(0.01, 2.0, 800)
    for f in e.controller.filters:
        ax.plot(w, np.abs(f.response(w, e.t[1] - e.t[0])), label=f"segment {f.segment} ({f.btype})")
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("|gain|")
    ax.set_title("Measurement filter bank (one filter per segment)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def plot_controller_response(e: Evaluation, ax=None):
    """The all-segment controller's force per measured velocity of the same rigid DOF."""
    fig, ax = new_axes(ax, (8, 4.5), 110)
    wf = np.linspace(0.02, 3.0, 400)
    fr = e.controller.frequency_response(wf)
    sens = list(e.controller.sensors)
    names = e.dof_names
    for dof in names[: e.truth.n_rigid]:
        if dof in sens:
            ax.semilogy(wf, np.abs(fr[:, names.index(dof), sens.index(dof)]), label=f"{dof}: force per measured {dof} velocity")
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("|F/w| [N·s/m, N·m·s/rad]")
    ax.set_title("All-segment controller frequency response")
    ax.grid(alpha=0.3)
    ax.legend()
    return fig


def plot_rms_reductions(e: Evaluation, ax=None):
    """Bar chart of every strategy's RMS reduction of the rigid DOFs and the first beam nodes."""
    fig, ax = new_axes(ax, (9, 4.5), 110)
    names = e.dof_names
    show = list(names[: e.truth.n_rigid]) + [d for d in ("q1", "q2", "q5", "q6") if d in names]
    strategies = [s for s in e.displacement if s != "uncontrolled"]
    width = 0.8 / max(len(strategies), 1)
    for j, s in enumerate(strategies):
        red = e.metrics["strategies"][s]["rms_reduction"]
        vals = [100 * (red[d] if red[d] is not None and np.isfinite(red[d]) else np.nan) for d in show]
        ax.bar(np.arange(len(show)) + j * width, vals, width, label=LABELS[s])
    ax.set_xticks(np.arange(len(show)) + width * (len(strategies) - 1) / 2, show)
    ax.axhline(50, color="k", ls="--", lw=0.8, label="dissertation: about 50 %")
    ax.set_ylabel("RMS reduction [%]")
    ax.set_title("RMS reduction on the truth plant")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    return fig


def evaluation_figures(e: Evaluation, folder: Path) -> list[Path]:
    """Write the PSDs, time histories, the filter bank, the controller response and the RMS bars.

    Parameters
    ----------
    e : Evaluation
    folder : path

    Returns
    -------
    list of Path  the PNGs written.
    """
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for dof in [d for d in list(e.dof_names[: e.truth.n_rigid]) + ["q1"] if d in e.dof_names]:
        out.append(save_figure(plot_response_psd(e, dof), folder / f"psd_{dof}.png"))
        out.append(save_figure(plot_response_time(e, dof), folder / f"time_{dof}.png"))
    out.append(save_figure(plot_filter_bank(e), folder / "filter_bank.png"))
    out.append(save_figure(plot_controller_response(e), folder / "controller_frequency_response.png"))
    out.append(save_figure(plot_rms_reductions(e), folder / "rms_reductions.png"))
    return out


def render_evaluation_report(e: Evaluation) -> str:
    """The comparison table and what it says."""
    m = e.metrics
    st = m["strategies"]
    names = e.dof_names
    L = ["# semisub: the whole spectrum on an independent truth plant\n",
         f"Truth plant: Cummins equation, radiation memory fitted by a state space of order "
         f"{m['radiation_fit']['order']} (R² kernel {m['radiation_fit']['r2_kernel']:.5f}, damping "
         f"{m['radiation_fit']['r2_damping']:.5f}, added mass {m['radiation_fit']['r2_added_mass']:.5f}); "
         f"sea: {len(e.sea_frequencies)} random-phase components {e.sea_frequencies[0]:.3g}–"
         f"{e.sea_frequencies[-1]:.3g} rad/s; {e.t[-1]:.0f} s at T = {e.t[1] - e.t[0]:.3g} s. "
         f"Segments controlled: {m['segments']}; single-segment demonstration: segment {m['single_segment']}.\n",
         "## Filters (their phase lag enters the loop)\n",
         "| segment | band [rad/s] | type | gain at Ω_i | phase lag at Ω_i |", "|---|---|---|---|---|"]
    for f in m["filters"]:
        up = "∞" if f["upper"] is None else f"{f['upper']:.4f}"
        L.append(f"| {f['segment']} | {f['lower']:.4f} – {up} | {f['type']} | {f['gain_at_centre']:.3f} | {f['phase_lag_at_centre_deg']:.1f}° |")
    L.append(f"\nAll-segment controller: one discrete LTI system of {m['controller_states']} states "
             f"(filters, observers and gains of {len(m['segments'])} segments), spectral radius "
             f"{m['controller_eigenvalues_max_abs']:.6f}. Its least damped eigenvalues (continuous "
             "equivalents log z/T, 1/s): "
             + ", ".join(f"{a:.4g} ± {b:.4g}i" for a, b in m["controller_least_damped"][:8]) + ".\n")
    fr = m["controller_frequency_response"]
    keys = [k for k in fr if k != "omega"]
    L.append("Controller frequency response, force per measured velocity of the same DOF "
             "(|F/w|; N·s/m, N·m·s/rad):\n")
    L.append("| ω [rad/s] | " + " | ".join(keys) + " |")
    L.append("|---|" + "---|" * len(keys))
    for i, w in enumerate(fr["omega"]):
        L.append(f"| {w:.3g} | " + " | ".join(f"{fr[k][i]:.4g}" for k in keys) + " |")
    L.append("")
    L.append("## Results\n")
    cols = [d for d in names if d in ("surge", "pitch", "q1", "q2", "q5", "q6")]
    L.append("| strategy | stability margin [1/s] | " + " | ".join(f"RMS {d} (reduction)" for d in cols)
             + " | max q1 | RMS F_x [N] | peak F_x [N] | RMS M_ψ [N·m] | mean power [W] |")
    L.append("|---|---|" + "---|" * len(cols) + "---|---|---|---|---|")
    for s, r in st.items():
        cells = []
        for d in cols:
            red = r["rms_reduction"][d]
            cells.append(f"{r['rms'][d]:.4g} ({'—' if red is None or not np.isfinite(red) else f'{100 * red:.1f} %'})")
        L.append(f"| {LABELS[s]} | {r['stability_margin']:.3g} | " + " | ".join(cells)
                 + f" | {r['max'].get('q1', float('nan')):.4g} | {r['force_rms']['surge']:.4g} | {r['force_peak']['surge']:.4g} "
                   f"| {r['force_rms']['pitch']:.4g} | {r['power_mean']:.4g} |")
    L.append("\n## What the numbers say\n")
    single, allseg = st["single_segment"], st["all_segments"]
    worse = [d for d in cols if allseg["rms_reduction"][d] is not None and single["rms_reduction"][d] is not None
             and allseg["rms_reduction"][d] < single["rms_reduction"][d]]
    if worse:
        L.append(f"The summed all-segment controller does **worse** than the single-segment one on "
                 f"{', '.join(worse)}. Each segment's observer sees only its band: the lightly damped "
                 "pitch resonance (≈ 0.24 rad/s on the BEM model) and the beam's free vibration lie "
                 "outside most bands, and where they pass (segment 1's low-pass, the last segment's "
                 "high-pass) they pass with a large phase lag (table above), so the summed damping of "
                 "those modes is lower than the single unfiltered controller's. A second cause: each "
                 "segment's observer models only its own segment's force, while the plant receives the "
                 "sum. A fix: let one segment (the one whose band holds a mode's resonance, or one "
                 "unfiltered path) own each mode's control and observation, and use the band filters "
                 "only for the wave-frequency force estimates.\n")
    else:
        L.append("The summed all-segment controller does at least as well as the single-segment one on "
                 "every DOF shown.\n")
    for s, r in st.items():
        if r["stability_margin"] < -1e-9:
            w = m["least_stable_frequency"][s]
            L.append(f"{LABELS[s]}: the closed loop on the truth plant is not asymptotically stable: "
                     f"margin {r['stability_margin']:.3g} 1/s (growth time {-1 / r['stability_margin']:.3g} s) "
                     f"for an eigenvalue at {w:.4g} rad/s. The truth plant has no structural damping, so "
                     "modes the controller disturbs but does not damp can be pushed just across; over the "
                     "run the growth is negligible, but it is a genuine spillover instability on this "
                     "plant, not a numerical one.\n")
    return "\n".join(L) + "\n"
