"""``--ray``'s choice of pool: none is the local pool, an address is a Ray cluster joined at once,
so that one which cannot be reached fails before any work, naming it."""

import time

import pytest

from agent.contract.errors import UsageError
from agent.evaluation.local_pool import LocalPool
from agent.evaluation.schedulers import scheduler


@pytest.mark.parametrize(("workers", "size"), [(0, 1), (1, 1), (3, 3)])
def test_without_an_address_the_local_pool_has_at_least_one_worker(workers, size):
    assert scheduler(None, workers) == LocalPool(size)


def test_an_address_that_cannot_be_reached_is_refused_at_once_naming_it():
    t0 = time.perf_counter()
    with pytest.raises(UsageError, match=r"--ray 127\.0\.0\.1:9: cannot reach a Ray cluster"):
        scheduler("127.0.0.1:9", 2)
    assert time.perf_counter() - t0 < 10  # not Ray's own minute of retries
