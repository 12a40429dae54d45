"""The rl-shield supervisor's settings on the VALIDATE stream (the only stream a choice looks at).

For each lane-change margin asked for, rl-shield on our simulator at the densities asked for,
and (``--sumo``) on SUMO's four Table 3 conditions; rl beside it. One line per cell: episodes
with a collision (the ego at fault in how many), lane changes and time at the desired speed (or
average speed) per episode, the supervisor's interventions and emergency brakes, mean return.
docs/shield.md quotes its output.

    python scripts/shield_validate.py --margins 0,2,5,10,20 --intervals 1,4 --episodes 200
    python scripts/shield_validate.py --margins default --purposes 3,5,8 --episodes 100
    python scripts/shield_validate.py --margins 5 --sumo --episodes 50
"""

import argparse
import json
import tempfile
from collections import defaultdict
from dataclasses import replace
from pathlib import Path

import numpy as np

from agent.contract.streams import Stream
from agent.evaluation.conditions import FreewayCondition
from agent.evaluation.evaluate import run_condition
from agent.learn.simulators import VALIDATION_SEED
from agent.policy.registry import DEFAULT_SUMO_MODEL, make_policy
from agent.policy.shield import ShieldConfig, ShieldedPolicy


def line(name: str, records: list) -> str:
    n = len(records)
    crashed = sum(r["collisions"] > 0 for r in records)
    fault = sum(r.get("collisions_at_fault", 0) > 0 for r in records)
    lane_changes = np.mean([r["lane_changes"] for r in records])
    speed = np.mean([r["mean_speed_mps"] for r in records])
    desired = np.mean([r["desired_speed_pct"] for r in records])
    interventions = np.mean([r.get("interventions", 0) for r in records])
    brakes = sum(r.get("emergency_brakes", 0) for r in records)
    ret = np.mean([r["return"] for r in records])
    return (
        f"{name}: {crashed}/{n} with a collision ({fault} at fault), {lane_changes:.2f} lane "
        f"changes/ep, {desired:.1f} % at desired speed, {speed:.2f} m/s, {interventions:.1f} "
        f"interventions/ep, {brakes} emergency brakes, return {ret:.1f}"
    )


def freeway(
    margins: list[float], purposes: list[float], intervals: list[float], episodes: int
) -> None:
    base = make_policy("rl")
    for interval in intervals:
        cond = FreewayCondition(interval)
        for baseline in (base, make_policy("dp")):
            records = run_condition(
                baseline, cond, episodes, VALIDATION_SEED, stream=Stream.VALIDATE
            )
            name = f"freeway 1 veh./{interval:g} s  {baseline.name}"
            print(line(name, [r.to_json() for r in records]))
        for margin in margins:
            for purpose in purposes:
                cfg = ShieldConfig(lane_change_margin=margin, purpose_s=purpose)
                shield = ShieldedPolicy(base, cfg)
                records = run_condition(
                    shield, cond, episodes, VALIDATION_SEED, stream=Stream.VALIDATE
                )
                name = f"freeway 1 veh./{interval:g} s  rl-shield margin {margin:g}"
                name += f" purpose {purpose:g} s"
                print(line(name, [r.to_json() for r in records]), flush=True)


def sumo(margins: list[float], episodes: int) -> None:
    """SUMO's batches make the policy in each worker from its name: the margin is set through
    the ShieldConfig default, so only the default margin runs here."""
    from agent.evaluation.batch import BatchConfig, make_tasks, run_batch
    from agent.evaluation.table3 import conditions
    from agent.sumo.scenario import DEFAULT_NET

    if margins != [ShieldConfig().lane_change_margin]:
        raise SystemExit("--sumo runs the default lane-change margin only (--margins default)")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        cfg = replace(BatchConfig(out=out, model=DEFAULT_SUMO_MODEL), stream=Stream.VALIDATE)
        tasks = make_tasks(
            ["rl", "rl-shield"], conditions(DEFAULT_NET.name), episodes, VALIDATION_SEED
        )
        run_batch(tasks, cfg, workers=2)
        groups = defaultdict(list)
        for text in (out / "episodes.jsonl").read_text().splitlines():
            r = json.loads(text)
            c = r["condition"]
            groups[(c["slow_speed_mps"], c["sigma"], r["policy"])].append(r)
    for (slow, sigma, policy), records in sorted(groups.items()):
        print(line(f"sumo slow {slow:g} sigma {sigma:g}  {policy}", records))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--margins", default="0,5", help="lane-change margins, or 'default'")
    p.add_argument("--intervals", default="1,2,4,8", help="seconds between entries")
    p.add_argument("--purposes", default="default", help="purpose_s values, or 'default'")
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument("--sumo", action="store_true", help="SUMO's Table 3 conditions instead")
    args = p.parse_args()
    if args.margins == "default":
        margins = [ShieldConfig().lane_change_margin]
    else:
        margins = [float(m) for m in args.margins.split(",")]
    if args.sumo:
        sumo(margins, args.episodes)
    else:
        if args.purposes == "default":
            purposes = [ShieldConfig().purpose_s]
        else:
            purposes = [float(x) for x in args.purposes.split(",")]
        freeway(margins, purposes, [float(i) for i in args.intervals.split(",")], args.episodes)


if __name__ == "__main__":
    main()
