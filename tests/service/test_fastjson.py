"""The one-pass JSON parser: whatever it accepts, the general path accepts with the same float32
bits; everything else it leaves to the general path (``None``), which names the problem."""

import json

import numpy as np
import orjson
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from agent.contract import GridSpec
from service import grids as general
from service.fastjson import read_grids

SPEC = GridSpec()
LIMIT = 16


def _general(body: bytes, batch: bool) -> np.ndarray | general.InputError:
    """The path that defines what the service accepts (``service.grids`` without the fast path)."""
    numbers = general.only_numbers(body)
    try:
        if batch:
            value = general.field(general.parse_json(body), "grids")
            return general.grids_from_json(value, LIMIT, numbers=numbers)
        value = general.field(general.parse_json(body), "grid")
        return general.grid_from_json(value, numbers=numbers)[None]
    except general.InputError as exc:
        return exc


def _agrees(body: bytes, batch: bool = False) -> np.ndarray | None:
    fast = read_grids(body, batch, LIMIT)
    if fast is not None:
        expected = _general(body, batch)
        assert isinstance(expected, np.ndarray), f"fast path accepted what is refused: {expected}"
        assert fast.dtype == np.float32 and fast.shape == expected.shape
        assert np.array_equal(fast.view(np.uint32), expected.view(np.uint32))  # -0.0 included
    return fast


def _body(tokens: list[str], key: str = "grid") -> bytes:
    return f'{{"{key}": [{",".join(tokens)}]}}'.encode()


def test_common_bodies_take_the_fast_path(random_grids):
    grids = random_grids(8).astype(np.float32)
    bodies = [
        orjson.dumps({"grids": grids.astype(np.float64).tolist()}),  # float64 reprs
        orjson.dumps({"grids": grids}, option=orjson.OPT_SERIALIZE_NUMPY),  # float32 reprs
        json.dumps({"grids": grids.reshape(8, -1).tolist()}, indent=2).encode(),  # flat, spaced
    ]
    for body in bodies:
        assert _agrees(body, batch=True) is not None
    mixed = {"grids": [grids[0].tolist(), grids[1].reshape(-1).tolist()]}
    assert _agrees(orjson.dumps(mixed), batch=True).shape == (2, SPEC.size)
    assert _agrees(orjson.dumps({"grid": grids[0].tolist()})).shape == (1, SPEC.size)


@pytest.mark.parametrize(
    "token",
    [
        "01",
        "1.",
        ".5",
        "+1",
        "-",
        "1e",
        "1e+",
        "--1",
        "0x10",
        "NaN",
        "Infinity",
        "1e400",
        "1_0",
        '"1"',
        "true",
        "null",
        "[1]",
        "",
        "1 2",
        "61",
        "-1.5",
        "60.000001",
        "1" * 25,
    ],
)
def test_anything_unusual_is_left_to_the_general_path(token):
    tokens = ["0"] * SPEC.size
    tokens[7] = token
    assert read_grids(_body(tokens), batch=False) is None


@pytest.mark.parametrize(
    "body",
    [
        b"",
        b"[]",
        b'{"grids": []}',
        b'{"grids": [[0]]}',
        b'{"grid": [0]}',
        b'{"grids": %s}' % json.dumps([[0] * SPEC.size] * (LIMIT + 1)).encode(),
        b'{"grids": [%s], "x": 1}' % json.dumps([0] * SPEC.size).encode(),
        b'{"grids": [%s],}' % json.dumps([0] * SPEC.size).encode(),
        b'{"grids": [%s]' % json.dumps([0] * SPEC.size).encode(),
        b'{"grids": [%s]} x' % json.dumps([0] * SPEC.size).encode(),
        b'{"grids": [%s]}' % json.dumps([[0] * SPEC.tiles] * 4).encode(),
        b'{"grids": [%s]}' % json.dumps([[0] * (SPEC.tiles + 1)] * 3).encode(),
    ],
)
def test_wrong_structure_is_left_to_the_general_path(body):
    assert read_grids(body, batch=True, limit=LIMIT) is None


def test_integers_and_zeros_are_what_the_general_path_makes():
    tokens = ["0"] * SPEC.size
    tokens[:6] = ["-0", "-0.0", "0e5", "-0e-3", "60", "-1"]
    fast = _agrees(_body(tokens))
    assert fast[0, :6].tolist() == [0.0, -0.0, 0.0, -0.0, 60.0, -1.0]
    assert [np.signbit(v) for v in fast[0, :4]] == [False, True, False, True]


_values = st.floats(SPEC.off_road_value, SPEC.max_value) | st.sampled_from(
    [SPEC.max_value, np.nextafter(SPEC.max_value, 99), np.nextafter(-1.0, -2), 1e-30, 59.99999999]
)
_spellings = st.sampled_from(["repr", "f32", "e", "f", "int"])


@given(st.lists(st.tuples(_values, _spellings, st.integers(0, 22)), min_size=1, max_size=40))
@settings(max_examples=300, deadline=None)
def test_any_spelling_of_any_value_agrees_with_the_general_path(cells):
    tokens = ["0"] * SPEC.size
    for i, (value, spelling, digits) in enumerate(cells):
        tokens[i * 13 % SPEC.size] = {
            "repr": repr(value),
            "f32": repr(float(np.float32(value))),
            "e": f"{value:.{digits}e}",
            "f": f"{value:.{digits}f}",
            "int": str(int(value)),
        }[spelling]
    fast = _agrees(_body(tokens))
    usual = [
        s in ("f32", "int") and -1 <= v <= 60 and (v == 0 or abs(v) > 1e-4) for v, s, _ in cells
    ]
    if all(usual):
        assert fast is not None
