"""Outputs of ``semisub evaluate``: Dataset, figures and the report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import signal

from .._version import __version__
from ..conventions import dof_long_name, duration_words, dof_unit, force_unit, units_by_dof, velocity_unit
from ..evaluate import LINEAR_TILT, Evaluation
from ..fileio import write_figure_atomic
from .plots import legend_below, new_axes, save_figure
from .tables import in_degrees, signed_percent

LABELS = {"uncontrolled": "uncontrolled", "single_segment": "single-segment IMSC",
          "all_segments": "all-segment IMSC (dissertation)", "whole_sea": "whole-sea IMSC",
          "lqg": "centralised LQG", "h2": "H2 bound"}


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
    ds = ds.merge(e.statistics)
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
    w_res = (e.metrics.get("whole_sea") or {}).get("omega")
    if w_res:
        ax.axvline(w_res, color="k", ls=":", lw=0.9, label=f"resonance of the whole-sea model, {w_res:.3g} rad/s")


def plot_response_psd(e: Evaluation, dof: str, ax=None):
    """Welch spectra of one DOF's response under every strategy (two half-record Hann segments).

    Parameters
    ----------
    e : Evaluation
    dof : str
    ax : matplotlib Axes or None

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
    e : Evaluation
    dof : str
    ax : matplotlib Axes or None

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
    """Bar chart of every controlled strategy's RMS reduction of each reported response and of the
    tower-base bending moment: the frequency-domain numbers of the report's first table (an
    unmoored DOF's wave-frequency part, not its drift; no bar for an unstable loop).

    Parameters
    ----------
    e : Evaluation
    ax : matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = new_axes(ax, (9, 4.5), 110)
    ds = e.statistics
    red = ds["rms_reduction"]
    labels = [quantity_label(str(q), e.dof_names)[0] for q in ds.quantity.values]
    cols = [red.sel(quantity=q) for q in ds.quantity.values]
    if "tower_base_moment_rms_reduction" in ds:
        labels.append("tower-base moment")
        cols.append(ds["tower_base_moment_rms_reduction"])
    strategies = [str(s) for s in ds.strategy.values if s != "uncontrolled"]
    width = 0.8 / max(len(strategies), 1)
    for j, s in enumerate(strategies):
        ax.bar(np.arange(len(labels)) + j * width, [100 * float(c.sel(strategy=s)) for c in cols], width,
               label=LABELS[s])
    ax.set_xticks(np.arange(len(labels)) + width * (len(strategies) - 1) / 2, labels, fontsize=8)
    ax.set_xlabel("response")
    # no "dissertation: about 50 %" line: its number is for one segment's model, not this truth plant
    ax.set_ylabel("RMS reduction [%]")
    ax.set_title("RMS reduction on the truth plant (frequency domain, default effort)")
    ax.axhline(0, color="k", lw=0.6)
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
            tip = " (tower top)" if dof == "q1" else ""
            return fmt.format(dof=dof) + tip, unit
    return q + (" (tower top)" if q == "q1" else ""), dof_unit(q)


def plot_tradeoff(e: Evaluation, quantity: str, axes=None):
    """One response's RMS against the RMS pitch moment, the RMS surge force and the mean power,
    every strategy's effort sweep (frequency domain), its default marked, the equal-effort line.

    Parameters
    ----------
    e : Evaluation
    quantity : str
        a ``quantity`` of ``e.statistics`` (``pitch``, ``surge_wave_frequency``)
    axes : sequence of 3 matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    ds = e.statistics
    rigid = [str(d) for d in ds.rigid_dof.values]
    xs = [("force", d) for d in reversed(rigid)] + [("power", None)]
    if axes is None:
        fig = Figure(figsize=(4.2 * len(xs), 4.6), dpi=110)
        axes = fig.subplots(1, len(xs), sharey=True)
    fig = axes[0].figure
    label, unit = quantity_label(quantity, e.dof_names)
    base = float(ds["rms"].sel(strategy="uncontrolled", quantity=quantity))
    eq_dof, eq_force = ds.attrs["equal_effort_dof"], float(ds.attrs["equal_effort_force_rms"])
    lines = []
    for k, (kind, dof) in enumerate(xs):
        ax = axes[k]
        for s in ds.strategy.values:
            if s == "uncontrolled":
                continue
            one = ds.sel(strategy=s)
            x = (one["tradeoff_force_rms"].sel(rigid_dof=dof) if kind == "force" else one["tradeoff_power_mean"]).values
            y = one["tradeoff_rms"].sel(quantity=quantity).values
            ok = np.isfinite(x) & np.isfinite(y) & (x > 0)  # effort order; NaN: unstable or not computed
            if ok.any():
                ln, = ax.loglog(x[ok], y[ok], "-", lw=1.3, label=LABELS[str(s)])
                dx = float(one["force_rms"].sel(dof=dof) if kind == "force" else one["power_mean"])
                if np.isfinite(dx) and dx > 0:  # an unstable default has no point
                    ax.plot([dx], [float(one["rms"].sel(quantity=quantity))], "o", color=ln.get_color(), ms=5)
                if k == 0:
                    lines.append(ln)
        un = ax.axhline(base, color="k", ls="--", lw=0.9, label="uncontrolled")
        if k == 0:
            lines.append(un)
        if kind == "force" and dof == eq_dof and np.isfinite(eq_force):
            what = "moment" if dof in ("roll", "pitch", "yaw") else "force"
            v = ax.axvline(eq_force, color="0.4", ls=":", lw=1.0, label=f"equal effort (single segment's RMS {dof} {what})")
            lines.append(v)
        ax.set_xlabel(f"RMS control {'moment' if dof in ('roll', 'pitch', 'yaw') else 'force'} on {dof} [{force_unit(dof)}]"
                      if kind == "force" else "mean |power| Σ|F·v| [W]")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel(f"RMS {label} [{unit}]")
    fig.suptitle(f"Trade-off: RMS {label} against effort (frequency domain; dots: each strategy's default)")
    fig.legend(handles=lines, loc="lower center", ncol=min(len(lines), 4), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 0.95))
    return fig


def plot_tradeoff_stroke(e: Evaluation, damper: str, axes=None):
    """The tower-base bending moment (RMS and DEL) against the damper's RMS stroke along every
    strategy's effort sweep (frequency domain; issue 24): the passive damper's point (uncontrolled),
    the plant without the damper as a line, each strategy's default as a dot; dashed, a strategy
    that also pushes with forces no actuator delivers (the LQG's and the H2 bound's on every DOF).

    Parameters
    ----------
    e : Evaluation
    damper : str
        a ``damper`` of ``e.statistics``.
    axes : sequence of 2 matplotlib Axes or None

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    ds = e.statistics
    if axes is None:
        fig = Figure(figsize=(9.6, 4.6), dpi=110)
        axes = fig.subplots(1, 2)
    fig = axes[0].figure
    lines = []
    for k, (var, curve, what) in enumerate((("tower_base_moment_rms", "tradeoff_tower_base_moment_rms", "RMS"),
                                            ("tower_base_del", "tradeoff_tower_base_del", "DEL"))):
        ax = axes[k]
        for s in ds.strategy.values:
            one = ds.sel(strategy=s)
            if s == "uncontrolled":
                x0, y0 = float(one["stroke_rms"].sel(damper=damper)), float(one[var])
                p, = ax.plot([x0], [y0], "k*", ms=10, label="passive damper (uncontrolled)")
                if k == 0:
                    lines.append(p)
                continue
            x = one["tradeoff_stroke_rms"].sel(damper=damper).values
            y = one[curve].values
            ok = np.isfinite(x) & np.isfinite(y) & (x > 0)
            ideal = "force_beyond_actuators" in ds and float(one["force_beyond_actuators"]) > 1e-6
            if ok.any():
                ln, = ax.semilogx(x[ok], y[ok], "--" if ideal else "-", lw=1.3,
                                  label=LABELS[str(s)] + (" (ideal forces on every DOF)" if ideal else ""))
                dx, dy = float(one["stroke_rms"].sel(damper=damper)), float(one[var])
                if np.isfinite(dx) and np.isfinite(dy) and dx > 0:
                    ax.plot([dx], [dy], "o", color=ln.get_color(), ms=5)
                if k == 0:
                    lines.append(ln)
        if var == "tower_base_moment_rms" and "tower_base_moment_rms_without_dampers" in ds:
            bare = ax.axhline(float(ds["tower_base_moment_rms_without_dampers"]), color="k", ls="--", lw=0.9,
                              label="without the damper")
            lines.append(bare)
        if "stroke_limit" in ds and np.isfinite(float(ds["stroke_limit"].sel(damper=damper))):
            ax.axvline(float(ds["stroke_limit"].sel(damper=damper)) / 4, color="0.5", ls=":", lw=1.0)
        ax.set_xlabel(f"RMS stroke of {damper} [m]" + (" (dotted: a quarter of its limit)"
                                                      if "stroke_limit" in ds else ""))
        ax.set_ylabel(f"tower-base bending moment {what} [N·m]")
        ax.grid(alpha=0.3, which="both")
    fig.suptitle("Trade-off against the damper's stroke (frequency domain; dots: each strategy's default)")
    fig.legend(handles=lines, loc="lower center", ncol=min(len(lines), 4), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.12, 1, 0.95))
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
    list of Path
        the PNGs written.
    """
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for dof in [d for d in list(e.dof_names[: e.truth.n_rigid]) + ["q1"] if d in e.dof_names]:
        out.append(save_figure(plot_response_psd(e, dof), folder / f"psd_{dof}.png"))
        out.append(save_figure(plot_response_time(e, dof), folder / f"time_{dof}.png"))
    if e.controller is not None:  # the all-segment scheme was run
        out.append(save_figure(plot_filter_bank(e), folder / "filter_bank.png"))
        out.append(save_figure(plot_controller_response(e), folder / "controller_frequency_response.png"))
    out.append(save_figure(plot_rms_reductions(e), folder / "rms_reductions.png"))
    if np.isfinite(e.statistics["tradeoff_effort_scale"].values).any():
        for q in e.statistics.quantity.values:
            fig = plot_tradeoff(e, str(q))
            out.append(write_figure_atomic(fig, folder / f"tradeoff_{q}.png"))
        if "tradeoff_stroke_rms" in e.statistics and "tradeoff_tower_base_del" in e.statistics:
            for d in e.statistics.damper.values:
                out.append(write_figure_atomic(plot_tradeoff_stroke(e, str(d)), folder / f"tradeoff_stroke_{d}.png"))
    return out


