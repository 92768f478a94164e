"""Section 4: rendering on a Dask cluster, against the local worker pool, in one run.

Every lesson is rendered (``--force``) at preview and, in the full preset, at 1080p, three ways,
each from a copy of the project (:mod:`benchmarks.render_runs`) with the workers rendering from
a checkout of their own:

* the local pool: ``render --jobs 2`` (the default engine);
* a ``LocalCluster`` (Dask's cluster in one process: two worker processes of one thread each),
  started by this benchmark; its start-up is timed apart, since a default engine would pay it
  on every render;
* a two-worker cluster made with Dask's own tools: ``dask scheduler`` and two ``dask worker
  --nthreads 1`` processes on 127.0.0.1.

The two clusters are started once and kept for both qualities, as the local pool's caches are:
all three start cold at preview. Then the overhead of a task: Dask's own round trip of an empty
task, the pipeline's additions (the fingerprint the client and the worker compute), and the wall
time each cluster adds per lesson over the local pool. Last, the paper estimate of 40 renders
(10 lessons x 4 qualities) on 1, 4 and 16 two-core workers (:mod:`benchmarks.cluster_model`).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from benchmarks.cluster_model import TaskCost, estimate
from benchmarks.config import BenchConfig
from benchmarks.render_runs import ProjectCopy, missing_tex
from benchmarks.report import Section, Table, fmt_ratio, fmt_time

__all__ = ["BANDWIDTH_BYTES_S", "ESTIMATE_LESSONS", "ESTIMATE_WORKERS", "run_cluster_section"]

#: The cluster sizes of the paper estimate (two-core workers).
ESTIMATE_WORKERS = (1, 4, 16)
#: Lessons of the estimate (the measured ones stand in for those not written yet, in turn).
ESTIMATE_LESSONS = 10
#: Assumed network between the workers and the client: 1 Gbit/s.
BANDWIDTH_BYTES_S = 125e6
#: Empty tasks timed one after another for Dask's round trip.
ROUND_TRIPS = 20
#: Runs of each engine at preview (in turn; the best is kept). Other qualities run once.
PREVIEW_REPEATS = 2
#: Seconds for a cluster to start before the benchmark gives up.
START_S = 120.0
QUALITY_ORDER = ("preview", "720p", "1080p", "4k")


@contextmanager
def _environment(**values: str) -> Iterator[None]:
    """``os.environ`` with ``values`` while the block runs (a LocalCluster's workers copy it)."""
    saved = {name: os.environ.get(name) for name in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


class DaskTools:
    """``dask scheduler`` and ``dask worker`` processes on 127.0.0.1, stopped by :meth:`stop`."""

    def __init__(self, folder: Path, checkout: ProjectCopy, workers: int) -> None:
        dask = Path(sys.executable).with_name("dask")
        info = folder / "scheduler.json"
        env = checkout.env()
        self.processes: list[subprocess.Popen[bytes]] = []
        self.log = folder / "dask.log"
        self._stream = self.log.open("wb")
        start = time.perf_counter()
        try:
            self._spawn([str(dask), "scheduler", "--host", "127.0.0.1", "--port", "0",
                         "--no-dashboard", "--scheduler-file", str(info)], env)
            while not info.is_file() or not info.read_text(encoding="utf-8").strip():
                self._check(start)
            self.address = json.loads(info.read_text(encoding="utf-8"))["address"]
            for n in range(workers):
                self._spawn([str(dask), "worker", self.address, "--nthreads", "1",
                             "--no-dashboard", "--name", f"w{n}",
                             "--local-directory", str(folder / f"w{n}")], env)
            from distributed import Client

            with Client(self.address, timeout=START_S, set_as_default=False) as client:
                client.wait_for_workers(workers, timeout=START_S)
        except BaseException:
            self.stop()
            raise
        self.startup_s = time.perf_counter() - start

    def _spawn(self, args: list[str], env: dict[str, str]) -> None:
        self.processes.append(subprocess.Popen(args, stdout=self._stream,
                                               stderr=subprocess.STDOUT, env=env,
                                               stdin=subprocess.DEVNULL,
                                               start_new_session=True))

    def _check(self, start: float) -> None:
        if any(p.poll() is not None for p in self.processes) or (
                time.perf_counter() - start > START_S):
            raise RuntimeError("the Dask processes did not start: "
                               + self.log.read_text(errors="replace")[-2000:])
        time.sleep(0.1)

    def stop(self) -> None:
        # Workers first, then the scheduler (a worker that loses its scheduler first lingers).
        for group in (self.processes[1:], self.processes[:1]):
            for process in group:
                if process.poll() is None:
                    os.killpg(process.pid, signal.SIGTERM)
            for process in group:
                try:
                    process.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    os.killpg(process.pid, signal.SIGKILL)
                    process.wait(timeout=15)
        self._stream.close()


def group_cpu_seconds(groups: set[int]) -> float:
    """CPU seconds (user + system, with reaped children's) of every process in the process
    groups ``groups``: this benchmark's group holds the command it runs, the local pool's
    workers, a LocalCluster and its render processes; each Dask tool is a group of its own.
    Unlike wall time, it does not grow when other work shares the machine."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            fields = (proc / "stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue  # gone meanwhile
        # After the command's name: state ppid pgrp session tty tpgid flags minflt cminflt
        # majflt cmajflt utime stime cutime cstime ...
        if int(fields[2]) in groups:
            total += sum(int(f) for f in fields[11:15])
    return total / tick


def _round_trip(address: str) -> float:
    """Median seconds of an empty task submitted and waited for, one after another."""
    from distributed import Client

    with Client(address, timeout=START_S, set_as_default=False) as client:
        client.submit(int, 0, pure=False).result()  # the first pays for connections
        times = []
        for i in range(ROUND_TRIPS):
            t0 = time.perf_counter()
            client.submit(int, i, pure=False).result()
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _fingerprint_s(root: Path) -> float:
    from collision_lessons.cluster.fingerprint import fingerprint
    from collision_lessons.pipeline.project import load_project

    project = load_project(root)
    fingerprint(project)
    t0 = time.perf_counter()
    for _ in range(3):
        fingerprint(project)
    return (time.perf_counter() - t0) / 3


def _costs_of(entries: dict[str, dict[str, Any]]) -> dict[str, tuple[float, int]]:
    return {name: (float(e["render_seconds"]), sum(int(b) for b in e["bytes"].values()))
            for name, e in entries.items()}


def _section_costs(render: dict[str, Any]
                   ) -> tuple[dict[str, dict[str, tuple[float, int]]], float]:
    """From section 2's data: per quality and lesson, (render seconds with ``--jobs 1``,
    bytes); and how much slower each render was when two shared the machine (``--jobs 2`` wall
    over ``--jobs 1`` wall, times 2)."""
    found = {quality: _costs_of({n: v["entry"] for n, v in render[quality]["lessons"].items()})
             for quality in QUALITY_ORDER if render.get(quality, {}).get("lessons")}
    full = render["full"]
    return found, 2 * full["--jobs 2"]["seconds"] / full["--jobs 1"]["seconds"]


def run_cluster_section(cfg: BenchConfig, figures: Path, earlier: Sequence[Section] = ()
                        ) -> Section:
    """Section 4; its paper estimate takes the per-lesson costs of section 2 from ``earlier``
    (the sections of this run) if it ran, else this section's own local-pool runs: every
    figure of the page is from one run."""
    section = Section("cluster", "4. Rendering on a Dask cluster")
    render = next((s.data for s in earlier if s.key == "render" and s.data), None)
    try:
        import distributed  # noqa: F401
        from distributed import LocalCluster
    except ImportError as error:
        section.not_measured = f"Dask distributed is not installed ({error}): pip install -e " \
                               "'.[cluster]'"
        return section
    section.not_measured = missing_tex()
    if section.not_measured:
        return section
    qualities = [q for q in ("preview", "1080p") if q == "preview" or q in cfg.qualities]
    folder = Path(tempfile.mkdtemp(prefix="bench-cluster-"))
    data: dict[str, Any] = {"qualities": qualities}
    try:
        client = ProjectCopy(folder / "client")
        checkout = ProjectCopy(folder / "checkout")
        section.intro.append(
            "Every lesson rendered with `--force`, three ways, in one run: the local pool "
            "(`render --jobs 2`), a `LocalCluster` (two worker processes of one thread) and a "
            "cluster made with Dask's tools (`dask scheduler`, two `dask worker --nthreads 1`), "
            "both on 127.0.0.1, their workers rendering from a checkout of their own. Each "
            "cluster is started once for all qualities.")
        t0 = time.perf_counter()
        with _environment(**checkout.settings()):
            local_cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                         dashboard_address=None, host="127.0.0.1")
        data["local_cluster_startup_s"] = time.perf_counter() - t0
        tools = None
        try:
            (folder / "tools").mkdir()
            tools = DaskTools(folder / "tools", checkout, 2)
            data["dask_tools_startup_s"] = tools.startup_s
            groups = {os.getpgid(0), *(os.getpgid(p.pid) for p in tools.processes)}
            engines = {"local pool (--jobs 2)": ("--jobs", "2"),
                       "LocalCluster": ("--scheduler", local_cluster.scheduler_address),
                       "dask scheduler + 2 dask worker": ("--scheduler", tools.address)}
            runs: dict[str, dict[str, Any]] = {q: {} for q in qualities}
            for quality in qualities:
                # Engines in turn, repeated at preview: a load that comes and goes (the machine
                # is shared) then biases none of them; each keeps its best run.
                for _ in range(PREVIEW_REPEATS if quality == "preview" else 1):
                    for label, args in engines.items():
                        load = os.getloadavg()[0]
                        cpu = group_cpu_seconds(groups)
                        run = client.cli("render", "--quality", quality, "--force", *args)
                        cpu = group_cpu_seconds(groups) - cpu
                        best = runs[quality].get(label)
                        if not run.ok:
                            section.notes.append(f"{label} at {quality} failed: {run.failure()}")
                        if best is None or (run.ok and run.seconds < best["wall"]):
                            runs[quality][label] = {
                                "wall": run.seconds, "ok": run.ok, "tail": run.tail(3),
                                "load": load, "costs": _costs_of(client.entries(quality)),
                                "walls": [*(best["walls"] if best else [])],
                                "cpus": [*(best["cpus"] if best else [])]}
                        runs[quality][label]["walls"].append(run.seconds)
                        runs[quality][label]["cpus"].append(cpu)
            data["runs"] = runs
            data["round_trip_s"] = _round_trip(tools.address)
        finally:
            local_cluster.close()
            if tools is not None:
                tools.stop()
        data["fingerprint_s"] = _fingerprint_s(client.root)
        _tables(section, data, render)
        section.data = data
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return section


LOCAL = "local pool (--jobs 2)"


def _tables(section: Section, data: dict[str, Any], render: dict[str, Any] | None = None
            ) -> None:
    runs: dict[str, dict[str, Any]] = data["runs"]
    table = Table("All lessons, three engines, same run (engines in turn)",
                  ["quality", "engine", "wall time (runs)", "load at start", "CPU time (runs)",
                   "CPU vs the local pool", "CPU per lesson over the local pool"])
    overheads: dict[str, float] = {}
    for quality, by_engine in runs.items():
        local = by_engine[LOCAL]
        lessons = max(len(local["costs"]), 1)
        local_cpu = statistics.median(local["cpus"])
        for label, run in by_engine.items():
            cpu = statistics.median(run["cpus"])
            extra = (cpu - local_cpu) / lessons
            if label != LOCAL:
                overheads[f"{label} at {quality}"] = extra
            table.add(quality, label, ", ".join(fmt_time(w) for w in run["walls"]),
                      f"{run['load']:.1f}", ", ".join(fmt_time(c) for c in run["cpus"]),
                      fmt_ratio(cpu / local_cpu) if local_cpu > 0 else "n/a",
                      "" if label == LOCAL else f"{extra:+.2f} s")
    table.notes.append(
        "CPU time: every process of the run (the command, its local workers or the clusters' "
        "scheduler, workers and render processes), user + system, median of the runs; it is "
        "what the renders cost whatever else shares the machine, whereas wall time here "
        "follows the load of the other work on this shared 2-core machine (the load average "
        "at each run's start is beside it). Start-up, not in these figures: LocalCluster "
        f"{data['local_cluster_startup_s']:.1f} s, `dask scheduler` + 2 `dask worker` "
        f"{data['dask_tools_startup_s']:.1f} s of wall time (a LocalCluster as the default "
        "would pay its start on every render).")
    section.tables.append(table)

    over = Table("The overhead of one task", ["part", "seconds"])
    over.add("Dask's round trip of an empty task (median of "
             f"{ROUND_TRIPS}, `dask scheduler` cluster, wall)", f"{data['round_trip_s']:.4f}")
    over.add("the fingerprint (client once per run; worker twice per task: before and after)",
             f"{data['fingerprint_s']:.3f}")
    for name, extra in overheads.items():
        over.add(f"CPU per lesson over the local pool: {name}", f"{extra:+.2f}")
    over.notes.append(
        "A task also sends its files back (all of a lesson's outputs, in one answer, through "
        "the scheduler) and the client checks their sizes and SHA-256 and hashes the lesson's "
        "inputs before it publishes; these are inside the per-lesson CPU figures, with the "
        "idle Dask processes' heartbeats.")
    section.tables.append(over)
    _estimate_table(section, data, overheads, render)


def _estimate_table(section: Section, data: dict[str, Any], overheads: dict[str, float],
                    render: dict[str, Any] | None = None) -> None:
    runs: dict[str, dict[str, Any]] = data["runs"]
    costs_by_quality, factor = _section_costs(render) if render is not None else ({}, None)
    per_quality: dict[str, dict[str, tuple[float, int]]] = {}
    sources = []
    # Section 2 measured every quality one render at a time; section 4's wall times carry two
    # renders at once and the clusters' own load, so they are the fallback.
    for quality in QUALITY_ORDER:
        measured = runs.get(quality, {}).get(LOCAL)
        if quality in costs_by_quality and factor is not None:
            per_quality[quality] = {n: (s * factor, b) for n, (s, b) in
                                    costs_by_quality[quality].items()}
            sources.append(f"{quality}: section 2 of this run (`--jobs 1`) x {factor:.2f}")
        elif measured and measured["costs"]:
            per_quality[quality] = dict(measured["costs"])
            sources.append(f"{quality}: this run (`--jobs 2`, wall time under this run's load)")
    if not per_quality:
        section.notes.append("Paper estimate: not made: no per-lesson costs were measured.")
        return
    costs = []
    for quality, lessons in per_quality.items():
        names = sorted(lessons)
        for i in range(ESTIMATE_LESSONS):
            name = names[i % len(names)]
            seconds, size = lessons[name]
            costs.append(TaskCost(f"{quality}/{name}#{i}", seconds, size))
    cluster = [v for k, v in overheads.items() if k.startswith("dask scheduler")]
    overhead = max(0.0, max(cluster, default=0.0))  # CPU seconds: spent on a slot's core
    table = Table(f"Paper estimate: {len(costs)} renders ({ESTIMATE_LESSONS} lessons x "
                  f"{len(per_quality)} qualities) on two-core workers",
                  ["workers", "slots", "wall time", "lower bound", "busy", "speed-up over 1"])
    first = None
    estimates = []
    for workers in ESTIMATE_WORKERS:
        e = estimate(costs, workers, overhead_s=overhead, bandwidth_bytes_s=BANDWIDTH_BYTES_S)
        first = first or e.wall_s
        estimates.append(e)
        table.add(workers, e.slots, fmt_time(e.wall_s), fmt_time(e.lower_bound_s),
                  f"{e.busy:.0%}", fmt_ratio(first / e.wall_s))
    table.notes.append(
        "Per-lesson costs: " + "; ".join(sources) + f". The {ESTIMATE_LESSONS} lessons are the "
        f"{len(next(iter(per_quality.values())))} measured ones in turn. Each task also pays "
        f"{overhead:.2f} s of overhead (the largest CPU per lesson the `dask scheduler` "
        "cluster added above, not below 0) and its files at "
        f"{BANDWIDTH_BYTES_S * 8 / 1e9:g} Gbit/s. Longest first, each to the first free slot "
        "(what the engine's priorities ask of Dask); `dask worker --nthreads 2` on each "
        "machine, each render sharing it with one other (hence the factor: `--jobs 2` over "
        "`--jobs 1` of that run). Not modelled: the client's own link when many workers send "
        "at once, and machines slower or faster than this one.")
    section.tables.append(table)
    data["estimate"] = [vars(e) for e in estimates]
    data["estimate_inputs"] = {"sources": sources, "overhead_s": overhead,
                               "bandwidth_bytes_s": BANDWIDTH_BYTES_S, "factor": factor}
