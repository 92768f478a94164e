"""The event-driven simulator: exact collision times, the textbook answers, and bounded work.

Oracles: :func:`collision_core.collide` for single collisions (bit for bit), closed forms for
collision times (checked against 50-digit decimals where the textbook root cancels),
``bounce_totals`` for a ball coming to rest, the textbook cradle and stacked-ball results, and a
loop specialised to the clacks problem (wall, light block, heavy block).
"""

from __future__ import annotations

import dataclasses
import math
import re
from decimal import Decimal, getcontext
from fractions import Fraction

import numpy as np
import pytest

from collision_core import (
    Body,
    ContactBeyondFloatRange,
    Event,
    MaxEventsExceeded,
    Run,
    _engine,
    bounce_totals,
    collide,
    perfectly_inelastic,
    simulate,
)
from collision_core._roots import contact_time
from collision_core._stick import INSTANT_REPEATS

INF = math.inf
G = 9.8  # m/s^2
EPS = np.finfo(float).eps


def wall(x: float = 0.0, name: str = "wall") -> Body:
    return Body(INF, x, 0.0, name=name)


def clacks_reference(
    m: float, big: float, speed: float, x1: float = 1.0, x2: float = 2.0
) -> list[tuple[float, int, float, float]]:
    """The clacks problem by a loop that knows it: a wall at 0, a light block (mass ``m``) at
    rest at ``x1``, a heavy one (``big``) at ``x2`` moving towards them at ``speed``. Returns
    ``(time, pair, v_light, v_heavy)`` per collision; pair 0 is wall-light, 1 light-heavy."""
    t, v1, v2 = 0.0, 0.0, -speed
    f1, f2 = m / (m + big), big / (m + big)
    events = []
    while True:
        t_blocks = t + (x2 - x1) / (v1 - v2) if v1 > v2 else INF
        t_wall = t + x1 / -v1 if v1 < 0.0 else INF
        if t_blocks == INF and t_wall == INF:
            return events
        if t_blocks <= t_wall:
            x1 += v1 * (t_blocks - t)
            x2 += v2 * (t_blocks - t)
            t = t_blocks
            vc = f1 * v1 + f2 * v2
            v1, v2 = 2.0 * vc - v1, 2.0 * vc - v2
            events.append((t, 1, v1, v2))
        else:
            x1 += v1 * (t_wall - t)
            x2 += v2 * (t_wall - t)
            t = t_wall
            v1 = -v1
            events.append((t, 0, v1, v2))


def gaps(run: Run, times: np.ndarray) -> np.ndarray:
    radius = np.array([b.radius for b in run.bodies])
    x = run.positions(times)
    return (x[:, 1:] - radius[1:]) - (x[:, :-1] + radius[:-1])


def position_scale(run: Run, times: np.ndarray) -> float:
    radius = np.array([b.radius for b in run.bodies])
    return float(np.max(np.abs(run.positions(times)) + radius))


def kinetic_energy(run: Run, times: np.ndarray) -> np.ndarray:
    mass = np.array([b.mass for b in run.bodies])
    finite = np.isfinite(mass)
    v = run.velocities(times)[:, finite]
    return 0.5 * np.sum(mass[finite] * v * v, axis=1)


# --- Two bodies: one collision, exactly collide's ------------------------------------------


@pytest.mark.parametrize(
    ("m1", "m2", "u1", "u2", "e"),
    [
        (0.01, 0.03, 5.0, -5.0, 1.0),  # the module's worked example: -10 and 0 m/s
        (1.0, 1.0, 2.0, 0.0, 1.0),
        (10.0, 0.1, 1.0, 0.0, 0.5),
        (1e-9, 1e9, 3.0, -1.0, 0.9),
        (1.0, INF, 4.0, 0.0, 0.77),
        (INF, 2.0, 0.0, -3.0, 0.3),
        (2.0, 3.0, 1.5, 1.0, 1.0),  # a faster body catching a slower one
    ],
)
def test_two_bodies_collide_once_exactly_as_collide_says(
    m1: float, m2: float, u1: float, u2: float, e: float
) -> None:
    run = simulate([Body(m1, -1.0, u1), Body(m2, 1.0, u2)], restitution=e)
    assert run.n_events == 1
    (event,) = run.events
    assert (event.i, event.j, event.u_i, event.u_j) == (0, 1, u1, u2)
    assert (event.v_i, event.v_j) == collide(m1, m2, u1, u2, e)
    assert event.time == 2.0 / (u1 - u2)


