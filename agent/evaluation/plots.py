"""Pictures: an episode as a space-time diagram, and a chart of a table's rows."""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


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


def plot_rows(rows: list[dict], label_of, metrics: list[tuple[str, str]], out: Path) -> Path:
    """Grouped bars: one group per condition, one bar per policy, a panel per metric."""
    conds = list(dict.fromkeys(label_of(r) for r in rows))
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.6))
    axes = [axes] if len(metrics) == 1 else list(axes)
    width = 0.8 / max(1, len(policies))
    for ax, (key, title) in zip(axes, metrics, strict=True):
        for j, pol in enumerate(policies):
            vals = [
                next((r[key] for r in rows if r["policy"] == pol and label_of(r) == c), 0)
                for c in conds
            ]
            ax.bar([i + j * width for i in range(len(conds))], vals, width, label=pol)
        ax.set_xticks([i + width * (len(policies) - 1) / 2 for i in range(len(conds))], conds)
        ax.set_title(title, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
