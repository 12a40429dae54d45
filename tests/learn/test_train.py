"""A short real training run, and the same seed twice gives identical results."""

import csv
import hashlib
import tempfile
from dataclasses import replace

import numpy as np
import pytest
import torch

from agent.cli import main
from agent.contract import Action, DrivingConfig, crash_penalty
from agent.learn.ddqn import DoubleDQN, LearnerConfig
from agent.learn.train import TrainConfig, charged_rewards, train, validate
from agent.policy.checkpoint import load_checkpoint, save_checkpoint
from agent.policy.model import QNetwork

TINY = dict(
    total_env_steps=2048,
    num_envs=16,
    learning_starts=256,
    eval_every_steps=1024,
    eval_episodes=8,
    batch_size=32,
    buffer_size=4096,
)

#: A tiny run on the command line, for the tests of --init.
TINY_CLI = ["--num-envs", "4", "--steps", "64", "--learning-starts", "32"]
TINY_CLI += ["--eval-every", "64", "--eval-episodes", "1", "--updates-per-step", "1"]

#: The log's wall-time columns, which differ from run to run.
TIMINGS = ("steps_per_s", "wall_s")


@pytest.mark.slow
def test_training_writes_model_log_and_curve(tmp_path):
    config = tmp_path / "run.toml"
    config.write_text("[learner]\nmirror = true\naction_gap = 0.9\n")
    code = main(
        [
            "train",
            "--out",
            str(tmp_path),
            "--steps",
            "2048",
            "--num-envs",
            "16",
            "--learning-starts",
            "256",
            "--eval-every",
            "1024",
            "--eval-episodes",
            "4",
            "--config",
            str(config),
        ]
    )
    assert code == 0
    net, meta = load_checkpoint(tmp_path / "model.pt")
    assert meta["command"].startswith("freeway train")
    assert meta["train_config"]["total_env_steps"] == 2048
    learner = meta["train_config"]["learner"]
    assert (learner["mirror"], learner["action_gap"]) == (True, 0.9)
    rows = list(csv.DictReader((tmp_path / "train_log.csv").open()))
    assert [int(r["env_steps"]) for r in rows] == [1024, 2048]
    assert float(rows[-1]["loss"]) > 0
    assert (tmp_path / "learning_curve.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "learner",
    [
        LearnerConfig(mirror=False, action_gap=0.0, input_encoding="scaled"),
        LearnerConfig(mirror=True, action_gap=0.9),
    ],
    ids=["plain-double-dqn-scaled", "mirror-gap-speed-detail"],
)
def test_same_seed_same_training(tmp_path, learner):
    """The same seed gives the same weights and the same log (bar the timing columns)."""

    def run(name, seed):
        out = tmp_path / name
        train(TrainConfig(seed=seed, learner=learner, **TINY), out, "test", progress=False)
        with (out / "train_log.csv").open() as f:
            rows = [{k: v for k, v in r.items() if k not in TIMINGS} for r in csv.DictReader(f)]
        log = hashlib.sha256(repr(rows).encode()).hexdigest()
        return log, load_checkpoint(out / "model.pt")[1]["checksum"]

    a, b, c = run("a", 1), run("b", 1), run("c", 2)
    assert a == b
    assert a[0] != c[0] and a[1] != c[1]


