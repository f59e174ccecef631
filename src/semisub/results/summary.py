"""Plain-data summaries of a design and of a run (for JSON, reports and the Dataset attrs)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..conventions import dof_long_name, dof_unit, force_unit, velocity_unit
from ..design import SegmentDesign
from ..reference import (
    CLAIM_ESTIMATE_ERROR,
    CLAIM_RMS_REDUCTION,
    TABLE_5_2_CLOSED_LOOP,
    TABLE_5_2_CLOSED_LOOP_CORRECTED,
    TABLE_5_2_OBSERVER,
    TABLE_5_2_OPEN_LOOP,
)
from ..run import SimulationResult
from .tables import is_dissertation_model, matches_dissertation_layout, relative_difference, sorted_pairs

DISSERTATION_FIGURES: dict[tuple[str, str], str] = {
    ("surge", "displacement"): "5.10", ("q1", "displacement"): "5.11", ("q5", "displacement"): "5.12",
    ("surge", "velocity"): "5.13", ("q1", "velocity"): "5.14", ("q5", "velocity"): "5.15",
    ("pitch", "displacement"): "5.16", ("q2", "displacement"): "5.17", ("q6", "displacement"): "5.18",
    ("pitch", "velocity"): "5.19", ("q2", "velocity"): "5.20", ("q6", "velocity"): "5.21",
    ("surge", "force"): "5.22", ("pitch", "force"): "5.23", ("q1", "force"): "5.24",
    ("q2", "force"): "5.25", ("q5", "force"): "5.26", ("q6", "force"): "5.27",
}
"""Figs. 5.10–5.27 of the Chapter 5 model (figure of each DOF and kind)."""


def beam_node_dofs(model) -> list[tuple[str, str]]:
    """The beam DOFs the figures show: the tip and the node nearest mid-length, translation then
    rotation (q1, q2 and, with four elements, q5, q6 as in Figs. 5.10–5.27)."""
    heights = np.asarray(model.beam.node_heights)
    if heights.size == 0:
        return []
    nodes = [0]
    mid = int(np.argmin(np.abs(heights - 0.5 * model.beam.length)))
    if mid != 0:
        nodes.append(mid)
    return [(f"q{2 * k + 1}", f"q{2 * k + 2}") for k in nodes]


def dof_label(model, dof: str) -> str:
    """A DOF named by what it is in this model (beam nodes by their height above the base)."""
    if dof in model.beam.dof_names:
        k = int(dof[1:])
        node = (k + 1) // 2
        z = float(model.beam.node_heights[node - 1])
        where = "tip" if node == 1 else f"node {node}"
        return f"beam {where} (z = {z:.3g} m above the beam's base) {'translation' if k % 2 else 'rotation'} {dof}"
    return dof_long_name(dof)


def response_name(model, dof: str) -> str:
    """A DOF as an engineer names it in a table: ``pitch``, ``top deflection (q1)``, ``top rotation
    (q2)``, ``deflection at z = 46.5 m (q5)`` (heights above the superstructure's base), a damper's
    ``stroke d1``."""
    if dof in model.beam.dof_names:
        k = int(dof[1:])
        node = (k + 1) // 2
        what = "deflection" if k % 2 else "rotation"
        if node == 1:
            return f"top {what} ({dof})"
        z = float(model.beam.node_heights[node - 1])
        return f"{what} {z:.3g} m above the base ({dof})"
    if dof.startswith("d") and dof[1:].isdigit():
        return f"damper stroke {dof}"
    return dof


def response_quantities(model) -> list[tuple[str | None, str, str]]:
    """(figure, DOF, kind) of every response shown: each rigid DOF and the beam's tip and
    mid-length node, displacement and velocity.  The dissertation's figure numbers (Figs.
    5.10–5.21) only where the model has Table 5.2's layout; otherwise the figure is None."""
    if matches_dissertation_layout(model.basis):
        rows = [(fig, dof, kind) for (dof, kind), fig in DISSERTATION_FIGURES.items() if kind != "force"]
        return sorted(rows, key=lambda q: int(q[0].split(".")[1]))
    rigid = [d for d in model.eom.dof_names if d not in model.beam.dof_names]
    beam = beam_node_dofs(model)
    dofs = rigid + [t for t, _ in beam] + [r for _, r in beam]
    return [(None, dof, kind) for kind in ("displacement", "velocity") for dof in dofs]


