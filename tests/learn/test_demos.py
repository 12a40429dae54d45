"""Learning from the DP's demonstrations: table lookups, the rollouts, the margin loss."""

import numpy as np
import pytest
import torch

from agent.cli import main
from agent.contract import Action
from agent.learn.ddqn import Batch, LearnerConfig, join_batches, margin_loss, mirror_batch
from agent.learn.demos import DemoConfig, add_demonstrations, dp_demonstrations, new_demo_buffer
from agent.learn.train import TrainConfig, demo_share
from agent.policy.policies import KeepPolicy
from agent.sim.dp import solve
from agent.sim.scenario import TrafficConfig, draw_scenario, episode_rng


def test_table_lookup_refuses_states_off_the_lattice_and_solutions_without_a_table():
    traffic = TrafficConfig()
    sc = draw_scenario(episode_rng(0, 0), traffic, 60.0)
    sol = solve(sc, traffic, keep_table=True)
    assert sol.action_at(0, sc.ego_lane, sc.ego_speed_mps, 0.0) == sol.actions[0]
    with pytest.raises(ValueError, match="not on the lattice"):
        sol.action_at(1, sc.ego_lane, sc.ego_speed_mps + 0.3, 10.0)
    with pytest.raises(ValueError, match="keep_table"):
        solve(sc, traffic).action_at(0, sc.ego_lane, sc.ego_speed_mps, 0.0)


def test_unperturbed_demonstrations_replay_the_dp_plan_and_earn_its_value():
    traffic = TrafficConfig(entry_interval_s=1.0)
    episodes = range(0, 6)
    obs, taken, ret, nxt, term, disc, expert = dp_demonstrations(
        traffic, episodes, seed=5, perturb=0.0, n_step=1, gamma=0.95
    )
    assert np.array_equal(taken, expert)
    assert len(taken) == 6 * 60 and not term.any()  # the optimum never crashes here
    scenarios = [draw_scenario(episode_rng(5, e), traffic, 60.0) for e in episodes]
    values = sum(solve(sc, traffic).value for sc in scenarios)
    assert ret.sum() == pytest.approx(values, rel=1e-9)
    assert np.allclose(disc, 0.95)


def test_perturbed_demonstrations_label_every_state_with_the_dp_action():
    obs, taken, ret, nxt, term, disc, expert = dp_demonstrations(
        TrafficConfig(entry_interval_s=2.0), range(0, 8), seed=3, perturb=0.5, n_step=3, gamma=0.9
    )
    assert 0.2 < (taken != expert).mean() < 0.6  # random steps keep the DP's label
    assert set(np.unique(expert)) <= set(range(7))
    assert np.all(disc <= 0.9**1 + 1e-6) and np.all(disc >= 0.9**3 - 1e-6)


def test_demo_buffer_holds_every_condition_and_samples_labels():
    conditions = ((2.0, 0.0), (1.0, 0.05))
    demo = DemoConfig(episodes_per_condition=3)
    buf = new_demo_buffer(len(conditions), demo, 525, 0)
    add_demonstrations(buf, conditions, demo, 3, 0.95, 0, 3)
    assert 0 < buf.size <= 2 * 3 * 60
    batch = buf.sample(16)
    assert batch.expert is not None and batch.indices is None
    assert bool((batch.expert >= 0).all())


def test_margin_loss_by_hand():
    q = torch.tensor([[1.0, 2.0, 0.0], [3.0, 0.0, 9.0], [5.0, 0.0, 0.0], [0.0, 4.0, 0.0]])
    feasible = torch.tensor([[True] * 3, [True, True, False], [True] * 3, [True] * 3])
    expert = torch.tensor([0, 0, 0, -1])
    loss = margin_loss(q, expert, feasible, margin=0.5)
    # Row 0: max(1, 2.5, 0.5) - 1. Row 1: action 2 is infeasible: max(3, 0.5) - 3.
    # Row 2: the expert leads by more than the margin. Row 3: no label.
    assert torch.allclose(loss, torch.tensor([1.5, 0.0, 0.0, 0.0]))


