"""semisub.hydro.drift: the far-field mean drift in any depth, against Capytaine in deep water, the
exact bottom-mounted cylinder in finite depth and the energy a floating body does not absorb."""

from __future__ import annotations

import numpy as np
import pytest

from semisub.errors import HydrodynamicsError
from semisub.hydro.drift import energy_defect, far_field_amplitude, mean_drift

from ._maccamy_fuchs import far_field

cpt = pytest.importorskip("capytaine")
RHO, G = 1025.0, 9.81
THETA = np.linspace(-np.pi / 36, 2 * np.pi + np.pi / 36, 147)


def _solve(mesh, omegas, depth, free: bool):
    import xarray as xr

    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, -1.0)),
                            center_of_mass=(0, 0, -1.0))
    body.inertia_matrix = body.compute_rigid_body_inertia(rho=RHO)
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=RHO, g=G)
    test = xr.Dataset(coords={"omega": omegas, "radiating_dof": list(body.dofs), "wave_direction": [0.0],
                              "water_depth": [depth], "rho": [RHO], "g": [G], "theta": THETA})
    ds = cpt.BEMSolver().fill_dataset(test, body, progress_bar=False, hydrostatics=True)
    rao = cpt.post_pro.rao(ds) if free else 0 * cpt.post_pro.rao(ds)
    return ds, rao


def _ours(ds, rao, i: int, depth: float) -> tuple[float, float, float]:
    w = float(ds.omega[i])
    k = float(ds["wavenumber"].isel(omega=i))
    amp = far_field_amplitude(ds["kochin_diffraction"].isel(omega=i, wave_direction=0).values,
                              ds["kochin_radiation"].isel(omega=i).transpose("radiating_dof", "theta").values,
                              rao.isel(omega=i, wave_direction=0).values, w, k, depth, G)
    fx, fy = mean_drift(THETA, amp, 0.0, k, depth, RHO, G)
    return fx, fy, energy_defect(THETA, amp, 0.0)


@pytest.fixture(scope="module")
def floating():
    """A floating truncated cylinder (radius 1 m, draft 2 m), deep and 4 m deep water."""
    mesh = cpt.mesh_vertical_cylinder(length=4.0, radius=1.0, center=(0, 0, -1.0), resolution=(6, 32, 16)).immersed_part()
    ws = np.array([1.4, 2.0])
    return {d: (_solve(mesh, ws, d, True)) for d in (np.inf, 4.0)}


def test_deep_water_drift_is_capytaines(floating):
    from capytaine.post_pro.mean_drift_force import far_field_mean_drift_force

    ds, rao = floating[np.inf]
    ref = far_field_mean_drift_force(rao, ds)["drift_force_surge"]
    for i in range(ds.omega.size):
        fx, fy, _ = _ours(ds, rao, i, np.inf)
        assert fx == pytest.approx(complex(ref.isel(omega=i).values.ravel()[0]).real, rel=1e-6)
        assert abs(fy) < 1e-6 * abs(fx)  # the wave and the body are symmetric about y = 0


@pytest.mark.parametrize("depth", [np.inf, 4.0])
def test_a_floating_body_absorbs_no_energy(floating, depth):
    """The optical theorem on the total far field: it fixes K (finite depth) and the radiation part."""
    ds, rao = floating[depth]
    for i in range(ds.omega.size):
        assert abs(_ours(ds, rao, i, depth)[2]) < 0.02


def test_finite_depth_drift_of_the_fixed_bottom_mounted_cylinder_is_the_exact_one():
    """kh = 0.94 and 1.8 (where Capytaine 3.0's coefficient is 31 % and 5 % low): within 5 %."""
    h, kas = 3.0, np.array([0.312, 0.6])
    ws = np.sqrt(G * kas * np.tanh(kas * h))
    mesh = cpt.mesh_vertical_cylinder(length=h, radius=1.0, center=(0, 0, -h / 2), resolution=(0, 48, 18)).immersed_part()
    ds, rao = _solve(mesh, ws, h, False)
    for i, w in enumerate(ws):
        assert _ours(ds, rao, i, h)[0] == pytest.approx(far_field(w, 1.0, h, RHO, G), rel=0.05)


def test_angles_that_do_not_cover_the_circle_are_refused():
    with pytest.raises(HydrodynamicsError, match=r"increase over \[0, 2π\]"):
        mean_drift(np.linspace(0.1, 6.0, 10), np.ones(10), 0.0, 1.0, np.inf, RHO, G)


@pytest.mark.parametrize("depth", [np.inf, 4.0])
def test_the_far_fields_checks_compare_it_with_the_near_field(floating, depth):
    """FarField.checks: the fixed cylinder's optical theorem (2 %), and each DOF's radiated power
    through a large circle against ½ω²C_jj of Capytaine's radiation damping (5 % of the largest; the
    finite-depth factor K is what makes the 4 m case agree)."""
    from semisub.hydro.drift import far_field_from_dataset

    ds, _ = floating[depth]
    ff = far_field_from_dataset(ds.assign_coords(water_depth=[depth]))
    damping = ds["radiation_damping"].transpose("omega", "radiating_dof", "influenced_dof").values
    defect, power = ff.checks(damping)
    assert np.all(np.abs(defect) < 0.02)
    for j in (0, 2, 4):
        assert np.max(np.abs(power[:, j, 0] - power[:, j, 1])) < 0.05 * np.max(power[:, j, 1]), j
