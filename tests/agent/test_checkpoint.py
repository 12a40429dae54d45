"""Checkpoints carry their metadata and refuse what does not fit."""

import pytest
import torch

from agent.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from agent.model import NumpyQ, QNetwork


def test_round_trip_and_numpy_twin(tmp_path):
    torch.manual_seed(0)
    net = QNetwork()
    checksum = save_checkpoint(tmp_path / "m.pt", net, {"command": "test"})
    loaded, meta = load_checkpoint(tmp_path / "m.pt")
    assert meta["checksum"] == checksum and meta["command"] == "test"
    assert meta["actions"][0] == "lane_left" and meta["grid"]["tiles"] == 175
    x = torch.rand(4, 525) * 30
    assert torch.allclose(loaded(x), net(x))
    assert abs(NumpyQ(net)(x.numpy()) - net(x).detach().numpy()).max() < 1e-4


def test_missing_corrupt_and_foreign_checkpoints(tmp_path):
    with pytest.raises(CheckpointError, match="does not exist"):
        load_checkpoint(tmp_path / "nope.pt")
    (tmp_path / "junk.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="not a readable"):
        load_checkpoint(tmp_path / "junk.pt")
    save_checkpoint(tmp_path / "m.pt", QNetwork(), {})
    blob = torch.load(tmp_path / "m.pt", weights_only=True)
    blob["meta"]["grid"]["tiles"] = 100
    torch.save(blob, tmp_path / "grid.pt")
    with pytest.raises(CheckpointError, match="trained on grid"):
        load_checkpoint(tmp_path / "grid.pt")
    blob = torch.load(tmp_path / "m.pt", weights_only=True)
    blob["meta"]["actions"] = ["keep"]
    torch.save(blob, tmp_path / "act.pt")
    with pytest.raises(CheckpointError, match="has actions"):
        load_checkpoint(tmp_path / "act.pt")
    blob = torch.load(tmp_path / "m.pt", weights_only=True)
    blob["state_dict"]["layers.0.bias"] += 1.0
    torch.save(blob, tmp_path / "tampered.pt")
    with pytest.raises(CheckpointError, match="corrupt"):
        load_checkpoint(tmp_path / "tampered.pt")
