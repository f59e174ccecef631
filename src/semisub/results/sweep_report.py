"""The sweep's dataset over (hs, tp, strategy, seed, quantity), its site totals, heat maps and report."""

from __future__ import annotations

import datetime as _dt
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .._version import __version__
from ..conventions import STRATEGIES as STRATEGY_MEANINGS
from ..conventions import quantity_unit
from ..sweep import STRATEGIES, SweepRun
from .tables import md_cell, signed_percent

LONG = {"surge_wave_frequency": "wave-frequency surge (drift removed)", "tower_base_moment": "tower-base bending moment"}


def is_force(q: str) -> bool:
    """A control force (on a DOF, ``force_<dof>``, or a thruster's, ``actuator_<name>``): there is none
    without control, so it has no reduction."""
    return str(q).startswith(("force_", "actuator_"))


def quantity_label(q: str) -> str:
    if q in LONG:
        return LONG[q]
    if q.startswith("force_"):
        return f"actuator force on {q[len('force_'):]}"
    if q.startswith("actuator_"):
        return f"force of actuator {q[len('actuator_'):]}"
    if q.startswith("stroke_"):
        return f"stroke of mass damper {q[len('stroke_'):]}"
    if q.endswith("_velocity"):
        return f"{q[: -len('_velocity')]} velocity"
    return q


