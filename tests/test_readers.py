"""Readers of the user's files (issue 22): each returns exactly what the file says or refuses in one
line naming the file; gaps are never filled silently.

References: the coefficients each fixture file was written from (a round trip through the file
format, written here independently of the readers), and the listed hostile cases of issue 22,
each of which was silently wrong or a traceback before.  The fuzz tests (Hypothesis) apply random
structural damage to a valid file (truncate, delete, duplicate or swap a line, insert bytes that are
not digits, break a header) and assert the reader either refuses in one line naming the file or
returns exactly the undamaged file's data.  Two losses no reader can see are stated where they are
allowed: a digit inserted inside a number makes another valid number (so only non-digit bytes are
inserted, except in the ``.3`` file, whose modulus and real and imaginary parts say each value
twice), and whole rows cut from a scatter CSV, which has no redundancy (there the reader must warn
that the probabilities no longer sum to 1).
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from semisub.errors import ConfigError, HydrodynamicsError
from semisub.hydro import TabulatedHydrodynamics
from semisub.hydro.tabulated_io import dataset_from_hydrodynamics, read_hydrodynamics
from semisub.hydro.wamit import read_wamit
from semisub.sea.site import read_scatter_csv

from ._damage import damage as _damage

RHO, G, L = 1025.0, 9.81, 2.0
PERIODS = (20.0, 12.0, 8.0, 5.0)
MODES = (1, 3, 5)  # surge, heave, pitch
FUZZ = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _one_line(exc: BaseException, name: str) -> None:
    msg = str(exc)
    assert "\n" not in msg and name in msg, msg


# ---------------------------------------------------------------- scatter CSV

SCATTER = [(2.0, 8.0, 0.2), (2.0, 10.0, 0.3), (4.0, 8.0, 0.1), (4.0, 10.0, 0.4)]


def _csv(tmp_path, text: str | bytes, name="site.csv"):
    p = tmp_path / name
    p.write_bytes(text if isinstance(text, bytes) else text.encode())
    return p


def _scatter_text(order=("hs", "tp", "probability"), header=True, rows=SCATTER) -> str:
    lines = [",".join(order)] if header else []
    for r in rows:
        d = dict(zip(("hs", "tp", "probability"), r))
        lines.append(",".join(f"{d[c]:g}" for c in order))
    return "\n".join(lines) + "\n"


def _expected_scatter():
    return np.array([2.0, 4.0]), np.array([8.0, 10.0]), np.array([[0.2, 0.3], [0.1, 0.4]])


def _same_scatter(sc) -> bool:
    hs, tp, p = _expected_scatter()
    return np.array_equal(sc.hs, hs) and np.array_equal(sc.tp, tp) and np.array_equal(sc.probability, p)


@pytest.mark.parametrize("text", [
    _scatter_text(),
    _scatter_text(header=False),
    _scatter_text(("tp", "hs", "probability")),  # was read by position: Hs and Tp swapped
    _scatter_text(("probability", "tp", "hs")),
    "\ufeff" + _scatter_text(),  # a byte-order mark: the header was dropped as data and failed
    "\ufeff" + _scatter_text(header=False),  # was: the first bin dropped as a "header"
    "Hs [m], Tp [s], Probability\n" + _scatter_text(header=False),
    "# site X, 1979-2020 hindcast\n" + _scatter_text().replace("\n", "\r\n"),
])
def test_scatter_csv_is_read_by_column_name(tmp_path, text):
    assert _same_scatter(read_scatter_csv(_csv(tmp_path, text)))


@pytest.mark.parametrize("text, words", [
    ("2.0,8.O,0.2\n" + _scatter_text(header=False, rows=SCATTER[1:]), "line 1"),  # a typo: was dropped as a header
    (_scatter_text() + "2,8,0.1\n", "repeats the bin"),  # was summed
    (_scatter_text() + "6,12\n", "line 6 has 2 fields"),  # was a traceback
    (_scatter_text() + "6,12,0.1,9\n", "line 6 has 4 fields"),
    ("hs,tp,prob\n" + _scatter_text(header=False), "neither a header"),
    ("hs,tp,hs\n" + _scatter_text(header=False), "neither a header"),
    (_scatter_text() + "6,12,nan\n", "line 6"),
    (_scatter_text() + "6,12,-0.1\n", "line 6"),
    (_scatter_text() + "0,12,0.1\n", "line 6"),
    ("hs,tp,probability\n", "no rows"),
    (_scatter_text().rstrip("\n"), "newline"),
    (_scatter_text(rows=[(2.0, 8.0, 0.0)]), "sum to 0"),
])
def test_scatter_csv_damage_is_refused_naming_the_file_and_line(tmp_path, text, words):
    p = _csv(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        read_scatter_csv(p)
    _one_line(err.value, str(p))
    assert words in str(err.value) and "sweep.probability" not in str(err.value)


def test_scatter_csv_that_is_not_utf8_is_one_line(tmp_path):
    p = _csv(tmp_path, _scatter_text().encode() + b"6,12,\xff\n")
    with pytest.raises(ConfigError, match="line 6 is not UTF-8") as err:
        read_scatter_csv(p)
    _one_line(err.value, str(p))


def test_scatter_csv_gaps_and_partial_sums_are_said(tmp_path, caplog):
    with caplog.at_level(logging.WARNING):
        sc = read_scatter_csv(_csv(tmp_path, _scatter_text(rows=SCATTER[:3])))
    assert sc.probability[1, 1] == 0.0  # the bin the file omits
    text = caplog.text
    assert "omits" in text and "sum to 0.6" in text


# ---------------------------------------------------------------- WAMIT .1 / .3 / .hst

def _coefficients():
    """Dimensional coefficients for surge, heave and pitch at PERIODS (a deterministic draw)."""
    rng = np.random.default_rng(7)
    nf = len(PERIODS)
    am, bd = np.zeros((nf, 6, 6)), np.zeros((nf, 6, 6))
    ex = np.zeros((nf, 6), complex)
    idx = [m - 1 for m in MODES]
    for f in range(nf):
        a = rng.uniform(0.5, 2.0, (3, 3))
        b = rng.uniform(0.1, 1.0, (3, 3))
        am[f][np.ix_(idx, idx)] = a + a.T
        bd[f][np.ix_(idx, idx)] = b + b.T
        ex[f, idx] = rng.uniform(0.5, 2, 3) * np.exp(1j * rng.uniform(-3, 3, 3))
    k = np.zeros((6, 6))
    k[np.ix_(idx, idx)] = rng.uniform(0.1, 1.0, (3, 3))
    return am, bd, ex, k


def _scale(i, j, base):
    return base + (i > 3) + (j > 3)


def _write_wamit(folder, name="plat", headings=(0.0, 90.0)):
    """The WAMIT files of :func:`_coefficients`, nondimensionalised as the WAMIT manual (§4.2–4.3) says;
    returns the stem and the dimensional coefficients semisub should read back (to the files' digits)."""
    am, bd, ex, k = _coefficients()
    one, three, hst = [], [], []
    back_am, back_bd, back_ex, back_k = (np.zeros_like(am), np.zeros_like(bd), np.zeros_like(ex), np.zeros_like(k))
    for i in MODES:
        one.append(f"{-1.0:14.6E} {i:5d} {i:5d} {1.0:14.6E}")
    for f, per in enumerate(PERIODS):
        w = 2 * np.pi / per
        for i in MODES:
            for j in MODES:
                s = RHO * L ** _scale(i, j, 3)
                a_nd, b_nd = float(f"{am[f, i - 1, j - 1] / s:.6E}"), float(f"{bd[f, i - 1, j - 1] / (s * w):.6E}")
                one.append(f"{per:14.6E} {i:5d} {j:5d} {a_nd:14.6E} {b_nd:14.6E}")
                back_am[f, i - 1, j - 1], back_bd[f, i - 1, j - 1] = a_nd * s, b_nd * s * w
        for beta in headings:
            for i in MODES:
                x = ex[f, i - 1] * (1.0 if beta == 0 else 0.5) / (RHO * G * L ** (2 if i <= 3 else 3))
                re, im = float(f"{x.real:.6E}"), float(f"{x.imag:.6E}")
                three.append(f"{per:14.6E} {beta:10.3f} {i:5d} {abs(re + 1j * im):14.6E} "
                             f"{np.degrees(np.angle(x)):10.3f} {re:14.6E} {im:14.6E}")
                if beta == 0:
                    back_ex[f, i - 1] = (re + 1j * im) * RHO * G * L ** (2 if i <= 3 else 3)
    for i in MODES:
        for j in MODES:
            c = float(f"{k[i - 1, j - 1] / (RHO * G * L ** _scale(i, j, 2)):.6E}")
            hst.append(f"{i:5d} {j:5d} {c:14.6E}")
            back_k[i - 1, j - 1] = c * RHO * G * L ** _scale(i, j, 2)
    stem = folder / name
    for ext, lines in ((".1", one), (".3", three), (".hst", hst)):
        stem.with_suffix(ext).write_text("\n".join(lines) + "\n")
    omega = 2 * np.pi / np.array(PERIODS)
    return stem, (omega, back_am, back_bd, back_ex, back_k)


def _read(stem):
    return read_wamit(stem, length=L, rho=RHO, g=G)


def _same_wamit(h, ref) -> bool:
    omega, am, bd, ex, k = ref
    close = lambda a, b: np.allclose(a, b, rtol=1e-12, atol=0)  # noqa: E731 (float arithmetic only)
    return (close(h.omega, omega) and close(h.added_mass_table, am) and close(h.damping_table, bd)
            and close(h.excitation_table, ex) and close(h.stiffness, k) and h.present == ("surge", "heave", "pitch"))


@pytest.fixture
def wamit(tmp_path):
    return _write_wamit(tmp_path)


def test_wamit_files_read_back_the_coefficients_they_were_written_from(wamit):
    stem, ref = wamit
    assert _same_wamit(_read(stem), ref)
    assert _same_wamit(_read(stem.with_suffix(".1")), ref)


def _edit(path, fn):
    lines = path.read_text().splitlines()
    path.write_text("\n".join(fn(lines)) + "\n")


@pytest.mark.parametrize("ext, fn, words", [
    (".1", lambda ls: [x for x in ls if not x.startswith(f"{8.0:14.6E} {3:5d} {5:5d}")], "lacks modes 3 5 at period 8"),
    (".1", lambda ls: ls + [x.replace(f"{5.0:14.6E}", f"{-5.0:14.6E}") for x in ls if x.startswith(f"{5.0:14.6E}")][:1],
     "period -5 s is not allowed"),
    (".1", lambda ls: ls + [x for x in ls if x.startswith(f"{12.0:14.6E}")], "repeats period 12"),
    (".1", lambda ls: [ls[0].replace("E+00", "F+00", 1)] + ls[1:], "line 1 is not numeric"),
    (".1", lambda ls: ls + [f"{20.0:14.6E}     7     7  1.0E+00  1.0E+00"], "mode 7 is not allowed"),
    (".1", lambda ls: ls[:-1] + [ls[-1].rsplit(None, 1)[0]], "has 4 numbers, not 5"),
    (".1", lambda ls: ls[:-1] + [ls[-1].rsplit(None, 1)[0] + " NaN"], "NaN"),
    (".3", lambda ls: [x for x in ls if " 0.000 " not in x], "no heading 0°"),
    (".3", lambda ls: [x for x in ls if not (x.startswith(f"{8.0:14.6E}") and f" 0.000 {5:5d} " in x)],
     "lacks mode 5 at period 8"),
    (".3", lambda ls: ls[:-1] + [ls[-1].rsplit(None, 1)[0]], "has 6 numbers, not 7"),
    (".hst", lambda ls: ls[:-1], "lacks modes 5 5"),
    (".hst", lambda ls: ls + ls[:1], "repeats modes 1 1"),
])
def test_wamit_damage_is_refused_naming_the_file_and_line(wamit, ext, fn, words):
    stem, _ = wamit
    _edit(stem.with_suffix(ext), fn)
    with pytest.raises(HydrodynamicsError) as err:
        _read(stem)
    _one_line(err.value, str(stem.with_suffix(ext)))
    assert words in str(err.value)


def test_wamit_without_hst_is_refused_not_zero_restoring(wamit):
    stem, _ = wamit
    stem.with_suffix(".hst").unlink()
    with pytest.raises(HydrodynamicsError, match="hydrostatic restoring is needed"):
        _read(stem)


def test_wamit_heading_180_only_is_not_taken_as_head_seas(tmp_path):
    stem, _ = _write_wamit(tmp_path, headings=(180.0,))
    with pytest.raises(HydrodynamicsError, match=r"no heading 0° .* 180 deg"):
        _read(stem)


def test_wamit_pairs_omitted_at_every_period_are_zero_and_said(tmp_path, caplog):
    stem, ref = _write_wamit(tmp_path)
    _edit(stem.with_suffix(".1"), lambda ls: [x for x in ls if f" {1:5d} {3:5d} " not in x])
    with caplog.at_level(logging.WARNING):
        h = _read(stem)
    assert "omits 1 of the 9 mode pairs" in caplog.text
    assert np.all(h.added_mass_table[:, 0, 2] == 0) and np.allclose(h.added_mass_table[:, 2, 0], ref[1][:, 2, 0])


@FUZZ
@given(data=st.data(), ext=st.sampled_from([".1", ".3", ".hst"]))
def test_fuzz_wamit_damage_is_refused_or_reads_the_same(tmp_path_factory, data, ext):
    folder = tmp_path_factory.mktemp("wamit")
    stem, ref = _write_wamit(folder)
    path = stem.with_suffix(ext)
    damaged = _damage(data.draw, path.read_text(), digits=ext == ".3")
    path.write_bytes(damaged.encode("utf-8", "surrogateescape"))
    try:
        h = _read(stem)
    except HydrodynamicsError as exc:
        _one_line(exc, str(path))
        return
    assert _same_wamit(h, ref), f"{ext} damaged and read as other data"


# ---------------------------------------------------------------- Capytaine-convention NetCDF

def _tabulated():
    am, bd, ex, k = _coefficients()
    omega = 2 * np.pi / np.array(PERIODS)
    order = np.argsort(omega)
    return TabulatedHydrodynamics(omega[order], am[order], bd[order], ex[order], k)


def _netcdf(tmp_path, edit=None, name="hydro.nc", centre=(0.0, 0.0, -3.0)):
    ds = dataset_from_hydrodynamics(_tabulated())
    if centre is not None:
        ds = ds.assign_coords(rotation_center=("space_coordinate", list(centre)), space_coordinate=["x", "y", "z"])
    if edit is not None:
        ds = edit(ds)
    p = tmp_path / name
    ds.to_netcdf(p, engine="h5netcdf")
    return p


def _same_tab(h, ref) -> bool:
    return (np.array_equal(h.omega, ref.omega) and np.array_equal(h.added_mass_table, ref.added_mass_table)
            and np.array_equal(h.damping_table, ref.damping_table)
            and np.array_equal(h.excitation_table, ref.excitation_table) and np.array_equal(h.stiffness, ref.stiffness))


def test_netcdf_reads_back_exactly(tmp_path):
    assert _same_tab(read_hydrodynamics(_netcdf(tmp_path)), _tabulated())


def _set_nan(ds, name, index):
    ds = ds.copy(deep=True)
    ds[name][index] = np.nan
    return ds


def _directions(values):
    def edit(ds):
        ex = ds["excitation_force"].expand_dims(wave_direction=values).copy()
        return ds.assign(excitation_force=ex)
    return edit


@pytest.mark.parametrize("edit, move, words", [
    (lambda ds: ds.drop_vars("hydrostatic_stiffness"), None, "no variable 'hydrostatic_stiffness'"),
    (lambda ds: ds.drop_vars("added_mass"), None, "no variable 'added_mass'"),
    (lambda ds: _set_nan(ds, "radiation_damping", (1, 4, 4)), None,
     "radiation_damping is NaN or infinite at omega = "),
    (lambda ds: ds.assign_coords(rotation_center=("space_coordinate", [np.nan, 0.0, 0.0])), (0, 0, 0),
     "rotation_center = [nan, 0.0, 0.0]"),
    (lambda ds: ds.drop_vars(["rotation_center", "space_coordinate"]), (0, 0, 0), "has no rotation_center"),
    (_directions([np.pi]), None, "no wave_direction 0"),
    (_directions([np.pi / 2, np.pi]), None, "90, 180 deg"),
    (lambda ds: ds.assign_coords(omega=np.r_[ds.omega.values[:-1], ds.omega.values[0]]), None, "twice"),
    (lambda ds: ds.assign_coords(influenced_dof=["Surge", "Surge", "Heave", "Roll", "Pitch", "Yaw"]), None,
     "lists 'surge' twice"),
    (lambda ds: ds.assign(excitation_force=ds["excitation_force"].isel(influenced_dof=[0, 1, 3, 4, 5])), None,
     "excitation_force is NaN or infinite at omega = 0.314159, influenced_dof = Heave"),  # xarray aligns: NaN
    (lambda ds: ds.assign(added_mass=ds["added_mass"].expand_dims(water_depth=[50.0, 100.0])), None,
     "varies over 'water_depth'"),
])
def test_netcdf_damage_is_refused_naming_the_file(tmp_path, edit, move, words):
    p = _netcdf(tmp_path, edit)
    with pytest.raises(HydrodynamicsError) as err:
        read_hydrodynamics(p, move_to=move, volume=1.0e4)
    _one_line(err.value, str(p))
    assert words in str(err.value)


def test_netcdf_head_sea_among_several_directions_is_the_zero_one(tmp_path):
    def edit(ds):
        ex = xr.concat([ds["excitation_force"] * 0.5, ds["excitation_force"]], dim="wave_direction")
        return ds.assign(excitation_force=ex.assign_coords(wave_direction=[np.pi, 0.0]))
    assert _same_tab(read_hydrodynamics(_netcdf(tmp_path, edit)), _tabulated())


@FUZZ
@given(data=st.data())
def test_fuzz_netcdf_damage_is_refused_or_reads_the_same(tmp_path_factory, data):
    """Dataset-level damage (a variable or coordinate value dropped, repeated or reordered, a value
    made NaN) and byte truncation of the HDF5 file."""
    folder = tmp_path_factory.mktemp("nc")
    names = ["added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness"]
    kind = data.draw(st.sampled_from(["drop", "nan", "repeat", "reorder", "truncate"]))
    var = data.draw(st.sampled_from(names))
    dim = data.draw(st.sampled_from(["omega", "influenced_dof", "radiating_dof"]))

    def edit(ds):
        if kind == "drop":
            return ds.drop_vars(var)
        if kind == "nan":
            flat = ds[var].values.reshape(-1)
            k = data.draw(st.integers(0, flat.size - 1))
            out = ds.copy(deep=True)
            out[var].values.reshape(-1)[k] = np.nan
            return out
        if dim not in ds[var].dims:
            return ds
        n = ds.sizes[dim]
        if kind == "repeat":
            idx = list(range(n)) + [data.draw(st.integers(0, n - 1))]
        else:
            idx = data.draw(st.permutations(range(n)))
        return ds.assign({var: ds[var].isel({dim: idx})}) if kind == "reorder" else ds.isel({dim: idx})
    p = _netcdf(folder, None if kind == "truncate" else edit)
    if kind == "truncate":
        raw = p.read_bytes()
        p.write_bytes(raw[: data.draw(st.integers(0, len(raw) - 1))])
    try:
        h = read_hydrodynamics(p)
    except HydrodynamicsError as exc:
        _one_line(exc, str(p))
        return
    assert _same_tab(h, _tabulated()), f"{kind} {var} {dim}: read as other data"


# ---------------------------------------------------------------- fuzz: scatter CSV

@FUZZ
@given(data=st.data(), header=st.booleans())
def test_fuzz_scatter_damage_is_refused_or_reads_the_same(tmp_path_factory, data, header):
    folder = tmp_path_factory.mktemp("csv")
    text = _scatter_text(header=header)
    damaged = _damage(data.draw, text, digits=False)
    p = folder / "site.csv"
    p.write_bytes(damaged.encode("utf-8", "surrogateescape"))
    handler = _Capture()
    logging.getLogger("semisub").addHandler(handler)
    try:
        sc = read_scatter_csv(p)
    except ConfigError as exc:
        _one_line(exc, str(p))
        return
    finally:
        logging.getLogger("semisub").removeHandler(handler)
    if _same_scatter(sc):
        return
    # whole rows lost: a CSV has no redundancy, so the reader can only say it (the sum is no longer 1)
    hs, tp, p_full = _expected_scatter()
    kept = {(h, t): q for h, t, q in sc.states()}
    full = {(float(h), float(t)): float(p_full[i, j]) for i, h in enumerate(hs) for j, t in enumerate(tp)}
    assert all(full.get(k) == q for k, q in kept.items()), "a row read as other numbers"
    assert not math.isclose(sum(kept.values()), 1.0) and any("sum to" in m for m in handler.messages)


class _Capture(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record):
        self.messages.append(record.getMessage())


# ---------------------------------------------------------------- hull mesh (WAMIT .gdf)

def _gdf_panels(text: str):
    """An independent strict reading of a ``.gdf``: title, ULEN g, ISX ISY, NPAN, then exactly
    4 × NPAN vertices; the panels as sorted vertex tuples (mirrored where ISX/ISY say so), or None
    where the text is not such a file.  Lines end at \n, \r or \r\n, as a file is read (str.splitlines
    would also break at \x1c–\x1e, \x85 and \u2028, which a title may hold)."""
    import re

    lines = re.split(r"\r\n|\r|\n", text)
    try:
        float(lines[1].split()[0]), float(lines[1].split()[1])
        isx, isy = (int(v) for v in lines[2].split()[:2])
        npan = int(lines[3].split()[0])
        numbers = np.array([float(v) for ln in lines[4:] for v in ln.split()])
    except (IndexError, ValueError):
        return None
    if npan <= 0 or numbers.size != 12 * npan or not np.all(np.isfinite(numbers)):
        return None
    quads = [numbers.reshape(npan, 4, 3)]
    if isx:
        quads.append(quads[0] * [-1, 1, 1])
    if isy:
        quads += [q * [1, -1, 1] for q in list(quads)]
    return _sorted_panels(np.concatenate(quads))


def _sorted_panels(quads) -> list:
    return sorted(tuple(tuple(np.round(v, 5)) for v in q) for q in quads)


def _mesh_panels(mesh) -> list:
    from semisub.hydro.bem import _faces_of

    verts, faces = _faces_of(mesh)
    return _sorted_panels([verts[list(f) + [f[-1]] * (4 - len(f))] for f in faces])


@pytest.fixture(scope="module")
def hull_gdf(tmp_path_factory):
    """The Table 5.1 hull at 12 m panels (140 quadrilaterals), written as WAMIT writes a .gdf."""
    pytest.importorskip("capytaine")
    from semisub.config import load_config
    from semisub.hydro.bem import write_gdf
    from semisub.pipeline import build_mesh

    cfg = load_config(None, ["hydrodynamics.bem_panel_size=12"])
    return write_gdf(build_mesh(cfg.hydrodynamics, cfg.platform), tmp_path_factory.mktemp("mesh") / "hull.gdf")


def test_hull_gdf_reads_back_its_panels(hull_gdf):
    from semisub.hydro.bem import check_immersed_mesh, load_user_mesh

    mesh = load_user_mesh(hull_gdf)
    assert _mesh_panels(mesh) == _gdf_panels(hull_gdf.read_text()) and check_immersed_mesh(mesh).faces == 140


@FUZZ
@given(data=st.data())
def test_fuzz_mesh_damage_is_refused_or_reads_what_the_file_says(hull_gdf, tmp_path_factory, data):
    """A damaged .gdf is refused in one line naming the file, or read as exactly the panels the
    damaged text holds (an inserted digit is a new coordinate, which no reader can tell from a real
    one; the geometry checks then decide)."""
    from semisub.hydro.bem import check_immersed_mesh, load_user_mesh

    path = tmp_path_factory.mktemp("gdf") / "hull.gdf"
    damaged = _damage(data.draw, hull_gdf.read_text(), digits=True)
    path.write_bytes(damaged.encode("utf-8", "surrogateescape"))
    label = f"mesh_file {str(path)!r}"
    try:
        mesh = load_user_mesh(path)
        check_immersed_mesh(mesh, label)
    except HydrodynamicsError as exc:
        _one_line(exc, str(path))
        return
    expected = _gdf_panels(damaged.encode("utf-8", "surrogateescape").decode("utf-8", "replace"))
    assert expected is not None, "a file that is not a complete .gdf was read"
    assert _mesh_panels(mesh) == expected, "the mesh read is not the one the file holds"


# ---------------------------------------------------------------- WAMIT .8 / .9 mean drift

DRIFT = {20.0: (0.05, 0.0), 12.0: (0.4, 0.01), 8.0: (1.3, -0.02), 5.0: (2.1, 0.0)}
"""Nondimensional head-sea mean drift F̄/(ρgL) in surge and sway per period (a plausible shape)."""


def _write_drift(stem, ext=".8", headings=((0.0, 0.0), (30.0, 30.0)), modes=(1, 2, 3)):
    lines = []
    for per, (fx, fy) in DRIFT.items():
        for b1, b2 in headings:
            for i in modes:
                v = {1: fx, 2: fy, 3: 0.3}[i] * (1.0 if b1 == 0 else 0.5)
                lines.append(f"{per:14.6E} {b1:10.3f} {b2:10.3f} {i:5d} {abs(v):14.6E} "
                             f"{(0.0 if v >= 0 else 180.0):10.3f} {v:14.6E} {0.0:14.6E}")
    path = stem.with_suffix(ext)
    path.write_text("\n".join(lines) + "\n")
    return path


def test_wamit_mean_drift_reads_back_as_written(tmp_path):
    """F̄ = F̄_nd ρ g L per unit amplitude² (WAMIT manual §4.7), head sea only, increasing ω; the
    moments and heave are not taken; a sway WAMIT omits is zero with a log line."""
    from semisub.hydro.wamit import read_wamit_drift

    path = _write_drift(tmp_path / "plat")
    omega, coef = read_wamit_drift(path, length=L, rho=RHO, g=G)
    per = np.array(sorted(DRIFT, reverse=True))
    np.testing.assert_allclose(omega, 2 * np.pi / per, rtol=1e-12)
    ref = np.array([DRIFT[p] for p in per]) * RHO * G * L
    np.testing.assert_allclose(coef, ref, rtol=1e-6, atol=1e-9)
    _write_drift(tmp_path / "nosway", modes=(1,))
    omega2, coef2 = read_wamit_drift(tmp_path / "nosway.8", length=L, rho=RHO, g=G)
    assert np.all(coef2[:, 1] == 0)


@pytest.mark.parametrize("fn, words", [
    (lambda ls: ls[:-1] + [ls[-1].rsplit(None, 1)[0]], "has 7 numbers, not 8"),
    (lambda ls: ls + ls[:1], "repeats period 20"),
    (lambda ls: [x for x in ls if not (x.startswith(f"{8.0:14.6E}") and f"{0.0:10.3f} {1:5d}" in x)],
     "lacks mode 1 at period 8"),
    (lambda ls: [x for x in ls if f"{0.0:10.3f} {0.0:10.3f}" not in x], "no surge mean drift in the unidirectional"),
    (lambda ls: [ls[0].replace(ls[0].split()[4], "9.000000E+00", 1)] + ls[1:], "modulus 9 disagrees"),
    (lambda ls: ls[:1] + ["20.0 0.0 0.0 1 x 0.0 1.0 0.0"] + ls[1:], "is not numeric"),
    (lambda ls: ls + [f"{-1.0:14.6E} {0.0:10.3f} {0.0:10.3f} {1:5d} 1.0 0.0 1.0 0.0"], "period -1 s is not allowed"),
])
def test_wamit_mean_drift_damage_is_refused_naming_the_file_and_line(tmp_path, fn, words):
    from semisub.hydro.wamit import read_wamit_drift

    path = _write_drift(tmp_path / "plat")
    _edit(path, fn)
    with pytest.raises(HydrodynamicsError) as err:
        read_wamit_drift(path, length=L, rho=RHO, g=G)
    _one_line(err.value, str(path))
    assert words in str(err.value)


def test_the_wamit_source_carries_the_drift_file_it_is_told_to_read(wamit, tmp_path):
    """hydrodynamics.wamit_drift = 'pressure' reads the .9 beside the .1/.3/.hst; the loads' drift
    coefficients are the file's; a missing .9 is refused naming it; the key with another source is
    refused."""
    from semisub.config import load_config
    from semisub.loads import drift_coefficients
    from semisub.pipeline import build_hydrodynamics, build_platform

    stem, _ = wamit
    _write_drift(stem, ".9")
    from pathlib import Path

    chapter5 = Path(__file__).resolve().parents[1] / "examples" / "chapter5.toml"
    cfg = load_config(chapter5, ['hydrodynamics.source="wamit"', f'hydrodynamics.file="{stem}"',
                                 f"hydrodynamics.wamit_length={L}", f"hydrodynamics.water_density={RHO}",
                                 f"hydrodynamics.gravity={G}", 'hydrodynamics.wamit_drift="pressure"'])
    h = build_hydrodynamics(cfg.hydrodynamics, cfg.platform)
    w, coef, defect = drift_coefficients(build_platform(cfg), None, h)
    np.testing.assert_allclose(coef[:, 0], [DRIFT[p][0] * RHO * G * L for p in sorted(DRIFT, reverse=True)], rtol=1e-6)
    stem.with_suffix(".9").unlink()
    with pytest.raises(HydrodynamicsError, match=r"\.9' does not exist"):
        build_hydrodynamics(cfg.hydrodynamics, cfg.platform)
    with pytest.raises(ConfigError, match="hydrodynamics.wamit_drift is not allowed with hydrodynamics.source = 'fitted'"):
        load_config(chapter5, ['hydrodynamics.wamit_drift="momentum"'])


def test_a_wamit_1_file_cut_short_is_named_when_the_3_file_has_more_periods(tmp_path):
    """Found by the fuzz test on a fresh clone: a .1 file cut before its 12 s rows made the .3 reader
    refuse naming only the .3 file; the .1 file, the damaged one, is now named too."""
    stem, _ = _write_wamit(tmp_path)
    one = stem.with_suffix(".1")
    _edit(one, lambda ls: [x for x in ls if not x.split() or float(x.split()[0]) != 12.0])
    with pytest.raises(HydrodynamicsError) as err:
        _read(stem)
    _one_line(err.value, str(one))
