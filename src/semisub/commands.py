"""The commands behind the CLI and the library's job functions, each a configuration in and a whole
output folder out: ``run`` (the single-segment job: design, simulate, results, figures, reports),
``hydro``, ``evaluate``, ``sweep`` and ``export``.  Above the orchestration and the results, below
the command line (which only parses, sets up the process and prints).

Everything is built in a hidden staging folder and moved into ``out`` only when complete
(:func:`semisub.fileio.atomic_directory`), so an interrupted run leaves no partial files.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .config import Config
from .conventions import dof_unit, force_unit, velocity_unit
from .design import design_segment
from .fileio import atomic_directory, write_json_atomic, write_netcdf_atomic, write_text_atomic
from .pipeline import comparison_hydrodynamics, provenance_attrs
from .plant import segment_model
from .run import SimulationResult, simulate_segment
from .results.dataset import dataset_encoding, run_dataset
from .results.report import render_report, steady_state_factors
from .results.summary import design_summary, dof_label, force_quantities, response_quantities, run_summary

Progress = Callable[[str], None]

STEPS = ("model and design", "hydrodynamics beside the model's", "scenario", "uncontrolled run", "controlled run", "dataset", "figures", "report")


def write_figures(result: SimulationResult, folder: Path, other_hydro=None) -> list[Path]:
    """All PNGs: the partition (Fig. 3.2), the hydrodynamics (Figs. 5.3–5.8 and the added mass;
    ``other_hydro``, e.g. the BEM, dashed beside the model's source), the responses and control
    forces (Figs. 5.10–5.27 for the Chapter 5 model; the rigid DOFs and the beam's tip and
    mid-length node otherwise) and estimated-against-measured velocities of the sensors at those
    DOFs."""
    from .results.plots import plot_coefficients, plot_estimate, plot_partition, plot_time_history, save_figure

    d = result.design
    m = d.model
    names = m.eom.dof_names
    t = result.forces.t
    folder.mkdir(parents=True, exist_ok=True)
    out = [save_figure(plot_partition(m.spectrum, m.partition, highlight=m.segment), folder / "fig_3_2_partition.png")]
    out += plot_coefficients(m.hydro, folder, other=other_hydro, dofs=m.platform.dofs,
                             centres=m.partition.centres, designed=m.omega)
    for fig, dof, kind in response_quantities(m):
        k = names.index(dof)
        rec = result.displacement if kind == "displacement" else result.velocity
        unit = dof_unit(dof) if kind == "displacement" else velocity_unit(dof)
        what = "displacement" if kind == "displacement" else "velocity"
        title = f"{dof_label(m, dof)} {what} vs time"
        name = f"{dof}_{kind}.png"
        out.append(save_figure(plot_time_history(
            t, rec["uncontrolled"][k], rec["controlled"][k],
            f"Fig. {fig}: {title}" if fig else title, f"{dof} {what} [{unit}]"),
            folder / (f"fig_{fig.replace('.', '_')}_{name}" if fig else name)))
    devices = [a for a in result.actuators if a.kind != "force"]
    for fig, dof in force_quantities(m):
        k = names.index(dof)
        if devices and not np.any(result.control_force[k]):
            continue  # the actuators do not push on it: a flat line is no figure
        title = f"control {'force' if force_unit(dof) == 'N' else 'torque'} on {dof_label(m, dof)}"
        name = f"control_force_{dof}.png"
        out.append(save_figure(plot_time_history(
            t, None, result.control_force[k], f"Fig. {fig}: {title}" if fig else title,
            f"F_c,{dof} [{force_unit(dof)}]"), folder / (f"fig_{fig.replace('.', '_')}_{name}" if fig else name)))
    if devices:  # each device's own force (a damper's actuator, a thruster), as it delivered it
        u = result.delivered_force
        for j, a in enumerate(result.actuators):
            if a.kind == "force":
                continue
            out.append(save_figure(plot_time_history(
                t, None, u[j], f"{a.kind.replace('_', ' ')} {a.name}: the force it delivered", f"{a.name} force [N]"),
                folder / f"actuator_force_{a.name}.png"))
    shown = {dof for _, dof, _ in response_quantities(m)}
    for k, s in enumerate(d.observer.sensors):
        if s not in shown:
            continue  # one figure per shown DOF: at 500 elements there would be 1,002
        out.append(save_figure(plot_estimate(t, result.measured[k], result.estimated_measurement[k],
                                             f"Measured and estimated {s} velocity (controlled run)",
                                             f"{s} velocity [{velocity_unit(s)}]"),
                               folder / f"estimate_{s}_velocity.png"))
    return out


def run_job(cfg: Config, out: str | Path, progress: Progress | None = None, figures: bool = True) -> dict[str, Any]:
    """Design and simulate the configured segment; write results.nc, figures/, summary.json, report.md.

    Parameters
    ----------
    cfg : Config
    out : path
        the output folder (replaced as a whole only when everything is written).
    progress : callable or None
        called with each of :data:`STEPS` as it starts.
    figures : bool
        write ``figures/`` (False: the dataset, summary and report only).

    Returns
    -------
    dict
        the ``summary.json`` object.
    """
    from .fileio import check_output_folder

    check_output_folder(out, "run")
    say = progress or (lambda _m: None)
    say("model and design")
    design = design_segment(segment_model(cfg))
    say("hydrodynamics beside the model's")
    other, hydro_note = comparison_hydrodynamics(cfg) if figures else (None, "")
    dsum = design_summary(design)
    result = simulate_segment(design, progress=lambda msg: say(
        {"drawing the scenario": "scenario", "simulating the uncontrolled platform": "uncontrolled run",
         "simulating the controlled platform": "controlled run",
         "simulating the controlled platform through its actuators' dynamics and limits":
             "controlled run (through the actuators' dynamics and limits)"}.get(msg, msg)))
    rsum = run_summary(result)
    from .results.report import is_dissertation_case, is_dissertation_run

    rsum["claims"]["dissertation_case"] = is_dissertation_run(design)  # its claims describe its own run only
    rsum["claims"]["dissertation_model"] = is_dissertation_case(design)  # Table 5.2's eigenvalues
    summary = {"design": dsum, "run": rsum, "steady_state_factors": steady_state_factors(design)}
    with atomic_directory(out, "run") as stage:
        say("dataset")
        ds = run_dataset(result, dsum, rsum, json.dumps(cfg.model_dump(mode="json")))
        ds.attrs.update(provenance_attrs(cfg))
        write_netcdf_atomic(ds, stage / "results.nc", dataset_encoding(ds))
        if figures:
            say("figures")
        drawn = write_figures(result, stage / "figures", other) if figures else []
        say("report")
        write_json_atomic(stage / "summary.json", summary)
        write_text_atomic(stage / "report.md", render_report(design, dsum, rsum, [p.name for p in drawn], hydro_note))
    return summary


# ---------------------------------------------------------------- the other commands' jobs

def hydro_job(cfg: Config, out: str | Path, progress: Callable[[int, int], None] | None = None) -> dict[str, Any]:
    """The BEM (Capytaine) of the configured hull against the fitted curves of Section 5.1: write
    hydro.nc, figures/, summary.json and hydro.md (``semisub hydro``).

    Parameters
    ----------
    cfg : Config
    out : path
        the output folder (its folder rule checked and locked first).
    progress : callable(k, n) or None
        the BEM frequencies solved so far.

    Returns
    -------
    dict
        the ``summary.json`` object: ``mesh`` (panels, volumes, cache, symmetry) and ``table``.
    """
    from .fileio import check_output_folder
    from .hydro import FittedHydrodynamics
    from .hydro.bem import hydrodynamics_from_bem, symmetry_defect, write_bem_dataset
    from .pipeline import build_bem, build_geometry, build_partition, build_spectrum, is_table_5_1_hull
    from .results.hydro_report import comparison_table, render_hydro_report
    from .results.plots import plot_coefficients

    check_output_folder(out, "hydro")
    hc = cfg.hydrodynamics
    res = build_bem(hc, cfg.platform, progress=progress)
    bem_h = hydrodynamics_from_bem(res.dataset)
    # the fitted curves of Section 5.1 describe the Table 5.1 hull only: another hull's BEM stands alone
    fitted = FittedHydrodynamics(surge_phase=0.0, pitch_phase=0.0) if is_table_5_1_hull(cfg) else None
    part = build_partition(cfg.sea, build_spectrum(cfg.sea))
    lo, hi = bem_h.frequency_range
    centres = [c for c in part.centres if lo <= c <= hi]
    rows = comparison_table(bem_h, fitted, centres)
    k = bem_h.hydrostatic_stiffness
    info = {"faces": res.mesh_report.faces, "lid_faces": int(res.dataset.attrs.get("semisub_lid_faces", 0)),
            "panel_size": hc.bem_panel_size, "volume": res.mesh_report.volume,
            "exact_volume": build_geometry(cfg.platform).displaced_volume, "water_depth": hc.water_depth,
            "frequencies": int(hc.bem_frequencies[2]), "omega_min": lo, "omega_max": hi,
            "from_cache": res.from_cache, "cache": str(res.cache_path), "symmetry": symmetry_defect(res.dataset),
            "k_heave": float(k[2, 2]), "k_pitch": float(k[4, 4]), "segment_centres": centres,
            "table_5_1_hull": fitted is not None}
    summary = {"mesh": info, "table": rows}
    with atomic_directory(out, "hydro") as stage:
        write_bem_dataset(res.dataset, stage / "hydro.nc")
        figs = plot_coefficients(bem_h, stage / "figures", other=fitted, centres=centres)
        write_json_atomic(stage / "summary.json", summary)
        write_text_atomic(stage / "hydro.md", render_hydro_report(rows, info, [p.name for p in figs]))
    return summary


def evaluate_job(cfg: Config, out: str | Path, progress: Progress | None = None):
    """Every strategy on the truth plant (:func:`semisub.evaluate.evaluate`): write evaluation.nc,
    figures/, summary.json and report.md (``semisub evaluate``).

    Parameters
    ----------
    cfg : Config
        The whole configuration.
    out : str or Path
        The output folder (written whole or not at all; a folder of another command is refused).
    progress : callable or None
        Called with the name of each stage (and sub-stage) as it starts.

    Returns
    -------
    Evaluation
    """
    from .evaluate import evaluate
    from .fileio import check_output_folder
    from .results.evaluation_report import evaluation_dataset, evaluation_figures, render_evaluation_report

    check_output_folder(out, "evaluate")
    e = evaluate(cfg, progress)
    with atomic_directory(out, "evaluate") as stage:
        ds = evaluation_dataset(e, json.dumps(cfg.model_dump(mode="json")))
        ds.attrs.update(provenance_attrs(cfg))
        write_netcdf_atomic(ds, stage / "evaluation.nc", dataset_encoding(ds))
        figs = evaluation_figures(e, stage / "figures")
        write_json_atomic(stage / "summary.json", e.metrics)
        write_text_atomic(stage / "report.md", render_evaluation_report(e, [p.name for p in figs]))
    return e


def sweep_job(cfg: Config, out: str | Path, scheduler: str | None = None, workers: int | None = None,
              progress: Callable[[int, int, int], None] | None = None) -> dict[str, Any]:
    """The site's scatter diagram × strategies × seeds (:func:`semisub.sweep.run_sweep`), resuming the
    cases ``out/cases`` already holds: write sweep.nc, figures/, summary.json and report.md
    (``semisub sweep``).

    Parameters
    ----------
    cfg : Config
        The whole configuration (its ``[sweep]`` section in particular).
    out : str or Path
        The output folder, kept: a rerun computes only the cases missing from ``out/cases``.
    scheduler : str or None
        A Dask scheduler's address (``tcp://host:port``); None: local worker processes.
    workers : int or None
        Local worker processes (None: ``sweep.workers``).
    progress : callable or None
        Called as ``progress(done, total, reused)`` as cases finish.

    Returns
    -------
    dict
        The summary (``summary.json``).
    """
    from .fileio import MARKER, check_output_folder, release_output
    from .sweep import check_scheduler_address, plan, run_sweep
    from .results.sweep_report import render_sweep_report, sweep_dataset, sweep_figures, sweep_summary

    if scheduler:
        check_scheduler_address(scheduler)
    out = Path(out)
    check_output_folder(out, "sweep")
    try:
        plan(cfg)  # the scatter diagram and the time-domain states are checked here
        out.mkdir(parents=True, exist_ok=True)
        (out / MARKER).write_text("written by semisub sweep; cases/ is reused by the next run\n", encoding="utf-8")
        run = run_sweep(cfg, out, scheduler=scheduler, workers=workers, progress=progress)
        ds = sweep_dataset(run, json.dumps(cfg.model_dump(mode="json")), cfg.sweep.wohler_exponent)
        ds.attrs.update(provenance_attrs(cfg))
        summary = sweep_summary(run, ds)
        write_netcdf_atomic(ds, out / "sweep.nc", dataset_encoding(ds))
        sweep_figures(ds, out / "figures")
        write_json_atomic(out / "summary.json", summary)
        write_text_atomic(out / "report.md", render_sweep_report(ds, summary, cfg.sweep.wohler_exponent,
                                                                 cfg.sweep.duration))
    finally:
        release_output(out)
    return summary


def export_job(cfg: Config, out: str | Path, fmt: str = "netcdf", radiation: bool = True,
               progress: Progress | None = None):
    """The plant (continuous and ZOH), the controller as one discrete LTI and the gains, named, with the
    truth plant's radiation memory if ``radiation`` (``semisub export``).

    Parameters
    ----------
    cfg : Config
        The whole configuration.
    out : str or Path
        The output folder.
    fmt : str
        The file format (``netcdf``, ``mat`` or ``json``: ``export_io.FORMATS``).
    radiation : bool
        Also the truth plant's radiation memory (a state-space fit of the kernel).
    progress : callable or None
        Called with the name of each stage as it starts.

    Returns
    -------
    (Export, Path)
        The exported design and the file written.
    """
    from dataclasses import replace

    from .errors import ConfigError, keyed
    from .export import export_design
    from .fileio import check_output_folder
    from .plant import Plant
    from .truth import build_truth_plant
    from .results.export_io import FORMATS, write_export

    if fmt not in FORMATS:
        raise ConfigError(f"--format = {fmt!r} is not allowed: use {', '.join(FORMATS)}")
    say = progress or (lambda _m: None)
    check_output_folder(out, "export")
    say("design")
    plant = Plant(cfg)
    d = design_segment(plant.model())
    truth = None
    if radiation:
        say("truth plant")
        with keyed(order="evaluation.radiation_order"):
            truth = build_truth_plant(plant.platform, plant.beam, plant.hydro, order=cfg.evaluation.radiation_order)
    e = export_design(d, cfg.simulation.time_step, cfg.simulation.integrator, truth)
    e = replace(e, attrs={**e.attrs, **provenance_attrs(cfg)})
    say("writing")
    with atomic_directory(out, "export") as stage:
        path = write_export(e, stage, fmt, json.dumps(cfg.model_dump(mode="json")))
    return e, Path(out) / path.name
