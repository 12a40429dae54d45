"""Pictures: an episode as a space-time diagram or an animation, and a chart of a table's rows.

Charts carry their uncertainty: every value that has a 95 % interval in ``summary.json`` gets it
as an error bar, a rate of 0 is drawn as a marker on the axis with its interval (a bar of height
0 would be invisible), and speeds are points on an axis around the data (a bar would have to
start at 0, where no two speeds can be told apart).
"""

import json
import math
import shutil
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from agent.contract.actions import SUPERVISOR_ACTION_NAMES  # noqa: E402
from agent.contract.config import DrivingConfig  # noqa: E402
from agent.contract.errors import UsageError  # noqa: E402
from agent.contract.render import render_tiles  # noqa: E402


def plot_trajectory(trajectory: Path, out: Path) -> Path:
    """Space-time diagram of one trajectory file: a panel per lane, the left lane on top, the ego
    in red; a collision is marked with a black cross where the episode ended."""
    data = json.loads(Path(trajectory).read_text())
    header, steps = data["header"], data["steps"]
    n_lanes = int(header.get("n_lanes", 3))
    fig, axes = plt.subplots(n_lanes, 1, figsize=(9, 2.2 * n_lanes), sharex=True, sharey=True)
    axes = list(axes)[::-1] if n_lanes > 1 else [axes]  # axes[lane], lane 0 at the bottom
    tracks: dict[str, list[tuple[float, float, int]]] = {}
    for step in steps:
        for v in step["vehicles"]:
            tracks.setdefault(v["id"], []).append((step["t"], v["x"], v["lane"]))
    for points in tracks.values():
        for lane in range(n_lanes):
            pts = [(t, x) for t, x, ln in points if ln == lane]
            if pts:
                axes[lane].plot(*zip(*pts, strict=True), color="0.55", lw=1.0, marker=".", ms=2)
    ego = [(s["t"], s["ego"]["x"], s["ego"]["lane"]) for s in steps]
    for lane in range(n_lanes):
        pts = [(t, x) if ln == lane else (t, float("nan")) for t, x, ln in ego]
        axes[lane].plot(*zip(*pts, strict=True), color="tab:red", lw=2.2, label="ego")
        axes[lane].set_ylabel(f"lane {lane}\nx (m)")
        axes[lane].grid(alpha=0.3)
    if header.get("collided"):
        t, x, lane = ego[-1]
        axes[lane].plot([t], [x], "kx", ms=12, mew=3, label="collision")
    axes[-1].legend(loc="upper left")
    axes[0].set_xlabel("t (s)")
    title = f"{header['episode']}  ({header.get('policy', '')})"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


@dataclass(frozen=True)
class Metric:
    """One panel of a chart: a summary row's ``key``, titled ``title``.

    :param interval: the row's key of the value's 95 % interval ``[low, high]`` (or None).
    :param from_zero: bars from 0 (counts, rates, shares); False: points with their intervals on
        an axis around the data (speeds).
    :param interval_kind: what the interval is, for the chart's note.
    """

    key: str
    title: str
    interval: str | None = None
    from_zero: bool = True
    interval_kind: str = ""


#: The collision rate with its Wilson interval, and the average speed with its normal one.
COLLISION_RATE = Metric(
    "collision_rate_pct",
    "episodes with a collision (%)",
    "collision_rate_ci95_pct",
    interval_kind="Wilson",
)
MEAN_SPEED = Metric(
    "mean_speed_mps",
    "average speed (m/s)",
    "mean_speed_ci95_mps",
    from_zero=False,
    interval_kind="1.96 standard errors of the episodes' mean speeds",
)


