"""Names, order and sign conventions shared by every stage.  See ``docs/conventions.md``.

Axes (Fig. 5.2): body frame xyz with origin O at the centre of mass of the whole undeformed
structure, x along the incoming wave direction (surge), z upward.  Rotations are right-handed
about the axes: roll φ about x, pitch ψ about y, yaw about z.  A point at height z above O
moves by ``+z·ψ`` in x under a pitch ψ.

Beam DOFs are named ``q1 … q2n`` from the tip down, as in Eq. (5.16a): ``q_{2j-1}`` is the
x-translation of node j (node 1 is the tip) and ``q_{2j}`` its rotation about y, positive as
``du/dz`` (the same sense as ψ).  The dissertation's rotation DOFs have the opposite sign
(Tables 5.5–5.6, Eq. 5.16a); the errata and ``docs/conventions.md`` record this.

Wave excitation per unit wave amplitude is a complex number X such that the force is
``|X| · h · sin(ω t + arg X + ρ)`` for a wave component ``h sin(ω t + ρ)`` (Eq. 3.15).
"""

from __future__ import annotations

RIGID_DOFS: tuple[str, ...] = ("surge", "sway", "heave", "roll", "pitch", "yaw")
"""The six rigid-body DOFs of the platform, in the order of Eq. (2.14) (R0 then θ)."""

RIGID_SYMBOLS = {"surge": "x", "sway": "y", "heave": "z", "roll": "φ", "pitch": "ψ", "yaw": "ν"}

TRANSLATIONS = frozenset({"surge", "sway", "heave"})

STRATEGIES: dict[str, str] = {
    "uncontrolled": "no control",
    "without_dampers": ("the plant without its mass dampers, uncontrolled: the passive dampers' reference (a "
                        "reduction is then that plant against the one with them)"),
    "single_segment": "the dissertation's single-segment IMSC, designed for the sea state's segment",
    "all_segments": "every segment's IMSC on band-filtered measurements, the forces summed (Fig. 3.2)",
    "whole_sea": "the whole-sea IMSC, designed for each sea state",
    "whole_sea_fixed": "the whole-sea IMSC designed once, at the configuration's `[sea]`, and used in every sea state",
    "lqg": "the centralised LQG on the single segment's model",
    "h2": "the H2 bound: the H2-optimal controller on the truth plant with the sea's force model",
}
"""Every strategy's name and meaning, in the order the reports give them: the only list of names
(the registry of :mod:`semisub.experiment` gives each its design; the configuration's
``sweep.strategies`` allows every one but ``uncontrolled``, which every sweep runs)."""

NOT_EVALUATED: dict[str, str] = {
    "without_dampers": ("`evaluate` reports the plant without its mass dampers beside every strategy when dampers are "
                        "configured"),
    "whole_sea_fixed": "in `evaluate`'s own sea the whole-sea IMSC designed once there is `whole_sea`",
}
"""The strategies of :data:`STRATEGIES` that ``semisub evaluate`` does not run as strategies of
their own, and why."""

EVALUATED: tuple[str, ...] = tuple(s for s in STRATEGIES if s not in NOT_EVALUATED)
"""The strategies ``semisub evaluate`` can compare in the configuration's sea, uncontrolled first
(``evaluation.strategies`` chooses among the others)."""

WATER_DENSITY = 1025.0
"""Sea-water density ρ_w [kg/m³]."""

GRAVITY = 9.81
"""Gravitational acceleration g [m/s²]."""


def dof_unit(name: str) -> str:
    """Unit of a generalised displacement DOF (``m`` or ``rad``)."""
    if name in RIGID_DOFS:
        return "m" if name in TRANSLATIONS else "rad"
    if name.startswith("q") and name[1:].isdigit():
        return "m" if int(name[1:]) % 2 == 1 else "rad"
    if is_damper(name):
        return "m"
    raise KeyError(name)


