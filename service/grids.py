"""Turning request bodies into checked float32 grids, fast, with messages that name the problem.

The fast path parses the usual body (one key, plain numbers) in one pass (``service.fastjson``);
any other body takes the general path, one ``orjson.loads`` and one ``np.array``, which defines
what is accepted. The precise diagnosis (which grid, which tile, what is wrong) runs only once a
body has already failed a cheap check.
"""

import json
import math
from typing import Any

import numpy as np
import orjson

from agent.contract.wire import BYTES_PER_GRID, HIGH, LOW, ROWS, SIZE, TILES

GRID_SHAPES = ((ROWS, TILES), (SIZE,))
EXPECTED = f"{ROWS} x {TILES} or {SIZE} numbers"


class InputError(ValueError):
    """A request the client must fix; ``status_code`` is the 4xx to answer with."""

    def __init__(self, message: str, status_code: int = 422, headers: dict[str, str] | None = None):
        super().__init__(message)
        self.message, self.status_code, self.headers = message, status_code, headers


def parse_json(body: bytes) -> Any:
    """Decode a JSON body; NaN and Infinity (Python's json writes them) get reported by tile."""
    if not body:
        raise InputError("body is empty; expected a JSON object", 400)
    try:
        return orjson.loads(body)
    except orjson.JSONDecodeError as exc:
        try:  # the stdlib accepts NaN, Infinity and 1e999: the range check then says which tile
            return json.loads(body)
        except (ValueError, RecursionError):
            raise InputError(f"body is not valid JSON: {exc}", 400) from None


def field(document: Any, key: str) -> Any:
    if not isinstance(document, dict):
        raise InputError(f"body must be a JSON object with key {key!r}, got {_kind(document)}")
    if key not in document:
        raise InputError(f"body has no key {key!r}; it has {_keys(document)}")
    if len(document) > 1:
        others = _keys({k: None for k in document if k != key})
        raise InputError(f"body has keys besides {key!r}: {others}; send {key!r} alone")
    return document[key]


def _keys(document: dict) -> str:
    """A body's keys as a client wrote them: JSON strings, at most five."""
    shown = ", ".join(orjson.dumps(k[:40]).decode() for k in list(document)[:5])
    return (shown + (", ..." if len(document) > 5 else "")) or "none"


def only_numbers(body: bytes) -> bool:
    """True when a one-key JSON body cannot hold a string, boolean or null anywhere.

    Then numpy may convert with a fixed dtype, skipping its type inference (which is also what
    tells a number from ``"1.5"``, ``true`` or ``null``): ``true`` and ``null`` hold a "u",
    ``false`` an "a", and the key ("grid" or "grids") neither. Each test is one memchr pass.
    """
    return body.count(b'"') == 2 and b"u" not in body and b"a" not in body


def grid_from_body(body: bytes) -> np.ndarray:
    """``{"grid": ...}`` as float32 (525,): the one-pass parser, else the general path."""
    from service.fastjson import read_grids  # numba's: loaded at start-up, not at import

    fast = read_grids(body, batch=False)
    if fast is not None:
        return fast[0]
    return grid_from_json(field(parse_json(body), "grid"), numbers=only_numbers(body))


def grids_from_body(body: bytes, limit: int) -> np.ndarray:
    """``{"grids": [...]}`` as float32 (N, 525): the one-pass parser, else the general path."""
    from service.fastjson import read_grids

    fast = read_grids(body, batch=True, limit=limit)
    if fast is not None:
        return fast
    return grids_from_json(field(parse_json(body), "grids"), limit, numbers=only_numbers(body))


def grid_from_json(value: Any, name: str = "grid", *, numbers: bool = False) -> np.ndarray:
    """One grid (3 x 175 or 525 numbers) as float32 (525,); see ``only_numbers``."""
    array = _numeric_array(value, name, GRID_SHAPES, numbers, diagnose=True)
    check_range(array, name)
    return array.reshape(SIZE).astype(np.float32)


def grids_from_json(
    value: Any, limit: int, name: str = "grids", *, numbers: bool = False
) -> np.ndarray:
    """A batch of grids as float32 (N, 525); the grids may mix the two shapes."""
    if not isinstance(value, list):
        raise InputError(f"{name} must be an array of grids, got {_kind(value)}")
    check_count(len(value), limit)
    try:
        shapes = ((len(value), ROWS, TILES), (len(value), SIZE))
        array = _numeric_array(value, name, shapes, numbers, diagnose=False)
    except InputError:  # mixed shapes, or a bad grid: each grid on its own says which
        return np.stack([grid_from_json(g, f"{name}[{i}]") for i, g in enumerate(value)])
    check_range(array, name)
    return array.reshape(len(value), SIZE).astype(np.float32)