def sweep_dataset(run: SweepRun, config_json: str, wohler: float) -> xr.Dataset:
    """One dataset over (hs, tp, strategy, seed, quantity), NetCDF-ready, with the site totals."""
    sc = run.scatter
    strategies = [s for s in STRATEGIES if any(c.strategy == s for c in run.cases)]
    seeds = sorted({c.seed for c in run.cases})
    first = run.results[run.cases[0].key]
    quantities = list(first["rms"])
    shape = (len(sc.hs), len(sc.tp), len(strategies), len(seeds))
    rms = np.full(shape + (len(quantities),), np.nan)
    emax, rms_td = rms.copy(), rms.copy()
    dirlik, rainflow, margin = (np.full(shape, np.nan) for _ in range(3))
    with_loads = any(run.results.get(c.key, {}).get("loads") for c in run.cases)
    rms_loads, mean_loads, rms_total = rms.copy(), rms.copy(), rms.copy()
    dirlik_loads, rainflow_loads = dirlik.copy(), dirlik.copy()
    load_names: list[str] = []
    hs, tp = list(map(float, sc.hs)), list(map(float, sc.tp))
    for c in run.cases:
        r = run.results.get(c.key)
        if r is None:
            continue
        ix = (hs.index(c.hs), tp.index(c.tp), strategies.index(c.strategy), seeds.index(c.seed))
        margin[ix] = r["stability_margin"]
        rms[ix] = [np.nan if r["rms"].get(q) is None else r["rms"][q] for q in quantities]
        emax[ix] = [np.nan if r["expected_maximum"].get(q) is None else r["expected_maximum"][q] for q in quantities]
        dirlik[ix] = np.nan if r["tower_base_del"] is None else r["tower_base_del"]
        ld = r.get("loads")
        if ld:
            load_names = ld["names"]
            for arr, part in ((rms_loads, "rms"), (mean_loads, "mean"), (rms_total, "rms_with_waves")):
                arr[ix] = [np.nan if ld[part].get(q) is None else ld[part][q] for q in quantities]
            dirlik_loads[ix] = np.nan if ld["tower_base_del"] is None else ld["tower_base_del"]
        td = r.get("time_domain")
        if td:
            rms_td[ix] = [np.nan if td["rms"].get(q) is None else td["rms"][q] for q in quantities]
            rainflow[ix] = td["tower_base_del_rainflow"]
            if td.get("with_loads"):
                rainflow_loads[ix] = td["with_loads"]["tower_base_del_rainflow"]
    unc = strategies.index("uncontrolled")
    with np.errstate(invalid="ignore", divide="ignore"):
        reduction = 1.0 - rms / rms[:, :, unc : unc + 1]
        reduction[..., [is_force(q) for q in quantities]] = np.nan  # no force without control
        del_reduction = 1.0 - dirlik / dirlik[:, :, unc : unc + 1]
    w = sc.weights
    held = w > 0  # the states with cases; the others have none and weigh nothing
    mean_rms = np.zeros(rms.shape[:3] + rms.shape[4:])
    mean_del = np.zeros(dirlik.shape[:3])
    mean_rms[held] = rms[held].mean(axis=2)
    mean_del[held] = dirlik[held].mean(axis=2)
    site_rms = np.einsum("ij,ijsq->sq", w, mean_rms)
    site_del = np.einsum("ij,ijs->s", w, mean_del**wohler) ** (1.0 / wohler)
    if with_loads:
        mean_del_l = np.zeros(dirlik.shape[:3])
        mean_del_l[held] = dirlik_loads[held].mean(axis=2)
        site_del_loads = np.einsum("ij,ijs->s", w, mean_del_l**wohler) ** (1.0 / wohler)
    units = [quantity_unit(q) for q in quantities]
    by_q = "; ".join(f"{q}: {u}" for q, u in zip(quantities, units))
    dims5 = ("hs", "tp", "strategy", "seed", "quantity")
    dims4 = dims5[:4]
    ds = xr.Dataset(
        {
            "probability": (("hs", "tp"), np.asarray(sc.probability, float),
                            {"units": "1", "long_name": "occurrence probability of the sea state (as given)"}),
            "rms": (dims5, rms, {"units": by_q, "long_name": "RMS, frequency domain (exact, steady state)"}),
            "rms_reduction": (dims5, reduction, {"units": "1", "long_name": "1 − RMS / RMS uncontrolled"}),
            "expected_maximum": (dims5, emax, {"units": by_q, "long_name": "expected maximum over the stated duration (Davenport), wave-driven part"}),
            "rms_time_domain": (dims5, rms_td, {"units": by_q, "long_name": "RMS of the time-domain record (checked sea states only)"}),
            "tower_base_del": (dims4, dirlik, {"units": "N·m", "long_name": f"tower-base damage-equivalent load, Dirlik, m = {wohler:g}"}),
            "tower_base_del_rainflow": (dims4, rainflow, {"units": "N·m", "long_name": f"tower-base damage-equivalent load, rainflow of the record, m = {wohler:g}"}),
            "tower_base_del_reduction": (dims4, del_reduction, {"units": "1", "long_name": "1 − DEL / DEL uncontrolled (Dirlik)"}),
            "stability_margin": (dims4, margin, {"units": "1/s", "long_name": "closed-loop stability margin on the truth plant"}),
            "site_rms": (("strategy", "quantity"), site_rms, {"units": by_q, "long_name": "occurrence-weighted RMS over the site"}),
            "site_tower_base_del": (("strategy",), site_del, {"units": "N·m", "long_name": "site damage-equivalent load (Σ p DELᵐ)^(1/m)"}),
            **({"rms_loads": (dims5, rms_loads, {"units": by_q, "long_name": "RMS of the loads beside the waves ("
                                                 + ", ".join(load_names) + "), frequency domain"}),
                "mean_loads": (dims5, mean_loads, {"units": by_q, "long_name": "mean response to those loads (NaN: a loaded DOF without restoring)"}),
                "rms_with_loads": (dims5, rms_total, {"units": by_q, "long_name": "RMS about the mean of the waves and those loads, √(waves² + loads²)"}),
                "tower_base_del_with_loads": (dims4, dirlik_loads, {"units": "N·m", "long_name": f"tower-base DEL of the waves and those loads, Dirlik, m = {wohler:g}"}),
                "site_tower_base_del_with_loads": (("strategy",), site_del_loads, {"units": "N·m", "long_name": "site DEL of the waves and those loads"}),
                "tower_base_del_rainflow_with_loads": (dims4, rainflow_loads, {"units": "N·m", "long_name": "tower-base DEL of the record "
                                            f"with the waves and those loads, rainflow, m = {wohler:g}"})}
               if with_loads else {}),
        },
        coords={
            "hs": ("hs", hs, {"units": "m", "long_name": "significant wave height"}),
            "tp": ("tp", tp, {"units": "s", "long_name": "peak period"}),
            "strategy": ("strategy", strategies, {"units": "1", "long_name": "control strategy"}),
            "seed": ("seed", seeds, {"units": "1", "long_name": "random seed of the time-domain phases and noise"}),
            "quantity": ("quantity", quantities, {"units": "1", "long_name": "response or actuator force"}),
            "quantity_unit": ("quantity", units, {"units": "1", "long_name": "unit of each quantity"}),
        },
        attrs={
            "Conventions": "CF-1.10",
            "title": "semisub scatter-diagram sweep",
            "source": f"semisub {__version__}: truth plant (Cummins), frequency-domain statistics, Dirlik and rainflow",
            "history": f"{_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')} semisub sweep (semisub {__version__})",
            "config": config_json,
        },
    )
    return ds


