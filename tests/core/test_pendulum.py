"""The ballistic pendulum: the rise from energy, the dart's speed from the rise, and the exact
swing along the arc at any amplitude.

The closed forms are checked against exact rationals (the rise and the speed), a 40-digit
evaluation of the same Jacobi-function formulas at the float inputs (mpmath: the rounding the
docstring bounds), an independent integration of the pendulum equation (scipy's solve_ivp at
rtol 1e-12), and the physics they must obey: the pendulum equation itself (mpmath's
derivatives at 40 digits), energy, the circle, the apex where energy puts it, the small-swing
period in the limit.
"""

from __future__ import annotations

import math
import subprocess
import sys
from fractions import Fraction
from typing import Any

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples
from scipy.integrate import solve_ivp

from collision_core import (
    Body,
    Swing,
    ballistic_speed,
    perfectly_inelastic,
    swing,
    swing_height,
    swing_run,
)

EXAMPLES = settings(max_examples=examples(100), deadline=None)
ORACLE_EXAMPLES = settings(max_examples=examples(25), deadline=None)
U = 2.0**-53
# The bounds of Swing's docstring, in units of U.
CLOSED_ULPS = 4
PERIOD_ULPS = 8
MOTION_ULPS = 16  # times (1 + omega0 t)
ENERGY_ULPS = 64  # times (1 + omega0 t)

lengths = st.floats(0.05, 5.0)
gravities = st.sampled_from([9.8, 10.0, 1.62, 24.8])
#: The amplitude as a fraction of the largest (90 degrees), nearly nothing to all of it.
fractions_of_top = st.one_of(st.floats(1e-6, 1.0), st.just(1.0), st.just(0.5))


def _swing(length: float, g: float, fraction: float, sign: float = 1.0) -> Swing:
    return swing(sign * fraction * math.sqrt(2.0 * g * length), length=length, gravity=g)


def _mp_state(s: Swing, t: float) -> tuple[Any, Any, Any, Any, Any]:
    """40 digits of (theta, X, Y, X', Y') by the same formulas, at the float inputs."""
    with mpmath.workdps(40):
        V, L, g = (mpmath.mpf(x) for x in (s.speed, s.length, s.gravity))
        k = abs(V) / (2 * mpmath.sqrt(g * L))
        w = mpmath.sqrt(g / L)
        u = w * mpmath.mpf(t)
        m = k * k
        sn, cn, dn = (mpmath.ellipfun(f, u, m=m) for f in ("sn", "cn", "dn"))
        sign = -1 if V < 0 else 1
        theta = sign * 2 * mpmath.atan2(k * sn, dn)
        H = V * V / (2 * g)
        return (theta, sign * 2 * L * k * sn * dn, H * sn * sn, V * cn * (1 - 2 * m * sn * sn),
                2 * H * w * sn * cn * dn)


def test_the_rise_is_v_squared_over_2g_and_the_darts_speed_comes_back_from_it() -> None:
    # The example of the lesson: 10 g at 300 m/s into 2 kg, g = 9.8 m/s^2.
    V = perfectly_inelastic(0.01, 2.0, 300.0, 0.0)
    H = swing_height(V, 9.8)
    assert Fraction(H) == pytest.approx(Fraction(V) ** 2 / (2 * Fraction(9.8)), rel=4 * U)
    assert round(H, 4) == 0.1137
    assert ballistic_speed(0.01, 2.0, H, 9.8) == pytest.approx(300.0, rel=8 * U)
    # The module's own numbers: 20 g at 15 m/s into 1 kg rise only 4.4 mm.
    assert swing_height(perfectly_inelastic(0.02, 1.0, 15.0, 0.0), 9.8) == pytest.approx(
        0.00441, abs=5e-6)


@EXAMPLES
@given(st.floats(1e-4, 1.0), st.floats(1e-3, 1e4), st.floats(0.1, 1e3), gravities)
def test_ballistic_speed_inverts_the_sticking_and_the_swing(m: float, M: float, v: float,
                                                            g: float) -> None:
    H = swing_height(perfectly_inelastic(m, M, v, 0.0), g)
    assert ballistic_speed(m, M, H, g) == pytest.approx(v, rel=16 * U)