def test_the_module_worked_example_gives_minus_ten_and_zero() -> None:
    run = simulate([Body(0.01, 0.0, 5.0), Body(0.03, 1.0, -5.0)])
    assert run.velocities([run.t_final]).tolist() == [[-10.0, 0.0]]


def test_a_perfectly_inelastic_pair_moves_on_at_the_centre_of_mass_velocity() -> None:
    run = simulate([Body(2.0, 0.0, 3.0), Body(5.0, 1.0, -1.0)], restitution=0.0)
    common = perfectly_inelastic(2.0, 5.0, 3.0, -1.0)
    assert run.velocities([run.t_final, 10.0]).tolist() == [[common, common]] * 2


def test_motion_before_and_after_a_collision_is_the_closed_form() -> None:
    run = simulate([Body(1.0, -1.0, 1.0, radius=0.25), Body(3.0, 1.0, -1.0, radius=0.25)])
    (event,) = run.events
    assert event.time == 0.75
    before = np.array([0.0, 0.3, 0.75])
    after = np.array([0.75, 1.0, 4.0])
    np.testing.assert_array_equal(run.positions(before)[:, 0], -1.0 + 1.0 * before)
    np.testing.assert_array_equal(run.positions(before)[:, 1], 1.0 - 1.0 * before)
    x_at = run.positions([event.time])[0]
    np.testing.assert_allclose(
        run.positions(after),
        x_at + np.outer(after - event.time, [event.v_i, event.v_j]),
        rtol=0,
        atol=4 * EPS,
    )
    np.testing.assert_array_equal(run.velocities(after), [[event.v_i, event.v_j]] * 3)


def test_bodies_that_never_meet_give_no_events_and_t_final_zero() -> None:
    run = simulate([Body(1.0, 0.0, -1.0), Body(1.0, 1.0, 2.0)])
    assert run.events == () and run.t_final == 0.0
    np.testing.assert_array_equal(run.positions([5.0]), [[-5.0, 11.0]])


# --- Collision times in closed form ---------------------------------------------------------


def test_a_dropped_ball_first_hits_the_floor_after_sqrt_2h_over_g() -> None:
    h = 1.25
    run = simulate([wall(), Body(1.0, h, 0.0)], gravity=G, t_end=0.6)
    assert run.events[0].time == pytest.approx(math.sqrt(2 * h / G), rel=2 * EPS)
    assert run.events[0].u_j == pytest.approx(-math.sqrt(2 * G * h), rel=2 * EPS)


def test_a_ball_thrown_up_lands_after_2v_over_g() -> None:
    v = 7.0
    run = simulate([wall(), Body(1.0, 0.0, v)], gravity=G, t_end=2.0)
    assert run.events[0].time == pytest.approx(2 * v / G, rel=2 * EPS)


def test_a_ball_thrown_up_hits_a_ceiling_at_the_smaller_root() -> None:
    # x(t) = v t - g t^2/2 reaches L first at t = (v - sqrt(v^2 - 2 g L))/g.
    v, L = 5.0, 1.0
    run = simulate([Body(1.0, 0.0, v), wall(L)], gravity=G, t_end=0.5)
    assert run.events[0].time == pytest.approx((v - math.sqrt(v * v - 2 * G * L)) / G, rel=1e-15)


def test_a_ball_too_slow_to_reach_the_ceiling_never_touches_it() -> None:
    run = simulate([Body(1.0, 0.0, 4.0), wall(1.0)], gravity=G, t_end=2.0)
    assert run.events == ()


def _exact_root(d: float, w: float, q: float) -> Decimal:
    getcontext().prec = 50
    dd, ww, qq = Decimal(d), Decimal(w), Decimal(q)
    disc = (ww * ww - 4 * qq * dd).sqrt()
    if q == 0:
        return dd / -ww
    roots = [(-ww - disc) / (2 * qq), (-ww + disc) / (2 * qq)]
    return min(r for r in roots if r >= 0)


@pytest.mark.parametrize(
    ("d", "w", "q"),
    [
        (1e-12, -30.0, -4.9),  # a fast ball a picometre above a floor: the textbook form cancels
        (1e-3, -1e4, -4.9),
        (2.0, 3.0, -4.9),  # thrown up, comes down on the floor
        (5.0, -1e-6, -4.9),
        (1e-10, -5.0, 4.9),  # a fast ball just under a ceiling
        (1.0, -5.0, 4.9),
        (0.1, -2.0, 0.0),
    ],
)
def test_contact_times_are_accurate_to_a_few_ulp(d: float, w: float, q: float) -> None:
    exact = _exact_root(d, w, q)
    tau = contact_time(d, w, q)
    assert abs(Decimal(tau) - exact) <= 4 * Decimal(EPS) * exact


