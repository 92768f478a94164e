"""Stress tests of the event-driven simulator: long runs, coming to rest, random systems.

Bounds are stated per test from the two-body error analysis in ``collide``'s docstring: each
collision keeps momentum within ``16 u P`` (``P = m_i |u_i| + m_j |u_j|``) and, at ``e = 1``,
kinetic energy within ``96 u K`` (``K`` the pair's kinetic energy), ``u = 2**-53``. A run's
errors are at most the sum of its collisions' (the motion between collisions is exact), plus
the rounding of the final sums. Every test also records its worst observed error (see
``conftest.py``).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from collision_core import (
    Body,
    ContactBeyondFloatRange,
    MaxEventsExceeded,
    Run,
    bounce_totals,
    simulate,
)

STRESS = settings.get_profile("collision_core.stress")
# Many-body runs cost ~1000 times a single collision: a quarter of the examples keeps the suite
# fast and still searches widely when COLLISION_STRESS_EXAMPLES is raised.
MANY_BODY = settings(STRESS, max_examples=max(1, STRESS.max_examples // 4))

U = 2.0**-53
EPS = 2.0**-52
INF = math.inf
MOMENTUM_ULPS = 16
KINETIC_ENERGY_ULPS = 96
# rest_speed defaults to 1e-9 of the speed scale, so a bouncing ball makes about
# log(1e-9)/log(e) bounces before the rest of the series is summed in closed form.
REST_FRACTION = 1e-9
ZENO_RELATIVE_BOUND = 1e-9  # the target for the closed-form rest time


def kinetic_energy(run: Run, times: np.ndarray) -> np.ndarray:
    mass = np.array([b.mass for b in run.bodies])
    finite = np.isfinite(mass)
    v = run.velocities(times)[:, finite]
    return 0.5 * np.sum(mass[finite] * v * v, axis=1)


def min_gap(run: Run, times: np.ndarray) -> tuple[float, float]:
    """The smallest gap between neighbours at ``times`` (m), and the overlap that rounding
    allows (m): 16 ulp of the positions (the contact tolerance, twice), and 4 ulp of the
    time times the fastest speed (a collision time is a float of that resolution)."""
    radius = np.array([b.radius for b in run.bodies])
    x = run.positions(times)
    gaps = (x[:, 1:] - radius[1:]) - (x[:, :-1] + radius[:-1])
    speeds = [abs(b.v) for b in run.bodies] + [
        max(abs(ev.u_i), abs(ev.u_j), abs(ev.v_i), abs(ev.v_j)) for ev in run.events]
    top_speed = max(speeds) + run.gravity * float(np.max(times))
    allowed = 16 * EPS * float(np.max(np.abs(x) + radius)) + (
        4 * EPS * float(np.max(times)) * top_speed)
    return (float(gaps.min()) if gaps.size else INF), allowed


#: The smallest subnormal float: below the normal range a rounding is off by half of it, not by
#: u relative (velocities, momenta and energies of bodies creeping at 1e-310 m/s).
SUBNORMAL = 2.0**-1074
#: Roundings per collision that may fall below the normal range, per body (collide's weights
#: times speeds, v_cm and the two final operations).
SUBNORMAL_ROUNDINGS = 6


def elastic_error_bounds(run: Run) -> tuple[float, float]:
    """Sum over the run's collisions of collide's momentum and energy error bounds."""
    mass = [b.mass for b in run.bodies]
    momentum = energy = 0.0
    for ev in run.events:
        mi, mj = mass[ev.i], mass[ev.j]
        momentum += MOMENTUM_ULPS * U * (mi * abs(ev.u_i) + mj * abs(ev.u_j))
        momentum += SUBNORMAL_ROUNDINGS * SUBNORMAL * (mi + mj)
        energy += KINETIC_ENERGY_ULPS * U * 0.5 * (mi * ev.u_i**2 + mj * ev.u_j**2)
        energy += SUBNORMAL_ROUNDINGS * SUBNORMAL * (
            mi * (abs(ev.u_i) + abs(ev.v_i)) + mj * (abs(ev.u_j) + abs(ev.v_j)))
    return 1.01 * momentum, 1.01 * energy


def run_to_the_end(bodies: list[Body], **kwargs: object) -> Run | None:
    """``simulate(bodies)`` until nothing collides; None when a contact lies beyond the float
    range (the documented ContactBeyondFloatRange), after checking what the error says."""
    try:
        return simulate(bodies, **kwargs)  # type: ignore[arg-type]
    except ContactBeyondFloatRange as far:
        # The pair it names approaches, and gap / speed is no float time.
        assert far.closing_speed > 0.0
        assert far.gap > 0.0 and far.gap / far.closing_speed == INF
        assert far.time + far.gap / far.closing_speed == INF
        return None


# --- 100 bodies between two walls, 10^5 collisions at e = 1 -----------------------------------

N_BODIES = 100
N_EVENTS = 100_000


def hundred_bodies_between_walls() -> list[Body]:
    rng = np.random.default_rng(2024)
    mass = 10.0 ** rng.uniform(-1.0, 1.0, N_BODIES)
    speed = rng.uniform(-1.0, 1.0, N_BODIES)
    x = np.cumsum(rng.uniform(0.3, 1.0, N_BODIES))
    inner = [Body(float(mass[k]), float(x[k]), float(speed[k]), radius=0.1)
             for k in range(N_BODIES)]
    return [Body(INF, 0.0, 0.0, name="left wall"), *inner,
            Body(INF, float(x[-1]) + 1.0, 0.0, name="right wall")]


def test_a_hundred_elastic_bodies_between_walls_keep_their_energy_for_1e5_collisions(
    worst_case,
) -> None:
    bodies = hundred_bodies_between_walls()
    try:
        simulate(bodies, max_events=N_EVENTS)
    except MaxEventsExceeded as stopped:
        t_end = stopped.time  # the time of the 10^5-th collision
    else:
        raise AssertionError("an elastic gas between walls never stops colliding")
    run = simulate(bodies, t_end=t_end, max_events=N_EVENTS)
    assert run.n_events == N_EVENTS
    times = np.concatenate([np.linspace(0.0, run.t_final, 2001), run.event_times[::50]])
    energy = kinetic_energy(run, times)
    drift = float(np.max(np.abs(energy - energy[0])) / energy[0])
    # Each collision within 96 u of the pair's energy <= the total, so n collisions within
    # 96 u n of it; the sum over 100 bodies adds 100 u.
    bound = (KINETIC_ENERGY_ULPS * N_EVENTS + N_BODIES) * U
    worst_case.record("simulate 100 bodies, 1e5 collisions: energy drift", drift, bound=bound,
                      unit="relative", inputs={"bodies": N_BODIES, "events": N_EVENTS})
    assert drift <= bound
    gap, allowed = min_gap(run, times)
    assert gap >= -allowed


# --- Zeno: a bouncing ball ends at the closed-form time ---------------------------------------

@MANY_BODY
@given(
    h=st.floats(1e-3, 1e3),
    e=st.floats(0.01, 0.98),
    g=st.floats(1.0, 30.0),
    floor=st.sampled_from([0.0, 1.0, -250.0, 1e3]),
    radius=st.sampled_from([0.0, 0.05]),
)
@example(h=1.0, e=0.7746, g=9.8, floor=0.0, radius=0.0)  # the module's 100 cm -> 60 cm ball
@example(h=1.0, e=0.999, g=9.8, floor=0.0, radius=0.0)  # ~2e4 bounces before the sum
def test_a_bouncing_ball_comes_to_rest_at_the_closed_form_time(
    h: float, e: float, g: float, floor: float, radius: float, worst_case
) -> None:
    x = floor + radius + h
    drop = x - radius - floor  # the height actually represented in floats
    assume(drop > 0.0)
    run = simulate([Body(INF, floor, 0.0), Body(1.0, x, 0.0, radius=radius)], restitution=e,
                   gravity=g)
    expected, _ = bounce_totals(drop, e, g)
    error = abs(run.t_final - expected) / expected
    worst_case.record("simulate Zeno bouncing: rest time vs bounce_totals", error,
                      bound=ZENO_RELATIVE_BOUND, unit="relative",
                      inputs={"h": h, "e": e, "g": g, "floor": floor})
    assert error <= ZENO_RELATIVE_BOUND
    assert run.n_events <= math.ceil(math.log(REST_FRACTION) / math.log(e)) + 2
    resting = run.positions([run.t_final, 2 * run.t_final])[:, 1]
    np.testing.assert_array_equal(resting, [floor + radius] * 2)


# --- Random small systems --------------------------------------------------------------------

@st.composite
def free_systems(draw: st.DrawFn, *, n_max: int = 6) -> list[Body]:
    """2..n_max finite bodies in increasing x, some touching, at mass ratios up to 1e6."""
    n = draw(st.integers(2, n_max))
    bodies = []
    x = 0.0
    for _ in range(n):
        radius = draw(st.sampled_from([0.0, 0.1, 0.5]))
        x += radius + draw(st.one_of(st.just(0.0), st.floats(0.0, 2.0)))
        bodies.append(Body(10.0 ** draw(st.floats(-3.0, 3.0)), x,
                           draw(st.floats(-10.0, 10.0)), radius=radius))
        x += radius
    return bodies


@MANY_BODY
@given(bodies=free_systems())
@example(bodies=[Body(1.0, 0.0, 1.0), Body(1e6, 1.0, 0.0), Body(1.0, 2.0, -1.0)])  # 3000 clacks
# A newcomer's run found these: they meet at t = 4.5e312 s, which no float holds.
@example(bodies=[Body(1.0, 0.0, 0.0), Body(1.0, 1.0, -2.2250738585e-313)])
@example(bodies=[Body(1.0, 0.0, 1e-300), Body(2.0, 1e-5, -1e-300), Body(1.0, 1e300, 0.0)])
# Creeping bodies: their collisions round below the normal range.
@example(bodies=[Body(1.0, 0.0, 1e-310), Body(3.0, 1e-300, 0.0), Body(1.0, 1e-299, -1e-311)])
def test_random_elastic_systems_keep_momentum_and_energy(bodies: list[Body], worst_case) -> None:
    run = run_to_the_end(bodies)  # elastic bodies in free space collide finitely often
    if run is None:
        return
    times = np.array([0.0, run.t_final, run.t_final + 1.0])
    mass = np.array([b.mass for b in bodies])
    v = run.velocities(times)
    momentum_bound, energy_bound = elastic_error_bounds(run)
    scale_p = float(np.sum(mass * np.abs(v[0])))
    momentum_error = float(np.max(np.abs(v @ mass - v[0] @ mass)))
    momentum_bound += len(bodies) * U * float(np.max(np.abs(v) @ mass))
    energy = kinetic_energy(run, times)
    energy_error = float(np.max(np.abs(energy - energy[0])))
    energy_bound += 2 * len(bodies) * U * float(np.max(energy))
    if scale_p > 0.0:  # else nothing moves and both errors must be 0
        worst_case.record("simulate random elastic systems: momentum", momentum_error / scale_p,
                          bound=momentum_bound / scale_p, unit="of sum m|u|",
                          inputs=[(b.mass, b.x, b.v, b.radius) for b in bodies])
    if energy[0] > 0.0:  # speeds whose squares underflow carry no energy to compare with
        worst_case.record("simulate random elastic systems: energy", energy_error / energy[0],
                          bound=energy_bound / energy[0], unit="relative",
                          inputs=[(b.mass, b.x, b.v, b.radius) for b in bodies])
    assert momentum_error <= momentum_bound
    assert energy_error <= energy_bound
    # Nothing collides after t_final: the velocities are sorted along the line.
    assert np.all(np.diff(v[1]) >= 0.0)


@MANY_BODY
@given(bodies=free_systems(), e=st.one_of(st.just(0.0), st.floats(0.0, 0.95)))
@example(bodies=[Body(1.0, -1.0, 1.0), Body(0.01, 0.3, 0.0), Body(1.0, 1.0, -1.0)], e=0.1)
def test_random_inelastic_systems_come_to_an_end_keeping_momentum(
    bodies: list[Body], e: float, worst_case
) -> None:
    run = run_to_the_end(bodies, restitution=e)
    if run is None:
        return
    times = np.array([0.0, run.t_final, run.t_final + 1.0])
    mass = np.array([b.mass for b in bodies])
    v = run.velocities(times)
    scale_p = float(np.max(np.abs(v) @ mass))
    # Collisions and clusters alike keep momentum to a few ulp of the momentum scale each.
    bound = (MOMENTUM_ULPS * run.n_events + 4 * len(bodies)) * U * scale_p + (
        SUBNORMAL_ROUNDINGS * SUBNORMAL * run.n_events * float(np.sum(mass)))
    error = float(np.max(np.abs(v @ mass - v[0] @ mass)))
    if scale_p > 0.0:
        worst_case.record("simulate random inelastic systems: momentum", error / scale_p,
                          bound=bound / scale_p, unit="of sum m|v|",
                          inputs=([(b.mass, b.x, b.v, b.radius) for b in bodies], e))
    assert error <= bound
    energy = kinetic_energy(run, times)
    assert energy[1] <= energy[0] * (1 + 1e-12)
    assert np.all(np.diff(v[1]) >= 0.0)


@MANY_BODY
@given(
    bodies=free_systems(n_max=5),
    e=st.one_of(st.sampled_from([0.0, 1.0]), st.floats(0.0, 1.0)),
    g=st.sampled_from([0.0, 9.8]),
)
def test_bodies_between_walls_never_overlap(
    bodies: list[Body], e: float, g: float, worst_case
) -> None:
    top = bodies[-1].x + bodies[-1].radius + 1.0
    chain = [Body(INF, -1.0, 0.0), *bodies, Body(INF, top, 0.0)]
    try:
        run = simulate(chain, restitution=e, gravity=g, t_end=5.0, max_events=20_000)
    except MaxEventsExceeded:
        assume(False)  # a dense gas that the event bound cuts short is not what is tested here
        raise
    times = np.concatenate([np.linspace(0.0, run.t_final, 2001), run.event_times])
    gap, allowed = min_gap(run, times)
    worst_case.record("simulate bodies between walls: overlap", max(-gap, 0.0) / allowed,
                      bound=1.0, unit="of rounding", inputs=(chain, e, g))
    assert gap >= -allowed


@settings(STRESS, max_examples=max(1, STRESS.max_examples // 8))  # up to 1e5 collisions each
@given(bodies=free_systems(n_max=4), e=st.one_of(st.just(0.0), st.floats(0.0, 0.9)))
@example(  # a light ball under a heavy one: contacts that cycle at one instant, stuck
    bodies=[Body(0.001, 0.0, 0.0), Body(10.0, 0.0, -3.0), Body(1.0, 1.0, 0.0)], e=0.5)
def test_inelastic_bodies_dropped_on_a_floor_all_come_to_rest_on_it(
    bodies: list[Body], e: float
) -> None:
    shift = 0.2 - bodies[0].x + bodies[0].radius  # all above a floor at 0.2 m
    chain = [Body(INF, 0.2, 0.0),
             *(Body(b.mass, b.x + shift, b.v, radius=b.radius) for b in bodies)]
    run = simulate(chain, restitution=e, gravity=9.8, max_events=1_000_000)
    later = np.array([run.t_final, run.t_final + 1.0])
    np.testing.assert_array_equal(run.velocities(later), 0.0)
    _, allowed = min_gap(run, later)
    radius = np.array([b.radius for b in chain])
    x = run.positions(later)
    stacked = (x[:, 1:] - radius[1:]) - (x[:, :-1] + radius[:-1])
    assert np.all(np.abs(stacked) <= allowed), "every body rests on the one below"
