"""The .npz export: the checkpoint's very weights (the same checksum from numpy's arrays, byte for
byte), loaded without torch; the shipped models' exports are committed and up to date."""

import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import torch

from agent.cli import main as freeway
from agent.policy.checkpoint import (
    export_checkpoint,
    load_checkpoint,
    read_checkpoint,
    save_checkpoint,
    weights_checksum,
)
from agent.policy.model import ENCODINGS, QNetwork
from agent.policy.policies import QPolicy
from agent.policy.registry import SHIPPED_MODELS
from agent.policy.weights import (
    CheckpointError,
    export_path,
    fresh_export,
    load_weights,
    read_npz,
    write_npz,
)
from agent.policy.weights import weights_checksum as numpy_checksum

REPO = Path(__file__).resolve().parents[2]
#: Every model in the repository: both stages of our simulator's and SUMO's.
COMMITTED = sorted(REPO.glob("models/**/model.pt"))


def test_the_shipped_table_names_committed_models():
    assert set(SHIPPED_MODELS) == {"freeway", "sumo"}
    assert set(SHIPPED_MODELS.values()) <= set(COMMITTED) and len(COMMITTED) == 3


@pytest.mark.parametrize("model", COMMITTED, ids=lambda p: str(p.relative_to(REPO)))
def test_each_committed_model_has_an_up_to_date_export_of_the_same_weights(model: Path):
    assert fresh_export(model) == export_path(model), f"run: freeway export {model}"
    torch_side = read_checkpoint(model)
    export, record = read_npz(export_path(model))
    assert record == {"source": "model.pt", "source_sha256": record["source_sha256"]}
    assert export.meta == torch_side.meta and export.encoding == torch_side.encoding
    assert sorted(export.arrays) == sorted(torch_side.arrays)
    for key, array in torch_side.arrays.items():
        assert export.arrays[key].tobytes() == array.tobytes(), key
    # the checksum: torch's over the state dict, numpy's over the export's arrays
    state = torch.load(model, weights_only=True)["state_dict"]
    assert weights_checksum(state) == numpy_checksum(export.arrays) == export.meta["checksum"]
    grids = np.random.default_rng(0).uniform(-1, 30, (64, 525)).astype(np.float32)
    grids[grids < 10] = 0.0
    through_torch = QPolicy.from_weights(torch_side)
    through_numpy = QPolicy.from_weights(export)
    np.testing.assert_array_equal(through_numpy.q_values(grids), through_torch.q_values(grids))
    net, _ = load_checkpoint(model)
    with torch.no_grad():
        expected = net(torch.from_numpy(grids)).numpy()
    # numpy's and torch's float32 sums differ in their last bits, as before the export
    np.testing.assert_allclose(through_numpy.raw_q(grids), expected, rtol=1e-5, atol=1e-4)


@pytest.mark.parametrize("encoding", ENCODINGS)
def test_save_checkpoint_exports_beside_and_the_export_is_deterministic(tmp_path, encoding):
    torch.manual_seed(0)
    checksum = save_checkpoint(tmp_path / "m.pt", QNetwork(encoding=encoding), {"seed": 1})
    first = (tmp_path / "m.npz").read_bytes()
    assert read_npz(tmp_path / "m.npz")[0].meta["checksum"] == checksum
    export_checkpoint(tmp_path / "m.pt")
    assert (tmp_path / "m.npz").read_bytes() == first
    assert load_weights(tmp_path / "m.pt").read_from == tmp_path / "m.npz"
    with zipfile.ZipFile(tmp_path / "m.npz") as archive:
        assert {i.date_time for i in archive.infolist()} == {(1980, 1, 1, 0, 0, 0)}


def test_a_stale_export_is_not_used_and_a_tampered_one_is_refused(tmp_path, caplog):
    torch.manual_seed(0)
    save_checkpoint(tmp_path / "m.pt", QNetwork(), {})
    old = (tmp_path / "m.npz").read_bytes()
    torch.manual_seed(1)
    save_checkpoint(tmp_path / "m.pt", QNetwork(), {})  # retrained: the export is rewritten too
    new_checksum = read_checkpoint(tmp_path / "m.pt").meta["checksum"]
    (tmp_path / "m.npz").write_bytes(old)  # ... but an old one is copied back
    assert fresh_export(tmp_path / "m.pt") is None
    weights = load_weights(tmp_path / "m.pt")
    assert weights.read_from == tmp_path / "m.pt" and weights.meta["checksum"] == new_checksum
    assert "m.npz is older than" in caplog.text
    # an export whose arrays were changed fails its checksum
    good = read_npz(tmp_path / "m.npz")[0]
    arrays = dict(good.arrays)
    arrays["layers.0.bias"] = arrays["layers.0.bias"] + 1
    write_npz(tmp_path / "t.npz", arrays, good.meta)
    with pytest.raises(CheckpointError, match="corrupt"):
        load_weights(tmp_path / "t.npz")
    (tmp_path / "junk.npz").write_bytes(b"junk")
    with pytest.raises(CheckpointError, match="not a readable export"):
        load_weights(tmp_path / "junk.npz")
    with pytest.raises(CheckpointError, match="does not exist"):
        load_weights(tmp_path / "none.pt")
    small = dict(good.arrays)
    small["layers.4.weight"], small["layers.4.bias"] = small["layers.4.weight"][:3], np.zeros(3)
    small["layers.4.bias"] = small["layers.4.bias"].astype(np.float32)
    write_npz(tmp_path / "s.npz", small, {**good.meta, "checksum": numpy_checksum(small)})
    with pytest.raises(CheckpointError, match="does not fit the Q-network"):
        QPolicy.from_checkpoint(tmp_path / "s.npz")


def test_loading_an_export_imports_no_torch():
    code = (
        "import sys; from agent.policy.policies import QPolicy; "
        f"p = QPolicy.from_checkpoint({str(SHIPPED_MODELS['sumo'])!r}); "
        "assert p.path.endswith('model.pt'); print('torch' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO)
    assert done.stdout.strip() == "False", done.stderr


def test_freeway_export_writes_and_checks(tmp_path, capsys):
    torch.manual_seed(0)
    save_checkpoint(tmp_path / "m.pt", QNetwork(), {})
    (tmp_path / "m.npz").unlink()
    assert freeway(["export", "--check", str(tmp_path / "m.pt")]) == 1
    assert "missing or not made from" in capsys.readouterr().out
    assert freeway(["export", str(tmp_path / "m.pt")]) == 0
    assert "weights sha256" in capsys.readouterr().out
    assert freeway(["export", "--check", str(tmp_path / "m.pt")]) == 0
    with pytest.raises(SystemExit) as info:
        freeway(["export", str(tmp_path / "none.pt")])
    assert info.value.code == 2 and "does not exist" in capsys.readouterr().err
