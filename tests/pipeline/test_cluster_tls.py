"""One of the course's lessons (CLUSTER_LESSONS) rendered on a real Dask cluster over TLS on
this machine (a scheduler and two workers on 127.0.0.1, certificates made by the test,
tests/cluster_helpers.py) come out exactly as the local render of the session made them; a
client with a certificate another CA signed is turned away. The faults:
tests/pipeline/test_cluster_render.py.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from cluster_helpers import PER_RENDER, Cluster, make_certificates, manifest, published, render_on
from pipeline_helpers import FIXTURE, REPO, copy_tree, run_cli

pytestmark = pytest.mark.render

#: The course's lessons rendered through the TLS cluster: a narrated lesson of two balls with
#: its clicks. Every lesson takes the same path (the same task, worker process and publisher),
#: and each cost a cluster worker 15 to 20 s of CPU here: the lanes lesson
#: (restitution-compared), rendered here too until 2026-12-17, added no path of its own. Two
#: workers sharing a cluster's lessons, and losing them, are tested with the fixture project
#: (tests/pipeline/test_cluster_render.py).
CLUSTER_LESSONS = ("equal-mass-exchange",)


@pytest.fixture(scope="module")
def tls_cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cluster]:
    """A TLS scheduler and two workers on 127.0.0.1, with a CA and certificates made here; the
    workers render from a checkout of this repository of their own."""
    folder = tmp_path_factory.mktemp("tls")
    checkout = copy_tree(REPO, folder / "checkout")
    with Cluster(folder / "cluster", make_certificates(folder / "certificates")) as cluster:
        assert cluster.address.startswith("tls://127.0.0.1:")
        for name in ("a", "b"):
            cluster.add_worker(name, checkout)
        cluster.wait()
        yield cluster
    assert not (checkout / "media").exists(), "the workers wrote into their checkout"


def test_the_preview_lessons_rendered_on_a_tls_cluster_are_the_local_render_byte_for_byte(
        rendered_repo: Path, tls_cluster: Cluster, tmp_path: Path) -> None:
    client_root = copy_tree(REPO, tmp_path / "client")
    lessons = list(CLUSTER_LESSONS)
    assert set(lessons) <= set(manifest(rendered_repo)["lessons"])
    outcome = render_on(tls_cluster, client_root, *lessons, timeout=600)
    output = outcome.stdout + outcome.stderr
    assert outcome.returncode == 0, output + tls_cluster.logs()
    assert f"rendering 1 lesson with 2 workers on the Dask cluster at " \
           f"{tls_cluster.address}" in output
    for lesson in lessons:
        assert output.count(f"rendered {lesson}:") == 1, output
    # Every file, every byte, as the local render of the same commit wrote it.
    assert published(client_root) == {name: digest for name, digest in
                                      published(rendered_repo).items()
                                      if name.split("/")[0] in lessons}
    local, remote = manifest(rendered_repo)["lessons"], manifest(client_root)["lessons"]
    for lesson in lessons:
        here, there = local[lesson]["preview"], remote[lesson]["preview"]
        assert {k: v for k, v in there.items() if k not in PER_RENDER | {"deps", "audio"}} == {
            k: v for k, v in here.items() if k not in PER_RENDER | {"deps", "audio"}}
        # The sound's own timings are per render, like render_seconds; the rest is the same.
        assert {k: v for k, v in (there["audio"] or {}).items() if k != "seconds"} == {
            k: v for k, v in (here["audio"] or {}).items() if k != "seconds"}
        # A fresh render process imports more than a pooled one that rendered another lesson
        # first; the inputs hashed from the depfile are the same.
        assert {k: v for k, v in there["deps"].items() if k != "imported"} == {
            k: v for k, v in here["deps"].items() if k != "imported"}
    again = run_cli(client_root, "render", "--quality", "preview", *lessons)
    assert again.code == 0 and "nothing to render; 1 up to date" in again.out
    # Not verified again here: every published file is the local render's, byte for byte, and
    # test_verify_preview.py verifies those.


def test_a_client_whose_certificate_another_ca_signed_is_turned_away(
        tls_cluster: Cluster, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import collision_lessons.cluster.engine as engine

    monkeypatch.setattr(engine, "CONNECT_TIMEOUT_S", 3.0)
    root = copy_tree(FIXTURE, tmp_path / "project")
    stranger = make_certificates(tmp_path / "stranger", "stranger")
    outcome = run_cli(root, "render", "--quality", "preview", "--scheduler",
                      tls_cluster.address, *stranger.options())
    assert outcome.code == 2, outcome.out + outcome.err
    assert f"cannot connect to the Dask scheduler at {tls_cluster.address} within 3 s" \
        in outcome.err
    assert "the CA, certificate and key must be those the scheduler trusts" in outcome.err
    assert not (root / "media" / "lessons").exists()
