"""TrainConfig and LearnerConfig check themselves, however they are built, and ``train_config``
fills in what depends on the simulator and the initial weights."""

from pathlib import Path
from typing import get_args

import pytest
import torch

from agent.learn.config import LearnerConfig, Sim, TrainConfig, train_config
from agent.learn.settings import SettingError
from agent.learn.simulators import SIMULATORS
from agent.policy.checkpoint import save_checkpoint
from agent.policy.model import QNetwork


def test_the_config_names_the_simulators_the_trainer_has():
    assert set(get_args(Sim)) == set(SIMULATORS)


@pytest.mark.parametrize(
    "make,key",
    [
        (lambda: TrainConfig(num_envs=0), "num_envs"),
        (lambda: TrainConfig(conditions=((2.0, 1.0),)), "conditions"),
        (lambda: TrainConfig(eps_fraction=0.0), "eps_fraction"),
        (lambda: LearnerConfig(gamma=float("nan")), "gamma"),
        (lambda: LearnerConfig(crash_weight=101.0), "crash_weight"),
    ],
)
def test_a_config_built_in_python_is_checked_as_a_file_is(make, key):
    with pytest.raises(SettingError) as exc:
        make()
    assert exc.value.key == key


def test_mirroring_follows_the_simulator_unless_set():
    assert train_config(given={"sim": "freeway"}).learner.mirror is True
    assert train_config(given={"sim": "sumo"}).learner.mirror is False
    assert train_config(given={"learner.mirror": False}).learner.mirror is False
    with pytest.raises(ValueError, match="left-right symmetric"):
        train_config(given={"sim": "sumo", "learner.mirror": True})


def _checkpoint(folder: Path, encoding: str) -> str:
    torch.manual_seed(0)
    path = folder / f"{encoding}.pt"
    save_checkpoint(path, QNetwork(encoding=encoding), {"command": "test"})
    return str(path)


def test_fine_tuning_keeps_the_initial_encoding_unless_a_wider_one_is_asked(tmp_path):
    narrow = _checkpoint(tmp_path, "scaled")
    assert train_config(given={"init_model": narrow}).learner.input_encoding == "scaled"
    wide = {"init_model": narrow, "learner.input_encoding": "speed-detail"}
    assert train_config(given=wide).learner.input_encoding == "speed-detail"
    detail = _checkpoint(tmp_path, "speed-detail")
    with pytest.raises(SettingError, match="does not extend to scaled") as exc:
        train_config(given={"init_model": detail, "learner.input_encoding": "scaled"})
    assert exc.value.key == "learner.input_encoding"
    with pytest.raises(SettingError) as exc:
        train_config(given={"init_model": str(tmp_path / "none.pt")})
    assert exc.value.key == "init_model" and "does not exist" in exc.value.problem