def plot_rows(
    rows: Sequence[dict],
    label_of: Callable[[dict], str],
    metrics: Sequence[Metric | tuple[str, str]],
    out: Path,
    **options,
) -> Path:
    """:func:`chart_figure` of the rows, saved as ``out`` (PNG)."""
    fig = chart_figure(rows, label_of, metrics, **options)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def chart_figure(
    rows: Sequence[dict],
    label_of: Callable[[dict], str],
    metrics: Sequence[Metric | tuple[str, str]],
    reference: Callable[[dict, str], float | None] | None = None,
    reference_label: str = "paper",
    title: str = "",
    columns: int | None = None,
):
    """A chart of summary rows: a panel per metric, a group per condition, one bar (or point)
    per policy, with its 95 % interval where the metric has one; a 0 is a diamond on the axis.

    :param label_of: a row's condition in words (``"slow 18 m/s, sigma 0.5"``); ", " starts a
        new line under the axis.
    :param reference: a published figure for (row, metric key), drawn as a black ring.
    :param columns: panels side by side (default: up to two).
    """
    metrics = [m if isinstance(m, Metric) else Metric(*m) for m in metrics]
    conds = list(dict.fromkeys(label_of(r) for r in rows))
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    cell = {(r["policy"], label_of(r)): r for r in rows}
    colours = {p: f"C{i}" for i, p in enumerate(policies)}
    ncols = columns or min(len(metrics), 2)
    nrows = -(-len(metrics) // ncols)
    width = max(4.8, len(conds) * max(0.5 * len(policies), 0.85) + 1.6)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(width * ncols, 3.5 * nrows + 0.6), squeeze=False
    )
    for ax in axes.flat[len(metrics) :]:
        ax.set_visible(False)
    step = 0.8 / len(policies)
    handles: dict[str, object] = {}
    refs: dict[str, object] = {}
    for ax, metric in zip(axes.flat, metrics, strict=False):
        for j, pol in enumerate(policies):
            for i, cond in enumerate(conds):
                row = cell.get((pol, cond))
                if row is None:
                    continue
                x = i - 0.4 + step * (j + 0.5)
                handles.update(_draw_value(ax, x, step, row, metric, colours[pol], pol))
                ref = reference(row, metric.key) if reference else None
                if ref is not None:
                    (h,) = ax.plot(
                        [x], [ref], "o", mfc="none", mec="black", ms=9, mew=1.5, zorder=5
                    )
                    refs.setdefault(reference_label, h)
        ax.set_xticks(range(len(conds)), [c.replace(", ", "\n") for c in conds], fontsize=8)
        ax.set_xlim(-0.6, len(conds) - 0.4)
        ax.set_title(metric.title + ("" if metric.interval else " (no interval)"), fontsize=10)
        ax.grid(axis="y", alpha=0.3)
        if metric.from_zero:
            top = ax.get_ylim()[1]
            ax.set_ylim(-0.03 * top, top * 1.08)
            ax.axhline(0, color="black", lw=0.8)
        else:
            ax.margins(y=0.15)
    order = [*policies, "95 % interval", *refs]
    handles.update(refs)
    shown = [k for k in order if k in handles]
    top = 1 - 0.75 / fig.get_figheight()  # room for the title and the legend, in inches
    fig.text(0.01, 1 - 0.08 / fig.get_figheight(), title, va="top", fontsize=11)
    fig.legend(
        [handles[k] for k in shown],
        shown,
        loc="lower center",
        bbox_to_anchor=(0.5, top),
        ncol=len(shown),
        fontsize=8,
        frameon=False,
    )
    kinds = [f"{m.title}: {m.interval_kind}" for m in metrics if m.interval and m.interval_kind]
    if kinds:
        note = "error bars: 95 % intervals (" + "; ".join(kinds) + ")"
        fig.text(0.01, 0.005, note, fontsize=7, color="0.35")
    fig.tight_layout(rect=(0, 0.25 / fig.get_figheight(), 1, top))
    return fig


def _draw_value(ax, x: float, width: float, row: dict, metric: Metric, colour: str, label: str):
    """One policy's value in one condition; returns the legend handles it made."""
    value = row.get(metric.key)
    if value is None:
        return {}
    ci = row.get(metric.interval) if metric.interval else None
    yerr = None if ci is None else [[max(value - ci[0], 0.0)], [max(ci[1] - value, 0.0)]]
    handles = {}
    if metric.from_zero:
        handles[label] = ax.bar([x], [value], width * 0.9, color=colour)
        if value == 0:  # a bar of height 0 does not show: a marker on the axis does
            ax.plot([x], [0], "D", color=colour, ms=6, mec="black", clip_on=False, zorder=4)
        if yerr is not None:
            h = ax.errorbar([x], [value], yerr=yerr, fmt="none", ecolor="black", capsize=3, lw=1)
            handles["95 % interval"] = h
    else:
        h = ax.errorbar(
            [x], [value], yerr=yerr, fmt="o", color=colour, ecolor=colour, capsize=3, ms=5, lw=1.2
        )
        handles[label] = h
    return handles