def _pct(x: float | None) -> str:
    return "—" if x is None or not np.isfinite(x) else f"{100 * x:.1f} %"


def _g(x: float | None, fmt: str = ".4g") -> str:
    return "—" if x is None or not np.isfinite(x) else format(x, fmt)


def _u(x: float, fmt: str = ".4g") -> str:
    """A statistic of a loop, or "unstable" where the loop has none (NaN; one rule: docs/validation.md)."""
    return "unstable" if not np.isfinite(x) else format(x, fmt)


def _f(da) -> float:
    return float(da)


def _what(dof: str) -> str:
    return "moment" if dof in ("roll", "pitch", "yaw") else "force"


def _default_table(e: Evaluation) -> list[str]:
    ds, names = e.statistics, e.dof_names
    quantities = [str(q) for q in ds.quantity.values]
    rigid = [str(d) for d in ds.rigid_dof.values]
    tower = "tower_base_moment_rms" in ds
    free = [str(d) for d in ds.free_dof.values] if "free_dof" in ds.coords else []
    head = ("| strategy | effort scale | stability margin [1/s] | "
            + " | ".join(f"RMS {quantity_label(q, names)[0]} [{quantity_label(q, names)[1]}] (reduction)"
                         for q in quantities)
            + (" | RMS tower-base bending moment [N·m] (reduction)" if tower else "")
            + " | " + " | ".join(f"RMS F {d} [{force_unit(d)}]" for d in rigid)
            + " | mean power [W] | H2 cost |" + (" drift RMS [m] (time domain) |" if free else ""))
    L = [head, "|" + "---|" * (5 + len(quantities) + int(tower) + len(rigid) + int(bool(free)))]
    for s in ds.strategy.values:
        r = ds.sel(strategy=s)
        margin = _f(r["stability_margin"])
        unstable = margin <= 0
        cells = [LABELS[str(s)], _g(_f(r["effort_scale"])), f"{margin:.3g}"]
        cells += ["unstable" if unstable else "no statistics" if not np.isfinite(_f(r['rms'].sel(quantity=q))) else
                  f"{in_degrees(_f(r['rms'].sel(quantity=q)), quantity_label(q, names)[1])} "
                  f"({_pct(_f(r['rms_reduction'].sel(quantity=q)))})"
                  for q in quantities]
        if tower:
            cells.append("unstable" if unstable else f"{_f(r['tower_base_moment_rms']):.4g} "
                                                     f"({_pct(_f(r['tower_base_moment_rms_reduction']))})")
        cells += [_u(_f(r["force_rms"].sel(dof=d)), ".3g") for d in rigid]
        cells += [_u(_f(r["power_mean"]), ".3g"), _u(_f(r["h2_cost"]))]
        if free:
            cells.append(", ".join(f"{d} {_g(_f(r['drift_rms'].sel(free_dof=d)), '.3g')}" for d in free))
        L.append("| " + " | ".join(cells) + " |")
    return L


def _time_table(e: Evaluation) -> list[str]:
    """The time-domain record's RMS over the exact one, with the spread a record of this length
    has by itself (the sea's components beat over the record; an unstable loop has neither)."""
    ds, names = e.statistics, e.dof_names
    quantities = [str(q) for q in ds.quantity.values]
    tower = "tower_base_moment_rms" in ds
    L = ["| strategy | " + " | ".join(quantity_label(q, names)[0] for q in quantities)
         + (" | tower-base bending moment" if tower else "") + " |",
         "|---|" + "---|" * (len(quantities) + int(tower))]
    for s in ds.strategy.values:
        r = ds.sel(strategy=s)
        cells = []
        for q in quantities:
            ratio = _f(r["rms_time_domain"].sel(quantity=q)) / _f(r["rms"].sel(quantity=q))
            spread = _f(r["rms_record_spread"].sel(quantity=q))
            cells.append("—" if not np.isfinite(ratio) else f"{ratio:.3f} (± {100 * spread:.2g} %)"
                         if np.isfinite(spread) else f"{ratio:.3f}")
        if tower:
            cells.append(_g(_f(r["tower_base_moment_rms_time_domain"]) / _f(r["tower_base_moment_rms"]), ".3f"))
        L.append(f"| {LABELS[str(s)]} | " + " | ".join(cells) + " |")
    return L


def _time_sentence(e: Evaluation) -> str:
    """What the time-to-frequency ratios say, from the ratios and their spreads."""
    ds = e.statistics
    ratio = (ds["rms_time_domain"] / ds["rms"]).values
    spread = ds["rms_record_spread"].values
    ok = np.isfinite(ratio) & np.isfinite(spread) & (spread > 0)
    if not ok.any():
        return ""
    z = np.abs(ratio[ok] - 1) / spread[ok]
    lo, hi = float(np.min(ratio[ok])), float(np.max(ratio[ok]))
    win = e.metrics["statistics_window"]
    short = win["length"] < 0.99 * win["difference_period"]
    L = (f"The ratios with a record spread lie between {lo:.3f} and {hi:.3f}; the ± is one standard deviation of the RMS of a record of "
         f"{win['length']:.0f} s about the exact RMS, from the sea's components (their beating is not averaged out"
         + (f" over a record shorter than the sea's period {win['difference_period']:.0f} s" if short else "")
         + f"). The largest departure is {float(np.max(z)):.1f} standard deviations")
    # every strategy's record is driven by the same draw of the sea's phases and of the noise, so the
    # ratios are not independent samples: all on one side of 1 is that one draw's departure, not a bias
    shared = (" Every strategy's record shares one draw of the sea's phases and the noise, so the ratios move "
              f"together (all {'above' if lo > 1 else 'below'} 1 here): they are one draw's departure, not "
              f"{int(ok.sum())} independent ones" + (f"; a record of the sea's period ({win['difference_period']:.0f} s, "
                                                     "`evaluation.duration`) narrows it" if short else "") + "."
              if ok.sum() >= 3 and (lo > 1 or hi < 1) else "")
    if np.max(z) <= 3:
        return L + ": the records agree with the exact statistics within their own spread." + shared + "\n"
    return L + ": more than the record's spread explains." + shared + "\n"


def _equal_effort_table(e: Evaluation) -> list[str]:
    """Each strategy at the single-segment IMSC's RMS force on the effort DOF, above the H2 bound."""
    ds, names = e.statistics, e.dof_names
    quantities = [str(q) for q in ds.quantity.values]
    rigid = [str(d) for d in ds.rigid_dof.values]
    dof = ds.attrs["equal_effort_dof"]
    L = [f"## At equal effort: RMS {dof} {_what(dof)} {ds.attrs['equal_effort_force_rms']:.4g} {force_unit(dof)}\n"]
    bound = "h2" in ds.strategy.values and np.isfinite(float(ds["equal_effort_scale"].sel(strategy="h2")))
    L.append("| strategy | effort scale | " + " | ".join(f"RMS {quantity_label(q, names)[0]}"
                                                      + (" (above H2 bound)" if bound else "") for q in quantities)
             + " | " + " | ".join(f"RMS F {d}" for d in rigid) + " | mean power [W] |")
    L.append("|---|---|" + "---|" * (len(quantities) + len(rigid) + 1))
    unreached = False
    for s in ds.strategy.values:
        if s == "uncontrolled":
            continue
        r = ds.sel(strategy=s)
        if not np.isfinite(_f(r["equal_effort_scale"])):
            L.append(f"| {LABELS[str(s)]} | not reached by a stable loop* |" + " |" * (len(quantities) + len(rigid) + 1))
            unreached = True
            continue
        cells = []
        for q in quantities:
            v, above = _f(r["equal_effort_rms"].sel(quantity=q)), _f(r["equal_effort_above_bound"].sel(quantity=q))
            cells.append(f"{v:.4g} ({'+' if above >= 0 else ''}{_pct(above)})" if np.isfinite(above) else f"{v:.4g}")
        L.append(f"| {LABELS[str(s)]} | {_f(r['equal_effort_scale']):.4g} | " + " | ".join(cells)
                 + " | " + " | ".join(f"{_f(r['equal_effort_force_rms'].sel(rigid_dof=d)):.3g}" for d in rigid)
                 + f" | {_f(r['equal_effort_power_mean']):.3g} |")
    if unreached:
        L.append(f"\n\\* No effort scale within `evaluation.effort_range` gives that strategy this RMS {dof} force with a "
                 "stable loop: its force stays below it at the least effort, or its loop turns unstable before it "
                 "gets there; its default-effort row above is what it does.")
    return L + [""]


