"""Outputs of ``semisub evaluate``: Dataset, figures and the report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import signal

from .._version import __version__
from ..conventions import dof_long_name, dof_unit, force_unit, velocity_unit
from ..evaluate import Evaluation
from ..fileio import write_figure_atomic
from .dataset import units_by_dof
from .plots import legend_below, new_axes, save_figure

LABELS = {"uncontrolled": "uncontrolled", "single_segment": "single-segment IMSC",
          "all_segments": "all-segment IMSC (dissertation)", "whole_sea": "whole-sea IMSC",
          "lqg": "centralised LQG", "h2": "H2 bound"}


UNSTABLE = "NaN where the loop is unstable on the truth plant (no steady state)"


def _nan(x: float | None) -> float:
    return np.nan if x is None else float(x)


def statistics_dataset(e: Evaluation) -> xr.Dataset:
    """The evaluation's numbers as typed variables over (strategy, quantity, effort point): the exact
    frequency-domain RMS at the default effort, its time-domain check, the reductions, every force,
    the margins and H2 costs, the trade-off curves and the equal-effort comparison (what
    ``summary.json`` holds, with units and long names)."""
    m = e.metrics
    st = m["strategies"]
    strategies = list(st)
    names = list(e.dof_names)
    rigid = names[: e.truth.n_rigid]
    quantities = list(st["uncontrolled"]["frequency_domain"]["performance"])
    q_units = "; ".join(f"{q}: {quantity_label(q, e.dof_names)[1]}" for q in quantities)
    fd = {s: st[s]["frequency_domain"] for s in strategies}
    curves = m["tradeoff"]
    points = max([len(c["effort_scale"]) for c in curves.values()] + [0])

    def curve(s: str, pick) -> list[float]:
        c = curves.get(s)
        vals = [] if c is None else [_nan(v) for v in pick(c)]
        return vals + [np.nan] * (points - len(vals))

    eq = m["equal_effort"]["strategies"]
    data = {
        "stability_margin": (("strategy",), [st[s]["stability_margin"] for s in strategies], "1/s",
                             "stability margin of the loop on the truth plant, −max Re(log z)/T"),
        "effort_scale": (("strategy",), [_nan(st[s].get("effort_scale")) for s in strategies], "1",
                         "default effort scalar (NaN: uncontrolled)"),
        "rms": (("strategy", "quantity"), [[_nan(fd[s]["performance"][q]) for q in quantities] for s in strategies],
                q_units, "exact steady-state RMS at the default effort (frequency domain)"),
        "rms_time_domain": (("strategy", "quantity"),
                            [[_nan(fd[s]["performance"][q]) * _nan(st[s]["time_to_frequency_ratio"][q])
                              for q in quantities] for s in strategies], q_units,
                            "RMS of the time-domain record at the default effort"),
        "rms_reduction": (("strategy", "quantity"), [[_nan(fd[s]["rms_reduction"][q]) for q in quantities]
                                                     for s in strategies], "1",
                          "1 − RMS / uncontrolled RMS (frequency domain)"),
        "force_rms": (("strategy", "dof"), [[_nan(fd[s]["force_rms"][d]) for d in names] for s in strategies],
                      units_by_dof(force_unit, names), "RMS control force at the default effort (frequency domain)"),
        "power_mean": (("strategy",), [_nan(fd[s]["power_mean"]) for s in strategies], "W",
                       "mean absolute control power Σ E|F_j v_j|"),
        "h2_cost": (("strategy",), [_nan(st[s]["h2_cost"]) for s in strategies], "1",
                    "H2 cost in the bound's weighting (lower is better)"),
        "tradeoff_effort_scale": (("strategy", "effort_point"), [curve(s, lambda c: c["effort_scale"])
                                                                 for s in strategies], "1", "effort scalar of the trade-off curve"),
        "tradeoff_rms": (("strategy", "effort_point", "quantity"),
                         [np.array([curve(s, lambda c, q=q: c["performance"][q]) for q in quantities]).T.reshape(points, len(quantities))
                          for s in strategies], q_units, "RMS along the trade-off curve (frequency domain)"),
        "tradeoff_force_rms": (("strategy", "effort_point", "rigid_dof"),
                               [np.array([curve(s, lambda c, d=d: c["force_rms"][d]) for d in rigid]).T.reshape(points, len(rigid))
                                for s in strategies], units_by_dof(force_unit, rigid), "RMS control force along the trade-off curve"),
        "equal_effort_scale": (("strategy",), [_nan(eq[s]["effort_scale"]) if eq.get(s) else np.nan for s in strategies],
                               "1", "effort scalar at which the strategy spends the single-segment IMSC's RMS force "
                               f"on {m['equal_effort']['dof']}"),
        "equal_effort_rms": (("strategy", "quantity"), [[_nan(eq[s]["performance"][q]) if eq.get(s) else np.nan
                                                         for q in quantities] for s in strategies], q_units,
                             "RMS at equal effort (frequency domain)"),
    }
    if all("tower_base_moment" in st[s] for s in strategies):
        data["tower_base_moment_rms"] = (("strategy",), [_nan(st[s]["tower_base_moment"]["rms"]) for s in strategies],
                                         "N·m", "RMS tower-base bending moment at the default effort (frequency domain)")
    ds = xr.Dataset({k: (dims, np.asarray(v, float)) for k, (dims, v, _, _) in data.items()},
                    coords={"strategy": strategies, "quantity": quantities, "effort_point": np.arange(points),
                            "dof": names, "rigid_dof": rigid})
    for k, (_, _, unit, ln) in data.items():
        ds[k].attrs.update(units=unit, long_name=ln, comment=UNSTABLE)
    ds["quantity"].attrs.update(units="1", long_name="response quantity (performance output)")
    ds["effort_point"].attrs.update(units="1", long_name="point of the effort sweep")
    return ds


def evaluation_dataset(e: Evaluation, cfg_json: str) -> xr.Dataset:
    """Every strategy's records over (strategy, dof, time), with units, long names and CF
    attributes (the layout of ``results.nc``, :mod:`semisub.results.dataset`)."""
    strategies = list(e.displacement)
    names = list(e.dof_names)
    nr = e.truth.n_rigid

    data = {
        "displacement": (("strategy", "dof", "time"), np.stack([e.displacement[s] for s in strategies])),
        "velocity": (("strategy", "dof", "time"), np.stack([e.velocity[s] for s in strategies])),
        "control_force": (("strategy", "dof", "time"), np.stack([e.force[s] for s in strategies])),
        "wave_force": (("rigid_dof", "time"), e.wave_force[:nr]),
    }
    attrs = {
        "displacement": (units_by_dof(dof_unit, names), "displacement on the truth plant"),
        "velocity": (units_by_dof(velocity_unit, names), "velocity on the truth plant"),
        "control_force": (units_by_dof(force_unit, names), "control force"),
        "wave_force": (units_by_dof(force_unit, names[:nr]), "truth wave excitation"),
    }
    coords = {"time": e.t, "strategy": strategies, "dof": names, "rigid_dof": names[:nr]}
    free = list(next(iter(e.wave_frequency.values()))) if e.wave_frequency else []
    if free:
        data["wave_frequency_displacement"] = (("strategy", "free_dof", "time"),
                                               np.stack([[e.wave_frequency[s][d] for d in free] for s in strategies]))
        attrs["wave_frequency_displacement"] = (units_by_dof(dof_unit, free), "displacement above "
                                                f"{e.metrics['wave_frequency_cutoff']:.4g} rad/s (drift removed) on the truth plant")
        coords["free_dof"] = free
    ds = xr.Dataset(data, coords=coords)
    for name, (unit, ln) in attrs.items():
        ds[name].attrs.update(units=unit, long_name=ln)
    ds = ds.merge(statistics_dataset(e))
    ds["time"].attrs.update(units="s", long_name="time", standard_name="time")
    ds["strategy"].attrs.update(units="1", long_name="control strategy (same sea, same noise)")
    for c, ln in (("dof", "degree of freedom"), ("rigid_dof", "rigid degree of freedom"),
                  ("free_dof", "unmoored rigid degree of freedom")):
        if c in ds.coords:
            ds[c].attrs.update(units="1", long_name=ln)
    ds.attrs.update({"title": "semisub whole-sea evaluation on the Cummins truth plant",
                     "Conventions": "CF-1.10", "source": f"semisub {__version__}: Cummins truth plant, strategies of semisub.strategies",
                     "history": f"semisub evaluate (semisub {__version__})",
                     "semisub_version": __version__, "config_json": cfg_json,
                     "metrics_json": json.dumps(e.metrics)})
    return ds


def _mark_sea_band(e: Evaluation, ax) -> None:
    """The truth sea's band shaded, the whole-sea model's resonance dotted, ω to 15 % past the band."""
    hi = float(e.sea_frequencies[-1])
    ax.set_xlim(0, 1.15 * hi)
    ax.axvspan(float(e.sea_frequencies[0]), hi, color="0.9", zorder=0, label="sea band (truth components)")
    w_res = e.metrics.get("whole_sea", {}).get("omega")
    if w_res:
        ax.axvline(w_res, color="k", ls=":", lw=0.9, label=f"resonance of the whole-sea model, {w_res:.3g} rad/s")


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
        # Hann segments of a quarter of the record (Δω = 8π/duration: 0.023 rad/s over 1077 s,
        # which resolves the 0.24 rad/s pitch resonance from the wave band), half overlapping
        f, p = signal.welch(rec[k], fs=1 / dt, nperseg=max(16, rec[k].size // 4))
        ax.semilogy(2 * np.pi * f, p / (2 * np.pi), label=LABELS[s], lw=1.0)
        top = max(top, float(np.max(p / (2 * np.pi))))
    _mark_sea_band(e, ax)
    if top > 0:
        ax.set_ylim(top * 1e-8, top * 3)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel(f"PSD of {dof} [{dof_unit(dof)}²·s/rad]")
    ax.set_title(f"Response spectrum of {dof_long_name(dof)} (time domain, Welch)")
    ax.grid(alpha=0.3)
    legend_below(ax, ncol=3)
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
    ax.set_title(f"{dof_long_name(dof)} on the truth plant" + (" (total: wave-frequency motion and drift)"
                                                              if e.wave_frequency and dof in next(iter(e.wave_frequency.values())) else ""))
    ax.grid(alpha=0.3)
    legend_below(ax, ncol=3)
    return fig


def plot_filter_bank(e: Evaluation, ax=None):
    """Gain of each segment's measurement filter."""
    fig, ax = new_axes(ax, (8, 4.5), 110)
    w = np.linspace(0.01, 1.15 * float(e.sea_frequencies[-1]), 800)
    for f in e.controller.filters:
        ax.plot(w, np.abs(f.response(w, e.t[1] - e.t[0])), label=f"segment {f.segment} ({f.btype})")
    _mark_sea_band(e, ax)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("filter gain |H(iω)| [1]")
    ax.set_title("Measurement filter bank (one filter per segment)")
    ax.grid(alpha=0.3)
    legend_below(ax)
    return fig


