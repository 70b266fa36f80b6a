"""A path between its exact computations: length and generalized force from the last two.

The path engine costs about a millisecond for the 50 MoBL-ARMS paths (tori and ellipsoids iterate),
and MuJoCo's RK4 evaluates the forces four times per step. With ``every = 4`` the engine computes
each path once per step (:mod:`.forces`); at the other evaluations, all within about one step of
the last exact pose q_e, the path is carried over from it:

- generalized force per unit tension Q = -dL/dq (``nv``) on the secant through the last two exact
  computations: ``Q(q) = Q_e + s (Q_e - Q_p)`` with ``s`` the projection of ``q - q_e`` on
  ``d = q_e - q_p``. In one free coordinate (modules 2 to 4) this is the directional second
  derivative of the length, so Q is off by O(|q - q_e|^2) (about 1e-9 m of moment arm at 3 rad/s);
  across several coordinates the part of ``q - q_e`` off the last step's direction gets Q_e alone;
- length by the trapezoid rule along the same segment, ``L = L_e - (Q_e + Q(q)) . (q - q_e) / 2``,
  off by O(|q - q_e|^3).

No carry-over reaches further than :data:`MAX_STEP` (rad or m) in any generalized position, and none
follows a path that was not smooth between its last two exact computations: where the length changed
otherwise than its generalized force says (:data:`SMOOTH_M`, :data:`SMOOTH_RATIO`) or the generalized
force itself jumped (:data:`JUMP_M`), as when EDCM's torus wraps it through the ring or lets it go, or a
conditional point switches. Then, or without an exact computation to start from, the path is computed
exactly, at every evaluation for the next :data:`HOLD` evaluations: a torus that lets go and wraps
again every few steps (EDCM in the schutte2014 wrist, as is) is computed at every stage throughout.
Positions are taken in degree-of-freedom order (``dof_qpos``), so this serves models of hinges and
slides only.
"""

from __future__ import annotations

from numba import njit

from upexdyn_mj.runtime.registry import CACHE

__all__ = ["MAX_STEP", "SECANT_MIN", "SMOOTH_M", "SMOOTH_RATIO", "JUMP_M", "HOLD", "STATE_COLUMNS", "due", "carried",
           "record_exact"]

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
HOLD = 40
"""evaluations (10 RK4 steps) computed exactly after a path was found not smooth"""
STATE_COLUMNS = 6
"""per actuator: evaluations so far, L_e [m], 1 if q_e is set, 1 if q_p is set, L_p [m], the evaluation
count up to which every evaluation is exact"""
(_COUNT, _LENGTH, _HAS_E, _HAS_P, _LENGTH_P, _EXACT_UNTIL) = range(STATE_COLUMNS)


@njit(cache=CACHE, error_model="numpy")
def due(state, every: int) -> bool:  # type: ignore[no-untyped-def]
    """Whether this evaluation computes the path exactly (counting it)."""
    count = state[_COUNT]
    state[_COUNT] = count + 1.0
    return every <= 1 or state[_HAS_E] == 0.0 or int(count) % every == 0 or count < state[_EXACT_UNTIL]


@njit(cache=CACHE, error_model="numpy")
def record_exact(state, length_m, q, qe, qp, Qe, Qp, qpos, dof_qpos) -> None:  # type: ignore[no-untyped-def]
    """Keep an exact computation (length, ``q`` its Q) as q_e, the one before as q_p."""
    if state[_HAS_E] == 1.0:
        qp[:] = qe
        Qp[:] = Qe
        state[_HAS_P] = 1.0
        state[_LENGTH_P] = state[_LENGTH]
    for dof in range(q.shape[0]):
        qe[dof] = qpos[dof_qpos[dof]]
    Qe[:] = q
    state[_LENGTH] = length_m
    state[_HAS_E] = 1.0


@njit(cache=CACHE, error_model="numpy")
def carried(state, q, qe, qp, Qe, Qp, qpos, dof_qpos) -> tuple[bool, float]:  # type: ignore[no-untyped-def]
    """(done, length [m]) carried over to ``qpos``, ``q`` set to its Q; not done when too far from q_e."""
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
        if abs(d) > MAX_STEP:  # the last two exact poses are not neighbours (a jump, a restart)
            secant = False
        if secant and abs(Qe[dof] - Qp[dof]) > JUMP_M:
            state[_EXACT_UNTIL] = state[_COUNT] + HOLD
            return False, 0.0
        dq_d += dq * d
        d_d += d * d
        by_force -= 0.5 * (Qe[dof] + Qp[dof]) * d
    if secant:
        by_length = state[_LENGTH] - state[_LENGTH_P]
        if abs(by_length - by_force) > SMOOTH_M + SMOOTH_RATIO * abs(by_force):
            state[_EXACT_UNTIL] = state[_COUNT] + HOLD
            return False, 0.0
    s = dq_d / d_d if secant and d_d > SECANT_MIN * SECANT_MIN else 0.0
    length_m = state[_LENGTH] + s * (state[_LENGTH] - state[_LENGTH_P])
    for dof in range(nv):
        q[dof] = Qe[dof] + s * (Qe[dof] - Qp[dof])
        off = (qpos[dof_qpos[dof]] - qe[dof]) - s * (qe[dof] - qp[dof])  # the part off the secant
        length_m -= 0.5 * (Qe[dof] + q[dof]) * off
    return True, length_m
