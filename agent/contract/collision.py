"""THE collision test of the contract, in continuous time, as compiled scalar functions.

A gap of delta0 or less at any instant of a step is a collision (f(delta) >= 1, eq. (2)). Over
one step both the ego and an obstacle hold their accelerations, so the obstacle's front relative
to where the ego started, g(tau) = g0 + dv tau - a tau^2 / 2, is a parabola: its range over the
step is spanned by the end points and the vertex, and the ego (starting at x) meets the obstacle
exactly when x lies within ``reach`` of that range, ``reach`` being the front-to-front distance
of a collision (the obstacle's length + delta0). Our simulator counts its collisions with it,
the DP builds its collision table with it and the supervisor's search checks its plans with it,
so all three drive the same road. In SUMO, SUMO detects collisions itself (minGap = delta0,
``--collision.mingap-factor 1``: the same rule) and :mod:`agent.contract.blame` classifies them.
"""

import numba

from agent.jitcache import tie_to_imports


@numba.njit(cache=True)
def parabola_range(g0, dv, half_a, t0, t1):
    """(min, max) of g0 + dv tau - half_a tau^2 over tau in [t0, t1]."""
    g_s = g0 + dv * t0 - half_a * t0 * t0
    g_e = g0 + dv * t1 - half_a * t1 * t1
    lo, hi = min(g_s, g_e), max(g_s, g_e)
    if half_a != 0.0:
        tau_v = dv / (2.0 * half_a)
        if t0 < tau_v < t1:
            g_v = g0 + dv * tau_v - half_a * tau_v * tau_v
            lo, hi = min(lo, g_v), max(hi, g_v)
    return lo, hi


@numba.njit(cache=True)
def step_range(front0, v_other, v_ego, a_ego, t0, t1):
    """(min, max) over [t0, t1] of an obstacle's front (``front0`` at the step's start, speed
    ``v_other``) relative to the ego's displacement since the step's start (speed ``v_ego``,
    acceleration ``a_ego``): the parabola of :func:`parabola_range`."""
    return parabola_range(front0, v_other - v_ego, 0.5 * a_ego, t0, t1)


@numba.njit(cache=True)
def meets(x, lo, hi, reach):
    """Whether an ego starting at ``x`` comes within ``reach`` of an obstacle whose relative
    front spans [lo, hi] over the step (:func:`step_range`): a collision."""
    return lo - reach <= x <= hi + reach


tie_to_imports(__name__)  # renew the cached code when what it imports changes
