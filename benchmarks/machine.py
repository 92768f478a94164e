"""The machine a benchmark ran on: CPU, cores, memory, versions and the load when it started.

Read from ``/proc`` and package metadata, so describing the machine imports none of the
libraries it names (their import time is itself measured elsewhere).
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import subprocess
from dataclasses import asdict, dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

__all__ = ["VERSIONED_PACKAGES", "Machine", "describe_machine"]

#: Packages whose versions change the figures (numerics, rendering, encoding, comparison engines).
VERSIONED_PACKAGES = ("numpy", "sympy", "manim", "av", "pymunk", "matplotlib", "pycairo")


@dataclass(frozen=True)
class Machine:
    cpu_model: str
    logical_cores: int
    usable_cores: int
    ram_gib: float
    cache: str
    os: str
    python: str
    packages: dict[str, str]
    load_average_at_start: tuple[float, float, float]
    started: str
    git_commit: str

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _ram_gib() -> float:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) / 1024**2
    except OSError:
        pass
    return float("nan")


def _cache() -> str:
    """Cache sizes per level as sysfs lists them (the bandwidth bound depends on them)."""
    base = Path("/sys/devices/system/cpu/cpu0/cache")
    parts = []
    for index in sorted(base.glob("index*")):
        try:
            level = (index / "level").read_text().strip()
            kind = (index / "type").read_text().strip()
            size = (index / "size").read_text().strip()
        except OSError:
            continue
        if kind != "Instruction":
            parts.append(f"L{level} {size}")
    return ", ".join(parts) or "unknown"


def _git_commit(root: Path) -> str:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=root,
            capture_output=True,
            text=True,
            check=False,
            timeout=10,
        )
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            check=False,
            timeout=10,
        )
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    commit = out.stdout.strip() or "unknown"
    return f"{commit} (with uncommitted changes)" if dirty.stdout.strip() else commit


def describe_machine(root: Path | None = None) -> Machine:
    """Describe this machine now; call it first, before the benchmark loads the CPU."""
    load = os.getloadavg()
    packages = {}
    for name in VERSIONED_PACKAGES:
        try:
            packages[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            packages[name] = "not installed"
    return Machine(
        cpu_model=_cpu_model(),
        logical_cores=os.cpu_count() or 1,
        usable_cores=len(os.sched_getaffinity(0)),
        ram_gib=round(_ram_gib(), 1),
        cache=_cache(),
        os=f"{platform.system()} {platform.release()}",
        python=platform.python_version(),
        packages=packages,
        load_average_at_start=(round(load[0], 2), round(load[1], 2), round(load[2], 2)),
        started=_dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC"),
        git_commit=_git_commit(root or Path(__file__).resolve().parents[1]),
    )
