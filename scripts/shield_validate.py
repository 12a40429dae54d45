"""The rl-shield supervisor's settings on the VALIDATE stream (the only stream a choice looks at).

For each combination of the ShieldConfig values asked for (``--vary``), rl-shield on our
simulator at the densities asked for, rl and dp beside it; or (``--sumo``, the defaults) on
SUMO's four Table 3 conditions, rl beside it. One line per cell: episodes
with a collision (the ego at fault in how many), lane changes and time at the desired speed (or
average speed) per episode, the supervisor's interventions and emergency brakes, mean return.
docs/shield.md quotes its output.

    .venv/bin/python scripts/shield_validate.py --vary lane_change_margin=0,5,10 --intervals 1,4
    .venv/bin/python scripts/shield_validate.py --vary purpose_s=5,8 --vary headway_s=0,2
    .venv/bin/python scripts/shield_validate.py --sumo --episodes 50
    .venv/bin/python scripts/shield_validate.py --baselines dp,mpc --intervals 8,4,2
    .venv/bin/python scripts/shield_validate.py --vary plan_ahead=0,1 --noise 0.05,0.1,0.15
    .venv/bin/python scripts/shield_validate.py --model models/freeway/model.pt --baselines ""
"""

import argparse
import itertools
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
from agent.policy.registry import DEFAULT_MODEL, DEFAULT_SUMO_MODEL, make_policy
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
    settings: list[dict[str, float]],
    intervals: list[float],
    episodes: int,
    baselines: list[str],
    noises: list[float],
    model: str,
) -> None:
    base = make_policy("rl", model)
    beside = [base if name == "rl" else make_policy(name) for name in baselines]
    for interval, noise in itertools.product(intervals, noises):
        cond = FreewayCondition(interval, noise)
        where = f"1 veh./{interval:g} s" + (f", noise {noise:g}" if noise else "")
        for baseline in beside:
            records = run_condition(
                baseline, cond, episodes, VALIDATION_SEED, stream=Stream.VALIDATE
            )
            name = f"freeway {where}  {baseline.name}"
            print(line(name, [r.to_json() for r in records]), flush=True)
        for setting in settings:
            shield = ShieldedPolicy(base, ShieldConfig(**setting))
            records = run_condition(shield, cond, episodes, VALIDATION_SEED, stream=Stream.VALIDATE)
            named = " ".join(f"{k} {v:g}" for k, v in setting.items()) or "defaults"
            name = f"freeway {where}  rl-shield {named}"
            print(line(name, [r.to_json() for r in records]), flush=True)


def settings_of(vary: list[str]) -> list[dict[str, float]]:
    """``NAME=V1,V2`` options: every combination of the ShieldConfig values they name."""
    axes = []
    for option in vary:
        name, _, values = option.partition("=")
        if name not in ShieldConfig.__dataclass_fields__:
            raise SystemExit(f"--vary {option}: ShieldConfig has no field {name!r}")
        axes.append([(name, float(v)) for v in values.split(",")])
    return [dict(combo) for combo in itertools.product(*axes)]


def sumo(episodes: int) -> None:
    """SUMO's batches make the policy in each worker from its name: only the ShieldConfig
    defaults run here."""
    from agent.evaluation.batch import BatchConfig, make_tasks, run_batch
    from agent.evaluation.table3 import conditions

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        cfg = replace(BatchConfig(out=out, model=DEFAULT_SUMO_MODEL), stream=Stream.VALIDATE)
        tasks = make_tasks(["rl", "rl-shield"], conditions(), episodes, VALIDATION_SEED)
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
    p.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="NAME=V1,V2",
        help="a ShieldConfig field and its values (repeatable: every combination); default: "
        "the defaults only",
    )
    p.add_argument("--intervals", default="1,2,4,8", help="seconds between entries")
    p.add_argument(
        "--noise", default="0", help="sensor errors, fractions of distance (Table 2: 0.05,0.1,0.15)"
    )
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument(
        "--baselines",
        default="rl,dp",
        help="policies run beside rl-shield in our simulator (e.g. rl,dp,mpc)",
    )
    p.add_argument(
        "--model",
        default=str(DEFAULT_MODEL),
        help="the network of rl and under rl-shield in our simulator (a checkpoint or a shipped "
        "model's name; default the shipped one)",
    )
    p.add_argument("--sumo", action="store_true", help="SUMO's Table 3 conditions instead")
    args = p.parse_args()
    if args.sumo:
        if args.vary:
            raise SystemExit("--sumo runs the ShieldConfig defaults only (its workers make it)")
        sumo(args.episodes)
    else:
        freeway(
            settings_of(args.vary),
            [float(i) for i in args.intervals.split(",")],
            args.episodes,
            [name for name in args.baselines.split(",") if name],
            [float(e) for e in args.noise.split(",")],
            args.model,
        )


if __name__ == "__main__":
    main()