def test_the_textbook_root_would_lose_digits_where_contact_time_does_not() -> None:
    d, w, q = 1e-12, -30.0, -4.9
    textbook = (-w - math.sqrt(w * w - 4 * q * d)) / (2 * q)  # the root >= 0 of q t^2 + w t + d
    exact = _exact_root(d, w, q)
    assert abs(Decimal(textbook) - exact) > Decimal("1e-6") * exact  # digits lost...
    assert abs(Decimal(contact_time(d, w, q)) - exact) <= 2 * Decimal(EPS) * exact  # ...kept


# --- Gravity ---------------------------------------------------------------------------------


def test_gravity_without_a_floor_is_free_fall_forever() -> None:
    run = simulate([Body(1.0, 10.0, 2.0), Body(3.0, 20.0, 2.0)], gravity=G)
    assert run.events == () and run.t_final == 0.0
    t = np.array([0.0, 0.5, 3.0, 100.0])
    np.testing.assert_allclose(run.positions(t)[:, 0], 10.0 + 2.0 * t - G / 2 * t**2, rtol=1e-15)
    np.testing.assert_allclose(run.velocities(t)[:, 1], 2.0 - G * t, rtol=1e-15)


def test_a_stack_resting_on_a_floor_stays_at_rest() -> None:
    bodies = [wall(), Body(2.0, 0.1, 0.0, radius=0.1), Body(1.0, 0.3, 0.0, radius=0.1)]
    run = simulate(bodies, gravity=G)
    assert run.events == ()
    np.testing.assert_array_equal(run.positions([0.0, 10.0]), [[0.0, 0.1, 0.3]] * 2)


def test_an_elastic_ball_keeps_bouncing_to_its_height() -> None:
    h = 2.0
    run = simulate([wall(), Body(1.0, h, 0.0)], gravity=G, t_end=20.0)
    t0 = math.sqrt(2 * h / G)
    times = run.event_times
    np.testing.assert_allclose(times, t0 * (2 * np.arange(len(times)) + 1), rtol=1e-13)
    apexes = times[:-1] + t0
    np.testing.assert_allclose(run.positions(apexes)[:, 1], h, rtol=1e-12)


def test_elastic_bouncing_never_ends_so_max_events_is_raised() -> None:
    with pytest.raises(MaxEventsExceeded) as info:
        simulate([wall(), Body(1.0, 1.0, 0.0)], gravity=G, max_events=50)
    message = str(info.value)
    assert "max_events=50" in message and "t_end" in message
    assert isinstance(info.value, RuntimeError)
    assert info.value.time == pytest.approx(99 * math.sqrt(2 / G), rel=1e-12)


# --- Contacts at one instant -----------------------------------------------------------------


@pytest.mark.parametrize("radius", [0.0, 0.5])
@pytest.mark.parametrize("n_in", [1, 2, 3])
def test_newtons_cradle_sends_out_as_many_balls_as_come_in(radius: float, n_in: int) -> None:
    n = 5
    spacing = 2 * radius
    bodies = [
        Body(
            1.0, k * spacing - (0.0 if k >= n_in else 1.0), 1.0 if k < n_in else 0.0, radius=radius
        )
        for k in range(n)
    ]
    run = simulate(bodies)
    out = run.velocities([run.t_final, run.t_final + 1.0])
    expected = [0.0] * (n - n_in) + [1.0] * n_in
    np.testing.assert_array_equal(out, [expected] * 2)
    assert all(ev.time == run.events[0].time for ev in run.events)


def test_contacts_at_one_instant_are_resolved_lowest_pair_first() -> None:
    bodies = [Body(1.0, 0.0, 1.0), Body(2.0, 0.0, 0.0), Body(3.0, 0.0, -1.0)]
    run = simulate(bodies)
    first = run.events[0]
    assert (first.time, first.i) == (0.0, 0)
    assert (first.v_i, first.v_j) == collide(1.0, 2.0, 1.0, 0.0)
    assert run.events[1].i == 1 and run.events[1].u_i == first.v_j