def _without_dampers_sentence(e: Evaluation) -> str:
    """What the passive dampers alone do: the uncontrolled plant with them against the same plant
    and sea without them (generated from the two sets of numbers)."""
    ds, names = e.statistics, e.dof_names
    parts = []
    for q in ds.quantity.values:
        a, b = float(ds["rms"].sel(strategy="uncontrolled", quantity=q)), float(ds["rms_without_dampers"].sel(quantity=q))
        if np.isfinite(a) and np.isfinite(b) and b > 0:
            parts.append(f"{quantity_label(str(q), names)[0]} {signed_percent(a / b - 1)}")
    if "tower_base_moment_rms_without_dampers" in ds:
        a, b = float(ds["tower_base_moment_rms"].sel(strategy="uncontrolled")), float(ds["tower_base_moment_rms_without_dampers"])
        if np.isfinite(a) and b > 0:
            parts.append(f"tower-base bending moment {signed_percent(a / b - 1)}")
    return ("The passive damper(s) alone, uncontrolled against the same plant and sea without them (RMS, "
            "frequency domain): " + ", ".join(parts) + ".")


def _equal_stroke_lines(e: Evaluation) -> list[str]:
    """Every controlled strategy at the passive damper's RMS stroke: what active control buys over
    the passive damper at the same stroke (a sentence generated from the table's numbers)."""
    ds, names = e.statistics, e.dof_names
    d, stroke = ds.attrs["equal_stroke_damper"], float(ds.attrs["equal_stroke_rms"])
    tower = "tower_base_moment_rms" in ds
    base = float(ds["tower_base_moment_rms"].sel(strategy="uncontrolled")) if tower else np.nan
    L = [f"\nAt the passive damper's RMS stroke ({stroke:.4g} m on {d}; each strategy's effort scaled to it):\n",
         "| strategy | effort scale | " + ("RMS tower-base moment [N·m] (change) | " if tower else "")
         + " | ".join(f"RMS {quantity_label(str(q), names)[0]}" for q in ds.quantity.values) + f" | RMS force on {d} [N] |",
         "|---|---|" + ("---|" if tower else "") + "---|" * (len(ds.quantity) + 1)]
    best = None
    for s in ds.strategy.values:
        if s == "uncontrolled":
            continue
        r = ds.sel(strategy=s)
        sc = float(r["equal_stroke_scale"])
        if not np.isfinite(sc):
            L.append(f"| {LABELS[str(s)]} | not reached by a stable loop |" + " |" * (len(ds.quantity) + 1 + int(tower)))
            continue
        m = float(r["equal_stroke_tower_base_moment_rms"]) if tower else np.nan
        cells = [LABELS[str(s)], f"{sc:.4g}"]
        if tower:
            cells.append(f"{m:.4g} ({signed_percent(m / base - 1)})")
            if best is None or m < best[1]:
                best = (str(s), m)
        cells += [f"{float(r['equal_stroke_rms'].sel(quantity=q)):.4g}" for q in ds.quantity.values]
        cells.append(f"{float(r['equal_stroke_force_rms'].sel(dof=d)):.3g}")
        L.append("| " + " | ".join(cells) + " |")
    if best is not None and "tower_base_moment_rms_without_dampers" in ds:
        bare = float(ds["tower_base_moment_rms_without_dampers"])
        L.append(f"\nAt that stroke the lowest RMS tower-base moment is {LABELS[best[0]]}'s, "
                 f"{signed_percent(best[1] / bare - 1)} against the plant without the damper; the passive damper gives "
                 f"{signed_percent(base / bare - 1)}.")
    L += _equal_stroke_del(ds)
    return L


def _equal_stroke_del(ds) -> list[str]:
    """The damage-equivalent loads at the passive damper's stroke against the plant without the
    damper: what each strategy's DEL reduction is beside the passive damper's (generated from them)."""
    if "equal_stroke_tower_base_del" not in ds or "tower_base_del_without_dampers" not in ds:
        return []
    bare = float(ds["tower_base_del_without_dampers"])
    passive = 1 - float(ds["tower_base_del"].sel(strategy="uncontrolled")) / bare
    parts = []
    for s in ds.strategy.values:
        v = float(ds["equal_stroke_tower_base_del"].sel(strategy=s))
        if s == "uncontrolled" or not np.isfinite(v):
            continue
        red = 1 - v / bare
        rel = (f", {red / passive:.3g} × the passive damper's" if passive > 0 else "")
        parts.append(f"{LABELS[str(s)]} {signed_percent(-red)}{rel}")
    if not parts:
        return []
    return [f"\nTower-base DEL (Dirlik) at that stroke against the plant without the damper ({bare:.4g} N·m): the "
            f"passive damper {signed_percent(-passive)}; " + "; ".join(parts) + "."
            + ("" if passive > 0 else " The passive damper does not reduce it, so no multiple of its reduction is "
               "defined.")]


def _damper_table(e: Evaluation) -> list[str]:
    """Each mass damper's stroke and force under every strategy, against its limit (over the
    statistics duration, ``sweep.duration``)."""
    ds = e.statistics
    if "damper" not in ds.coords:
        return []
    span = duration_words(float(ds.attrs["statistics_duration"]))
    L = []
    for d in ds.damper.values:
        rec = e.metrics["mass_dampers"][str(d)]
        lim = rec["stroke_limit"]
        L.append(f"## Mass damper {d}: {rec['mass']:,.0f} kg at {rec['height']:g} m, {rec['frequency_hz']:.4g} Hz"
                 + (f", stroke limit ±{lim:g} m" if lim else "") + "\n")
        L.append(f"| strategy | RMS stroke [m] | expected maximum in {span} [m] | P(limit reached in {span}) | "
                 "RMS force on the mass [N] |")
        L.append("|---|---|---|---|---|")
        for s in ds.strategy.values:
            r = ds.sel(strategy=s, damper=d)
            p = float(r["stroke_exceedance"])
            L.append(f"| {LABELS[str(s)]} | {_u(float(r['stroke_rms']))} | {_u(float(r['stroke_maximum']))} | "
                     + ("—" if not lim else "< 1e-9" if 0 <= p < 1e-9 else _u(p, ".3g"))
                     + f" | {_u(float(r['force_rms'].sel(dof=d)), '.3g')} |")
        if "rms_without_dampers" in ds:
            L.append("\n" + _without_dampers_sentence(e))
        if "equal_stroke_scale" in ds and ds.attrs.get("equal_stroke_damper") == str(d):
            L += _equal_stroke_lines(e)
        worst = {str(s): float(ds["stroke_maximum"].sel(strategy=s, damper=d)) for s in ds.strategy.values}
        worst = {k: v for k, v in worst.items() if np.isfinite(v)}
        auth = rec.get("authority")
        if auth and auth.get("fraction_of_base_moment") is not None:
            L.append(f"\nIts authority at the sea's peak (ω = {auth['omega_peak']:.3g} rad/s): a stroke of RMS "
                     f"{lim / 4:g} m (a quarter of the limit, a 3-hour maximum about the limit) moves the mass with "
                     f"an inertial force of RMS {auth['force_rms']:.3g} N, a tower-base moment of RMS "
                     f"{auth['base_moment_rms']:.3g} N·m at its height: "
                     f"{100 * auth['fraction_of_base_moment']:.3g} % of the uncontrolled RMS tower-base moment, "
                     "the most any control of this damper can change it by at that frequency.")
        if lim and worst:
            over = [LABELS[k] for k, v in worst.items() if v > lim]
            L.append("\n" + (f"Expected maximum in {span} beyond the ±{lim:g} m stroke: {', '.join(over)}: the linear "
                              "statistics assume no end stop, so these strategies would hit it."
                              if over else f"Every stable strategy's expected maximum in {span} is within ±{lim:g} m."))
        L.append("")
    return L


def _listed_actuators(ds) -> list[str]:
    """The actuators worth a table: a thruster, an active mass damper, or one with dynamics or limits."""
    if "actuator" not in ds.coords:
        return []
    kinds = dict(zip(map(str, ds.actuator.values), map(str, ds.actuator_kind.values)))
    out = []
    for a in ds.actuator.values:
        r = ds.sel(actuator=a)
        special = any(np.isfinite(float(r[k])) for k in ("actuator_force_limit", "actuator_rate_limit",
                                                         "actuator_bandwidth_hz"))
        if special or kinds.get(str(a), "force") != "force":
            out.append(str(a))
    return out


