"""A contact that lasts, as a run: free flight, the spring-dashpot contact, free flight again.

The run is three closed forms joined; these tests check the joins (positions and velocities
continuous), that each piece is the core's own (free flight at u and at the contact's v, the
contact's displacements bit for bit), the momentum at every time (an exact sum of the returned
floats), the squeeze seen from the positions, and the refusals.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples

from collision_core import Body, collide, contact, contact_run
from collision_core.spring_dashpot import RESTITUTION_MIN

EXAMPLES = settings(max_examples=examples(100), deadline=None)
U = 2.0**-53


def _pair(m1: float = 0.5, m2: float = 1.0, u1: float = 0.6, u2: float = 0.0,
          gap: float = 0.12, r1: float = 0.07, r2: float = 0.05) -> list[Body]:
    return [Body(m1, -r1, u1, radius=r1, name="trolley 1"),
            Body(m2, gap + r2, u2, radius=r2, name="trolley 2")]


def test_the_bodies_fly_touch_squeeze_part_and_fly_on_as_the_contact_says() -> None:
    run = contact_run(_pair(), stiffness=200.0, restitution=0.5)
    c = run.contact
    assert c == contact(0.5, 1.0, 0.6, 0.0, stiffness=200.0, restitution=0.5)
    assert run.t_touch == pytest.approx(0.2, rel=4 * U)
    assert run.t_part == run.t_touch + c.duration == run.t_final
    (event,) = run.events
    assert (event.time, event.i, event.j) == (run.t_touch, 0, 1)
    assert (event.u_i, event.u_j, event.v_i, event.v_j) == (0.6, 0.0, c.v1, c.v2)
    assert run.restitution == (0.5,) and run.gravity == 0.0 and run.n_events == 1
    # Before: free flight at u; during: the touch position plus the contact's displacements,
    # bit for bit; after: free flight at the contact's v.
    before = np.linspace(0.0, run.t_touch, 7)
    assert np.array_equal(run.positions(before)[:, 0], -0.07 + 0.6 * before)
    assert np.array_equal(run.velocities(before), np.tile([0.6, 0.0], (7, 1)))
    inside = run.t_touch + np.linspace(0.0, c.duration, 9)[1:-1]
    d1, d2 = c.displacements(inside - run.t_touch)
    at_touch = run.positions([run.t_touch])[0]
    assert np.array_equal(run.positions(inside), np.stack([at_touch[0] + d1, at_touch[1] + d2],
                                                          axis=1))
    after = run.t_part + np.array([0.0, 0.1, 1.0])
    x_part = run.positions([run.t_part])[0]
    assert np.allclose(run.positions(after), x_part + np.outer(after - run.t_part, [c.v1, c.v2]),
                       rtol=0, atol=1e-15)
    assert np.array_equal(run.velocities(after), np.tile([c.v1, c.v2], (3, 1)))
    # The squeeze the positions show is the contact's overlap; none outside the contact.
    x = run.positions(inside)
    gap = (x[:, 1] - 0.05) - (x[:, 0] + 0.07)
    assert np.allclose(-gap, c.overlap(inside - run.t_touch), rtol=0, atol=1e-15)
    assert np.array_equal(run.overlap(inside), c.overlap(inside - run.t_touch))
    assert np.all(run.overlap(before[:-1]) == 0.0)
    # They part still pressed in: the overlap left falls as they separate at v2 - v1 ...
    left = float(c.overlap(c.duration))
    assert left == pytest.approx(2 * c.damping_ratio * 0.5 * 0.6 / c.natural_frequency,
                                 rel=1e-12)
    assert np.allclose(run.overlap(after), np.maximum(left - (c.v2 - c.v1) * (after - run.t_part),
                                                       0.0), rtol=0, atol=1e-16)
    assert run.overlap([run.t_part + 1.0])[0] == 0.0
    # ... and the spring relaxes through its own dashpot (k x + c x' = 0), never reaching
    # into the other body: its squeeze is never less than the overlap.
    assert run.relaxation_time == pytest.approx(c.damping / 200.0)
    late = run.t_part + np.linspace(0.0, 0.1, 51)
    assert np.allclose(run.squeeze(late), left * np.exp(-(late - run.t_part)
                                                        / run.relaxation_time), rtol=1e-12)
    assert np.all(run.squeeze(late) >= run.overlap(late))
    assert np.array_equal(run.squeeze(inside), run.overlap(inside))
    elastic = contact_run(_pair(), stiffness=200.0)
    assert elastic.relaxation_time == 0.0
    assert np.all(elastic.squeeze(elastic.t_part + np.array([0.0, 0.1])) == 0.0)
    assert np.array_equal(run.contact_time([0.0, run.t_part + 1]), [0.0, c.duration])


@EXAMPLES
@given(st.floats(0.01, 100.0), st.floats(0.01, 100.0), st.floats(-5.0, 5.0),
       st.floats(0.01, 10.0), st.floats(1.0, 1e6),
       st.one_of(st.just(1.0), st.floats(RESTITUTION_MIN, 1.0)), st.floats(0.0, 1.0))
def test_the_joins_are_continuous_and_the_momentum_is_the_same_at_every_time(
        m1: float, m2: float, u2: float, closing: float, k: float, e: float,
        gap: float) -> None:
    u1 = u2 + closing
    run = contact_run(_pair(m1, m2, u1, u2, gap=gap), stiffness=k, restitution=e)
    c = run.contact
    for t in (run.t_touch, run.t_part):
        near = np.array([math.nextafter(t, 0.0), t, math.nextafter(t, math.inf)])
        x = run.positions(near)
        scale = abs(x).max() + abs(u1) + abs(u2)
        assert np.all(np.abs(np.diff(x, axis=0)) <= 16 * U * scale)
    # The velocities join: the contact starts at u, within its rounding (16 u of
    # |v_cm| + w <= 2 (|u1| + |u2|)), and ends at its own v1, v2 bit for bit (a dashpot's
    # force jumps at the touch, so an ulp of time later they have moved on by F dt / m).
    start = run.velocities([math.nextafter(run.t_touch, 0.0), run.t_touch])
    assert np.all(np.abs(start[1] - start[0]) <= 32 * U * (abs(u1) + abs(u2)))
    assert [float(w) for w in c.velocities(c.duration)] == [c.v1, c.v2]
    assert run.velocities([run.t_part, run.t_part + 1.0]).tolist() == [[c.v1, c.v2]] * 2
    times = np.concatenate([np.linspace(0.0, run.t_part * 1.5, 40), [run.t_touch, run.t_part]])
    v = run.velocities(times)
    start = Fraction(m1) * Fraction(u1) + Fraction(m2) * Fraction(u2)
    bound = 8 * U * (m1 * abs(u1) + m2 * abs(u2))
    for row in v:
        p = Fraction(m1) * Fraction(float(row[0])) + Fraction(m2) * Fraction(float(row[1]))
        assert abs(float(p - start)) <= bound
    # They leave as collide says.
    assert v[-1] == pytest.approx(collide(m1, m2, u1, u2, e), abs=8 * U * (abs(u1) + abs(u2)))


def test_touching_bodies_start_their_contact_at_once_and_t_end_stops_the_run() -> None:
    run = contact_run(_pair(gap=0.0), stiffness=200.0, t_end=0.05)
    assert run.t_touch == 0.0 and run.t_final == 0.05 and run.t_end == 0.05
    assert run.t_part == run.contact.duration > 0.05  # it stops inside the contact
    assert run.overlap([0.05])[0] > 0.0
    with pytest.raises(ValueError, match=r"^times must be in \[0, t_end=0\.05\] .* got 0\.06 "
                                         r"at index 1$"):
        run.positions([0.0, 0.06])
    with pytest.raises(ValueError, match=r"^times must be finite and >= 0, got -1\.0"):
        contact_run(_pair(), stiffness=200.0).velocities([-1.0])


def test_bad_bodies_are_refused_naming_what_is_wrong() -> None:
    with pytest.raises(ValueError, match=r"^bodies must be in increasing x without overlap, but "
                                         r"'trolley 1' and 'trolley 2' overlap by 0\.01"):
        contact_run(_pair(gap=-0.01), stiffness=200.0)
    with pytest.raises(ValueError, match=r"^bodies\[0\]\.v must be greater than bodies\[1\]\.v "
                                         r"\(body 0 must catch up body 1"):
        contact_run(_pair(u1=0.0), stiffness=200.0)
    with pytest.raises(ValueError, match=r"^bodies\[1\] 'wall' must have a finite mass"):
        contact_run([Body(1.0, 0.0, 1.0), Body(math.inf, 1.0, 0.0, name="wall")],
                    stiffness=200.0)
    with pytest.raises(TypeError, match=r"^bodies must be two Body objects"):
        contact_run(_pair()[:1], stiffness=200.0)
    with pytest.raises(ValueError, match=r"^stiffness must be finite and > 0"):
        contact_run(_pair(), stiffness=0.0)
    with pytest.raises(ValueError, match=r"^restitution must be in \[exp\(-2\), 1\] .* a latch"):
        contact_run(_pair(), stiffness=200.0, restitution=0.0)
    with pytest.raises(ValueError, match=r"^t_end must be finite and >= 0 .* got -1\.0$"):
        contact_run(_pair(), stiffness=200.0, t_end=-1.0)