def _unstable_states(ds: xr.Dataset, strategy: str) -> int:
    """How many sea states the strategy's loop is unstable in (no steady state: its site statistics
    are undefined)."""
    m = ds["stability_margin"].sel(strategy=strategy)
    return int(((m <= 0).any(dim="seed")).sum())


def sweep_summary(run: SweepRun, ds: xr.Dataset) -> dict[str, Any]:
    strategies = list(ds["strategy"].values)
    unc = ds["site_rms"].sel(strategy="uncontrolled")
    out: dict[str, Any] = {
        "cases": len(run.cases), "computed": run.computed, "reused": run.reused, "seconds": run.seconds,
        "site": {s: {"rms": {q: float(ds["site_rms"].sel(strategy=s, quantity=q)) for q in ds["quantity"].values},
                     "rms_reduction": {q: float(1 - ds["site_rms"].sel(strategy=s, quantity=q) / unc.sel(quantity=q))
                                       for q in ds["quantity"].values if not is_force(q)},
                     "tower_base_del": float(ds["site_tower_base_del"].sel(strategy=s)),
                     "tower_base_del_reduction": float(1 - ds["site_tower_base_del"].sel(strategy=s) / ds["site_tower_base_del"].sel(strategy="uncontrolled")),
                     "unstable_sea_states": _unstable_states(ds, s),
                     **({"tower_base_del_with_loads": float(ds["site_tower_base_del_with_loads"].sel(strategy=s))}
                        if "site_tower_base_del_with_loads" in ds else {})}
                 for s in strategies},
        "sea_states": int((ds["probability"] > 0).sum()) if "probability" in ds else None,
    }
    checks = []
    for c in run.cases:
        r = run.results.get(c.key, {})
        t = r.get("time_domain")
        if not t:
            continue
        ratio = {q: (t["rms"][q] / r["rms"][q] if r["rms"][q] else None) for q in r["rms"]}
        checks.append({"hs": c.hs, "tp": c.tp, "strategy": c.strategy, "seed": c.seed, "duration": t["duration"],
                       "time_to_frequency": ratio, "tower_base_del_rainflow": t["tower_base_del_rainflow"], "tower_base_del": r["tower_base_del"],
                       "tower_base_del_rainflow_with_loads": (t.get("with_loads") or {}).get("tower_base_del_rainflow"),
                       "tower_base_del_with_loads": (r.get("loads") or {}).get("tower_base_del"),
                       "frequency_domain_seconds": r["frequency_domain_seconds"], "time_domain_seconds": t["seconds"]})
    out["time_domain_checks"] = checks
    return out


def colour_limit(percent) -> float:
    """The heat maps' symmetric colour limit [%]: the largest |value| shown, rounded up to a step
    of 5 % (at least 5 %), so that a 4–12 % range is not washed out on a ±100 % scale."""
    a = np.abs(np.asarray(percent, float))
    top = float(np.max(a[np.isfinite(a)])) if np.isfinite(a).any() else 0.0
    return max(5.0, 5.0 * np.ceil(top / 5.0))