def _device_table(e: Evaluation) -> list[str]:
    """The actuators as devices (issue 24): their dynamics and limits, each strategy's force against
    the limit (the statistics duration, frequency domain), and the saturated time-domain run."""
    ds = e.statistics
    acts = _listed_actuators(ds)
    delays = ds["actuator_dead_time"].values if "actuator" in ds.coords else np.zeros(0)
    if not acts:
        return ([f"The forces act {float(delays.max()):g} s late (control.dead_time, in whole samples).\n"]
                if delays.size and delays.max() > 0 else [])
    kinds = dict(zip(map(str, ds.actuator.values), map(str, ds.actuator_kind.values)))
    plain = [str(a) for a in ds.actuator.values if str(a) not in acts]

    def none(x: float, fmt: str = ".4g") -> str:
        return "—" if not np.isfinite(x) else format(x, fmt)

    L = ["## Actuators\n", "| actuator | kind | bandwidth [Hz] | dead time [s] | force limit [N] | rate limit [N/s] |",
         "|---|---|---|---|---|---|"]
    for a in acts:
        r = ds.sel(actuator=a)
        L.append(f"| {a} | {kinds.get(a, 'force').replace('_', ' ')} | {none(float(r['actuator_bandwidth_hz']))} | "
                 f"{float(r['actuator_dead_time']):g} | {none(float(r['actuator_force_limit']), '.3g')} | "
                 f"{none(float(r['actuator_rate_limit']), '.3g')} |")
    if plain:
        late = float(ds["actuator_dead_time"].sel(actuator=plain).max())
        L.append(f"\nIdeal forces on {', '.join(plain)}" + (f", {late:g} s late." if late > 0 else "."))
    span = duration_words(float(ds.attrs["statistics_duration"]))
    L += ["", f"Each actuator's force (frequency domain; the expected maximum in {span} by Davenport, the probability "
          "of reaching the limit in that time by Rice):\n",
          "| strategy | " + " | ".join(f"{a}: RMS / max [N] (P)" for a in acts) + " |",
          "|---|" + "---|" * len(acts)]
    for s in ds.strategy.values:
        if s == "uncontrolled":
            continue
        cells = []
        for a in acts:
            r = ds.sel(strategy=s, actuator=a)
            rms, mx, p = (float(r[f"actuator_force_{k}"]) for k in ("rms", "maximum", "exceedance"))
            cells.append("unstable" if not np.isfinite(rms) else
                         f"{rms:.3g} / {mx:.3g}" + (f" ({'< 1e-9' if p < 1e-9 else f'{p:.2g}'})" if np.isfinite(p) else ""))
        L.append(f"| {LABELS[str(s)]} | " + " | ".join(cells) + " |")
    beyond = {str(s): float(ds["force_beyond_actuators"].sel(strategy=s)) for s in ds.strategy.values}
    ideal = {k: v for k, v in beyond.items() if np.isfinite(v) and v > 1e-6}
    if ideal:
        L.append("\n" + ", ".join(f"{LABELS[k]} ({100 * v:.3g} %)" for k, v in ideal.items())
                 + " also push with ideal forces no actuator delivers (that share of the RMS force): baselines on "
                 "every DOF, not designs for these actuators.")
    if "saturated_rms_ratio" in ds:
        L += _saturated_lines(e, acts)
    L.append("")
    return L


def _saturated_lines(e: Evaluation, acts: list[str]) -> list[str]:
    """The saturated time-domain run's table and what it says (generated from its numbers)."""
    ds, m = e.statistics, e.metrics["saturated"]
    tower = "saturated_tower_base_moment_ratio" in ds
    stops = [str(d) for d in ds.damper.values] if "end_stop_impacts_per_hour" in ds else []
    limited = [a for a in acts if np.isfinite(float(ds["actuator_force_limit"].sel(actuator=a)))]
    rated = [a for a in acts if np.isfinite(float(ds["actuator_rate_limit"].sel(actuator=a)))]
    cols = (2 if tower else 1) + len(limited) + len(rated) + 2 * len(stops) + 2
    L = [f"\nWith the limits, in the time domain ({m['record_hours'] * 60:.3g} min of the same sea and noise as the "
         f"linear record, after a lead-in of {m.get('lead_in', 0):.4g} s in which the limited loop leaves the linear "
         "loop's steady state; end stops a stiff spring and dashpot beyond the stroke limit):\n",
         "| strategy | " + ("RMS tower-base moment / linear | DEL limited / linear [N·m] | " if tower else
                           "RMS / linear (first quantity) | ")
         + "".join(f"{a} at force limit | " for a in limited) + "".join(f"{a} at rate limit | " for a in rated)
         + "".join(f"{d} impacts per hour | {d} max stroke [m] | " for d in stops)
         + "peak power [kW] | energy per hour [kWh] |",
         "|---|" + "---|" * cols]
    hit = []
    q0 = str(ds.quantity.values[0])
    sat = m["strategies"]
    for s in ds.strategy.values:
        r = ds.sel(strategy=s)
        if not np.isfinite(float(r["saturated_power_peak"])):
            why = "diverges with the limits" if (sat.get(str(s)) or {}).get("diverged") else "unstable"
            L.append(f"| {LABELS[str(s)]} | {why} |" + " |" * (cols - 1))
            if why.startswith("diverges"):
                hit.append((LABELS[str(s)], "diverges", 0.0))
            continue
        cells = [LABELS[str(s)]]
        if tower:
            cells += [f"{float(r['saturated_tower_base_moment_ratio']):.3f}",
                      f"{float(r['saturated_tower_base_del']):.4g} / {float(r['saturated_tower_base_del_linear']):.4g}"]
        else:
            cells.append(f"{float(r['saturated_rms_ratio'].sel(quantity=q0)):.3f}")
        for a in limited:
            f = float(r["saturated_at_force_limit"].sel(actuator=a))
            cells.append("—" if not np.isfinite(f) else f"{100 * f:.3g} %")
            if np.isfinite(f) and f > 0:
                hit.append((LABELS[str(s)], f"{a}'s force limit", f))
        for a in rated:
            f = float(r["saturated_at_rate_limit"].sel(actuator=a))
            cells.append("—" if not np.isfinite(f) else f"{100 * f:.3g} %")
            if np.isfinite(f) and f > 0:
                hit.append((LABELS[str(s)], f"{a}'s rate limit", f))
        for d in stops:
            k = float(r["end_stop_impacts_per_hour"].sel(damper=d))
            cells += [f"{k:.3g}", f"{float(r['end_stop_stroke_maximum'].sel(damper=d)):.3g}"]
            if k > 0:
                hit.append((LABELS[str(s)], f"{d}'s end stops", k))
        cells += [f"{float(r['saturated_power_peak']) / 1e3:.4g}", f"{float(r['saturated_energy_per_hour']) / 3.6e6:.4g}"]
        L.append("| " + " | ".join(cells) + " |")
    def said(s: str, a: str, v: float) -> str:
        if a == "diverges":
            return f"{s} diverges with the limits"
        if "end stops" in a:
            return f"{s} on {a} ({v:.3g} impacts per hour)"
        return f"{s} at {a} {100 * v:.3g} % of the time"

    L.append("\n" + ("Limits reached: " + "; ".join(said(*h) for h in hit) + "." if hit else
                      "No strategy reaches a force limit, a rate limit or an end stop in this record."))
    return L


def _wave_drift_lines(e: Evaluation) -> list[str]:
    """The mean and slow drift in the truth sea (issue 25), from the dataset's numbers."""
    ds, m = e.statistics, e.metrics.get("wave_drift")
    if not m or "wave_drift_mean_force" not in ds:
        return []
    fx = float(ds["wave_drift_mean_force"].sel(drift_dof="surge"))
    sx = float(ds["wave_drift_slow_force_rms"].sel(drift_dof="surge"))
    origin = ("WAMIT's mean drift file (its coefficients for its own body's motion, not the coupled model's)"
              if m.get("source") == "table" else "The far field of the BEM")
    tail = "" if m.get("source") == "table" else ", on the coupled model's motion"
    L = ["## Wave drift (second order, beyond the text)\n",
         f"{origin} gives a mean drift force of {fx:.4g} N in surge and a slow-drift force of RMS "
         f"{sx:.4g} N (Newman's approximation) in this sea{tail}."]
    if m["unmoored"]:
        L.append(f"{', '.join(m['unmoored'])} has no restoring: the mean force pushes the platform away, no static "
                 "offset exists, and a mooring or dynamic positioning must take it.")
    else:
        off = {str(d): float(ds["wave_drift_offset"].sel(dof=d)) for d in ds.dof.values}
        parts = [f"{d} {v:.4g} {dof_unit(d)}" for d, v in off.items() if d in e.dof_names[: e.truth.n_rigid]]
        L.append("Its mean offset (the static solution of the coupled stiffness): " + ", ".join(parts) + ".")
    if m.get("diffraction_defect_max") is not None:
        rr = {d: v for d, v in m["radiated_power_error"].items() if v is not None}
        L.append(f"The far field against the near field over the sea's band (a mesh's error shows here): the fixed "
                 f"body's optical theorem holds to {100 * m['diffraction_defect_max']:.2g} %; the power each DOF's "
                 "motion radiates through a large circle differs from its radiation damping's by at most "
                 + ", ".join(f"{d} {100 * v:.2g} %" for d, v in rr.items()) + " of the damping's largest over the band.")
    L.append("")
    return L


