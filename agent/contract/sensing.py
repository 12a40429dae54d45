"""THE sensing window, once: which vehicles the ego senses (paper: 75 m behind and 100 m ahead
of it, in its own and both adjacent lanes; :class:`~agent.contract.config.GridSpec`).

The grid paints exactly these vehicles (:func:`agent.contract.grid.build_grids` clips each to
the window), and the reward's danger term (our simulator), the DP's danger table and SUMO's
bridge count exactly these: one rule, so that the supervisor, the DP and both simulators plan
against the road the policy sees.
"""

import numba


def in_window(rel_front_m, length_m, ahead_m, behind_m):
    """Whether a vehicle ``length_m`` long, its front ``rel_front_m`` ahead of the ego's front
    (negative: behind), lies partly inside the window: its rear short of the window's front
    edge and its front beyond the back edge. Python numbers or numpy arrays alike."""
    return (rel_front_m - length_m < ahead_m) & (rel_front_m > -behind_m)


#: :func:`in_window` compiled from the same source, inlined into the numba kernels that need it
#: (the DP's danger table); not cached itself: its callers' cached code holds it.
in_window_compiled = numba.njit(inline="always", nogil=True)(in_window)