def force_quantities(model) -> list[tuple[str | None, str]]:
    """(figure, DOF) of the control forces shown: rigid DOFs, the tip and mid-length node."""
    diss = matches_dissertation_layout(model.basis)
    rigid = [d for d in model.eom.dof_names if d not in model.beam.dof_names]
    dofs = rigid + [q for pair in beam_node_dofs(model) for q in pair]
    return [(DISSERTATION_FIGURES.get((d, "force")) if diss else None, d) for d in dofs]


def _pair(z: complex) -> list[float]:
    return [float(np.real(z)), float(np.imag(z))]


def _per_mode(values, basis) -> list[complex]:
    """One eigenvalue per mode (Im ≥ 0 member of pairs) from a mode-matched 2N list."""
    out, k = [], 0
    for m in basis.modes:
        if m.kind == "real":
            out.append(complex(values[k]))
            k += 1
        else:
            a, b = complex(values[k]), complex(values[k + 1])
            out.append(a if a.imag >= b.imag else b)
            k += 2
    return out


MARGINAL = 1e-8
"""|λ| below which an eigenvalue is the unmoored surge's zero mode (marginal by physics)."""


def stability_margin(eigenvalues) -> float:
    """Smallest distance from instability, ``−max Re λ``, over the eigenvalues with |λ| > 1e-8
    (the zero eigenvalues of the unmoored surge are marginal by physics and reported apart)."""
    ev = np.asarray(eigenvalues)
    ev = ev[np.abs(ev) > MARGINAL]
    return float(-np.max(ev.real)) if ev.size else float("inf")


def _mode_rows(design: SegmentDesign) -> list[dict[str, Any]]:
    """One row per mode: role, open/closed/observer eigenvalues, Table 5.2 where comparable."""
    m = design.model
    b = m.basis
    im, ob = design.imsc, design.observer
    ol = _per_mode(b.eigenvalues, b)
    cl = _per_mode(im.closed_loop_applied, b)
    cld = _per_mode(im.closed_loop_design, b)
    clr = _per_mode(im.closed_loop_realised, b)
    obs = _per_mode(ob.observer_eigenvalues, b)
    controlled = {d.mode.index for d in im.modes}
    partners = {d.partner.index for d in im.modes if d.partner is not None}
    observed = {mm.index for mm in ob.observed}
    comparable = is_dissertation_model(m) and im.applied == "eq_4_51"  # Table 5.2's case only
    rows = []
    for k, mode in enumerate(b.modes):
        row: dict[str, Any] = {
            "mode": mode.label,
            "dominant_dof": mode.dominant_dof,
            "role": "controlled" if mode.index in controlled else ("partner" if mode.index in partners else "residual"),
            "realisation_error": im.realisation_error.get(mode.label),
            "observed": mode.index in observed,
            "open_loop": _pair(ol[k]),
            "closed_loop": _pair(cl[k]),
            "closed_loop_design": _pair(cld[k]),
            "closed_loop_realised": _pair(clr[k]),
            "observer": _pair(obs[k]),
            "closed_loop_shift": float(abs(cl[k] - ol[k])),
        }
        if comparable:
            row["dissertation"] = {
                "open_loop": _pair(TABLE_5_2_OPEN_LOOP[k]),
                "closed_loop": _pair(TABLE_5_2_CLOSED_LOOP[k]),
                "closed_loop_corrected": _pair(TABLE_5_2_CLOSED_LOOP_CORRECTED[k]),
                "observer": _pair(TABLE_5_2_OBSERVER[k]),
            }
            row["relative_difference"] = {
                "open_loop": relative_difference(ol[k], TABLE_5_2_OPEN_LOOP[k]),
                "closed_loop": relative_difference(cl[k], TABLE_5_2_CLOSED_LOOP_CORRECTED[k]),
                "closed_loop_design": relative_difference(cld[k], TABLE_5_2_CLOSED_LOOP_CORRECTED[k]),
                "observer": relative_difference(obs[k], TABLE_5_2_OBSERVER[k]),
            }
        rows.append(row)
    return rows


