"""Exported plant and controller (issue 14): closed in python-control from the files alone, and
replayed on the measurements a run recorded.

The file-based tests import no semisub code: they read ``export.nc`` / ``export.mat`` with
xarray and ``scipy.io.loadmat``, build python-control systems by signal name and compare with
the reference eigenvalues and the recorded forces.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from scipy import io, linalg, signal

control = pytest.importorskip("control")

ROOT = Path(__file__).resolve().parents[1]
CH5 = ROOT / "examples" / "chapter5.toml"
SHORT = ["--set", "simulation.duration=20"]


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "semisub.cli", *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    base = tmp_path_factory.mktemp("export")
    run = _cli("run", str(CH5), "--out", str(base / "run"), "--no-figures", *SHORT)
    assert run.returncode == 0, run.stderr
    for fmt in ("netcdf", "mat", "json"):
        proc = _cli("export", str(CH5), "--out", str(base / fmt), "--format", fmt, *SHORT)
        assert proc.returncode == 0, proc.stderr
    return base


def _match(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance between two eigenvalue sets, each of ``a`` paired with its nearest unused ``b``."""
    b = list(b)
    worst = 0.0
    for z in sorted(a, key=lambda x: (x.real, x.imag)):
        k = int(np.argmin([abs(z - w) for w in b]))
        worst = max(worst, abs(z - b.pop(k)))
    return worst


def _nc_system(path: Path, name: str):
    with xr.open_dataset(path, group=name, engine="h5netcdf") as ds:
        dt = float(ds.attrs["dt"])
        return control.ss(ds["A"].values, ds["B"].values, ds["C"].values, ds["D"].values, dt if dt else 0,
                          inputs=[str(x) for x in ds["input"].values], outputs=[str(x) for x in ds["output"].values],
                          name=name)


def _mat_system(mat: dict, name: str):
    s = mat[name]
    dt = float(s["dt"])
    return control.ss(np.atleast_2d(s["A"]), np.atleast_2d(s["B"]), np.atleast_2d(s["C"]), np.atleast_2d(s["D"]),
                      dt if dt else 0, inputs=list(s["inputs"]), outputs=list(s["outputs"]), name=name)


def _closed_loop_eigenvalues(plant, ctrl) -> np.ndarray:
    """Plant and controller joined by their signal names (measured velocities, control forces)."""
    exo = [i for i in plant.input_labels if i.startswith("wave force")] + \
          [i for i in ctrl.input_labels if i.startswith("estimated wave force")]
    outs = [o for o in plant.output_labels if o.endswith("displacement")]
    cl = control.interconnect([plant, ctrl], inplist=exo, outlist=outs)
    return np.linalg.eigvals(cl.A)


def test_controller_closed_on_the_plant_from_the_nc_file(exported):
    path = exported / "netcdf" / "export.nc"
    with xr.open_dataset(path, engine="h5netcdf") as root:
        ref = root["closed_loop_eigenvalue_real"].values + 1j * root["closed_loop_eigenvalue_imag"].values
        assert root.attrs["Conventions"].startswith("CF") and "semisub" in root.attrs["source"]
    ev = _closed_loop_eigenvalues(_nc_system(path, "plant_discrete"), _nc_system(path, "controller"))
    assert ev.size == ref.size and _match(ev, ref) < 1e-8
    # the continuous plant discretised by python-control gives the same discrete plant
    pc = _nc_system(path, "plant")
    pd = _nc_system(path, "plant_discrete")
    assert np.allclose(control.c2d(pc, pd.dt, "zoh").A, pd.A, atol=1e-10)


