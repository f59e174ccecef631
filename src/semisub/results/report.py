"""``report.md``: every number beside the dissertation's, with the difference and the physics."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..design import SegmentDesign
from ..reference import CENTRE_FREQUENCY_SEGMENT_2
from .tables import COEFFICIENTS, in_degrees, is_dissertation_model


def _c(z: list[float] | None, digits: int = 4) -> str:
    if z is None:
        return "—"
    re, im = z
    if abs(im) < 5 * 10 ** (-digits - 1):
        return f"{re:.{digits}f}"
    return f"{re:.{digits}f} ± {abs(im):.{digits}f}i"


def _p(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.1f} %"


def steady_state_factors(design: SegmentDesign) -> list[dict[str, Any]]:
    """How much each controlled mode's forced response at Ω can shrink: ``1 − |D_cl|/|D_ol|``.

    A mode with eigenvalues λ, λ̄ responds to a force at Ω through ``1/((iΩ − λ)(iΩ − λ̄))``;
    moving λ from its open-loop to its closed-loop value changes the steady amplitude by
    ``|(iΩ − λ_ol)(iΩ − λ̄_ol)| / |(iΩ − λ_cl)(iΩ − λ̄_cl)|``.
    """
    w = design.model.omega
    out = []
    for d in design.imsc.modes:
        lo, lc = d.mode.eigenvalue, d.closed_loop
        def den(lam: complex) -> float:
            if d.mode.kind == "real":
                return abs(1j * w - lam)
            return abs((1j * w - lam) * (1j * w - np.conj(lam)))
        out.append({"mode": d.mode.label, "open_loop": [lo.real, lo.imag], "closed_loop": [lc.real, lc.imag],
                    "natural_frequency": abs(lo), "steady_state_reduction": 1.0 - den(lo) / den(lc)})
    return out


def is_dissertation_case(design: SegmentDesign) -> bool:
    """True when the run is Chapter 5's case: Table 5.2's layout, segment 2 of six equal-energy
    segments of the Hs = 4 m Bretschneider sea in the dissertation's convention, on the
    dissertation's own (fitted, Section 5.1) hydrodynamic coefficients, with its forces on every DOF
    (Eq. 4.51)."""
    return is_dissertation_model(design.model) and design.imsc.applied == "eq_4_51"


DISSERTATION_RUN = {"simulation": ("duration", 120.0, "time_step", 0.01, "integrator", "exact", "initial_state", "rest"),
                    "scenario": ("unmodelled", "band_random", "unmodelled_fraction", 0.25, "band_components", 20),
                    "observer": ("noise_fraction", 0.01, "noise_rms", ())}
"""Section 5.3's run: "after 120 seconds of simulation" at T = 0.01 s from rest, the unmodelled
forces random and band-limited to the segment at a quarter of the estimated force's RMS, the
sensors' noise 1 % of their signals' (40 dB)."""


def is_dissertation_run(design: SegmentDesign) -> bool:
    """True when a run is Chapter 5's run (:func:`is_dissertation_case` and Section 5.3's run,
    :data:`DISSERTATION_RUN`): the dissertation's "about 50 %" and "around 10 %" describe that run,
    not a 5 s one or one with other noise or unmodelled forces."""
    st = design.model.settings
    for section, pairs in DISSERTATION_RUN.items():
        node = getattr(st, section)
        for key, want in zip(pairs[::2], pairs[1::2]):
            got = getattr(node, key)
            if (tuple(got) if isinstance(want, tuple) else got) != want:
                return False
    return is_dissertation_case(design)


def _mode_physics(design: SegmentDesign) -> list[str]:
    """Where the forcing frequency Ω lies relative to each controlled mode, grouped by regime, each
    mode with its own steady-state reduction (:func:`steady_state_factors`): the words follow the
    numbers (the superlative only for the mode whose reduction is the largest)."""
    w = design.model.omega
    factor = {f["mode"]: f["steady_state_reduction"] for f in steady_state_factors(design)}
    best = max(factor, key=factor.get) if factor else None
    out = []
    groups: dict[str, list[str]] = {}
    for d in design.imsc.modes:
        lo, lc = d.mode.eigenvalue, d.closed_loop
        here = f"at most {_p(factor[d.mode.label])} at Ω"
        if d.mode.kind == "real":
            rate = abs(lo.real)
            where = (f"is forced at Ω ≈ {w / rate:.3g} × its decay rate: its response is mass-controlled and "
                     f"more damping hardly changes it ({here})" if w > 3 * rate else
                     f"decays slower than the forcing period, so added damping reduces its response directly ({here})")
            out.append(f"{d.mode.label} ({lo.real:.4g} → {lc.real:.4g}) {where}.")
            continue
        ratio = w / abs(lo)
        if ratio < 0.5:
            regime = ("forced far below resonance: the steady response is quasi-static and damping cannot "
                      "reduce it; control removes the lightly damped free vibration started by the "
                      "transient and by the unmodelled forces")
        elif ratio > 2.0:
            regime = "forced far above resonance, where the response is mass-controlled and damping helps little"
        else:
            regime = "forced near resonance, where added damping acts on the forced response directly"
        groups.setdefault(regime, []).append(f"{d.mode.label} (Ω/ω_n = {ratio:.3g}; {here}"
                                             + ("; the largest of the controlled modes" if d.mode.label == best
                                                and len(factor) > 1 else "") + ")")
    for regime, labels in groups.items():
        out.append(f"{', '.join(labels)} {'is' if len(labels) == 1 else 'are'} {regime}.")
    return out


def _beyond_the_bound(design: SegmentDesign, rsum: dict[str, Any]) -> list[str]:
    """A sentence for each controlled rigid mode whose DOF's RMS fell more than the mode's bound at Ω
    (:func:`steady_state_factors`) says why, from the run's own numbers: the bound is the premise of
    a steady response at Ω alone; a run from rest carries the free vibration its start sets off at
    the mode's resonance (shown by the last half's reduction), and its forcing spans the segment's
    band and the unmodelled forces, which reach the resonance only where their band holds it."""
    m = design.model
    lo, hi = float(m.partition.edges[m.segment - 1]), float(m.partition.edges[m.segment])
    factor = {f["mode"]: f["steady_state_reduction"] for f in steady_state_factors(design)}
    rows = {q["dof"]: q for q in rsum["quantities"] if q["kind"] == "displacement"}
    unmodelled = m.settings.scenario.unmodelled
    out = []
    for d in design.imsc.modes:
        dof = d.mode.dominant_dof
        q, bound = rows.get(dof), factor.get(d.mode.label)
        red = None if q is None else q["rms_reduction"]
        if d.mode.mode_class != "rigid" or d.mode.kind != "complex" or red is None or bound is None or red <= bound + 0.05:
            continue
        wn = abs(d.mode.eigenvalue)
        band = (f"[{lo:.4g}, {hi:.4g}] rad/s" if np.isfinite(hi) else f"above {lo:.4g} rad/s")
        inside = lo <= wn <= hi
        half = q.get("rms_reduction_second_half")
        head = f"{dof}'s RMS fell {_p(red)}, more than {d.mode.label}'s {_p(bound)} at Ω (a steady response at Ω alone)"
        if half is not None and half <= bound + 0.05:
            out.append(f"{head}; over the run's last half it fell {_p(half)}: the difference is the start from "
                       f"{m.settings.simulation.initial_state}, whose free vibration at the mode's resonance "
                       f"({wn:.4g} rad/s) the added damping cuts far more than the forced response.")
            continue
        if unmodelled == "white":
            why = (f"its white unmodelled forces reach the mode's resonance at {wn:.4g} rad/s, where the added "
                   "damping cuts the response far more")
        elif unmodelled in ("band_random", "band_difference") and inside:
            why = (f"its forcing spans the segment's band {band}, which holds the mode's resonance at {wn:.4g} "
                   "rad/s, where the added damping cuts the response far more")
        else:
            why = (f"its forcing spans the segment's band {band} (its unmodelled forces `{unmodelled}` too, the "
                   f"mode's resonance at {wn:.4g} rad/s outside it), whose components nearer the resonance "
                   "the added damping cuts more than at Ω")
        out.append(f"{head}: {why}" + (f" (over the last half: {_p(half)})." if half is not None else "."))
    return out


NOTHING_CONTROLLED = ("**Nothing is controlled**: `control.modes` is empty, so the controlled run is the "
                      "uncontrolled one (every reduction is 0 %) and the forces are zero; list the modes to "
                      "control (`semisub modes CONFIG` shows them) under `[[control.modes]]`.")


def _header(design: SegmentDesign, rsum: dict[str, Any], dissertation: bool, run: bool | None = None) -> list[str]:
    from ..dynamics.eom import unmoored_dofs

    m = design.model
    st = m.settings
    eom = m.eom
    unmoored = [eom.dof_names[j] for j in unmoored_dofs(eom.stiffness, eom.n_rigid)]
    undamped = any(abs(mode.eigenvalue.real) < 1e-9 * max(abs(mode.eigenvalue), 1.0)
                   for mode in m.basis.modes if mode.mode_class == "elastic")
    run = dissertation if run is None else run
    compare = ("the dissertation's Chapter 5 case: every number is set beside the dissertation's" if run else
               "the dissertation's Chapter 5 model, but not its Section 5.3 run (120 s at T = 0.01 s from rest, "
               "band-limited unmodelled forces of 0.25, noise 0.01): Table 5.2's eigenvalues are set beside the "
               "dissertation's, the responses and estimates are not" if dissertation else
               "not the dissertation's Chapter 5 case (its tables do not apply): open-loop, closed-loop "
               "and uncontrolled numbers are compared with each other")
    return [
        "# semisub: single-segment IMSC report\n",
        f"Segment {m.segment} of {m.partition.segments} ({st.sea.spectrum}, {st.sea.convention} "
        f"convention, Hs = {st.sea.significant_wave_height} m): Ω = {m.omega:.5f} rad/s"
        + (f" (dissertation {CENTRE_FREQUENCY_SEGMENT_2})" if dissertation else "")
        + f", wave amplitude h = {m.amplitude:.4f} m (Eq. 3.14). This is {compare}. "
        f"Scenario: unmodelled forces `{st.scenario.unmodelled}` (fraction {st.scenario.unmodelled_fraction}), "
        f"measurement noise {st.observer.noise_fraction:g} × clean RMS, {rsum['duration']:.0f} s at T = "
        f"{rsum['time_step']} s, seed {rsum['seed']}, initial state {st.simulation.initial_state}, "
        f"integrator `{st.simulation.integrator}`, observer `{st.observer.method}`/"
        f"`{st.observer.placement}`. See `docs/validation.md` for why each is what it is.\n",
        *([NOTHING_CONTROLLED + "\n"] if not design.imsc.modes else []),
        "## How to read this report\n",
        "- **Eigenvalues** [1/s] are of the continuous modal model of this one segment (Eq. 2.44); a "
        "negative real part decays at that rate, the imaginary part is the frequency [rad/s]. "
        "*Partner* modes take the dependent control of Eq. (4.26b); *residual* modes are not controlled "
        "and keep their open-loop values" + (" (an undamped beam mode keeps Re λ = 0)" if undamped else "")
        + ". A rigid mode is named with the DOF it moves most (`rigid 3 (pitch)`).",
        "- **Discrete spectral radius**: the sampled loop's largest |z|; "
        + ("1 to within round-off for " + " and ".join(
            (["a mode with a zero eigenvalue (the unmoored " + ", ".join(unmoored) + " position)"] if unmoored else [])
            + (["an undamped residual mode"] if undamped else [])) + ", which neither grows nor decays: not an "
           "instability." if unmoored or undamped else "below 1 for a loop that decays."),
        "- **RMS reduction**: 1 − RMS(controlled)/RMS(uncontrolled) over the run, both from the same "
        "random draws" + (f"; the {', '.join(unmoored)} displacement of an unmoored platform includes its slow "
                          "drift" if unmoored else "") + ". **Max "
        "reduction**: 1 − max|controlled|/max|uncontrolled| over the run; **last half**: the RMS reduction "
        "over the run's second half (the start-up transient gone).",
        "- **Measurement noise**: white, of RMS noise_fraction × each sensor's *clean RMS*, the expected "
        "noise-free RMS of that velocity in the uncontrolled scenario in steady state (from the frequency "
        "domain, `semisub.scenario.sensor_signal_rms`), not the run's RMS (which holds the start-up transient "
        "and is larger).",
        "- **Velocity-estimate error**: RMS(estimate − true)/RMS(true) of each measured velocity.",
        "- The dissertation's numbers (Table 5.2, \"about 50 %\", \"around 10 %\") apply to its Chapter 5 "
        "case only" + (", which this run is." if dissertation else "; this run is another case, so they are not shown.")
        + "\n",
    ]


def _eigenvalue_section(dsum: dict[str, Any], rsum: dict[str, Any], dissertation: bool) -> list[str]:
    L = ["## Eigenvalues" + (" beside Table 5.2\n" if dissertation else "\n")]
    L.append("Closed loop: the eigenvalues of the physical closed loop with the forces actually applied "
             f"(`{dsum['applied_forces']}`), computed from the matrices."
             + (" Table 5.2's closed-loop column is read with the errata's corrections of two digit "
                "transpositions (2.4804 → 2.4084, 41.3070 → 41.3667)." if dissertation else "") + "\n")
    rows = dsum["modes"]
    if dissertation and rows and "dissertation" in rows[0]:
        L.append("| mode | role | Table 5.2 open | semisub open | diff | Table 5.2 closed | semisub closed | diff | Table 5.2 observer | semisub observer | diff |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            t, rd = r["dissertation"], r["relative_difference"]
            L.append(f"| {_name(r)} | {r['role']} | {_c(t['open_loop'])} | {_c(r['open_loop'])} | {_p(rd['open_loop'])} "
                     f"| {_c(t['closed_loop_corrected'])} | {_c(r['closed_loop'])} | {_p(rd['closed_loop'])} "
                     f"| {_c(t['observer'])} | {_c(r['observer'])} | {_p(rd['observer'])} |")
        off = [r["mode"] for r in rows if r["mode"].startswith("elastic") and int(r["mode"].split()[1]) >= 4
               and r["relative_difference"]["open_loop"] > 0.05]
        if off:
            L.append(f"\n{', '.join(off)} differ from Table 5.2 by more than 5 % in the open loop already: the "
                     "table's higher beam eigenvalues do not fit a 4-element Hermite model of this beam whatever E is "
                     "(their ratios to the first are 6.18, 17.2, 32.3, 79.9, … against the model's 6.27, 17.7, 34.9, "
                     "64.9, …; `docs/validation.md`), so these differences are the table's, not the design's.")
    else:
        L.append("| mode | role | open loop | closed loop | observer |")
        L.append("|---|---|---|---|---|")
        for r in rows:
            L.append(f"| {_name(r)} | {r['role']} | {_c(r['open_loop'])} | {_c(r['closed_loop'])} | {_c(r['observer'])} |")
    L.append("")
    L.append(f"Modal design (Eq. 4.30) against what forces can realise (Eq. 4.51, velocity rows only): "
             f"displacement-row residual ‖Yᵀ(I − S)XG‖/‖G‖ = {dsum['displacement_residual']:.3g}.")
    L += _realisation_lines(dsum)
    moved = [r for r in rows if r["role"] == "controlled"
             and _c(r["closed_loop_design"]) != _c(r["closed_loop"])]  # apart at the precision shown
    if moved:
        L.append("\nThe controlled modes whose realised closed loop differs from the modal design:\n")
        L += [f"- {_name(r)}: design {_c(r['closed_loop_design'])}, realised {_c(r['closed_loop'])}" for r in moved]
    margin = dsum["combined_stability_margin"]
    said = (f"on the stability boundary: its least stable eigenvalues are undamped residual modes, Re λ = "
            f"{-margin:.2g} 1/s, round-off of zero (no margin either way)" if abs(margin) < 1e-6 else
            f"stability margin {margin:.3g} 1/s")
    L.append(f"\nCombined plant–observer system (Eq. 4.60): {said} (−max Re λ over its eigenvalues"
             + (f", leaving out the {dsum['combined_marginal_count']} zero eigenvalue"
                f"{'s' if dsum['combined_marginal_count'] > 1 else ''} of unmoored DOFs in plant and observer"
                if dsum["combined_marginal_count"] else "") + "). "
             f"Discrete closed loop spectral radius {rsum['discrete_spectral_radius']:.12f}.")
    worst = max((complex(*z) for z in dsum["combined"] if abs(complex(*z)) > 1e-8), key=lambda z: z.real)
    if worst.real > 0:
        L.append(f" The least stable eigenvalue, {worst.real:.3g} ± {abs(worst.imag):.4g}i, is an undamped "
                 "residual mode pushed across the axis by spillover of the realised forces (Eq. 4.60's "
                 f"μC_R* and the displacement-row residual); its growth time 1/Re λ = {1 / worst.real:.3g} s, "
                 "and any structural damping (ζ ≈ 1e-3 gives Re λ ≈ −ζω) removes it.")
    L.append("\n")
    return L


def _matrix_cell(a: np.ndarray) -> str:
    """A small matrix on one line of a table cell: rows separated by "; " (``[a, b; c, d]``)."""
    a = np.atleast_2d(a)
    return "[" + "; ".join(", ".join(f"{x:.4g}" for x in row) for row in a) + "]"


def _realisation_lines(dsum: dict[str, Any]) -> list[str]:
    """Per mode, how well the actuators realise the modal design (Eq. 4.51 in least squares) and
    what the residual modes receive; the sentence is generated from the worst of each."""
    err, spill = dsum.get("realisation_error") or {}, dsum.get("spillover") or {}
    if not err:
        return []
    acts = ", ".join(dsum["actuators"])
    L = [f"\nRealisation by the actuators ({acts}; forces {dsum['applied_forces']}): the modal force each mode "
         "receives against the design, ‖applied − designed‖/‖designed‖ for the controlled modes and their "
         "partners, and the force a residual mode receives over ‖G‖ (control spillover):\n",
         "| mode | realisation error | spillover |", "|---|---|---|"]
    L += [f"| {k} | {_p(v)} | — |" for k, v in err.items()]
    L += [f"| {k} | — | {v:.3g} |" for k, v in spill.items()]
    worst = max(err, key=err.get)
    L.append("")
    if err[worst] > 0.5:
        few = len(dsum["actuators"]) < len(err)
        L.append(f"The actuators realise {worst}'s designed modal force poorly ({_p(err[worst])} error)"
                 + (f": {len(dsum['actuators'])} actuator(s) for the modal forces of {len(err)} modes, fitted in "
                    "least squares (Eq. 4.51 with a pseudo-inverse)" if few else "")
                 + "; its realised closed loop is in the eigenvalue table.")
    else:
        L.append(f"The largest realisation error is {worst}'s, {_p(err[worst])}.")
    if spill:
        s = max(spill, key=spill.get)
        L[-1] += f" The largest spillover goes to {s}, {spill[s]:.3g} of ‖G‖."
    return L


def _name(row: dict[str, Any]) -> str:
    """A mode row's name for a reader: a rigid mode with the DOF it moves most (``rigid 3 (pitch)``)."""
    dof = row.get("dominant_dof")
    return row["mode"] + (f" ({dof})" if dof and row["mode"].startswith("rigid") else "")


