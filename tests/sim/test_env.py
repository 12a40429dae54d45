"""The gymnasium faces of our simulator: the API, rendering, action masks, and the RL libraries
that users drive them with (stable-baselines3, sb3-contrib, RLlib: the `ray` extra installs what
it imports, and `make setup` installs that extra, so none of them skips)."""

import os
import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.wrappers import RecordVideo
from stable_baselines3.common.env_checker import check_env as check_env_sb3

import agent  # noqa: F401  (registers the environments)
from agent.contract.feasible import feasible_actions
from agent.contract.render import NoDisplayError
from agent.sim import env as sim_env
from agent.sim.env import FreewayVectorEnv


def test_single_env_passes_check_env():
    env = gym.make("freeway/Freeway-v0")
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=3)
    assert obs.shape == (525,) and info["action_mask"].shape == (7,)


def test_make_vec_is_natively_batched_and_autoresets():
    env = gym.make_vec("freeway/Freeway-v0", num_envs=16, entry_interval_s=1.0)
    assert isinstance(env, FreewayVectorEnv)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (16, 525)
    finished = 0
    for _ in range(61):
        obs, reward, terminated, truncated, info = env.step(np.full(16, 6))
        if "_final_obs" in info:
            finished += int(info["_final_obs"].sum())
            assert np.array_equal(info["_final_obs"], terminated | truncated)
    assert finished >= 16  # every env ended at least once (60 steps at most)


def test_same_seed_same_episodes():
    def rollout(seed):
        env = gym.make_vec("freeway/Freeway-v0", num_envs=4)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        out = [obs]
        for _ in range(70):
            obs, r, *_ = env.step(rng.integers(0, 7, 4))
            out.append(obs)
        return np.stack(out)

    assert np.array_equal(rollout(5), rollout(5))
    assert not np.array_equal(rollout(5), rollout(6))


# -- rendering ---------------------------------------------------------------------------------
def test_rgb_array_frames_show_each_step_and_leave_the_episode_as_it_was():
    """Frames of the grid handed out (position noise included) and the action carried out; a
    render draws no random number, so the same seed gives the same episode with or without."""

    def rollout(render: bool):
        env = gym.make("freeway/Freeway-v0", noise=0.1, render_mode="rgb_array")
        assert env.unwrapped.render() is None  # nothing to show before the first reset
        obs, _ = env.reset(seed=4)
        out, frames = [obs], []
        for a in [3, 0, 4, 6, 1] * 4:
            if render:
                frames.append(env.render())
            obs, *_ = env.step(a)
            out.append(obs)
        return np.stack(out), frames

    plain, _ = rollout(False)
    drawn, frames = rollout(True)
    assert np.array_equal(plain, drawn)
    assert all(f.shape == (96, 704, 3) and f.dtype == np.uint8 for f in frames)
    assert not np.array_equal(frames[0], frames[1])


def test_a_frame_marks_the_supervisors_brakes_too():
    """The emergency brake and its lighter steps (actions 7-13) are drawn on the ego like the
    seven, one marker for every brake, and named in the status line."""
    env = gym.make("freeway/Freeway-v0", render_mode="rgb_array")
    env.reset(seed=4)
    frames = {}
    for action in (6, 7, 10, 13):
        env.step(action)
        frames[action] = env.unwrapped.render()
    assert all(f.shape == (96, 704, 3) for f in frames.values())
    assert not np.array_equal(frames[6], frames[7])


def test_human_mode_without_a_display_names_the_missing_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(NoDisplayError, match="DISPLAY"):
        gym.make("freeway/Freeway-v0", render_mode="human")


def test_human_mode_shows_every_reset_and_step_in_a_window(monkeypatch):
    shown = []

    class FakeWindow:
        def __init__(self, title, fps):
            assert fps == 1  # real time: a decision a second

        def show(self, frame):
            shown.append(frame)

        def close(self):
            shown.append("closed")

    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(sim_env, "Window", FakeWindow)
    env = gym.make("freeway/Freeway-v0", render_mode="human")
    env.reset(seed=0)
    for _ in range(3):
        env.step(6)
    env.close()
    assert len(shown) == 5 and shown[-1] == "closed"
    assert all(f.shape == (96, 704, 3) for f in shown[:-1])


def test_record_video_writes_a_video_of_an_episode(tmp_path):
    env = RecordVideo(
        gym.make("freeway/Freeway-v0", render_mode="rgb_array"),
        str(tmp_path / "videos"),
        episode_trigger=lambda episode: episode == 0,
        video_length=12,
        name_prefix="freeway",
    )
    env.reset(seed=0)
    for _ in range(15):
        env.step(6)
    env.close()
    (video,) = (tmp_path / "videos").glob("freeway*.mp4")
    assert video.stat().st_size > 1000