@pytest.mark.parametrize("ratio", [3.0, 10.0, 100.0])
def test_a_light_ball_on_a_heavy_one_dropped_together_rises_to_the_textbook_height(
    ratio: float,
) -> None:
    h, m, big = 1.0, 1.0, ratio
    run = simulate([wall(), Body(big, h, 0.0), Body(m, h, 0.0)], gravity=G, t_end=1.0)
    floor, ball_on_ball = run.events[:2]
    assert (floor.i, ball_on_ball.i) == (0, 1) and floor.time == ball_on_ball.time
    expected = ((3 * big - m) / (big + m)) ** 2 * h
    apex_time = ball_on_ball.time + ball_on_ball.v_j / G
    if apex_time <= run.t_final:
        assert run.positions([apex_time])[0, 2] == pytest.approx(expected, rel=1e-12)
    assert ball_on_ball.v_j**2 / (2 * G) == pytest.approx(expected, rel=1e-12)


# --- Coming to rest --------------------------------------------------------------------------


@pytest.mark.parametrize("e", [0.0, 0.1, 0.5, 0.7746, 0.9, 0.99])
def test_a_bouncing_ball_comes_to_rest_at_the_closed_form_time(e: float) -> None:
    h = 1.0
    run = simulate([wall(), Body(0.5, h, 0.0)], restitution=e, gravity=G)
    time_to_rest, _ = bounce_totals(h, e, G)
    assert run.t_final == pytest.approx(time_to_rest, rel=1e-9)
    # Bounces go on until the rebound speed e^n sqrt(2 g h) falls to rest_speed (default 1e-9
    # of the speed scale sqrt(2 g h)): about log(1e-9)/log(e) of them, and never more.
    bound = 2 if e == 0.0 else math.ceil(math.log(1e-9) / math.log(e)) + 2
    assert run.n_events <= bound
    after = np.array([run.t_final, run.t_final + 5.0])
    np.testing.assert_array_equal(run.positions(after)[:, 1], [0.0, 0.0])
    np.testing.assert_array_equal(run.velocities(after)[:, 1], [0.0, 0.0])


def test_rest_speed_changes_the_work_but_not_the_time_to_rest() -> None:
    h, e = 2.0, 0.8
    bodies = [wall(), Body(1.0, h, 0.0, radius=0.1)]
    coarse = simulate(bodies, restitution=e, gravity=G, rest_speed=1e-2)
    fine = simulate(bodies, restitution=e, gravity=G, rest_speed=1e-12)
    assert coarse.n_events < fine.n_events
    expected = bounce_totals(h - 0.1, e, G)[0]
    assert coarse.t_final == pytest.approx(expected, rel=1e-12)
    assert fine.t_final == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("e", [0.1, 0.5])
def test_a_light_ball_squeezed_between_heavy_ones_collapses_and_they_move_together(
    e: float,
) -> None:
    bodies = [Body(1.0, -1.0, 1.0), Body(0.01, 0.3, 0.0), Body(1.2, 1.0, -0.9)]
    run = simulate(bodies, restitution=e)
    assert 10 < run.n_events < 10_000  # a finite-time cascade, cut off by sticking
    v = run.velocities([run.t_final])[0]
    momentum = sum(b.mass * b.v for b in bodies)
    assert v[0] == v[1] == v[2]
    assert v[0] == pytest.approx(momentum / sum(b.mass for b in bodies), rel=1e-12)
    assert np.all(np.abs(gaps(run, np.array([run.t_final, 5.0]))) <= 1e-14)


def test_a_ball_squeezed_against_a_wall_by_a_heavy_block_ends_at_rest() -> None:
    bodies = [wall(), Body(1.0, 1.0, 0.0), Body(100.0, 2.0, -1.0)]
    run = simulate(bodies, restitution=0.5)
    np.testing.assert_array_equal(run.velocities([run.t_final]), [[0.0, 0.0, 0.0]])
    assert kinetic_energy(run, np.array([run.t_final]))[0] == 0.0


def test_a_ball_dropped_on_a_resting_ball_ends_with_both_at_rest() -> None:
    bodies = [wall(), Body(2.0, 0.1, 0.0, radius=0.1), Body(1.0, 1.0, 0.0, radius=0.1)]
    run = simulate(bodies, restitution=0.6, gravity=G)
    later = np.array([run.t_final, run.t_final + 3.0])
    np.testing.assert_array_equal(run.velocities(later)[:, 1:], 0.0)
    np.testing.assert_allclose(run.positions(later)[:, 1:], [[0.1, 0.3]] * 2, atol=1e-12)


def test_a_stack_dropped_together_inelastically_ends_at_rest_on_the_floor() -> None:
    bodies = [wall(), Body(2.0, 1.0, 0.0), Body(1.0, 1.0, 0.0)]
    run = simulate(bodies, restitution=0.6, gravity=G)
    np.testing.assert_array_equal(run.velocities([run.t_final + 1.0]), [[0.0, 0.0, 0.0]])
    np.testing.assert_allclose(run.positions([run.t_final + 1.0]), 0.0, atol=1e-12)