def _load_lines(e: Evaluation) -> list[str]:
    """Each response split by load on the truth plant (issue 25): the first-order waves (the tables
    above), and each load beside them (:attr:`semisub.experiment.SeaState.loads`), their RMS and
    means; the sentences generated from the numbers."""
    ds, m = e.statistics, e.metrics.get("loads")
    if not m or "load_rms" not in ds:
        return []
    loads = [str(k) for k in ds["load"].values]
    qs = [str(q) for q in ds.quantity.values]
    tower = "load_tower_base_moment_rms" in ds
    L = ["## Loads beside the waves (beyond the text)\n"]
    if "wind" in m and m["wind"].get("rotor"):
        r = m["wind"]["rotor"]
        theta = float(r.get("direction") or 0.0)
        aside = (f" Blowing at {theta:g}° to the platform's x axis, the rotor facing it: its fore-aft part, "
                 f"{np.cos(np.radians(theta)):.3g} × the thrust and {np.cos(np.radians(theta)) ** 2:.3g} × the damping, "
                 "acts on the model; the side-to-side part is left out." if theta else "")
        L.append(f"Wind on the rotor: {r['hub_speed']:.3g} m/s at the hub ({r['hub_height']:.4g} m above the still-water "
                 f"level), mean thrust {r['mean_thrust']:.4g} N, dT/dU = {r['thrust_derivative']:.4g} N·s/m (the "
                 "aerodynamic damping on the hub's fore-aft velocity, in the design model and the truth plant)." + aside)
    lf = e.metrics.get("loads_force_model")
    seen = (f"The whole-sea IMSC's force-model observer and the H2 bound were designed with the fluctuating part of "
            f"{', '.join(lf['loads'])} beside the waves; every other design saw the waves alone." if lf else
            "The controllers were designed for the waves alone.")
    L.append("Each load is independent of the first-order waves (second order, or another source), so the total RMS "
             f"about the mean is the root sum of squares of the columns. {seen} The loads pass through the same "
             "loops:\n")
    head = "| strategy | quantity | waves RMS | " + " | ".join(f"{k} RMS | {k} mean" for k in loads) + " |"
    L += [head, "|---|---|---|" + "---|---|" * len(loads)]

    def cell(v: float, scale: float = 0.0) -> str:
        if not np.isfinite(v):
            return "—"
        return "0" if abs(v) <= 1e-9 * scale else f"{v:.4g}"

    for s_ in ds.strategy.values:
        for q in qs + (["tower-base moment"] if tower else []):
            if q in qs:
                label, unit = quantity_label(q, e.dof_names)
                w = float(ds["rms"].sel(strategy=s_, quantity=q))
                vals = [(float(ds["load_rms"].sel(load=k, strategy=s_, quantity=q)),
                         float(ds["load_mean"].sel(load=k, strategy=s_, quantity=q))) for k in loads]
            else:
                label, unit = "tower-base moment", "N·m"
                w = float(ds["tower_base_moment_rms"].sel(strategy=s_))
                vals = [(float(ds["load_tower_base_moment_rms"].sel(load=k, strategy=s_)),
                         float(ds["load_tower_base_moment_mean"].sel(load=k, strategy=s_))) for k in loads]
            if not np.isfinite(w) and not any(np.isfinite(v[0]) for v in vals):
                continue
            big = max([abs(x) for v in vals for x in v if np.isfinite(x)] + ([w] if np.isfinite(w) else []) + [0.0])
            L.append(f"| {s_} | {label} [{unit}] | {cell(w)} | "
                     + " | ".join(f"{cell(a)} | {cell(b, big)}" for a, b in vals) + " |")
    L.append("")
    rigid = [d for d in e.dof_names[: e.truth.n_rigid]]
    for k in loads:
        off = ds["load_mean_displacement"].sel(load=k, strategy="uncontrolled")
        top = max([abs(float(off.sel(dof=d))) for d in rigid if np.isfinite(float(off.sel(dof=d)))] + [0.0])
        parts = [f"{d} {cell(float(off.sel(dof=d)), top)} {dof_unit(d)}" for d in rigid
                 if np.isfinite(float(off.sel(dof=d)))]
        rec = m.get(k, {})
        if parts:
            L.append(f"Uncontrolled mean offset and tilt under {k}: " + ", ".join(parts) + ".")
        if rec.get("drifting"):
            L.append(f"{k}'s mean acts on {', '.join(rec['drifting'])}, which has no restoring (no mooring): the "
                     "platform drifts under it, so it has no mean offset.")
        for d, v in rec.get("beyond_linear", {}).items():
            L.append(f"The mean {d} under {k}, {v:.4g} rad ({np.degrees(v):.3g}°), is beyond the {np.degrees(LINEAR_TILT):g}° within which the "
                     "model, linear about the undisplaced platform, holds: its hydrostatics and lines would need "
                     "relinearising at the offset.")
        if not rec.get("components", 1):
            continue  # a mean-only load: no RMS to compare
        unc = ds["load_rms"].sel(load=k, strategy="uncontrolled")
        wav = ds["rms"].sel(strategy="uncontrolled")
        big = [quantity_label(q, e.dof_names)[0] for q in qs
               if np.isfinite(float(unc.sel(quantity=q))) and float(unc.sel(quantity=q)) > float(wav.sel(quantity=q))]
        if tower and float(ds["load_tower_base_moment_rms"].sel(load=k, strategy="uncontrolled")) > \
                float(ds["tower_base_moment_rms"].sel(strategy="uncontrolled")):
            big.append("the tower-base moment")
        L.append(f"Uncontrolled, {k}'s RMS exceeds the waves' in " + ", ".join(big) + "." if big else
                 f"Uncontrolled, the waves' RMS exceeds {k}'s in every quantity.")
        worse = []
        for s_ in ds.strategy.values:
            if s_ == "uncontrolled":
                continue
            for q in qs:
                a, b = float(ds["load_rms"].sel(load=k, strategy=s_, quantity=q)), float(unc.sel(quantity=q))
                if np.isfinite(a) and np.isfinite(b) and b > 0 and a > 2 * b:
                    worse.append(f"{s_} {quantity_label(q, e.dof_names)[0]} {a / b:.3g} ×")
        if worse:
            L.append(f"Strategies that more than double {k}'s RMS against uncontrolled: " + "; ".join(worse) + ".")
    if "loads_time_std_ratio" in ds:
        r = ds["loads_time_std_ratio"]
        dev = np.abs(r.values - 1)
        if np.any(np.isfinite(dev)):
            i, j = np.unravel_index(np.nanargmax(dev), dev.shape)
            td = e.metrics["loads_time_domain"]
            L.append(f"Time domain with the waves and every load together ({win_length(e):.0f} s record, from the "
                     + ("steady state of both" if td["static_start"] else
                        "waves' and the loads' fluctuating steady state and the mean load's static state on the DOFs "
                        "with restoring; its part on the unmoored DOFs has none, so the record holds that start-up")
                     + f"): each quantity's standard deviation over the frequency domain's √(waves² + Σ loads²) is "
                     f"within {100 * float(dev[i, j]):.1f} % for every stable loop (the largest: "
                     f"{r.strategy.values[i]}, {quantity_label(str(r.quantity.values[j]), e.dof_names)[0]}).")
    L.append("")
    return L


def win_length(e: Evaluation) -> float:
    """The statistics window of the time-domain records [s]."""
    return float(e.metrics["statistics_window"]["length"])


def _member_lines(e: Evaluation) -> list[str]:
    """The members' linearised drag and its check against the quadratic drag (issue 25), from the
    dataset's numbers."""
    ds, m = e.statistics, e.metrics.get("members")
    if not m or "viscous_damping" not in ds:
        return []
    rigid = [str(d) for d in ds.rigid_dof.values]
    L = ["## Members: viscous drag (Morison, beyond the text)\n",
         f"The members' drag linearised in this sea (the uncontrolled response, a fixed point reached in "
         f"{m['iterations']} steps), against the radiation damping at the sea's peak ({m['peak_frequency']:.3g} rad/s):\n",
         "| DOF | drag damping | radiation damping at the peak | ratio |", "|---|---|---|---|"]
    for d in rigid:
        b, c = float(ds["viscous_damping"].sel(rigid_dof=d)), float(ds["radiation_damping_at_peak"].sel(rigid_dof=d))
        unit = "N·s/m" if dof_unit(d) == "m" else "N·m·s/rad"
        L.append(f"| {d} | {b:.4g} {unit} | {c:.4g} {unit} | {_g(b / c if c > 0 else None, '.3g')} |")
    speeds = {k: v["rms_relative_speed"] for k, v in m["members"].items() if v["rms_relative_speed"] is not None}
    if speeds:
        top = max(speeds, key=speeds.get)
        L.append(f"\nThe largest RMS relative speed across a member: {speeds[top]:.3g} m/s ({top}).")
    q = m.get("quadratic_damping")
    if q:
        parts = [f"{d} {v['equivalent_damping']:.4g} {'N·s/m' if dof_unit(d) == 'm' else 'N·m·s/rad'} at "
                 f"{v['rms_velocity']:.3g} {dof_unit(d)}/s RMS" for d, v in q.items() if v["equivalent_damping"] > 0]
        if parts:
            L.append("\nOf the drag damping, the platform's own quadratic drag (platform.quadratic_damping, "
                     "√(8/π) σ B_q per DOF) gives " + "; ".join(parts) + ".")
    if "quadratic_drag_rms_ratio" in ds:
        L += ["", "The check: every stable strategy rerun in the time domain on the same draws with the quadratic "
              "drag itself in place of its linearisation (RMS ratio, quadratic over linearised):\n"]
        qs = [str(q) for q in ds.quantity.values]
        tower = "quadratic_drag_tower_base_moment_ratio" in ds
        L.append("| strategy | " + " | ".join(qs) + (" | tower-base moment |" if tower else " |"))
        L.append("|---|" + "---|" * (len(qs) + tower))
        worst = (0.0, None, None)
        for s_ in ds.strategy.values:
            r = ds["quadratic_drag_rms_ratio"].sel(strategy=s_)
            vals = [float(r.sel(quantity=q)) for q in qs]
            if tower:
                vals.append(float(ds["quadratic_drag_tower_base_moment_ratio"].sel(strategy=s_)))
            if not np.all(np.isfinite(vals)):
                L.append(f"| {s_} | " + " | ".join("unstable" for _ in vals) + " |")
                continue
            L.append(f"| {s_} | " + " | ".join(f"{v:.3f}" for v in vals) + " |")
            k = int(np.argmax(np.abs(np.array(vals) - 1)))
            if abs(vals[k] - 1) > abs(worst[0]):
                worst = (vals[k] - 1, str(s_), (qs + ["tower-base moment"])[k])
        if worst[1] is not None:
            L.append(f"\nThe largest departure: {100 * worst[0]:+.1f} % ({worst[1]}, {worst[2]}). Both runs share "
                     "the draws; the drag is linearised at the uncontrolled response, so a controller that changes "
                     "the response sees a drag the linearisation did not.")
    if "self_consistent_drag_rms_ratio" in ds:
        qs = [str(q) for q in ds.quantity.values]
        tower = "self_consistent_drag_tower_base_moment_ratio" in ds
        L += ["", "The drag linearised about each loop's own response instead (a fixed point on the truth plant with "
              "the loop closed): RMS over the tables' (the uncontrolled linearisation):\n",
              "| strategy | " + " | ".join(qs) + (" | tower-base moment |" if tower else " |"),
              "|---|" + "---|" * (len(qs) + tower)]
        for s_ in ds.strategy.values:
            vals = [float(ds["self_consistent_drag_rms_ratio"].sel(strategy=s_, quantity=q)) for q in qs]
            if tower:
                vals.append(float(ds["self_consistent_drag_tower_base_moment_ratio"].sel(strategy=s_)))
            L.append(f"| {s_} | " + " | ".join(f"{v:.3f}" if np.isfinite(v) else "—" for v in vals) + " |")
    L += _harmonic_lines(ds)
    L.append("")
    return L


