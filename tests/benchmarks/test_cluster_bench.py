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