def _gain_section(dsum: dict[str, Any]) -> list[str]:
    if not dsum["gains"]:
        return ["## Gains\n", NOTHING_CONTROLLED, ""]
    L = ["## Gains\n", "| mode | weight | Riccati K | modal gain G_r | design closed loop (Eq. 4.48) | partner (Eq. 4.26b) |",
         "|---|---|---|---|---|---|",]
    dofs = {r["mode"]: r for r in dsum["modes"]}
    for g in dsum["gains"]:
        k = np.array(g["riccati"])
        gg = np.array(g["gain"])
        partner = f"{g['partner']} × {g['partner_ratio']:.4g}" if g["partner"] else "—"
        L.append(f"| {_name(dofs.get(g['mode'], {'mode': g['mode']}))} | {g['weight_name']} = {g['weight']:.6g} | {_matrix_cell(k)} "
                 f"| {_matrix_cell(gg)} | {_c(g['closed_loop'])} | {partner} |")
    L.append("")
    return L


TRANSIENT_SHARE = 0.05
"""How far (in reduction, absolute) the run's mean RMS reduction may lie from its last half's before
the report and the CLI say that the start's transient makes the difference."""


def last_half_mean(rsum: dict[str, Any]) -> float | None:
    """The mean of the quantities' RMS reductions over the run's second half (None without any)."""
    vals = [q["rms_reduction_second_half"] for q in rsum.get("quantities", ())
            if q.get("rms_reduction_second_half") is not None]
    return float(np.mean(vals)) if vals else None


