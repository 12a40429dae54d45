"""Checkpoints carry their metadata and refuse what does not fit."""

import pytest
import torch

from agent.policy.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from agent.policy.model import (
    EGO_TILE,
    ENCODINGS,
    RELATIVE_CLIP,
    SPEED_DETAIL,
    NumpyQ,
    QNetwork,
    extend_first_layer,
    relative_channel,
    speed_channel,
)


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_round_trip_and_numpy_twin(tmp_path, encoding):
    torch.manual_seed(0)
    net = QNetwork(encoding=encoding)
    checksum = save_checkpoint(tmp_path / "m.pt", net, {"command": "test"})
    loaded, meta = load_checkpoint(tmp_path / "m.pt")
    assert meta["checksum"] == checksum and meta["command"] == "test"
    assert meta["actions"][0] == "lane_left" and meta["grid"]["tiles"] == 175
    assert loaded.encoding == meta["input_encoding"] == encoding
    x = torch.rand(4, 525) * 30 - 1  # speeds, free road and off-road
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


def test_checkpoints_from_before_encodings_load_as_scaled(tmp_path):
    save_checkpoint(tmp_path / "m.pt", QNetwork(encoding="scaled"), {})
    blob = torch.load(tmp_path / "m.pt", weights_only=True)
    del blob["meta"]["input_encoding"]
    torch.save(blob, tmp_path / "old.pt")
    assert load_checkpoint(tmp_path / "old.pt")[0].encoding == "scaled"
    blob["meta"]["input_encoding"] = "polar"
    torch.save(blob, tmp_path / "polar.pt")
    with pytest.raises(CheckpointError, match="unknown input encoding 'polar'"):
        load_checkpoint(tmp_path / "polar.pt")
    blob["meta"]["input_encoding"] = "speed-detail"  # the first layer has half its inputs
    torch.save(blob, tmp_path / "shape.pt")
    with pytest.raises(CheckpointError, match="does not fit the Q-network"):
        load_checkpoint(tmp_path / "shape.pt")


def test_speed_detail_resolves_a_metre_per_second_on_occupied_tiles_up_to_21():
    grid = torch.zeros(1, 525)
    grid[0, :175] = -1.0  # off-road row
    grid[0, 245:250] = 20.0  # the ego's tiles
    faster = grid.clone()
    faster[0, 245:250] = 21.0
    detail = speed_channel(faster) - speed_channel(grid)
    assert torch.allclose(detail[0, 245:250], torch.full((5,), 1 / SPEED_DETAIL))
    assert detail.abs().sum() == pytest.approx(5 / SPEED_DETAIL)
    assert (speed_channel(grid)[0, :175] == 0).all()  # off the road: no speed
    assert (speed_channel(grid.numpy()) == speed_channel(grid).numpy()).all()
    beyond = grid.clone()
    beyond[0, 245:250] = 25.0  # faster than anything our simulator shows: saturated
    assert torch.equal(speed_channel(beyond), speed_channel(faster))
    assert (speed_channel(beyond.numpy()) == speed_channel(faster.numpy())).all()


def test_speed_relative_gives_each_occupied_tile_its_speed_against_the_egos():
    grid = torch.zeros(1, 525)
    grid[0, :175] = -1.0  # off-road row
    grid[0, EGO_TILE - 4 : EGO_TILE + 1] = 21.0  # the ego's tiles
    grid[0, 175 + 20 : 175 + 25] = 25.0  # a fast car 50 m behind, in the ego's lane
    grid[0, 350 + 120 : 350 + 125] = 17.0  # a slower one ahead, in the lane to the right
    grid[0, 350 + 0 : 350 + 5] = 60.0  # beyond the clip
    rel = relative_channel(grid)
    assert (rel[0, EGO_TILE - 4 : EGO_TILE + 1] == 0).all()  # the ego against itself
    assert torch.allclose(rel[0, 195:200], torch.full((5,), 4 / SPEED_DETAIL))
    assert torch.allclose(rel[0, 470:475], torch.full((5,), -4 / SPEED_DETAIL))
    assert (rel[0, 350:355] == RELATIVE_CLIP).all()
    assert (rel[0, :175] == 0).all() and (rel[grid == 0] == 0).all()  # off-road, free road
    assert (relative_channel(grid.numpy()) == rel.numpy()).all()
    assert EGO_TILE == 175 + 74  # the middle row; the ego's front at 75 m into the 175 m


def test_a_net_extended_to_a_wider_encoding_computes_the_same_q_values():
    torch.manual_seed(1)
    narrow = QNetwork(encoding="speed-detail")
    wide = extend_first_layer(narrow, "speed-relative")
    grids = torch.rand(16, 525) * 25 * (torch.rand(16, 525) > 0.7)
    with torch.no_grad():
        assert torch.allclose(wide(grids), narrow(grids), atol=1e-6)  # float sums differ
    with pytest.raises(ValueError, match="does not extend"):
        extend_first_layer(wide, "speed-detail")
    with pytest.raises(ValueError, match="does not extend"):
        extend_first_layer(QNetwork(encoding="scaled"), "scaled")
