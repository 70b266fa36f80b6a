"""A path between its exact computations: length and generalized force from the last two.

The path engine costs about a millisecond for the 50 MoBL-ARMS paths (tori and ellipsoids iterate),
and MuJoCo's RK4 evaluates the forces four times per step, at t, t + h/2 (twice) and t + h. With a
step ``h`` given (:mod:`.forces`), a path is computed exactly when the simulation time has moved on
by at least :data:`STEP_SHARE` of a step since its last exact computation (once per RK4 step, at the
step's last stage), when time went back (``mj_resetData``, ``mj_setState``), or before any; every
other evaluation carries it over from its last exact pose q_e. The schedule follows the time alone,
so a run is the same whether it is stepped in a loop or by ``mujoco.rollout``, and extra
``mj_forward`` calls between steps change nothing.

- generalized force per unit tension Q = -dL/dq (``nv``) on the secant through the last two exact
  computations, if they were one step apart: ``Q(q) = Q_e + s (Q_e - Q_p)`` with ``s`` the
  projection of ``q - q_e`` on ``d = q_e - q_p``. In one free coordinate (modules 2 to 4) this is the
  directional second derivative of the length, so Q is off by O(|q - q_e|^2); across several
  coordinates the part of ``q - q_e`` off the last step's direction gets Q_e alone;
- length on the secant of the exact lengths, ``L_e + s (L_e - L_p)``, and the trapezoid of Q for the
  part of ``q - q_e`` off it.

No carry-over reaches further than :data:`MAX_STEP` (rad or m) in any generalized position, and none
follows a path that was not smooth between its last two exact computations: where the length changed
otherwise than its generalized force says (:data:`SMOOTH_M`, :data:`SMOOTH_RATIO`) or the generalized
force itself jumped (:data:`JUMP_M`), as when EDCM's torus wraps it through the ring or lets it go, or
a conditional point switches. Then the path is computed at every evaluation for the next
:data:`HOLD_STEPS` steps: a torus that lets go and wraps again every few steps (EDCM in the
schutte2014 wrist, as is) is computed at every stage throughout. Positions are taken in
degree-of-freedom order (``dof_qpos``), so this serves models of hinges and slides only.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from upexdyn_mj.runtime.registry import CACHE

__all__ = [
    "MAX_STEP",
    "SECANT_MIN",
    "SMOOTH_M",
    "SMOOTH_RATIO",
    "JUMP_M",
    "HOLD_STEPS",
    "STEP_SHARE",
    "STATE_COLUMNS",
    "due",
    "carried",
    "record_exact",
    "forget",
]

MAX_STEP = 0.005
"""rad or m: the farthest any generalized position may be from q_e for a carry-over (a 1 ms step at 5 rad/s;
faster motion is computed exactly)"""
SECANT_MIN = 1e-9
"""rad or m: a shorter last step gives no secant (its difference of Q would be round-off)"""
SMOOTH_M = 1e-7
"""m: the length's change over the last step may differ this much from the trapezoid of its generalized
force (the trapezoid's own error is below 1e-9 m over a 2e-3 rad step)..."""
SMOOTH_RATIO = 0.2
"""...plus this share of it: OpenSim applies the tension of an ellipsoid or torus wrap along tangent
lines that are not the length's gradient, 10% off at most in MoBL-ARMS (FCU)"""
JUMP_M = 1e-3
"""m: a generalized force per unit tension (a moment arm) changing more than this over one step jumped
(smoothly it changes by 0.03 m/rad times the step, 6e-5 m at 2 rad/s)"""
HOLD_STEPS = 10.0
"""steps computed at every evaluation after a path was found not smooth"""
STEP_SHARE = 0.75
"""a path is computed again once time has moved this share of a step past its last exact computation:
RK4's last stage (h) does, its middle stages (h/2) and the next step's first (0) do not"""
STATE_COLUMNS = 6
"""per actuator: t_e [s], 1 if q_e is set, L_e [m], 1 if q_p is set (one step before q_e), L_p [m], the
time [s] up to which every evaluation is exact"""
(_TIME, _HAS_E, _LENGTH, _HAS_P, _LENGTH_P, _EXACT_UNTIL) = range(STATE_COLUMNS)


def forget(states: np.ndarray) -> None:
    """Drop every actuator's exact computations and hold (``states`` of shape (nu, :data:`STATE_COLUMNS`)): the
    next evaluation of each path is exact. For a run taken up again from an earlier state, whose exact
    computations belong to the trajectory it left."""
    states[:, _HAS_E] = 0.0
    states[:, _HAS_P] = 0.0
    states[:, _EXACT_UNTIL] = -np.inf


@njit(cache=CACHE, error_model="numpy")
def due(state, time_s: float, step_s: float) -> bool:  # type: ignore[no-untyped-def]
    """Whether the evaluation at ``time_s`` computes the path exactly (``step_s`` 0: always)."""
    if step_s <= 0.0 or state[_HAS_E] == 0.0 or time_s < state[_EXACT_UNTIL]:
        return True
    since = time_s - state[_TIME]
    return since < 0.0 or since >= STEP_SHARE * step_s


@njit(cache=CACHE, error_model="numpy")
def record_exact(state, time_s, length_m, q, qe, qp, Qe, Qp, qpos, dof_qpos, step_s) -> None:  # type: ignore[no-untyped-def]
    """Keep an exact computation at ``time_s`` (length, ``q`` its Q) as q_e; the one before becomes q_p if
    it was one step earlier (else there is no secant)."""
    since = time_s - state[_TIME]
    if since < 0.0:  # time went back: the hold of another trajectory does not apply
        state[_EXACT_UNTIL] = -np.inf
    if state[_HAS_E] == 1.0 and STEP_SHARE * step_s <= since <= (2.0 - STEP_SHARE) * step_s:
        qp[:] = qe
        Qp[:] = Qe
        state[_LENGTH_P] = state[_LENGTH]
        state[_HAS_P] = 1.0
    else:
        state[_HAS_P] = 0.0
    for dof in range(q.shape[0]):
        qe[dof] = qpos[dof_qpos[dof]]
    Qe[:] = q
    state[_TIME] = time_s
    state[_LENGTH] = length_m
    state[_HAS_E] = 1.0


@njit(cache=CACHE, error_model="numpy")
def carried(state, time_s, step_s, q, qe, qp, Qe, Qp, qpos, dof_qpos) -> tuple[bool, float]:  # type: ignore[no-untyped-def]
    """(done, length [m]) carried over to ``qpos``, ``q`` set to its Q; not done when too far from q_e or
    after a step that was not smooth (then every evaluation is exact for :data:`HOLD_STEPS` steps)."""
    nv = q.shape[0]
    dq_d = 0.0
    d_d = 0.0
    by_force = 0.0  # the length change over the last step by the trapezoid of Q
    secant = state[_HAS_P] == 1.0
    for dof in range(nv):
        dq = qpos[dof_qpos[dof]] - qe[dof]
        if abs(dq) > MAX_STEP:
            return False, 0.0
        d = qe[dof] - qp[dof]
        if abs(d) > MAX_STEP:  # the last two exact poses are not neighbours
            secant = False
        if secant and abs(Qe[dof] - Qp[dof]) > JUMP_M:
            state[_EXACT_UNTIL] = time_s + HOLD_STEPS * step_s
            return False, 0.0
        dq_d += dq * d
        d_d += d * d
        by_force -= 0.5 * (Qe[dof] + Qp[dof]) * d
    if secant:
        by_length = state[_LENGTH] - state[_LENGTH_P]
        if abs(by_length - by_force) > SMOOTH_M + SMOOTH_RATIO * abs(by_force):
            state[_EXACT_UNTIL] = time_s + HOLD_STEPS * step_s
            return False, 0.0
    s = dq_d / d_d if secant and d_d > SECANT_MIN * SECANT_MIN else 0.0
    length_m = state[_LENGTH] + s * (state[_LENGTH] - state[_LENGTH_P])
    for dof in range(nv):
        q[dof] = Qe[dof] + s * (Qe[dof] - Qp[dof])
        off = (qpos[dof_qpos[dof]] - qe[dof]) - s * (qe[dof] - qp[dof])  # the part off the secant
        length_m -= 0.5 * (Qe[dof] + q[dof]) * off
    return True, length_m
