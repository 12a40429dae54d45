"""schemathesis against the app's own OpenAPI: whatever it sends, no answer is a 5xx.

A bug of ours is a 500 (``service.errors``), so this check can fail; the last test shows it does.
"""

from pathlib import Path

import pytest
import schemathesis
import torch
from hypothesis import HealthCheck, settings
from schemathesis.checks import not_a_server_error

from agent.policy.model import QNetwork
from agent.policy.policies import QPolicy
from service.app import create_app
from service.settings import Settings

# Built at collection: schemathesis parametrizes from a schema object, and its fixture-based
# loader does not work with this pytest. The policy is handed over, so no file is read.
torch.manual_seed(0)
APP = create_app(
    Settings(model_path=Path("unused.pt")), policy=QPolicy(QNetwork(), {"checksum": "fuzz"})
)
schema = schemathesis.openapi.from_asgi("/openapi.json", APP)


@schema.parametrize()
@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
def test_no_input_gets_a_5xx(case: schemathesis.Case) -> None:
    case.call_and_validate(checks=[not_a_server_error])


class BrokenPolicy(QPolicy):
    def decide(self, grids):  # type: ignore[no-untyped-def]
        raise RuntimeError("a bug of ours")


def test_a_bug_fails_the_check() -> None:
    """The check above is not vacuous: over an app with a bug, a valid request fails it."""
    broken = create_app(
        Settings(model_path=Path("unused.pt")), policy=BrokenPolicy(QNetwork(), {"checksum": "b"})
    )
    operation = schemathesis.openapi.from_asgi("/openapi.json", broken)["/v1/act"]["POST"]
    case = operation.Case(body={"grid": [0.0] * 525}, media_type="application/json")
    with pytest.raises(BaseExceptionGroup, match="found 1 distinct failure") as failed:
        case.call_and_validate(checks=[not_a_server_error])
    assert "Server error" in str(failed.value.exceptions[0])
