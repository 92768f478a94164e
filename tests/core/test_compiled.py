"""The collision law is written once, and every path gives the bits it gave before the move.

The oracle is the centre-of-mass form exactly as collide computed it before the law was
written once (``v_cm = w1 u1 + w2 u2``, ``v_i = (1 + e) v_cm - e u_i``, ``w_i = m_i/(m1 + m2)``,
masses above 2**1022 halved first, a wall keeping its velocity), as numpy operations on whole
arrays. Every path must return its bits: the scalar fast path, the full scalar path (ints,
numpy scalars), the general array path, the compiled path for large arrays, and the event
loops of simulate.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from collision_core import Body, _law, collide, simulate, two_body
from collision_core._compiled import MIN_COMPILED_SIZE, collide_compiled

N = 2 * MIN_COMPILED_SIZE + 123
HALVE_ABOVE = 2.0**1022


def before_the_move(m1, m2, u1, u2, e):  # type: ignore[no-untyped-def]
    """collide's operations as they were (commit b72a901), on float64 arrays."""
    m1, m2, u1, u2, e = (np.asarray(a, dtype=np.float64) for a in (m1, m2, u1, u2, e))
    with np.errstate(all="ignore"):
        inf1, inf2 = m1 == math.inf, m2 == math.inf
        scale = np.where(np.maximum(m1, m2) > HALVE_ABOVE, 0.5, 1.0)
        a1 = np.where(inf1, 1.0, np.where(inf2, 0.0, m1 * scale))
        a2 = np.where(inf2, 1.0, np.where(inf1, 0.0, m2 * scale))
        total = a1 + a2
        w1, w2 = a1 / total, a2 / total
        vcm = w1 * u1 + w2 * u2
        common = (1 + e) * vcm
        return np.where(inf1, u1, common - e * u1), np.where(inf2, u2, common - e * u2)


def _cases(n: int, seed: int = 7) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    m1 = 10.0 ** rng.uniform(-6, 6, n)
    m2 = 10.0 ** rng.uniform(-6, 6, n)
    u1 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-3, 3, n)
    u2 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-3, 3, n)
    e = rng.uniform(0.0, 1.0, n)
    e[::7] = 0.0
    e[::11] = 1.0
    return [m1, m2, u1, u2, e]


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and bool(np.array_equal(a.view(np.int64), b.view(np.int64)))


def test_every_path_calls_the_one_law(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []
    law = _law.rebound

    def spy(*args):  # type: ignore[no-untyped-def]
        calls.append(type(args[0]).__name__)
        return law(*args)

    for module in ("collision_core.two_body", "collision_core._engine"):
        monkeypatch.setattr(f"{module}.rebound", spy)
    collide(1.0, 2.0, 3.0, -1.0, 0.5)  # the fast path
    collide(1, 2, 3, -1, 0.5)  # the full scalar path
    collide(np.ones(3), 2.0, 3.0, -1.0, 0.5)  # the general array path
    simulate([Body(1.0, 0.0, 1.0), Body(2.0, 1.0, 0.0)])  # the free loop
    simulate([Body(math.inf, 0.0, 0.0), Body(1.0, 1.0, 0.0)], gravity=9.8, restitution=0.5)
    assert calls[:3] == ["float", "float", "ndarray"] and len(calls) > 4


def test_the_compiled_loop_is_the_law_compiled() -> None:
    from collision_core import _compiled_loop

    assert _compiled_loop._law.py_func is _law.rebound
    assert _compiled_loop._fractions.py_func is _law.mass_fractions


def test_large_arrays_take_the_compiled_path_with_the_bits_of_before() -> None:
    cases = _cases(N)
    got = collide_compiled(*cases)
    assert got is not None  # every element is in the common case
    expected = before_the_move(*cases)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))
    assert all(_same_bits(g, x) for g, x in zip(collide(*cases), expected, strict=True))


def test_scalars_and_small_arrays_give_the_bits_of_before() -> None:
    m1, m2, u1, u2, e = (c[:400] for c in _cases(400))
    expected = before_the_move(m1, m2, u1, u2, e)
    small = collide(m1, m2, u1, u2, e)
    assert all(_same_bits(g, x) for g, x in zip(small, expected, strict=True))
    for k in range(400):
        args = (float(m1[k]), float(m2[k]), float(u1[k]), float(u2[k]), float(e[k]))
        fast = collide(*args)
        full = collide(*(np.float64(a) for a in args))  # numpy scalars: the full checks
        assert [v.hex() for v in fast] == [float(v[k]).hex() for v in expected]
        assert [float(v).hex() for v in full] == [v.hex() for v in fast]


