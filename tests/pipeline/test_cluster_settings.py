"""The cluster's options, checked before anything connects (no Dask process is started here),
and what a worker's fingerprint says when its code or tools differ."""

from __future__ import annotations

from pathlib import Path

import pytest
from pipeline_helpers import FIXTURE, copy_tree, run_cli

from collision_lessons.cluster.fingerprint import Fingerprint, differences, fingerprint
from collision_lessons.cluster.settings import (
    ClusterError,
    ClusterSettings,
    is_loopback,
    settings_from,
)
from collision_lessons.pipeline.project import load_project


@pytest.mark.parametrize("host", ["127.0.0.1", "127.8.9.10", "localhost", "LOCALHOST", "::1"])
def test_loopback_hosts_are_this_machine(host: str) -> None:
    assert is_loopback(host)


@pytest.mark.parametrize("host", ["10.0.0.5", "192.168.1.2", "0.0.0.0", "example.org",
                                  "localhost.example.org", "::", "fe80::1"])
def test_other_hosts_are_not_loopback(host: str) -> None:
    assert not is_loopback(host)


@pytest.mark.parametrize(("given", "address"), [
    ("tcp://127.0.0.1:8786", "tcp://127.0.0.1:8786"),
    ("tcp://localhost", "tcp://localhost:8786"),
    ("tcp://[::1]:9000", "tcp://[::1]:9000"),
])
def test_a_plain_address_on_this_machine_is_accepted_with_the_default_port(
        given: str, address: str) -> None:
    settings = ClusterSettings(given)
    assert settings.address == address and settings.is_local and settings.security() is None


def test_a_plain_address_off_this_machine_is_refused_and_the_message_says_why_and_what_to_do(
        ) -> None:
    with pytest.raises(ClusterError) as error:
        ClusterSettings("tcp://10.0.0.5:8786")
    message = str(error.value)
    assert message.startswith("--scheduler tcp://10.0.0.5:8786: a plain tcp:// address")
    assert "runs any pickled code" in message
    assert "tls://10.0.0.5:8786 with --tls-ca-file, --tls-cert and --tls-key" in message
    assert "--insecure" in message


def test_insecure_accepts_a_plain_address_off_this_machine() -> None:
    settings = ClusterSettings("tcp://10.0.0.5:8786", insecure=True)
    assert settings.insecure and not settings.is_local


@pytest.mark.parametrize(("address", "says"), [
    ("127.0.0.1:8786", "has no scheme"),
    ("udp://127.0.0.1:8786", "scheme 'udp' is not supported"),
    ("inproc://127.0.0.1/1", "scheme 'inproc' is not supported"),
    ("tcp://127.0.0.1:99999", "the port must be a number from 1 to 65535"),
    ("tcp://127.0.0.1:0", "port 0 is not a scheduler's port"),
    ("tcp://:8786", "names no host"),
    ("tcp://127.0.0.1:8786/path", "only scheme://host:port is accepted"),
    ("tcp://user@127.0.0.1:8786", "only scheme://host:port is accepted"),
])
def test_a_malformed_address_is_named_with_what_to_write(address: str, says: str) -> None:
    with pytest.raises(ClusterError, match="write tls://HOST:PORT") as error:
        ClusterSettings(address)
    assert says in str(error.value)


def test_tls_needs_the_ca_the_certificate_and_the_key_each_named_with_its_variable() -> None:
    with pytest.raises(ClusterError) as error:
        ClusterSettings("tls://cluster.example.org:8786")
    message = str(error.value)
    for option, variable in (("--tls-ca-file", "COLLISION_LESSONS_TLS_CA_FILE"),
                             ("--tls-cert", "COLLISION_LESSONS_TLS_CERT"),
                             ("--tls-key", "COLLISION_LESSONS_TLS_KEY")):
        assert f"{option} (or ${variable})" in message


def test_a_missing_certificate_file_is_named(tmp_path: Path) -> None:
    ca = tmp_path / "ca.pem"
    ca.write_text("x")
    with pytest.raises(ClusterError, match=r"--tls-cert .*nope\.pem: no such file"):
        ClusterSettings("tls://h:1", tls_ca_file=ca, tls_cert=tmp_path / "nope.pem",
                        tls_key=ca)


def test_tls_files_with_a_plain_address_and_insecure_with_tls_are_errors(tmp_path: Path
                                                                         ) -> None:
    pem = tmp_path / "x.pem"
    pem.write_text("x")
    with pytest.raises(ClusterError, match="--tls-cert given for a plain tcp:// address"):
        ClusterSettings("tcp://127.0.0.1:1", tls_cert=pem)
    with pytest.raises(ClusterError, match="--insecure applies to tcp:// addresses only"):
        ClusterSettings("tls://h:1", tls_ca_file=pem, tls_cert=pem, tls_key=pem,
                        insecure=True)


