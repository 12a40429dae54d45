"""The fast path for the common JSON body: one key and grids of plain numbers, parsed in one pass.

Rather than ``orjson.loads`` (a Python float per tile) and ``np.array``, :func:`read_grids`
parses the bytes straight into float32, accepting only bodies that the general path
(``service.grids``) accepts too, with the very same float32 values. Anything else (another key,
NaN, a long significand, a value out of range, a wrong shape, a syntax error) returns ``None``:
the general path then parses the body and names the problem. Compiled by numba (cached on disk;
:func:`warm_up` at start-up). What it accepts and why its numbers are exact: docs/service.md.
"""

import numba
import numpy as np

from agent.contract.wire import HIGH, LOW, ROWS, SIZE, TILES
from agent.jitcache import tie_to_imports

_POW10 = np.array([10.0**k for k in range(23)])  # exact in float64 up to 10**22
_EXACT = 2**53
_MARGIN = 1e-15  # > 3.4e-16, the largest relative error of two roundings plus float()'s own
_MAX_DIGITS = 18  # significands below 10**18 fit an int64
_BAD = -1  # not for the fast path


@numba.njit(cache=True, nogil=True)
def _ws(buf, i):
    n = len(buf)
    while i < n:
        c = buf[i]
        if c != 32 and c != 10 and c != 13 and c != 9:
            break
        i += 1
    return i


@numba.njit(cache=True, nogil=True)
def _numbers(buf, i, count, out, k, pow10):
    """``count`` comma-separated numbers into ``out[k:]``, then ``]``: the index after it, or
    _BAD. One function, no calls: numba's calls between functions would cost per number."""
    n = len(buf)
    for j in range(count):
        while i < n and (buf[i] == 32 or buf[i] == 10 or buf[i] == 13 or buf[i] == 9):
            i += 1
        # -- one JSON number: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
        negative = False
        if i < n and buf[i] == 45:  # -
            negative = True
            i += 1
        if i >= n or buf[i] < 48 or buf[i] > 57:
            return _BAD
        significand, digits, scale = 0, 0, 0
        if buf[i] == 48:  # a leading 0 stands alone
            i += 1
            if i < n and 48 <= buf[i] <= 57:
                return _BAD
        else:
            while i < n and 48 <= buf[i] <= 57:
                digits += 1
                if digits <= _MAX_DIGITS:  # more: rejected below, never wrapped
                    significand = significand * 10 + (buf[i] - 48)
                i += 1
        integer = True
        if i < n and buf[i] == 46:  # .
            integer = False
            i += 1
            if i >= n or buf[i] < 48 or buf[i] > 57:
                return _BAD
            while i < n and 48 <= buf[i] <= 57:
                if significand or buf[i] != 48:  # the zeros of 0.00x are not significant
                    digits += 1
                if digits <= _MAX_DIGITS:
                    significand = significand * 10 + (buf[i] - 48)
                    scale -= 1
                i += 1
        if i < n and (buf[i] == 101 or buf[i] == 69):  # e E
            integer = False
            i += 1
            exp_negative = False
            if i < n and (buf[i] == 43 or buf[i] == 45):  # + -
                exp_negative = buf[i] == 45
                i += 1
            if i >= n or buf[i] < 48 or buf[i] > 57:
                return _BAD
            exponent = 0
            while i < n and 48 <= buf[i] <= 57:
                if exponent < 10000:
                    exponent = exponent * 10 + (buf[i] - 48)
                i += 1
            scale += -exponent if exp_negative else exponent
        if digits > _MAX_DIGITS:  # leave it to float()
            return _BAD
        if significand == 0:
            out[k + j] = -0.0 if (negative and not integer) else 0.0
        else:
            if scale < -22 or scale > 22:
                return _BAD
            w = float(significand)
            value = w * pow10[scale] if scale >= 0 else w / pow10[-scale]
            if negative:
                value = -value
            low, high = value, value  # below 2**53: one correctly rounded operation, exact
            if significand > _EXACT:
                low, high = value - abs(value) * _MARGIN, value + abs(value) * _MARGIN
            if low < LOW or high > HIGH or np.float32(low) != np.float32(high):
                return _BAD
            out[k + j] = np.float32(value)
        # -- its separator
        while i < n and (buf[i] == 32 or buf[i] == 10 or buf[i] == 13 or buf[i] == 9):
            i += 1
        if i >= n:
            return _BAD
        if j < count - 1:
            if buf[i] != 44:  # ,
                return _BAD
            i += 1
    if buf[i] != 93:  # ]
        return _BAD
    return i + 1


