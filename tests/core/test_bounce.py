"""A ball bouncing on a floor: rebound heights, the schedule of bounces and its sums."""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples

from collision_core import (
    bounce_schedule,
    bounce_totals,
    collide,
    landing_speed,
    rebound_height,
    restitution_from_heights,
)

EXAMPLES = settings(max_examples=examples(100), deadline=None)
# Entries are a few roundings apart (see tests/stress for the measured errors): 1e-14 relative
# leaves a margin of ~50 u for identities that combine two or three of them.
CLOSE = 1e-14


def test_a_body_dropped_through_h_lands_at_sqrt_2_g_h() -> None:
    assert landing_speed(5.0, 10.0) == 10.0
    np.testing.assert_allclose(landing_speed(np.array([5.0, 20.0]), 10.0), [10.0, 20.0])


def test_the_coefficient_of_restitution_is_the_root_of_the_height_ratio() -> None:
    assert restitution_from_heights(1.0, 0.6) == math.sqrt(0.6)
    assert restitution_from_heights(2.0, 2.0) == 1.0
    assert restitution_from_heights(2.0, 0.0) == 0.0
    assert restitution_from_heights(Fraction(4), Fraction(1)) == 0.5
    np.testing.assert_allclose(restitution_from_heights(1.0, np.array([0.25, 1.0])), [0.5, 1.0])


def test_each_rebound_reaches_e_squared_of_the_one_before() -> None:
    assert rebound_height(Fraction(1), Fraction(1, 2), 3) == Fraction(1, 64)
    assert rebound_height(2.0, 0.3, 0) == 2.0
    assert rebound_height(2.0, 1.0, 10**9) == 2.0
    assert rebound_height(2.0, 0.0, 1) == 0.0
    np.testing.assert_allclose(
        rebound_height(np.array([1.0, 2.0]), 0.5, np.array([1, 2])), [0.25, 0.125], rtol=CLOSE
    )


@EXAMPLES
@given(
    h=st.floats(1e-3, 1e3),
    e=st.floats(0.01, 1.0),
    n=st.integers(0, 10_000),
)
def test_rebound_heights_undo_restitution_from_heights(h: float, e: float, n: int) -> None:
    assert rebound_height(h, e, n + 1) == pytest.approx(e * e * rebound_height(h, e, n), rel=CLOSE)
    assert restitution_from_heights(h, rebound_height(h, e)) == pytest.approx(e, rel=CLOSE)


def test_a_dropped_ball_meets_the_floor_as_collide_says() -> None:
    """The schedule's rebound speed is collide's velocity of a ball hitting a floor of inf mass."""
    schedule = bounce_schedule(1.0, 0.7, 9.8, 1)
    v_ball, _ = collide(1.0, math.inf, -schedule.impact_speeds[0], 0.0, 0.7)
    assert schedule.rebound_speeds[0] == pytest.approx(v_ball, rel=CLOSE)


@pytest.mark.parametrize("e", [0.3, math.sqrt(0.6), 0.9, 0.999])
def test_the_schedule_is_consistent_flight_by_flight(e: float) -> None:
    h, g, n = 1.5, 9.8, 200  # 0.3**400 ~ 1e-209: no subnormals in the comparisons
    s = bounce_schedule(h, e, g, n)
    t0, v0 = math.sqrt(2 * h / g), math.sqrt(2 * g * h)
    k = np.arange(1, n + 1)
    assert s.n == n and s.t0 == t0 and s.v0 == v0
    assert s.impact_times[0] == pytest.approx(t0, rel=CLOSE)
    assert s.impact_speeds[0] == v0
    # Index i is bounce k = i + 1.
    np.testing.assert_allclose(s.rebound_speeds, v0 * e**k, rtol=CLOSE)
    np.testing.assert_allclose(s.apex_heights, h * e ** (2 * k), rtol=CLOSE)
    # The ball meets the floor again at the speed it left with ...
    np.testing.assert_array_equal(s.impact_speeds[1:], s.rebound_speeds[:-1])
    # ... after a flight of 2 w/g, rising for w/g to w^2/(2 g). (Differences of times carry
    # the rounding of the times themselves: an absolute tolerance on the scale of the times.)
    times = {"rtol": CLOSE, "atol": CLOSE * s.impact_times[-1]}
    np.testing.assert_allclose(np.diff(s.impact_times), 2 * s.rebound_speeds[:-1] / g, **times)
    np.testing.assert_allclose(s.apex_times - s.impact_times, s.rebound_speeds / g, **times)
    np.testing.assert_allclose(s.apex_heights, s.rebound_speeds**2 / (2 * g), rtol=CLOSE)
    for i in (0, 9, n - 1):
        assert s.apex_heights[i] == pytest.approx(rebound_height(h, e, i + 1), rel=CLOSE)