def test_the_swing_solves_the_pendulum_equation_at_40_digits() -> None:
    s = _swing(0.5, 9.8, 0.9)
    with mpmath.workdps(40):
        g, L = mpmath.mpf(s.gravity), mpmath.mpf(s.length)
        for t in (0.0, 0.1, s.t_apex / 3, s.t_apex, 1.3 * s.t_apex, 0.7 * s.period):
            def theta(x: Any) -> Any:
                return _theta_mp(s, x)
            residual = mpmath.diff(theta, mpmath.mpf(t), 2) + g / L * mpmath.sin(theta(t))
            assert abs(residual) < mpmath.mpf(10) ** -25, (t, residual)
        # It leaves the bottom at V / L.
        assert abs(mpmath.diff(lambda x: _theta_mp(s, x), 0) - mpmath.mpf(s.speed) / L) < \
            mpmath.mpf(10) ** -25


def _theta_mp(s: Swing, t: Any) -> Any:
    """The angle by the closed form, at the caller's precision (mpmath.diff raises it)."""
    V, L, g = (mpmath.mpf(x) for x in (s.speed, s.length, s.gravity))
    k = abs(V) / (2 * mpmath.sqrt(g * L))
    sn = mpmath.ellipfun("sn", mpmath.sqrt(g / L) * t, m=k * k)
    dn = mpmath.ellipfun("dn", mpmath.sqrt(g / L) * t, m=k * k)
    return 2 * mpmath.atan2(k * sn, dn)


@pytest.mark.parametrize("fraction", [0.05, 0.5, 0.9, 1.0])
def test_an_integration_of_the_pendulum_equation_follows_the_closed_form(fraction: float) -> None:
    s = _swing(0.5, 9.8, fraction)
    w2 = s.gravity / s.length
    times = np.linspace(0.0, 1.5 * s.period, 121)
    done = solve_ivp(lambda _, y: [y[1], -w2 * math.sin(y[0])], (0.0, times[-1]),
                     [0.0, s.speed / s.length], t_eval=times, rtol=1e-12, atol=1e-14,
                     method="DOP853")
    assert done.success
    theta = done.y[0]
    assert np.max(np.abs(s.angle(times) - theta)) < 1e-9
    assert np.max(np.abs(s.displacement(times) - s.length * np.sin(theta))) < 1e-9
    assert np.max(np.abs(s.rise(times) - s.length * (1 - np.cos(theta)))) < 1e-9
    side, _ = s.velocity(times)
    assert np.max(np.abs(side - s.length * np.cos(theta) * done.y[1])) < 1e-8


@EXAMPLES
@given(lengths, gravities, fractions_of_top, st.sampled_from([1.0, -1.0]), st.floats(0.0, 2.0))
def test_energy_is_kept_on_the_circle_and_the_apex_is_where_energy_puts_it(
        length: float, g: float, fraction: float, sign: float, periods: float) -> None:
    s = _swing(length, g, fraction, sign)
    t = np.array([0.0, s.t_apex, periods * s.period])
    X, Y = s.displacement(t), s.rise(t)
    side, up = s.velocity(t)
    growth = 1.0 + s.angular_frequency * t
    energy = 0.5 * (side**2 + up**2) + g * Y
    assert np.all(np.abs(energy - 0.5 * s.speed**2)
                  <= ENERGY_ULPS * U * growth * 0.5 * s.speed**2 + 1e-300)
    # On the circle of radius L about the pivot (the squares double each error).
    assert np.all(np.abs(X**2 + (length - Y) ** 2 - length**2)
                  <= (2 * MOTION_ULPS + 4) * U * growth * length**2)
    # At the apex: the rise is H (energy), the angle theta_max = arccos(1 - H/L), at rest.
    assert Y[1] == pytest.approx(s.height, abs=MOTION_ULPS * U * growth[1] * length)
    # (L (1 - cos theta_max), written 2 L sin^2(theta_max/2) so as not to cancel.)
    assert s.height == pytest.approx(2 * length * math.sin(s.amplitude / 2) ** 2, rel=1e-12,
                                     abs=1e-300)
    assert abs(side[1]) <= MOTION_ULPS * U * growth[1] * abs(s.speed) + 1e-300
    assert math.copysign(1.0, X[1]) == sign or X[1] == 0.0