def _response_section(design: SegmentDesign, rsum: dict[str, Any], dissertation: bool) -> list[str]:
    L = ["## Responses" + (" (Figs. 5.10–5.21)\n" if dissertation else "\n")]
    if dissertation:
        L.append("The dissertation: controlled responses \"about 50 % smaller\" than uncontrolled.\n")
        L.append("| figure | quantity | unit | RMS uncontrolled | RMS controlled | RMS reduction | beside 50 % | max reduction | reduction, last half |")
        L.append("|---|---|---|---|---|---|---|---|---|")
    else:
        L.append("| quantity | unit | RMS uncontrolled | RMS controlled | RMS reduction | max reduction | reduction, last half |")
        L.append("|---|---|---|---|---|---|---|")
    for q in rsum["quantities"]:
        common = (f"| {q.get('name', q['quantity'])} | {q['unit']} | {in_degrees(q['rms_uncontrolled'], q['unit'])} | "
                  f"{in_degrees(q['rms_controlled'], q['unit'])} | {_p(q['rms_reduction'])} |")
        tail = f" {_p(q['max_reduction'])} | {_p(q['rms_reduction_second_half'])} |"
        if dissertation:
            dd = None if q["rms_reduction"] is None else q["rms_reduction"] - 0.5
            L.append(f"| {q['figure']} " + common + f" {'—' if dd is None else f'{100 * dd:+.1f} pts'} |" + tail)
        else:
            L.append(common + tail)
    cl = rsum["claims"]
    half = last_half_mean(rsum)
    transient = (half is not None and cl["mean_rms_reduction"] is not None
                 and abs(cl["mean_rms_reduction"] - half) > TRANSIENT_SHARE)
    L.append(f"\nMean RMS reduction over the {len(rsum['quantities'])} quantities: {_p(cl['mean_rms_reduction'])} "
             f"(median {_p(cl['median_rms_reduction'])})"
             + (" against the dissertation's about 50 %" if dissertation else "")
             + (f"; over the run's last half {_p(half)}: the difference is the start from rest's transient, which "
                "control damps; the last half is the steady response's" if transient else "") + ".\n")
    if rsum.get("structural"):
        L.append("### What sizes the superstructure\n")
        L.append("Absolute tower-top motion (platform and bending together) and the base bending moment (the "
                 "clamp's reaction to the bending and, with gravity, the axial load's stiffness); not in the mean above.\n")
        L.append("| quantity | unit | RMS uncontrolled | RMS controlled | RMS reduction | max uncontrolled | max controlled |")
        L.append("|---|---|---|---|---|---|---|")
        for q in rsum["structural"]:
            L.append(f"| {q['label']} | {q['unit']} | {q['rms_uncontrolled']:.4g} | {q['rms_controlled']:.4g} "
                     f"| {_p(q['rms_reduction'])} | {q['max_uncontrolled']:.4g} | {q['max_controlled']:.4g} |")
        L.append("")
    L.append("### Why the reductions are what they are\n")
    L.append("A mode forced at Ω responds through 1/((iΩ − λ)(iΩ − λ̄)); control moves λ, so the most a "
             "controlled mode's steady forced response can shrink is 1 − |D(λ_ol)|/|D(λ_cl)|:\n")
    L.append("| mode | ω_n [rad/s] | f_n [Hz] | open loop | closed loop (designed) | steady-state reduction at Ω |")
    L.append("|---|---|---|---|---|---|")
    for f in steady_state_factors(design):
        real = f["open_loop"][1] == 0  # a real (decaying) mode: a rate, not a frequency
        L.append(f"| {f['mode']} | {'— (decay rate ' + format(f['natural_frequency'], '.4g') + ' 1/s)' if real else format(f['natural_frequency'], '.4f')} | "
                 f"{'—' if real else format(f['natural_frequency'] / (2 * np.pi), '.4g')} | "
                 f"{_c(f['open_loop'])} | {_c(f['closed_loop'])} | {_p(f['steady_state_reduction'])} |")
    L.append("\nThe designed closed loop is the per-mode design's; the eigenvalue table above gives the closed loop the "
             "forces realise, which differs where they cannot give the designed modal force exactly.")
    L.append("\n" + " ".join(_mode_physics(design) + _beyond_the_bound(design, rsum)) + " Measurement noise fed back through the observers "
             "excites lightly damped modes near their resonances: how much depends on the noise level and on "
             "which of the many pole-placing observer gains is used (`docs/validation.md` tabulates both).\n")
    return L