def plot_controller_response(e: Evaluation, ax=None):
    """The all-segment controller's force per measured velocity of the same rigid DOF."""
    fig, ax = new_axes(ax, (8, 4.5), 110)
    wf = np.linspace(0.02, 1.15 * float(e.sea_frequencies[-1]), 400)
    fr = e.controller.frequency_response(wf)
    sens = list(e.controller.sensors)
    names = e.dof_names
    for dof in names[: e.truth.n_rigid]:
        if dof in sens:
            ax.semilogy(wf, np.abs(fr[:, names.index(dof), sens.index(dof)]), label=f"{dof}: force per measured {dof} velocity")
    _mark_sea_band(e, ax)
    ax.set_xlabel("ω [rad/s]")
    ax.set_ylabel("|F/w| [N·s/m, N·m·s/rad]")
    ax.set_title("All-segment controller frequency response")
    ax.grid(alpha=0.3)
    legend_below(ax)
    return fig


def plot_rms_reductions(e: Evaluation, ax=None):
    """Bar chart of every strategy's RMS reduction of the rigid DOFs and the first beam nodes."""
    fig, ax = new_axes(ax, (9, 4.5), 110)
    names = e.dof_names
    show = list(names[: e.truth.n_rigid]) + [d for d in ("q1", "q2", "q5", "q6") if d in names]
    strategies = [s for s in e.displacement if s != "uncontrolled"]
    width = 0.8 / max(len(strategies), 1)
    for j, s in enumerate(strategies):
        red = e.metrics["strategies"][s]["time_domain"]["rms_reduction"]
        vals = [100 * (red[d] if red[d] is not None and np.isfinite(red[d]) else np.nan) for d in show]
        ax.bar(np.arange(len(show)) + j * width, vals, width, label=LABELS[s])
    ax.set_xticks(np.arange(len(show)) + width * (len(strategies) - 1) / 2, show)
    ax.set_xlabel("response (DOF)")
    # no "dissertation: about 50 %" line: its number is for one segment's model, not this truth plant
    ax.set_ylabel("RMS reduction [%]")
    ax.set_title("RMS reduction on the truth plant")
    ax.grid(alpha=0.3, axis="y")
    legend_below(ax, ncol=3)
    return fig


