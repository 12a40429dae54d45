"""rl and rl-shield on a network that is not a freeway: a 2-lane netgenerate grid, 13.89 m/s.

The route turns at three junctions. Prints, per policy, each episode's collisions (the ego at
fault in how many), the seconds it ended above the lane's limit, its average speed and how it
ended. docs/shield.md quotes its output.

    python scripts/shield_grid_network.py --episodes 10
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import sumolib

ROUTE = "A0A1,A1B1,B1B2,B2C2,C2C3,C3D3"


def make_grid(folder: Path) -> Path:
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


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        net = make_grid(Path(tmp))
        for policy in ("rl", "rl-shield"):
            out = Path(tmp) / policy
            command = [
                sys.executable, "-m", "agent.cli", "scenario", "--net", str(net),
                "--route", ROUTE, "--policy", policy, "--episodes", str(args.episodes),
                "--seed", str(args.seed), "--out", str(out),
            ]  # fmt: skip
            subprocess.run(command, check=True, capture_output=True)
            records = [json.loads(t) for t in (out / "episodes.jsonl").read_text().splitlines()]
            crashed = sum(r["collisions"] > 0 for r in records)
            fault = sum(r["collisions_at_fault"] > 0 for r in records)
            speeding = sum(r["speeding_s"] > 0 for r in records)
            print(
                f"{policy}: {crashed}/{len(records)} episodes with a collision ({fault} at "
                f"fault), {speeding} above the limit at some second"
            )
            for r in records:
                print(
                    f"  {r['episode']}: collisions {r['collisions']}, above the limit "
                    f"{r['speeding_s']} s, {r['mean_speed_mps']:.1f} m/s, end {r['end']}, "
                    f"collided with {r['collided_with']}"
                )


if __name__ == "__main__":
    main()
