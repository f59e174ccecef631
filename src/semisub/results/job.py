"""The full single-segment job: design, simulate, and write results, figures and reports.

Everything is built in a hidden staging folder and moved into ``out`` only when complete
(:func:`semisub.fileio.atomic_directory`), so an interrupted run leaves no partial files.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..config import Config
from ..conventions import dof_unit, force_unit, velocity_unit
from ..design import design_segment
from ..fileio import atomic_directory, write_json_atomic, write_netcdf_atomic, write_text_atomic
from ..pipeline import comparison_hydrodynamics, provenance_attrs, segment_model
from ..run import SimulationResult, simulate_segment
from .dataset import dataset_encoding, run_dataset
from .report import render_report, steady_state_factors
from .summary import design_summary, dof_label, force_quantities, response_quantities, run_summary

Progress = Callable[[str], None]

STEPS = ("model and design", "hydrodynamics beside the model's", "scenario", "uncontrolled run", "controlled run", "dataset", "figures", "report")


def write_figures(result: SimulationResult, folder: Path, other_hydro=None) -> list[Path]:
    """All PNGs: the partition (Fig. 3.2), the hydrodynamics (Figs. 5.3–5.8 and the added mass;
    ``other_hydro``, e.g. the BEM, dashed beside the model's source), the responses and control
    forces (Figs. 5.10–5.27 for the Chapter 5 model; the rigid DOFs and the beam's tip and
    mid-length node otherwise) and estimated-against-measured velocities of the sensors at those
    DOFs."""
    from .plots import plot_coefficients, plot_estimate, plot_partition, plot_time_history, save_figure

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
    for fig, dof in force_quantities(m):
        k = names.index(dof)
        title = f"control {'force' if force_unit(dof) == 'N' else 'torque'} on {dof_label(m, dof)}"
        name = f"control_force_{dof}.png"
        out.append(save_figure(plot_time_history(
            t, None, result.control_force[k], f"Fig. {fig}: {title}" if fig else title,
            f"F_c,{dof} [{force_unit(dof)}]"), folder / (f"fig_{fig.replace('.', '_')}_{name}" if fig else name)))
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
    out : path  the output folder (replaced as a whole only when everything is written).
    progress : callable or None  called with each of :data:`STEPS` as it starts.
    figures : bool  write ``figures/`` (False: the dataset, summary and report only).

    Returns
    -------
    dict  the ``summary.json`` object.
    """
    say = progress or (lambda _m: None)
    say("model and design")
    design = design_segment(segment_model(cfg))
    say("hydrodynamics beside the model's")
    other, hydro_note = comparison_hydrodynamics(cfg) if figures else (None, "")
    dsum = design_summary(design)
    result = simulate_segment(design, progress=lambda msg: say(
        {"drawing the scenario": "scenario", "simulating the uncontrolled platform": "uncontrolled run",
         "simulating the controlled platform": "controlled run"}.get(msg, msg)))
    rsum = run_summary(result)
    summary = {"design": dsum, "run": rsum, "steady_state_factors": steady_state_factors(design)}
    with atomic_directory(out) as stage:
        say("dataset")
        ds = run_dataset(result, dsum, rsum, json.dumps(cfg.model_dump(mode="json")))
        ds.attrs.update(provenance_attrs(cfg))
        write_netcdf_atomic(ds, stage / "results.nc", dataset_encoding(ds))
        say("figures")
        drawn = write_figures(result, stage / "figures", other) if figures else []
        say("report")
        write_json_atomic(stage / "summary.json", summary)
        write_text_atomic(stage / "report.md", render_report(design, dsum, rsum, [p.name for p in drawn], hydro_note))
    return summary
