"""The dependency rule of ``docs/theory.md`` (and the README's promise of no import-time side
effects), checked on the source itself."""

from __future__ import annotations

import ast
import importlib
import logging
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "semisub"

# Lower number = lower layer.  A module may import only from its own layer or below.
LAYERS: dict[str, int] = {
    "errors": 0, "conventions": 0, "fileio": 0, "reference": 0, "_version": 0, "matrices": 0,
    "sea": 1, "hydro": 1, "structure": 1,
    "dynamics": 2,
    "modal": 3,
    "control": 4, "observer": 4, "requests": 4,
    "simulate": 5, "truth": 5,
    # the orchestration, in its own order: the settings and the configuration; the stages built
    # from it; the plant built once; the single-segment design and run; the truth-plant experiment;
    # the campaigns over it
    "settings": 6.0, "config": 6.1,
    "pipeline": 6.2, "loads": 6.2,
    "plant": 6.3, "scenario": 6.3,
    "design": 6.4, "run": 6.5, "strategies": 6.5, "export": 6.5, "openfast": 6.5, "deck_keys": 6.4,
    "turbine": 1,
    "experiment": 6.6, "workers": 6.65,  # the worker processes holding an experiment each
    "evaluate": 6.7, "sweep": 6.7, "tmd": 6.7,
    "results": 7,
    "commands": 7.5,  # the commands behind the CLI: a configuration in, a whole output folder out
    "cli": 8, "__init__": 8,
}
NUMERICS_TOP = 5  # sea … simulate, truth: no configuration, no pydantic


def _top(module: str) -> str:
    return module.split(".")[0]


def _imports(path: Path, rel: Path | None = None) -> list[str]:
    """semisub modules (relative to the package) and third-party roots imported by a file."""
    rel = (rel if rel is not None else path.relative_to(SRC)).with_suffix("")
    package = list(rel.parts[:-1]) if rel.name != "__init__" else list(rel.parts[:-1])
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)] if node.level > 1 else package
                mod = ".".join(base + ([node.module] if node.module else []))
                if not mod:  # "from . import x"
                    out.extend(a.name for a in node.names)
                else:
                    out.append(mod)
            elif node.module and node.module.startswith("semisub"):
                out.append(node.module.removeprefix("semisub").lstrip(".") or "__init__")
            elif node.module:
                out.append("ext:" + node.module.split(".")[0])
        elif isinstance(node, ast.Import):
            out.extend("ext:" + a.name.split(".")[0] for a in node.names)
    return out


def _modules():
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).with_suffix("")
        yield path, _top(".".join(rel.parts)) if rel.parts[0] != "__init__" else "__init__"


def test_every_module_has_a_layer():
    missing = {top for _, top in _modules()} - set(LAYERS)
    assert not missing, f"add these modules to LAYERS: {sorted(missing)}"


def test_imports_point_down_only():
    bad = []
    for path, top in _modules():
        for imp in _imports(path):
            if imp.startswith("ext:"):
                continue
            target = _top(imp) or "__init__"
            if target in LAYERS and LAYERS[target] > LAYERS[top]:
                bad.append(f"{path.relative_to(SRC)} imports {imp} (layer {LAYERS[target]} > {LAYERS[top]})")
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_the_rule_catches_an_upward_import_inside_the_orchestration(tmp_path):
    """The orchestration is ordered too: the stages (pipeline) never import the plant built from
    them, the plant never the experiment, the experiment never the campaigns (evaluate, sweep)."""
    for module, target in (("pipeline", "plant"), ("plant", "experiment"), ("experiment", "evaluate"),
                           ("design", "experiment"), ("config", "pipeline")):
        fake = tmp_path / f"{module}.py"
        fake.write_text(f"from .{target} import X\n")
        (imp,) = _imports(fake, rel=Path(f"{module}.py"))
        assert LAYERS[_top(imp)] > LAYERS[module], (module, target)


