"""Faults on a real Dask cluster on this machine: ``dask scheduler`` and ``dask worker``
processes on 127.0.0.1 started by each test (tests/cluster_helpers.py), the workers rendering
from copies of the small fixture project of their own, the client publishing into its own
``media/``: a worker killed mid-render, a worker with other code, a lesson that kills every
worker it runs on, and Ctrl-C. The course's lessons over TLS: tests/pipeline/test_cluster_tls.py.
"""

from __future__ import annotations

import os
import signal
import subprocess
from pathlib import Path

import pytest
from cluster_helpers import Cluster, Worker, manifest, published, render_on, render_processes
from pipeline_helpers import CLI_COMMAND, FIXTURE, checkout_env, copy_tree, run_cli
from waiting import Lines, wait_for_exit, wait_until

pytestmark = pytest.mark.render

FIXTURE_LESSONS = ("dot-a", "dot-b", "formula")
#: How long dot-a pauses in the tests that stop a render inside it: far longer than any of
#: their waits, so the render cannot end by itself while they wait.
HOLD_S = 3600.0


def edit(root: Path, path: str, old: str, new: str) -> None:
    file = root / path
    text = file.read_text(encoding="utf-8")
    assert old in text, (path, old)
    file.write_text(text.replace(old, new), encoding="utf-8")


def wait_gone(local: Path) -> None:
    """Wait until no render process works for the Dask worker at ``local``."""
    wait_for_exit(render_processes(local), f"the render processes of the Dask worker at {local}")
    assert render_processes(local) == []