def _actuator_section(acts: list[dict[str, Any]]) -> list[str]:
    """Each actuator's force as it delivered it (after its dead time, bandwidth and limits when
    those are configured), how long it spent at each limit, and a mass damper's stroke."""
    def num(v, unit="", fmt=".4g"):
        return "—" if v is None else f"{v:{fmt}}{(' ' + unit) if unit else ''}"

    def share(a, what):
        lim, frac = a[f"{what}_limit"], a.get(f"at_{what}_limit")
        return "—" if lim is None else f"{lim:.4g} {'N' if what == 'force' else 'N/s'}" + (
            "" if frac is None else f", {100 * frac:.1f} % of the run at it")

    L = ["## Actuators\n", "| actuator | kind | RMS force | max force | force limit | rate limit | bandwidth [rad/s] "
         "| dead time [s] | RMS stroke [m] | max stroke [m] |", "|---|---|---|---|---|---|---|---|---|---|"]
    for a in acts:
        L.append(f"| {a['actuator']} | {a['kind'].replace('_', ' ')} | {num(a['rms'], a['unit'])} | "
                 f"{num(a['max'], a['unit'])} | {share(a, 'force')} | {share(a, 'rate')} | {num(a['bandwidth'])} | "
                 f"{a['dead_time']:g} | {num(a.get('stroke_rms'))} | {num(a.get('stroke_max'))} |")
    L.append("")
    return L