def test_an_elastic_ball_bounces_forever_with_period_2_t0() -> None:
    s = bounce_schedule(2.0, 1.0, 9.8, 5)
    t0 = math.sqrt(2 * 2.0 / 9.8)
    np.testing.assert_allclose(s.impact_times, t0 * np.array([1, 3, 5, 7, 9]), rtol=CLOSE)
    np.testing.assert_array_equal(s.apex_heights, 2.0)
    assert bounce_totals(2.0, 1.0, 9.8) == (math.inf, math.inf)


def test_a_perfectly_inelastic_ball_stops_at_its_first_impact() -> None:
    s = bounce_schedule(2.0, 0.0, 9.8, 4)
    t0 = math.sqrt(2 * 2.0 / 9.8)
    np.testing.assert_array_equal(s.impact_times, t0)
    np.testing.assert_array_equal(s.apex_times, t0)
    np.testing.assert_array_equal(s.apex_heights, 0.0)
    np.testing.assert_array_equal(s.rebound_speeds, 0.0)
    assert s.impact_speeds[0] == s.v0 and np.all(s.impact_speeds[1:] == 0.0)
    assert bounce_totals(2.0, 0.0, 9.8) == (t0, 2.0)


def test_no_bounces_is_an_empty_schedule() -> None:
    s = bounce_schedule(1.0, 0.5, 9.8, 0)
    assert s.n == 0 and s.impact_times.shape == (0,) and s.apex_heights.dtype == np.float64


def test_a_schedule_is_a_frozen_value_with_read_only_arrays() -> None:
    s = bounce_schedule(1.0, 0.5, 9.8, 3)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.e = 0.9  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        s.apex_heights[0] = 5.0


@pytest.mark.parametrize("e", [0.1, 0.5, math.sqrt(0.6), 0.9])
def test_the_bounces_add_up_to_the_closed_form_totals(e: float) -> None:
    h, g = 1.0, 9.8
    time_to_rest, total_path = bounce_totals(h, e, g)
    assert time_to_rest == pytest.approx(math.sqrt(2 * h / g) * (1 + e) / (1 - e), rel=CLOSE)
    assert total_path == pytest.approx(h * (1 + e * e) / (1 - e * e), rel=CLOSE)
    s = bounce_schedule(h, e, g, 2000)  # e^2000 is below 1e-90: the series has converged
    assert s.impact_times[-1] == pytest.approx(time_to_rest, rel=1e-13)
    assert math.fsum([h, *(2 * s.apex_heights)]) == pytest.approx(total_path, rel=1e-13)


def test_a_long_schedule_underflows_to_zero_quietly() -> None:
    with np.errstate(all="raise"):
        s = bounce_schedule(1.0, 0.5, 9.8, 5000)
    assert s.apex_heights[-1] == 0.0 and s.rebound_speeds[-1] == 0.0
    assert np.all(np.isfinite(s.apex_times))
    assert s.apex_heights[535] > 0.0  # 0.25**536 ~ 2e-323 is still a (subnormal) float