def test_a_sticky_stack_dropped_on_a_sticky_floor_stops_in_one_instant() -> None:
    bodies = [wall(), Body(2.0, 1.0, 0.0), Body(1.0, 1.0, 0.0)]
    run = simulate(bodies, restitution=0.0, gravity=G)
    assert run.t_final == pytest.approx(math.sqrt(2 / G), rel=2 * EPS)
    assert set(run.event_times.tolist()) == {run.t_final}
    np.testing.assert_array_equal(run.velocities([run.t_final + 1.0]), [[0.0, 0.0, 0.0]])


def test_an_elastic_cycle_at_one_instant_runs_to_its_end() -> None:
    # The clacks with no gaps: every collision at t = 0, and still the digits of pi.
    run = simulate([wall(), Body(1.0, 0.0, 0.0), Body(1e4, 0.0, -1.0)])
    assert run.n_events == 314 and set(run.event_times.tolist()) == {0.0}


@pytest.mark.parametrize("gravity", [0.0, G])
def test_a_light_ball_squeezed_by_a_heavy_one_at_one_instant_stops_them_both(
    gravity: float,
) -> None:
    # Resolved pair by pair this cycles for ever (the heavy ball gives up ~m/M of its speed per
    # cycle); its limit, reached by sticking the group, is everything at rest on the floor.
    bodies = [wall(), Body(0.001, 0.0, 0.0), Body(10.0, 0.0, -3.0)]
    run = simulate(bodies, restitution=0.5, gravity=gravity)
    assert set(run.event_times.tolist()) == {0.0} and run.t_final == 0.0
    assert run.n_events <= 2 * INSTANT_REPEATS + 4
    np.testing.assert_array_equal(run.velocities([0.0, 1.0]), [[0.0, 0.0, 0.0]] * 2)


def test_three_inelastic_balls_in_a_row_part_as_the_pairwise_rule_says() -> None:
    # Short cycles end by themselves and are resolved collision by collision, not stuck.
    run = simulate([Body(1.0, -1.0, 1.0), Body(1.0, 0.0, 0.0), Body(1.0, 0.0, 0.0)],
                   restitution=0.5)
    v = [1.0, 0.0, 0.0]
    for ev in run.events:
        v[ev.i], v[ev.j] = collide(1.0, 1.0, v[ev.i], v[ev.j], 0.5)
        assert (ev.v_i, ev.v_j) == (v[ev.i], v[ev.j])
    assert run.n_events == 3 and v[0] < v[1] < v[2]


# --- Bounded work ----------------------------------------------------------------------------


def test_max_events_counts_collisions_exactly() -> None:
    bodies = [wall(), Body(1.0, 1.0, 0.0), Body(100.0, 2.0, -1.0)]
    assert simulate(bodies, max_events=31).n_events == 31
    with pytest.raises(MaxEventsExceeded, match=r"max_events=30 collisions"):
        simulate(bodies, max_events=30)


def test_max_events_applies_with_t_end_too() -> None:
    with pytest.raises(MaxEventsExceeded, match="max_events=10 "):
        simulate([wall(), Body(1.0, 1.0, 0.0)], gravity=G, t_end=100.0, max_events=10)


# --- t_end -----------------------------------------------------------------------------------


def test_t_end_stops_the_run_and_becomes_t_final() -> None:
    bodies = [wall(), Body(1.0, 1.0, 0.0), Body(100.0, 2.0, -1.0)]
    full = simulate(bodies)
    cut = full.events[10].time
    run = simulate(bodies, t_end=cut)
    assert run.t_final == cut
    assert run.events == full.events[:11]  # the collision at exactly t_end is included
    np.testing.assert_array_equal(run.positions([cut]), full.positions([cut]))


def test_times_after_t_end_are_unknown_and_rejected() -> None:
    run = simulate([Body(1.0, 0.0, 1.0), Body(1.0, 5.0, 0.0)], t_end=2.0)
    assert run.events == () and run.t_final == 2.0
    with pytest.raises(ValueError, match=r"times must be in \[0, t_final=2.0\]"):
        run.positions([1.0, 2.5])


