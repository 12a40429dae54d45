"""Charts that carry their uncertainty, and an episode as an animation."""

import json

import numpy as np
import pytest
from matplotlib.container import ErrorbarContainer
from PIL import Image

from agent.contract import build_grid
from agent.contract.errors import UsageError
from agent.contract.grid import VehicleView
from agent.evaluation import plots, table3, tables
from agent.evaluation.plots import COLLISION_RATE, MEAN_SPEED, Metric, chart_figure


def _row(policy, slow, sigma, rate, ci, speed, speed_ci, lane_changes=1.5):
    return {
        "policy": policy,
        "condition": {"slow_speed_mps": slow, "sigma": sigma, "net": "freeway.net.xml"},
        "episodes": 100,
        "collision_rate_pct": rate,
        "collision_rate_ci95_pct": ci,
        "mean_speed_mps": speed,
        "mean_speed_ci95_mps": speed_ci,
        "lane_changes_per_episode": lane_changes,
    }


ROWS = [
    _row("rl", 18.0, 0.0, 2.0, [0.55, 7.0], 20.69, [20.58, 20.80]),
    _row("sumo-default", 18.0, 0.0, 0.0, [0.0, 3.7], 20.08, [19.86, 20.30]),
    _row("rl", 16.0, 0.5, 3.0, [1.0, 8.5], 19.95, [19.69, 20.21]),
    _row("sumo-default", 16.0, 0.5, 0.0, [0.0, 3.7], 18.29, None),  # one episode: no interval
]


def _figure(reference=None):
    return chart_figure(
        ROWS,
        table3.chart_label,
        [COLLISION_RATE, MEAN_SPEED, Metric("lane_changes_per_episode", "lane changes")],
        reference=reference,
    )


def _error_bars(ax) -> list[tuple[float, float]]:
    """(low, high) of every error bar drawn on ``ax``."""
    out = []
    for c in ax.containers:
        if isinstance(c, ErrorbarContainer) and c.lines[2]:  # a value with no interval: none
            for seg in c.lines[2][0].get_segments():
                out.append((float(seg[0][1]), float(seg[1][1])))
    return out


def test_every_interval_is_an_error_bar_and_the_zeros_are_drawn():
    fig = _figure()
    rate, speed, lanes = fig.axes[:3]
    assert sorted(_error_bars(rate)) == sorted(tuple(r["collision_rate_ci95_pct"]) for r in ROWS)
    intervals = [tuple(r["mean_speed_ci95_mps"]) for r in ROWS if r["mean_speed_ci95_mps"]]
    assert np.allclose(sorted(_error_bars(speed)), sorted(intervals))
    assert _error_bars(lanes) == [] and "no interval" in lanes.get_title()
    # a 0 % collision rate is a marker on the axis, inside the visible range
    zeros = [ln for ln in rate.get_lines() if ln.get_marker() == "D"]
    assert len(zeros) == 2 and all(ln.get_ydata()[0] == 0 for ln in zeros)
    assert rate.get_ylim()[0] < 0 < rate.get_ylim()[1]


def test_the_speed_axis_starts_where_the_speeds_are_and_shows_every_interval():
    speed = _figure().axes[1]
    low, high = speed.get_ylim()
    assert 14 < low < 18.29 and 20.80 < high < 22  # not at 0, and nothing cut off
    assert not speed.patches  # points, not bars: a bar would have to start at 0


def test_conditions_are_in_words_and_published_figures_are_drawn():
    fig = _figure(reference=lambda row, key: 1.0 if key == "collision_rate_pct" else None)
    labels = [t.get_text() for t in fig.axes[0].get_xticklabels()]
    assert labels == ["slow 18 m/s\nsigma 0", "slow 16 m/s\nsigma 0.5"]
    rings = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "o"]
    assert len(rings) == 4
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == ["rl", "sumo-default", "95 % interval", "paper"]


def test_table_charts_are_written(tmp_path):
    table3.chart(ROWS, tmp_path / "table3.png")
    rows = [{**r, "condition": {"entry_interval_s": 2.0, "noise": 0.0}} for r in ROWS[:2]]
    for r in rows:
        r.update(lane_changes=10, desired_speed_pct=80.0)
    assert tables.TABLE1_SPEC.chart(rows, tmp_path).name == "chart.png"
    for name in ("table3.png", "chart.png"):
        assert Image.open(tmp_path / name).size[0] > 400


def _trajectory(tmp_path, steps: int = 6):
    header = {"episode": "keep-s0-i2-n0-e0000", "n_lanes": 3, "vehicle_length_m": 5.0}
    track = [
        {
            "t": float(t),
            "ego": {
                "x": 20.0 * t,
                "lane": 1,
                "v": 20.0,
                "action": "keep" if t < steps - 1 else None,
            },
            "vehicles": [
                {"id": "m1", "x": 20.0 * t + 30.0 - t, "lane": 1, "v": 19.0, "length": 5.0},
                {"id": "m2", "x": 20.0 * t - 40.0, "lane": 2, "v": 20.0, "length": 5.0},
            ],
        }
        for t in range(steps)
    ]
    path = tmp_path / "traj.json"
    path.write_text(json.dumps({"header": header, "steps": track}))
    return path, track


def test_an_episode_animates_to_a_gif_of_a_frame_a_step(tmp_path):
    path, track = _trajectory(tmp_path)
    out = plots.animate_trajectory(path, tmp_path / "a" / "ep.gif", fps=4)
    gif = Image.open(out)
    assert gif.n_frames == len(track) and gif.size == (704, 96)
    assert gif.info["duration"] == 250


def test_an_episode_with_the_supervisors_brakes_animates(tmp_path):
    """A supervised episode records its brakes by name (``emergency_brake``, ``brake_5``):
    they are drawn, not refused as an unknown action."""
    path, track = _trajectory(tmp_path)
    track[1]["ego"]["action"], track[2]["ego"]["action"] = "emergency_brake", "brake_5"
    doc = json.loads(path.read_text())
    path.write_text(json.dumps({**doc, "steps": track}))
    out = plots.animate_trajectory(path, tmp_path / "ep.gif", fps=4)
    assert Image.open(out).n_frames == len(track)


def test_the_animation_paints_the_scene_as_the_contracts_grid_does(tmp_path):
    _, track = _trajectory(tmp_path)
    step = track[2]
    tiles, ego_row = plots.scene_tiles(step, 3, plots.DrivingConfig())
    ego = step["ego"]
    views = [VehicleView(v["lane"], v["x"], v["length"], v["v"]) for v in step["vehicles"]]
    grid = build_grid(ego["lane"], ego["x"], ego["v"], views, n_lanes=3)
    assert ego_row == 1 and np.array_equal(tiles, grid)


def test_an_animation_is_a_gif_or_an_mp4_where_ffmpeg_exists(tmp_path, monkeypatch):
    with pytest.raises(UsageError, match=".gif or an .mp4"):
        plots.animation_writer(tmp_path / "ep.avi", 2)
    monkeypatch.setattr(plots, "ffmpeg_binary", lambda: None)
    with pytest.raises(UsageError, match="needs ffmpeg"):
        plots.animation_writer(tmp_path / "ep.mp4", 2)
