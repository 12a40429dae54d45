"""schemathesis against the app's own OpenAPI: whatever it sends, no answer is a 5xx."""

from pathlib import Path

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