def test_t_end_zero_resolves_only_the_contacts_at_the_start() -> None:
    bodies = [
        Body(1.0, 0.0, 1.0, radius=0.5),
        Body(1.0, 1.0, 0.0, radius=0.5),
        Body(1.0, 3.0, 0.0, radius=0.5),
    ]
    run = simulate(bodies, t_end=0.0)
    assert [(ev.time, ev.i) for ev in run.events] == [(0.0, 0)]
    np.testing.assert_array_equal(run.velocities([0.0]), [[0.0, 1.0, 0.0]])


# --- Sampling --------------------------------------------------------------------------------


def _busy_run() -> Run:
    rng = np.random.default_rng(7)
    n = 8
    x = np.cumsum(rng.uniform(0.3, 1.0, n))
    bodies = [
        wall(),
        *(
            Body(float(rng.uniform(0.5, 3.0)), float(x[k]), float(rng.uniform(-2, 2)), radius=0.1)
            for k in range(n)
        ),
        wall(float(x[-1] + 1.0)),
    ]
    return simulate(bodies, restitution=0.9, gravity=2.0, t_end=20.0)


def test_positions_and_velocities_have_shape_times_by_bodies() -> None:
    run = _busy_run()
    times = np.linspace(0.0, run.t_final, 17)
    assert run.positions(times).shape == (17, 10)
    assert run.velocities(times).shape == (17, 10)
    assert run.positions(1.0).shape == (1, 10)


def test_colliding_bodies_touch_and_positions_are_continuous_at_every_event() -> None:
    run = _busy_run()
    assert run.n_events > 100
    t = run.event_times
    radius = np.array([b.radius for b in run.bodies])
    x = run.positions(t)
    i = np.array([ev.i for ev in run.events])
    rows = np.arange(len(t))
    gap = (x[rows, i + 1] - radius[i + 1]) - (x[rows, i] + radius[i])
    scale = position_scale(run, t)
    # Contact means a gap within the simulator's contact tolerance, 8 ulp of the positions;
    # at one instant a later collision may move a body by as much again (a body put exactly
    # on its support as it comes to rest), so the two bodies of an earlier one may then be 16.
    assert np.all(np.abs(gap) <= 16 * EPS * scale)
    # No jumps: over dt before each collision a body moves at most (top speed + g dt) dt.
    dt = 1e-9
    before = run.positions(np.maximum(t - dt, 0.0))
    top_speed = max(max(abs(ev.u_i), abs(ev.u_j), abs(ev.v_i), abs(ev.v_j))
                    for ev in run.events) + run.gravity * dt
    assert np.all(np.abs(x - before) <= top_speed * dt + 16 * EPS * scale)


def test_velocities_at_an_event_are_those_after_it() -> None:
    run = simulate([Body(1.0, 0.0, 1.0), Body(1.0, 1.0, 0.0)])
    np.testing.assert_array_equal(run.velocities([1.0]), [[0.0, 1.0]])


def test_no_two_bodies_ever_overlap() -> None:
    run = _busy_run()
    times = np.concatenate([np.linspace(0.0, run.t_final, 20_001), run.event_times])
    assert np.min(gaps(run, times)) >= -8 * EPS * position_scale(run, times)