def design_summary(design: SegmentDesign) -> dict[str, Any]:
    """The ``semisub design --json`` object (eigenvalues beside Table 5.2, gains).

    Parameters
    ----------
    design : SegmentDesign

    Returns
    -------
    dict
        plain JSON data.
    """
    m = design.model
    b = m.basis
    im, ob = design.imsc, design.observer
    rows = _mode_rows(design)
    gains = []
    for d in im.modes:
        gains.append({
            "mode": d.mode.label,
            "weight": d.weight,
            "weight_name": "R*" if d.mode.kind == "real" else "R22",
            "riccati": d.riccati.tolist(),
            "gain": d.gain.tolist(),
            "closed_loop": _pair(d.closed_loop),
            "partner": d.partner.label if d.partner is not None else None,
            "partner_ratio": d.partner_ratio,
        })
    cc = im.controlled_columns
    return {
        "segment": m.segment,
        "center_frequency": m.omega,
        "open_loop": sorted_pairs(b.eigenvalues),
        "closed_loop": sorted_pairs(im.closed_loop_applied),
        "closed_loop_design": sorted_pairs(im.closed_loop_design),
        "closed_loop_realised": sorted_pairs(im.closed_loop_realised),
        "observer": sorted_pairs(ob.observer_eigenvalues),
        "combined": sorted_pairs(ob.combined_eigenvalues),
        "applied_forces": im.applied,
        "actuators": list(im.actuator_dofs),
        "displacement_residual": im.displacement_residual,
        "realisation_error": dict(im.realisation_error),
        "spillover": dict(im.spillover),
        "modes": rows,
        "gains": gains,
        "G_C": {"columns": cc, "matrix": im.gain[np.ix_(cc, cc)].tolist()},
        "mu": {"sensors": list(ob.sensors), "matrix": ob.mu.tolist(), "method": ob.method},
        "combined_stability_margin": stability_margin(ob.combined_eigenvalues),
        "combined_marginal_count": int(np.sum(np.abs(ob.combined_eigenvalues) <= MARGINAL)),
    }


def _rms(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(np.asarray(a) ** 2, axis=-1))


def _quantity_rows(result: SimulationResult) -> list[dict[str, Any]]:
    """RMS and maximum, uncontrolled and controlled, of each quantity of Figs. 5.10–5.21."""
    model = result.design.model
    names = model.eom.dof_names
    quantities = []
    for fig, dof, kind in response_quantities(model):
        k = names.index(dof)
        rec = result.displacement if kind == "displacement" else result.velocity
        u, c = rec["uncontrolled"][k], rec["controlled"][k]
        ru, rc = float(_rms(u)), float(_rms(c))
        half = u.size // 2
        ru2, rc2 = float(_rms(u[half:])), float(_rms(c[half:]))
        unit = velocity_unit(dof) if kind == "velocity" else dof_unit(dof)
        quantities.append({
            "figure": fig,
            "quantity": dof if kind == "displacement" else f"d/dt {dof}",
            "name": response_name(model, dof) if kind == "displacement" else f"d/dt {response_name(model, dof)}",
            "dof": dof,
            "label": dof_label(model, dof),
            "kind": kind,
            "unit": unit,
            "rms_uncontrolled": ru,
            "rms_controlled": rc,
            "rms_reduction": 1.0 - rc / ru if ru > 0 else None,
            "max_uncontrolled": float(np.max(np.abs(u))),
            "max_controlled": float(np.max(np.abs(c))),
            "max_reduction": 1.0 - float(np.max(np.abs(c))) / float(np.max(np.abs(u))) if np.max(np.abs(u)) > 0 else None,
            "rms_reduction_second_half": 1.0 - rc2 / ru2 if ru2 > 0 else None,
        })
    return quantities


def structural_signals(model, displacement: np.ndarray, velocity: np.ndarray, dt: float) -> dict[str, tuple]:
    """What sizes a tower, from the DOF records (N × K): name → (unit, long name, series).

    * tower-top fore-aft displacement, absolute: ``x + z_top·θ + q1`` (surge, pitch and the top
      node's elastic translation; the DOFs the model keeps);
    * its acceleration, the central difference of the absolute velocity (error ≈ (ω T)²/6,
      5e-4 at the first fore-aft mode with T = 0.02 s);
    * tower-base fore-aft bending moment, the clamp's reaction to the elastic (and, with
      gravity, geometric) stiffness (``BeamModel.base_moment``; the base element's inertia is
      left out).
    """
    names = model.eom.dof_names
    beam = model.beam
    nr = len(names) - len(beam.dof_names)
    q_d, q_v = displacement[nr:], velocity[nr:]

    def absolute(rec, q):
        out = q[0].copy()
        if "surge" in names:
            out = out + rec[names.index("surge")]
        if "pitch" in names:
            out = out + beam.top_height * rec[names.index("pitch")]
        return out

    top_v = absolute(velocity, q_v)
    out = {"top_displacement": ("m", f"tower-top fore-aft displacement (absolute; {beam.top_height:.4g} m above the "
                                     "platform's reference point O)",
                                absolute(displacement, q_d)),
           "top_acceleration": ("m/s²", "tower-top fore-aft acceleration (absolute)", np.gradient(top_v, dt))}
    if beam.base_moment is not None:
        out["base_moment"] = ("N·m", "tower-base fore-aft bending moment", beam.base_moment @ q_d)
    return out