# -- an episode as an animation ---------------------------------------------------------------
def animation_writer(out: Path, fps: float):
    """matplotlib's writer for ``out``: Pillow for a GIF, ffmpeg for an MP4 (where there is one:
    on PATH or imageio-ffmpeg's). A UsageError names what is missing."""
    from matplotlib import animation

    suffix = Path(out).suffix.lower()
    if suffix == ".gif":
        return animation.PillowWriter(fps=fps)
    if suffix == ".mp4":
        ffmpeg = ffmpeg_binary()
        if ffmpeg is None:
            raise UsageError(f"{out}: an MP4 needs ffmpeg, which is not installed; write a .gif")
        matplotlib.rcParams["animation.ffmpeg_path"] = ffmpeg
        return animation.FFMpegWriter(fps=fps)
    raise UsageError(f"{out}: an animation is a .gif or an .mp4 file")


def ffmpeg_binary() -> str | None:
    """ffmpeg on PATH, else the one the imageio-ffmpeg package ships, else None."""
    found = shutil.which("ffmpeg")
    if found:
        return found
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        return None


def scene_tiles(step: dict, n_lanes: int, cfg: DrivingConfig) -> tuple[np.ndarray, int]:
    """One step of a trajectory file as tiles of every lane (the leftmost on top) around the
    ego, painted as the contract's grid paints them (the ego last); and the ego's row."""
    spec = cfg.grid
    tiles = np.zeros((n_lanes, spec.tiles), dtype=np.float32)
    ego = step["ego"]
    me = {"x": ego["x"], "lane": ego["lane"], "v": ego["v"], "length": cfg.vehicle_length_m}
    for v in [*step["vehicles"], me]:
        row = n_lanes - 1 - int(v["lane"])
        length = float(v.get("length", cfg.vehicle_length_m))
        front = (float(v["x"]) - float(ego["x"]) + spec.behind_m) / spec.tile_m
        first, last = math.floor(front - length / spec.tile_m), math.ceil(front) - 1
        if 0 <= row < n_lanes:
            tiles[row, max(first, 0) : min(last, spec.tiles - 1) + 1] = float(v["v"])
    return tiles, n_lanes - 1 - int(ego["lane"])


def animate_trajectory(trajectory: Path, out: Path, fps: float = 2.0) -> Path:
    """One trajectory file as an animation (GIF or MP4), a frame a step, drawn as the envs draw
    theirs (:mod:`agent.contract.render`) but with every lane of the road: the sensed area
    around the ego, vehicles coloured by speed, the ego in red with the action it took."""
    writer = animation_writer(out, fps)
    data = json.loads(Path(trajectory).read_text())
    header, steps = data["header"], data["steps"]
    if not steps:
        raise ValueError("no steps")
    n_lanes = int(header.get("n_lanes", 3))
    cfg = DrivingConfig(vehicle_length_m=float(header.get("vehicle_length_m", 5.0)))
    frames = []
    for k, step in enumerate(steps):
        tiles, ego_row = scene_tiles(step, n_lanes, cfg)
        action = step["ego"].get("action")
        end = "  collision" if header.get("collided") and k == len(steps) - 1 else ""
        text = f"t {float(step['t']):.0f} s  {header.get('episode', '')}{end}"
        index = SUPERVISOR_ACTION_NAMES.index(action) if action else None  # brakes too
        frames.append(render_tiles(tiles, ego_row, index, text, cfg))
    h, w, _ = frames[0].shape
    fig = plt.figure(figsize=(w / 100, h / 100), dpi=100)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    image = ax.imshow(frames[0], interpolation="nearest")
    out.parent.mkdir(parents=True, exist_ok=True)
    with writer.saving(fig, str(out), dpi=100):
        for frame in frames:
            image.set_data(frame)
            writer.grab_frame()
    plt.close(fig)
    return out