def test_joined_batches_keep_the_agents_indices_and_mark_its_samples_unlabelled():
    def batch(n, expert=None):
        z = torch.zeros(n)
        return Batch(
            torch.zeros(n, 525),
            torch.ones(n, dtype=torch.int64),
            z,
            torch.zeros(n, 525),
            z,
            z + 0.9,
            None,
            np.arange(n),
            expert,
        )

    joined = join_batches(batch(3), batch(2, torch.tensor([4, 0])))
    assert joined.expert.tolist() == [-1, -1, -1, 4, 0]
    assert joined.weights.tolist() == [1.0] * 5
    assert joined.indices.tolist() == [0, 1, 2]
    mirrored = mirror_batch(joined, torch.Generator().manual_seed(1))
    flipped = (mirrored.actions != joined.actions).tolist()  # every action is lane_right
    assert flipped == [False, True, True, False, True]  # this generator's draw
    # The flipped demonstration's lane_left becomes lane_right; "no label" stays -1.
    assert mirrored.expert.tolist() == [-1, -1, -1, 4, int(Action.LANE_RIGHT)]


def test_demonstrations_are_refused_in_sumo(capsys):
    with pytest.raises(ValueError, match="DP optimum"):
        TrainConfig(sim="sumo", learner=LearnerConfig(mirror=False), demos=DemoConfig(4))
    with pytest.raises(SystemExit) as exc:
        main(["train", "--sim", "sumo", "--demo-episodes", "4"])
    assert exc.value.code == 2 and "--demo-episodes" in capsys.readouterr().err


def free_tiles_ahead(obs: np.ndarray) -> np.ndarray:
    """Whole free tiles between the ego's front (tile 75 of the centre row) and the next car."""
    occupied = obs.reshape(-1, 3, 175)[:, 1, 75:] != 0
    return np.where(occupied.any(axis=1), occupied.argmax(axis=1), 100)


def test_a_safety_margin_keeps_the_demonstrator_further_from_the_car_ahead():
    def closest(margin: float) -> int:
        obs, *_ = dp_demonstrations(
            TrafficConfig(entry_interval_s=1.0),
            range(0, 16),
            5,
            0.0,
            1,
            0.95,
            safety_margin_m=margin,
        )
        return int(free_tiles_ahead(obs).min())

    # delta0 = 2 m: the optimum closes to 3 free tiles; planning with 5 m keeps more than 5 m.
    assert closest(0.0) < 5 <= closest(3.0)
    # The buffer the trainer builds passes the margin on to its demonstrator.
    demo = DemoConfig(episodes_per_condition=16, perturb=0.0, safety_margin_m=3.0)
    buf = new_demo_buffer(1, demo, 525, 0)
    add_demonstrations(buf, ((1.0, 0.0),), demo, 1, 0.95, 0, 16)
    assert free_tiles_ahead(buf.obs[: buf.size]).min() >= 5


def test_the_demonstrations_share_of_a_batch_falls_linearly():
    cfg = TrainConfig(
        total_env_steps=1000,
        batch_size=200,
        demos=DemoConfig(episodes_per_condition=1, batch_fraction=0.5, batch_fraction_end=0.0),
    )
    assert [demo_share(cfg, s) for s in (0, 500, 1000, 2000)] == [100, 50, 0, 0]


def test_with_a_driver_the_driver_acts_and_the_dp_labels():
    obs, taken, ret, nxt, term, disc, expert = dp_demonstrations(
        TrafficConfig(entry_interval_s=1.0), range(0, 8), 5, 0.0, 1, 0.95, driver=KeepPolicy()
    )
    assert (taken == int(Action.KEEP)).all()
    assert (expert != int(Action.KEEP)).any()  # the DP would have done otherwise somewhere


@pytest.mark.parametrize(
    "bad",
    [
        {"perturb": 1.0},
        {"batch_fraction": -0.1},
        {"batch_fraction_end": 1.0},
        {"safety_margin_m": -1.0},
        {"dagger_rounds": -1},
    ],
)
def test_demo_config_refuses_values_out_of_range(bad):
    with pytest.raises(ValueError, match=next(iter(bad)).split("_")[0]):
        DemoConfig(**bad)


@pytest.mark.parametrize(
    "flags",
    [["--demo-perturb", "1"], ["--demo-fraction", "0"], ["--demo-safety-margin", "-2"]],
)
def test_bad_demonstration_options_exit_2(flags, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["train", *flags])
    assert exc.value.code == 2 and flags[0] in capsys.readouterr().err
