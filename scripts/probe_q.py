"""The Q-values behind each decision of a recorded episode, to see why the policy did what it did.

A trajectory file (``--trajectories`` of ``freeway evaluate`` or ``freeway scenario``) records
the ego and the vehicles it sensed at every step. This rebuilds each step's tile grid with the
shared builder and prints the model's estimated return of every feasible action, in reward
units, optionally with the ego's speed replaced (``--speeds``: what would it do at 21 m/s?):

    .venv/bin/python scripts/probe_q.py runs/x/trajectories/EPISODE.json --steps 12,20 \\
        --speeds 19,20,21

Straight roads only: the grid is rebuilt from lane numbers and positions along the route, so a
network whose lanes start or end within the sensed area would be drawn without its off-road
tiles. Under position noise (``condition.noise`` > 0) the policy saw perturbed positions, which
the file does not keep, so a rebuilt grid need not give the recorded action. The last line says
in how many steps the rebuilt grid's greedy action is the recorded one.
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from agent.contract import ACTION_NAMES
from agent.contract.feasible import feasible_actions
from agent.contract.grid import VehicleView, build_grid
from agent.policy.policies import QPolicy
from agent.policy.registry import DEFAULT_MODEL, DEFAULT_SUMO_MODEL


def step_grid(step: dict, n_lanes: int, ego_speed_mps: float | None = None) -> np.ndarray:
    """The (1, 525) grid of one recorded step; ``ego_speed_mps`` replaces the ego's speed."""
    ego = step["ego"]
    vehicles = [VehicleView(o["lane"], o["x"], o["length"], o["v"]) for o in step["vehicles"]]
    v = ego["v"] if ego_speed_mps is None else ego_speed_mps
    return build_grid(ego["lane"], ego["x"], v, vehicles, n_lanes=n_lanes).reshape(1, -1)


def probe(
    trajectory: dict, policy: QPolicy, steps: list[int] | None, speeds: list[float]
) -> tuple[list[str], int, int]:
    """Markdown rows (one per step and speed) and how many steps' recorded actions matched."""
    n_lanes = int(trajectory["header"]["n_lanes"])
    rows, matched, decided = [], 0, 0
    for k, step in enumerate(trajectory["steps"]):
        recorded = step["ego"]["action"]
        if recorded is None:  # the final state: no decision taken
            continue
        shown = steps is None or k in steps
        for v in [None, *speeds] if shown else [None]:
            grid = step_grid(step, n_lanes, v)
            decision = policy.decide(grid)  # one forward pass: the greedy action and the values
            action, q = decision.actions, decision.q_values
            greedy = ACTION_NAMES[int(action[0])]
            if v is None:
                decided += 1
                matched += greedy == recorded
            if shown:
                ok = feasible_actions(grid)[0]
                cells = [f"{x:.1f}" if f else "-" for x, f in zip(q[0], ok, strict=True)]
                speed = f"{step['ego']['v']:g}" if v is None else f"{v:g} (set)"
                label = recorded if v is None else ""
                rows.append(f"| {k} | {speed} | {label} | {greedy} | " + " | ".join(cells) + " |")
    return rows, matched, decided


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("trajectory", type=Path)
    p.add_argument("--model", type=Path, default=None, help="default: the shipped model")
    p.add_argument("--steps", default=None, help="step indices to print, e.g. 12,20 (all)")
    p.add_argument("--speeds", default="", help="ego speeds to try besides the recorded one")
    args = p.parse_args(argv)
    try:
        trajectory = json.loads(args.trajectory.read_text())
        steps = None if args.steps is None else [int(s) for s in args.steps.split(",")]
        speeds = [float(s) for s in args.speeds.split(",") if s]
    except (OSError, ValueError) as exc:
        p.error(str(exc))
    if not (isinstance(trajectory, dict) and {"header", "steps"} <= trajectory.keys()):
        p.error(f"{args.trajectory} is not a trajectory file (no header and steps)")
    in_sumo = "sumo_seed" in trajectory["header"]
    model = args.model or (DEFAULT_SUMO_MODEL if in_sumo else DEFAULT_MODEL)
    policy = QPolicy.from_checkpoint(model)
    rows, matched, decided = probe(trajectory, policy, steps, speeds)
    print(f"{trajectory['header']['episode']}, model {model}: estimated returns, reward units")
    print("(- = infeasible)\n")
    print("| step | ego m/s | recorded | greedy | " + " | ".join(ACTION_NAMES) + " |")
    print("| --- " * (4 + len(ACTION_NAMES)) + "|")
    print("\n".join(rows))
    print(f"\nThe rebuilt grids give the recorded action in {matched} of {decided} steps.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
