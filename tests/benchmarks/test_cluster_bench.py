"""Section 4's CPU accounting: what the processes of a group spent, the exited ones included."""

from __future__ import annotations

import os
import subprocess
import sys

from benchmarks.cluster_bench import group_cpu_seconds


def test_the_cpu_of_a_child_that_ran_and_exited_is_counted_in_its_group() -> None:
    group = {os.getpgid(0)}
    before = group_cpu_seconds(group)
    subprocess.run([sys.executable, "-c",
                    "import time\nt = time.process_time()\n"
                    "while time.process_time() - t < 0.5: pass"], check=True)
    spent = group_cpu_seconds(group) - before
    assert spent >= 0.45  # the child's half second, now in this process's reaped children


def test_a_group_with_no_process_spent_nothing() -> None:
    assert group_cpu_seconds({2**22 + 12345}) == 0.0


def test_the_paper_estimate_takes_every_quality_from_section_2_of_the_same_run() -> None:
    from benchmarks.cluster_bench import LOCAL, _estimate_table
    from benchmarks.report import Section

    lessons = {f"lesson-{k}": {"entry": {"render_seconds": 10.0 + k, "bytes": {"v.mp4": 1000}}}
               for k in range(3)}
    render = {q: {"lessons": lessons} for q in ("preview", "720p", "1080p", "4k")}
    render["full"] = {"--jobs 1": {"seconds": 100.0}, "--jobs 2": {"seconds": 60.0}}
    # Section 4's own runs cover two qualities only: they must not be what the estimate uses.
    data = {"runs": {"preview": {LOCAL: {"costs": {"lesson-0": (99.0, 1)}}},
                     "1080p": {LOCAL: {"costs": {"lesson-0": (99.0, 1)}}}}}
    section = Section("cluster", "4")
    _estimate_table(section, data, {"dask scheduler + 2 dask worker": 0.5}, render)
    (table,) = section.tables
    assert "40 renders (10 lessons x 4 qualities)" in table.title
    sources = data["estimate_inputs"]["sources"]
    assert len(sources) == 4 and all("section 2 of this run" in s and "x 1.20" in s
                                     for s in sources)


def test_without_section_2_in_the_run_the_estimate_takes_this_sections_own_runs() -> None:
    from benchmarks.cluster_bench import LOCAL, _estimate_table
    from benchmarks.report import Section, fmt_time

    data = {"runs": {"preview": {LOCAL: {"costs": {"lesson-0": (12.0, 1000)}}}}}
    section = Section("cluster", "4")
    _estimate_table(section, data, {}, None)
    (table,) = section.tables
    assert "10 renders (10 lessons x 1 qualities)" in table.title
    assert data["estimate_inputs"]["sources"] == [
        "preview: this run (`--jobs 2`, wall time under this run's load)"]
    # One worker: ten renders of 12 s (and 1000 bytes at 1 Gbit/s) on its two slots.
    assert table.rows[0][:3] == ["1", "2", fmt_time(5 * (12.0 + 1000 / 125e6))]