def test_the_amplitude_is_computed_not_assumed_small() -> None:
    s = _swing(0.5, 9.8, 1.0)  # the largest: 90 degrees, where sin(theta) = theta is 57 % off
    assert s.amplitude == pytest.approx(math.pi / 2, rel=4 * U)
    lesson = swing(perfectly_inelastic(0.01, 2.0, 300.0, 0.0), length=0.5, gravity=9.8)
    assert math.degrees(lesson.amplitude) == pytest.approx(39.40, abs=0.01)
    # The small-swing period 2 pi sqrt(L/g) is 3.0 % short at that amplitude, exact at none.
    small = 2 * math.pi * math.sqrt(0.5 / 9.8)
    assert lesson.period / small == pytest.approx(1.030, abs=1e-3)
    tiny = _swing(0.5, 9.8, 1e-6)
    assert tiny.period == pytest.approx(small, rel=1e-12)
    assert swing(0.0, length=0.5, gravity=9.8).period == pytest.approx(small, rel=4 * U)


@ORACLE_EXAMPLES
@given(lengths, gravities, fractions_of_top, st.sampled_from([1.0, -1.0]), st.floats(0.0, 2.0))
def test_every_quantity_is_within_its_stated_bound_of_a_40_digit_evaluation(
        length: float, g: float, fraction: float, sign: float, periods: float) -> None:
    s = _swing(length, g, fraction, sign)
    with mpmath.workdps(40):
        V, L, G = (mpmath.mpf(x) for x in (s.speed, s.length, s.gravity))
        k = abs(V) / (2 * mpmath.sqrt(G * L))
        quarter = mpmath.ellipk(k * k) / mpmath.sqrt(G / L)
        for got, want, ulps in ((s.height, V * V / (2 * G), CLOSED_ULPS),
                                (s.amplitude, 2 * mpmath.asin(k), CLOSED_ULPS),
                                (s.modulus, k, CLOSED_ULPS),
                                (s.t_apex, quarter, PERIOD_ULPS),
                                (s.period, 4 * quarter, PERIOD_ULPS)):
            assert abs(mpmath.mpf(got) - want) <= ulps * U * abs(want) + mpmath.mpf(1e-300)
    t = periods * s.period
    theta, X, Y, side, up = _mp_state(s, t)
    side_f, up_f = s.velocity(t)
    bound = MOTION_ULPS * U * (1.0 + s.angular_frequency * t)
    assert abs(mpmath.mpf(float(s.displacement(t))) - X) <= bound * length
    assert abs(mpmath.mpf(float(s.rise(t))) - Y) <= bound * length
    assert abs(mpmath.mpf(float(side_f)) - side) <= bound * abs(s.speed)
    assert abs(mpmath.mpf(float(up_f)) - up) <= bound * abs(s.speed)
    assert abs(mpmath.mpf(float(s.angle(t))) - theta) <= bound


def test_a_swing_higher_than_the_pivots_is_refused_naming_the_speed() -> None:
    top = math.sqrt(2 * 9.8 * 0.5)
    swing(top, length=0.5, gravity=9.8)  # 90 degrees: the strings just stay taut
    with pytest.raises(ValueError, match=r"^speed must be at most sqrt\(2 g length\) = "
                       r"3\.1304951684997055 m/s in size for the strings to stay taut .* got "
                       r"3\.2$"):
        swing(3.2, length=0.5, gravity=9.8)
    with pytest.raises(ValueError, match=r"speed must be at most .* got -3\.2$"):
        swing(-3.2, length=0.5, gravity=9.8)


BAD = [
    ("speed", math.nan, r"^speed must be finite \(a velocity in m/s\), got nan$"),
    ("length", 0.0, r"^length must be finite and > 0 \(the string's length in m\), got 0\.0$"),
    ("length", math.inf, r"^length must be finite and > 0 .* got inf$"),
    ("gravity", -9.8, r"^gravity must be finite and > 0 \(an acceleration in m/s\^2\), got "
     r"-9\.8$"),
]


