"""Models by name: every shipped model beside --model, ?model=NAME on /v1, the default as before."""

import argparse
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from agent.contract import ACTION_NAMES
from agent.policy.policies import QPolicy
from agent.policy.registry import SHIPPED_MODELS, model_name
from agent.policy.weights import load_weights
from service.models import load_models
from service.settings import Settings

SHIPPED = {name: QPolicy.from_checkpoint(path) for name, path in SHIPPED_MODELS.items()}


def test_the_service_lists_every_model_and_the_default(
    client: TestClient, policy: QPolicy, model_path: Path
) -> None:
    listing = client.get("/v1/models").json()
    name = model_name(model_path)  # "m": the test model, served as the default
    assert listing["default"] == name
    assert [m["name"] for m in listing["models"]] == [name, "freeway", "sumo"]
    checksums = {m["name"]: m["checksum"] for m in listing["models"]}
    assert checksums[name] == policy.meta["checksum"]
    for shipped, path in SHIPPED_MODELS.items():
        assert checksums[shipped] == load_weights(path).meta["checksum"]
        assert next(m for m in listing["models"] if m["name"] == shipped)["source"] == str(path)
    info = client.get("/v1/model", params={"model": "sumo"}).json()
    assert (info["name"], info["default"], info["checksum"]) == ("sumo", False, checksums["sumo"])
    assert info["version"] == checksums["sumo"][:12]
    assert info["input_encoding"] == SHIPPED["sumo"].encoding
    assert client.get("/v1/model").json()["name"] == name


def test_act_asks_the_model_named(
    client: TestClient, policy: QPolicy, random_grids: Callable[..., np.ndarray]
) -> None:
    grids = random_grids(6, seed=3)
    for name, expected in (*SHIPPED.items(), (None, policy)):
        params = {"model": name} if name else {}
        for grid in grids:
            body = client.post("/v1/act", json={"grid": grid.tolist()}, params=params).json()
            np.testing.assert_array_equal(
                np.float32(body["q_values"]), expected.q_values(grid[None])[0]
            )
            assert body["action"] == int(expected.act(grid[None])[0])
        batch = client.post("/v1/act/batch", json={"grids": grids.tolist()}, params=params)
        assert batch.json()["actions"] == expected.act(grids).tolist(), name
        octets = client.post(
            "/v1/act/batch",
            content=grids.astype("<f4").tobytes(),
            params=params,
            headers={"content-type": "application/octet-stream"},
        )
        assert octets.json()["actions"] == expected.act(grids.astype(np.float32)).tolist()
    # the two shipped models disagree somewhere: the name does pick the model
    assert not np.array_equal(SHIPPED["sumo"].q_values(grids), SHIPPED["freeway"].q_values(grids))


def test_an_unknown_model_is_a_404_naming_the_served_ones(client: TestClient) -> None:
    for path in ("/v1/act", "/v1/act/batch"):
        r = client.post(path, json={"grid": [0.0] * 525}, params={"model": "nope"})
        assert r.status_code == 404
        assert r.json()["detail"].startswith("no model 'nope'; this service has m, freeway, sumo")
    assert client.get("/v1/model", params={"model": "nope"}).status_code == 404


def test_without_model_path_the_default_is_freeway_as_before() -> None:
    models = load_models(Settings())
    assert models.default_name == "freeway" and models.names() == ["freeway", "sumo"]
    assert models.default.policy.meta["checksum"] == SHIPPED["freeway"].meta["checksum"]
    assert load_models(Settings(model_path=Path("sumo"))).default_name == "sumo"
    assert load_models(Settings(default_model="sumo")).default.name == "sumo"


def test_model_path_under_its_name_an_override_and_alone(model_path: Path) -> None:
    named = load_models(Settings(model_path=model_path, model_name="mine"))
    assert named.names() == ["mine", "freeway", "sumo"] and named.default_name == "mine"
    # served under a shipped name: it replaces that one, so a client that checks sees it
    replaced = load_models(Settings(model_path=model_path, model_name="sumo"))
    assert replaced.get("sumo").checksum != SHIPPED["sumo"].meta["checksum"]
    alone = load_models(Settings(model_path=model_path, shipped_models=False))
    assert alone.names() == [model_name(model_path)]
    with pytest.raises(ValueError, match="default model 'sumo' is not among"):
        load_models(Settings(model_path=model_path, shipped_models=False, default_model="sumo"))


def test_an_export_alone_is_served(tmp_path: Path, model_path: Path) -> None:
    """A serving image may carry only the .npz files."""
    export = tmp_path / "only" / "model.npz"
    export.parent.mkdir()
    export.write_bytes(model_path.with_suffix(".npz").read_bytes())
    models = load_models(Settings(model_path=export, shipped_models=False))
    assert models.names() == ["only"]
    gone = load_models(Settings(model_path=export.with_suffix(".pt"), shipped_models=False))
    assert gone.default.checksum == models.default.checksum


def test_serve_options_name_and_pick_models(
    monkeypatch: pytest.MonkeyPatch, model_path: Path, capsys: pytest.CaptureFixture
) -> None:
    from agent.cli import serve

    seen: dict = {}
    monkeypatch.setattr("uvicorn.run", lambda app, **kw: seen.update(app=app, **kw))
    parser = argparse.ArgumentParser()
    serve.register(parser.add_subparsers())

    def served(*argv: str) -> TestClient:
        args = parser.parse_args(["serve", *argv])
        assert args.func(args) == 0
        client = TestClient(seen["app"])
        client.__enter__()
        return client

    client = served("--model", "sumo")
    assert client.get("/v1/models").json()["default"] == "sumo"
    client.__exit__(None, None, None)
    client = served("--model", str(model_path), "--model-name", "x", "--default-model", "freeway")
    listing = client.get("/v1/models").json()
    assert listing["default"] == "freeway" and [m["name"] for m in listing["models"]][0] == "x"
    client.__exit__(None, None, None)
    args = parser.parse_args(["serve", "--default-model", "nope"])
    with pytest.raises(Exception, match="default model 'nope' is not among"):
        args.func(args)
    assert ACTION_NAMES  # the contract the listing serves is the one imported
