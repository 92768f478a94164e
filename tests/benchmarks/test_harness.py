"""The benchmark harness works at tiny sizes: repeats, medians, the machine, the references.

No test here asserts a timing: timings depend on the machine. They check that the harness
measures what it says, and that each comparison method gives the answers (and the failures)
that the benchmark page reports.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction
from types import SimpleNamespace

import numpy as np
import pytest

from benchmarks import harness
from benchmarks import problem_a as M
from benchmarks import problem_b as B
from benchmarks.clacks import clacks_count, clacks_loop
from benchmarks.config import PRESETS, preset
from benchmarks.harness import Timing, measure
from benchmarks.machine import describe_machine
from benchmarks.problem_a import exact_velocities, two_body_cases, velocity_errors
from benchmarks.problem_b import bounce_exact

U = 2.0**-53


def _fake_clock(monkeypatch: pytest.MonkeyPatch, seconds_per_call: float
                ) -> tuple[list[int], Callable[[], int]]:
    """A function that takes ``seconds_per_call`` on a clock of the test's own, so the calls
    counted do not depend on the machine's load; returns the calls made and the function."""
    now = [0.0]
    calls: list[int] = []

    def fn() -> int:
        calls.append(1)
        now[0] += seconds_per_call
        return len(calls)

    monkeypatch.setattr(harness, "time", SimpleNamespace(perf_counter=lambda: now[0]))
    return calls, fn


def test_short_calls_add_up_to_a_measurable_repeat_after_a_warm_up(monkeypatch) -> None:
    calls, fn = _fake_clock(monkeypatch, 0.002)
    got = measure(fn, label="short", repeats=2, cases=10)
    per_repeat = math.ceil(harness.REPEAT_AT_LEAST / 0.002)
    assert got.timing.repeats == 2
    assert len(calls) == 1 + 2 * per_repeat  # one warm-up call to judge, then two repeats
    assert got.timing.seconds == pytest.approx((0.002, 0.002))
    assert got.value == len(calls)  # the value of the last call
    assert got.timing.per_case == pytest.approx(0.002 / 10)


def test_a_long_first_call_is_kept_as_the_first_repeat(monkeypatch) -> None:
    calls, fn = _fake_clock(monkeypatch, 2 * harness.WARMUP_BELOW)
    got = measure(fn, label="long", repeats=3)
    assert len(calls) == 3 and got.timing.repeats == 3
    t = got.timing
    assert t.minimum <= t.median <= t.maximum


def test_interleaved_timings_time_every_function_in_each_repeat(monkeypatch) -> None:
    calls, fn = _fake_clock(monkeypatch, 0.1)
    timings = harness.measure_interleaved({"a": fn, "b": fn}, repeats=3, cases=4)
    assert set(timings) == {"a", "b"} and len(calls) == 2 + 2 * 3
    assert all(t.seconds == pytest.approx((0.1,) * 3) and t.cases == 4
               for t in timings.values())


def test_a_timing_needs_at_least_one_repeat() -> None:
    with pytest.raises(ValueError, match="seconds must hold at least one repeat"):
        Timing("empty", ())
    with pytest.raises(ValueError, match="repeats must be >= 1"):
        measure(lambda: None, label="x", repeats=0)


def test_the_machine_is_described_with_cpu_cores_memory_versions_and_load() -> None:
    m = describe_machine()
    assert m.cpu_model and m.logical_cores >= 1 and m.ram_gib > 0
    assert set(m.packages) >= {"numpy", "manim", "sympy", "pymunk", "matplotlib", "av"}
    assert m.python.count(".") == 2
    assert len(m.load_average_at_start) == 3 and all(x >= 0 for x in m.load_average_at_start)


def test_every_preset_is_valid_and_tiny_is_smaller_than_full() -> None:
    assert set(PRESETS) == {"full", "quick", "tiny"}
    assert preset("tiny").n_cases < preset("quick").n_cases < preset("full").n_cases
    assert preset("full").n_cases == 1_000_000
    with pytest.raises(ValueError, match="n_exact must be <= n_cases"):
        preset("tiny", n_exact=10**6)


def test_the_cases_span_the_mass_ratios_and_approach() -> None:
    c = two_body_cases(5000)
    ratio = np.log10(c.m2 / c.m1)
    assert ratio.min() < -5.5 and ratio.max() > 5.5
    assert np.all(c.u1 > c.u2)
    assert (c.e == 0).any() and (c.e == 1).any()
    assert np.allclose(c.gap / (c.u1 - c.u2), c.t_contact)