@pytest.mark.parametrize(("name", "value", "message"), BAD,
                         ids=[f"{n}={v!r}" for n, v, _ in BAD])
def test_a_bad_value_is_refused_naming_the_parameter(name: str, value: float, message: str
                                                     ) -> None:
    args = {"speed": 1.0, "length": 0.5, "gravity": 9.8, name: value}
    with pytest.raises(ValueError, match=message):
        swing(args.pop("speed"), **args)


def test_the_rise_and_speed_refuse_bad_values_naming_them() -> None:
    with pytest.raises(ValueError, match=r"^gravity must be finite and > 0"):
        swing_height(1.0, 0.0)
    with pytest.raises(TypeError, match=r"^speed must be a real number, got str"):
        swing_height("fast", 9.8)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"^m must be finite and > 0 \(the dart's mass in kg\)"):
        ballistic_speed(0.0, 1.0, 0.1, 9.8)
    with pytest.raises(ValueError, match=r"^height must be finite and >= 0 .* got -0\.1$"):
        ballistic_speed(0.01, 1.0, -0.1, 9.8)
    with pytest.raises(ValueError, match=r"^t must be a time in s, finite and >= 0 .* got -1\.0$"):
        _swing(0.5, 9.8, 0.5).rise([0.0, -1.0])


def _pair(v: float = 300.0) -> list[Body]:
    return [Body(0.01, -0.05, v, radius=0.05, name="dart"),
            Body(2.0, 0.1, 0.0, radius=0.1, name="block")]


def test_a_swing_run_sticks_at_the_start_and_the_pair_swings_as_one() -> None:
    run = swing_run(_pair(), length=0.5, gravity=9.8, t_end=2.0)
    V = perfectly_inelastic(0.01, 2.0, 300.0, 0.0)
    (event,) = run.events
    assert (event.time, event.i, event.j, event.u_i, event.u_j) == (0.0, 0, 1, 300.0, 0.0)
    assert event.v_i == event.v_j == V == run.swing.speed
    assert run.restitution == (0.0,) and run.n_events == 1 and run.t_final == 2.0
    assert list(run.event_times) == [0.0]
    times = np.linspace(0.0, 2.0, 41)
    x, v = run.positions(times), run.velocities(times)
    # Stuck: always touching, one velocity; the momentum after is m v before.
    assert np.all(x[:, 1] - x[:, 0] == pytest.approx(0.15, abs=1e-15))
    assert np.array_equal(v[:, 0], v[:, 1])
    assert (0.01 + 2.0) * v[0, 0] == pytest.approx(0.01 * 300.0, rel=4 * U)
    assert np.allclose(x[:, 1] - 0.1, run.swing.displacement(times), rtol=0, atol=1e-16)
    assert np.array_equal(run.rises(times), run.swing.rise(times))
    with pytest.raises(ValueError, match=r"^times must be in \[0, t_end=2\.0\]"):
        run.positions([2.5])


def test_a_swing_run_refuses_bodies_that_do_not_touch_or_do_not_meet() -> None:
    dart, block = _pair()
    with pytest.raises(ValueError, match=r"^bodies must touch at t = 0 .* 0\.0099999\d* m apart"):
        swing_run([dart, Body(2.0, 0.11, 0.0, radius=0.1)], length=0.5, gravity=9.8)
    with pytest.raises(ValueError, match=r"^bodies\[0\]\.v must be greater than bodies\[1\]\.v"):
        swing_run([Body(0.01, -0.05, 0.0, radius=0.05), block], length=0.5, gravity=9.8)
    with pytest.raises(TypeError, match=r"^bodies must be two Body objects"):
        swing_run([dart], length=0.5, gravity=9.8)
    with pytest.raises(ValueError, match=r"^speed must be at most"):
        swing_run(_pair(1000.0), length=0.5, gravity=9.8)


def test_the_rise_and_the_speed_need_no_scipy() -> None:
    code = ("import sys, collision_core as c\n"
            "c.ballistic_speed(0.01, 2.0, c.swing_height(1.49, 9.8), 9.8)\n"
            "print('scipy' in sys.modules)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=False, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
