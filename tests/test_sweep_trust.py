"""A resumed sweep reuses only what it can trust (issue 22): case keys over the resolved inputs and
the data files' contents, case files with their own checksum, strict JSON, seed-independent cases
computed once.  Each case here was silently wrong or a traceback before.

No solve: the plan (keys) and the case-file reader are checked directly; the end-to-end reuse of
a changed case file is in ``test_sweep.py``.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from semisub.config import load_config
from semisub.fileio import write_json_atomic
from semisub.sweep import NOT_INPUTS, Case, case_record, load_finished, plan

from ._damage import damage as _damage

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "examples" / "site.toml"
SMALL = ["sweep.hs=[1.5, 3.0]", "sweep.tp=[9.0, 12.0]", "sweep.probability=[[0.3, 0.1], [0.4, 0.2]]",
         'sweep.strategies=["whole_sea"]', "sweep.time_domain=[[3.0, 9.0]]"]


def _keys(*extra):
    _, cases = plan(load_config(SITE, SMALL + list(extra)))
    return {(c.hs, c.tp, c.strategy, c.seed): c.key for c in cases}


def _hydro_file(tmp_path, scale=1.0):
    from semisub.hydro import FittedHydrodynamics, TabulatedHydrodynamics
    from semisub.hydro.tabulated_io import write_hydrodynamics

    f = FittedHydrodynamics()
    grid = np.linspace(0.2, 0.8, 5)
    tab = TabulatedHydrodynamics(grid, scale * np.array([f.added_mass(w) for w in grid]),
                                 np.array([f.radiation_damping(w) for w in grid]),
                                 np.array([f.excitation(w) for w in grid]), f.hydrostatic_stiffness)
    return write_hydrodynamics(tab, tmp_path / "hydro.nc")


def test_changed_contents_of_the_hydrodynamics_file_change_every_key(tmp_path):
    path = _hydro_file(tmp_path)
    args = ["hydrodynamics.source=file", f'hydrodynamics.file="{path}"']
    before = _keys(*args)
    _hydro_file(tmp_path, scale=1.01)  # same path, other data
    after = _keys(*args)
    assert set(before) == set(after) and not set(before.values()) & set(after.values())


def test_provenance_names_every_data_file_with_its_sha256(tmp_path):
    """The digests written into results.nc, evaluation.nc, sweep.nc and the export, against hashlib
    on the files' bytes; a WAMIT set is its three files."""
    import hashlib

    from semisub.pipeline import provenance_attrs

    path = _hydro_file(tmp_path)
    cfg = load_config(SITE, ["hydrodynamics.source=file", f'hydrodynamics.file="{path}"'])
    assert json.loads(provenance_attrs(cfg)["data_files_sha256"]) == {
        str(path): hashlib.sha256(path.read_bytes()).hexdigest()}
    for ext in (".1", ".3", ".hst"):
        (tmp_path / f"plat{ext}").write_text(f"{ext}\n")
    cfg = load_config(SITE, ["hydrodynamics.source=wamit", f'hydrodynamics.file="{tmp_path / "plat"}"'])
    got = json.loads(provenance_attrs(cfg)["data_files_sha256"])
    assert got == {str(tmp_path / f"plat{e}"): hashlib.sha256(f"{e}\n".encode()).hexdigest()
                   for e in (".1", ".3", ".hst")}


def test_sea_frequency_range_and_any_new_key_are_inputs():
    base = _keys()
    assert _keys("sea.frequency_range=[0.2, 1.5]") != base  # was missing from the key
    assert _keys("sea.partition=\"equal_frequency\"", "sea.frequency_range=[0.2, 1.5]") != base
    assert _keys("scenario.unmodelled_fraction=0.2") != base  # a section no hand-kept list named


def test_where_and_how_keys_are_not_inputs(tmp_path):
    base = _keys()
    assert _keys(f'hydrodynamics.bem_cache_dir="{tmp_path}"', "sweep.workers=1", "sweep.scheduler_timeout=3") == base
    assert set(NOT_INPUTS["sweep"]) >= {"workers", "scheduler_timeout"}


