"""Numba's on-disk cache of our compiled functions: which of them a new process would load, and
which it would compile first (seconds each on a busy core).

``make setup`` fills the cache (``freeway warm-up``, :mod:`agent.cli.warmup`); ``make clean``
empties it. A process that finds it cold says so before it compiles (the service's start-up,
the simulating commands), so that a long first start is never silent. Code compiled before an
edit of a module it imports is cold too (:func:`tie_to_imports`), not loaded.
"""

import ast
import functools
import hashlib
import sys
from collections.abc import Iterable, Iterator
from pathlib import Path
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


_THIS_FILE = Path(__file__).resolve()
#: The top-level packages whose modules count as ours (what :func:`tie_to_imports` follows).
OURS = ("agent", "service")


def tie_to_imports(module_name: str) -> None:
    """Make the cached code of ``module_name``'s cached functions stale whenever the source of
    a module of ours that it imports changes: numba renews it only when their own file does.

    Numba compiles in what a cached function reads from other modules (a constant such as the
    emergency brake's steps, a compiled helper such as the collision test), so after an edit
    there it would go on loading the old code, silently. Each function's source stamp, which
    numba compares with the one in its cache before it loads anything, becomes (numba's stamp,
    a hash of :func:`imported_files`); a changed one makes the cache cold, said and compiled
    again as after ``make clean``. Called at the end of every module with a cached function
    (``tests/test_jitcache.py`` checks that each is)."""
    module = sys.modules[module_name]
    path = Path(module.__file__).resolve()
    root = path.parents[module_name.count(".")]
    digest = hashlib.sha256()
    for file in imported_files(path, module_name, (*OURS, module_name.partition(".")[0])):
        if file != _THIS_FILE:  # compiles nothing in
            digest.update(file.relative_to(root).as_posix().encode() + b"\0")
            digest.update(_file_digest(file, *_version(file)))
    for function in cached_functions([module]):
        index = function._cache._cache_file
        index._source_stamp = (index._source_stamp, digest.hexdigest())


def imported_files(path: Path, module_name: str, ours: tuple[str, ...] = OURS) -> list[Path]:
    """The source files of the modules of ``ours`` that the module ``module_name`` (at ``path``)
    imports, directly or not, imports inside functions too; read beside it on disk, never
    imported. ``from agent.contract import Action`` counts ``agent/contract/__init__.py``."""
    root = path.parents[module_name.count(".")]  # the folder that holds the top package
    seen: set[Path] = {path}
    todo = [(path, module_name)]
    while todo:
        file, name = todo.pop()
        for imported in module_imports(file, name):
            if imported.partition(".")[0] not in ours:
                continue
            stem = root.joinpath(*imported.split("."))
            for candidate in (stem.with_suffix(".py"), stem / "__init__.py"):
                if candidate.is_file() and candidate not in seen:
                    seen.add(candidate)
                    todo.append((candidate, imported))
    return sorted(seen - {path})


def module_imports(file: Path, name: str) -> frozenset[str]:
    """Every module name an import statement of ``file`` (the module ``name``) may refer to,
    anywhere in it (inside functions and ``if TYPE_CHECKING:`` too): ``from a.b import c`` may
    import ``a.b`` and ``a.b.c``. Read once a process for each version of the file."""
    return _imports(file, name, *_version(file))


def _version(file: Path) -> tuple[int, int]:
    """A file's modification time and size: the key of what is read from it once."""
    stat = file.stat()
    return stat.st_mtime_ns, stat.st_size


@functools.cache
def _file_digest(file: Path, mtime_ns: int, size: int) -> bytes:
    """A source file's sha256, once a process for each version of it (every tied module hashes
    the contract's files)."""
    return hashlib.sha256(file.read_bytes()).digest()


@functools.cache
def _imports(file: Path, name: str, mtime_ns: int, size: int) -> frozenset[str]:
    """:func:`module_imports`, for one version of the file."""
    package = name if file.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in _statements(ast.parse(file.read_bytes(), str(file)).body):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: from this package, up level - 1
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, base] if base else parts)
            found.add(base)
            found.update(f"{base}.{alias.name}" for alias in node.names)
    return frozenset(found)


def _statements(nodes: list[ast.stmt]) -> Iterator[ast.stmt]:
    """Every statement of ``nodes`` and of the blocks they hold (an import is a statement:
    expressions need no walk)."""
    for node in nodes:
        yield node
        for block in ("body", "orelse", "finalbody", "handlers", "cases"):
            yield from _statements(getattr(node, block, None) or [])
