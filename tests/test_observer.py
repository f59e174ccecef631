"""Section 4.4 modal observer: measurement matrix, placement, separation, refusals."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest
from scipy import linalg

from semisub.control import design_imsc
from semisub.errors import DesignError
from semisub.observer import ObserverOptions, combined_system, design_observer, measurement_matrix
from semisub.observer.modal import kalman_observer_gain, place_observer_gain

from .test_control_imsc import REQUESTS

TARGETS = {("rigid", 2): -0.0274, ("rigid", 3): -0.0162 + 0.0624j, ("elastic", 1): -0.3356 + 2.8894j,
           ("elastic", 2): -1.5806 + 12.8703j, ("elastic", 3): -0.5981 + 40.8849j}


@pytest.fixture(scope="module")
def setup(example_model):
    m = example_model
    d = design_imsc(m.basis, m.state_space.a, m.state_space.cholesky, REQUESTS, (), m.eom.dof_names)
    b = m.basis
    observed = [b.mode("rigid", 1)] + [b.mode(c, k) for (c, k) in TARGETS]
    targets = {b.mode(c, k).index: v for (c, k), v in TARGETS.items()}
    return m, d, observed, targets


def test_measurement_matrix_selects_velocities(example_model):
    names = example_model.eom.dof_names
    c = measurement_matrix(names, ("surge", "q1"))
    assert c.shape == (2, 20) and c[0, 0] == 1 and c[1, 2] == 1 and c.sum() == 2
    with pytest.raises(DesignError, match="bogus"):
        measurement_matrix(names, ("bogus",))


@pytest.mark.parametrize("placement", ["min_noise", "decoupled", "full"])
def test_observer_eigenvalues_at_targets(setup, placement):
    m, d, observed, targets = setup
    o = design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                        d.modal_applied_gain, targets=targets, options=ObserverOptions(placement=placement))
    ev = o.observer_eigenvalues
    lam = linalg.eigvals(m.basis.lam - o.mu @ o.c_star)
    assert np.allclose(np.sort_complex(ev), np.sort_complex(lam))
    for (c, k), v in TARGETS.items():
        assert np.min(np.abs(ev - v)) < 1e-6 * max(1, abs(v))
    # The unobservable surge zero mode (no velocity) stays at 0; residual modes unchanged.
    assert np.min(np.abs(ev)) < 1e-12
    for mode in m.basis.modes[6:]:
        assert np.min(np.abs(ev - mode.eigenvalue)) < 1e-9 * abs(mode.eigenvalue)


def _off_block(m, o, observed):
    e = m.basis.lam - o.mu @ o.c_star
    cols = [c for mm in observed[1:] for c in range(mm.columns.start, mm.columns.stop)]
    blk = e[np.ix_(cols, cols)]
    mask = np.ones_like(blk, dtype=bool)
    start = 0
    for mm in observed[1:]:
        mask[start:start + mm.size, start:start + mm.size] = False
        start += mm.size
    return np.abs(blk[mask]).max() / np.abs(blk).max()


def test_decoupled_observer_error_is_block_diagonal(setup):
    m, d, observed, targets = setup
    dec = design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                          d.modal_applied_gain, targets=targets, options=ObserverOptions(placement="decoupled"))
    full = design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                           d.modal_applied_gain, targets=targets, options=ObserverOptions(placement="full"))
    assert _off_block(m, dec, observed) < 1e-7
    assert _off_block(m, full, observed) > 1e-3  # the full placement couples the modes' errors


def test_separation_principle_with_exact_imsc(setup):
    # With G_a = G (exact modal control) Eq. 4.60 is block triangular.
    m, d, observed, targets = setup
    o = design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain, d.gain, targets=targets,
                        options=ObserverOptions(placement="decoupled"))
    comb = linalg.eigvals(combined_system(m.basis.lam, d.gain, d.gain, o.mu, o.c_star))
    parts = np.concatenate([linalg.eigvals(m.basis.lam + d.gain), linalg.eigvals(m.basis.lam - o.mu @ o.c_star)])
    assert np.allclose(np.sort_complex(comb), np.sort_complex(parts), atol=1e-8)


def test_unstable_combined_system_is_refused(setup):
    m, d, observed, targets = setup
    with pytest.raises(DesignError, match="unstable"):
        design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                        -3 * d.gain, targets=targets)


def test_unplaceable_targets_are_refused(setup):
    m, d, observed, targets = setup
    zero = m.basis.mode("rigid", 1)
    with pytest.raises(DesignError, match="unobservable"):
        design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                        d.modal_applied_gain, targets={**targets, zero.index: -0.01})
    with pytest.raises(DesignError, match="negative real part"):
        design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                        d.modal_applied_gain, targets={**targets, m.basis.mode("elastic", 1).index: 0.1 + 2j})
    # A mode the sensors cannot see: pitch measured nowhere but the beam can't fix surge 2
    with pytest.raises(DesignError, match="unobservable|cannot"):
        design_observer(m.basis, m.eom.dof_names, ("q8",), observed, d.gain,
                        d.modal_applied_gain, targets=targets, options=ObserverOptions(placement="decoupled"))


def test_place_observer_gain_on_a_small_system_matches_place_poles():
    a = np.array([[0.0, 1.0], [-4.0, -0.1]])
    c = np.array([[1.0, 0.0]])
    mu = place_observer_gain(a, c, np.array([-1 + 2j, -1 - 2j]), ["test"])
    ref = ct.place(a.T, c.T, [-1 + 2j, -1 - 2j]).T
    assert np.allclose(mu, ref)


def test_kalman_gain_matches_python_control_lqe():
    a = np.array([[0.0, 1.0], [-4.0, -0.1]])
    c = np.array([[0.0, 1.0]])
    w = np.diag([0.0, 2.0])
    v = np.array([[0.05]])
    mu = kalman_observer_gain(a, c, w, v)
    ref, _, _ = ct.lqe(a, np.eye(2), c, w, v)
    assert np.allclose(mu, ref, rtol=1e-8)


def test_min_noise_gain_injects_less_noise_than_the_other_placements(setup):
    m, d, observed, targets = setup
    sigma = np.array([4.3e-3, 1.2e-4, 1.0e-3, 1.5e-4, 6.7e-4, 1.4e-4, 3.5e-4, 1.2e-4, 1.1e-4, 7.7e-5])
    gains = {}
    for placement in ("min_noise", "decoupled", "full"):
        o = design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                            d.modal_applied_gain, targets=targets,
                            options=ObserverOptions(placement=placement, noise_weights=sigma))
        gains[placement] = np.linalg.norm(o.mu * sigma[None, :])
    assert gains["min_noise"] < 0.2 * gains["full"]
    assert gains["min_noise"] < 0.2 * gains["decoupled"]


def _small_observer_problem():
    """A 4-state modal system (a real mode, a damped pair, a real mode) seen by 3 sensors."""
    rng = np.random.default_rng(3)
    lam = linalg.block_diag([[-0.03]], [[-0.01, 0.5], [-0.5, -0.01]], [[-0.2]])
    c = rng.normal(size=(3, 4)) * np.array([1e-3, 1.0, 1.0, 10.0])
    targets = np.array([-0.05, -0.3 + 0.6j, -0.3 - 0.6j, -0.4])
    sigma = np.array([1.0, 0.2, 0.05])
    return lam, c, targets, sigma


def test_error_variance_gradient_matches_finite_differences():
    from semisub.observer.modal import _error_variance_and_gradient, _real_block

    lam, c, targets, sigma = _small_observer_problem()
    f = _real_block(targets)
    r = np.linalg.qr(c / sigma[:, None], mode="reduced")[1]
    h = r + 0.1 * np.random.default_rng(4).normal(size=r.shape)
    cost, grad = _error_variance_and_gradient(h, lam, r, f)
    fd = np.zeros_like(h)
    for idx in np.ndindex(h.shape):
        step = 1e-6 * max(1.0, abs(h[idx]))
        hp, hm = h.copy(), h.copy()
        hp[idx] += step
        hm[idx] -= step
        fd[idx] = (_error_variance_and_gradient(hp, lam, r, f)[0]
                   - _error_variance_and_gradient(hm, lam, r, f)[0]) / (2 * step)
    assert np.allclose(grad, fd, rtol=1e-5, atol=1e-8 * np.abs(fd).max())


def test_min_noise_gain_minimises_the_estimate_variance_the_noise_causes():
    """Against an independent computation on the full sensor set: the error covariance of
    (Λ − μC) P + P (Λ − μC)ᵀ + μ diag(σ²) μᵀ = 0 (scipy Lyapunov), E‖diag(σ)⁻¹ C ε‖²; no
    pole-placing gain from a finite-difference search on the unreduced parametrisation is better."""
    from scipy import optimize

    from semisub.observer.modal import _real_block, min_noise_observer_gain

    lam, c, targets, sigma = _small_observer_problem()

    def variance(mu):
        a = lam - mu @ c
        p = linalg.solve_continuous_lyapunov(a, -(mu * sigma**2) @ mu.T)
        ct = c / sigma[:, None]
        return float(np.trace(ct @ p @ ct.T))

    mu = min_noise_observer_gain(lam, c, targets, sigma, ["test"])
    assert np.allclose(np.sort_complex(linalg.eigvals(lam - mu @ c)), np.sort_complex(targets), atol=1e-8)
    f = _real_block(targets)

    def via_h(x):  # every pole-placing gain, μᵀ = H V⁻¹ on the full ℓ × n parameter
        hh = x.reshape(c.shape)
        v = linalg.solve_sylvester(lam.T, -f, c.T @ hh)
        return (hh @ linalg.inv(v)).T

    fd = optimize.minimize(lambda x: np.log(variance(via_h(x))), c.ravel(), method="L-BFGS-B",
                           options={"maxfun": 100000})
    assert variance(mu) <= np.exp(fd.fun) * (1 + 1e-6)


def test_structured_eigenvalues_equal_the_dense_ones(setup):
    """Combined (Eq. 4.60) and observer eigenvalues from the block-triangular reductions against
    scipy on the dense 4N and 2N matrices."""
    from semisub.observer.modal import combined_eigenvalues

    m, d, observed, targets = setup
    o = design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.modal_applied_gain,
                        d.modal_applied_gain, targets=targets)
    lam = m.basis.lam
    for g in (d.gain, d.modal_applied_gain):
        dense = np.sort_complex(linalg.eigvals(combined_system(lam, g, d.modal_applied_gain, o.mu, o.c_star)))
        ours = combined_eigenvalues(lam, g, d.modal_applied_gain, o.mu, o.c_star)
        for z in dense:
            assert np.min(np.abs(ours - z)) <= 1e-7 * max(abs(z), 1.0)
    dense_obs = linalg.eigvals(lam - o.mu @ o.c_star)
    for z in o.observer_eigenvalues:
        assert np.min(np.abs(dense_obs - z)) <= 1e-7 * max(abs(z), 1.0)
    assert np.allclose(o.c_star, measurement_matrix(m.eom.dof_names, m.eom.dof_names) @ m.basis.p)


def test_block_diagonal_eigenvalues_are_the_dense_ones():
    """Issue 40: the residual modes' eigenvalues of Eq. (4.60) block by block (1 × 1 and 2 × 2 blocks
    of Λ) equal scipy's dense ``eigvals``; a matrix coupled beyond its blocks gets the dense ones."""
    from scipy import linalg

    from semisub.observer.modal import block_diagonal_eigenvalues

    rng = np.random.default_rng(4)
    blocks = [rng.standard_normal((k, k)) for k in (1, 2, 2, 1, 1, 2)]
    m = linalg.block_diag(*blocks)
    got = block_diagonal_eigenvalues(m)
    assert np.allclose(np.sort_complex(got), np.sort_complex(linalg.eigvals(m)), rtol=1e-13, atol=1e-13)
    m[0, 5] = 0.3  # coupled across blocks
    assert np.allclose(np.sort_complex(block_diagonal_eigenvalues(m)), np.sort_complex(linalg.eigvals(m)),
                       rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("spill", [0.0, 1e-3])
def test_the_combined_eigenvalues_are_eq_4_60s_dense_ones(setup, spill):
    """Eq. (4.60)'s 4N eigenvalues without forming it (issue 40): with the forces realising the design
    exactly (G_a = G, the separation principle: closed loop ∪ observer ∪ the other modes, nothing of
    size 2N solved) and with control spillover (G_a ≠ G: the reduced |C| + 2N problem), against
    scipy's dense eigenvalues of :func:`combined_system` (1e-9 relative)."""
    from semisub.observer.modal import combined_eigenvalues

    m, d, observed, targets = setup
    o = design_observer(m.basis, m.eom.dof_names, m.eom.dof_names, observed, d.gain,
                        d.modal_applied_gain, targets=targets)
    g = d.gain
    # exact: the design realised as designed (Chapter 5's default forces do: G_a = G bit for bit);
    # with spillover: these requests' realised gain, perturbed further
    ga = g.copy() if not spill else d.modal_applied_gain + spill * np.abs(g).max() * (
        np.random.default_rng(3).standard_normal(g.shape) * (g != 0))
    assert np.array_equal(g, ga) == (not spill)
    fast = combined_eigenvalues(m.basis.lam, g, ga, o.mu, o.c_star, o.observer_eigenvalues)
    assert np.array_equal(fast, combined_eigenvalues(m.basis.lam, g, ga, o.mu, o.c_star)) == bool(spill)
    dense = linalg.eigvals(combined_system(m.basis.lam, g, ga, o.mu, o.c_star))
    assert fast.size == dense.size
    for z in dense:
        assert np.min(np.abs(fast - z)) <= 1e-9 * max(abs(z), 1.0), z
