"""The registry: every policy by name, what each one is, and the one factory."""

import pytest

from agent.contract.errors import UsageError
from agent.contract.policies import PolicyName
from agent.policy.policies import KeepPolicy, QPolicy
from agent.policy.registry import (
    FREEWAY_POLICIES,
    MODEL_POLICIES,
    POLICIES,
    SUMO_POLICIES,
    make_policy,
    policy_kind,
    policy_names,
)
from agent.policy.shield import ShieldedPolicy


def test_every_name_is_registered_once_and_the_choices_follow_from_the_kinds():
    assert set(POLICIES) == set(PolicyName)
    assert MODEL_POLICIES == ("rl", "rl-shield")
    assert FREEWAY_POLICIES == ("rl", "rl-shield", "dp", "mpc", "keep")
    assert SUMO_POLICIES == ("rl", "rl-shield", "sumo-default", "sumo-manual")
    assert policy_names("sumo", learned=False) == ("sumo-default", "sumo-manual")
    assert [n for n, k in POLICIES.items() if k.sumo_drives] == ["sumo-default", "sumo-manual"]


def test_each_name_builds_a_policy_of_that_name_and_kind():
    built = {name: make_policy(name) for name in ("rl", "rl-shield", "keep", "sumo-manual")}
    assert {n: p.name for n, p in built.items()} == {n: n for n in built}
    assert type(built["rl"]) is QPolicy and isinstance(built["rl-shield"], ShieldedPolicy)
    assert isinstance(built["keep"], KeepPolicy) and isinstance(built["sumo-manual"], KeepPolicy)


def test_an_unknown_name_or_a_bad_checkpoint_is_the_users_to_fix(tmp_path):
    with pytest.raises(UsageError, match=r"unknown policy 'nope'; choose from rl, rl-shield"):
        policy_kind("nope")
    bad = tmp_path / "model.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(UsageError):
        make_policy("rl", bad)
    assert make_policy("keep", bad).name == "keep"  # a policy without weights never reads them