def test_closed_forms_agree_with_exact_fractions_within_a_few_ulps() -> None:
    cases = two_body_cases(400)
    exact = exact_velocities(cases)
    for method in (M.closed_form_loop, M.naive_numpy, M.fraction_loop):
        v1, v2 = method(cases)
        assert velocity_errors(cases, v1, v2, exact).max() < 8 * U, method.__name__
    v1, v2 = M.fraction_loop(cases)
    # Exact arithmetic rounded once: half a unit in the last place of each velocity, and a
    # velocity after a collision is at most twice the scale |u1| + |u2|.
    assert velocity_errors(cases, v1, v2, exact).max() <= 2 * U


def test_sympy_substitution_gives_the_closed_form() -> None:
    cases = two_body_cases(3)
    v1, v2 = M.sympy_substitution(cases)
    assert velocity_errors(cases, v1, v2, exact_velocities(cases)).max() < 8 * U


def test_the_per_frame_method_sees_every_collision_up_to_a_frame_late() -> None:
    cases = two_body_cases(500)
    got = M.per_frame_euler(cases, 30.0)
    assert not got.missed.any()
    late = got.t_seen - cases.t_contact
    assert late.min() >= 0 and late.max() <= 1 / 30 + 1e-12


def test_pymunk_misses_collisions_that_pass_within_one_step() -> None:
    cases = two_body_cases(40)
    slow = M.pymunk_two_body(cases, 15.0)
    # Within one step of 1/15 s the closing speed carries many pairs further than two radii.
    assert slow.missed.any()
    seen = ~slow.missed
    errors = velocity_errors(cases, slow.v1, slow.v2, exact_velocities(cases))
    assert errors[seen].max() < 1e-9


def test_the_stiff_spring_converges_as_the_step_shrinks_and_cannot_do_e_zero() -> None:
    cases = two_body_cases(300)
    exact = exact_velocities(cases)
    coarse, fine = M.spring_two_body(cases, 1e-4), M.spring_two_body(cases, 1e-5)
    ok = ~(coarse.missed | fine.missed)
    err = [velocity_errors(cases, r.v1, r.v2, exact)[ok].max() for r in (coarse, fine)]
    assert err[1] < err[0] / 3
    assert fine.missed[cases.e == 0].all()


def test_the_exact_bounce_reference_starts_at_sqrt_2h_over_g() -> None:
    ex = bounce_exact(20)
    assert abs(float(ex.t0) - math.sqrt(2 / 9.8)) < 1e-15
    assert ex.apex_heights[0] == Fraction(77, 100) ** 2
    assert ex.impact_times[1] - ex.impact_times[0] == 2 * Fraction(77, 100) * ex.t0


def test_the_bounce_closed_forms_agree_with_the_exact_reference() -> None:
    ex = bounce_exact(20)
    for method in (B.bounce_loop, B.bounce_numpy, B.bounce_fraction, B.bounce_sympy):
        run = method()
        for k in range(20):
            assert abs(Fraction(float(run.impact_times[k])) - ex.impact_times[k]) < 1e-14
            rel = abs(Fraction(float(run.apex_heights[k])) - ex.apex_heights[k]) / \
                ex.apex_heights[k]
            assert rel < 1e-14, (method.__name__, k)


def test_a_naive_frame_updater_lets_the_ball_sink_through_the_floor() -> None:
    run = B.euler_bounce(15.0)
    assert run.final_height < -0.05
    assert run.impacts_seen > 20  # spurious bounces once flights are shorter than a frame


def test_a_too_coarse_spring_step_is_unstable_and_a_fine_one_is_not() -> None:
    assert B.spring_bounce(1e-3).highest_after_first > 1.0
    fine = B.spring_bounce(1e-4)
    assert fine.highest_after_first < 1.0 and fine.impacts_seen >= 20


def test_pymunk_with_a_thin_floor_lets_the_ball_through() -> None:
    assert B.pymunk_bounce(15.0, "segment").final_height < -1.0
    assert B.pymunk_bounce(60.0, "box").final_height > -0.01


@pytest.mark.parametrize("digits, count", [(1, 31), (2, 314), (3, 3141)])
def test_the_clacks_loop_counts_the_digits_of_pi(digits: int, count: int) -> None:
    ratio = 100.0**digits
    run = clacks_loop(1.0, ratio)
    assert run.count == clacks_count(ratio) == count
    energy = 0.5 * run.v_light**2 + 0.5 * ratio * run.v_heavy**2
    assert abs(energy - 0.5 * ratio) / (0.5 * ratio) < 1e-10
    assert 0 <= run.v_light <= run.v_heavy


def test_the_clacks_loop_refuses_to_run_for_ever() -> None:
    with pytest.raises(RuntimeError, match="max_events=10"):
        clacks_loop(1.0, 1e6, max_events=10)