def _harmonic_lines(ds) -> list[str]:
    """The frequency domain with the drag's harmonics against the time domain with the quadratic
    drag itself (both over the tables' frequency domain), and the largest departure, from the
    dataset's numbers."""
    if "harmonic_drag_rms_ratio" not in ds:
        return []
    qs = [str(q) for q in ds.quantity.values]
    tower = "harmonic_drag_tower_base_moment_ratio" in ds
    td = "quadratic_drag_rms_ratio" in ds
    beside = ", and the time domain's with the quadratic drag beside it (FD / TD)" if td else ""
    L = ["", "The frequency domain with the drag's harmonics: linearised about each loop's own response, with the "
         "second- and third-order (Wiener–Hermite) terms of the quadratic drag, and the heave plates' and other "
         "one-directional elements' fifth order and up in closed form, which no linearisation has, put "
         f"through the loop (`semisub.hydro.harmonics`). RMS over the tables'{beside}:\n",
         "| strategy | " + " | ".join(qs) + (" | tower-base moment |" if tower else " |"),
         "|---|" + "---|" * (len(qs) + tower)]
    worst = (0.0, None, None)
    for s_ in ds.strategy.values:
        fd = [float(ds["harmonic_drag_rms_ratio"].sel(strategy=s_, quantity=q)) for q in qs]
        tdv = [float(ds["quadratic_drag_rms_ratio"].sel(strategy=s_, quantity=q)) for q in qs] if td else [np.nan] * len(qs)
        if tower:
            fd.append(float(ds["harmonic_drag_tower_base_moment_ratio"].sel(strategy=s_)))
            tdv.append(float(ds["quadratic_drag_tower_base_moment_ratio"].sel(strategy=s_))
                       if "quadratic_drag_tower_base_moment_ratio" in ds else np.nan)
        cells = []
        for k, (a, b) in enumerate(zip(fd, tdv)):
            if not np.isfinite(a):
                cells.append("—")
                continue
            cells.append(f"{a:.3f}" + (f" / {b:.3f}" if np.isfinite(b) else ""))
            if np.isfinite(b) and abs(b / a - 1) > abs(worst[0]):
                worst = (b / a - 1, str(s_), (qs + ["tower-base moment"])[k])
        L.append(f"| {s_} | " + " | ".join(cells) + " |")
    if worst[1] is not None:
        spread = ds["rms_record_spread"].sel(strategy=worst[1]) if "rms_record_spread" in ds else None
        sp = "" if spread is None or worst[2] not in qs else \
            (f" Over a record this long the linear record's RMS alone spreads by "
             f"{100 * float(spread.sel(quantity=worst[2])):.1f} % (one standard deviation) about the exact one; the "
             "harmonics' part of the quadratic record, lines at 2–5 × the wave frequencies, is not in that spread.")
        L.append(f"\nThe time domain with the quadratic drag departs from this frequency domain by at most "
                 f"{100 * worst[0]:+.1f} % ({worst[1]}, {worst[2]}).{sp}")
    return L


def _loads_model_sentence(lf: dict | None, cutoff: float) -> str:
    """What the designs know of the loads beside the waves (``evaluation.loads_in_design``)."""
    if lf is None:
        return ""
    share = ", ".join(f"{d} {100 * v:.0f} %" for d, v in lf["variance_ratio"].items())
    return (f" Beside it, the same two designs model the fluctuating part of the {', '.join(lf['loads'])} load: "
            f"{lf['resonators']} resonators ({lf['states']} states) over {lf['band'][0]:.3g}–{lf['band'][1]:.3g} rad/s "
            f"carrying its whole variance above the cut-off {cutoff:.3g} rad/s ({share} of each loaded DOF's; "
            "the rest is slower, quasi-static to the loop); R² of the variance per band "
            + ", ".join(f"{d} {v:.3f}" for d, v in lf["r2_band_variance"].items())
            + ". The H2 bound weights each response by its uncontrolled RMS with these loads, and its cost "
            "(column below) includes them.")


def render_evaluation_report(e: Evaluation, figures: list[str] | None = None) -> str:
    """The comparison tables and what they say (generated from the numbers of ``e.statistics``),
    and the list of the ``figures`` (PNG names under ``figures/``) written beside it."""
    m, ds = e.metrics, e.statistics
    win = m["statistics_window"]
    sf = m["shaping_filter"]
    dof = ds.attrs["equal_effort_dof"]
    target = float(ds.attrs["equal_effort_force_rms"])
    free = [str(d) for d in ds.free_dof.values] if "free_dof" in ds.coords else []
    L = ["# semisub: the whole sea on an independent truth plant\n",
         "## How to read this report\n",
         "- **Stability margin** [1/s]: −max Re(s) of the closed loop's eigenvalues (log z/T); > 0 is "
         "asymptotically stable. The uncontrolled margin is its least damped mode's"
         + (f", the one at {m['least_stable_frequency']['uncontrolled']:.4g} rad/s "
            f"({m['least_stable_frequency']['uncontrolled'] / (2 * np.pi):.4g} Hz"
            + (f": {m['least_stable_mode']} of the design model" if m.get("least_stable_mode") else "") + ")"
            if isinstance(m.get("least_stable_frequency"), dict) and "uncontrolled" in m["least_stable_frequency"]
            else "")
         + f" (the tower's own structural damping is ζ = {m['structural_damping_ratio']:g}); a loop changes it by "
         "damping the modes it controls and, through its observer's and actuators' spillover, those it does not "
         "(which can lower it: the findings say where).",
         "- **Frequency domain** (the tables): the exact steady-state RMS of each loop from its transfer "
         "functions over the sea's components and the sensors' noise (the components' bins refined where the "
         "uncontrolled plant resonates more narrowly than they are wide; a loop whose resonance is still "
         "narrower is named in the findings, with how far its numbers may be off). **Time domain**: the same loop "
         f"simulated for {win['length']:.0f} s from the sea's steady state; the two are compared below.",
         *([f"- **Drift**: the unmoored {', '.join(free)} has no restoring force, so its position random-walks "
            "under noise and low-frequency forces. What is reported is its **wave-frequency** part (a 2nd-order "
            f"high-pass at {m['wave_frequency_cutoff']:.4g} rad/s of the displacement, realised on the measured "
            "velocity); the rest is the drift, reported on its own."] if free else []),
         ("- **Equal effort**: no controlled strategy was run (`evaluation.strategies` = []), so there is "
          "nothing to compare." if _alone(e.statistics) else
          f"- **Equal effort**: each strategy's effort scalar is set so that it spends the single-segment "
          f"IMSC's RMS {dof} {_what(dof)} ({target:.4g} {force_unit(dof)}); only then can one row be called "
          "better than another." if np.isfinite(target) else
          "- **Equal effort**: the single-segment IMSC, whose effort the others would match, is unstable on "
          "the truth plant, so no strategy is compared at equal effort."),
         "- **Effort scale**: the factor on every controlled mode's weight (R* or R22) and, for the LQG and "
         "the H2 bound, on their control weight: **above 1 is less effort**, below 1 more. Each strategy runs at "
         "1 by default, except the whole-sea IMSC, whose default is the scale at which it spends the "
         f"single-segment IMSC's RMS {dof} {_what(dof)} (its forces on the other DOFs are not matched; "
         "`evaluation.whole_sea_effort` sets the scale instead).",
         "- **H2 bound**: the H2-optimal controller on the truth plant itself, with the sea's force as a "
         "shaping filter, the same sensors and noise, weighting the reported responses (each over its "
         "uncontrolled RMS) against every actuator's force (each over a reference force): no linear "
         "controller has a lower **H2 cost** (column below) for that weighting.",
         "- The dissertation's numbers (Table 5.2 and its ~50 % reductions) are for one segment's model "
         "driven by that segment's force; they do not apply to this truth plant.\n",
         "## Truth plant and sea\n",
         *_sea_words(m.get("sea")),
         f"Cummins equation, radiation memory fitted by a state space of order {m['radiation_fit']['order']} "
         f"(R² kernel {m['radiation_fit']['r2_kernel']:.5f}, damping {m['radiation_fit']['r2_damping']:.5f}, "
         f"added mass {m['radiation_fit']['r2_added_mass']:.5f}); tower structural damping ζ = "
         f"{m['structural_damping_ratio']:g}; sea: {len(e.sea_frequencies)} random-phase components "
         f"{e.sea_frequencies[0]:.3g}–{e.sea_frequencies[-1]:.3g} rad/s" + _grid_words(m.get("truth_grid"))
         + f"; time step {e.t[1] - e.t[0]:.3g} s. "
         f"Force model of the sea (H2 bound and the whole-sea observer): {sf['resonators']} fourth-order "
         f"resonators ({sf['states']} states) over {sf['band'][0]:.3g}–{sf['band'][1]:.3g} rad/s, variance "
         + ", ".join(f"{d} {v:.3f}" for d, v in sf["variance_ratio"].items()) + " of the sea's, spectral R² "
         + ", ".join(f"{d} {v:.4f}" for d, v in sf["r2_density"].items()) + "."
         + _loads_model_sentence(m.get("loads_force_model"), m["wave_frequency_cutoff"]) + "\n",
         "## Every strategy at its default effort (frequency domain)\n"]
    L += _default_table(e)
    L.append("")
    L.append(f"Time domain against frequency domain (ratio of RMS; record {win['length']:.0f} s, the "
             f"sea's difference period 2π/Δω = {win['difference_period']:.0f} s):\n")
    L += _time_table(e)
    L.append("")
    sentence = _time_sentence(e)
    if sentence:
        L.append(sentence)
    L += [] if _alone(e.statistics) else _equal_effort_table(e) if np.isfinite(target) else [
        "## At equal effort\n", "No comparison: the single-segment IMSC is unstable on the truth plant.\n"]
    L += _damper_table(e)
    L += _device_table(e)
    L += _member_lines(e)
    L += _wave_drift_lines(e)
    L += _load_lines(e)
    L += _whole_sea_lines(m["whole_sea"])
    L += _filter_lines(m)
    L.append("## What the numbers say\n")
    L += _findings(e)
    L += _figure_list(figures or [])
    return "\n".join(L) + "\n"


