"""The supervisor's search is cached to disk by numba: a new process (a worker, a restarted
service) loads it instead of compiling it for seconds."""

import json
import os
import subprocess
import sys

PROBE = """
import json
from agent.policy.search import _first_options_core
from agent.policy.shield import warm_up
warm_up()
stats = _first_options_core.stats
print(json.dumps([sum(stats.cache_hits.values()), sum(stats.cache_misses.values())]))
"""


def _hits_and_misses(cache_dir: str) -> list[int]:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir}
    done = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.splitlines()[-1])


def test_a_second_process_loads_the_search_from_the_cache(tmp_path):
    first = _hits_and_misses(str(tmp_path))
    assert first == [0, 1]  # compiled, then written to the (empty) cache
    assert _hits_and_misses(str(tmp_path)) == [1, 0]  # loaded: nothing compiled


def test_the_search_moves_by_the_contracts_speed_rule():
    """Every in-lane action the search would try from a speed, away from any limit, is one the
    contract's rule calls feasible at that speed, and the other way round: one rule, compiled
    from the contract's source (``speed_feasible``), not a copy that drifts. Above v_max (a
    grid may show any speed) the search's own copy used to allow a brake that left the speed
    above v_max, which the rule does not."""
    import numpy as np

    from agent.contract import LANE_DELTA, DrivingConfig
    from agent.contract.feasible import feasible_mask
    from agent.policy.search import _LIMIT, _VMAX, _move

    driving = DrivingConfig()
    p = np.zeros(13)
    p[_VMAX], p[_LIMIT] = driving.max_speed_mps, 1e9
    speeds = np.arange(0.0, driving.max_speed_mps + 3.5, 0.5)
    rule = feasible_mask(speeds, np.ones(len(speeds), bool), np.ones(len(speeds), bool), driving)
    keep = int(np.flatnonzero(LANE_DELTA == 0)[-1])
    for i, v in enumerate(speeds):
        for action in np.flatnonzero(LANE_DELTA == 0):
            if action == keep:
                continue  # keep is feasible by the rule at any speed, and the search keeps it
            assert _move(int(action), 1, float(v), p)[0] == rule[i, action], (v, action)