QUANTITY_LABELS = {"wave_frequency": "wave-frequency {dof} (drift removed)", "velocity": "{dof} velocity"}


def quantity_label(q: str, names: tuple[str, ...]) -> tuple[str, str]:
    """(label, unit) of a performance quantity (``pitch``, ``surge_wave_frequency``, ``q1_velocity``)."""
    for suffix, fmt in QUANTITY_LABELS.items():
        if q.endswith("_" + suffix):
            dof = q[: -len(suffix) - 1]
            unit = velocity_unit(dof) if suffix == "velocity" else dof_unit(dof)
            tip = " (beam tip)" if dof == "q1" else ""
            return fmt.format(dof=dof) + tip, unit
    return q + (" (beam tip)" if q == "q1" else ""), dof_unit(q)


def plot_tradeoff(e: Evaluation, quantity: str, axes=None):
    """One response's RMS against the RMS pitch moment, the RMS surge force and the mean power,
    every strategy's effort sweep (frequency domain), its default marked, the equal-effort line.

    Parameters
    ----------
    e : Evaluation; quantity : str  a key of ``metrics["equal_effort"]["strategies"][s]["performance"]``
    axes : sequence of 3 matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    m = e.metrics
    rigid = list(e.dof_names[: e.truth.n_rigid])
    xs = [("force", d) for d in reversed(rigid)] + [("power", None)]
    if axes is None:
        fig = Figure(figsize=(4.2 * len(xs), 4.6), dpi=110)
        axes = fig.subplots(1, len(xs), sharey=True)
    fig = axes[0].figure
    label, unit = quantity_label(quantity, e.dof_names)
    base = m["strategies"]["uncontrolled"]["frequency_domain"]["performance"][quantity]
    lines = []
    for k, (kind, dof) in enumerate(xs):
        ax = axes[k]
        for s, c in m["tradeoff"].items():
            x = c["force_rms"][dof] if kind == "force" else c["power_mean"]
            y = c["performance"][quantity]
            pts = [(a, b) for a, b in zip(x, y) if a is not None and b is not None and a > 0]  # effort order
            if pts:
                ln, = ax.loglog([p[0] for p in pts], [p[1] for p in pts], "-", lw=1.3, label=LABELS[s])
                d = m["strategies"][s]["frequency_domain"]
                dx = d["force_rms"][dof] if kind == "force" else d["power_mean"]
                if dx is not None and dx > 0:  # an unstable default has no point
                    ax.plot([dx], [d["performance"][quantity]], "o", color=ln.get_color(), ms=5)
                if k == 0:
                    lines.append(ln)
        un = ax.axhline(base, color="k", ls="--", lw=0.9, label="uncontrolled")
        if k == 0:
            lines.append(un)
        eq = m["equal_effort"]
        if kind == "force" and dof == eq["dof"] and eq["force_rms"] is not None:
            what = "moment" if dof in ("roll", "pitch", "yaw") else "force"
            v = ax.axvline(eq["force_rms"], color="0.4", ls=":", lw=1.0, label=f"equal effort (single segment's RMS {dof} {what})")
            lines.append(v)
        ax.set_xlabel(f"RMS control {'moment' if dof in ('roll', 'pitch', 'yaw') else 'force'} on {dof} [{force_unit(dof)}]"
                      if kind == "force" else "mean |power| Σ|F·v| [W]")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel(f"RMS {label} [{unit}]")
    fig.suptitle(f"Trade-off: RMS {label} against effort (frequency domain; dots: each strategy's default)")
    fig.legend(handles=lines, loc="lower center", ncol=min(len(lines), 4), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 0.95))
    return fig


def evaluation_figures(e: Evaluation, folder: Path) -> list[Path]:
    """Write the PSDs, time histories, the filter bank, the controller response, the RMS bars and
    one trade-off figure per response (``tradeoff_<quantity>.png``).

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
    if e.metrics["tradeoff"] and any(c["effort_scale"] for c in e.metrics["tradeoff"].values()):
        for q in next(iter(e.metrics["strategies"].values()))["frequency_domain"]["performance"]:
            fig = plot_tradeoff(e, q)
            out.append(write_figure_atomic(fig, folder / f"tradeoff_{q}.png"))
    return out