FIGURE_CAPTIONS = (
    ("tradeoff_stroke_", "the trade-off against each mass damper's RMS stroke: tower-base moment RMS and DEL, "
                         "the passive damper's point and the plant without it"),
    ("tradeoff_", "the trade-off curves: RMS response against RMS control force, moment and mean power, "
                  "one curve per strategy, the equal-effort point marked"),
    ("psd_", "response spectra of every strategy (time domain, Welch), the sea band shaded and the "
             "whole-sea model's resonance marked"),
    ("time_", "time histories on the truth plant"),
    ("filter_bank", "gains of the all-segment scheme's measurement filters"),
    ("controller_frequency_response", "the all-segment controller's force per measured velocity"),
    ("rms_reductions", "RMS reductions of every strategy, per DOF"),
)


def _alone(ds) -> bool:
    """Only the uncontrolled response was run (``evaluation.strategies = []``): nothing to compare."""
    return list(ds.strategy.values) == ["uncontrolled"]


def _filter_lines(m: dict) -> list[str]:
    """The all-segment scheme's filters and controller (none where it was not run)."""
    if m.get("filters") is None:
        return []
    L = ["## The dissertation's all-segment scheme: its filters (their phase lag enters the loop)\n",
         "| segment | band [rad/s] | type | gain at Ω_i | phase lag at Ω_i |", "|---|---|---|---|---|"]
    for f in m["filters"]:
        up = "∞" if f["upper"] is None else f"{f['upper']:.4f}"
        L.append(f"| {f['segment']} | {f['lower']:.4f} – {up} | {f['type']} | {f['gain_at_centre']:.3f} | {f['phase_lag_at_centre_deg']:.1f}° |")
    L.append(f"\nAll-segment controller: one discrete LTI system of {m['controller_states']} states, spectral radius "
             f"{m['controller_eigenvalues_max_abs']:.6f}.\n")
    poor = m.get("poor_realisation") or {}
    if poor:
        L.append("The forces realise some segments' designed modal forces (Eq. 4.51) only approximately, so those "
                 "segments' closed loops are the realised ones, not the designs': "
                 + "; ".join(f"segment {seg}: " + ", ".join(f"{mode} {100 * v:.0f} % misfit" for mode, v in modes.items())
                             for seg, modes in poor.items()) + ".\n")
    return L


def _whole_sea_lines(ws: dict | None) -> list[str]:
    """The whole-sea design's model frequency, size and each mode's owner (none where it was not run)."""
    if ws is None:
        return []
    L = ["## The whole-sea IMSC\n",
         f"Resonance model W at Ω = {ws['omega']:.4f} rad/s; controller of {ws['controller_states']} states. "
         "Owner of each controlled mode (the frequency of the model its gain comes from) and its "
         "closed-loop eigenvalue there:\n", "| mode | owner frequency [rad/s] | closed loop [1/s] |", "|---|---|---|"]
    for lab, w in ws["owners"].items():
        re_, im_ = ws["closed_loop"][lab]
        L.append(f"| {lab} | {w:.4f} | {re_:.4g}" + (f" ± {im_:.4g}i" if im_ else "") + " |")
    return L + [""]


def _figure_list(figures: list[str]) -> list[str]:
    """A "Figures" section naming every PNG written, grouped by what it shows."""
    if not figures:
        return []
    L = ["\n## Figures\n"]
    for prefix, caption in FIGURE_CAPTIONS:
        names = [f for f in figures if f.startswith(prefix) and not (prefix == "tradeoff_"
                                                                     and f.startswith("tradeoff_stroke_"))]
        if names:
            L.append(f"- {caption[0].upper() + caption[1:]}: " + ", ".join(f"`figures/{f}`" for f in names) + ".")
    return L + [""]


HEADLINE_CHANGE = 0.005
"""A change of RMS below this share is "no change" in the headline."""


def _headline(e: Evaluation) -> list[str]:
    """What the default-effort numbers show first, generated from them: per strategy the changes of
    the RMS responses (and the tower-base moment) beyond ±0.5 %, the implementable strategies' best
    against the H2 bound's (ideal forces)."""
    ds, names = e.statistics, e.dof_names
    quantities = [str(q) for q in ds.quantity.values]
    lab = {q: quantity_label(q, names)[0] for q in quantities}
    tower = "tower_base_moment_rms_reduction" in ds
    out, best = [], None
    for s in ds.strategy.values:
        if s == "uncontrolled":
            continue
        r = ds.sel(strategy=s)
        red = {lab[q]: _f(r["rms_reduction"].sel(quantity=q)) for q in quantities}
        if tower:
            red["tower-base moment"] = _f(r["tower_base_moment_rms_reduction"])
        red = {k: v for k, v in red.items() if np.isfinite(v)}
        if not red:
            continue
        if str(s) != "h2":
            k = max(red, key=red.get)
            if best is None or red[k] > best[2]:
                best = (str(s), k, red[k])
        cut = [f"{k} {100 * v:.1f} %" for k, v in red.items() if v > HEADLINE_CHANGE]
        raised = [f"{k} {100 * -v:.1f} %" for k, v in red.items() if v < -HEADLINE_CHANGE]
        if not cut and not raised:
            out.append(f"{LABELS[str(s)]} changes no RMS by more than {100 * HEADLINE_CHANGE:.1f} %")
        else:
            out.append(f"{LABELS[str(s)]} " + "; ".join(
                ([f"lowers {', '.join(cut)}"] if cut else []) + ([f"raises {', '.join(raised)}"] if raised else [])))
    if not out:
        return []
    head = "- **At the default efforts**: " + "; ".join(out) + "."
    if best is not None and "h2" in ds.strategy.values:
        h = ds.sel(strategy="h2")
        key = next((q for q in quantities if lab[q] == best[1]), None)
        hb = _f(h["tower_base_moment_rms_reduction"]) if key is None else _f(h["rms_reduction"].sel(quantity=key))
        head += (f" The most any implementable strategy takes off is {100 * best[2]:.1f} % ({LABELS[best[0]]}, "
                 f"{best[1]}); the H2 bound, on ideal forces, takes {100 * hb:.1f} % off the {best[1]}"
                 + _bound_effort(ds, best[0]) + ".")
    return [head]


def _bound_effort(ds, against: str) -> str:
    """The H2 bound's RMS force on the effort DOF at the default efforts beside a strategy's (its
    reduction is not a like-for-like comparison when it spends far more)."""
    dof = ds.attrs.get("equal_effort_dof")
    if dof is None or "force_rms" not in ds or dof not in [str(d) for d in ds.dof.values]:
        return ""
    fb, fa = (_f(ds["force_rms"].sel(strategy=s, dof=dof)) for s in ("h2", against))
    if not (np.isfinite(fb) and np.isfinite(fa)) or fa <= 0:
        return ""
    return (f", spending {fb / fa:.3g} × the {LABELS[against]}'s RMS {dof} {_what(dof)} ({fb:.3g} against "
            f"{fa:.3g} {force_unit(dof)})")


MARGIN_DROP = 2.0
"""How many times smaller than the uncontrolled margin a stable loop's may be before the report names it."""


def _margin_sentence(ds) -> str:
    """The stable loops whose margin is well below the uncontrolled plant's, from the margins."""
    margin = ds["stability_margin"]
    m0 = float(margin.sel(strategy="uncontrolled"))
    low = [(LABELS[str(s)], float(margin.sel(strategy=s))) for s in ds.strategy.values
           if s != "uncontrolled" and 0 < float(margin.sel(strategy=s)) < m0 / MARGIN_DROP]
    if not low or not m0 > 0:
        return ""
    return (" " + ", ".join(f"{n} ({v:.3g} 1/s, {m0 / v:.3g} × smaller)" for n, v in low)
            + f" {'has' if len(low) == 1 else 'have'} less margin than the uncontrolled plant ({m0:.3g} 1/s): "
            "a loop moves the modes it does not control too (its observer's and actuators' spillover, on a truth "
            "plant it was not designed on), here toward instability.")