def test_events_are_frozen_and_in_time_order() -> None:
    run = _busy_run()
    assert isinstance(run.events, tuple) and all(isinstance(ev, Event) for ev in run.events)
    assert np.all(np.diff(run.event_times) >= 0.0)
    with pytest.raises(AttributeError):
        run.events[0].time = 0.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        run.event_times[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.t_final = 1.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.bodies[1].x = 1.0  # type: ignore[misc]


def test_a_body_stores_exact_inputs_as_floats() -> None:
    body = Body(Fraction(1, 2), 3, Fraction(-1, 4), radius=0)
    assert (body.mass, body.x, body.v, body.radius) == (0.5, 3.0, -0.25, 0.0)
    assert all(isinstance(value, float) for value in (body.mass, body.x, body.v, body.radius))


def test_restitution_per_pair_applies_to_its_own_pair() -> None:
    bodies = [Body(1.0, 0.0, 1.0), Body(1.0, 1.0, 0.0), Body(1.0, 3.0, 0.0)]
    run = simulate(bodies, restitution={(0, 1): 0.2, (1, 2): 0.8})
    first, second = run.events[:2]
    assert (first.v_i, first.v_j) == collide(1.0, 1.0, 1.0, 0.0, 0.2)
    assert (second.v_i, second.v_j) == collide(1.0, 1.0, first.v_j, 0.0, 0.8)


@pytest.mark.parametrize(("gravity", "t_end"), [(0.0, 30.0), (G, 0.95)])
def test_the_heap_and_the_scan_find_the_same_collisions(
    gravity: float, t_end: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    rng = np.random.default_rng(3)
    n = 2 * _engine.HEAP_MIN_PAIRS  # enough pairs for the heap
    x = np.cumsum(rng.choice([0.0, 0.5, 1.0], n))  # some start touching: ties at one instant
    bodies = [wall(-1.0), *(Body(float(rng.uniform(0.5, 2.0)), float(x[k]),
                                 float(rng.choice([-1.0, 0.0, 1.0]))) for k in range(n)),
              wall(float(x[-1]) + 1.0)]
    with_heap = simulate(bodies, restitution=0.8, gravity=gravity, t_end=t_end)
    monkeypatch.setattr(_engine, "HEAP_MIN_PAIRS", 10**9)
    with_scan = simulate(bodies, restitution=0.8, gravity=gravity, t_end=t_end)
    assert with_heap.n_events > 100
    assert with_heap.events == with_scan.events


# --- The clacks problem ----------------------------------------------------------------------


@pytest.mark.parametrize(("ratio", "count"), [(1.0, 3), (100.0, 31), (1e4, 314), (1e6, 3141)])
def test_clacks_counts_the_digits_of_pi(ratio: float, count: int) -> None:
    run = simulate([wall(), Body(1.0, 1.0, 0.0), Body(ratio, 2.0, -1.0)])
    assert run.n_events == count


def test_clacks_events_match_a_loop_specialised_to_the_problem() -> None:
    run = simulate([wall(), Body(1.0, 1.0, 0.0), Body(1e6, 2.0, -1.0)])
    reference = clacks_reference(1.0, 1e6, 1.0)
    assert [ev.i for ev in run.events] == [pair for _, pair, _, _ in reference]
    ref = np.array(reference)
    np.testing.assert_allclose(run.event_times, ref[:, 0], rtol=1e-9)
    light = np.where(ref[:, 1] == 0, [ev.v_j for ev in run.events], [ev.v_i for ev in run.events])
    heavy = [ev.v_j for ev in run.events if ev.i == 1]
    np.testing.assert_allclose(light, ref[:, 2], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(heavy, ref[ref[:, 1] == 1, 3], rtol=1e-9, atol=1e-12)


# --- Invalid input ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "parameter"),
    [
        ({"mass": 0.0}, "mass"),
        ({"mass": -1.0}, "mass"),
        ({"mass": math.nan}, "mass"),
        ({"x": INF}, "x"),
        ({"x": math.nan}, "x"),
        ({"v": -INF}, "v"),
        ({"v": math.nan}, "v"),
        ({"radius": -0.1}, "radius"),
        ({"radius": math.nan}, "radius"),
        ({"radius": INF}, "radius"),
        ({"mass": INF, "v": 1.0}, "v"),
    ],
)
def test_an_invalid_body_is_refused_naming_the_parameter(
    kwargs: dict[str, float], parameter: str
) -> None:
    args = {"mass": 1.0, "x": 0.0, "v": 0.0, **kwargs}
    with pytest.raises(ValueError, match=rf"^{parameter} must be"):
        Body(**args)


def test_a_body_refuses_non_numbers() -> None:
    with pytest.raises(TypeError, match="mass must be a real number"):
        Body(True, 0.0, 0.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="x must be a real number"):
        Body(1.0, [0.0], 0.0)  # type: ignore[arg-type]


def test_overlapping_or_misordered_bodies_are_refused_naming_both() -> None:
    with pytest.raises(ValueError, match=r"bodies\[0\] 'a' .* bodies\[1\] 'b' .* overlap"):
        simulate([Body(1.0, 0.0, 0.0, 0.5, "a"), Body(1.0, 0.8, 0.0, 0.5, "b")])
    with pytest.raises(ValueError, match=r"bodies\[1\] .* bodies\[2\] .* out of order"):
        simulate([Body(1.0, 0.0, 0.0), Body(1.0, 2.0, 0.0), Body(1.0, 1.0, 0.0)])


def test_bodies_touching_up_to_rounding_are_accepted() -> None:
    # 0.1 + 0.2 != 0.3 in floats: a gap of -5.6e-17 m is rounding, not overlap.
    run = simulate([Body(1.0, 0.1, 0.0, 0.1), Body(1.0, 0.3, 0.0, 0.1)])
    assert run.events == ()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"restitution": 1.2}, r"^restitution must be in \[0, 1\], got 1.2"),
        ({"restitution": -0.1}, r"^restitution must be in \[0, 1\]"),
        ({"restitution": math.nan}, r"^restitution must be in \[0, 1\]"),
        ({"restitution": {(0, 1): 1.5}}, r"^restitution\[\(0, 1\)\] must be in \[0, 1\]"),
        ({"restitution": {(0, 2): 0.5}}, r"^restitution keys must be neighbour pairs"),
        ({"restitution": {(1, 2): 0.5}}, r"^restitution keys must be neighbour pairs"),
        ({"restitution": {}}, r"^restitution must give e for every neighbour pair, missing"),
        ({"gravity": -9.8}, r"^gravity must be finite and >= 0"),
        ({"gravity": INF}, r"^gravity must be finite and >= 0"),
        ({"gravity": math.nan}, r"^gravity must be"),
        ({"t_end": -1.0}, r"^t_end must be finite and >= 0"),
        ({"t_end": INF}, r"^t_end must be finite and >= 0"),
        ({"t_end": math.nan}, r"^t_end must be"),
        ({"max_events": -1}, r"^max_events must be an integer >= 0"),
        ({"rest_speed": 0.0}, r"^rest_speed must be finite and > 0"),
        ({"rest_speed": -1.0}, r"^rest_speed must be"),
    ],
)
def test_invalid_simulate_arguments_are_refused_naming_the_parameter(
    kwargs: dict[str, object], message: str
) -> None:
    with pytest.raises(ValueError, match=message):
        simulate([Body(1.0, 0.0, 1.0), Body(1.0, 1.0, 0.0)], **kwargs)  # type: ignore[arg-type]


