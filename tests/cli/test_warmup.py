"""``freeway warm-up`` (``make setup`` runs it) fills numba's cache with every function of ours
that numba caches, with the signatures the product calls them with: after it nothing compiles,
neither the service's start-up nor the simulating commands. A cold cache is said, not silent."""

import ast
import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from agent.cli.warmup import MODULES, STEPS
from agent.jitcache import cached_functions

REPO = Path(__file__).resolve().parents[2]
FREEWAY = Path(sys.executable).parent / "freeway"


def _is_cached_njit(decorator: ast.expr) -> bool:
    """``@numba.njit(cache=True, ...)`` or ``@njit(cache=True)``."""
    if not isinstance(decorator, ast.Call):
        return False
    f = decorator.func
    name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
    return name in ("njit", "jit") and any(
        k.arg == "cache" and isinstance(k.value, ast.Constant) and k.value.value is True
        for k in decorator.keywords
    )


def cached_in_source() -> dict[str, set[str]]:
    """module -> names of its ``numba.njit(cache=True)`` functions, read from the source."""
    found: dict[str, set[str]] = {}
    for top in ("agent", "service"):
        for path in sorted((REPO / top).rglob("*.py")):
            tree = ast.parse(path.read_text(), str(path))
            names = {
                node.name
                for node in ast.walk(tree)
                if isinstance(node, ast.FunctionDef)
                and any(map(_is_cached_njit, node.decorator_list))
            }
            if names:
                module = ".".join(path.relative_to(REPO).with_suffix("").parts)
                found[module] = names
    return found


def test_the_warm_up_knows_every_module_and_function_numba_caches():
    """A module with a new cached function must be in the warm-up's list; every function the
    source caches is one the cold check and the warm-up's own check see."""
    source = cached_in_source()
    assert source, "the scan found nothing: it is broken"
    assert set(source) == set(MODULES)
    for module, names in source.items():
        seen = {f.__name__ for f in cached_functions([importlib.import_module(module)])}
        assert seen == names, module


_SIGNATURES = """
import json
from agent.cli.warmup import MODULES, _modules
from agent.jitcache import cached_functions, cached_signatures
fns = cached_functions(_modules(MODULES))
print(json.dumps({f"{f.py_func.__module__}.{f.__name__}": cached_signatures(f) for f in fns}))
"""

_SERVICE = """
import logging
logging.basicConfig(level=logging.INFO)  # uvicorn's lifecycle logger, as uvicorn shows it
from fastapi.testclient import TestClient
from service.app import create_app
grid = [0.0] * 525
with TestClient(create_app()) as client:
    assert client.post("/v1/act?shield=true", json={"grid": grid}).status_code == 200
    assert client.post("/v1/act/batch", json={"grids": [grid, grid]}).status_code == 200
"""


def _run(cmd: list[str], env: dict[str, str]) -> subprocess.CompletedProcess:
    done = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    return done


def _empty_cache(tmp_path: Path) -> dict[str, str]:
    """numba's cache in an empty folder, as after ``make clean`` (or a fresh install)."""
    return {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}


@pytest.mark.slow
def test_after_the_warm_up_every_cached_function_has_code_and_nothing_compiles(tmp_path):
    env = _empty_cache(tmp_path)
    cold = _run([str(FREEWAY), "warm-up"], env)
    assert f"compiling {len(STEPS)} of {len(STEPS)} steps" in cold.stderr
    cache = Path(env["NUMBA_CACHE_DIR"])
    for module, names in cached_in_source().items():
        stem = module.rsplit(".", 1)[1]
        for name in names:
            assert list(cache.rglob(f"{stem}.{name}-*.nbi")), f"{module}.{name} is not cached"
    warm = _run([str(FREEWAY), "warm-up"], env)
    assert "holds all of it" in warm.stderr and "compiled in" not in warm.stderr
    before = json.loads(_run([sys.executable, "-c", _SIGNATURES], env).stdout)
    assert all(before.values()), before
    # The product's real paths, with the argument types their callers pass: no new signature.
    real = (
        ["evaluate", "--policy", "rl-shield", "--episodes", "2", "--entry-interval", "1"],
        ["evaluate", "--policy", "dp", "--episodes", "1"],
        ["scenario", "--policy", "rl-shield", "--episodes", "1"],
    )
    for i, argv in enumerate(real):
        done = _run([str(FREEWAY), *argv, "--out", str(tmp_path / f"run{i}")], env)
        assert "compiling" not in done.stderr, argv
    assert "compiling" not in _run([sys.executable, "-c", _SERVICE], env).stderr
    after = json.loads(_run([sys.executable, "-c", _SIGNATURES], env).stdout)
    assert after == before  # nothing the warm-up missed was compiled (and cached) since


@pytest.mark.slow
def test_a_cold_cache_is_said_before_it_compiles(tmp_path):
    env = _empty_cache(tmp_path)
    service = _run([sys.executable, "-c", _SERVICE], env).stderr
    assert "compiling the JSON parser and the supervisor's search" in service
    assert "compiled in" in service
    # The service cached its two; a simulating command compiles (and names) the rest only.
    keep = [str(FREEWAY), "evaluate", "--policy", "keep", "--episodes", "1"]
    first = _run([*keep, "--out", str(tmp_path / "a")], env).stderr
    assert "compiling our simulator" in first and "`make clean`" in first
    assert "supervisor" not in first and "JSON" not in first
    assert "compiling" not in _run([*keep, "--out", str(tmp_path / "b")], env).stderr