def test_the_uncontrolled_cases_do_not_depend_on_the_controller():
    a, b = _keys(), _keys("evaluation.whole_sea_effort=0.2")
    for k in a:
        assert (a[k] == b[k]) == (k[2] == "uncontrolled")


def test_seeds_share_the_seed_independent_cases():
    """40 seeds without time-domain states: one computation per sea state and strategy (was 80)."""
    seeds = "sweep.seeds=[" + ", ".join(str(s) for s in range(1, 41)) + "]"
    _, cases = plan(load_config(SITE, SMALL[:-1] + ["sweep.time_domain=[]", seeds]))
    assert len(cases) == 4 * 2 * 40 and len({c.key for c in cases}) == 4 * 2
    _, cases = plan(load_config(SITE, SMALL + [seeds]))  # the time-domain state keeps its seeds
    assert len({c.key for c in cases}) == 3 * 2 + 2 * 40


def _finished(tmp_path):
    cfg = load_config(SITE, SMALL)
    _, cases = plan(cfg)
    c = cases[1]
    assert not c.time_domain or c.strategy
    result = {"stability_margin": 0.01, "rms": {"pitch": 0.0041}, "expected_maximum": {"pitch": 0.02},
              "tower_base_del": 1.0e5, "noise_rms": [1e-4], "loads": None, "design_seconds": 0.0,
              "frequency_domain_seconds": 0.1}
    if c.time_domain:
        result["time_domain"] = {"duration": 100.0, "rms": {"pitch": 0.004}, "tower_base_del_rainflow": 1e5, "seconds": 1.0}
    path = tmp_path / "cases" / f"{c.key}.json"
    write_json_atomic(path, case_record(c, result))
    return cases, c, path


def test_a_case_file_passes_its_own_checksum(tmp_path):
    cases, c, _ = _finished(tmp_path)
    assert load_finished(tmp_path, cases)[c.key]["rms"]["pitch"] == 0.0041


@pytest.mark.parametrize("damage", [
    lambda t: t.replace("0.0041", "0.0159"),  # a hand-edited number was used
    lambda t: "null",
    lambda t: "{}",
    lambda t: json.dumps({k: v for k, v in json.loads(t).items() if k != "result"}),
    lambda t: t.replace('"stability_margin"', '"margin"'),
    lambda t: t.replace("0.0041", "NaN"),
    lambda t: t[: len(t) // 2],
    lambda t: "[1, 2]",
])
def test_a_damaged_case_file_is_recomputed_with_one_warning(tmp_path, damage, caplog):
    cases, c, path = _finished(tmp_path)
    path.write_text(damage(path.read_text()))
    with caplog.at_level(logging.WARNING):
        done = load_finished(tmp_path, cases)
    assert c.key not in done
    assert len(caplog.records) == 1 and "recomputed" in caplog.text and path.name in caplog.text


def test_a_case_file_of_the_names_before_issue_39_is_recomputed(tmp_path, caplog):
    """A case file written by a semisub before the renames (``del_dirlik`` for ``tower_base_del``),
    with its own valid checksum, is not half-read: it is recomputed, the warning saying what it lacks."""
    cases, c, path = _finished(tmp_path)
    rec = json.loads(path.read_text())
    old = {("del_dirlik" if k == "tower_base_del" else k): v for k, v in rec["result"].items()}
    write_json_atomic(path, case_record(c, old))
    with caplog.at_level(logging.WARNING):
        done = load_finished(tmp_path, cases)
    assert c.key not in done and "lacks 'tower_base_del'" in caplog.text


def test_strict_json_writes_nan_as_null(tmp_path):
    path = write_json_atomic(tmp_path / "s.json", {"a": float("nan"), "b": [1.0, float("inf")], "c": np.float64(2)})

    def refuse(name):
        raise ValueError(name)
    assert json.loads(path.read_text(), parse_constant=refuse) == {"a": None, "b": [1.0, None], "c": 2.0}


def test_case_record_of_another_case_is_not_reused(tmp_path):
    cases, c, path = _finished(tmp_path)
    key = next(x.key for x in cases if x.key != c.key)
    other = Case(**{**c.__dict__, "key": key})
    (tmp_path / "cases" / f"{key}.json").write_text(path.read_text())  # a copy under another name
    assert key not in load_finished(tmp_path, [other])


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_fuzz_case_file_damage_is_recomputed_or_reads_the_same(tmp_path_factory, data):
    """Random structural damage of a case file (truncate, delete, duplicate or swap a line, insert
    bytes, break the first line): it is reused only if its result is exactly the one written."""
    folder = tmp_path_factory.mktemp("case")
    cases, c, path = _finished(folder)
    written = json.loads(path.read_text())["result"]
    path.write_bytes(_damage(data.draw, path.read_text(), digits=True).encode("utf-8", "surrogateescape"))
    done = load_finished(folder, cases)
    assert c.key not in done or done[c.key] == written


_PARENT = """
import os, sys, time
from semisub.workers import worker_pool
if __name__ == "__main__":
    pool = worker_pool(2)
    pids = set(pool.submit(os.getpid).result() for _ in range(8))
    futures = [pool.submit(time.sleep, 600) for _ in range(2)]  # both workers busy for ten minutes
    print(" ".join(map(str, sorted(pids))), flush=True)
    time.sleep(600)
"""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"  # a zombie has ended
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="Linux parent-death signal")
def test_a_sweep_killed_with_sigkill_leaves_no_worker_behind(tmp_path):
    """``kill -9`` of the process that owns the sweep's workers: no chance to clean up, yet every
    worker ends (they were orphans computing on for hours before)."""
    import os
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "parent.py"
    script.write_text(_PARENT, encoding="utf-8")
    parent = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    try:
        pids = [int(p) for p in parent.stdout.readline().split()]
        assert pids and all(_alive(p) for p in pids)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=30)
        deadline = time.monotonic() + 30
        while any(_alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(p) for p in pids), f"workers {pids} outlived their killed parent"
    finally:
        parent.kill()
        for p in pids if "pids" in locals() else []:
            try:
                os.kill(p, signal.SIGKILL)
            except ProcessLookupError:
                pass


