"""Table 3's markdown: a row beside the paper's, and a legend that says what each column means."""

from agent.evaluation.table3 import markdown

ROW = {
    "policy": "rl",
    "condition": {"slow_speed_mps": 16.0, "sigma": 0.5, "net": "freeway.net.xml"},
    "episodes": 300,
    "collision_rate_pct": 4.3,
    "collision_rate_ci95_pct": [2.5, 7.3],
    "at_fault_rate_pct": 4.3,
    "lane_changes_per_episode": 3.91,
    "mean_speed_mps": 19.57,
    "mean_speed_ci95_mps": [19.38, 19.76],
}


def test_the_legend_says_what_slow_and_sigma_are() -> None:
    text = markdown([ROW], seed=0, command="freeway table3 --episodes 300")
    assert "| rl | 16 | 0.5 | 300 | 4.3 (2.5-7.3) | 4.3 | 3.91 | 19.57 ± 0.19 |" in text
    assert "| 4 | 1.83 | 19.87 |" in text  # the paper's figures for that condition
    legend = text.split("| --- |")[-1]
    assert "Slow m/s: the desired speed of the slow drivers, 90 % of the traffic" in legend
    assert "Sigma: SUMO's driver imperfection (Krauss' sigma, 0 to 1)" in legend
    assert legend.index("Slow m/s") < legend.index("In brackets")