def _estimate_section(rsum: dict[str, Any], dissertation: bool) -> list[str]:
    L = ["## Velocity estimates\n"]
    L.append(("The dissertation: RMS(measured − estimated) about 10 % of RMS(measured) after 120 s. " if dissertation else "")
             + "`estimate_error` is RMS(w − ŵ)/RMS(w); `rms_difference` is |RMS(w) − RMS(ŵ)|/RMS(w).\n")
    L.append("| sensor | unit | RMS measured | RMS estimated | noise RMS | estimate error |"
             + (" beside 10 % |" if dissertation else "") + " RMS difference |")
    L.append("|---|---|---|---|---|---|" + ("---|" if dissertation else "") + "---|")
    for e in rsum["velocity_estimates"]:
        dd = None if e["estimate_error"] is None else e["estimate_error"] - 0.1
        mid = f" {'—' if dd is None else f'{100 * dd:+.1f} pts'} |" if dissertation else ""
        L.append(f"| {e['sensor']} | {e['unit']} | {e['rms_measured']:.4g} | {e['rms_estimated']:.4g} | {e['noise_rms']:.3g} "
                 f"| {_p(e['estimate_error'])} |{mid} {_p(e['rms_difference'])} |")
    cl = rsum["claims"]
    L.append(f"\nMean estimate error {_p(cl['mean_velocity_estimate_error'])} (RMS difference "
             f"{_p(cl['mean_velocity_rms_difference'])})"
             + (" against the dissertation's around 10 %." if dissertation else ".")
             + " The observer is driven by the estimated force F_e only; the unmodelled part N enters its "
             "error directly, and slow observer poles correct it slowly.\n")
    return L