# -- action masks ------------------------------------------------------------------------------
def test_action_masks_are_the_contracts_rule_read_from_the_grid_too():
    env = gym.make("freeway/Freeway-v0", entry_interval_s=1.0)
    obs, info = env.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(120):
        mask = env.unwrapped.action_masks()
        assert np.array_equal(mask, info["action_mask"])
        assert np.array_equal(mask, feasible_actions(obs[None])[0])
        obs, _, term, trunc, info = env.step(int(rng.integers(7)))
        if term or trunc:
            obs, info = env.reset()


# -- the usual RL libraries --------------------------------------------------------------------
def test_stable_baselines3_check_env_passes():
    check_env_sb3(gym.make("freeway/Freeway-v0", render_mode="rgb_array").unwrapped, warn=True)


@pytest.fixture
def sb3_logs(tmp_path, monkeypatch):
    """SB3's logger writes into a new /tmp/SB3-<time> folder per model unless told where: here."""
    monkeypatch.setenv("SB3_LOGDIR", str(tmp_path))


def test_maskable_ppo_learns_on_the_feasible_actions_only(sb3_logs):
    from sb3_contrib import MaskablePPO

    env = gym.make("freeway/Freeway-v0", entry_interval_s=2.0)
    model = MaskablePPO(
        "MlpPolicy", env, n_steps=128, batch_size=64, n_epochs=1, seed=0, device="cpu"
    )
    model.learn(256)
    buf = model.rollout_buffer
    masks = buf.action_masks.reshape(-1, 7).astype(bool)
    actions = buf.actions.reshape(-1).astype(int)
    assert not masks.all()  # the masks were read: some action was infeasible somewhere
    assert masks[np.arange(len(actions)), actions].all()  # and never taken
    obs, _ = env.reset(seed=1)
    action, _ = model.predict(obs, action_masks=env.unwrapped.action_masks(), deterministic=True)
    assert env.unwrapped.action_masks()[int(action)]


def test_sb3_dqn_learns_a_few_hundred_steps(sb3_logs):
    from stable_baselines3 import DQN

    env = gym.make("freeway/Freeway-v0")
    model = DQN(
        "MlpPolicy",
        env,
        learning_starts=100,
        buffer_size=1_000,
        batch_size=32,
        seed=0,
        device="cpu",
    )
    model.learn(300)
    assert model.num_timesteps == 300
    assert env.action_space.contains(int(model.predict(env.reset(seed=0)[0])[0]))


@pytest.mark.slow
def test_rllib_config_builds_and_samples_a_batch():
    import ray  # no importorskip: the ray extra must install what ray.rllib imports
    from ray.rllib.algorithms.ppo import PPOConfig

    config = (
        PPOConfig()
        .environment("freeway/Freeway-v0")
        .env_runners(num_env_runners=0, rollout_fragment_length=64)
        .training(train_batch_size_per_learner=64, minibatch_size=32, num_epochs=1)
    )
    algo = config.build_algo()
    try:
        episodes = algo.env_runner.sample(num_timesteps=64)
        assert sum(len(e) for e in episodes) >= 64
    finally:
        algo.stop()
        ray.shutdown()


README = Path(__file__).resolve().parents[2] / "README.md"


def _readme_python_blocks() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", README.read_text(), flags=re.S | re.M)


def test_the_readme_names_the_masks_the_way_that_works():
    """``gym.make`` wraps the env (OrderEnforcing, ...): the masks are on ``env.unwrapped``."""
    text = README.read_text()
    assert "env.unwrapped.action_masks()" in text
    assert re.search(r"(?<!unwrapped\.)\benv\.action_masks\(\)", text) is None
    env = gym.make("freeway/Freeway-v0")
    _, info = env.reset(seed=0)
    assert np.array_equal(env.unwrapped.action_masks(), info["action_mask"])


@pytest.mark.slow
def test_the_readme_python_blocks_run_as_written(tmp_path):
    """Every ``python`` block of the README, verbatim, in a fresh process with a fresh HOME."""
    blocks = _readme_python_blocks()
    assert blocks, "the README has no python block"
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
    env["HOME"] = str(tmp_path)
    for block in blocks:
        done = subprocess.run(
            [sys.executable, "-c", block],
            cwd=README.parent,
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert done.returncode == 0, f"{block}\n{done.stderr[-3000:]}"
