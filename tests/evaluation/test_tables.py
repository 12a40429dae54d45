"""Tables 1 and 2 as markdown, from summary rows the real :func:`summarize` makes of hand-made
episodes: ours per 100 with the interval worked by hand, beside the paper's figures."""

from agent.evaluation.results import EpisodeRecord, summarize
from agent.evaluation.tables import (
    TABLE1_SPEC,
    TABLE2_SPEC,
    TableOutputs,
    _plot_path,
    chart_label,
    render_table1,
    render_table2,
)


def records(policy: str, interval: float, noise: float, crashed: int, n: int = 100):
    """``n`` episodes, the first ``crashed`` of them with one collision; 60 steps at 50 % of
    the time at the desired speed, one lane change each."""
    return [
        EpisodeRecord(
            episode=f"{policy}-s0-i{interval:g}-n{noise:g}-e{i:04d}",
            seed=0,
            policy=policy,
            condition={"entry_interval_s": interval, "noise": noise},
            steps=60,
            collisions=int(i < crashed),
            lane_changes=1,
            desired_speed_pct=50.0,
            mean_speed_mps=20.0,
            ret=0.0,
        )
        for i in range(n)
    ]


PLOTS = {  # as run_table lists them: sorted by name
    "dp-s0-i2-n0-e0000": "plots/dp-s0-i2-n0-e0000.png",
    "rl-s0-i2-n0-e0000": "plots/rl-s0-i2-n0-e0000.png",
    "rl-shield-s0-i2-n0-e0000": "plots/rl-shield-s0-i2-n0-e0000.png",
}


def test_table1_shows_ours_per_100_with_its_interval_beside_the_papers():
    """2 of 100 crashed: Wilson's 95 % interval by hand is 0.55 % to 7.00 % (p = 0.02,
    centre (0.02 + 0.019207) / 1.038415 = 0.037757, half 0.032252)."""
    rows = summarize(records("rl", 2.0, 0.0, 2) + records("dp", 2.0, 0.0, 0))
    md = render_table1(rows, TableOutputs(0, PLOTS))
    lines = md.splitlines()
    assert lines[0] == "# Table 1: RL vs DP (100 scenarios per density)"
    rl = next(line for line in lines if line.startswith("| 1 veh./2 s | rl |"))
    cells = [c.strip() for c in rl.strip("|").split("|")]
    assert cells[2] == "2.0 (0.6-7.0)"  # per 100, interval
    assert cells[3] == "—"  # no blame in these records
    assert cells[4] == "100"  # one lane change an episode: 100 per 100
    assert cells[5] == "50.0 ± 0.0" and cells[6] == "—"  # every episode 50 %: no spread
    assert cells[7] == "0 / 108 / 62"  # the paper's RL at 1 veh./2 s
    assert cells[8] == "[plot](plots/rl-s0-i2-n0-e0000.png)"
    dp = next(line for line in lines if line.startswith("| 1 veh./2 s | dp |"))
    assert "| 0.0 (0.0-3.7) |" in dp and "| 0 / 120 / 87 |" in dp
    assert "dp-s0-i2-n0-e0000.png" in dp
    assert "half-width of its 95 % interval" in md  # the note says what the ± is


def test_a_policy_the_paper_did_not_run_has_no_published_figure():
    md = render_table1(summarize(records("keep", 8.0, 0.0, 0, n=10)), TableOutputs(0, {}))
    row = next(line for line in md.splitlines() if "| keep |" in line)
    assert "| — |" in row and row.endswith("| [plot]() |")
    assert md.splitlines()[0] == "# Table 1: RL vs DP (10 scenarios per density)"


def test_table2_puts_the_three_position_errors_of_a_density_on_one_line():
    rows = summarize(
        records("rl", 1.0, 0.05, 1) + records("rl", 1.0, 0.10, 0) + records("rl", 1.0, 0.15, 10)
    )
    lines = render_table2(rows, TableOutputs(0, {})).splitlines()
    assert lines[0] == "# Table 2: collisions under position errors (100 scenarios per cell)"
    body = [line for line in lines if line.startswith("| 1 veh./")]
    assert len(body) == 1  # only the density that has rows
    cells = [c.strip() for c in body[0].strip("|").split("|")]
    # 1 of 100: 0.18-5.45 %; 10 of 100: 5.52-17.44 % (Wilson, by the formula above)
    assert cells[:2] == ["1 veh./1 s", "rl"]
    assert cells[2] == "1.0 (0.2-5.4), at fault —"
    assert cells[3] == "0.0 (0.0-3.7), at fault —"
    assert cells[4] == "10.0 (5.5-17.4), at fault —"
    assert cells[5] == "3 / 4 / 4"


def test_chart_labels_name_the_density_and_the_error():
    assert chart_label({"condition": {"entry_interval_s": 2.0, "noise": 0.0}}) == "1 veh./2 s"
    assert chart_label({"condition": {"entry_interval_s": 1.0, "noise": 0.05}}) == (
        "1 veh./1 s, ±5 %"
    )


def test_the_specs_run_the_papers_cells():
    assert [c.entry_interval_s for c in TABLE1_SPEC.conditions] == [8.0, 4.0, 2.0, 1.0]
    assert {c.noise for c in TABLE1_SPEC.conditions} == {0.0}
    cells = {(c.entry_interval_s, c.noise) for c in TABLE2_SPEC.conditions}
    assert len(cells) == 12 and (1.0, 0.15) in cells and (8.0, 0.05) in cells


def test_a_rows_plot_is_its_own_policys_in_whatever_order_the_plots_come():
    shield_first = dict(reversed(PLOTS.items()))
    (row,) = summarize(records("rl", 2.0, 0.0, 0, n=1))
    assert _plot_path(shield_first, row) == "plots/rl-s0-i2-n0-e0000.png"