def _pct(x: float | None) -> str:
    return "—" if x is None or not np.isfinite(x) else f"{100 * x:.1f} %"


def _g(x: float | None, fmt: str = ".4g") -> str:
    return "—" if x is None or not np.isfinite(x) else format(x, fmt)


def _u(x: float | None, fmt: str = ".4g") -> str:
    """A statistic of a loop, or "unstable" where the loop has none (one rule: docs/validation.md)."""
    return "unstable" if x is None else format(x, fmt)


def _effort_cols(e: Evaluation) -> list[str]:
    return list(e.dof_names[: e.truth.n_rigid])


def _has_tower(strategies: dict) -> bool:
    """Every strategy reports the tower-base bending moment (the model has a superstructure)."""
    return all("tower_base_moment" in r for r in strategies.values())


def _default_table(e: Evaluation, quantities: list[str]) -> list[str]:
    m = e.metrics
    rigid = _effort_cols(e)
    tower = _has_tower(m["strategies"])
    head = ("| strategy | effort scale | stability margin [1/s] | "
            + " | ".join(f"RMS {quantity_label(q, e.dof_names)[0]} [{quantity_label(q, e.dof_names)[1]}] (reduction)"
                         for q in quantities)
            + (" | RMS tower-base bending moment [N·m] (reduction)" if tower else "")
            + " | " + " | ".join(f"RMS F {d} [{force_unit(d)}]" for d in rigid)
            + " | mean power [W] | H2 cost | drift RMS [m] (time domain) |")
    L = [head, "|" + "---|" * (3 + len(quantities) + int(tower) + len(rigid) + 3)]
    for s, r in m["strategies"].items():
        fd = r["frequency_domain"]
        drift = ", ".join(f"{d} {v:.3g}" for d, v in r["time_domain"]["drift_rms"].items()) or "—"
        unstable = fd["stability_margin"] <= 0
        base = ((" | unstable" if unstable else
                 f" | {r['tower_base_moment']['rms']:.4g} ({_pct(r['tower_base_moment']['rms_reduction'])})")
                if tower else "")
        L.append(f"| {LABELS[s]} | {_g(r.get('effort_scale'))} | {r['stability_margin']:.3g} | "
                 + " | ".join("unstable" if unstable else f"{fd['performance'][q]:.4g} ({_pct(fd['rms_reduction'][q])})"
                              for q in quantities)
                 + base + " | " + " | ".join(_u(fd['force_rms'][d], ".3g") for d in rigid)
                 + f" | {_u(fd['power_mean'], '.3g')} | {_u(r['h2_cost'])} | {drift} |")
    return L


