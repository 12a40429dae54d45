"""The Ray pool's own cases, on a Ray head this module starts in-process (two CPUs): how many
workers a cluster takes, what ``--ray`` accepts, and that closing gives the CPUs back."""

import time

import pytest
import ray

from agent.contract.errors import UsageError
from agent.evaluation.pool import drain
from agent.evaluation.ray_pool import RayPool, parse_ray_address


class Square:
    def serve(self, job: int) -> int:
        return job * job

    def close(self) -> None:
        pass


@pytest.mark.parametrize("text", ["auto", "10.0.0.5:6379", "head.local:1", "[::1]:65535"])
def test_an_address_is_auto_or_host_and_port(text):
    assert parse_ray_address(text) == text


@pytest.mark.parametrize("text", ["nowhere", "head:0", "head:65536", ":6379", "head:port"])
def test_anything_else_is_refused(text):
    with pytest.raises(ValueError, match="expected auto or HOST:PORT"):
        parse_ray_address(text)


def test_no_workers_asked_for_is_one_per_cpu_and_more_than_the_cpus_is_refused(ray_head):
    assert RayPool(ray_head).connect().workers == 2
    with pytest.raises(UsageError, match="--workers 3: the Ray cluster at .* has 2 CPUs"):
        RayPool(ray_head, 3).connect()


def test_closing_gives_the_cpus_back_and_leaves_a_cluster_it_did_not_join(ray_head):
    pool = RayPool(ray_head, 2).connect()
    workers = pool.start(Square, (), 2)
    outcomes = []
    drain(workers, [1, 2, 3], outcomes.append)
    assert sorted(o.result for o in outcomes) == [1, 4, 9]
    workers.close()
    pool.close()
    assert ray.is_initialized()  # this test's own connection, which the pool did not make
    deadline = time.monotonic() + 30
    while ray.available_resources().get("CPU", 0) < 2 and time.monotonic() < deadline:
        time.sleep(0.1)
    assert ray.available_resources().get("CPU", 0) == 2