def test_crash_weight_charges_crashes_only_and_changes_what_is_learned(tmp_path):
    rewards, terminated = np.array([-1.0, -2.0, -3.0]), np.array([False, True, False])
    np.testing.assert_array_equal(charged_rewards(rewards, terminated, 1.0), rewards)
    heavier = charged_rewards(rewards, terminated, 3.0)
    np.testing.assert_array_equal(heavier[[0, 2]], rewards[[0, 2]])
    assert heavier[1] == pytest.approx(-2.0 - 2 * crash_penalty(DrivingConfig()))
    lighter = charged_rewards(rewards, terminated, 0.25)
    np.testing.assert_array_equal(lighter[[0, 2]], rewards[[0, 2]])
    assert lighter[1] == pytest.approx(-2.0 + 0.75 * crash_penalty(DrivingConfig()))
    # With a crash margin the envs charged the widened contract's penalty once: K times that.
    wide = replace(DrivingConfig(), delta0_m=3.0)
    assert crash_penalty(wide) > crash_penalty(DrivingConfig())
    margin = charged_rewards(rewards, terminated, 3.0, wide)
    assert margin[1] == pytest.approx(-2.0 - 2 * crash_penalty(wide))

    def checksum(name, weight):
        learner = LearnerConfig(crash_weight=weight)
        train(TrainConfig(seed=1, learner=learner, **TINY), tmp_path / name, "t", progress=False)
        return load_checkpoint(tmp_path / name / "model.pt")[1]["checksum"]

    assert checksum("once", 1.0) != checksum("thrice", 3.0)  # the tiny run does crash


@pytest.mark.slow
def test_training_in_sumo_from_a_checkpoint(tmp_path, monkeypatch):
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    monkeypatch.setenv("TMPDIR", str(scratch))  # and in the envs' subprocesses
    torch.manual_seed(0)
    init = tmp_path / "init.pt"
    save_checkpoint(init, QNetwork(), {"command": "test"})
    code = main(
        [
            "train",
            "--sim",
            "sumo",
            "--init",
            str(init),
            "--num-envs",
            "2",
            "--steps",
            "200",
            "--learning-starts",
            "50",
            "--eval-every",
            "200",
            "--eval-episodes",
            "1",
            "--updates-per-step",
            "1",
            "--out",
            str(tmp_path / "sumo"),
        ]
    )
    assert code == 0
    _, meta = load_checkpoint(tmp_path / "sumo" / "model.pt")
    assert meta["train_config"]["sim"] == "sumo"
    assert meta["train_config"]["init_model"] == str(init)
    assert meta["train_config"]["learner"]["mirror"] is False  # SUMO's traffic is asymmetric
    assert not [p.name for p in scratch.iterdir() if p.name.startswith("freeway-")]  # closed


def test_mirrored_replay_is_refused_in_sumo():
    with pytest.raises(ValueError, match="left-right symmetric"):
        TrainConfig(sim="sumo")
    assert TrainConfig(sim="sumo", learner=LearnerConfig(mirror=False)).sim == "sumo"


def test_init_from_a_bad_checkpoint_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["train", "--init", str(tmp_path / "none.pt"), "--out", str(tmp_path)])
    assert exc.value.code == 2 and "--init" in capsys.readouterr().err


def test_fine_tuning_keeps_the_initial_weights_unless_beaten(tmp_path):
    torch.manual_seed(3)
    init = tmp_path / "init.pt"
    save_checkpoint(init, QNetwork(), {"command": "test"})
    scores = iter([0.0, -1.0, -2.0])  # the start validates best, training only worse

    def validate(learner, cfg):
        return {
            "eval_return": next(scores),
            "eval_collisions": 0,
            "eval_desired_speed_pct": 0.0,
            "eval_lane_changes": 0,
        }

    cfg = TrainConfig(init_model=str(init), **TINY)
    result = train(cfg, tmp_path / "out", "test", validate_fn=validate, progress=False)
    assert [r["env_steps"] for r in result["rows"]] == [0, 1024, 2048]
    kept = load_checkpoint(tmp_path / "out" / "model.pt")[1]
    assert kept["selected_at"]["env_steps"] == 0
    assert kept["checksum"] == load_checkpoint(init)[1]["checksum"]


def test_fine_tuning_takes_the_encoding_of_its_initial_weights(tmp_path, capsys):
    init = tmp_path / "init.pt"
    save_checkpoint(init, QNetwork(encoding="speed-detail"), {"command": "test"})
    code = main(["train", "--init", str(init), "--out", str(tmp_path / "a"), *TINY_CLI])
    assert code == 0
    net, meta = load_checkpoint(tmp_path / "a" / "model.pt")
    assert net.encoding == meta["train_config"]["learner"]["input_encoding"] == "speed-detail"
    with pytest.raises(SystemExit) as exc:
        main(["train", "--init", str(init), "--input-encoding", "scaled", *TINY_CLI])
    assert exc.value.code == 2
    assert "encodes grids as speed-detail" in capsys.readouterr().err
    with pytest.raises(ValueError, match="encode grids as 'speed-detail'"):
        DoubleDQN(LearnerConfig(input_encoding="scaled")).load_weights(
            QNetwork(encoding="speed-detail")
        )