def _equal_effort_table(e: Evaluation, quantities: list[str]) -> list[str]:
    """Each strategy at the single-segment IMSC's RMS force on the effort DOF, above the H2 bound."""
    eq, names = e.metrics["equal_effort"], e.dof_names
    dof = eq["dof"]
    L = [f"## At equal effort: RMS {dof} {'moment' if dof in ('roll', 'pitch', 'yaw') else 'force'} "
         f"{eq['force_rms']:.4g} {force_unit(dof)}\n"]
    L.append("| strategy | effort scale | " + " | ".join(f"RMS {quantity_label(q, names)[0]} (above H2 bound)" for q in quantities)
             + " | " + " | ".join(f"RMS F {d}" for d in _effort_cols(e)) + " | mean power [W] |")
    L.append("|---|---|" + "---|" * (len(quantities) + len(_effort_cols(e)) + 1))
    for s, r in eq["strategies"].items():
        if r is None:
            L.append(f"| {LABELS[s]} | not reached by a stable loop |" + " |" * (len(quantities) + len(_effort_cols(e)) + 1))
            continue
        L.append(f"| {LABELS[s]} | {r['effort_scale']:.4g} | "
                 + " | ".join(f"{r['performance'][q]:.4g} (+{_pct(r['above_bound'][q])})" if r["above_bound"][q] is not None
                              else f"{r['performance'][q]:.4g}" for q in quantities)
                 + " | " + " | ".join(f"{r['force_rms'][d]:.3g}" for d in _effort_cols(e)) + f" | {r['power_mean']:.3g} |")
    return L + [""]