@numba.njit(cache=True, nogil=True)
def _grid(buf, i, out, k, pow10):
    """One grid ``[[175], [175], [175]]`` or ``[525]`` after its ``[``."""
    i = _ws(buf, i)
    if i >= len(buf):
        return _BAD
    if buf[i] != 91:  # [ : flat
        return _numbers(buf, i, SIZE, out, k, pow10)
    for r in range(ROWS):
        i = _ws(buf, i)
        if i >= len(buf) or buf[i] != 91:
            return _BAD
        i = _numbers(buf, i + 1, TILES, out, k + r * TILES, pow10)
        if i < 0:
            return _BAD
        i = _ws(buf, i)
        if i >= len(buf):
            return _BAD
        if buf[i] != (44 if r < ROWS - 1 else 93):  # , between rows, ] after the last
            return _BAD
        i += 1
    return i


@numba.njit(cache=True, nogil=True)
def _document(buf, key, batch, limit, out, pow10):
    """Grids read into ``out``: their count, or _BAD."""
    n = len(buf)
    i = _ws(buf, 0)
    if i >= n or buf[i] != 123:  # {
        return _BAD
    i = _ws(buf, i + 1)
    if i + len(key) > n:
        return _BAD
    for j in range(len(key)):
        if buf[i + j] != key[j]:
            return _BAD
    i = _ws(buf, i + len(key))
    if i >= n or buf[i] != 58:  # :
        return _BAD
    i = _ws(buf, i + 1)
    if i >= n or buf[i] != 91:  # [
        return _BAD
    i += 1
    grids = 0
    if not batch:
        i = _grid(buf, i, out, 0, pow10)
        grids = 1
    else:
        while True:
            i = _ws(buf, i)
            if grids >= limit or i >= n or buf[i] != 91 or (grids + 1) * SIZE > len(out):
                return _BAD
            i = _grid(buf, i + 1, out, grids * SIZE, pow10)
            if i < 0:
                return _BAD
            grids += 1
            i = _ws(buf, i)
            if i >= n:
                return _BAD
            if buf[i] == 93:  # ]
                i += 1
                break
            if buf[i] != 44:
                return _BAD
            i += 1
    if i < 0:
        return _BAD
    i = _ws(buf, i)
    if i >= n or buf[i] != 125:  # }
        return _BAD
    return grids if _ws(buf, i + 1) == n else _BAD


_KEYS = {False: np.frombuffer(b'"grid"', np.uint8), True: np.frombuffer(b'"grids"', np.uint8)}


def read_grids(body: bytes, batch: bool, limit: int = 1) -> np.ndarray | None:
    """(N, 525) float32 from ``{"grids": [...]}`` (``batch``) or ``{"grid": ...}``, or ``None``.

    ``None`` means "not for the fast path", never "invalid": the caller parses it in full.
    """
    # bytes only: a writable buffer would be another numba signature, compiled on first use
    buf = np.frombuffer(body if type(body) is bytes else bytes(body), np.uint8)
    # A number takes at least 2 bytes with its separator: room for every grid the body can hold.
    capacity = min(limit, len(body) // (2 * SIZE) + 1) if batch else 1
    out = np.empty(capacity * SIZE, np.float32)
    count = _document(buf, _KEYS[batch], batch, limit, out, _POW10)
    if count <= 0:
        return None
    return out[: count * SIZE].reshape(count, SIZE)


def warm_up() -> None:
    """Compile (or load from numba's cache) before the first request."""
    read_grids(b'{"grid": [0]}', batch=False)


tie_to_imports(__name__)  # renew the cached code when what it imports changes
