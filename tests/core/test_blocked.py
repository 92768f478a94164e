"""collide on large arrays: evaluated block by block, it keeps every bit, error and edge case."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from collision_core import collide, two_body
from collision_core._blocked import BLOCK, MIN_BLOCKED_SIZE, collide_blocked

N = 2 * MIN_BLOCKED_SIZE + 123  # several blocks and a short last one


def _cases(n: int, seed: int = 7) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    m1 = 10.0 ** rng.uniform(-6, 6, n)
    m2 = 10.0 ** rng.uniform(-6, 6, n)
    u1 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-3, 3, n)
    u2 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-3, 3, n)
    e = rng.uniform(0.0, 1.0, n)
    return [m1, m2, u1, u2, e]


def _unblocked(m1, m2, u1, u2, e):  # type: ignore[no-untyped-def]
    """The general array path on the whole arrays: what collide computed before blocking."""
    two_body._check_collide(m1, m2, u1, u2, e)
    prepared = two_body._prepare("array", m1, m2, u1, u2, e)
    return two_body._collide("array", *prepared)


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a.view(np.int64), b.view(np.int64)))


def test_large_arrays_take_the_blocked_path() -> None:
    calls = []
    m1, m2, u1, u2, e = _cases(N)
    result = collide_blocked(m1, m2, u1, u2, e, general=lambda *b: calls.append(b),  # type: ignore[arg-type, func-returns-value]
                             validate=lambda *inputs: calls.append("validate"))  # type: ignore[func-returns-value]
    assert result is not None
    assert calls == []  # no block needed the general path or the full checks


def test_large_arrays_give_the_bits_of_the_general_path() -> None:
    cases = _cases(N)
    got = collide(*cases)
    expected = _unblocked(*cases)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))


def test_walls_huge_and_subnormal_masses_inside_blocks_keep_their_bits() -> None:
    m1, m2, u1, u2, e = _cases(N)
    m2[5] = math.inf  # a floor in the first block
    m1[BLOCK + 17] = math.inf  # a wall on the left in the second
    m1[3 * BLOCK + 1] = m2[3 * BLOCK + 1] = 1.7976931348623157e308  # m1 + m2 overflows
    m1[N - 1] = 5e-324  # the lightest subnormal, in the short last block
    got = collide(m1, m2, u1, u2, e)
    expected = _unblocked(m1, m2, u1, u2, e)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))
    assert got[1][5] == u2[5] and got[0][BLOCK + 17] == u1[BLOCK + 17]  # walls keep their speed
    assert np.all(np.isfinite(got[0])) and np.all(np.isfinite(got[1]))


def test_a_number_for_e_and_two_dimensional_arrays_are_blocked_too() -> None:
    m1, m2, u1, u2, _ = (c.reshape(-1, 7) for c in _cases(7 * MIN_BLOCKED_SIZE))
    got = collide(m1, m2, u1, u2, 0.5)
    expected = _unblocked(m1, m2, u1, u2, np.float64(0.5))
    assert got[0].shape == m1.shape
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))


def test_strided_inputs_take_the_general_path_with_the_same_results() -> None:
    m1, m2, u1, u2, e = _cases(2 * N)
    strided = [c[::2] for c in (m1, m2, u1, u2, e)]
    assert collide_blocked(*strided, general=None, validate=None) is None  # type: ignore[arg-type]
    got = collide(*strided)
    expected = _unblocked(*[np.ascontiguousarray(c) for c in strided])
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))


@pytest.mark.parametrize(
    ("name", "index", "bad", "message"),
    [
        ("u1", N - 3, math.nan, "u1 must be"),
        ("u2", BLOCK + 2, math.inf, "u2 must be"),
        ("m1", 2 * BLOCK + 9, -1.0, "m1 must be"),
        ("m2", 40, math.nan, "m2 must be"),
        ("e", N - 1, 1.2, "e must be in [0, 1]"),
    ],
)
def test_a_bad_value_deep_in_a_large_array_is_named_with_its_own_index(
    name: str, index: int, bad: float, message: str
) -> None:
    cases = dict(zip(("m1", "m2", "u1", "u2", "e"), _cases(N), strict=True))
    cases[name][index] = bad
    with pytest.raises(ValueError) as blocked:
        collide(**cases)
    with pytest.raises(ValueError) as general:
        two_body._check_collide(**cases)
    assert message in str(blocked.value)
    assert f"at index {index}" in str(blocked.value)
    assert str(blocked.value) == str(general.value)


def test_velocities_that_overflow_are_the_honest_float_result_not_an_error() -> None:
    m1, m2, u1, u2, e = _cases(N)
    u1[BLOCK + 3] = u2[BLOCK + 3] = 1.7e308  # (1 + e) v_cm overflows to inf
    e[BLOCK + 3] = 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        got = collide(m1, m2, u1, u2, e)
        expected = _unblocked(m1, m2, u1, u2, e)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))
    assert math.isinf(got[0][BLOCK + 3]) or math.isnan(got[0][BLOCK + 3])


def test_a_block_size_below_one_is_refused() -> None:
    with pytest.raises(ValueError, match="block must be >= 1, got 0"):
        collide_blocked(*_cases(10), general=None, validate=None, block=0)  # type: ignore[arg-type]
