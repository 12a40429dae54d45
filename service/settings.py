"""The service's typed settings: environment variables ``FREEWAY_*`` or keyword overrides."""

import ipaddress
from functools import lru_cache
from pathlib import Path

from pydantic import Field, SecretStr, field_validator, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from agent.policy.registry import DEFAULT_MODEL, DEFAULT_MODEL_NAME, MODEL_NAME

#: The shipped model of our simulator (``agent.policy.registry``): the service's default.
DEFAULT_MODEL_PATH = DEFAULT_MODEL


class Settings(BaseSettings):
    """Everything the service can be told; limits bound the work one request may cause."""

    model_config = SettingsConfigDict(env_prefix="FREEWAY_", frozen=True, extra="ignore")

    model_path: Path | None = Field(
        None,
        description="a checkpoint (.pt, or its .npz export) served besides the shipped models, "
        "under model_name and as the default; a shipped model's name picks that one as default",
    )
    model_name: str | None = Field(
        None,
        description="the name model_path is served under (default: its folder's name for "
        "model.pt, else its file's stem)",
    )
    default_model: str | None = Field(
        None,
        description=f"the model a request without ?model= gets (default: model_path's, else "
        f"{DEFAULT_MODEL_NAME})",
    )
    shipped_models: bool = Field(
        True, description="also serve the shipped models (freeway, sumo) under their names"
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

    @field_validator("model_name", "default_model")
    @classmethod
    def _a_model_name(cls, value: str | None) -> str | None:
        if value is not None and not MODEL_NAME.fullmatch(value):
            raise ValueError(
                f"model name {value!r} must be 1 to 64 letters, digits and ._- (a URL segment)"
            )
        return value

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
