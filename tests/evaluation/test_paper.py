"""The paper's published figures, as transcribed: every cell our tables run has one, and the
transcription keeps what the paper's text says of them."""

from agent.evaluation.paper import TABLE1, TABLE2, TABLE3
from agent.evaluation.table3 import SIGMAS, SLOW_SPEEDS_MPS
from agent.evaluation.tables import ENTRY_INTERVALS_S, NOISES, TABLE1_SPEC, TABLE2_SPEC


def test_every_cell_of_our_tables_has_a_published_figure():
    for c in TABLE1_SPEC.conditions:
        assert set(TABLE1[c.entry_interval_s]) == {"dp", "rl"}
    for c in TABLE2_SPEC.conditions:
        assert isinstance(TABLE2[c.entry_interval_s][c.noise], int)
    assert set(TABLE1) == set(TABLE2) == set(ENTRY_INTERVALS_S)
    assert all(set(row) == set(NOISES) for row in TABLE2.values())
    assert set(TABLE3) == set(SLOW_SPEEDS_MPS)
    for by_sigma in TABLE3.values():
        assert set(by_sigma) == set(SIGMAS)
        assert all(set(cell) == {"rl", "sumo-default", "sumo-manual"} for cell in by_sigma.values())


def test_table1_the_optimum_never_collides_and_counts_fit_100_scenarios():
    for by_policy in TABLE1.values():
        assert by_policy["dp"][0] == 0
        for collisions, lane_changes, desired_pct in by_policy.values():
            assert 0 <= collisions <= 100 and lane_changes >= 0 and 0 <= desired_pct <= 100
        # the optimum spends at least as much of its time at the desired speed as RL
        assert by_policy["dp"][2] >= by_policy["rl"][2]


def test_table2_more_position_error_never_fewer_collisions_denser_traffic_never_fewer():
    for row in TABLE2.values():
        counts = [row[n] for n in sorted(row)]
        assert counts == sorted(counts)
    for noise in NOISES:
        by_density = [TABLE2[i][noise] for i in sorted(TABLE2, reverse=True)]  # 8 s .. 1 s
        assert by_density == sorted(by_density)


def test_table3_sumos_drivers_never_collide_the_manual_one_never_changes_lanes_rl_is_fastest():
    for by_sigma in TABLE3.values():
        for cell in by_sigma.values():
            assert cell["sumo-default"][0] == cell["sumo-manual"][0] == 0
            assert cell["sumo-manual"][1] == 0.0
            speeds = {policy: figures[2] for policy, figures in cell.items()}
            assert max(speeds, key=speeds.get) == "rl"
            assert all(10.0 < v < 25.0 for v in speeds.values())