def force_of(ds: xr.Dataset, main: str) -> tuple[str | None, str]:
    """The actuator-force quantity beside ``main`` in the per-state table (the force on the same DOF,
    else the first force) and its unit."""
    forces = [str(q) for q in ds["quantity"].values if is_force(q)]
    fq = f"force_{main}" if f"force_{main}" in forces else (forces[0] if forces else None)
    return fq, (quantity_unit(fq) if fq else "")


def _steep_lines(ds: xr.Dataset) -> list[str]:
    """The sea states of the diagram steeper than waves can be (:func:`semisub.pipeline.steepness`),
    said in the report as on stderr: their numbers are a linear sea's that breaks."""
    from ..pipeline import steepness

    steep = []
    for h in ds["hs"].values:
        for t in ds["tp"].values:
            if float(ds["probability"].sel(hs=h, tp=t)) > 0:
                sp, limit = steepness(float(h), float(t))
                if sp > limit:
                    steep.append(f"Hs {h:g} m, Tp {t:g} s (S_p = 1/{1 / sp:.3g}, beyond 1/{1 / limit:.3g})")
    if not steep:
        return []
    return [f"\nSteeper than waves can be (S_p = 2πHs/(gTp²) beyond the breaking limit): {'; '.join(steep)}. Their "
            "rows are those of a linear sea that would break; they weigh in the site totals by their probability."]


def _designed_once_lines(ds: xr.Dataset, main: str, fq: str | None, fu: str) -> list[str]:
    """Why the whole-sea IMSC designed for each sea state and the one designed once differ, from the
    table's numbers: they are not at equal effort (each per-state design spends the single-segment
    IMSC's force in its own sea state), so a smaller reduction beside a smaller force is said so."""
    have = set(str(s) for s in ds["strategy"].values)
    if not {"whole_sea", "whole_sea_fixed"} <= have or fq is None:
        return []
    less, worse = [], []
    for h in ds["hs"].values:
        for t in ds["tp"].values:
            if float(ds["probability"].sel(hs=h, tp=t)) <= 0:
                continue
            r = {s: float(ds["rms_reduction"].sel(hs=h, tp=t, strategy=s, quantity=main).mean())
                 for s in ("whole_sea", "whole_sea_fixed")}
            f = {s: float(ds["rms"].sel(hs=h, tp=t, strategy=s, quantity=fq).mean()) for s in ("whole_sea", "whole_sea_fixed")}
            if r["whole_sea"] < r["whole_sea_fixed"] - 1e-3:
                (less if f["whole_sea"] < f["whole_sea_fixed"] else worse).append(
                    (float(t), float(h), r, f["whole_sea_fixed"] / max(f["whole_sea"], 1e-300)))
    if not less and not worse:
        return []
    out = []
    if less:
        tps = sorted({x[0] for x in less})
        ratios = [x[3] for x in less]
        out.append(f"\nWhere the whole-sea IMSC designed for the sea state reduces {quantity_label(main)} less than the "
                   f"one designed once (Tp {', '.join(f'{t:g}' for t in tps)} s), it also spends less: the one designed "
                   f"once uses {min(ratios):.2g}–{max(ratios):.2g} × its RMS force there. The two are not compared at "
                   "equal effort: each per-state design's default effort spends the single-segment IMSC's force in "
                   "its own sea state, the fixed one that of the configuration's `[sea]` in every state.")
    raised = sorted({x[0]: (x[0], x[2]["whole_sea"], x[2]["whole_sea_fixed"])
                     for x in less + worse if x[2]["whole_sea"] < 0}.values())  # once per Tp (Hs scales alone)
    if raised:
        out.append("The per-state design raises RMS " + quantity_label(main) + " at " + "; ".join(
            f"Tp {t:g} s ({_change(a)}, where the one designed once gives {_change(b)})" for t, a, b in raised)
                   + ": at its own default effort it makes that response worse in that sea state, which no effort "
                   "difference explains.")
    if worse:
        tps = sorted({x[0] for x in worse})
        out.append(f"At Tp {', '.join(f'{t:g}' for t in tps)} s it reduces it less with as much force or more: "
                   "a design, not an effort, difference.")
    return out


