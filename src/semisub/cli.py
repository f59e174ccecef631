"""Command-line interface: ``semisub modes | spectrum | …``.

Only this module reads configuration files, configures output and prints.  Errors raised on
purpose (:class:`semisub.errors.SemisubError`) become one line on stderr and exit status 2.
"""

from __future__ import annotations

import functools
import json
import logging
import math
import os
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, Callable

import typer
from rich.console import Console
from rich.table import Table

from .fileio import check_output_folder
from .config import Config, SuperstructureConfig, load_config
from .errors import ConfigError, SemisubError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Active control of wave-induced vibration of floating platforms with flexible "
    "superstructures (IMSC, after the dissertation in docs/theory.md).",
)
out = Console(soft_wrap=True, markup=False)  # the terminal's width (COLUMNS, or 80 when not a terminal)
err = Console(stderr=True, soft_wrap=True)

ConfigArg = Annotated[Path, typer.Argument(help="TOML configuration file.", show_default=False)]
SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", help="Override a key: section.key=value, or one array entry: "
                 "control.modes\\[pitch].weight=5 (repeatable)."),
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout.", metavar="")]


def _fail(message: str) -> None:
    err.print(f"semisub: error: {message}", markup=False, highlight=False)
    raise typer.Exit(2)


def handles_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Turn SemisubError (and a few library errors) into one line + exit status 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except SemisubError as exc:
            _fail(str(exc).splitlines()[0])
        except OSError as exc:  # a file the run could not write or read, stdout full, …
            where = f" {str(exc.filename)!r}" if getattr(exc, "filename", None) else ""
            _fail(f"{exc.strerror or type(exc).__name__}{':' if where else ''}{where}")
        except KeyboardInterrupt:
            err.print("semisub: interrupted; no partial output was kept"
                      + ("; each finished strategy's trade-off curve and equal-effort match is, and a rerun reuses "
                         "them" if fn.__name__ == "evaluate" else ""))
            raise typer.Exit(130) from None

    return wrapper


def _load(config: Path, overrides: list[str] | None) -> Config:
    """The validated configuration. Every command calls this, and checks its output folder, before it
    imports the numerics, so that a refused file returns in well under a second
    (``tests/test_architecture.py``)."""
    return load_config(config, overrides or [])


def _strategy_list(text: str) -> str:
    """``--strategies a,b`` as the TOML array of ``evaluation.strategies`` (the configuration checks
    the names: a mistyped one is refused there, naming the allowed ones)."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    if "uncontrolled" in names:
        names.remove("uncontrolled")  # always run: the reference of every reduction
    return "[" + ", ".join(f'"{n}"' for n in names) + "]"


@contextmanager
def _step_progress(title: str, steps: list[str] | tuple[str, ...], transient: bool = False):
    """A progress bar over named steps; yields ``step(name)`` to call as each step starts."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    if not err.is_terminal:
        # piped or logged: one line per finished stage (a transient bar would show nothing, and a
        # run refused in its first stage prints only its one-line error)
        import time

        start = time.monotonic()
        seen_plain: list[str] = []

        def finished() -> None:
            if seen_plain:
                err.print(f"{title}: {seen_plain[-1]} done ({time.monotonic() - start:.0f} s)", highlight=False)

        last_sub = [start]
        left = _TimeLeft()

        def plain(name: str) -> None:
            _check_interrupted()
            if name in steps and name not in seen_plain:
                finished()
                seen_plain.append(name)
                left.stage()
            elif name.partition(": ")[0] in steps:
                est = left.item(name)
                if time.monotonic() - last_sub[0] > SUB_STEP_SECONDS:
                    # inside a long stage ("trade-off curves: whole-sea IMSC (3 of 5)"), at most every few seconds
                    last_sub[0] = time.monotonic()
                    err.print(f"{title}: {name} ({time.monotonic() - start:.0f} s{est})", highlight=False)

        yield plain
        finished()
        return
    with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(), console=err,
                  transient=transient) as bar:
        task = bar.add_task(title, total=len(steps))
        seen: list[str] = []
        left_t = _TimeLeft()

        def step(name: str) -> None:
            _check_interrupted()
            if name in steps and name not in seen:
                seen.append(name)
                left_t.stage()
                bar.update(task, completed=list(steps).index(name), description=f"{title}: {name}")
            elif name.partition(": ")[0] in steps:
                est = left_t.item(name)
                bar.update(task, description=f"{title}: {name}{' (' + est[2:] + ')' if est else ''}")

        yield step
        bar.update(task, completed=len(steps), description=f"{title}: done")


class _TimeLeft:
    """How long the running stage has left, from its items ("… (3 of 5 …)"): the time its finished
    items took each, times the items still to run (nothing before the first has finished)."""

    def __init__(self) -> None:
        import time

        self._clock = time.monotonic
        self._start = self._clock()

    def stage(self) -> None:
        self._start = self._clock()

    def item(self, name: str) -> str:
        """``", about 40 s left in this stage"`` for item k of n starting (k > 1), else ``""``."""
        import re

        m = re.search(r"\((\d+) of (\d+)", name)
        if not m or int(m.group(1)) < 2:
            return ""
        k, n = int(m.group(1)), int(m.group(2))
        per = (self._clock() - self._start) / (k - 1)
        return f", about {_duration_words(per * (n - k + 1))} left in this stage"


def _duration_words(seconds: float) -> str:
    """``40 s``, ``3 min``: a rough remaining time."""
    return f"{seconds:.0f} s" if seconds < 90 else f"{seconds / 60:.0f} min"