def render_evaluation_report(e: Evaluation, figures: list[str] | None = None) -> str:
    """The comparison tables and what they say (generated from the numbers), and the list of the
    ``figures`` (PNG names under ``figures/``) written beside it."""
    m = e.metrics
    st = m["strategies"]
    names = e.dof_names
    quantities = list(st["uncontrolled"]["frequency_domain"]["performance"])
    win = m["statistics_window"]
    sf = m["shaping_filter"]
    eq = m["equal_effort"]
    dof = eq["dof"]
    L = ["# semisub: the whole sea on an independent truth plant\n",
         "## How to read this report\n",
         "- **Stability margin** [1/s]: −max Re(s) of the closed loop's eigenvalues (log z/T); > 0 is "
         "asymptotically stable. With structural damping ζ = "
         f"{m['structural_damping_ratio']:g} in the tower, no loop can exceed the damping of its least damped "
         "uncontrolled mode, so small positive margins are expected.",
         "- **Frequency domain** (the tables): the exact steady-state RMS of each loop from its transfer "
         "functions over the sea's components and the sensors' noise. **Time domain**: the same loop "
         f"simulated for {win['length']:.0f} s from the sea's steady state; the two are compared below.",
         "- **Drift**: the unmoored surge has no restoring force, so its position random-walks under noise "
         "and low-frequency forces. The surge reported is its **wave-frequency** part (a 2nd-order "
         f"high-pass at {m['wave_frequency_cutoff']:.4g} rad/s of the displacement, realised on the measured "
         "velocity); the rest is the drift, reported on its own.",
         (f"- **Equal effort**: each strategy's effort scalar is set so that it spends the single-segment "
          f"IMSC's RMS {dof} {'moment' if dof in ('roll', 'pitch', 'yaw') else 'force'} "
          f"({eq['force_rms']:.4g} {force_unit(dof)}); only then can one row be called better than another."
          if eq["force_rms"] is not None else
          "- **Equal effort**: the single-segment IMSC, whose effort the others would match, is unstable on "
          "the truth plant, so no strategy is compared at equal effort."),
         "- **H2 bound**: the H2-optimal controller on the truth plant itself, with the sea's force as a "
         "shaping filter, the same sensors and noise, weighting the reported responses (each over its "
         "uncontrolled RMS) against every actuator's force (each over a reference force): no linear "
         "controller has a lower **H2 cost** (column below) for that weighting.",
         "- The dissertation's numbers (Table 5.2 and its ~50 % reductions) are for one segment's model "
         "driven by that segment's force; they do not apply to this truth plant.\n",
         "## Truth plant and sea\n",
         f"Cummins equation, radiation memory fitted by a state space of order {m['radiation_fit']['order']} "
         f"(R² kernel {m['radiation_fit']['r2_kernel']:.5f}, damping {m['radiation_fit']['r2_damping']:.5f}, "
         f"added mass {m['radiation_fit']['r2_added_mass']:.5f}); tower structural damping ζ = "
         f"{m['structural_damping_ratio']:g}; sea: {len(e.sea_frequencies)} random-phase components "
         f"{e.sea_frequencies[0]:.3g}–{e.sea_frequencies[-1]:.3g} rad/s; time step {e.t[1] - e.t[0]:.3g} s. "
         f"Force model of the sea (H2 bound and the whole-sea observer): {sf['resonators']} fourth-order "
         f"resonators ({sf['states']} states) over {sf['band'][0]:.3g}–{sf['band'][1]:.3g} rad/s, variance "
         + ", ".join(f"{d} {v:.3f}" for d, v in sf["variance_ratio"].items()) + " of the sea's, spectral R² "
         + ", ".join(f"{d} {v:.4f}" for d, v in sf["r2_density"].items()) + ".\n",
         "## Every strategy at its default effort (frequency domain)\n"]
    L += _default_table(e, quantities)
    L.append("")
    L.append(f"Time domain against frequency domain (ratio of RMS; record {win['length']:.0f} s, the "
             f"sea's difference period 2π/Δω = {win['difference_period']:.0f} s):\n")
    tower = _has_tower(st)
    L.append("| strategy | " + " | ".join(quantity_label(q, names)[0] for q in quantities)
             + (" | tower-base bending moment" if tower else "") + " |")
    L.append("|---|" + "---|" * (len(quantities) + int(tower)))
    for s, r in st.items():
        tb = r.get("tower_base_moment")
        L.append(f"| {LABELS[s]} | " + " | ".join(_g(r["time_to_frequency_ratio"][q], ".4f") for q in quantities)
                 + ((f" | {tb['rms_time_domain'] / tb['rms']:.4f}" if tb["rms"] else " | —") if tower else "") + " |")
    L.append("")
    L += _equal_effort_table(e, quantities) if eq["force_rms"] is not None else [
        "## At equal effort\n", "No comparison: the single-segment IMSC is unstable on the truth plant.\n"]
    ws = m["whole_sea"]
    L.append("## The whole-sea IMSC\n")
    L.append(f"Resonance model W at Ω = {ws['omega']:.4f} rad/s; controller of {ws['controller_states']} states. "
             "Owner of each controlled mode (the frequency of the model its gain comes from) and its "
             "closed-loop eigenvalue there:\n")
    L.append("| mode | owner frequency [rad/s] | closed loop [1/s] |")
    L.append("|---|---|---|")
    for lab, w in ws["owners"].items():
        re_, im_ = ws["closed_loop"][lab]
        L.append(f"| {lab} | {w:.4f} | {re_:.4g}" + (f" ± {im_:.4g}i" if im_ else "") + " |")
    L.append("")
    L.append("## The dissertation's all-segment scheme: its filters (their phase lag enters the loop)\n")
    L.append("| segment | band [rad/s] | type | gain at Ω_i | phase lag at Ω_i |")
    L.append("|---|---|---|---|---|")
    for f in m["filters"]:
        up = "∞" if f["upper"] is None else f"{f['upper']:.4f}"
        L.append(f"| {f['segment']} | {f['lower']:.4f} – {up} | {f['type']} | {f['gain_at_centre']:.3f} | {f['phase_lag_at_centre_deg']:.1f}° |")
    L.append(f"\nAll-segment controller: one discrete LTI system of {m['controller_states']} states, spectral radius "
             f"{m['controller_eigenvalues_max_abs']:.6f}.\n")
    L.append("## What the numbers say\n")
    L += _findings(e, quantities)
    L += _figure_list(figures or [])
    return "\n".join(L) + "\n"