def sweep_figures(ds: xr.Dataset, folder: Path) -> list[Path]:
    """Heat maps of the reductions over the scatter diagram: one figure per quantity shown."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..fileio import write_figure_atomic

    folder.mkdir(parents=True, exist_ok=True)
    strategies = [s for s in ds["strategy"].values if s != "uncontrolled"]
    if not strategies:  # the uncontrolled response alone: its values over the diagram, not changes
        return _value_maps(ds, folder)
    panels = [("rms_reduction", q) for q in ds["quantity"].values if not is_force(q)]
    panels.append(("tower_base_del_reduction", None))
    written = []
    for var, q in panels:
        fig, axes = plt.subplots(1, len(strategies), figsize=(4.2 * len(strategies) + 1, 3.8), squeeze=False,
                                 constrained_layout=True)
        data = ds[var] if q is None else ds[var].sel(quantity=q)
        data = data.mean("seed")
        lim = colour_limit(100 * data.sel(strategy=strategies).values)
        for ax, s in zip(axes[0], strategies):
            z = -100 * data.sel(strategy=s).values  # the change, as the report's tables give it (−: smaller)
            z = np.where(ds["probability"].values > 0, z, np.nan)
            im = ax.imshow(z, origin="lower", cmap="RdBu_r", vmin=-lim, vmax=lim, aspect="auto")
            ax.set_xticks(range(ds.sizes["tp"]), [f"{t:g}" for t in ds["tp"].values])
            ax.set_yticks(range(ds.sizes["hs"]), [f"{h:g}" for h in ds["hs"].values])
            ax.set_xlabel("peak period Tp [s]")
            ax.set_ylabel("significant wave height Hs [m]")
            ax.set_title(s)
            p = ds["probability"].values
            for i in range(z.shape[0]):
                for j in range(z.shape[1]):
                    if p[i, j] > 0 and np.isfinite(z[i, j]):
                        ax.text(j, i, f"{z[i, j]:+.0f}", ha="center", va="center", fontsize=8,
                                color="white" if abs(z[i, j]) > 0.6 * lim else "black")
        fig.colorbar(im, ax=axes[0].tolist(), label="change against uncontrolled [%] (−: smaller)")
        name = "del_tower_base" if q is None else str(q)
        fig.suptitle(("tower-base damage-equivalent load (Dirlik)" if q is None else
                      f"RMS {quantity_label(str(q))}") + " change over the scatter diagram (blank: a bin of "
                     "probability 0)")
        path = folder / f"reduction_{name}.png"
        write_figure_atomic(fig, path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def figure_names(ds: xr.Dataset) -> list[str]:
    """The heat maps :func:`sweep_figures` writes, by file name: the change of each response and of
    the DEL against uncontrolled, or with the uncontrolled response alone its values."""
    alone = list(ds["strategy"].values) == ["uncontrolled"]
    stem = "" if alone else "reduction_"
    return ([f"{stem}{q}.png" for q in ds["quantity"].values if not is_force(q)]
            + [f"{stem}del_tower_base.png"])


def _value_maps(ds: xr.Dataset, folder: Path) -> list[Path]:
    """The uncontrolled RMS of each response and its tower-base DEL over the scatter diagram (a sweep
    of the uncontrolled response alone)."""
    import matplotlib.pyplot as plt

    from ..fileio import write_figure_atomic

    p = ds["probability"].values
    written = []
    for q, name in zip([q for q in ds["quantity"].values if not is_force(q)] + [None], figure_names(ds)):
        data = (ds["tower_base_del"] if q is None else ds["rms"].sel(quantity=q)).sel(strategy="uncontrolled")
        z = np.where(p > 0, data.mean("seed").values, np.nan)
        fig, ax = plt.subplots(figsize=(5.2, 3.8), constrained_layout=True)
        im = ax.imshow(z, origin="lower", cmap="viridis", aspect="auto")
        ax.set_xticks(range(ds.sizes["tp"]), [f"{t:g}" for t in ds["tp"].values])
        ax.set_yticks(range(ds.sizes["hs"]), [f"{h:g}" for h in ds["hs"].values])
        ax.set_xlabel("peak period Tp [s]")
        ax.set_ylabel("significant wave height Hs [m]")
        unit = "N·m" if q is None else quantity_unit(str(q))
        fig.colorbar(im, ax=ax, label=f"[{unit}]")
        ax.set_title(("tower-base DEL (Dirlik)" if q is None else f"RMS {quantity_label(str(q))}")
                     + ", uncontrolled (blank: probability 0)", fontsize=9)
        path = folder / name
        write_figure_atomic(fig, path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def _change(reduction: float) -> str:
    """A reduction r as the signed change −r (a smaller response reads as a minus)."""
    return signed_percent(-reduction)


def _mean_lines(ds: xr.Dataset) -> list[str]:
    """The uncontrolled mean response to the loads (``mean_loads``) over the sea states that have a
    probability: its range per quantity, or that it has none (a loaded DOF without restoring)."""
    mean = ds["mean_loads"].sel(strategy="uncontrolled")
    live = ds["probability"] > 0
    units = dict(x.split(": ", 1) for x in str(ds["mean_loads"].attrs.get("units", "")).split("; ") if ": " in x)
    parts, none = [], []
    for q in ds["quantity"].values:
        if is_force(q):
            continue
        v = mean.sel(quantity=q).where(live).values
        v = v[np.isfinite(v)]
        label, unit = quantity_label(str(q)), units.get(str(q), "")
        if v.size:
            lo, hi = float(v.min()), float(v.max())
            span = f"{lo:.4g}" if np.isclose(lo, hi, rtol=1e-6, atol=0.0) else f"{lo:.4g} to {hi:.4g}"
            parts.append(f"{label} {span}" + (f" {unit}" if unit else ""))
        else:
            none.append(label)
    out = []
    if parts:
        out.append("Uncontrolled mean response to those loads over the sea states: " + "; ".join(parts) + ".")
    if none:
        out.append("No mean for " + ", ".join(none) + ": a load acts on a DOF without restoring, and the platform "
                   "drifts under it.")
    return out + ([""] if out else [])


def _change_rows(ds: xr.Dataset, main: str, strategies: list[str]) -> list[str]:
    """Per sea state, each strategy's change of RMS ``main`` and of the DEL, and its force."""
    L: list[str] = []
    run = int(np.count_nonzero(ds["probability"].values > 0))
    L.append(f"Change of RMS {quantity_label(main)} and of the DEL against uncontrolled, mean over seeds "
             "(−22 % is 22 % smaller, as in the site totals and the heat maps), and each strategy's RMS "
             f"actuator force on {(force_of(ds, main)[0] or 'force_—')[len('force_'):]}. The diagram has {ds.sizes['hs']} × {ds.sizes['tp']} bins; "
             f"the {run} with a non-zero probability are run and listed (the heat maps leave the others blank).\n")
    fq, fu = force_of(ds, main)
    L.append("| Hs [m] | Tp [s] | probability | " + " | ".join(f"{s}: {main}, DEL, force [{fu}]" for s in strategies)
             + " |")
    L.append("|---|---|---|" + "---|" * len(strategies))
    for h in ds["hs"].values:
        for t in ds["tp"].values:
            p = float(ds["probability"].sel(hs=h, tp=t))
            if p <= 0:
                continue
            cells = []
            for s in strategies:
                if bool((ds["stability_margin"].sel(hs=h, tp=t, strategy=s) <= 0).any()):
                    cells.append("unstable")
                    continue
                r = float(ds["rms_reduction"].sel(hs=h, tp=t, strategy=s, quantity=main).mean())
                d = float(ds["tower_base_del_reduction"].sel(hs=h, tp=t, strategy=s).mean())
                f = float(ds["rms"].sel(hs=h, tp=t, strategy=s, quantity=fq).mean()) if fq else float("nan")
                cells.append(f"{_change(r)}, {_change(d)}, {f:.3g}")
            L.append(f"| {h:g} | {t:g} | {p:.4g} | " + " | ".join(cells) + " |")
    return L


