"""The paper estimate of section 4: longest-first scheduling on the slots of two-core workers,
checked against schedules worked out by hand and against its own lower bound."""

from __future__ import annotations

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from benchmarks.cluster_model import Estimate, TaskCost, estimate, longest_first


def test_longest_first_packs_known_cases_exactly() -> None:
    assert longest_first([], 4) == 0.0
    assert longest_first([5.0], 3) == 5.0
    assert longest_first([3.0, 3.0, 2.0, 2.0, 2.0], 2) == 7.0  # 3+2+2 | 3+2 (optimum is 6)
    assert longest_first([4.0, 1.0, 1.0, 1.0, 1.0], 2) == 4.0
    assert longest_first([1.0] * 40, 32) == 2.0


def test_one_worker_renders_everything_on_its_two_slots_and_more_workers_cut_the_wall() -> None:
    costs = [TaskCost(f"t{i}", 10.0, 1_000_000) for i in range(8)]
    one = estimate(costs, 1, overhead_s=0.5, bandwidth_bytes_s=1e6)
    assert (one.slots, one.tasks) == (2, 8)
    assert one.wall_s == pytest.approx(4 * (10.0 + 0.5 + 1.0))
    four = estimate(costs, 4, overhead_s=0.5, bandwidth_bytes_s=1e6)
    assert four.wall_s == pytest.approx(11.5) and four.busy == pytest.approx(1.0)
    sixteen = estimate(costs, 16, overhead_s=0.5, bandwidth_bytes_s=1e6)
    assert sixteen.wall_s == pytest.approx(11.5) and sixteen.busy == pytest.approx(8 / 32)


@given(st.lists(st.floats(0.0, 1e4), max_size=60), st.integers(1, 40))
@example([2.0, 2.0, 2.0, 2.0, 2.0, 2.0], 2)  # 4 slots, 6 equal tasks: 4 s against a 3 s bound
def test_the_estimate_is_never_below_its_bound_nor_above_the_greedy_guarantee(
        times: list[float], workers: int) -> None:
    costs = [TaskCost(str(i), t, 0) for i, t in enumerate(times)]
    e = estimate(costs, workers, overhead_s=0.0, bandwidth_bytes_s=1.0)
    assert e.wall_s >= e.lower_bound_s - 1e-6
    # Graham: a slot is only ever idle at the end, so a list schedule ends within the
    # longest task of the average load.
    assert e.wall_s <= sum(times) / e.slots + max(times, default=0.0) + 1e-6


def test_bad_costs_and_estimates_are_refused_with_their_values() -> None:
    with pytest.raises(ValueError, match="seconds and bytes must be >= 0"):
        TaskCost("x", -1.0, 0)
    with pytest.raises(ValueError, match="slots must be >= 1"):
        longest_first([1.0], 0)
    with pytest.raises(ValueError, match="below its bound"):
        Estimate(1, 2, 1, 1.0, 2.0, 1.0)
    with pytest.raises(ValueError, match="bandwidth must be > 0"):
        estimate([], 1, overhead_s=0.0, bandwidth_bytes_s=0.0)