FIGURE_CAPTIONS = (
    ("tradeoff_", "the trade-off curves: RMS response against RMS control force, moment and mean power, "
                  "one curve per strategy, the equal-effort point marked"),
    ("psd_", "response spectra of every strategy (time domain, Welch), the sea band shaded and the "
             "whole-sea model's resonance marked"),
    ("time_", "time histories on the truth plant"),
    ("filter_bank", "gains of the all-segment scheme's measurement filters"),
    ("controller_frequency_response", "the all-segment controller's force per measured velocity"),
    ("rms_reductions", "RMS reductions of every strategy, per DOF"),
)


def _figure_list(figures: list[str]) -> list[str]:
    """A "Figures" section naming every PNG written, grouped by what it shows."""
    if not figures:
        return []
    L = ["\n## Figures\n"]
    for prefix, caption in FIGURE_CAPTIONS:
        names = [f for f in figures if f.startswith(prefix)]
        if names:
            L.append(f"- {caption[0].upper() + caption[1:]}: " + ", ".join(f"`figures/{f}`" for f in names) + ".")
    return L + [""]


def _findings(e: Evaluation, quantities: list[str]) -> list[str]:
    """Statements generated from the numbers (nothing here is fixed text about a result)."""
    m = e.metrics
    st, eq = m["strategies"], m["equal_effort"]
    dof = eq["dof"]
    L = []
    unstable = [LABELS[s] for s, r in st.items() if s != "uncontrolled" and r["stability_margin"] <= 0]
    L.append("- Stability on the truth plant: " + ("every controlled loop is asymptotically stable (margins in "
             "the first table)." if not unstable else f"**not stable**: {', '.join(unstable)}."))
    one, ws = eq["strategies"].get("single_segment"), eq["strategies"].get("whole_sea")
    if one and ws:
        better = [q for q in quantities if ws["performance"][q] <= one["performance"][q]]
        worse = [q for q in quantities if q not in better]
        L.append(f"- At equal effort the whole-sea IMSC is at least as good as the single-segment IMSC on "
                 f"{', '.join(quantity_label(q, e.dof_names)[0] for q in better) or 'nothing'}"
                 + (f" and worse on {', '.join(quantity_label(q, e.dof_names)[0] for q in worse)}" if worse else "")
                 + ": " + ", ".join(f"{quantity_label(q, e.dof_names)[0]} {ws['performance'][q]:.4g} against "
                                    f"{one['performance'][q]:.4g}" for q in quantities) + ".")
    allseg = eq["strategies"].get("all_segments")
    q0 = "pitch" if "pitch" in quantities else quantities[0]
    if allseg and one:
        L.append(f"- The dissertation's summed all-segment scheme, at the same effort, leaves RMS {q0} at "
                 f"{allseg['performance'][q0]:.4g} against the single segment's {one['performance'][q0]:.4g}: "
                 "each segment's observer sees only its band, and the band filters' phase lag (table above) "
                 "reaches the resonance.")
    bound = eq["strategies"].get("h2")
    if bound and ws:
        q = "pitch" if "pitch" in quantities else quantities[0]
        gap = ws["above_bound"][q]
        L.append(f"- Distance from the H2 bound at equal {dof} effort, RMS {q}: "
                 + ", ".join(f"{LABELS[s]} +{100 * r['above_bound'][q]:.0f} %" for s, r in eq["strategies"].items()
                             if r is not None and s != "h2")
                 + f". The whole-sea IMSC is {'within' if gap <= 0.10 else 'not within'} 10 % of it"
                 + ("." if gap <= 0.10 else
                    ": its gains are per-mode damping designs on free modes (Eqs. 4.33–4.49), which act on the "
                    "wave-frequency forced response as well as on the resonance, while the H2 controller knows "
                    "the truth plant's radiation memory and the sea's force spectrum and spends its effort where "
                    "the weighted response is most sensitive (and uses the other actuators freely)."))
    h2c = {s: r["h2_cost"] for s, r in st.items() if r["h2_cost"] is not None}
    best = min(h2c, key=h2c.get)
    L.append(f"- H2 cost at the default efforts (lower is better; the bound's own weighting; unstable loops have "
             "none): " + ", ".join(f"{LABELS[s]} {v:.4g}" for s, v in h2c.items()) + f"; the least is {LABELS[best]}'s.")
    drift = {s: r["time_domain"]["drift_rms"] for s, r in st.items() if r["time_domain"]["drift_rms"]}
    if drift:
        L.append("- Drift (time domain, not in the tables): " + "; ".join(
            f"{LABELS[s]} " + ", ".join(f"{d} {v:.3g} m" for d, v in dd.items()) for s, dd in drift.items()) + ".")
    return L
