"""Numba renews a function's cached code when its own file changes, not when a module it
imports does, though it compiles in what it reads there. ``agent.jitcache.tie_to_imports``
makes such code cold instead: checked here on the real numba cache, beside a function that is
not tied and goes on returning the old constant."""

import os
import subprocess
import sys
from pathlib import Path

from agent.cli.warmup import MODULES
from agent.jitcache import cached_functions, imported_files

REPO = Path(__file__).resolve().parents[1]


def test_every_module_with_cached_functions_ties_them_to_what_it_imports():
    import importlib

    for name in MODULES:
        module = importlib.import_module(name)
        for function in cached_functions([module]):
            stamp = function._cache._cache_file._source_stamp
            assert isinstance(stamp, tuple) and len(stamp[1]) == 64, f"{name}.{function.__name__}"


def test_the_imported_files_follow_imports_of_ours_to_the_end_and_nothing_else():
    from agent.contract import collision
    from agent.policy import search

    def names(module):
        found = imported_files(Path(module.__file__), module.__name__)
        return {p.relative_to(REPO).as_posix() for p in found}

    # search reads the brakes (actions), RSS (blame), the collision test and feasibility
    assert {
        "agent/contract/actions.py",
        "agent/contract/blame.py",
        "agent/contract/collision.py",
        "agent/contract/feasible.py",
        "agent/contract/config.py",  # through feasible, not imported by search itself
    } <= names(search)
    assert "agent/policy/search.py" not in names(search)
    assert names(collision) == {"agent/jitcache.py"}  # numba alone besides


_PACKAGE = {
    "pkgz/__init__.py": "",
    "pkgz/consts.py": "K = 1\n",
    "pkgz/tied.py": (
        "import numba\nfrom pkgz.consts import K\nfrom agent.jitcache import tie_to_imports\n\n"
        "@numba.njit(cache=True)\ndef value():\n    return K\n\ntie_to_imports(__name__)\n"
    ),
    "pkgz/untied.py": (
        "import numba\nfrom pkgz.consts import K\n\n"
        "@numba.njit(cache=True)\ndef value():\n    return K\n"
    ),
}

_RUN = """
from agent.jitcache import is_cached
from pkgz import tied, untied
print(is_cached(tied.value), is_cached(untied.value), tied.value(), untied.value())
"""


def test_an_edit_of_an_imported_constant_makes_the_tied_code_cold(tmp_path):
    for name, text in _PACKAGE.items():
        (tmp_path / name).parent.mkdir(exist_ok=True)
        (tmp_path / name).write_text(text)
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(tmp_path), str(REPO)]),
        "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
    }

    def run() -> list[str]:
        done = subprocess.run(
            [sys.executable, "-c", _RUN], env=env, capture_output=True, text=True, timeout=300
        )
        assert done.returncode == 0, done.stderr[-2000:]
        return done.stdout.split()

    assert run() == ["False", "False", "1", "1"]  # cold, compiled and cached
    assert run() == ["True", "True", "1", "1"]  # loaded
    (tmp_path / "pkgz/consts.py").write_text("K = 22\n")
    # numba's own rule loads the untied code with the old constant; the tied one is cold
    assert run() == ["False", "True", "22", "1"]
    assert run() == ["True", "True", "22", "1"]  # and cached again