def test_the_event_loops_resolve_each_collision_with_the_same_bits() -> None:
    rng = np.random.default_rng(3)
    for _ in range(50):
        m = 10.0 ** rng.uniform(-3, 3, 4)
        bodies = [Body(float(m[k]), float(k), float(rng.uniform(-2, 2)), radius=0.1)
                  for k in range(4)]
        run = simulate(bodies, restitution=float(rng.choice([1.0, 0.7])), t_end=20.0)
        for ev in run.events:
            e = run.restitution[ev.i]
            want = before_the_move(bodies[ev.i].mass, bodies[ev.j].mass, ev.u_i, ev.u_j, e)
            if ev.v_i != ev.v_j or e == 0.0:  # (a pair that sticks takes the cluster rule)
                assert (ev.v_i, ev.v_j) == (float(want[0]), float(want[1]))


def test_walls_huge_and_subnormal_masses_fall_back_with_the_same_bits() -> None:
    m1, m2, u1, u2, e = _cases(N)
    m2[5] = math.inf  # a floor
    m1[MIN_COMPILED_SIZE + 17] = math.inf  # a wall on the left
    m1[3 * 1000 + 1] = m2[3 * 1000 + 1] = 1.7976931348623157e308  # m1 + m2 overflows
    m1[N - 1] = 5e-324  # the lightest subnormal
    assert collide_compiled(m1, m2, u1, u2, e) is None  # not the common case: the general path
    got = collide(m1, m2, u1, u2, e)
    expected = before_the_move(m1, m2, u1, u2, e)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))
    assert got[1][5] == u2[5] and got[0][MIN_COMPILED_SIZE + 17] == u1[MIN_COMPILED_SIZE + 17]


def test_a_number_for_e_and_two_dimensional_arrays_are_compiled_too() -> None:
    m1, m2, u1, u2, _ = (c.reshape(-1, 7) for c in _cases(7 * MIN_COMPILED_SIZE))
    got = collide_compiled(m1, m2, u1, u2, 0.5)
    assert got is not None and got[0].shape == m1.shape
    expected = before_the_move(m1, m2, u1, u2, 0.5)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))


def test_strided_inputs_take_the_general_path_with_the_same_results() -> None:
    m1, m2, u1, u2, e = _cases(2 * N)
    strided = [c[::2] for c in (m1, m2, u1, u2, e)]
    assert collide_compiled(*strided) is None
    got = collide(*strided)
    expected = before_the_move(*strided)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))


@pytest.mark.parametrize(
    ("name", "index", "bad", "message"),
    [
        ("u1", N - 3, math.nan, "u1 must be"),
        ("u2", MIN_COMPILED_SIZE + 2, math.inf, "u2 must be"),
        ("m1", 2 * MIN_COMPILED_SIZE + 9, -1.0, "m1 must be"),
        ("m2", 40, math.nan, "m2 must be"),
        ("e", N - 1, 1.2, "e must be in [0, 1]"),
    ],
)
def test_a_bad_value_deep_in_a_large_array_is_named_with_its_own_index(
    name: str, index: int, bad: float, message: str
) -> None:
    cases = dict(zip(("m1", "m2", "u1", "u2", "e"), _cases(N), strict=True))
    cases[name][index] = bad
    with pytest.raises(ValueError) as compiled:
        collide(**cases)
    with pytest.raises(ValueError) as general:
        two_body._check_collide(**cases)
    assert message in str(compiled.value)
    assert f"at index {index}" in str(compiled.value)
    assert str(compiled.value) == str(general.value)


def test_a_bad_scalar_goes_past_the_fast_path_to_the_full_message() -> None:
    with pytest.raises(ValueError, match=r"e must be in \[0, 1\], got 1.2"):
        collide(1.0, 2.0, 3.0, -1.0, 1.2)
    with pytest.raises(ValueError, match="m1 must be > 0"):
        collide(-1.0, 2.0, 3.0, -1.0)
    with pytest.raises(TypeError, match="bool"):
        collide(True, 2.0, 3.0, -1.0)
    assert collide(1.0, math.inf, 3.0, 0.0, 0.5) == (-1.5, 0.0)  # a wall: the full path


def test_velocities_that_overflow_are_the_honest_float_result_not_an_error() -> None:
    m1, m2, u1, u2, e = _cases(N)
    u1[MIN_COMPILED_SIZE + 3] = u2[MIN_COMPILED_SIZE + 3] = 1.7e308  # (1 + e) v_cm overflows
    e[MIN_COMPILED_SIZE + 3] = 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        got = collide(m1, m2, u1, u2, e)
    expected = before_the_move(m1, m2, u1, u2, e)
    assert all(_same_bits(g, x) for g, x in zip(got, expected, strict=True))
    assert math.isinf(got[0][MIN_COMPILED_SIZE + 3]) or math.isnan(got[0][MIN_COMPILED_SIZE + 3])


def test_ints_take_the_fast_path_and_keep_their_own_messages() -> None:
    assert collide(1, 2, 3, -1, 0.5) == collide(1.0, 2.0, 3.0, -1.0, 0.5)
    with pytest.raises(ValueError, match=r"e must be in \[0, 1\], got 2$"):
        collide(1, 2, 3, -1, 2)
    with pytest.raises(ValueError, match=r"m2 must be > 0 .*, got 0$"):
        collide(1, 0, 3, -1)