def test_no_private_name_is_imported_from_another_module():
    """A name with a leading underscore is its module's own: another module that needs it needs it
    public (named and documented), not reached into."""
    bad = []
    for path, _ in _modules():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("semisub")):
                bad += [f"{path.relative_to(SRC)}:{node.lineno} imports {a.name}" for a in node.names
                        if a.name.startswith("_") and a.name != "__version__"]
    assert not bad, "\n".join(bad)


def test_no_module_keeps_mutable_state():
    """No module-level empty list, dict or set (the notes of an import, the sea states already said,
    a worker's experiments): state belongs to the value a function returns, or to an object.  Two
    are the process's by nature: the output folders' locks it holds (OS file locks last as long as
    the process), and a memo of pure results keyed by all their inputs (the BEM solves)."""
    process = {("fileio.py", "_LOCKS"), ("pipeline.py", "_BEM_MEMO")}
    bad = []
    for path, _ in _modules():
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            value = node.value if isinstance(node, (ast.Assign, ast.AnnAssign)) else None
            empty = (isinstance(value, (ast.List, ast.Dict, ast.Set)) and not getattr(value, "elts", None)
                     and not getattr(value, "keys", None)) or (
                isinstance(value, ast.Call) and isinstance(value.func, ast.Name)
                and value.func.id in ("set", "list", "dict") and not value.args)
            target = (node.targets[0] if isinstance(node, ast.Assign) else getattr(node, "target", None))
            if empty and (str(path.relative_to(SRC)), getattr(target, "id", "")) not in process:
                bad.append(f"{path.relative_to(SRC)}:{node.lineno}")
    assert not bad, "module-level mutable containers:\n" + "\n".join(bad)


def test_the_strategies_have_one_list_of_names():
    """The registry, the configuration's allowed ``sweep.strategies``, the sweep's and evaluate's
    lists all come from :data:`semisub.conventions.STRATEGIES`."""
    from typing import get_args

    from semisub.config import SweepConfig
    from semisub.conventions import STRATEGIES as NAMES
    from semisub.experiment import EVALUATED
    from semisub.experiment import STRATEGIES
    from semisub.sweep import STRATEGIES as SWEPT

    assert list(STRATEGIES) == list(NAMES) == list(SWEPT)
    assert {s.meaning for s in STRATEGIES.values()} == set(NAMES.values())
    (literal,) = get_args(SweepConfig.model_fields["strategies"].annotation)[:1]
    assert set(get_args(literal)) == set(NAMES) - {"uncontrolled"}
    assert set(EVALUATED) < set(NAMES) and EVALUATED[0] == "uncontrolled"
    assert "whole_sea_fixed" not in EVALUATED and "without_dampers" not in EVALUATED


def test_numerics_import_neither_the_configuration_nor_pydantic():
    bad = []
    for path, top in _modules():
        if LAYERS[top] > NUMERICS_TOP:
            continue
        for imp in _imports(path):
            if imp in ("ext:pydantic", "ext:typer", "ext:rich") or _top(imp) in ("config", "settings"):
                bad.append(f"{path.relative_to(SRC)} imports {imp}")
    assert not bad, "\n".join(bad)


def test_the_rule_itself_catches_an_upward_import(tmp_path):
    # The checker must resolve relative imports the way Python does.
    fake = tmp_path / "x.py"
    fake.write_text("from ..config import Config\nfrom . import riccati\nfrom .imsc import X\n"
                    "from semisub.design import design_segment\nimport pydantic\n")
    got = _imports(fake, rel=Path("control/x.py"))
    assert got == ["config", "control", "control.imsc", "design", "ext:pydantic"], got
    assert LAYERS[_top(got[0])] > LAYERS["control"] and LAYERS[_top(got[3])] > LAYERS["control"]