UNMATCHED = 1.5
"""How many times (or fractions of) the matched strategy's RMS force on another DOF, or its mean
power, a strategy at equal effort may spend before the report says so (equal effort matches one
DOF's force only)."""


def _unmatched_effort(ds, s: str, ref: str) -> str:
    """What a strategy matched at equal effort on one DOF's force spends beyond it: the other rigid
    DOFs' RMS forces and the mean power, where they differ from the reference's by more than
    :data:`UNMATCHED` times."""
    dof = ds.attrs["equal_effort_dof"]
    parts = []
    if "equal_effort_force_rms" in ds:
        for d in [str(x) for x in ds.rigid_dof.values]:
            if d == dof:
                continue
            a, b = (float(ds["equal_effort_force_rms"].sel(strategy=x, rigid_dof=d)) for x in (s, ref))
            if np.isfinite(a) and np.isfinite(b) and b > 0 and not 1 / UNMATCHED <= a / b <= UNMATCHED:
                parts.append(f"{a / b:.3g} × the RMS {d} {_what(d)} ({a:.3g} against {b:.3g} {force_unit(d)})")
    if "equal_effort_power_mean" in ds:
        a, b = (float(ds["equal_effort_power_mean"].sel(strategy=x)) for x in (s, ref))
        if np.isfinite(a) and np.isfinite(b) and b > 0 and not 1 / UNMATCHED <= a / b <= UNMATCHED:
            parts.append(f"{a / b:.3g} × the mean power ({a:.3g} against {b:.3g} W)")
    if not parts:
        return ""
    return (f" Only the {dof} {_what(dof)} is matched: beside the {LABELS[ref]}, the {LABELS[s]} spends "
            + ", ".join(parts) + ".")


def _above_uncontrolled(h2c: dict[str, float]) -> str:
    """The strategies whose H2 cost exceeds the uncontrolled plant's (worse than no control by that
    weighting), from the costs."""
    ref = h2c.get("uncontrolled")
    worse = [LABELS[s] for s, v in h2c.items() if s != "uncontrolled" and ref is not None and v > ref]
    return ("" if not worse else f"; {', '.join(worse)} {'is' if len(worse) == 1 else 'are'} above the uncontrolled "
            f"plant's {ref:.4g}: by this weighting {'it does' if len(worse) == 1 else 'they do'} worse than no control "
            "(the weighting counts every response and force; the tables show which responses they lower)")


def _sea_words(sea: dict | None) -> list[str]:
    """The sea state the numbers are for, in one line (the dissertation's convention spelt out)."""
    if not sea:
        return []
    name = {"bretschneider": "Bretschneider", "pierson_moskowitz": "Pierson–Moskowitz", "jonswap": "JONSWAP"}.get(
        sea["spectrum"], sea["spectrum"])
    gamma = f", γ = {sea['peak_enhancement']:g}" if sea.get("peak_enhancement") else ""
    conv = (f"in the dissertation's convention: its energy m₀ = {sea['energy']:.4g} m² is Hs² (the standard "
            f"convention's Hs²/16 × 16), as much as a standard sea of Hs = {sea['standard_height']:.3g} m"
            if sea["convention"] == "dissertation" else f"standard convention, m₀ = {sea['energy']:.4g} m² = Hs²/16")
    return [f"The sea: {name}, Hs = {sea['significant_wave_height']:g} m, peak period "
            f"{sea['peak_period']:.3g} s{gamma}, {conv}.\n"]


def _grid_words(g: dict | None) -> str:
    """The truth grid's refinement, in the report's sea sentence."""
    if not g or not g["refined"]:
        return ""
    at = ", ".join(f"{r['omega']:.4g} rad/s (half-width {r['half_width']:.2g} 1/s, +{r['added']})" for r in g["refined"])
    return (f" ({g['equal_bins']} equal bins (`evaluation.truth_components`), split finer around the uncontrolled "
            f"plant's resonance{'s' if len(g['refined']) > 1 else ''} at {at}, which they did not resolve)")


def _unresolved_lines(e: Evaluation) -> list[str]:
    """Each default-effort loop whose resonance the sea's grid does not resolve, from the grid check."""
    g = e.metrics.get("truth_grid") or {}
    out = []
    for name, u in (g.get("unresolved") or {}).items():
        out.append(f"- **Not resolved by the sea's grid**: {LABELS.get(name, name)}'s resonance at {u['omega']:.4g} rad/s "
                   f"(half-width {u['half_width']:.2g} 1/s) is narrower than the components there ({u['spacing']:.2g} "
                   f"rad/s apart) resolve: its frequency-domain numbers may be off by −{100 * u['low']:.0f} % to "
                   f"+{100 * u['error']:.0f} %, and its time-domain check shares the grid, so it cannot show it; "
                   f"`evaluation.truth_components` ≥ {u['resolving_count']} resolves it.")
    return out


def _findings(e: Evaluation) -> list[str]:
    """Statements generated from the numbers of ``e.statistics`` (no fixed text about a result:
    each comparison's words follow from the numbers it compares)."""
    ds, names = e.statistics, e.dof_names
    quantities = [str(q) for q in ds.quantity.values]
    dof = ds.attrs["equal_effort_dof"]
    lab = {q: quantity_label(q, names)[0] for q in quantities}
    margin = ds["stability_margin"]
    if _alone(ds):
        return ["- Only the uncontrolled response was run (`evaluation.strategies` = [], or `--strategies ''`): "
                "no strategy to compare; every number above is the plant's own."]
    L = _unresolved_lines(e) + _headline(e)
    unstable = [LABELS[str(s)] for s in ds.strategy.values if s != "uncontrolled" and float(margin.sel(strategy=s)) <= 0]
    L.append("- Stability on the truth plant: " + ("every controlled loop is asymptotically stable (margins in "
             "the first table)." if not unstable else f"**not stable**: {', '.join(unstable)}.")
             + _margin_sentence(ds))

    def at_equal(s: str) -> dict[str, float] | None:
        if s not in ds.strategy.values or not np.isfinite(float(ds["equal_effort_scale"].sel(strategy=s))):
            return None
        return {q: float(ds["equal_effort_rms"].sel(strategy=s, quantity=q)) for q in quantities}

    one, ws, allseg, bound = at_equal("single_segment"), at_equal("whole_sea"), at_equal("all_segments"), at_equal("h2")
    if one and ws:
        better = [q for q in quantities if ws[q] <= one[q]]
        worse = [q for q in quantities if q not in better]
        verdict = ("no worse than the single-segment IMSC on every quantity" if not worse else
                   "worse than the single-segment IMSC on every quantity" if not better else
                   f"no worse than the single-segment IMSC on {', '.join(lab[q] for q in better)} and worse on "
                   f"{', '.join(lab[q] for q in worse)}")
        L.append(f"- At equal RMS {dof} {_what(dof)} the whole-sea IMSC is {verdict.replace('every quantity', 'every RMS response of the table')}: "
                 + ", ".join(f"{lab[q]} {ws[q]:.4g} against {one[q]:.4g}" for q in quantities) + "."
                 + _unmatched_effort(ds, "whole_sea", "single_segment"))
    q0 = "pitch" if "pitch" in quantities else quantities[0]
    if allseg and one:
        a, b = allseg[q0], one[q0]
        if a > b:
            L.append(f"- The dissertation's summed all-segment scheme, at the same effort, leaves RMS {lab[q0]} at "
                     f"{a:.4g}, {100 * (a / b - 1):.1f} % above the single segment's {b:.4g}: each segment's observer "
                     "sees only its band, and the band filters' phase lag (table above) enters the loop.")
        else:
            L.append(f"- The dissertation's summed all-segment scheme, at the same effort, leaves RMS {lab[q0]} at "
                     f"{a:.4g}, {100 * (1 - a / b):.1f} % below the single segment's {b:.4g}.")
    if bound and ws:
        above = {s: float(ds["equal_effort_above_bound"].sel(strategy=s, quantity=q0)) for s in ds.strategy.values
                 if s not in ("uncontrolled", "h2") and at_equal(str(s))}
        gap = above["whole_sea"]
        L.append(f"- Distance from the H2 bound at equal {dof} effort, RMS {lab[q0]}: "
                 + ", ".join(f"{LABELS[str(s)]} {'+' if v >= 0 else ''}{100 * v:.0f} %" for s, v in above.items())
                 + f". The whole-sea IMSC is {'within' if gap <= 0.10 else 'not within'} 10 % of it"
                 + ("." if gap <= 0.10 else
                    ": its gains are per-mode damping designs on free modes (Eqs. 4.33–4.49), while the H2 "
                    "controller knows the truth plant's radiation memory and the sea's force spectrum and uses "
                    "every actuator freely."))
    h2c = {str(s): float(ds["h2_cost"].sel(strategy=s)) for s in ds.strategy.values}
    h2c = {s: v for s, v in h2c.items() if np.isfinite(v)}
    if h2c:
        best = min(h2c, key=h2c.get)
        L.append("- H2 cost at the default efforts (lower is better; the bound's own weighting; unstable loops have "
                 "none): " + ", ".join(f"{LABELS[s]} {v:.4g}" for s, v in h2c.items()) + f"; the least is {LABELS[best]}'s"
                 + _above_uncontrolled(h2c) + ".")
    if "drift_rms" in ds:
        free = [str(d) for d in ds.free_dof.values]
        L.append("- Drift (time domain, not in the tables): " + "; ".join(
            f"{LABELS[str(s)]} " + ", ".join(f"{d} {_g(float(ds['drift_rms'].sel(strategy=s, free_dof=d)), '.3g')} m"
                                             for d in free) for s in ds.strategy.values) + ".")
    return L