def test_simulate_refuses_no_bodies_and_things_that_are_not_bodies() -> None:
    with pytest.raises(ValueError, match="bodies must hold at least one Body"):
        simulate([])
    with pytest.raises(TypeError, match=re.escape("bodies[1] must be a Body")):
        simulate([Body(1.0, 0.0, 0.0), (1.0, 1.0, 0.0)])  # type: ignore[list-item]
    with pytest.raises(TypeError, match="max_events must be an integer"):
        simulate([Body(1.0, 0.0, 0.0)], max_events=1.5)  # type: ignore[arg-type]


@pytest.mark.parametrize("times", [[-1.0], [math.nan], [INF], [[0.0, 1.0]]])
def test_invalid_sample_times_are_refused_naming_times(times: object) -> None:
    run = simulate([Body(1.0, 0.0, 1.0), Body(1.0, 1.0, 0.0)])
    with pytest.raises(ValueError, match=r"^times must be"):
        run.positions(times)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"^times must be"):
        run.velocities(times)  # type: ignore[arg-type]


def test_a_contact_beyond_the_largest_float_time_is_an_error_naming_the_bodies() -> None:
    # 1 m apart closing at 2.2e-313 m/s: they meet at 4.5e312 s, which no float holds.
    bodies = [Body(1.0, 0.0, 0.0, name="left"), Body(1.0, 1.0, -2.2250738585e-313, name="right")]
    with pytest.raises(ContactBeyondFloatRange, match=r"bodies 0 'left' and 1 'right' approach.*"
                       r"about 10\^312\.7 s later.*pass a finite t_end") as caught:
        simulate(bodies)
    assert (caught.value.pair, caught.value.gap) == (0, 1.0)


def test_with_t_end_the_same_bodies_run_exactly_up_to_it() -> None:
    bodies = [Body(1.0, 0.0, 0.0), Body(1.0, 1.0, -2.2250738585e-313)]
    run = simulate(bodies, t_end=1e308)
    assert run.n_events == 0 and run.t_final == 1e308
    x = run.positions([1e308])[0]
    assert x[1] == 1.0 - 2.2250738585e-313 * 1e308  # still a metre minus 2.2e-5 m apart


def test_a_contact_time_that_overflows_after_a_collision_is_caught_too() -> None:
    # The first collision is ordinary; it sends body 1 creeping towards body 2, 1e300 m away.
    bodies = [Body(1.0, 0.0, 1e-300), Body(1.0, 1e-5, 0.0), Body(1.0, 1e300, 0.0)]
    with pytest.raises(ContactBeyondFloatRange, match="bodies 1 and 2"):
        simulate(bodies)


def test_a_run_records_the_restitution_of_every_pair() -> None:
    bodies = [wall(), Body(1.0, 1.0, -1.0), Body(2.0, 2.0, 0.0)]
    assert simulate(bodies, restitution=0.5).restitution == (0.5, 0.5)
    per_pair = simulate(bodies, restitution={(0, 1): 1.0, (1, 2): 0.25})
    assert per_pair.restitution == (1.0, 0.25)