def test_fine_tuning_from_a_checkpoint_saved_with_since_removed_settings(tmp_path):
    """Older checkpoints record settings the trainer no longer has (demonstrations, the
    weights' average, the n-step cut): they still load, drive and start a run."""
    from agent.policy.policies import QPolicy

    torch.manual_seed(0)
    init = tmp_path / "old.pt"
    learner = {"value_rescaling": True, "reward_scale": 0.01, "ema_decay": 0.99}
    learner |= {"n_step_cut": True, "demo_margin": 0.1, "demo_weight": 1.0}
    legacy = {"sim": "freeway", "demos": {"episodes_per_condition": 4}, "learner": learner}
    save_checkpoint(init, QNetwork(), {"command": "old", "train_config": legacy})
    assert QPolicy.from_checkpoint(init).rescaled
    out = tmp_path / "tuned"
    assert main(["train", "--init", str(init), "--out", str(out), *TINY_CLI]) == 0
    saved = load_checkpoint(out / "model.pt")[1]["train_config"]
    assert saved["init_model"] == str(init)
    assert "demos" not in saved and not {"ema_decay", "n_step_cut"} & set(saved["learner"])


def test_fine_tuning_may_widen_the_encoding_and_starts_from_the_same_q_values(tmp_path):
    torch.manual_seed(0)
    narrow = QNetwork(encoding="speed-detail")
    init = tmp_path / "init.pt"
    save_checkpoint(init, narrow, {"command": "test"})
    learner = DoubleDQN(LearnerConfig(input_encoding="speed-relative"))
    learner.load_weights(load_checkpoint(init)[0])
    grids = torch.rand(32, 525) * 25 * (torch.rand(32, 525) > 0.7)
    with torch.no_grad():
        assert torch.allclose(learner.online(grids), narrow(grids), atol=1e-6)
        assert torch.allclose(learner.target(grids), narrow(grids), atol=1e-6)
    out = tmp_path / "wide"
    args = ["train", "--init", str(init), "--input-encoding", "speed-relative", "--out", str(out)]
    assert main([*args, *TINY_CLI]) == 0
    assert load_checkpoint(out / "model.pt")[0].encoding == "speed-relative"


def test_a_checkpoint_records_the_commit_its_training_started_at(tmp_path, monkeypatch):
    import agent.learn.train
    import agent.policy.checkpoint

    monkeypatch.setattr(agent.learn.train, "git_commit", lambda: "at-start")
    monkeypatch.setattr(agent.policy.checkpoint, "git_commit", lambda: "committed-meanwhile")
    train(TrainConfig(**TINY), tmp_path, "test", progress=False)
    assert load_checkpoint(tmp_path / "model.pt")[1]["git_commit"] == "at-start"