SUB_STEP_SECONDS = 5.0
"""Least time between two progress lines inside one stage, when stderr is not a terminal."""


def _blas_threads(what: str):
    """BLAS/OpenMP threads for a one-process computation on this machine: its cores less the load
    other processes already put on it (at least one), said on stderr when that is fewer than the
    cores (two threads on a machine at load 6 ran every stage 7–8× slower than quiet).  An explicit
    OMP_NUM_THREADS / OPENBLAS_NUM_THREADS is kept."""
    from contextlib import nullcontext

    if any(os.environ.get(v) for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")):
        return nullcontext()
    cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except (OSError, AttributeError):
        return nullcontext()
    n = max(1, min(cores, int(round(cores - load))))
    if n >= cores:
        return nullcontext()
    from threadpoolctl import threadpool_limits

    err.print(f"{what}: {n} BLAS thread{'s' if n > 1 else ''} on {cores} cores (the machine's load is {load:.1f})",
              highlight=False)
    return threadpool_limits(limits=n)


def _json(obj: Any) -> None:
    from .fileio import strict_json

    sys.stdout.write(json.dumps(strict_json(obj), indent=2, allow_nan=False) + "\n")


def _mode_name(row: dict) -> str:
    """A mode as a reader knows it: ``rigid 2 (pitch)``, ``elastic 1`` (its label alone)."""
    dof = row.get("dominant_dof")
    return row["mode"] + (f" ({dof})" if dof and row["mode"].startswith("rigid") else "")


def _hz_zeta(z: complex | list[float]) -> tuple[str, str]:
    """A (closed-loop) eigenvalue's natural frequency in Hz and damping ratio, for tables meant for
    reading (the data files keep rad/s)."""
    if isinstance(z, list):
        z = complex(z[0], z[1])
    w = abs(z)
    if w == 0:
        return "0", "—"
    return f"{w / 6.283185307179586:.4g}", (f"{-z.real / w:.3g}" if abs(z.imag) > 1e-12 else "real")


def _fmt_complex(z: complex | list[float], digits: int = 4) -> str:
    """``-0.0854±0.2090i`` (a pair by its Im ≥ 0 member), ``-0.0400`` (real)."""
    if isinstance(z, list):
        z = complex(z[0], z[1])
    if abs(z.imag) < 1e-12:
        return f"{z.real:.{digits}f}"
    return f"{z.real:.{digits}f}±{abs(z.imag):.{digits}f}i"


def _table(title: str) -> Table:
    """A terminal table that fits 80 columns where its content allows: a rule under the header,
    one space between columns, no outer border; headers wrap before values, values fold (never
    cropped) when they do not fit."""
    from rich import box

    return Table(title=title, box=box.SIMPLE_HEAD, pad_edge=False, padding=0, title_justify="left")


@app.command()
@handles_errors
def modes(config: ConfigArg, set_: SetOpt = None, json_: JsonOpt = False) -> None:
    """Open-loop eigenvalues of the chosen segment beside Table 5.2, with P12/P32 norms."""
    cfg = _load(config, set_)
    from .plant import segment_model
    from .results.tables import modes_summary

    model = segment_model(cfg)
    summary = modes_summary(model)
    if json_:
        _json(summary)
        return
    t = _table(f"Open-loop modes, segment {model.segment} of {model.partition.segments}, "
               f"Ω = {model.omega:.5f} rad/s")
    table_5_2 = any("dissertation" in r for r in summary["modes"])  # its layout only
    # a complex pair shows as re±imi, a real mode as one number (the kind is in --json)
    for col in ("mode", "λ [1/s]", "ω_n [rad/s]", "f_n [Hz]", "T_n [s]", "ζ"):
        t.add_column(col, justify="right" if col != "mode" else "left", overflow="fold")
    for r in summary["modes"]:
        wn = r["natural_frequency"]
        real = abs(r["eigenvalue"][1]) < 1e-12
        t.add_row(r["mode"] + (f" ({r['dominant_dof']})" if r.get("dominant_dof") else ""),
                  _fmt_complex(r["eigenvalue"]), f"{wn:.4f}", "—" if real else f"{wn / TWO_PI:.4g}",
                  "—" if real else f"{TWO_PI / wn:.4g}",
                  "real" if real else "—" if r["damping_ratio"] is None else f"{r['damping_ratio']:.3g}")
    out.print(t)
    if table_5_2:
        c = _table("Beside Table 5.2 (open loop)")
        for col in ("mode", "λ [1/s]", "Table 5.2", "diff."):
            c.add_column(col, justify="right" if col != "mode" else "left", overflow="fold")
        for r in summary["modes"]:
            c.add_row(r["mode"] + (f" ({r['dominant_dof']})" if r.get("dominant_dof") else ""),
                      _fmt_complex(r["eigenvalue"]), _fmt_complex(r["dissertation"]) if "dissertation" in r else "n/a",
                      f"{r['relative_difference']:.2%}" if "relative_difference" in r else "n/a")
        out.print(c)
    res = summary["residuals"]
    out.print(f"‖P12‖/‖P11‖ = {summary['p12_relative']:.3e}, ‖P32‖/‖P31‖ = {summary['p32_relative']:.3e}")
    out.print(f"(‖P12‖ = {summary['p_norms']['P12']:.3e}, ‖P32‖ = {summary['p_norms']['P32']:.3e})")
    out.print(f"biorthonormality ‖YᵀX − I‖ = {res['biorthonormality']:.2e}, ‖YᵀAX − Λ‖/‖A‖ = "
              f"{res['diagonalisation']:.2e},")
    out.print(f"‖XΛYᵀ − A‖/‖A‖ = {res['reconstruction']:.2e}, cond(X) = {res['condition']:.3g}")


@app.command()
@handles_errors
def spectrum(
    config: ConfigArg,
    set_: SetOpt = None,
    json_: JsonOpt = False,
    plot: Annotated[Path | None, typer.Option("--plot", help="Write the spectrum with its partition as PNG.")] = None,
) -> None:
    """Segment edges, centre frequencies and amplitudes of the partitioned spectrum."""
    cfg = _load(config, set_)
    from .pipeline import build_partition, build_spectrum, sea_warning
    from .results.tables import spectrum_summary

    spec = build_spectrum(cfg.sea)
    if said := sea_warning(cfg.sea, spec):
        logging.getLogger(__name__).warning("%s", said)
    part = build_partition(cfg.sea, spec)
    summary = spectrum_summary(part, spec)
    if plot is not None:
        if plot.suffix.lower() != ".png":
            _fail(f"--plot {str(plot)!r} is not allowed: the file name must end in .png")
        from .results.plots import plot_partition, save_figure

        save_figure(plot_partition(spec, part, highlight=cfg.sea.segment), plot)
        summary["plot"] = str(plot)
    if json_:
        _json(summary)
        return
    t = _table(f"{summary['spectrum']} ({summary['convention']}), energy {summary['total_energy']:.5g} m², "
               f"{part.kind} partition")
    for col in ("segment", "lower edge [rad/s]", "upper edge [rad/s]", "Ω_i [rad/s]", "energy [m²]", "h_i [m]"):
        t.add_column(col, justify="right", overflow="fold")
    for k in range(part.segments):
        lo, hi = part.edges[k], part.edges[k + 1]
        t.add_row(str(k + 1), f"{lo:.5f}", "∞" if hi == float("inf") else f"{hi:.5f}",
                  f"{part.centres[k]:.5f}", f"{part.energies[k]:.5g}", f"{part.amplitudes[k]:.5f}")
    out.print(t)
    if plot is not None:
        out.print(f"figure written to {plot}")


TWO_PI = 6.283185307179586


@app.command()
@handles_errors
def beam(
    config: ConfigArg,
    set_: SetOpt = None,
    json_: JsonOpt = False,
    elements: Annotated[str, typer.Option(help="Comma-separated element counts (default: 1×, 2×, 4× the "
                                                "configured count, and a quarter and half of it).")] = "",
    count: Annotated[int, typer.Option(help="Number of frequencies to compare.")] = 3,
) -> None:
    """Clamped-base superstructure frequencies as elements are added (Euler–Bernoulli beside a uniform beam)."""
    cfg = _load(config, set_)
    from .results.tables import beam_convergence

    top = SuperstructureConfig.model_fields["elements"].metadata
    most = next(m.le for m in top if hasattr(m, "le"))
    from .conventions import mesh_stations

    zs = [s.z for s in cfg.superstructure.sections]
    least = max(1, len(mesh_stations(zs, cfg.superstructure.elements)) - 1 if zs else 1)
    fewest = max(least, -(-count // 2))  # the defaults resolve ``count`` frequencies
    if elements.strip():
        try:
            counts = [int(e) for e in elements.split(",") if e.strip()]
        except ValueError:
            _fail(f"--elements {elements!r} is not allowed: use comma-separated integers >= 1")
    else:
        n = cfg.superstructure.elements
        counts = sorted({c for c in (n // 4, n // 2, n, 2 * n, 4 * n) if fewest <= c <= most})
    if not counts or min(counts) < least or max(counts) > most:
        _fail(f"--elements {elements or counts!r} is not allowed: element counts within {least}..{most} "
              "(superstructure.elements; at least one per section)")
    if count < 1 or count > 2 * max(counts):
        _fail(f"--count {count} is not allowed: within 1..{2 * max(counts)} (n elements give 2n frequencies; "
              f"the finest of --elements has {max(counts)})")
    data = beam_convergence(cfg, counts, count)
    if json_:
        _json(data)
        return
    title = (f"Cantilever frequencies, EI = {data['bending_stiffness']:.4g} N·m², "
             f"ρ = {data['mass_per_length']:.4g} kg/m, L = {data['length']:g} m" if data["uniform"] else
             f"Clamped base: L = {data['length']:g} m, tower {data['tower_mass']:,.0f} kg"
             f"{', tip %s kg' % format(data['tip_mass'], ',.0f') if data['tip_mass'] else ''}"
             f", gravity {'on' if data['gravity'] else 'off'}")
    t = _table(title)
    t.add_column("elements", justify="right", overflow="fold")
    for k in range(count):
        t.add_column(f"f{k + 1} [Hz]", justify="right", overflow="fold")
        t.add_column("rel. diff.", justify="right", overflow="fold")
    for row in data["rows"]:
        cells = []
        for w, e in zip(row["frequencies"], row["relative_errors"]):
            cells += ["—" if w is None else f"{w / TWO_PI:.5f}", "—" if e is None else f"{e:.1e}"]
        t.add_row(str(row["elements"]), *cells)
    if data["uniform"]:
        t.add_row("Euler–Bernoulli", *[c for w in data["exact"] for c in (f"{w / TWO_PI:.5f}", "")])
    out.print(t)
    out.print(f"rel. diff.: to {data['reference']} (ω in rad/s and every number: --json)")
    if any(w is None for row in data["rows"] for w in row["frequencies"]):
        out.print("—: n elements give 2n frequencies; the coarsest counts lack the higher ones")


@app.command()
@handles_errors
def design(config: ConfigArg, set_: SetOpt = None, json_: JsonOpt = False) -> None:
    """Open-loop, closed-loop and observer eigenvalues beside Table 5.2, with G_C and μ."""
    cfg = _load(config, set_)
    from .design import design_segment
    from .plant import segment_model
    from .results.summary import design_summary

    d = design_segment(segment_model(cfg))
    summary = design_summary(d)
    if json_:
        _json(summary)
        return
    rows = summary["modes"]
    table_5_2 = any(r.get("dissertation") for r in rows)  # its layout only
    t = _table(f"Closed loop, segment {d.model.segment}, Ω = {d.model.omega:.5f} rad/s "
               f"(forces {summary['applied_forces']})")
    # the open loop is `semisub modes`'s table; here what the design changes
    for col in ("mode", "role", "misfit", "closed loop [1/s]", "f [Hz]", "ζ"):
        t.add_column(col, justify="left" if col in ("mode", "role") else "right", overflow="fold")
    for r in rows:
        err = r.get("realisation_error")
        t.add_row(_mode_name(r), r["role"], "—" if err is None else f"{err:.1%}", _fmt_complex(r["closed_loop"]),
                  *_hz_zeta(r["closed_loop"]))
    out.print(t)
    out.print("misfit: Eq. 4.51's realisation error of the mode's modal force")
    if table_5_2:
        c = _table("Beside Table 5.2 (closed loop)")
        for col in ("mode", "closed loop [1/s]", "Table 5.2*", "diff."):
            c.add_column(col, justify="left" if col == "mode" else "right", overflow="fold")
        for r in rows:
            ref, rd = r.get("dissertation"), r.get("relative_difference", {})
            c.add_row(_mode_name(r), _fmt_complex(r["closed_loop"]),
                      _fmt_complex(ref["closed_loop_corrected"]) if ref else "n/a",
                      f"{rd['closed_loop']:.2%}" if rd else "n/a")
        out.print(c)
        out.print("* Table 5.2 closed loop with the errata (2.4804 → 2.4084, 41.3070 → 41.3667).")
    o = _table("Observer (Eq. 4.60)")
    for col in ("mode", "observed", "observer [1/s]") + (("Table 5.2", "diff.") if table_5_2 else ()):
        o.add_column(col, justify="left" if col in ("mode", "observed") else "right", overflow="fold")
    for r in rows:
        ref, rd = r.get("dissertation"), r.get("relative_difference", {})
        cells = [_mode_name(r), "yes" if r.get("observed") else "no", _fmt_complex(r["observer"])]
        if table_5_2:
            cells += [_fmt_complex(ref["observer"]) if ref else "n/a", f"{rd['observer']:.2%}" if rd else "n/a"]
        o.add_row(*cells)
    out.print(o)
    g = _table("Modal gains (Eqs. 4.42–4.49)")
    for col in ("mode", "weight", "gain G_r", "closed loop"):
        g.add_column(col, overflow="fold")
    partners = []
    for row in summary["gains"]:
        gr = "; ".join(" ".join(f"{v:.5g}" for v in line) for line in row["gain"])
        g.add_row(row["mode"], f"{row['weight_name']} = {row['weight']:.6g}", f"[{gr}]", _fmt_complex(row["closed_loop"]))
        if row["partner"]:
            partners.append(f"{row['partner']} takes {row['mode']}'s control × {row['partner_ratio']:.4g} (Eq. 4.26b)")
    out.print(g)
    for line in partners:
        out.print(line)
    import numpy as np

    mu = np.array(summary["mu"]["matrix"])
    rows = [k for k in range(mu.shape[0]) if np.any(mu[k] != 0)]
    import textwrap

    out.print(textwrap.fill(f"G_C over modal coordinates {[c + 1 for c in summary['G_C']['columns']]} (from 1; "
                            "--json: from 0):", 80))
    out.print(np.array2string(np.array(summary["G_C"]["matrix"]), precision=5, max_line_width=80))
    out.print(textwrap.fill(f"μ ({summary['mu']['method']}), non-zero rows {[r + 1 for r in rows]} (from 1), sensors "
                            f"{', '.join(summary['mu']['sensors'])}:", 80))
    out.print(np.array2string(mu[rows], precision=4, max_line_width=80))
    out.print(f"displacement-row residual of Eq. 4.51: {summary['displacement_residual']:.3g}")
    err, spill = summary["realisation_error"], summary["spillover"]
    if err:
        worst = max(err, key=err.get)
        out.print(f"realisation of the modal design ({len(summary['actuators'])} actuators): "
                  f"largest error {worst} {err[worst]:.1%}")
        if spill:
            out.print(f"largest spillover into a residual mode: {max(spill, key=spill.get)} "
                      f"{max(spill.values()):.3g} of ‖G‖")
    margin = summary['combined_stability_margin']
    out.print("combined system (Eq. 4.60): " + (
        f"on the stability boundary (Re λ = {-margin:.1g} 1/s)" if abs(margin) < 1e-6
        else f"stability margin {margin:.3g} 1/s"))


@app.command()
@handles_errors
def tmd(
    config: ConfigArg,
    mass: Annotated[float | None, typer.Option("--mass", help="The damper's mass, kg (required).")] = None,
    height: Annotated[float | None, typer.Option("--height", help="Metres above the superstructure's base "
                                                                  "(default: its top).")] = None,
    mode: Annotated[str, typer.Option("--mode", help="The mode to tune it to (see `semisub modes`).")] = "elastic 1",
    optimise: Annotated[bool, typer.Option("--optimise", help="Then optimise its frequency and damping for the RMS "
                                                             "tower-base moment in the configured sea.",
                                           metavar="")] = False,
    set_: SetOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Den Hartog's tuned mass damper for one mode of the coupled model, as a configuration entry."""
    from dataclasses import replace

    if mass is None:
        _fail("--mass is required: the damper's mass in kg (e.g. --mass 20000)")

    cfg = _load(config, set_)
    from .tmd import optimise_damper, tune_damper

    try:
        o = optimise_damper(cfg, mass, height, mode) if optimise else None
    except ConfigError as exc:  # its sea is the evaluation's truth sea: say so
        raise ConfigError(f"--optimise uses the evaluation's truth sea: {exc}") from None
    t = o.tuning if o else tune_damper(cfg, mass, height, mode)
    z = cfg.superstructure.tower_length if height is None else height
    if json_:
        # frequencies in Hz, as the configuration's `frequency` key means
        data = {"mode": t.mode, "natural_frequency_hz": t.natural_frequency / TWO_PI, "modal_mass": t.modal_mass,
                "mass_ratio": t.mass_ratio, "frequency_hz": t.frequency / TWO_PI, "damping_ratio": t.damping_ratio,
                "stiffness": t.stiffness, "damping": t.damping, "mass": mass, "height": z}
        if o:
            data["optimum"] = {"frequency_hz": o.frequency / TWO_PI, "damping_ratio": o.damping_ratio,
                               "base_moment_rms": o.rms, "base_moment_rms_den_hartog": o.rms_den_hartog,
                               "base_moment_rms_without": o.rms_without, "evaluations": o.evaluations,
                               "at_bound": list(o.at_bound), "helps": bool(o.rms < o.rms_without)}
        _json(data)
        return
    out.print(f"{t.mode}: {t.natural_frequency / TWO_PI:.5g} Hz, modal mass {t.modal_mass:.4g} kg at {z:g} m; "
              f"μ = {t.mass_ratio:.4g}")
    out.print("(the undamped mode with the added mass at its own frequency, Den Hartog's premise; `semisub modes` "
              "gives |λ| of the damped model at the segment's Ω, a little apart)")
    out.print(f"Den Hartog: tuned to {t.frequency / TWO_PI:.5g} Hz, damping ratio {t.damping_ratio:.4g} "
              f"(k = {t.stiffness:.4g} N/m, c = {t.damping:.4g} N·s/m)")
    if o:
        out.print(f"RMS tower-base moment in the sea: {o.rms_without:.4g} N·m without, {o.rms_den_hartog:.4g} with "
                  f"Den Hartog's, {o.rms:.4g} at the optimum ({o.frequency / TWO_PI:.5g} Hz, ζ {o.damping_ratio:.4g}; "
                  f"{o.evaluations} evaluations)")
        if o.at_bound:
            out.print(f"the optimum's {' and '.join(o.at_bound)} lie on the search range's edge: in this sea the "
                      "damper helps most kept out of the way")
        if o.rms >= o.rms_without:  # said from the two numbers: no tuning of this mass helps here
            out.print(f"No damper of {mass:g} kg at {z:g} m lowers the RMS tower-base moment in this sea: the best "
                      f"tuning found gives {o.rms:.4g} N·m against {o.rms_without:.4g} N·m without "
                      f"({100 * (o.rms / o.rms_without - 1):+.1f} %), Den Hartog's {o.rms_den_hartog:.4g} N·m "
                      f"({100 * (o.rms_den_hartog / o.rms_without - 1):+.1f} %). The entry below is that tuning, "
                      "for reference, not a recommendation.")
            mode = t.mode + ", best found (it does not help in this sea)"
        else:
            out.print(f"The optimum lowers it {100 * (1 - o.rms / o.rms_without):.1f} % "
                      f"(Den Hartog's {100 * (1 - o.rms_den_hartog / o.rms_without):+.1f} %).")
            mode = t.mode + ", optimised"
        t = replace(t, frequency=o.frequency, damping_ratio=o.damping_ratio, stiffness=mass * o.frequency**2,
                    damping=2 * o.damping_ratio * mass * o.frequency, mode=mode)
    out.print("")
    out.print(t.toml(mass, z), end="")


@app.command()
@handles_errors
def run(
    config: ConfigArg,
    out_dir: Annotated[Path | None, typer.Option("--out", help="Output folder (default out/<the configuration's name>).")] = None,
    set_: SetOpt = None,
    no_figures: Annotated[bool, typer.Option("--no-figures", help="Skip figures/ (dataset, summary, report only).", metavar="")] = False,
) -> None:
    """Design, simulate 120 s uncontrolled and controlled, write results.nc, figures, report."""
    cfg = _load(config, set_)
    out_dir = out_dir or Path("out") / (Path(config).stem if config else "chapter5")
    check_output_folder(out_dir, "run")  # before any computation
    from .commands import STEPS, run_job
    beside = unsimulated_loads(cfg)
    if beside:
        err.print(f"semisub run: the loads beside the waves ({', '.join(beside)}) are not simulated by run (the "
                  "dissertation's first-order waves); semisub evaluate and semisub sweep put them on the truth plant",
                  highlight=False, markup=False)
    with _step_progress("semisub run", STEPS) as step:
        summary = run_job(cfg, out_dir, step, figures=not no_figures)
    claims = summary["run"]["claims"]
    figs = "" if no_figures else f"{out_dir}/figures/, "
    out.print(f"wrote {out_dir}/results.nc, {figs}{out_dir}/summary.json, {out_dir}/report.md")
    diss = claims.get("dissertation_case", False)  # the dissertation's numbers only beside its own case
    if not summary["design"]["gains"]:
        out.print("nothing is controlled: control.modes is empty (the controlled run is the uncontrolled one); "
                  "list the modes to control, see `semisub modes`")
    from .results.report import TRANSIENT_SHARE, last_half_mean

    mean = claims['mean_rms_reduction'] or 0.0
    half = last_half_mean(summary["run"])
    tail = (f" (over its last half {0.0 if abs(half) < 5e-4 else half:.1%}: the rest is the start's transient)"
            if half is not None and abs(mean - half) > TRANSIENT_SHARE else "")
    out.print(f"mean RMS reduction {0.0 if abs(mean) < 5e-4 else mean:.1%}" + (" (dissertation: about 50 %)" if diss else "")
              + tail
              + f"; mean velocity-estimate error {claims['mean_velocity_estimate_error']:.1%}"
              + (" (dissertation: around 10 %)" if diss else "") + f". Read {out_dir}/report.md.")


def unsimulated_loads(cfg) -> list[str]:
    """The configured loads beside the first-order waves that ``semisub run`` does not simulate (its
    run is the dissertation's waves alone; the wind's aerodynamic damping is in its model, its force
    is not)."""
    out = []
    if cfg.platform.static_load is not None and any(cfg.platform.static_load):
        out.append("platform.static_load")
    if cfg.wind.mean_speed > 0:
        out.append("[wind]'s thrust and turbulence")
    if cfg.current.speed > 0:
        out.append("[current]")
    return out


@app.command()
@handles_errors
def hydro(
    config: ConfigArg,
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("out/hydro"),
    set_: SetOpt = None,
    json_: JsonOpt = False,
) -> None:
    """BEM (Capytaine) coefficients of the platform (against the fitted curves of Section 5.1 for its hull)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    cfg = _load(config, set_)
    check_output_folder(out_dir, "hydro")  # before any computation
    from .commands import hydro_job
    hc = cfg.hydrodynamics
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=err, transient=True) as bar:
        task = bar.add_task("BEM frequencies", total=int(hc.bem_frequencies[2]))
        summary = hydro_job(cfg, out_dir, progress=lambda k, n: bar.update(task, completed=k, total=n))
        bar.update(task, completed=int(hc.bem_frequencies[2]))
    info, rows = summary["mesh"], summary["table"]
    if json_:
        _json(summary)
        return
    ours = info["table_5_1_hull"]
    t = _table(f"BEM{' against fitted' if ours else ' (the fitted curves are for the Table 5.1 hull)'}, "
                    f"{info['faces']} panels, volume {info['volume']:.0f} m³ ({'cache' if info['from_cache'] else 'solved'})")
    cols = ("coefficient", "ω [rad/s]", "BEM") + (("fitted", "BEM/fitted") if ours else ())
    for col in cols:
        t.add_column(col, justify="left" if col == "coefficient" else "right", overflow="fold")
    for r in rows:
        cells = [f"{r['coefficient']} [{r['unit']}]", f"{r['omega']:.4f}", "—" if r["bem"] is None else f"{r['bem']:.4g}"]
        if ours:
            cells += ["—" if r["fitted"] is None else f"{r['fitted']:.4g}", "—" if r["ratio"] is None else f"{r['ratio']:.3f}"]
        t.add_row(*cells)
    out.print(t)
    out.print(f"wrote {out_dir}/hydro.nc, {out_dir}/hydro.md, {out_dir}/summary.json, {out_dir}/figures/")


@app.command()
@handles_errors
def evaluate(
    config: ConfigArg,
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("out/evaluate"),
    strategies: Annotated[str | None, typer.Option(
        "--strategies", metavar="A,B",
        help="Strategies to run beside the uncontrolled reference (evaluation.strategies): any of "
             "single_segment, all_segments, whole_sea, lqg, h2; '' for the uncontrolled response alone.")] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", metavar="N",
        help="Worker processes for the strategies' curves, matches and drag (evaluation.workers, default 2; "
             "1: all in this process, on the machine's free cores).")] = None,
    set_: SetOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Every strategy (single-segment, all-segment and whole-sea IMSC, LQG, the H2 bound) on the truth plant."""
    chosen = [] if strategies is None else [f"evaluation.strategies={_strategy_list(strategies)}"]
    chosen += [] if workers is None else [f"evaluation.workers={workers}"]
    cfg = _load(config, list(set_ or []) + chosen)
    check_output_folder(out_dir, "evaluate")  # before any computation
    from contextlib import nullcontext

    from .evaluate import STAGES
    from .commands import evaluate_job
    # with worker processes every piece runs on one BLAS thread (semisub.workers); alone, on the free cores
    threads = _blas_threads("semisub evaluate") if cfg.evaluation.workers == 1 else nullcontext()
    with threads, _step_progress("semisub evaluate", STAGES, transient=True) as step:
        e = evaluate_job(cfg, out_dir, step)
    if json_:
        _json(e.metrics)
        return
    ds = e.statistics
    tower = "tower_base_moment_rms_reduction" in ds
    for s in ds.strategy.values:
        r = ds.sel(strategy=s)
        margin = float(r["stability_margin"])
        if margin <= 0:
            out.print(f"{s:>15}: margin {margin:.3g} 1/s: unstable on the truth plant, no steady state")
            continue
        out.print(f"{s:>15}: margin {margin:.3g} 1/s; RMS reduction "
                  + ", ".join(f"{q} {100 * float(v):.1f} %" for q, v in zip(ds.quantity.values, r["rms_reduction"].values))
                  + (f", tower-base moment {100 * float(r['tower_base_moment_rms_reduction']):.1f} %" if tower else ""))
    out.print(f"wrote {out_dir}/evaluation.nc, {out_dir}/figures/, {out_dir}/summary.json, {out_dir}/report.md")


@app.command()
@handles_errors
def sweep(
    config: ConfigArg,
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder (kept: a rerun resumes it).")] = Path("out/sweep"),
    scheduler: Annotated[str | None, typer.Option("--scheduler", metavar="ADDRESS",
                                                  help="A Dask distributed scheduler (tcp://host:8786).")] = None,
    workers: Annotated[int | None, typer.Option("--workers", min=1, max=256,
                                                help="Local worker processes (default sweep.workers).")] = None,
    set_: SetOpt = None,
    json_: JsonOpt = False,
) -> None:
    """A site's scatter diagram × strategies × seeds on the truth plant; resumable, on Dask if asked."""
    cfg = _load(config, set_)
    from .sweep import check_scheduler_address, plan

    if scheduler:
        check_scheduler_address(scheduler)
    check_output_folder(out_dir, "sweep")  # before any computation
    _, cases = plan(cfg)  # the scatter diagram and the time-domain states are checked here
    from .commands import sweep_job
    try:
        with _case_progress("semisub sweep", len(cases)) as tick:
            summary = sweep_job(cfg, out_dir, scheduler=scheduler, workers=workers, progress=tick)
    except KeyboardInterrupt:
        saved = len(list((out_dir / "cases").glob("*.json")))
        err.print(f"semisub: interrupted; {saved} finished cases are kept in {out_dir}/cases: run the same "
                  "command again to resume")
        raise typer.Exit(130) from None
    if json_:
        _json(summary)
        return
    for s, rec in summary["site"].items():
        if s != "uncontrolled" and rec["unstable_sea_states"]:
            out.print(f"{s:>8}: unstable on the truth plant in {rec['unstable_sea_states']} sea state(s), so it has no "
                      "site statistics (see stability_margin in sweep.nc)")
        elif s != "uncontrolled":
            red = rec["rms_reduction"]
            cells = [f"{q} {100 * v:.1f} %" if math.isfinite(v) else f"{q} —"  # — : no such quantity there
                     for q, v in red.items() if not q.startswith(("force_", "actuator_"))]
            out.print(f"{s:>8}: site RMS reduction " + ", ".join(cells)
                      + f"; tower-base DEL {100 * rec['tower_base_del_reduction']:.1f} %")
    distinct = summary["computed"] + summary["reused"]
    out.print(f"{summary['cases']} cases" + (f" ({distinct} distinct: outside the time-domain states the seeds share "
                                             "the exact frequency domain)" if distinct < summary["cases"] else "")
              + f": {summary['computed']} computed, {summary['reused']} reused; wrote {out_dir}/sweep.nc, "
              f"{out_dir}/figures/, {out_dir}/summary.json, {out_dir}/report.md")


def _remaining(start: float, first: int, done: int, n: int) -> str:
    """The time left at the rate of the cases computed so far (``""`` before the first one)."""
    import time

    computed = done - first
    if computed <= 0 or done >= n:
        return ""
    left = (time.perf_counter() - start) / computed * (n - done)
    return f"about {left / 60:.0f} min left" if left >= 90 else f"about {left:.0f} s left"


@contextmanager
def _case_progress(title: str, total: int):
    """A progress bar over cases with the time left at the rate so far; when stderr is not a terminal,
    one line when computing starts, one after the first computed case (the estimate) and one per tenth."""
    import time

    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    clock = {"start": time.perf_counter(), "first": None}

    def remaining(done: int, n: int, reused: int) -> str:
        if clock["first"] is None:  # the first call: the reused cases are not part of the rate
            clock["first"], clock["start"] = done, time.perf_counter()
        return _remaining(clock["start"], clock["first"], done, n)

    if not err.is_terminal:
        shown = {"last": -1}

        def plain(done: int, n: int, reused: int) -> None:
            _check_interrupted()
            eta = remaining(done, n, reused)
            if shown["last"] < 0:  # before the first case: what is about to be computed
                if done < n:
                    err.print(f"{title}: {n - done} distinct cases to compute ({reused} reused; the seeds share "
                              "the frequency domain outside the time-domain states)", highlight=False)
                shown["last"] = done
                return
            step = max(1, n // 10)
            first_computed = done == clock["first"] + 1
            if first_computed or done // step != shown["last"] // step or done == n:
                if done != shown["last"]:
                    err.print(f"{title}: {done}/{n} cases ({reused} reused)" + (f", {eta}" if eta else ""),
                              highlight=False)
                shown["last"] = done

        yield plain
        return
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  TextColumn("{task.fields[eta]}"), console=err, transient=True) as bar:
        task = bar.add_task(title, total=total, eta="")

        def tick(done: int, n: int, reused: int) -> None:
            _check_interrupted()
            bar.update(task, completed=done, description=f"{title} ({reused} reused)",
                       eta=remaining(done, n, reused))

        yield tick


@app.command()
@handles_errors
def export(
    config: ConfigArg,
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("out/export"),
    fmt: Annotated[str, typer.Option("--format", help="netcdf, mat or json.")] = "netcdf",
    radiation: Annotated[bool, typer.Option("--radiation/--no-radiation", metavar="",
                                            help="Also the truth plant's radiation memory (BEMIO layout).")] = True,
    set_: SetOpt = None,
) -> None:
    """The plant (continuous and ZOH), the controller as one discrete LTI and the gains, named."""
    from .errors import ConfigError

    cfg = _load(config, set_)
    from .results.export_io import FORMATS

    if fmt not in FORMATS:
        raise ConfigError(f"--format = {fmt!r} is not allowed: use {', '.join(FORMATS)}")
    check_output_folder(out_dir, "export")
    from .commands import export_job
    with _step_progress("semisub export", ("design", "truth plant", "writing"), transient=True) as step:
        e, path = export_job(cfg, out_dir, fmt, radiation, step)
    truth = e.radiation
    out.print(f"wrote {path}: plant ({e.plant.a.shape[0]} states), controller "
              f"({e.controller.a.shape[0]} states, T = {e.time_step} s), gains"
              + (", radiation memory" if truth is not None else ""))


@app.command("import-openfast")
@handles_errors
def import_openfast(
    deck: Annotated[Path, typer.Argument(help="The deck's OpenFAST main input file (.fst).", show_default=False)],
    out_file: Annotated[Path, typer.Option("--out", help="The semisub configuration to write (.toml).")],
    force: Annotated[bool, typer.Option("--force", help="Replace an existing file.")] = False,
) -> None:
    """A semisub configuration from an OpenFAST v5 or v4 deck: ElastoDyn, HydroDyn (WAMIT), SeaState and
    MoorDyn (linearised by MoorPy); each value's source in a comment, what is not modelled on stderr."""
    from .errors import ConfigError

    if out_file.suffix != ".toml":
        raise ConfigError(f"--out {str(out_file)!r} is not allowed: the configuration is a .toml file")
    if out_file.exists() and not force:
        raise ConfigError(f"--out {str(out_file)!r} exists: give --force to replace it")
    try:
        from .openfast import write_config
    except ImportError as exc:
        raise ConfigError(f"import-openfast needs openfast-io and MoorPy ({exc.name} is missing): "
                          "pip install 'semisub[openfast]'") from None
    imp = write_config(deck, out_file)
    if imp.left_out:
        err.print(f"semisub import-openfast: not imported ({len(imp.left_out)}; listed at the top of the file):",
                  highlight=False)
        for line in imp.left_out:
            err.print(f"  - {line}", highlight=False, markup=False)
    for line in imp.notes:
        err.print(f"semisub import-openfast: {line}", highlight=False, markup=False)
    out.print(f"wrote {out_file}")


def _configure_process() -> None:
    """What only the command line may decide: a non-interactive Matplotlib backend, and library
    log records on stderr (semisub's from INFO, the progress of long steps such as a cold BEM
    solve; Capytaine's errors only), so that stdout carries only the requested output."""

    if "matplotlib" in sys.modules:
        sys.modules["matplotlib"].use("Agg")
    else:  # the same, without the 0.4 s import for a command that draws nothing or is refused
        os.environ["MPLBACKEND"] = "Agg"
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(name)s: %(levelname)s: %(message)s"))
    for name in ("capytaine", "semisub"):
        lg = logging.getLogger(name)
        lg.handlers = [handler]
        lg.setLevel(logging.INFO if name == "semisub" else logging.ERROR)  # semisub's INFO: progress of long steps
        lg.propagate = False
    # Capytaine installs a Rich handler on the *root* logger at import (it writes to stdout) unless
    # the root already has one: give it ours first, so every library's records go to stderr.
    logging.root.handlers = [handler]
    logging.root.setLevel(logging.WARNING)


_INTERRUPTED = {"signal": False}


def _terminate(signum, _frame) -> None:
    """SIGTERM is handled like Ctrl-C: staging is dropped, the old output kept.

    A signal that arrives while Python runs a finaliser (a weakref callback, ``__del__``) has its
    exception swallowed there ("Exception ignored in …"); the flag makes the next stage boundary
    (:func:`_check_interrupted`) raise it again.
    """
    _INTERRUPTED["signal"] = True
    raise KeyboardInterrupt


def _check_interrupted() -> None:
    """Raise the interruption a finaliser swallowed (see :func:`_terminate`)."""
    if _INTERRUPTED["signal"]:
        raise KeyboardInterrupt


def main() -> None:
    """Console entry point."""
    import signal

    _configure_process()
    signal.signal(signal.SIGTERM, _terminate)
    default_hook = sys.unraisablehook

    def quiet_interrupts(unraisable) -> None:
        # an interrupt swallowed in a finaliser is re-raised at the next stage (_check_interrupted)
        if not isinstance(unraisable.exc_value, KeyboardInterrupt):
            default_hook(unraisable)

    sys.unraisablehook = quiet_interrupts
    app()


if __name__ == "__main__":
    main()