def test_continuous_controller_gives_the_designs_closed_loop_and_observer_eigenvalues(exported):
    path = exported / "netcdf" / "export.nc"
    with xr.open_dataset(path, engine="h5netcdf") as root:
        gains = json.loads(root.attrs["gains_json"])
    ref = np.concatenate([[complex(*z) for z in gains["closed_loop_eigenvalues"]],
                          [complex(*z) for z in gains["observer_eigenvalues"]]])
    ev = _closed_loop_eigenvalues(_nc_system(path, "plant"), _nc_system(path, "controller_continuous"))
    assert ev.size == ref.size
    # relative to each eigenvalue's size (the beam's reach 640 rad/s)
    b = list(ref)
    for z in ev:
        k = int(np.argmin([abs(z - w) for w in b]))
        assert abs(z - b[k]) <= 1e-8 * max(1.0, abs(z)), (z, b[k])
        b.pop(k)


def test_every_format_carries_the_configuration_and_the_data_files_digests(exported):
    """Provenance (issue 22): what was exported from which inputs, in each of the three formats."""
    with xr.open_dataset(exported / "netcdf" / "export.nc", engine="h5netcdf") as root:
        nc = dict(root.attrs)
    mat = io.loadmat(exported / "mat" / "export.mat", simplify_cells=True)
    js = json.loads((exported / "json" / "export.json").read_text())
    for name, cfg_json, digests in (("netcdf", nc["config_json"], nc["data_files_sha256"]),
                                    ("mat", mat["config_json"], mat["attributes"]["data_files_sha256"]),
                                    ("json", js["config_json"], js["attributes"]["data_files_sha256"])):
        assert json.loads(cfg_json)["sea"]["segment"] == 2, name
        assert json.loads(digests) == {}, name  # the Table 5.1 curves read no file


def test_controller_closed_on_the_plant_from_the_mat_file(exported):
    mat = io.loadmat(exported / "mat" / "export.mat", simplify_cells=True)
    # signal names are a cell array of strings, each as written (issue 22: a blank-padded char matrix)
    names = mat["plant"]["inputs"]
    assert all(isinstance(n, str) and n == n.strip() for n in names) and len(set(map(len, names))) > 1
    ev = _closed_loop_eigenvalues(_mat_system(mat, "plant_discrete"), _mat_system(mat, "controller"))
    ref = np.asarray(mat["closed_loop_eigenvalues"]).ravel()
    assert _match(ev, ref) < 1e-8
    gains = json.loads(mat["gains_json"])
    assert {g["mode"] for g in gains["modes"]} >= {"rigid 2", "rigid 3"}
    design = np.concatenate([[complex(*z) for z in gains["closed_loop_eigenvalues"]],
                             [complex(*z) for z in gains["observer_eigenvalues"]]])
    ev_c = _closed_loop_eigenvalues(_mat_system(mat, "plant"), _mat_system(mat, "controller_continuous"))
    assert _match(ev_c / np.maximum(1.0, np.abs(ev_c)), design / np.maximum(1.0, np.abs(design))) < 1e-8


def test_exported_controller_replays_the_recorded_forces(exported):
    path = exported / "netcdf" / "export.nc"
    with xr.open_dataset(exported / "run" / "results.nc", engine="h5netcdf") as ds:
        w = ds["measured_velocity"].values
        fe = ds["excitation_estimated"].values
        f = ds["control_force"].values
        sensors = [str(s) for s in ds["sensor"].values]
    with xr.open_dataset(path, group="controller", engine="h5netcdf") as c:
        assert [str(x) for x in c["input"].values] == [f"measured {s} velocity" for s in sensors] + \
               [f"estimated wave force {d}" for d in ("surge", "pitch")]
        sysd = (c["A"].values, c["B"].values, c["C"].values, c["D"].values, float(c.attrs["dt"]))
    _, y, _ = signal.dlsim(sysd, np.vstack([w, fe]).T)
    err = np.max(np.abs(y.T - f)) / np.max(np.abs(f))
    assert err < 1e-9