def is_damper(name: str) -> bool:
    """A mass damper's stroke DOF (``d1``, ``d2``, …): its mass's fore-aft displacement relative
    to the structure [m]."""
    return name.startswith("d") and name[1:].isascii() and name[1:].isdigit()


def is_thruster(name: str) -> bool:
    """A thruster's name (``t1``, ``t2``, …)."""
    return len(name) > 1 and name[0] == "t" and name[1:].isascii() and name[1:].isdigit()


def force_unit(name: str) -> str:
    """Unit of the generalised force conjugate to a DOF (``N`` or ``N·m``), or of a thruster's force (``N``)."""
    if is_thruster(name):
        return "N"
    return "N" if dof_unit(name) == "m" else "N·m"


def velocity_unit(name: str) -> str:
    """Unit of a generalised velocity (``m/s`` or ``rad/s``)."""
    return dof_unit(name) + "/s"


def duration_words(seconds: float) -> str:
    """A statistics duration as a reader says it: ``3 hours``, ``1 hour``, ``20 minutes``, ``90 s``."""
    if seconds >= 3600 and seconds % 1800 == 0:
        h = seconds / 3600
        return f"{h:g} hour{'' if h == 1 else 's'}"
    if seconds >= 60 and seconds % 60 == 0:
        m = seconds / 60
        return f"{m:g} minute{'' if m == 1 else 's'}"
    return f"{seconds:g} s"


def quantity_unit(q: str) -> str:
    """Unit of a response quantity: a DOF (``pitch``), its velocity (``q1_velocity``), its
    wave-frequency part (``surge_wave_frequency``), the force on a DOF (``force_pitch``), an actuator's
    force (``actuator_t1``), a mass damper's stroke (``stroke_d1``) or the tower-base bending moment
    (``tower_base_moment``)."""
    if q == "tower_base_moment":
        return "N·m"
    if q.startswith("actuator_"):
        return "N"
    if q.startswith("stroke_"):
        return "m"
    if q.startswith("force_"):
        return force_unit(q[len("force_"):])
    if q.endswith("_velocity"):
        return velocity_unit(q[: -len("_velocity")])
    if q.endswith("_wave_frequency"):
        return dof_unit(q[: -len("_wave_frequency")])
    return dof_unit(q)


def units_by_dof(unit, dofs) -> str:
    """The ``units`` of a variable over DOFs of mixed units: ``"surge: m; pitch: rad; …"``."""
    return "; ".join(f"{dof}: {unit(dof)}" for dof in dofs)


def dof_long_name(name: str) -> str:
    """Human-readable name of a DOF for plots and dataset attributes."""
    if name in RIGID_DOFS:
        return f"platform {name} {RIGID_SYMBOLS[name]}"
    if is_damper(name):
        return f"mass damper {name[1:]} stroke {name}"
    k = int(name[1:])
    node = (k + 1) // 2
    kind = "translation" if k % 2 == 1 else "rotation"
    return f"beam node {node} (from tip) {kind} {name}"


STEP_FRACTION = 0.1
"""A tower section shorter than this share of the mean element length ``L/n`` is a step in the table
(WISDEM and RAFT write a change of wall thickness as two stations a millimetre apart), not a span
of the beam: it gets no element of its own; its stations lie inside an element, which the
assembly integrates piecewise, exactly (:func:`semisub.structure.beam.assemble_tower`)."""


def mesh_stations(z: list[float], elements: int) -> list[float]:
    """The stations of a tower table that are nodes of an ``elements``-element mesh: every station,
    except those closer than :data:`STEP_FRACTION` × L/n to the last node kept or to the top (the
    base and the top always kept).  The configuration counts sections with it, the assembly meshes
    with it, so both agree on how many elements a table needs."""
    gap = STEP_FRACTION * (z[-1] - z[0]) / max(elements, 1)
    kept = [z[0]]
    for x in z[1:-1]:
        if x - kept[-1] >= gap and z[-1] - x >= gap:
            kept.append(x)
    return kept + [z[-1]]