def _structural_rows(result: SimulationResult) -> list[dict[str, Any]]:
    """RMS and maximum of :func:`structural_signals`, uncontrolled and controlled."""
    model = result.design.model
    runs = {k: structural_signals(model, result.displacement[k], result.velocity[k], result.time_step)
            for k in ("uncontrolled", "controlled")}
    rows = []
    for name, (unit, label, u) in runs["uncontrolled"].items():
        c = runs["controlled"][name][2]
        ru, rc = float(_rms(u)), float(_rms(c))
        rows.append({"quantity": name, "label": label, "unit": unit, "rms_uncontrolled": ru, "rms_controlled": rc,
                     "rms_reduction": 1.0 - rc / ru if ru > 0 else None,
                     "max_uncontrolled": float(np.max(np.abs(u))), "max_controlled": float(np.max(np.abs(c)))})
    return rows


def run_summary(result: SimulationResult) -> dict[str, Any]:
    """RMS per quantity, reductions, estimate errors and the two claims of Section 5.3."""
    d = result.design
    names = d.model.eom.dof_names
    quantities = _quantity_rows(result)
    w, wh = result.measured, result.estimated_measurement
    rms_w = _rms(w)
    est = []
    for k, s in enumerate(d.observer.sensors):
        est.append({
            "sensor": s,
            "unit": velocity_unit(s),
            "rms_measured": float(rms_w[k]),
            "rms_estimated": float(_rms(wh[k])),
            "noise_rms": float(result.noise_rms[k]),
            "estimate_error": float(_rms(w[k] - wh[k]) / rms_w[k]) if rms_w[k] > 0 else None,
            "rms_difference": float(abs(rms_w[k] - _rms(wh[k])) / rms_w[k]) if rms_w[k] > 0 else None,
        })
    forces = []
    for fig, dof in force_quantities(d.model):
        k = names.index(dof)
        f = result.control_force[k]
        forces.append({"figure": fig, "dof": dof, "name": response_name(d.model, dof), "label": dof_label(d.model, dof),
                       "unit": force_unit(dof),
                       "rms": float(_rms(f)), "max": float(np.max(np.abs(f)))})
    acts = []
    if result.actuators:
        u = result.delivered_force
        for j, a in enumerate(result.actuators):
            row = {"actuator": a.name, "kind": a.kind, "unit": force_unit(a.name) if a.kind == "force" else "N",
                   "rms": float(_rms(u[j])), "max": float(np.max(np.abs(u[j]))) if u.shape[1] else 0.0,
                   "force_limit": a.force_limit, "rate_limit": a.rate_limit, "dead_time": a.dead_time,
                   "bandwidth": a.bandwidth,
                   "at_force_limit": None if result.at_force_limit is None else float(result.at_force_limit[j]),
                   "at_rate_limit": None if result.at_rate_limit is None else float(result.at_rate_limit[j])}
            if a.kind == "mass_damper":
                k = names.index(a.name)
                stroke = result.displacement["controlled"][k]
                row.update(stroke_rms=float(_rms(stroke)), stroke_max=float(np.max(np.abs(stroke))))
            acts.append(row)
    reds = [q["rms_reduction"] for q in quantities if q["rms_reduction"] is not None]
    errs = [e["estimate_error"] for e in est if e["estimate_error"] is not None]
    diffs = [e["rms_difference"] for e in est if e["rms_difference"] is not None]
    return {
        "duration": float(result.forces.t[-1]),
        "time_step": result.time_step,
        "seed": d.model.settings.seed,
        "quantities": quantities,
        "structural": _structural_rows(result),
        "control_forces": forces,
        "actuators": acts,
        "velocity_estimates": est,
        "claims": {
            "mean_rms_reduction": float(np.mean(reds)) if reds else None,
            "median_rms_reduction": float(np.median(reds)) if reds else None,
            "dissertation_rms_reduction": CLAIM_RMS_REDUCTION,
            "mean_velocity_estimate_error": float(np.mean(errs)) if errs else None,
            "mean_velocity_rms_difference": float(np.mean(diffs)) if diffs else None,
            "dissertation_velocity_estimate_error": CLAIM_ESTIMATE_ERROR,
        },
        "discrete_spectral_radius": float(np.max(np.abs(result.discrete_closed_loop))),
    }
