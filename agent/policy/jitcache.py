"""Numba's on-disk cache of our compiled functions: which of them a new process would load, and
which it would compile first (seconds each on a busy core).

``make setup`` fills the cache (``freeway warm-up``, :mod:`agent.cli.warmup`); ``make clean``
empties it. A process that finds it cold says so before it compiles (the service's start-up,
the simulating commands), so that a long first start is never silent.
"""

from collections.abc import Iterable
from types import ModuleType

from numba.core.caching import NullCache
from numba.core.dispatcher import Dispatcher


def cached_functions(modules: Iterable[ModuleType]) -> list[Dispatcher]:
    """The functions compiled with ``numba.njit(cache=True)`` that ``modules`` define."""
    found = []
    for module in modules:
        for obj in vars(module).values():
            if (
                isinstance(obj, Dispatcher)
                and obj.py_func.__module__ == module.__name__
                and not isinstance(obj._cache, NullCache)
            ):
                found.append(obj)
    return found


def is_cached(function: Dispatcher) -> bool:
    """Whether numba's cache holds code of ``function`` that this process would load: its
    index is of this numba and this source, and has an entry for this machine's CPU and this
    bytecode (for some signature; which ones the callers use is the warm-up's to cover)."""
    try:
        cache = function._cache
        index = cache._cache_file._load_index()  # {} if absent, stale or of another numba
        codegen = function.targetctx.codegen()
        return any(key == cache._index_key(key[0], codegen) for key in index)
    except Exception:  # noqa: BLE001 (numba's internals moved: say cold, never fail a start)
        return False


def cold(functions: Iterable[Dispatcher]) -> list[str]:
    """The qualified names of those of ``functions`` that a new process would compile."""
    return [f"{f.py_func.__module__}.{f.__name__}" for f in functions if not is_cached(f)]


def cached_signatures(function: Dispatcher) -> list[str]:
    """The signatures numba's cache holds code of ``function`` for (any CPU), sorted."""
    return sorted(str(key[0]) for key in function._cache._cache_file._load_index())
