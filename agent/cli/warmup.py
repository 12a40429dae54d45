"""``freeway warm-up``: compile every function of ours that numba caches, into its cache.

numba compiles a function for each signature it is called with, the first time, and with
``cache=True`` writes the code to disk (``__pycache__`` beside the source, or
``NUMBA_CACHE_DIR``), where the next process loads it in a fraction of a second. Cold, the
service's start-up and the first episodes of a table would compile for tens of seconds on a
busy core. ``make setup`` runs this once after installing (and again after ``make clean``,
which deletes the cached code); a simulating command that finds the cache cold runs it first
and says so (:func:`ensure_warm`).

Each step calls its entry points through the code the product runs, so with the argument types
the real callers pass (numba caches per signature): the functions they call are compiled, and
cached, with them. ``tests/cli/test_warmup.py`` checks that after :func:`warm_up` every
``numba.njit(cache=True)`` function of ``agent/`` and ``service/`` has cached code, and that
the real paths then compile nothing more.
"""

import argparse
import importlib
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType

from agent.cli.common import add_command

#: Every module of ours that defines a ``numba.njit(cache=True)`` function.
MODULES = (
    "agent.contract.grid",
    "agent.contract.collision",
    "agent.contract.blame",
    "agent.sim.freeway",
    "agent.sim.dp",
    "agent.policy.search",
    "service.fastjson",
)


def _simulator() -> None:
    """Our simulator's step: the grid builder and the collision test with RSS's blame."""
    import numpy as np

    from agent.contract import Action
    from agent.sim.dp import Traffic, clear_actions, solve
    from agent.sim.env import FreewayVectorEnv

    env = FreewayVectorEnv(num_envs=2, stream="evaluate")
    _, info = env.reset(seed=0)
    env.step(np.full(2, int(Action.KEEP)))
    # The DP, as DPPolicy solves each episode's scenario (one of 60 s: about a second), and its
    # lattice searched for a clear path, as the supervisor plans the lane ahead with it.
    solve(info["scenario"][0], env.traffic, env.cfg)
    clear_actions(Traffic.sensed(env.scene(), 0, 0.1), 1, 15.0, 3, 2, env.cfg)


def _blame() -> None:
    """RSS's gap as SUMO's bridge classifies a collision with it (Python floats)."""
    from agent.contract.blame import rss_gap

    rss_gap(20.0, 18.0, True)
    rss_gap(18.0, 20.0, False)


def _grid() -> None:
    """One scene, as SUMO's bridge builds it (our simulator builds many at once, above)."""
    from agent.contract.grid import VehicleView, build_grid

    build_grid(1, 0.0, 20.0, [VehicleView(1, 30.0, 5.0, 18.0)])


def _shield() -> None:
    from agent.policy.shield import warm_up

    warm_up()


def _json() -> None:
    from service.fastjson import warm_up

    warm_up()


@dataclass(frozen=True)
class Step:
    what: str
    run: Callable[[], None]
    #: the modules whose cached functions it compiles (for the cold check)
    modules: tuple[str, ...]
    #: about how long it compiles, cold, on one of 2 busy cores
    cold_s: int


STEPS = (
    Step(
        "our simulator, its grid builder, collision test and DP",
        _simulator,
        ("agent.contract.grid", "agent.contract.collision", "agent.sim.freeway", "agent.sim.dp"),
        15,
    ),
    Step("RSS's blame", _blame, ("agent.contract.blame",), 1),
    Step("the grid of one scene", _grid, ("agent.contract.grid",), 1),
    Step("the supervisor's search", _shield, ("agent.policy.search",), 20),
    Step("the service's JSON parser", _json, ("service.fastjson",), 10),
)


def _modules(names: tuple[str, ...]) -> list[ModuleType]:
    return [importlib.import_module(n) for n in names]


def cold_steps(steps: tuple[Step, ...] = STEPS) -> list[Step]:
    """The steps that would compile: some function of theirs has no cached code."""
    from agent.jitcache import cached_functions, cold  # numba

    return [s for s in steps if cold(cached_functions(_modules(s.modules)))]


def warm_up(
    steps: tuple[Step, ...] = STEPS, say: Callable[[str], None] = lambda _: None
) -> dict[str, float]:
    """Run ``steps``; seconds each took (compiling, or loading from the cache)."""
    took = {}
    for step in steps:
        t0 = time.perf_counter()
        step.run()
        took[step.what] = time.perf_counter() - t0
        say(f"  {step.what}: {took[step.what]:.1f} s")
    return took


def ensure_warm(say: Callable[[str], None]) -> None:
    """Compile what numba's cache lacks, saying so first (nothing if it is warm)."""
    steps = tuple(cold_steps())
    if not steps:
        return
    about = sum(s.cold_s for s in steps)
    say(
        f"compiling {', '.join(s.what for s in steps)} into numba's cache (its first run after "
        f"an install, `make clean` or an edit of what it compiles), ~{about} s on 2 busy "
        "cores; `freeway warm-up` does it ahead"
    )
    warm_up(steps, say)


def compile_cold() -> None:
    """:func:`ensure_warm`, saying so on stderr: a command calls it once its options are
    checked, so that a refused command compiles nothing."""
    ensure_warm(lambda line: print(line, file=sys.stderr, flush=True))


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(
        sub,
        "warm-up",
        description=(
            "Compiles every function numba caches (our simulator, the DP, the supervisor's "
            "search, the service's JSON parser) into numba's cache, so that `freeway serve` and "
            "the first episodes of a command start without compiling. `make setup` runs it; "
            "`make clean` deletes the cache."
        ),
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    steps = tuple(cold_steps())
    names = {s.what for s in steps}
    if steps:
        about = sum(s.cold_s for s in steps)
        say = f"compiling {len(steps)} of {len(STEPS)} steps into numba's cache (~{about} s on 2"
        print(f"{say} busy cores), loading the rest", file=sys.stderr)
    else:
        print("numba's cache holds all of it: loading", file=sys.stderr)
    for step, took in warm_up().items():
        done = "compiled" if step in names else "loaded"
        print(f"  {step}: {done} in {took:.1f} s", file=sys.stderr)
    from agent.jitcache import cached_functions, cold

    left = cold(cached_functions(_modules(MODULES)))
    if left:  # nothing the product calls should be left: tests/cli/test_warmup.py
        print(f"not in the cache after the warm-up: {', '.join(left)}", file=sys.stderr)
        return 1
    return 0
