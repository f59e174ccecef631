r"""Actuators a user can build (issue 24, beyond the text): their dynamics, their limits, and a
time-domain run that respects both.

Every strategy computes a commanded force on the model's DOFs, ``F_c`` (N).  The actuators
deliver it: actuator j pushes with force ``u_j`` along its column ``b_j`` of generalised force per
newton (a unit vector for a force on one DOF or a mass damper's stroke; ``[d; r × d]`` on the
platform's DOFs for a thruster at ``r`` pushing along ``d``), so ``F = B u``.  The commanded force
is split into what the actuators can deliver, ``u_c = B⁺ F_c``, and the rest ``(I − B B⁺) F_c``
(zero for an IMSC, whose forces are realised by these actuators; an ideal force for the
centralised baselines, which push on every DOF).

* **Dead time** τ: ``u_c`` delayed by ``D = ⌈τ/T⌉`` samples (exact for a whole number of samples,
  the zero-order hold's own delay apart; ``control.dead_time`` plus the actuator's own).
* **Bandwidth** ω_b (first order, ``u̇ = ω_b (u_c − u)``): with the command held over each sample
  the exact lag state is ``f(k+1) = a f(k) + (1 − a) u_c(k)``, ``a = e^{−ω_b T}``, and the force
  applied over sample k is its mean there, ``(1 − β) f(k) + β u_c(k)`` with
  ``β = 1 − (1 − a)/(ω_b T)``: the impulse the plant receives over each sample is exact.
* **Limits** (time domain only, :func:`saturated_run`): the rate ``|u̇| ≤ ṙ`` as a step limit
  ``ṙ T`` per sample, then the force ``|u| ≤ u_max``; a mass damper's end stops at ± its stroke
  limit as a stiff spring and dashpot beyond them (:func:`end_stop`).

The linear parts (delay, lag) are one discrete system in series with the controller
(:func:`device_block`, :func:`in_series`), so the frequency-domain statistics, the effort
matching and the time-domain run all see them; the exported controller is the design's, without
them (they belong to the hardware).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..conventions import RIGID_DOFS
from ..dynamics.lti import DiscreteSystem
from ..errors import ModelError


@dataclass(frozen=True)
class Actuator:
    """One actuator (module docstring).

    Attributes
    ----------
    name : str
        a DOF name (a force on that DOF, or a mass damper's stroke) or a thruster's (``t1``…).
    column : (N,)
        generalised force on the model's DOFs per newton of actuator force.
    kind : {"force", "mass_damper", "thruster"}
    bandwidth : float or None [rad/s]
        first-order bandwidth (None: instantaneous).
    dead_time : float [s]
    force_limit : float or None [N]
        |u| ≤ force_limit (time domain; reported against).
    rate_limit : float or None [N/s]
    """

    name: str
    column: NDArray
    kind: str = "force"
    bandwidth: float | None = None
    dead_time: float = 0.0
    force_limit: float | None = None
    rate_limit: float | None = None

    def delay_samples(self, dt: float) -> int:
        """⌈τ/T⌉ (a whole number of samples within 1e-9 counts as that number)."""
        return int(math.ceil(self.dead_time / dt - 1e-9)) if self.dead_time > 0 else 0

    @property
    def ideal(self) -> bool:
        """No dynamics (the limits are the time-domain run's)."""
        return self.bandwidth is None and self.dead_time == 0


def thruster_column(name: str, position, direction, dof_names: tuple[str, ...]) -> NDArray:
    """A thruster's generalised force per newton on the model's DOFs: ``[d; r × d]`` (surge, sway,
    heave; roll, pitch, yaw about the reference point O) restricted to the rigid DOFs the model
    keeps, ``r`` the position [m] from O and ``d`` the unit direction.  Refused when it pushes on
    none of them."""
    r = np.asarray(position, float)
    d = np.asarray(direction, float)
    if r.shape != (3,) or d.shape != (3,) or not np.all(np.isfinite(r)) or not np.all(np.isfinite(d)):
        raise ModelError(f"thruster {name}: position and direction must be three finite numbers each")
    big = float(np.max(np.abs(d)))
    if big == 0:
        raise ModelError(f"thruster {name}: direction = {d.tolist()} is not allowed: it must not be zero")
    d = d / big  # scaled first: no underflow or overflow in the norm
    d = d / float(np.linalg.norm(d))
    gen = dict(zip(RIGID_DOFS, np.concatenate([d, np.cross(r, d)])))
    col = np.array([gen.get(k, 0.0) for k in dof_names])
    scale = max(1.0, float(np.max(np.abs(r))))
    if not np.any(np.abs(col) > 1e-12 * scale):
        kept = [k for k in dof_names if k in RIGID_DOFS]
        raise ModelError(f"thruster {name} at {r.tolist()} m pushing along {d.round(6).tolist()} moves none of the "
                         f"platform's DOFs ({', '.join(kept)}): it cannot act on this model")
    return col


def input_matrix(actuators: tuple[Actuator, ...], n: int) -> NDArray:
    """``B`` (N × m): the actuators' columns."""
    return np.column_stack([a.column for a in actuators]) if actuators else np.zeros((n, 0))


def device_block(actuators: tuple[Actuator, ...], n: int, dt: float) -> DiscreteSystem | None:
    """The actuators' linear dynamics as one discrete system, commanded force F_c (N) → applied
    force F (N) (module docstring); None when every actuator is ideal (F = F_c)."""
    if not actuators or all(a.ideal for a in actuators):
        return None
    b = input_matrix(actuators, n)
    p = np.linalg.pinv(b)
    rest = np.eye(n) - b @ p
    blocks = []  # per actuator: (A, B, C, D) from its command u_c to its force
    for act in actuators:
        k = act.delay_samples(dt)
        # the delay line s(k+1) = shift(s) + e₁ u_c, output s_k (k samples late)
        a_del = np.eye(k, k, -1)
        b_del = np.eye(k, 1)
        c_del = np.eye(1, k, k - 1) if k else np.zeros((1, 0))
        d_del = np.zeros((1, 1)) if k else np.ones((1, 1))
        if act.bandwidth is None:
            blocks.append((a_del, b_del, c_del, d_del))
            continue
        wt = act.bandwidth * dt
        al = math.exp(-wt)
        beta = 1.0 - (1.0 - al) / wt if wt > 1e-8 else 0.5 * wt
        # the lag on the delayed command v = c_del s + d_del u_c
        a_ = np.block([[a_del, np.zeros((k, 1))], [(1 - al) * c_del, np.full((1, 1), al)]])
        b_ = np.vstack([b_del, (1 - al) * d_del])
        c_ = np.hstack([beta * c_del, np.full((1, 1), 1 - beta)])
        d_ = beta * d_del
        blocks.append((a_, b_, c_, d_))
    sizes = [blk[0].shape[0] for blk in blocks]
    ns = sum(sizes)
    a = np.zeros((ns, ns))
    bb = np.zeros((ns, n))
    c = np.zeros((n, ns))
    d = rest.copy()
    at = 0
    for j, (aj, bj, cj, dj) in enumerate(blocks):
        s = slice(at, at + sizes[j])
        a[s, s] = aj
        bb[s] = bj @ p[j : j + 1]
        c[:, s] = b[:, j : j + 1] @ cj
        d += b[:, j : j + 1] @ dj @ p[j : j + 1]
        at += sizes[j]
    return DiscreteSystem(a, bb, c, d, dt)


def in_series(first: DiscreteSystem, then: DiscreteSystem | None) -> DiscreteSystem:
    """``then`` driven by ``first``'s output (states ``[first; then]``); ``first`` itself when
    ``then`` is None."""
    if then is None:
        return first
    n1, n2 = first.a.shape[0], then.a.shape[0]
    a = np.block([[first.a, np.zeros((n1, n2))], [then.b @ first.c, then.a]])
    b = np.vstack([first.b, then.b @ first.d])
    c = np.hstack([then.d @ first.c, then.c])
    return DiscreteSystem(a, b, c, then.d @ first.d, first.dt)


@dataclass(frozen=True)
class EndStop:
    """A mass damper's end stops: beyond ± ``limit`` [m] of stroke DOF ``dof`` a spring ``k`` and
    dashpot ``c`` push the mass back (:func:`end_stop`)."""

    name: str
    dof: int
    limit: float
    stiffness: float
    damping: float


def end_stop(name: str, dof: int, limit: float, mass: float, dt: float) -> EndStop:
    """End stops as stiff as the sampling allows: a buffer of natural frequency ω_s = 0.2 π/T
    (a tenth of the Nyquist frequency, so the explicit contact force stays stable) and damping
    ratio 0.5 on the damper's mass."""
    ws = 0.2 * math.pi / dt
    return EndStop(name, dof, float(limit), mass * ws**2, 2 * 0.5 * mass * ws)


def end_stops(dampers, names: tuple[str, ...], dt: float) -> tuple[EndStop, ...]:
    """The end stops (:func:`end_stop`) of every mass damper with a stroke limit, on its stroke DOF."""
    return tuple(end_stop(d.name, names.index(d.name), d.stroke_limit, d.mass, dt)
                 for d in dampers if d.stroke_limit is not None)


@dataclass(frozen=True)
class SaturatedRun:
    """What :func:`saturated_run` returns.

    Attributes
    ----------
    states : (nx, K)
        the truth state
    force : (N, K)
        the control force applied (the end stops'
    force apart, ``stop_force``).
    actuator_force : (m, K)
        each actuator's force.
    force_limited : (m,)
        fraction of samples at the force limit
    rate_limited : (m,)
        at the rate limit.
    force_events, rate_events : (m,)
        entries into that limit.
    stop_events : (s,)
        impacts on the end stops (entries beyond the limit)
    stop_fraction : (s,).
    controller_states : (nz, K) or None
        the controller's state (``record_controller``).
    """

    states: NDArray
    force: NDArray
    stop_force: NDArray
    actuator_force: NDArray
    force_limited: NDArray
    rate_limited: NDArray
    force_events: NDArray
    rate_events: NDArray
    stop_events: NDArray
    stop_fraction: NDArray
    controller_states: NDArray | None = None


def _entries(flags: NDArray) -> NDArray:
    """Per row, how often a boolean record switches on."""
    if flags.shape[1] == 0:
        return np.zeros(flags.shape[0], int)
    return np.sum(flags[:, 1:] & ~flags[:, :-1], axis=1) + flags[:, 0]


def saturated_run(truth: DiscreteSystem, c_meas: NDArray, ctrl: DiscreteSystem | None,
                  actuators: tuple[Actuator, ...], stops: tuple[EndStop, ...], wave: NDArray, noise: NDArray,
                  x0: NDArray, z0: NDArray | None = None, record_from: int = 0, drag=None, *,
                  known: NDArray | None = None, physical: NDArray | None = None,
                  record_controller: bool = False) -> SaturatedRun:
    """The closed loop stepped sample by sample with the actuators' limits and the end stops.

    Each sample: the controller's force split into the actuators' (``B⁺ F``) and the rest; each
    actuator's force moved at most ``rate_limit·T`` from the last sample's, then clipped at
    ``force_limit``; the end stops' force where a stroke lies beyond its limit; the truth plant
    stepped with the sum and the wave force.

    Parameters
    ----------
    truth : DiscreteSystem
        the truth plant, input the force on every DOF (N), state x (nx).
    c_meas : (ℓ, nx)
        measured velocities
    noise : (ℓ, K)
        their noise.
    ctrl : DiscreteSystem or None
        the controller with the devices' linear dynamics in series
        (:func:`in_series`), measurements → applied force before the limits; None: uncontrolled.
    actuators : tuple of Actuator
        their columns and limits.
    stops : tuple of EndStop
        the end stops.
    wave : (N, K)
        the wave force
    x0 : (nx,)
        the plant's starting state.
    z0 : (nz,) or None
        the controller's starting state (None: zero).
    record_from : int
        the first sample of the record (before it a lead-in): the records returned
        and the limits' counts start there.
    drag : :class:`semisub.simulate.drag.QuadraticDrag` or None
        the members' quadratic drag in
        place of its linearisation (its correction added to the rigid DOFs' force each sample).
    known : (p, K) or None
        further controller inputs known at each sample (after the
        measurements: the force the observer of Eq. (4.58) is told of, in ``semisub run``).
    physical : (2N, nx) or None
        the physical state ``[velocity; displacement]`` from the plant's
        state (the end stops read it); None: the plant's first 2N states are physical.
    record_controller : bool
        also return the controller's state at every sample.
    """
    n, k_steps = truth.b.shape[1], wave.shape[1]
    nx = truth.a.shape[0]
    b = input_matrix(actuators, n)
    p = np.linalg.pinv(b) if actuators else np.zeros((0, n))
    m = b.shape[1]
    lim = np.array([a.force_limit if a.force_limit is not None else np.inf for a in actuators])
    step = np.array([a.rate_limit * truth.dt if a.rate_limit is not None else np.inf for a in actuators])
    xs = np.empty((nx, k_steps))
    fs = np.zeros((n, k_steps))
    stop_f = np.zeros((len(stops), k_steps))
    us = np.zeros((m, k_steps))
    at_f = np.zeros((m, k_steps), bool)
    at_r = np.zeros((m, k_steps), bool)
    beyond = np.zeros((len(stops), k_steps), bool)
    x = np.array(x0, float)
    z = None if ctrl is None else (np.zeros(ctrl.a.shape[0]) if z0 is None else np.array(z0, float))
    zs = np.empty((z.size, k_steps)) if record_controller and z is not None else None
    rows = np.eye(2 * n, nx) if physical is None else np.asarray(physical, float)
    sd_rows = [(rows[s.dof], rows[n + s.dof]) for s in stops]
    prev = None
    sd = [(s.dof, s.limit, s.stiffness, s.damping) for s in stops]
    phi, gam = truth.a, truth.b
    for k in range(k_steps):
        xs[:, k] = x
        f = np.zeros(n)
        if ctrl is not None:
            y = c_meas @ x + noise[:, k]
            if known is not None:
                y = np.concatenate([y, known[:, k]])
            if zs is not None:
                zs[:, k] = z
            fc = ctrl.c @ z + ctrl.d @ y
            z = ctrl.a @ z + ctrl.b @ y
            u = p @ fc
            rest = fc - b @ u
            if prev is not None:
                lo, hi = prev - step, prev + step
                at_r[:, k] = (u < lo) | (u > hi)
                u = np.clip(u, lo, hi)
            at_f[:, k] = np.abs(u) > lim
            u = np.clip(u, -lim, lim)
            prev = u
            us[:, k] = u
            f = b @ u + rest
        fs[:, k] = f
        total = wave[:, k] + f
        if drag is not None:
            total[: len(drag.idx)] += drag.force(k, x[: len(drag.idx)])
        for i, (j, limit, ks, cs) in enumerate(sd):
            s, v = sd_rows[i][1] @ x, sd_rows[i][0] @ x
            if abs(s) > limit:
                beyond[i, k] = True
                stop_f[i, k] = -(ks * (s - math.copysign(limit, s)) + cs * v)
                total[j] += stop_f[i, k]
        x = phi @ x + gam @ total
    r = slice(record_from, None)
    at_f, at_r, beyond = at_f[:, r], at_r[:, r], beyond[:, r]
    return SaturatedRun(xs[:, r], fs[:, r], stop_f[:, r], us[:, r], at_f.mean(axis=1), at_r.mean(axis=1),
                        _entries(at_f), _entries(at_r), _entries(beyond), beyond.mean(axis=1),
                        None if zs is None else zs[:, r])