def _uncontrolled_rows(ds: xr.Dataset, main: str) -> list[str]:
    """Per sea state, the uncontrolled RMS of ``main`` and of the tower-base moment and its DEL (a
    sweep of the uncontrolled response alone: ``sweep.strategies = []``)."""
    u = ds.sel(strategy="uncontrolled").mean("seed")
    tower = "tower_base_moment" in ds["quantity"].values
    L = [f"The uncontrolled response alone (`sweep.strategies = []`): RMS {quantity_label(main)}"
         + (", RMS tower-base moment" if tower else "") + " and the tower-base DEL per sea state.\n",
         f"| Hs [m] | Tp [s] | probability | RMS {main} [{quantity_unit(main)}] | "
         + ("RMS tower-base moment [N·m] | " if tower else "") + "DEL [N·m] |",
         "|---|---|---|---|" + ("---|" if tower else "") + "---|"]
    for h in ds["hs"].values:
        for t in ds["tp"].values:
            p = float(ds["probability"].sel(hs=h, tp=t))
            if p <= 0:
                continue
            r = u.sel(hs=h, tp=t)
            L.append(f"| {h:g} | {t:g} | {p:.4g} | {float(r['rms'].sel(quantity=main)):.4g} | "
                     + (f"{float(r['rms'].sel(quantity='tower_base_moment')):.4g} | " if tower else "")
                     + f"{float(r['tower_base_del']):.4g} |")
    return L


