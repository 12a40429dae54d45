"""The service's typed settings: environment variables ``FREEWAY_*`` or keyword overrides.

Nested values take ``__``: ``FREEWAY_MODELS__MINE=runs/mine/model.pt`` serves one more model,
``FREEWAY_SHIELD__HORIZON_S=6`` sets the supervisor's horizon (docs/service.md).
"""

import ipaddress
from dataclasses import fields
from functools import lru_cache
from pathlib import Path
from typing import Any

from pydantic import Field, SecretStr, field_validator, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from agent.policy.registry import DEFAULT_MODEL_NAME, MODEL_NAME, SHIPPED_MODELS, model_name
from agent.policy.shield import ShieldConfig
from agent.policy.weights import export_path

#: How pydantic spells false (``FREEWAY_SHIPPED_MODELS=0``), read before the field is parsed.
_FALSE = frozenset({"false", "0", "no", "off", "f", "n"})


class Settings(BaseSettings):
    """Everything the service can be told; limits bound the work one request may cause."""

    model_config = SettingsConfigDict(
        env_prefix="FREEWAY_", env_nested_delimiter="__", frozen=True, extra="ignore"
    )

    models: dict[str, Path] = Field(
        default_factory=lambda: dict(SHIPPED_MODELS),
        description="the served models, name -> checkpoint (.pt, or its .npz export); the "
        "shipped ones (freeway, sumo) by default, and those given are served beside them "
        "(a shipped name given: that path under it) unless shipped_models is false",
    )
    default_model: str = Field(
        DEFAULT_MODEL_NAME,
        description="the model a request without ?model= gets (default: model_path's, else "
        f"{DEFAULT_MODEL_NAME}); one of models",
    )
    shipped_models: bool = Field(
        True, description="serve the shipped models beside those given in models"
    )
    model_path: Path | None = Field(
        None,
        description="freeway serve --model: one more entry of models, under model_name, and "
        "the default; a shipped model's name that is no file makes that one the default",
    )
    model_name: str | None = Field(
        None,
        description="the name model_path is served under (default: its folder's name for "
        "model.pt, else its file's stem)",
    )
    shield: ShieldConfig = Field(
        default_factory=ShieldConfig,
        description="rl-shield's supervisor behind ?shield=true (agent.policy.shield.ShieldConfig: "
        "horizon_s, lane_change_margin, reversal_s, ...; docs/shield.md)",
    )
    host: str = Field("127.0.0.1", description="address to bind; loopback unless told otherwise")
    port: int = Field(8000, ge=0, le=65535, description="TCP port (0 picks a free one)")
    max_batch_grids: int = Field(
        4096, ge=1, le=1_000_000, description="most grids in one POST /v1/act/batch"
    )
    max_body_bytes: int = Field(
        32 * 1024 * 1024,
        ge=4096,
        description="largest request body (bytes); a JSON batch of 4096 grids needs ~20 MiB",
    )
    body_timeout_s: float = Field(
        30.0,
        gt=0,
        le=3600,
        description="seconds a request's whole body may take to arrive once its headers have; "
        "a body still incomplete then is answered 408 and the connection closed",
    )
    api_key: SecretStr | None = Field(
        None, description="when set, the action endpoints require header X-API-Key"
    )
    allow_unauthenticated_remote: bool = Field(
        False, description="allow a non-loopback host without an api_key (unsafe)"
    )
    blas_threads: int = Field(
        1,
        ge=1,
        le=256,
        description="BLAS threads per forward pass; more spin and stall on a busy machine",
    )
    access_log: bool = Field(False, description="uvicorn's log line for every request")

    @model_validator(mode="before")
    @classmethod
    def _served_models(cls, data: Any) -> Any:
        """``models`` as served: the shipped ones beside those given, ``model_path`` among them
        (and the default unless one is named)."""
        if not isinstance(data, dict):
            return data
        data = dict(data)
        given = dict(data.get("models") or {})
        path, name = data.get("model_path"), data.get("model_name")
        default = data.get("default_model")
        if path is not None:
            shipped = str(path) in SHIPPED_MODELS and not checkpoint_exists(Path(path))
            own = str(path) if shipped else name or model_name(path)
            if not shipped:
                given[own] = path
            default = default or own
        if str(data.get("shipped_models", True)).strip().lower() not in _FALSE:
            given = {**given, **{k: v for k, v in SHIPPED_MODELS.items() if k not in given}}
        data["models"] = given
        if default is not None:
            data["default_model"] = default
        return data

    @field_validator("model_name", "default_model")
    @classmethod
    def _a_model_name(cls, value: str | None) -> str | None:
        if value is not None:
            _check_name(value)
        return value

    @field_validator("shield", mode="before")
    @classmethod
    def _known_shield_settings(cls, value: Any) -> Any:
        """pydantic ignores a dataclass's unknown keys: a misspelt one would be a silent default."""
        if isinstance(value, dict):
            known = [f.name for f in fields(ShieldConfig)]
            unknown = sorted(set(value) - set(known))
            if unknown:
                raise ValueError(
                    f"the supervisor has no setting {', '.join(map(repr, unknown))}; it has "
                    f"{', '.join(known)}"
                )
        return value

    @field_validator("models")
    @classmethod
    def _model_names(cls, value: dict[str, Path]) -> dict[str, Path]:
        for name in value:
            _check_name(name)
        return value

    @model_validator(mode="after")
    def _default_is_served(self) -> "Settings":
        if self.default_model not in self.models:
            raise ValueError(
                f"the default model {self.default_model!r} is not among the served ones "
                f"({', '.join(self.models) or 'none'})"
            )
        return self

    @field_validator("api_key", mode="before")
    @classmethod
    def _empty_key_is_none(cls, value: object) -> object:
        return None if value == "" else value

    @model_validator(mode="after")
    def _refuse_open_service(self) -> "Settings":
        """An open port on a network without a key would hand out the policy to anyone."""
        if (
            self.api_key is None
            and not self.allow_unauthenticated_remote
            and not _is_loopback(self.host)
        ):
            raise ValueError(
                f"host {self.host!r} is not a loopback address and no api_key is set: set "
                "FREEWAY_API_KEY, or FREEWAY_ALLOW_UNAUTHENTICATED_REMOTE=true to accept the risk"
            )
        return self


def _check_name(name: str) -> None:
    if not MODEL_NAME.fullmatch(name):
        raise ValueError(
            f"model name {name!r} must be 1 to 64 letters, digits and ._- (a URL segment)"
        )


def checkpoint_exists(checkpoint: Path) -> bool:
    """A checkpoint or its export (what the service loads) is there."""
    return checkpoint.is_file() or export_path(checkpoint).is_file()


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@lru_cache
def get_settings() -> Settings:
    """The settings from the environment, read once; tests build their own ``Settings``."""
    return Settings()