def test_json_export_and_radiation_layout(exported):
    e = json.loads((exported / "json" / "export.json").read_text())
    assert set(e) >= {"plant", "plant_discrete", "controller", "controller_continuous", "closed_loop_eigenvalues",
                      "radiation"}
    ctrl = e["controller"]
    assert np.asarray(ctrl["A"]).shape == (len(ctrl["states"]),) * 2 and ctrl["dt"] == 0.01
    assert ctrl["outputs"][:2] == ["control force surge", "control force pitch"]
    r = e["radiation"]
    assert np.asarray(r["ss_A"]).shape[:2] == (2, 2) and r["dofs"] == ["surge", "pitch"]


def test_results_dataset_has_units_everywhere_and_cf_attributes(exported):
    with xr.open_dataset(exported / "run" / "results.nc", engine="h5netcdf") as ds:
        for name, var in ds.variables.items():
            assert "units" in var.attrs and "long_name" in var.attrs, name
        assert ds.attrs["Conventions"].startswith("CF") and "history" in ds.attrs and "source" in ds.attrs
        assert ds["displacement"].dims == ("case", "dof", "time")
        assert list(ds["displacement_unit"].sel(dof=["surge", "pitch"]).values) == ["m", "rad"]
        assert ds["control_force"].encoding.get("zlib") or ds["control_force"].encoding.get("compression") == "gzip"


def test_bad_export_format_is_one_line_and_exit_2(tmp_path):
    proc = _cli("export", str(CH5), "--out", str(tmp_path / "o"), "--format", "xls")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "--format = 'xls'" in lines[0] and "netcdf, mat, json" in lines[0]
    assert not (tmp_path / "o").exists()


def test_python_api_gives_python_control_objects_that_close():
    from semisub import load_config, segment_model
    from semisub.design import design_segment
    from semisub.export import export_design

    cfg = load_config(CH5, ["simulation.duration=20", "sea.segment=3"])
    d = design_segment(segment_model(cfg))
    e = export_design(d, cfg.simulation.time_step)
    sys_ = e.to_control()
    p, k = sys_["plant_discrete"], sys_["controller"]
    assert p.input_labels[0] == "control force surge" and k.output_labels[1] == "control force pitch"
    ev = _closed_loop_eigenvalues(p, k)
    assert _match(ev, linalg.eigvals(d.closed_loop(cfg.simulation.time_step).a)) < 1e-8
    # control.feedback on the measured-velocity/force channels gives the same loop
    n = d.model.eom.n_dof
    ell = len(d.observer.sensors)
    fb = control.feedback(p[:ell, :n], k[:, :ell], sign=+1)
    assert _match(np.linalg.eigvals(fb.A), ev) < 1e-8


def test_radiation_in_bemio_layout_reproduces_the_fitted_kernel():
    from semisub import load_config
    from semisub.export import radiation_bemio
    from semisub.pipeline import build_beam, build_hydrodynamics, build_platform
    from semisub.truth import build_truth_plant

    cfg = load_config(CH5)
    truth = build_truth_plant(build_platform(cfg), build_beam(cfg),
                              build_hydrodynamics(cfg.hydrodynamics, cfg.platform), order=8)
    r = radiation_bemio(truth)
    t = np.linspace(0.0, 60.0, 121)
    ref = truth.radiation.fitted_kernel(t)
    for i in range(2):
        for j in range(2):
            k = int(r["ss_O"][i, j])
            a, b, c = r["ss_A"][i, j, :k, :k], r["ss_B"][i, j, :k], r["ss_C"][i, j, :k]
            kern = np.array([c @ linalg.expm(a * x) @ b for x in t]) if k else np.zeros_like(t)
            assert np.allclose(kern, ref[:, i, j], atol=1e-9 * np.abs(ref).max())


