"""Regenerate the committed scenario: ``python -m sumo_scenarios.build``.

Writes the plain node/edge XML, runs netconvert, and writes vtypes.add.xml, routes.rou.xml and
freeway.sumocfg from :mod:`agent.sumo.config`; ``tests/sumo/test_scenario.py`` checks that the
committed files equal a fresh build.
"""

from agent.sumo.scenario import write_committed

if __name__ == "__main__":
    for path in write_committed():
        print(path)
