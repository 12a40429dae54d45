"""Settings from FREEWAY_* and their refusals; the API key on the action routes only."""

from collections.abc import Callable
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from pydantic import ValidationError

from agent.policy.registry import SHIPPED_MODELS
from agent.policy.shield import ShieldConfig
from service.settings import Settings, get_settings

GRID = {"grid": [0.0] * 525}


def test_environment_with_prefix(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FREEWAY_PORT", "9001")
    monkeypatch.setenv("FREEWAY_MAX_BATCH_GRIDS", "17")
    monkeypatch.setenv("FREEWAY_API_KEY", "")
    settings = Settings()
    assert (settings.port, settings.max_batch_grids, settings.api_key) == (9001, 17, None)
    assert settings.host == "127.0.0.1" and settings.model_path is None
    assert settings.models == SHIPPED_MODELS and settings.default_model == "freeway"
    monkeypatch.setenv("FREEWAY_MODEL_PATH", "runs/m.pt")
    monkeypatch.setenv("FREEWAY_DEFAULT_MODEL", "sumo")
    assert (Settings().model_path, Settings().default_model) == (Path("runs/m.pt"), "sumo")
    get_settings.cache_clear()
    assert get_settings() is get_settings()
    get_settings.cache_clear()


def test_a_model_is_added_by_setting_it(monkeypatch: pytest.MonkeyPatch) -> None:
    """One more model is one variable; the shipped ones stay unless told otherwise."""
    monkeypatch.setenv("FREEWAY_MODELS__MINE", "runs/mine/model.pt")
    assert Settings().models == {"mine": Path("runs/mine/model.pt"), **SHIPPED_MODELS}
    monkeypatch.setenv("FREEWAY_DEFAULT_MODEL", "mine")
    monkeypatch.setenv("FREEWAY_SHIPPED_MODELS", "false")
    assert (Settings().models, Settings().default_model) == (
        {"mine": Path("runs/mine/model.pt")},
        "mine",
    )
    monkeypatch.setenv("FREEWAY_MODELS", '{"a": "x.pt", "b": "y.pt"}')
    monkeypatch.setenv("FREEWAY_DEFAULT_MODEL", "b")
    assert list(Settings().models) == ["a", "b", "mine"]
    with pytest.raises(ValidationError, match="must be 1 to 64 letters"):
        Settings(models={"a b": Path("x.pt")})
    with pytest.raises(ValidationError, match="the default model 'sumo' is not among"):
        Settings(default_model="sumo")  # only a, b and mine are served


def test_the_supervisor_is_set_from_the_same_settings(monkeypatch: pytest.MonkeyPatch) -> None:
    assert Settings().shield == ShieldConfig()
    monkeypatch.setenv("FREEWAY_SHIELD__HORIZON_S", "6")
    monkeypatch.setenv("FREEWAY_SHIELD__LANE_CHANGE_MARGIN", "2.5")
    assert Settings().shield == ShieldConfig(horizon_s=6, lane_change_margin=2.5)
    monkeypatch.setenv("FREEWAY_SHIELD__HORIZON_S", "500")
    with pytest.raises(ValidationError, match="horizon_s must be 1 to 120 s, got 500"):
        Settings()
    monkeypatch.delenv("FREEWAY_SHIELD__HORIZON_S")
    with pytest.raises(ValidationError, match="horizn_s"):
        Settings(shield={"horizn_s": 3})  # a misspelt field is no silent default


def test_refuses_an_open_port_without_a_key() -> None:
    with pytest.raises(ValidationError, match="not a loopback address and no api_key"):
        Settings(host="0.0.0.0")
    assert Settings(host="0.0.0.0", api_key="k" * 16).api_key is not None
    assert Settings(host="0.0.0.0", allow_unauthenticated_remote=True).host == "0.0.0.0"
    assert Settings(host="::1").host == "::1"
    with pytest.raises(ValidationError):
        Settings(port=70000)
    with pytest.raises(ValidationError, match="must be 1 to 64 letters"):
        Settings(model_name="a/b")


def test_api_key_guards_the_action_routes(make_client: Callable[..., TestClient]) -> None:
    client = make_client(api_key="s3cret-key")
    assert client.post("/v1/act", json=GRID).status_code == 401
    wrong = client.post("/v1/act", json=GRID, headers={"X-API-Key": "nope"})
    assert wrong.status_code == 401 and "X-API-Key" in wrong.json()["detail"]
    batch = client.post("/v1/act/batch", json={"grids": [GRID["grid"]]})
    assert batch.status_code == 401
    assert client.post("/v1/act", json=GRID, headers={"X-API-Key": "s3cret-key"}).status_code == 200
    for path in ("/healthz", "/metrics", "/v1/model", "/openapi.json"):
        assert client.get(path).status_code == 200, path


def test_openapi_documents_bodies_and_the_key(client: TestClient) -> None:
    schema = client.get("/openapi.json").json()
    act = schema["paths"]["/v1/act"]["post"]
    assert act["security"] == [{"APIKeyHeader": []}]
    assert act["requestBody"]["content"]["application/json"]["schema"]["examples"]
    batch = schema["paths"]["/v1/act/batch"]["post"]["requestBody"]["content"]
    assert set(batch) == {"application/json", "application/octet-stream"}
    assert schema["components"]["securitySchemes"]["APIKeyHeader"]["name"] == "X-API-Key"
    assert {"ActResponse", "BatchActResponse", "ModelInfo", "ErrorResponse"} <= set(
        schema["components"]["schemas"]
    )


def test_model_is_loaded_once_at_startup(model_path: Path) -> None:
    from service.app import create_app

    app = create_app(Settings(model_path=model_path.parent / "missing.pt"))
    with pytest.raises(Exception, match="does not exist"), TestClient(app):
        pass
