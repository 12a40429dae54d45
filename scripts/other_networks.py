"""rl-shield (and rl beside it) on networks that are not ours: SUMO's own ramp, A10KW and highway
networks (``tools/game`` of the eclipse-sumo package) and a 2-lane netgenerate grid at 13.89 m/s
whose route turns at three junctions. Each is a ``freeway scenario`` batch into
``OUT/NETWORK/POLICY`` (summary.json, episodes.jsonl, table.md, SUMO's collision files); one
line a batch is printed: episodes with a collision (at fault, and the classes), the seconds
above the limit, lane changes per km, average speed. The issue's bar: 0 collisions, never
above the limit, at most 2.5 lane changes a km on the three freeway-like networks and 5 on
the grid.

    python scripts/other_networks.py --episodes 10 --out docs/results/networks
"""

import argparse
import json
import subprocess
import sys
from pathlib import Path

import sumolib

#: SUMO's game networks, as the eclipse-sumo wheel installs them (sumo/tools/game).
GAME = Path(sumolib.checkBinary("sumo")).resolve().parent.parent / "tools" / "game"
GRID_ROUTE = "A0A1,A1B1,B1B2,B2C2,C2C3,C3D3"


def make_grid(folder: Path) -> Path:
    """A 2-lane netgenerate grid, 4 x 4 junctions 250 m apart, 13.89 m/s, no turnarounds."""
    folder.mkdir(parents=True, exist_ok=True)
    net = folder / "grid.net.xml"
    subprocess.run(
        [
            sumolib.checkBinary("netgenerate"),
            "--grid",
            "--grid.number",
            "4",
            "--grid.length",
            "250",
            "--default.lanenumber",
            "2",
            "--default.speed",
            "13.89",
            "--no-turnarounds",
            "true",
            "-o",
            str(net),
        ],
        check=True,
        capture_output=True,
    )
    return net


def networks(scratch: Path) -> dict[str, list[str]]:
    """Each network's ``freeway scenario`` options."""
    return {
        "ramp": ["--net", str(GAME / "ramp" / "ramp.net.xml")],
        "A10KW": ["--net", str(GAME / "A10KW" / "osm.net.xml")],
        "highway": ["--net", str(GAME / "highway" / "highway.net.xml")],
        "grid": ["--net", str(make_grid(scratch)), "--route", GRID_ROUTE],
    }


def line(name: str, out: Path) -> str:
    records = [json.loads(t) for t in (out / "episodes.jsonl").read_text().splitlines()]
    crashed = [r for r in records if r["collisions"] > 0]
    fault = sum(r.get("collisions_at_fault", 0) > 0 for r in records)
    classes = sorted({str(r.get("collision_class")) for r in crashed})
    speeding = sum(r["speeding_s"] for r in records)
    km = sum(r["distance_km"] for r in records)
    changes = sum(r["lane_changes"] for r in records)
    speed = sum(r["mean_speed_mps"] for r in records) / len(records)
    return (
        f"{name}: {len(crashed)}/{len(records)} with a collision ({fault} at fault"
        f"{', ' + ', '.join(classes) if classes else ''}), {speeding} s above the limit, "
        f"{changes / km if km else 0.0:.2f} lane changes/km over {km:.1f} km, {speed:.2f} m/s"
    )


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--policies", default="rl,rl-shield")
    p.add_argument("--out", type=Path, default=Path("runs/networks"))
    args = p.parse_args()
    failed = 0
    for name, options in networks(args.out / "_nets").items():
        for policy in args.policies.split(","):
            out = args.out / name / policy
            command = [
                sys.executable, "-m", "agent.cli", "scenario", *options, "--policy", policy,
                "--episodes", str(args.episodes), "--seed", str(args.seed), "--out", str(out),
                "--overwrite",
            ]  # fmt: skip
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                failed += 1
                print(f"{name} {policy}: exit {done.returncode}: {done.stderr.strip()[-400:]}")
                continue
            print(line(f"{name} {policy}", out), flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