def render_sweep_report(ds: xr.Dataset, summary: dict[str, Any], wohler: float, duration: float) -> str:
    L = ["# Scatter-diagram sweep\n"]
    L.append("## How to read this report\n")
    present = [str(s) for s in ds["strategy"].values]
    L.append("Every sea state of the site's scatter diagram (JONSWAP, standard convention) is run on the truth "
             "plant of `semisub evaluate` for each strategy: "
             + "; ".join(f"`{s}` ({STRATEGY_MEANINGS[s]})" for s in present if s in STRATEGY_MEANINGS) + ". RMS values "
             "are exact steady-state frequency-domain statistics (seed-independent); the seeds change only the "
             "time-domain records that check them. Reductions are 1 − controlled/uncontrolled. Expected maxima "
             f"are over {duration / 3600:g} h (Davenport, wave-driven part). The tower-base damage-equivalent load "
             f"(DEL, Wöhler exponent m = {wohler:g}, 1 Hz equivalent cycles) comes from Dirlik's spectral method; "
             "on the checked sea states rainflow counting of the record gives it too. Site totals weight each sea "
             "state by its occurrence probability (RMS: weighted mean; DEL: (Σ p DELᵐ)^(1/m)). The plant and "
             "controllers are linear and the sensor noise a fraction of each sensor's clean RMS, so a sea state's "
             "reductions depend on its spectrum's shape (Tp, γ) and not on Hs; Hs scales the responses and the "
             "weights of the totals.\n")
    L.append("## Site totals\n")
    qs = [q for q in ds["quantity"].values]
    L.append("| strategy | " + " | ".join(md_cell(f"{quantity_label(q)} [{quantity_unit(q)}]") for q in qs)
             + " | DEL tower base [N·m] |")
    L.append("|---|" + "---|" * (len(qs) + 1))
    for s, rec in summary["site"].items():
        if rec["unstable_sea_states"]:
            L.append(f"| {s} | " + " | ".join(["unstable"] * len(qs)) + " | unstable |")
            continue
        cells = ["—" if not np.isfinite(rec["rms"][q]) else f"{rec['rms'][q]:.4g} ({_change(rec['rms_reduction'][q])})"
                 if s != "uncontrolled" and not is_force(q) else f"{rec['rms'][q]:.4g}" for q in qs]
        dl = f"{rec['tower_base_del']:.4g}" + (f" ({_change(rec['tower_base_del_reduction'])})" if s != "uncontrolled" else "")
        L.append(f"| {s} | " + " | ".join(cells) + f" | {dl} |")
    L.append("\n(in parentheses: the change against uncontrolled, −22 % is 22 % smaller)\n" if len(present) > 1 else "")
    if "site_tower_base_del_with_loads" in ds:
        names = ds["rms_loads"].attrs["long_name"].split("(")[1].split(")")[0]
        L.append(f"The table is the first-order waves'. With the loads beside them ({names}: their fluctuating "
                 "parts through the same loops, independent of the waves), the site DEL of the tower base is:\n")
        L.append("| strategy | DEL waves [N·m] | DEL waves and loads [N·m] | ratio |")
        L.append("|---|---|---|---|")
        for s_, rec in summary["site"].items():
            if rec["unstable_sea_states"]:
                L.append(f"| {s_} | unstable | unstable | — |")
                continue
            a, b = rec["tower_base_del"], rec["tower_base_del_with_loads"]
            L.append(f"| {s_} | {a:.4g} | {b:.4g} | {b / a:.3f} |" if np.isfinite(a) and a > 0 and np.isfinite(b)
                     else f"| {s_} | {a:.4g} | {b:.4g} | — |")
        L.append("")
        L += _mean_lines(ds)
    unstable = {s: rec["unstable_sea_states"] for s, rec in summary["site"].items() if rec["unstable_sea_states"]}
    if unstable:
        L.append("Unstable on the truth plant (no steady state, so no RMS, maximum or DEL): "
                 + "; ".join(f"`{s}` in {k} sea state(s)" for s, k in unstable.items())
                 + ". Where a loop is unstable its cells below say so.\n")
    L.append("## Per sea state\n")
    main = "pitch" if "pitch" in qs else qs[0]
    strategies = [s for s in ds["strategy"].values if s != "uncontrolled"]
    L += _uncontrolled_rows(ds, main) if not strategies else _change_rows(ds, main, strategies)
    fq, fu = force_of(ds, main)
    L += _steep_lines(ds)
    L += _designed_once_lines(ds, main, fq, fu)
    L.append("\n## Time domain against frequency domain\n")
    checks = summary["time_domain_checks"]
    if not checks:
        L.append("No sea state was simulated (`sweep.time_domain = []`).\n")
    else:
        loads = any(c.get("tower_base_del_rainflow_with_loads") is not None for c in checks)
        L.append("| Hs [m] | Tp [s] | strategy | seed | record [s] | TD/FD RMS (min … max over quantities) | DEL rainflow / Dirlik |"
                 + (" with the loads |" if loads else "") + " FD [s] | TD [s] |")
        L.append("|---|---|---|---|---|---|---|" + ("---|" if loads else "") + "---|---|")
        for c in checks:
            ratios = [v for v in c["time_to_frequency"].values() if v is not None]
            rd = c["tower_base_del_rainflow"] / c["tower_base_del"] if c["tower_base_del"] else float("nan")
            rl = (c["tower_base_del_rainflow_with_loads"] / c["tower_base_del_with_loads"]
                  if c.get("tower_base_del_rainflow_with_loads") is not None and c.get("tower_base_del_with_loads") else float("nan"))
            L.append(f"| {c['hs']:g} | {c['tp']:g} | {c['strategy']} | {c['seed']} | {c['duration']:.0f} | "
                     f"{min(ratios):.4f} … {max(ratios):.4f} | {rd:.3f} | " + (f"{rl:.3f} | " if loads else "")
                     + f"{c['frequency_domain_seconds']:.3f} | {c['time_domain_seconds']:.2f} |")
        L.append("")
    L.append("## Run\n")
    L.append(f"{summary['cases']} cases: {summary['computed']} computed, {summary['reused']} reused from `cases/` "
             f"(a rerun computes only missing or changed cases), {summary['seconds']:.1f} s.\n")
    L.append("Figures: " + ", ".join(f"`figures/{f}`" for f in figure_names(ds)) + ".\n")
    return "\n".join(L) + "\n"