@pytest.mark.parametrize("damping", [0.0, 0.01])
def test_the_closed_loop_by_names_and_its_stability_with_an_unmoored_surge(damping):
    """Export.closed_loop joins plant and controller by signal names without a warning and gives the
    loop `semisub run` simulates; Export.stability sets apart the unmoored surge's two integrators
    (z = 1: the DOF and its estimate), which make a naive max|z| < 1 fail, and counts the undamped
    beam modes on the unit circle as neutral; python-control's default feedback sign is unstable."""
    import warnings

    from semisub import load_config, segment_model
    from semisub.design import design_segment
    from semisub.export import export_design

    cfg = load_config(CH5, ["simulation.duration=20", "sea.segment=3", f"superstructure.damping_ratio={damping}"])
    d = design_segment(segment_model(cfg))
    dt = cfg.simulation.time_step
    e = export_design(d, dt)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # interconnect warns of any unconnected signal
        loop = e.closed_loop()
    ref = linalg.eigvals(d.closed_loop(dt).a)
    ev = np.linalg.eigvals(loop.A)
    assert _match(ev, ref) < 1e-8
    st = e.stability(loop)
    assert st.unmoored == ("surge",) and st.integrators == 2 and st.stable
    assert np.sum(np.abs(ref - 1) < 1e-6) == 2  # the two integrators, independently of the helper
    rest = np.sort(np.abs(ref))[::-1]
    rest = rest[np.abs(rest - 1) > 1e-6] if damping else rest
    if damping:  # every beam mode damped: the rest decays, at the rate of the slowest eigenvalue
        assert st.asymptotic and st.neutral == 0
        assert st.margin == pytest.approx(-np.log(rest[0]) / dt, rel=1e-6)
    else:  # ζ = 0: the modes no actuator damps stay on the circle
        # issue 45, item 8: a neutral loop's margin is 0, not its round-off (it printed −6e-12 beside stable)
        assert not st.asymptotic and st.neutral > 0 and st.margin == 0.0
    n, ell = d.model.eom.n_dof, len(d.observer.sensors)
    sys_ = e.to_control()
    p, k = sys_["plant_discrete"], sys_["controller"]
    wrong = control.feedback(p[:ell, :n], k[:, :ell])  # python-control's default sign = −1
    assert np.max(np.abs(np.linalg.eigvals(wrong.A))) > 1 + 1e-4
    assert e.stability(e.closed_loop(discrete=False)).stable


def test_a_thruster_design_is_handed_on_as_thruster_commands_with_its_allocation():
    """Issue 38 (unclear): `semisub export` of a thruster configuration handed on generalised DOF
    forces only.  Now also the controller whose outputs are the two thrusters' commands and the
    allocation B (their generalised force per newton, r × d): B times the commands is the
    controller's force on every DOF, for any state and input (the IMSC forces lie in B's range)."""
    from semisub import load_config, segment_model
    from semisub.design import design_segment
    from semisub.export import export_design

    sets = ["simulation.duration=20", 'hydrodynamics.bem_comparison="off"',
            "control.thrusters=[{position = [0.0, 0.0, -20.0]}, {position = [0.0, 0.0, 20.0]}]",
            'control.modes=[{mode = "surge", closed_loop_eigenvalue = -0.04}, {mode = "pitch", weight = 66.7}]']
    cfg = load_config(CH5, sets)
    e = export_design(design_segment(segment_model(cfg)), cfg.simulation.time_step)
    cmd, ctrl = e.controller_commands, e.controller
    assert cmd.outputs == ("command t1", "command t2") and cmd.output_units == ("N", "N")
    alloc = e.gains["allocation"]
    b = np.array(alloc["columns"])
    assert alloc["actuators"] == ["t1", "t2"] and alloc["dofs"][:2] == ["surge", "pitch"]
    np.testing.assert_allclose(b[:2], [[1.0, 1.0], [-20.0, 20.0]])  # r × x̂ = (0, z, 0): pitch arm z
    rng = np.random.default_rng(1)
    x, u = rng.standard_normal((ctrl.a.shape[0], 5)), rng.standard_normal((ctrl.b.shape[1], 5))
    force = ctrl.c @ x + ctrl.d @ u
    np.testing.assert_allclose(b @ (cmd.c @ x + cmd.d @ u), force, atol=1e-9 * np.abs(force).max())
    assert "controller_commands" in e.to_control()
