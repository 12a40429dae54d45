"""Fixtures: a small random checkpoint, the policy it loads to, clients on apps that serve it."""

import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
import torch
import uvicorn
from fastapi import FastAPI
from fastapi.testclient import TestClient

from agent.contract import GridSpec
from agent.policy.checkpoint import save_checkpoint
from agent.policy.model import QNetwork
from agent.policy.policies import QPolicy
from service.app import create_app
from service.settings import Settings

SPEC = GridSpec()


@pytest.fixture(scope="session")
def model_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    torch.manual_seed(0)
    path = tmp_path_factory.mktemp("model") / "m.pt"
    save_checkpoint(path, QNetwork(), {"command": "test", "seed": 0})
    return path


@pytest.fixture(scope="session")
def policy(model_path: Path) -> QPolicy:
    return QPolicy.from_checkpoint(model_path)


def _random_grids(n: int, seed: int = 0) -> np.ndarray:
    """(n, 3, 175) grids over the whole value range, so that Q-values differ between grids."""
    rng = np.random.default_rng(seed)
    grids = rng.uniform(SPEC.off_road_value, SPEC.max_value, (n, *SPEC.shape))
    grids[rng.random(grids.shape) < 0.7] = SPEC.free_value
    return grids


@pytest.fixture(scope="session")
def random_grids() -> Callable[..., np.ndarray]:
    return _random_grids


@pytest.fixture
def make_client(model_path: Path) -> Iterator[Callable[..., TestClient]]:
    """``make_client(**settings)``: a started TestClient (lifespan run) on its own app."""
    clients: list[TestClient] = []

    def make(raise_server_exceptions: bool = True, **overrides: object) -> TestClient:
        app = create_app(Settings(model_path=model_path, **overrides))
        client = TestClient(app, raise_server_exceptions=raise_server_exceptions)
        clients.append(client.__enter__())
        return client

    yield make
    for client in clients:
        client.__exit__(None, None, None)


@pytest.fixture
def client(make_client: Callable[..., TestClient]) -> TestClient:
    return make_client()


@contextmanager
def serving(app: FastAPI) -> Iterator[str]:
    """uvicorn serving ``app`` on a free loopback port, in a thread; its base URL."""
    config = uvicorn.Config(app, host="127.0.0.1", port=0, log_level="warning")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started:
        assert thread.is_alive() and time.monotonic() < deadline, "uvicorn did not start"
        time.sleep(0.02)
    port = server.servers[0].sockets[0].getsockname()[1]
    try:
        yield f"127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(10)