def test_keep_checkpoints_keeps_every_validated_one_and_model_pt_is_the_best(tmp_path):
    out = tmp_path / "run"
    assert (
        main(["train", "--out", str(out), "--keep-checkpoints", *TINY_CLI, "--steps", "128"]) == 0
    )
    kept = sorted((out / "checkpoints").glob("step-*.pt"))
    with (out / "train_log.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [p.name for p in kept] == [f"step-{int(r['env_steps']):08d}.pt" for r in rows]
    best = max(rows, key=lambda r: float(r["eval_return"]))
    best_meta = load_checkpoint(out / "model.pt")[1]
    assert best_meta["selected_at"]["env_steps"] == int(best["env_steps"])
    kept_meta = load_checkpoint(out / "checkpoints" / f"step-{int(best['env_steps']):08d}.pt")[1]
    assert kept_meta["checksum"] == best_meta["checksum"]


def test_without_keep_checkpoints_only_model_pt_is_written(tmp_path):
    assert main(["train", "--out", str(tmp_path), *TINY_CLI]) == 0
    assert (tmp_path / "model.pt").exists() and not (tmp_path / "checkpoints").exists()


def test_gamma_reaches_the_learner_and_learner_options_are_checked(tmp_path, capsys):
    assert main(["train", "--out", str(tmp_path), "--gamma", "0.97", *TINY_CLI]) == 0
    assert load_checkpoint(tmp_path / "model.pt")[1]["train_config"]["learner"]["gamma"] == 0.97
    bad_values = [("--gamma", "0"), ("--gamma", "1"), ("--gamma", "1.5")]
    bad_values += [("--crash-weight", "0"), ("--crash-weight", "101")]
    for flag, bad in bad_values:
        with pytest.raises(SystemExit) as exc:
            main(["train", "--out", str(tmp_path), flag, bad, *TINY_CLI])
        assert exc.value.code == 2
        assert flag in capsys.readouterr().err


def test_eps_end_is_the_rate_kept_after_the_first_quarter(tmp_path, capsys):
    from agent.learn.train import epsilon_at

    assert main(["train", "--out", str(tmp_path), "--eps-end", "0.1", *TINY_CLI]) == 0
    saved = load_checkpoint(tmp_path / "model.pt")[1]["train_config"]
    assert saved["eps_end"] == 0.1
    cfg = TrainConfig(**{**TINY, "eps_start": 0.5, "eps_end": 0.1, "total_env_steps": 400})
    assert [epsilon_at(s, cfg) for s in (0, 50, 100, 400)] == pytest.approx([0.5, 0.3, 0.1, 0.1])
    with pytest.raises(SystemExit) as exc:
        main(["train", "--out", str(tmp_path), "--eps-end", "1.5", *TINY_CLI])
    assert exc.value.code == 2 and "--eps-end" in capsys.readouterr().err


def test_crash_margin_widens_the_learners_collisions_only(tmp_path, capsys):
    """--crash-margin M: the training traffic counts a gap of delta0 + M as a collision;
    validation (and every table) keeps the contract's delta0. SUMO's side:
    tests/sumo/test_bridge.py::test_a_training_margin_is_the_egos_collision_gap."""
    from agent.learn.train import make_envs
    from agent.sim.freeway import FreewayBatch
    from tests.sim.test_freeway import one_vehicle

    # A car 2.5 m ahead at the ego's speed: safe under the contract, a crash with 1 m more.
    outcomes = []
    for delta0 in (2.0, 3.0):
        b = FreewayBatch(1, cfg=replace(DrivingConfig(), delta0_m=delta0))
        b.load([0], [one_vehicle(1, 15.0, -1.0, ego_speed=15.0)])  # front at 15 m, rear 10 m
        b.ego_x[0] = 7.5
        outcomes.append(bool(b.step(np.array([Action.KEEP])).terminated[0]))
    assert outcomes == [False, True]

    cfg = TrainConfig(learner=LearnerConfig(crash_margin_m=1.0), **TINY)
    for config, delta0 in ((cfg, 3.0), (TrainConfig(**TINY), 2.0)):
        envs = make_envs(config)
        assert {env.unwrapped.cfg.delta0_m for env in envs} == {delta0}
        for env in envs:
            env.close()
    # Validation drives the contract's traffic whatever the margin: the same row for both.
    learner = DoubleDQN(cfg.learner, seed=0, total_updates=1)
    assert validate(learner, cfg) == validate(learner, TrainConfig(**TINY))

    assert main(["train", "--out", str(tmp_path), "--crash-margin", "1", *TINY_CLI]) == 0
    saved = load_checkpoint(tmp_path / "model.pt")[1]["train_config"]
    assert saved["learner"]["crash_margin_m"] == 1.0
    with pytest.raises(SystemExit) as exc:
        main(["train", "--crash-margin", "11", "--out", str(tmp_path / "s")])
    assert exc.value.code == 2 and "--crash-margin" in capsys.readouterr().err
