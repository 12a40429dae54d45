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