def test_the_environment_names_the_scheduler_and_the_tls_files(tmp_path: Path) -> None:
    pem = tmp_path / "x.pem"
    pem.write_text("x")
    environ = {"COLLISION_LESSONS_SCHEDULER": "tls://h:1",
               "COLLISION_LESSONS_TLS_CA_FILE": str(pem), "COLLISION_LESSONS_TLS_CERT": str(pem),
               "COLLISION_LESSONS_TLS_KEY": str(pem)}
    settings = settings_from(scheduler=None, tls_ca_file=None, tls_cert=None, tls_key=None,
                             insecure=False, environ=environ)
    assert settings is not None and settings.address == "tls://h:1"
    assert settings.tls_ca_file == settings.tls_cert == settings.tls_key == pem
    # An option wins over the environment; certificates in the environment do not make a
    # loopback tcp:// address an error.
    local = settings_from(scheduler="tcp://127.0.0.1:2", tls_ca_file=None, tls_cert=None,
                          tls_key=None, insecure=False, environ=environ)
    assert local == ClusterSettings("tcp://127.0.0.1:2")
    assert settings_from(scheduler=None, tls_ca_file=None, tls_cert=None, tls_key=None,
                         insecure=False, environ={}) is None


def test_cluster_options_without_a_scheduler_are_refused_by_the_command() -> None:
    outcome = run_cli(FIXTURE, "render", "--insecure", "--dry-run")
    assert outcome.code == 2
    assert "--insecure given without --scheduler (or $COLLISION_LESSONS_SCHEDULER)" in outcome.err


def test_jobs_with_a_scheduler_is_refused_by_the_command() -> None:
    outcome = run_cli(FIXTURE, "render", "--scheduler", "tcp://127.0.0.1:1", "--jobs", "2")
    assert outcome.code == 2
    assert "--jobs 2 sets the local worker processes" in outcome.err


def test_a_scheduler_that_is_not_there_is_named_and_nothing_is_written(tmp_path: Path) -> None:
    root = copy_tree(FIXTURE, tmp_path / "project")
    import collision_lessons.cluster.engine as engine

    saved, engine.CONNECT_TIMEOUT_S = engine.CONNECT_TIMEOUT_S, 2.0
    try:
        outcome = run_cli(root, "render", "--quality", "preview", "--scheduler",
                          "tcp://127.0.0.1:9")  # the discard port: nothing listens there
    finally:
        engine.CONNECT_TIMEOUT_S = saved
    assert outcome.code == 2, outcome.out + outcome.err
    assert "cannot connect to the Dask scheduler at tcp://127.0.0.1:9 within 2 s" in outcome.err
    assert "is `dask scheduler` running there?" in outcome.err
    assert not (root / "media" / "lessons").exists()
    assert not any((root / "media" / ".tmp").glob("*"))


# -- fingerprints ---------------------------------------------------------------------------------

def test_a_fingerprint_is_the_same_on_the_wire_and_differs_by_what_changed(tmp_path: Path
                                                                           ) -> None:
    root = copy_tree(FIXTURE, tmp_path / "project")
    project = load_project(root)
    here = fingerprint(project)
    assert Fingerprint.from_wire(here.to_wire()) == here
    assert differences(here, here) == []
    (root / "fixture_core" / "alpha.py").write_text(
        (root / "fixture_core" / "alpha.py").read_text().replace("# ", "#  ") + "\n# note\n")
    assert fingerprint(project) == here, "comments and formatting do not count"
    (root / "fixture_core" / "alpha.py").write_text(
        (root / "fixture_core" / "alpha.py").read_text().replace("SCALE_A = 0.5",
                                                                  "SCALE_A = 0.6"))
    (root / "fixture_scenes" / "theme.py").unlink()
    there = fingerprint(project)
    assert differences(here, there, project.category) == [
        "core differs: fixture_core.alpha",
        "theme differs: fixture_scenes.theme (missing on the worker)",
    ]
    tools = dict(here.tools) | {"manim": "0.19.0"}
    other = Fingerprint(tuple(sorted(tools.items())), "0" * 64, here.settings, here.modules)
    assert differences(here, other) == [
        f"manim {dict(here.tools)['manim']} here, 0.19.0 on the worker",
        "the render pipeline's code (collision_lessons) differs",
    ]


def test_a_fingerprint_of_another_version_is_refused_on_reading() -> None:
    with pytest.raises(ValueError, match="runs another version of collision-lessons"):
        Fingerprint.from_wire({"schema": "collision-lessons-fingerprint/0"})
    with pytest.raises(ValueError, match="must be a SHA-256 hex digest"):
        Fingerprint((), "abc", "0" * 64, ())
    with pytest.raises(ValueError, match="sorted by name"):
        Fingerprint((("b", "1"), ("a", "1")), "0" * 64, "0" * 64, ())


def test_a_render_process_does_not_inherit_what_the_nanny_set_for_its_worker(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from collision_lessons.cluster.task import render_environment

    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "65536")  # the nanny's value
    monkeypatch.setenv("OMP_NUM_THREADS", "4")  # the user's own: kept
    monkeypatch.setenv("COLLISION_LESSONS_ROOT", "/somewhere")
    environ = render_environment()
    assert "MALLOC_TRIM_THRESHOLD_" not in environ
    assert environ["OMP_NUM_THREADS"] == "4" and environ["COLLISION_LESSONS_ROOT"] == "/somewhere"
