"""Every invalid input raises an error that names the parameter, the value and what is allowed.

The table below gives each public function valid arguments; each parameter is then replaced in
turn by each bad value of its kind, and the error must start with "<name> must" and show the
value. Nothing may be clamped: the error is raised, never a number returned.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction
from typing import Any

import numpy as np
import pytest

from collision_core import (
    BounceSchedule,
    average_force,
    bounce_schedule,
    bounce_totals,
    collide,
    energy_transfer_fraction,
    fractional_energy_loss,
    impulse,
    kinetic_energy,
    kinetic_energy_lost,
    landing_speed,
    momentum,
    perfectly_inelastic,
    rebound_height,
    restitution,
    restitution_from_heights,
)
from collision_core._validate import (
    check_count,
    check_mass,
    check_masses_pair,
    check_nonnegative,
    check_positive,
    check_restitution,
    check_velocity,
)

NAN, INF = math.nan, math.inf

# Valid arguments of every public function.
VALID: dict[Callable[..., Any], dict[str, Any]] = {
    collide: {"m1": 1.0, "m2": 2.0, "u1": 1.0, "u2": 0.0, "e": 0.5},
    perfectly_inelastic: {"m1": 1.0, "m2": 2.0, "u1": 1.0, "u2": 0.0},
    kinetic_energy_lost: {"m1": 1.0, "m2": 2.0, "u1": 1.0, "u2": 0.0, "e": 0.5},
    energy_transfer_fraction: {"m1": 1.0, "m2": 2.0},
    fractional_energy_loss: {"m1": 1.0, "m2": 2.0, "u1": 1.0, "u2": 0.0, "e": 0.5},
    restitution: {"u1": 1.0, "u2": 0.0, "v1": 0.0, "v2": 1.0},
    momentum: {"m": 1.0, "v": 2.0},
    kinetic_energy: {"m": 1.0, "v": 2.0},
    impulse: {"m": 50.0, "u": -10.0, "v": 0.0},
    average_force: {"m": 50.0, "u": -10.0, "v": 0.0, "dt": 0.1},
    landing_speed: {"h": 5.0, "g": 10.0},
    restitution_from_heights: {"h": 1.0, "h_rebound": 0.6},
    rebound_height: {"h": 1.0, "e": 0.5, "n": 2},
    # The module's 5 m drop at g = 10 m/s^2: a first fall of 1 s, so every figure is rational.
    bounce_schedule: {"h": 5.0, "e": 0.5, "g": 10.0, "n": 3},
    bounce_totals: {"h": 5.0, "e": 0.5, "g": 10.0},
}

#: What each function returns for its VALID arguments, worked by hand from its documented
#: formula: exact values (a square root ``("sqrt", q)`` where the result is irrational). Every
#: float argument above is exact in binary but 0.1 and 0.6: 500 / fl(0.1) and sqrt(fl(0.6)) round
#: to the same floats as 500 / (1/10) and sqrt(3/5).
RESULTS: dict[Callable[..., Any], Any] = {
    # v_cm = 1/3 of 1 m/s; v1 = (3/2) v_cm - (1/2) u1 = 0, v2 = (3/2) v_cm - (1/2) u2 = 1/2.
    collide: (Fraction(0), Fraction(1, 2)),
    perfectly_inelastic: Fraction(1, 3),  # (1 * 1 + 2 * 0) / 3
    kinetic_energy_lost: Fraction(1, 4),  # mu (1 - e^2) (u1 - u2)^2 / 2 = (2/3)(3/4)(1)/2
    energy_transfer_fraction: Fraction(8, 9),  # 4 m1 m2 / (m1 + m2)^2
    fractional_energy_loss: Fraction(1, 2),  # 1/4 J lost of 1/2 J
    restitution: Fraction(1),  # (v2 - v1) / (u1 - u2)
    momentum: Fraction(2),
    kinetic_energy: Fraction(2),  # 1 * 2^2 / 2
    impulse: Fraction(500),  # 50 (0 - (-10)): the module's jumper
    average_force: Fraction(5000),  # 500 N s over 0.1 s: "+5000 N" in its docstring
    landing_speed: Fraction(10),  # sqrt(2 * 10 * 5): "10 m/s" in its docstring
    restitution_from_heights: ("sqrt", Fraction(3, 5)),  # "0.7746" in its docstring
    rebound_height: Fraction(1, 16),  # e^(2n) h = (1/2)^4
    # t0 = sqrt(2 h / g) = 1 s, v0 = 10 m/s; T_k = t0 (1 + 2 e + ... + 2 e^(k-1)).
    bounce_schedule: {
        "impact_times": [Fraction(1), Fraction(2), Fraction(5, 2)],
        "impact_speeds": [Fraction(10), Fraction(5), Fraction(5, 2)],
        "rebound_speeds": [Fraction(5), Fraction(5, 2), Fraction(5, 4)],
        "apex_times": [Fraction(3, 2), Fraction(9, 4), Fraction(21, 8)],
        "apex_heights": [Fraction(5, 4), Fraction(5, 16), Fraction(5, 64)],
    },
    # t0 (1 + e)/(1 - e) = 3 s; h (1 + e^2)/(1 - e^2) = 5 (5/4)/(3/4) = 25/3 m.
    bounce_totals: (Fraction(3), Fraction(25, 3)),
}
#: The functions whose docstrings promise an exact Fraction for Fraction arguments.
EXACT = [collide, perfectly_inelastic, kinetic_energy_lost, energy_transfer_fraction,
         fractional_energy_loss, restitution, momentum, kinetic_energy, impulse, average_force,
         rebound_height]

# What each parameter is, by name, and (kind -> bad values, the words the message must use).
KIND_OF = {
    "m1": "mass", "m2": "mass", "m": "finite mass",
    "u1": "velocity", "u2": "velocity", "v1": "velocity", "v2": "velocity",
    "u": "velocity", "v": "velocity",
    "e": "restitution",
    "h": "positive", "g": "positive", "dt": "positive",
    "h_rebound": "non-negative",
    "n": "count",
}  # fmt: skip
BAD: dict[str, tuple[list[Any], str]] = {
    "mass": ([0.0, -1.0, NAN, -INF], "must be > 0 (a mass in kg; use math.inf for a fixed wall)"),
    "finite mass": ([0.0, -1.0, NAN, INF], "must be finite and > 0 (a mass in kg)"),
    "velocity": ([INF, -INF, NAN], "must be finite (a velocity in m/s)"),
    "restitution": ([-0.1, 1.2, NAN, INF, -INF], "must be in [0, 1]"),
    "positive": ([0.0, -1.0, NAN, INF, -INF], "must be finite and > 0"),
    "non-negative": ([-0.1, NAN, INF], "must be finite and >= 0"),
    "count": ([-1], "must be an integer >= 0"),
}


def _cases() -> list[Any]:
    cases = []
    for function, valid in VALID.items():
        for name in valid:
            values, words = BAD[KIND_OF[name]]
            for value in values:
                cases.append(
                    pytest.param(
                        function, name, value, words, id=f"{function.__name__}-{name}={value}"
                    )
                )
    return cases


@pytest.mark.parametrize(("function", "name", "value", "words"), _cases())
def test_a_bad_value_is_refused_with_a_message_naming_the_parameter_and_the_value(
    function: Callable[..., Any], name: str, value: Any, words: str
) -> None:
    arguments = {**VALID[function], name: value}
    with pytest.raises(ValueError) as raised:
        function(**arguments)
    message = str(raised.value)
    assert message.startswith(f"{name} {words}"), message
    assert f"got {value!r}" in message, message


@pytest.mark.parametrize("function", [f for f, valid in VALID.items() if "m2" in valid])
def test_two_infinite_masses_are_refused(function: Callable[..., Any]) -> None:
    with pytest.raises(
        ValueError, match=r"^m1 and m2 cannot both be infinite .* got m1=inf, m2=inf"
    ):
        function(**{**VALID[function], "m1": INF, "m2": INF})


def _nearest_float(exact: Any) -> float:
    """The float nearest ``exact`` (a Fraction, or ``("sqrt", q)``: the square root of one)."""
    if isinstance(exact, Fraction):
        return float(exact)  # correctly rounded
    _, q = exact
    x = math.sqrt(float(q))
    # x is the nearest float to sqrt(q) when sqrt(q) lies within half a unit in the last place
    # of it: checked on the squares, in exact arithmetic.
    half = Fraction(math.ulp(x)) / 2
    assert (Fraction(x) - half) ** 2 <= q <= (Fraction(x) + half) ** 2
    return x


def _as_floats(result: Any) -> Any:
    """A result's numbers (a float, a tuple, or a schedule's arrays), each checked to be a float."""
    if isinstance(result, BounceSchedule):
        for name in RESULTS[bounce_schedule]:
            assert getattr(result, name).dtype == np.float64
        return {name: list(getattr(result, name)) for name in RESULTS[bounce_schedule]}
    if isinstance(result, tuple):
        return tuple(_as_floats(x) for x in result)
    assert type(result) is float, type(result)
    return result


def _nearest_floats(exact: Any) -> Any:
    if isinstance(exact, dict):
        return {name: [_nearest_float(x) for x in values] for name, values in exact.items()}
    if isinstance(exact, tuple) and exact[0] != "sqrt":
        return tuple(_nearest_float(x) for x in exact)
    return _nearest_float(exact)


@pytest.mark.parametrize("function", list(VALID))
def test_valid_arguments_give_the_documented_result_as_the_nearest_float(
    function: Callable[..., Any]
) -> None:
    assert set(RESULTS) == set(VALID)
    assert _as_floats(function(**VALID[function])) == _nearest_floats(RESULTS[function])


@pytest.mark.parametrize("function", EXACT)
def test_valid_arguments_as_fractions_give_the_exact_result(function: Callable[..., Any]) -> None:
    exact = {name: value if name == "n" else Fraction(str(value))
             for name, value in VALID[function].items()}
    result = function(**exact)
    assert result == RESULTS[function]
    assert all(type(x) is Fraction for x in (result if isinstance(result, tuple) else (result,)))


def test_the_messages_read_as_the_issue_asks() -> None:
    with pytest.raises(ValueError) as raised:
        collide(1.0, 1.0, 1.0, 0.0, e=1.2)
    assert str(raised.value) == "e must be in [0, 1], got 1.2"
    with pytest.raises(ValueError) as raised:
        collide(-1.0, 1.0, 1.0, 0.0)
    assert str(raised.value) == (
        "m1 must be > 0 (a mass in kg; use math.inf for a fixed wall), got -1.0"
    )


def test_an_array_message_shows_the_first_bad_element_and_its_index() -> None:
    with pytest.raises(ValueError, match=r"^m2 must be > 0 .*, got -2\.0 at index 1$"):
        collide(1.0, np.array([1.0, -2.0, -3.0]), 1.0, 0.0)
    with pytest.raises(ValueError, match=r"^u1 must be finite .*, got nan at index \(1, 0\)$"):
        collide(1.0, 1.0, np.array([[1.0, 2.0], [NAN, 1.0]]), 0.0)
    with pytest.raises(ValueError, match=r"^e must be in \[0, 1\], got 1\.5 at index 2$"):
        collide(1.0, 1.0, 1.0, 0.0, e=[0.0, 1.0, 1.5])
    with pytest.raises(ValueError, match=r"got m1=inf, m2=inf at index 1$"):
        collide(np.array([1.0, INF]), INF, 1.0, 0.0)


def test_fractions_are_checked_exactly_and_shown_as_fractions() -> None:
    with pytest.raises(ValueError, match=r"^e must be in \[0, 1\], got 6/5$"):
        collide(Fraction(1), Fraction(1), Fraction(1), Fraction(0), Fraction(6, 5))
    with pytest.raises(ValueError, match=r"got -1/3 at index 1$"):
        check_mass("m", np.array([Fraction(1, 2), Fraction(-1, 3)], dtype=object))
    # 1 + 2**-60 is above 1 although it rounds to 1.0 as a float: the check must not round.
    with pytest.raises(ValueError, match=r"^e must be in"):
        check_restitution("e", 1 + Fraction(1, 2**60))


def test_a_non_number_is_a_type_error_naming_the_parameter() -> None:
    with pytest.raises(TypeError, match=r"^m1 must be a real number"):
        collide("1", 1.0, 1.0, 0.0)  # type: ignore[call-overload]
    with pytest.raises(TypeError, match=r"^u1 must be a real number"):
        collide(1.0, 1.0, None, 0.0)  # type: ignore[call-overload]
    with pytest.raises(TypeError, match=r"^e must be a real number, got the bool True"):
        collide(1.0, 1.0, 1.0, 0.0, True)
    with pytest.raises(TypeError, match=r"^m must be a real number or an array of real numbers"):
        check_mass("m", np.array(["a"]))


def test_equal_velocities_leave_restitution_undefined() -> None:
    with pytest.raises(ValueError, match=r"^u1 - u2 must be non-zero .* got u1 == u2$"):
        restitution(2.0, 2.0, 1.0, 3.0)
    with pytest.raises(ValueError, match=r"got u1 == u2 at index 1$"):
        restitution(np.array([1.0, 2.0]), 2.0, 0.0, 1.0)


def test_bodies_both_at_rest_leave_the_fractional_loss_undefined() -> None:
    with pytest.raises(ValueError, match=r"^u1 and u2 must not both be 0 .* got u1 = u2 = 0$"):
        fractional_energy_loss(1.0, 2.0, 0.0, 0.0)


def test_a_rebound_above_the_drop_height_is_refused() -> None:
    with pytest.raises(
        ValueError, match=r"^h_rebound must be <= h .* got h_rebound=1\.2 with h=1\.0$"
    ):
        restitution_from_heights(1.0, 1.2)
    with pytest.raises(ValueError, match=r"h_rebound=3\.0 with h=2\.0 at index 1$"):
        restitution_from_heights(np.array([1.0, 2.0]), np.array([0.5, 3.0]))


def test_bounce_counts_must_be_integers() -> None:
    with pytest.raises(TypeError, match=r"^n must be an integer >= 0, got float 2\.0"):
        rebound_height(1.0, 0.5, 2.0)
    with pytest.raises(TypeError, match=r"^n must be an integer >= 0, got bool True"):
        bounce_schedule(1.0, 0.5, 9.8, True)
    with pytest.raises(ValueError, match=r"^n must be an integer >= 0, got -2 at index 1$"):
        rebound_height(1.0, 0.5, np.array([1, -2]))
    with pytest.raises(TypeError, match=r"^n must be an integer or an integer array"):
        rebound_height(1.0, 0.5, np.array([1.5]))


def test_a_schedule_takes_single_numbers() -> None:
    with pytest.raises(
        TypeError, match=r"^h must be a single number here, got an array of shape \(2,\)"
    ):
        bounce_schedule(np.array([1.0, 2.0]), 0.5, 9.8, 3)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"^e must be a single number"):
        bounce_totals(1.0, np.array([0.5]), 9.8)  # type: ignore[arg-type]


def test_a_fall_beyond_the_float_range_is_refused() -> None:
    with pytest.raises(
        ValueError, match=r"^h and g must give a fall time .* got h=1e\+300, g=1e-300"
    ):
        bounce_schedule(1e300, 0.5, 1e-300, 3)
    with pytest.raises(ValueError, match=r"^h and g must give"):
        bounce_totals(1e300, 0.5, 1e-300)


def test_a_schedule_checks_its_arrays_on_creation() -> None:
    good = bounce_schedule(1.0, 0.5, 9.8, 3)
    arrays = {
        name: getattr(good, name)
        for name in (
            "impact_times",
            "impact_speeds",
            "rebound_speeds",
            "apex_times",
            "apex_heights",
        )
    }
    with pytest.raises(ValueError, match="must be 1-D and of one length"):
        BounceSchedule(1.0, 0.5, 9.8, **{**arrays, "apex_heights": np.zeros(2)})
    with pytest.raises(TypeError, match="apex_times must be a float64 numpy array"):
        BounceSchedule(1.0, 0.5, 9.8, **{**arrays, "apex_times": np.zeros(3, dtype=np.float32)})
    with pytest.raises(ValueError, match=r"^e must be in \[0, 1\], got 2\.0"):
        BounceSchedule(1.0, 2.0, 9.8, **arrays)


@pytest.mark.parametrize(
    ("check", "args", "message"),
    [
        (
            check_mass,
            ("m1", 0),
            "m1 must be > 0 (a mass in kg; use math.inf for a fixed wall), got 0",
        ),
        (check_mass, ("m", INF), None),
        (check_velocity, ("u", -INF), "u must be finite (a velocity in m/s), got -inf"),
        (check_restitution, ("e", np.float64(-0.5)), "e must be in [0, 1], got -0.5"),
        (check_positive, ("h", 0.0), "h must be finite and > 0, got 0.0"),
        (check_nonnegative, ("t_end", -1.0), "t_end must be finite and >= 0, got -1.0"),
        (check_count, ("max_events", -3), "max_events must be an integer >= 0, got -3"),
        (check_masses_pair, (INF, 1.0), None),
    ],
)
def test_each_shared_check_accepts_or_refuses_as_documented(
    check: Callable[..., None], args: tuple[Any, ...], message: str | None
) -> None:
    if message is None:
        check(*args)
        return
    with pytest.raises(ValueError) as raised:
        check(*args)
    assert str(raised.value) == message


def test_shared_checks_describe_the_quantity_when_told() -> None:
    with pytest.raises(
        ValueError, match=r"^h must be finite and > 0 \(a drop height in m\), got -1\.0$"
    ):
        check_positive("h", -1.0, what="a drop height in m")
    check_positive("k", INF, allow_inf=True)
    with pytest.raises(ValueError, match=r"^k must be > 0, got 0\.0$"):
        check_positive("k", 0.0, allow_inf=True)
    with pytest.raises(ValueError, match=r"^m must be finite and > 0"):
        check_mass("m", INF, allow_inf=False)
    with pytest.raises(ValueError, match=r"^n must be an integer >= 1, got 0"):
        check_count("n", 0, minimum=1)