def _figure_section(figures: list[str], hydro_note: str) -> list[str]:
    if not figures:
        return []
    names = {f"{entry[0]}.png" for entry in COEFFICIENTS}
    hydro = [f for f in figures if f in names]
    L = ["## Figures\n", "Every figure is in `figures/`.\n",
         "- Partition of the spectrum, the designed segment shaded: `figures/fig_3_2_partition.png`."]
    if hydro:
        L.append("- Hydrodynamic coefficients against ω, the designed segment's Ω marked; "
                 + (hydro_note.rstrip(".") or "the model's source alone") + ": "
                 + ", ".join(f"`figures/{f}`" for f in hydro) + ".")
    rest = [f for f in figures if f not in hydro and f != "fig_3_2_partition.png"]
    L.append("- Responses, control forces and velocity estimates against time: "
             + ", ".join(f"`figures/{f}`" for f in rest) + ".")
    return L + [""]


def render_report(design: SegmentDesign, dsum: dict[str, Any], rsum: dict[str, Any],
                  figures: list[str] | None = None, hydro_note: str = "") -> str:
    """Markdown report of a run; the dissertation's columns only for the dissertation's case.

    Parameters
    ----------
    design : SegmentDesign
    dsum, rsum : dict
        :func:`~semisub.results.summary.design_summary` and ``run_summary``.
    figures : list of str or None
        the PNG names written under ``figures/`` (listed in the report).
    hydro_note : str
        what is drawn beside the model's hydrodynamic coefficients.

    Returns
    -------
    str
        Markdown.
    """
    diss = is_dissertation_case(design)
    run = is_dissertation_run(design)  # the run's claims only beside the dissertation's own run
    L = _header(design, rsum, diss, run) + _eigenvalue_section(dsum, rsum, diss) + _gain_section(dsum)
    L += _response_section(design, rsum, run) + _estimate_section(rsum, run)
    acts = rsum.get("actuators") or []
    devices = [a for a in acts if a["kind"] != "force"]
    if devices or any(a["force_limit"] or a["dead_time"] or a["bandwidth"] for a in acts):
        L += _actuator_section(acts)
    shown = [f for f in rsum["control_forces"] if not devices or f["rms"] > 0]
    L.append(("## Control forces" if not devices else "## Generalised control force on the DOFs")
             + (" (Figs. 5.22–5.27)\n" if diss else "\n"))
    if devices:
        L.append("What the actuators above push on each DOF of the figures (DOFs they do not move left out).\n")
    if shown:
        L.append(("| figure " if diss else "") + "| DOF (beam DOFs q1, q2, … count from the top) | unit | RMS | max |")
        L.append(("|---" if diss else "") + "|---|---|---|---|")
        for f in shown:
            L.append((f"| {f['figure']} " if diss else "") + f"| {f.get('name', f['dof'])} | {f['unit']} | {f['rms']:.4g} | "
                     f"{f['max']:.4g} |")
    else:
        L.append("None of the figures' DOFs receives a force from the actuators.")
    L.append("")
    L += _figure_section(figures or [], hydro_note)
    return "\n".join(L) + "\n"