def test_every_strategy_of_the_registry_can_be_swept():
    """Issue 23: the sweep offered three strategies and `evaluate` six; both use one registry now."""
    from semisub.experiment import STRATEGIES

    names = [s for s in STRATEGIES if s != "uncontrolled"]  # the plant without its dampers needs a damper
    damper = "superstructure.mass_dampers=[{mass = 20.0, frequency = 0.37, damping_ratio = 0.08}]"
    _, cases = plan(load_config(SITE, SMALL[:3] + [f"sweep.strategies={json.dumps(names)}", "sweep.time_domain=[]",
                                                   damper]))
    assert {c.strategy for c in cases} == set(STRATEGIES)
    with pytest.raises(Exception, match="sweep.strategies"):
        load_config(SITE, ['sweep.strategies=["bogus"]'])


def test_a_time_domain_case_of_a_loaded_sea_without_its_loads_record_is_recomputed(tmp_path, caplog):
    """A case file from before the loads entered the sweep's time-domain record (a loaded sea whose
    record is the waves' alone) is not reused: its DEL check would be the waves' alone."""
    cfg = load_config(SITE, SMALL)
    _, cases = plan(cfg)
    c = next(x for x in cases if x.time_domain)
    loads = {"names": ["wind"], "rms": {"pitch": 1e-3}, "mean": {"pitch": 0.0}, "rms_with_waves": {"pitch": 4e-3},
             "tower_base_del": 2e5}
    result = {"stability_margin": 0.01, "rms": {"pitch": 0.0041}, "expected_maximum": {"pitch": 0.02},
              "tower_base_del": 1.0e5, "noise_rms": [1e-4], "loads": loads, "design_seconds": 0.0,
              "frequency_domain_seconds": 0.1,
              "time_domain": {"duration": 100.0, "rms": {"pitch": 0.004}, "tower_base_del_rainflow": 1e5, "seconds": 1.0}}
    write_json_atomic(tmp_path / "cases" / f"{c.key}.json", case_record(c, result))
    with caplog.at_level(logging.WARNING):
        assert c.key not in load_finished(tmp_path, cases)
    assert "with the loads" in caplog.text
    result["time_domain"]["with_loads"] = {"std": {"pitch": 0.004}, "mean": {"pitch": 0.0}, "tower_base_del_rainflow": 2e5}
    write_json_atomic(tmp_path / "cases" / f"{c.key}.json", case_record(c, result))
    assert c.key in load_finished(tmp_path, cases)


