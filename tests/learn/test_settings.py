"""Typed settings: values coerced by their declared type, ranges, nested tables, dotted keys."""

from dataclasses import dataclass
from typing import Literal

import pytest

from agent.learn.settings import (
    Range,
    SettingError,
    build,
    check_fields,
    coerce,
    merged,
    read_toml,
    setting,
)


@dataclass(frozen=True)
class Inner:
    rate: float = setting(0.5, "a share", Range(0, 1, high_open=True))

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Outer:
    name: Literal["a", "b"] = setting("a", "one of two")
    count: int = setting(1, "how many", Range(low=1))
    path: str | None = setting(None, "optional")
    pairs: tuple[tuple[float, float], ...] = setting(help="pairs", factory=tuple)
    inner: Inner = setting(help="a table", factory=Inner)

    def __post_init__(self) -> None:
        check_fields(self)


@pytest.mark.parametrize(
    "kind,value,expected",
    [
        (int, "3", 3),
        (int, 3, 3),
        (float, 2, 2.0),
        (float, "1e-4", 1e-4),
        (bool, True, True),
        (str | None, None, None),
        (tuple[tuple[float, float], ...], [[1, 0.5]], ((1.0, 0.5),)),
    ],
)
def test_coerce_accepts_what_its_type_allows(kind, value, expected):
    assert coerce(kind, value) == expected


@pytest.mark.parametrize(
    "kind,value,says",
    [
        (int, True, "expected an integer"),
        (int, 2.5, "expected an integer"),
        (float, "fast", "expected a number, got 'fast'"),
        (bool, 1, "expected true or false"),
        (Literal["a", "b"], "c", "'c' is not one of a, b"),
        (tuple[tuple[float, float], ...], [[1, 2, 3]], "expected 2 values"),
    ],
)
def test_coerce_refuses_what_its_type_does_not(kind, value, says):
    with pytest.raises(ValueError, match=says):
        coerce(kind, value)


@pytest.mark.parametrize(
    "check,value,says",
    [
        (Range(low=1), 0, "must be >= 1, got 0"),
        (Range(0, 1, low_open=True), 0.0, r"must be in \(0, 1\], got 0.0"),
        (Range(0, 1, high_open=True), 1.0, r"must be in \[0, 1\), got 1.0"),
        (Range(0, 1), float("nan"), "got nan"),
    ],
)
def test_a_range_names_its_bounds_and_the_value(check, value, says):
    with pytest.raises(ValueError, match=says):
        check(value)
    check(0.5 if check.high else 1)


def test_build_nests_tables_and_names_the_dotted_key():
    built = build(Outer, {"name": "b", "count": 2, "pairs": [[1, 0]], "inner": {"rate": 0.25}})
    assert built == Outer("b", 2, None, ((1.0, 0.0),), Inner(0.25))
    for values, key in (
        ({"inner": {"rate": 1.0}}, "inner.rate"),
        ({"inner": {"speed": 1}}, "inner.speed"),
        ({"count": 0}, "count"),
        ({"colour": "red"}, "colour"),
    ):
        with pytest.raises(SettingError) as exc:
            build(Outer, values)
        assert exc.value.key == key


def test_dotted_keys_go_over_a_nested_mapping_without_changing_it():
    base = {"count": 1, "inner": {"rate": 0.1}}
    assert merged(base, {"inner.rate": 0.2, "name": "b"}) == {
        "count": 1,
        "inner": {"rate": 0.2},
        "name": "b",
    }
    assert base == {"count": 1, "inner": {"rate": 0.1}}


def test_read_toml_names_a_file_that_is_missing_or_not_toml(tmp_path):
    with pytest.raises(ValueError, match="none.toml"):
        read_toml(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("count = ")
    with pytest.raises(ValueError, match="bad.toml: not TOML"):
        read_toml(bad)