def grids_from_octets(body: bytes, limit: int) -> np.ndarray:
    """N x 525 little-endian float32 values, grid after grid, as (N, 525)."""
    if len(body) % BYTES_PER_GRID:
        raise InputError(
            f"binary body has {len(body)} bytes, not a multiple of {BYTES_PER_GRID} "
            f"({SIZE} little-endian float32 per grid)"
        )
    check_count(len(body) // BYTES_PER_GRID, limit)
    array = np.frombuffer(body, dtype="<f4").reshape(-1, SIZE)
    check_range(array, "grids")
    return array.astype(np.float32, copy=False)


def check_count(count: int, limit: int) -> None:
    if count == 0:
        raise InputError(f"the batch is empty; send 1 to {limit} grids")
    if count > limit:
        raise InputError(f"the batch has {count} grids; the limit is {limit}", 413)


def check_range(array: np.ndarray, name: str) -> None:
    """Every value finite and within the contract's [off_road_value, max_value]."""
    low, high = array.min(), array.max()  # NaN propagates, so both tests fail on it
    if low >= LOW and high <= HIGH:
        return
    bad = ~((array >= LOW) & (array <= HIGH))
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    value = float(array[index])
    where = name + "".join(f"[{i}]" for i in index)
    problem = "is not finite" if not math.isfinite(value) else f"is outside [{LOW:g}, {HIGH:g}]"
    raise InputError(f"{where} = {value!r} {problem}")


def _numeric_array(
    value: Any, name: str, shapes: tuple[tuple[int, ...], ...], numbers: bool, diagnose: bool
) -> np.ndarray:
    if not isinstance(value, list):
        raise InputError(f"{name} must be an array of {EXPECTED}, got {_kind(value)}")
    try:
        array = np.array(value, dtype=np.float64 if numbers else None)
    except (ValueError, TypeError, OverflowError):
        array = None  # ragged or unconvertible: diagnosed below
    if array is None or array.dtype.kind not in "iuf" or array.shape not in shapes:
        if diagnose:
            _diagnose(value, name)
        raise InputError(f"{name} must be {EXPECTED}, got shape {_shape_of(array)}")
    if not numbers:
        found = first_bool(value)
        if found is not None:
            where, flag = found
            raise InputError(f"{name}{where} = {_show(flag)} is not a number (boolean)")
    return array


def _diagnose(value: list, name: str) -> None:
    """Raise the first structural or type problem of one grid."""
    if not isinstance(value, list):
        raise InputError(f"{name} must be an array of {EXPECTED}, got {_kind(value)}")
    if len(value) == ROWS and all(isinstance(row, list) for row in value):
        for r, row in enumerate(value):
            if len(row) != TILES:
                raise InputError(f"{name}[{r}] has {len(row)} numbers; each row needs {TILES}")
            _check_numbers(row, f"{name}[{r}]")
        return
    if len(value) != SIZE:
        raise InputError(f"{name} must be {EXPECTED}, got {len(value)} items")
    _check_numbers(value, name)


def _check_numbers(values: list, name: str) -> None:
    for i, v in enumerate(values):
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise InputError(f"{name}[{i}] = {_show(v)} is not a number ({_kind(v)})")
        if isinstance(v, int) and not LOW <= v <= HIGH:
            raise InputError(f"{name}[{i}] = {v} is outside [{LOW:g}, {HIGH:g}]")


def first_bool(value: list) -> tuple[str, bool] | None:
    """The first JSON boolean in nested lists, as its index path (``[1][9]``) and value, or None.

    numpy reads ``true`` as 1.0 beside numbers: the one wrong type it accepts silently, in a
    /v1 grid and in v2 data alike."""
    stack = [(value, "")]
    while stack:
        items, where = stack.pop()
        kinds = set(map(type, items))  # at C speed: most lists hold numbers only
        if bool in kinds:
            i = next(i for i, v in enumerate(items) if type(v) is bool)
            return f"{where}[{i}]", items[i]
        if list in kinds:
            nested = [(v, f"{where}[{i}]") for i, v in enumerate(items) if type(v) is list]
            stack.extend(reversed(nested))  # in reading order
    return None


def _shape_of(array: np.ndarray | None) -> str:
    return "ragged" if array is None else " x ".join(map(str, array.shape)) or "scalar"


def _kind(value: Any) -> str:
    kinds = {bool: "boolean", int: "number", float: "number", str: "string", list: "array"}
    return "null" if value is None else kinds.get(type(value), "object")


def _show(value: Any) -> str:
    text = orjson.dumps(value).decode() if value is None or isinstance(value, bool | str) else ""
    return (text or repr(value))[:40]