def test_the_two_whole_sea_designs_are_compared_with_their_forces_from_the_numbers():
    """Issue 45, item 7: the per-state whole-sea IMSC did worse on site pitch than the one designed once,
    and raised pitch at Tp 6 s, without a word.  Measured on examples/site.toml: the per-state design
    spends 1.1–2.1 × less pitch moment there (its default effort is the single-segment IMSC's force in
    its own sea state), and at Tp 6 s it raises pitch at any effort it has.  The sentences follow the
    numbers: a smaller reduction beside a smaller force is said to be effort, one beside as much force a
    design difference, a rise is said with both changes."""
    import numpy as np
    import xarray as xr

    from semisub.results.sweep_report import _designed_once_lines

    def ds(red_ws, red_fx, f_ws, f_fx):
        strat = ["uncontrolled", "whole_sea", "whole_sea_fixed"]
        rms = np.zeros((1, 2, 3, 1, 2))
        red = np.zeros((1, 2, 3, 1, 2))
        red[0, :, 1, 0, 0], red[0, :, 2, 0, 0] = red_ws, red_fx
        rms[0, :, 1, 0, 1], rms[0, :, 2, 0, 1] = f_ws, f_fx
        dims = ("hs", "tp", "strategy", "seed", "quantity")
        return xr.Dataset({"rms": (dims, rms), "rms_reduction": (dims, red), "probability": (("hs", "tp"), [[0.5, 0.5]])},
                          coords={"hs": [3.0], "tp": [6.0, 9.0], "strategy": strat, "seed": [1],
                                  "quantity": ["pitch", "force_pitch"]})

    lines = " ".join(_designed_once_lines(ds([-0.03, 0.227], [0.091, 0.227], [5.7e6, 3.4e7], [1.23e7, 3.4e7]),
                                          "pitch", "force_pitch", "N·m"))
    assert "(Tp 6 s), it also spends less: the one designed once uses 2.2–2.2 × its RMS force" in lines
    assert "raises RMS pitch at Tp 6 s (+3.0 %, where the one designed once gives −9.1 %)" in lines
    lines = " ".join(_designed_once_lines(ds([0.05, 0.227], [0.091, 0.227], [1.3e7, 3.4e7], [1.23e7, 3.4e7]),
                                          "pitch", "force_pitch", "N·m"))
    assert "a design, not an effort, difference" in lines and "raises" not in lines
    assert _designed_once_lines(ds([0.1, 0.227], [0.091, 0.227], [1.3e7, 3.4e7], [1.23e7, 3.4e7]),
                                "pitch", "force_pitch", "N·m") == []


def test_a_sea_state_steeper_than_waves_can_be_is_said_in_the_report():
    """Newcomer run (issue 45): Hs 5 m / Tp 6 s of examples/site.toml is steeper than the breaking limit;
    stderr said so, the report did not.  Said from semisub.pipeline.steepness, absent for a gentle sea."""
    import xarray as xr

    from semisub.pipeline import steepness
    from semisub.results.sweep_report import _steep_lines

    def ds(hs, tp):
        return xr.Dataset({"probability": (("hs", "tp"), [[1.0]])}, coords={"hs": [hs], "tp": [tp]})

    sp, limit = steepness(5.0, 6.0)
    assert sp > limit
    line = " ".join(_steep_lines(ds(5.0, 6.0)))
    assert f"Hs 5 m, Tp 6 s (S_p = 1/{1 / sp:.3g}, beyond 1/{1 / limit:.3g})" in line
    assert _steep_lines(ds(3.0, 9.0)) == []