def test_importing_semisub_changes_no_global_state():
    # A fresh interpreter with a non-default backend: importing every submodule leaves it, and
    # Capytaine's logger, as they were.
    names = [m.name for m in pkgutil.walk_packages([str(SRC)], prefix="semisub.")]
    code = (
        "import logging, matplotlib\n"
        "try:\n"
        "    import capytaine  # its own import installs a root handler: not ours to judge\n"
        "except ImportError:\n"
        "    pass\n"
        "matplotlib.use('svg')\n"
        "lg = logging.getLogger('capytaine'); lg.setLevel(logging.DEBUG); n = len(lg.handlers)\n"
        "root = len(logging.getLogger().handlers)\n"
        "import importlib\n"
        f"for m in {names!r}:\n"
        "    try:\n"
        "        importlib.import_module(m)\n"
        "    except ImportError as exc:\n"
        "        if 'capytaine' not in str(exc): raise\n"
        "import semisub.hydro.bem as b\n"
        "try:\n"
        "    b._capytaine()\n"
        "except Exception:\n"
        "    pass\n"
        "assert matplotlib.get_backend() == 'svg', matplotlib.get_backend()\n"
        "assert lg.level == logging.DEBUG and len(lg.handlers) == n, (lg.level, lg.handlers)\n"
        "assert len(logging.getLogger().handlers) == root\n"
        "print('ok')\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr


def test_a_refused_configuration_never_loads_the_numerics(tmp_path):
    """The CLI and the configuration import no scipy, xarray, matplotlib, Capytaine or Dask, and every
    command refused by its configuration returns before it imports them (a refused `evaluate` took
    3.6 s of imports before its check; the configuration 0.84 s while it imported the design)."""
    heavy = ("scipy", "xarray", "matplotlib", "capytaine", "dask")
    commands = {"modes": [], "spectrum": [], "beam": [], "design": [], "run": ["--out", "o"],
                "hydro": ["--out", "o"], "evaluate": ["--out", "o"], "sweep": ["--out", "o"],
                "export": ["--out", "o"], "tmd": ["--mass", "10"]}
    probe = (
        "import sys\n"
        f"heavy = set({heavy!r})\n"
        "import semisub.cli, semisub.config\n"
        "print(sorted({m.split('.')[0] for m in sys.modules} & heavy))\n"
        "try:\n"
        "    semisub.cli.main()\n"
        "except SystemExit as e:\n"
        "    print(e.code, sorted({m.split('.')[0] for m in sys.modules} & heavy))\n"
    )
    example = SRC.parents[1] / "examples" / "chapter5.toml"
    procs = {c: subprocess.Popen([sys.executable, "-c", probe, c, str(example), *extra, "--set", "evaluation.filter_order=0"],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
             for c, extra in commands.items()}
    for c, p in procs.items():
        out, err = p.communicate(timeout=120)
        assert out.splitlines() == ["[]", "2 []"], (c, out, err)
        assert "filter_order" in err.strip().splitlines()[-1], (c, err)
    assert not (tmp_path / "o").exists()


def test_plot_functions_draw_into_a_given_axes_and_return_its_figure(example_model):
    from matplotlib.figure import Figure

    from semisub.results.plots import plot_partition, plot_time_history

    fig = Figure()
    ax = fig.subplots()
    m = example_model
    assert plot_partition(m.spectrum, m.partition, highlight=2, ax=ax) is fig
    assert len(ax.lines) >= 1 + m.partition.segments
    t = [0.0, 1.0, 2.0]
    fig2 = plot_time_history(t, [0, 1, 0], [0, 0.5, 0], "title", "y [m]")
    assert isinstance(fig2, Figure) and fig2 is not fig
    assert [line.get_label() for line in fig2.axes[0].lines] == ["uncontrolled", "controlled"]


def test_public_namespace_reaches_design_and_simulation():
    import semisub

    for name in ("load_config", "segment_model", "design_segment", "simulate_segment", "evaluate",
                 "run_job", "SegmentDesign", "SimulationResult", "Evaluation", "__version__"):
        assert name in semisub.__all__ and hasattr(semisub, name), name
    assert logging.getLogger("semisub").handlers and isinstance(
        logging.getLogger("semisub").handlers[0], logging.NullHandler)
    importlib.reload(semisub)  # idempotent


def test_numerics_name_their_parameters_and_the_orchestration_names_the_key():
    from semisub.errors import SeaStateError, SimulationError, keyed
    from semisub.sea import bretschneider
    from semisub.simulate import check_sampling

    with pytest.raises(SeaStateError, match=r"^significant_wave_height = -1"):
        bretschneider(-1.0)
    with pytest.raises(SimulationError, match=r"^simulation\.time_step = 0\.5 s is not allowed: the Nyquist"):
        with keyed(time_step="simulation.time_step"):
            check_sampling([10j], 0.5)
    # A parameter the mapping does not know passes through unchanged.
    with pytest.raises(SimulationError, match=r"^time_step = 0\.5"):
        with keyed(other="x.y"):
            check_sampling([10j], 0.5)


def test_ranges_of_the_evaluation_section_are_checked_at_load():
    from semisub import load_config
    from semisub.errors import ConfigError

    with pytest.raises(ConfigError, match=r"evaluation\.filter_order = 9 is not allowed"):
        load_config(None, ["evaluation.filter_order=9"])


def _documented():
    """Every public function, class and method of semisub whose docstring has a Parameters section."""
    import inspect

    for m in pkgutil.walk_packages([str(SRC)], prefix="semisub."):
        try:
            mod = importlib.import_module(m.name)
        except ImportError:  # an optional dependency (Capytaine, Dask) missing
            continue
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            members = [obj] + ([v for k, v in vars(obj).items() if not k.startswith("_") and inspect.isfunction(v)]
                               if inspect.isclass(obj) else [])
            for o in members:
                if (inspect.isfunction(o) or inspect.isclass(o)) and "Parameters\n----------" in (inspect.getdoc(o) or ""):
                    yield f"{mod.__name__}.{o.__qualname__}", o


def test_numpydoc_reads_every_parameter_section_as_written():
    """Issue 39: most parameter sections were written ``name : type  description`` on one line, or
    several parameters on one line, which numpydoc and Sphinx read as one parameter with a long type.
    numpydoc's own validation finds every parameter of the signature documented and none that is
    not one (PR01, PR02), and no type line holding a description or a second parameter."""
    import inspect

    from numpydoc.docscrape import NumpyDocString
    from numpydoc.validate import validate

    checked, bad = 0, []
    for full, obj in _documented():
        checked += 1
        bad += [f"{full}: {code} {msg}" for code, msg in validate(full)["errors"] if code in ("PR01", "PR02")]
        doc = NumpyDocString(inspect.getdoc(obj))
        bad += [f"{full}: {p.name!r} has the type line {p.type!r}" for p in doc["Parameters"] + doc["Returns"]
                if "  " in p.type or ";" in p.type or ";" in p.name]
    assert checked > 80, checked  # the walk found the package's documented functions
    assert not bad, "\n".join(bad[:20])


def test_the_entry_points_document_every_parameter():
    """The library's own entry points (``semisub.__all__``'s functions) have a Parameters section
    naming every argument."""
    import inspect

    import semisub
    from numpydoc.validate import validate

    bad = []
    for name in semisub.__all__:
        obj = getattr(semisub, name)
        if inspect.isfunction(obj) and inspect.signature(obj).parameters:
            bad += [f"{name}: {msg}" for code, msg in validate(f"{obj.__module__}.{obj.__qualname__}")["errors"]
                    if code in ("PR01", "PR02")]
    assert not bad, "\n".join(bad)


def test_the_experiment_package_imports_down_its_own_order():
    """semisub.experiment is the records of a loop, the truth plant, then the sea state and its
    statistics, then the experiment built once, then the strategies' registry: each module imports
    only the ones before it."""
    order = ["records", "truth", "sea_state", "core", "registry"]
    bad = []
    for k, name in enumerate(order):
        path = SRC / "experiment" / f"{name}.py"
        for imp in _imports(path):
            parts = imp.split(".")
            if parts[0] == "experiment" and len(parts) > 1 and parts[1] in order and order.index(parts[1]) >= k:
                if parts[1] != name:
                    bad.append(f"experiment/{name}.py imports {imp}")
    assert not bad, "\n".join(bad)
    assert sorted(p.stem for p in (SRC / "experiment").glob("*.py")) == sorted(order + ["__init__"])