def start_render(cluster: Cluster, root: Path, *args: str) -> tuple[subprocess.Popen[str], Lines]:
    process = subprocess.Popen(
        [*CLI_COMMAND, "--root", str(root), "render", "--quality", "preview", "--scheduler",
         cluster.address, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True, env=checkout_env())
    return process, Lines(process)


def hold_dot_a(client: Path, hold: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Make dot-a's pause a handshake in the folder ``hold`` for the workers started from now on
    (tests/pipeline/fixtures/project/fixture_scenes/dot_a.py), lasting HOLD_S."""
    edit(client, "lessons.toml", "pause_s = 0.0", f"pause_s = {HOLD_S}")
    hold.mkdir()
    monkeypatch.setenv("FIXTURE_HOLD", str(hold))


def inside_dot_a(hold: Path, worker: Worker) -> int:
    """The pid of ``worker``'s render process once it is inside dot-a's construct."""

    def inside() -> int | None:
        pids = {int(p.name.removeprefix("inside-")) for p in hold.glob("inside-*")}
        return next(iter(pids & set(render_processes(worker.local_directory))), None)

    return wait_until(inside, f"dot-a's render on worker {worker.name} reaching its pause")


@pytest.fixture
def fixture_copies(rendered_fixture: Path, tmp_path: Path) -> tuple[Path, Path]:
    """The client's copy of the rendered fixture project, and the workers' own checkout of it
    (no media: the workers share no folder with the client)."""
    from pipeline_helpers import copy_rendered

    return (copy_rendered(rendered_fixture, tmp_path / "client"),
            copy_tree(FIXTURE, tmp_path / "checkout"))


# -- faults, on the fixture project --------------------------------------------------------------

def test_a_worker_killed_while_it_renders_has_its_lesson_rendered_elsewhere_and_published_once(
        fixture_copies: tuple[Path, Path], tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    client, checkout = fixture_copies
    hold = tmp_path / "hold"
    hold_dot_a(client, hold, monkeypatch)
    with Cluster(tmp_path / "cluster") as cluster:
        for name in ("a", "b"):
            cluster.add_worker(name, checkout)
        cluster.wait()
        process, lines = start_render(cluster, client, "--force")
        line = lines.wait_for("started  dot-a")
        victim = cluster.by_address(line.rsplit(" on ", 1)[1].strip())
        inside_dot_a(hold, victim)
        victim.process.kill()  # SIGKILL: the worker cannot say goodbye
        (hold / "release").touch()  # the render that takes dot-a over goes through its pause
        lines.rest()
        output = lines.text
        assert process.returncode == 0, output + cluster.logs()
        wait_gone(victim.local_directory)  # its render process died with it
    assert f"again    dot-a: the render on {victim.address} did not finish" in output
    assert output.count("started  dot-a") == 2
    for lesson in FIXTURE_LESSONS:
        assert output.count(f"rendered {lesson}:") == 1, output
    entries = manifest(client)["lessons"]
    assert entries["dot-a"]["preview"]["parameters"]["pause_s"] == HOLD_S
    files = published(client)
    for lesson in FIXTURE_LESSONS:
        item = entries[lesson]["preview"]
        assert files[f"{lesson}/preview/{lesson}.mp4"] == item["sha256"]["video"]
        for name, size in item["bytes"].items():
            assert (client / "media" / "lessons" / lesson / "preview" / name).stat().st_size \
                == size
    assert not any((client / "media" / ".tmp").glob("*/*")), "unfinished work left behind"


def test_a_worker_with_another_core_is_refused_and_renders_nothing(
        fixture_copies: tuple[Path, Path], tmp_path: Path) -> None:
    client, checkout = fixture_copies
    other = copy_tree(FIXTURE, tmp_path / "other-checkout")
    edit(other, "fixture_core/alpha.py", "SCALE_A = 0.5", "SCALE_A = 0.6")
    with Cluster(tmp_path / "cluster") as cluster:
        good, bad = cluster.add_worker("good", checkout), cluster.add_worker("bad", other)
        cluster.wait()
        outcome = render_on(cluster, client, "--force")
        output = outcome.stdout + outcome.stderr
        assert outcome.returncode == 0, output + cluster.logs()
    assert (f"refused worker {bad.address}: core differs: fixture_core.alpha. It renders "
            "nothing for this run") in output
    assert bad.address not in output.replace(f"refused worker {bad.address}", "")
    for lesson in FIXTURE_LESSONS:
        assert f"started  {lesson} (preview) on {good.address}" in output
        assert output.count(f"rendered {lesson}:") == 1
    # What was published is this machine's code: a local plan finds it all up to date.
    again = run_cli(client, "render", "--quality", "preview")
    assert again.code == 0 and "nothing to render; 3 up to date" in again.out


def test_a_lesson_that_kills_every_worker_it_runs_on_fails_and_the_others_publish(
        fixture_copies: tuple[Path, Path], tmp_path: Path) -> None:
    client, checkout = fixture_copies
    before = published(client)
    for root in (client, checkout):  # the same code on both sides, or the worker is refused
        edit(root, "fixture_scenes/dot_b.py", 'raise RuntimeError("dot B was asked to fail")',
             "import os, signal; os.kill(os.getppid(), signal.SIGKILL)  # the Dask worker")
    edit(client, "lessons.toml", "explode = false", "explode = true")
    # Dask's own limit: a task whose worker died twice is not tried again.
    env = {"DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "1"}
    with Cluster(tmp_path / "cluster", scheduler_env=env) as cluster:
        for name in ("a", "b"):
            cluster.add_worker(name, checkout, nanny=True)  # the nanny starts it again
        cluster.wait()
        outcome = render_on(cluster, client, "--force")
        output = outcome.stdout + outcome.stderr
    assert outcome.returncode == 1, output + cluster.logs()
    assert "FAILED dot-b: every worker that rendered it died" in output, output
    assert output.count("rendered dot-a:") == 1 and output.count("rendered formula:") == 1
    after = published(client)
    assert {k: v for k, v in after.items() if k.startswith("dot-b/")} == {
        k: v for k, v in before.items() if k.startswith("dot-b/")}, "dot-b's last good output"


def test_ctrl_c_cancels_the_clusters_tasks_and_leaves_the_last_good_outputs(
        fixture_copies: tuple[Path, Path], tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    client, checkout = fixture_copies
    before, entries = published(client), manifest(client)
    hold = tmp_path / "hold"
    hold_dot_a(client, hold, monkeypatch)
    with Cluster(tmp_path / "cluster") as cluster:
        worker = cluster.add_worker("a", checkout)
        cluster.wait()
        process, lines = start_render(cluster, client)
        lines.wait_for("started  dot-a")
        inside_dot_a(hold, worker)
        os.killpg(process.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
        # dot-a holds for an hour: the command and the render end only if Ctrl-C stops them.
        lines.rest()
        assert process.returncode == 130, lines.text
        wait_gone(worker.local_directory)  # the task stopped its render process
        assert worker.process.poll() is None, "the worker itself goes on serving"
        client_of_tests = cluster.client()
        wait_until(lambda: not client_of_tests.run_on_scheduler(
                       lambda dask_scheduler: len(dask_scheduler.tasks)),
                   "the run's tasks leaving the scheduler")
    assert published(client) == before
    assert manifest(client) == entries
