"""A real Dask cluster on this machine for the tests: ``dask scheduler`` and ``dask worker``
processes on 127.0.0.1, TLS certificates made here, every wait bounded, every process stopped.

:class:`Cluster` is a context manager: on exit it stops each process it started (SIGTERM to its
process group, SIGKILL after :data:`STOP_S`). Workers render from the project root given to
each (``$COLLISION_LESSONS_ROOT``), in a local directory of their own: nothing is shared with
the client but the scheduler's port.
"""

from __future__ import annotations

import contextlib
import datetime
import hashlib
import ipaddress
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pipeline_helpers import checkout_env, run_cli_process

__all__ = ["DASK", "PER_RENDER", "Certificates", "Cluster", "Worker", "make_certificates",
           "manifest", "published", "render_on", "render_processes"]

DASK = Path(sys.executable).with_name("dask")
#: Seconds a scheduler or worker may take to start (the machine is shared, and slow at times).
START_S = 90.0
#: Seconds a stopped process gets before it is killed.
STOP_S = 10.0
#: Manifest fields that differ between two renders of the same inputs.
PER_RENDER = {"rendered_at", "render_seconds"}


@dataclass(frozen=True)
class Certificates:
    """A CA and one certificate it signed for 127.0.0.1 (server and client use), as PEM files."""

    ca: Path
    cert: Path
    key: Path

    def options(self) -> list[str]:
        return ["--tls-ca-file", str(self.ca), "--tls-cert", str(self.cert),
                "--tls-key", str(self.key)]


def make_certificates(folder: Path, name: str = "test") -> Certificates:
    """A fresh CA and a certificate for ``127.0.0.1``/``localhost`` signed by it (one for the
    scheduler, the workers and the client alike, as Dask's TLS allows)."""
    from cryptography import x509
    from cryptography.hazmat.primitives import hashes, serialization
    from cryptography.hazmat.primitives.asymmetric import ec
    from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

    folder.mkdir(parents=True, exist_ok=True)
    now = datetime.datetime.now(datetime.UTC)
    ca_key = ec.generate_private_key(ec.SECP256R1())
    ca_name = x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, f"{name} test CA")])
    ca = (x509.CertificateBuilder().subject_name(ca_name).issuer_name(ca_name)
          .public_key(ca_key.public_key()).serial_number(x509.random_serial_number())
          .not_valid_before(now - datetime.timedelta(minutes=5))
          .not_valid_after(now + datetime.timedelta(days=1))
          .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
          .add_extension(x509.KeyUsage(digital_signature=True, key_cert_sign=True, crl_sign=True,
                                       content_commitment=False, key_encipherment=False,
                                       data_encipherment=False, key_agreement=False,
                                       encipher_only=False, decipher_only=False), critical=True)
          .sign(ca_key, hashes.SHA256()))
    key = ec.generate_private_key(ec.SECP256R1())
    cert = (x509.CertificateBuilder()
            .subject_name(x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, "127.0.0.1")]))
            .issuer_name(ca_name).public_key(key.public_key())
            .serial_number(x509.random_serial_number())
            .not_valid_before(now - datetime.timedelta(minutes=5))
            .not_valid_after(now + datetime.timedelta(days=1))
            .add_extension(x509.SubjectAlternativeName([
                x509.IPAddress(ipaddress.ip_address("127.0.0.1")), x509.DNSName("localhost")]),
                critical=False)
            .add_extension(x509.ExtendedKeyUsage([ExtendedKeyUsageOID.SERVER_AUTH,
                                                  ExtendedKeyUsageOID.CLIENT_AUTH]),
                           critical=False)
            .sign(ca_key, hashes.SHA256()))
    files = Certificates(folder / f"{name}-ca.pem", folder / f"{name}-cert.pem",
                         folder / f"{name}-key.pem")
    files.ca.write_bytes(ca.public_bytes(serialization.Encoding.PEM))
    files.cert.write_bytes(cert.public_bytes(serialization.Encoding.PEM))
    files.key.write_bytes(key.private_bytes(serialization.Encoding.PEM,
                                            serialization.PrivateFormat.PKCS8,
                                            serialization.NoEncryption()))
    files.key.chmod(0o600)
    return files


@dataclass
class Worker:
    name: str
    process: subprocess.Popen[bytes]
    local_directory: Path
    log: Path
    address: str = ""


@dataclass
class Cluster:
    """A scheduler on 127.0.0.1 (TLS when ``certificates`` are given) and workers added to it."""

    folder: Path
    certificates: Certificates | None = None
    scheduler_env: dict[str, str] = field(default_factory=dict)
    address: str = ""
    workers: dict[str, Worker] = field(default_factory=dict)
    _scheduler: subprocess.Popen[bytes] | None = None
    _client: Any = None

    def __enter__(self) -> Cluster:
        self.folder.mkdir(parents=True, exist_ok=True)
        info = self.folder / "scheduler.json"
        args = [str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0",
                "--no-dashboard", "--scheduler-file", str(info)]
        if self.certificates is not None:
            args += ["--protocol", "tls", *self.certificates.options()]
        try:
            self._scheduler = self._start(args, self.folder / "scheduler.log",
                                          checkout_env(**self.scheduler_env))
            deadline = time.monotonic() + START_S
            while not info.is_file() or not info.read_text(encoding="utf-8").strip():
                if self._scheduler.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError("the scheduler did not start:\n" + self.logs())
                time.sleep(0.1)
            self.address = json.loads(info.read_text(encoding="utf-8"))["address"]
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    @staticmethod
    def _start(args: list[str], log: Path, env: dict[str, str]) -> subprocess.Popen[bytes]:
        with log.open("wb") as stream:
            return subprocess.Popen(args, stdout=stream, stderr=subprocess.STDOUT, env=env,
                                    stdin=subprocess.DEVNULL, start_new_session=True)

    def add_worker(self, name: str, root: Path, *, nanny: bool = False) -> Worker:
        """Start ``dask worker`` (one thread) rendering from ``root``; see :meth:`wait`."""
        local = self.folder / f"worker-{name}"
        local.mkdir()
        args = [str(DASK), "worker", self.address, "--name", name, "--nthreads", "1",
                "--no-dashboard", "--local-directory", str(local),
                "--nanny" if nanny else "--no-nanny"]
        if self.certificates is not None:
            args += self.certificates.options()
        env = checkout_env(COLLISION_LESSONS_ROOT=str(root))
        log = self.folder / f"worker-{name}.log"
        worker = Worker(name, self._start(args, log, env), local, log)
        self.workers[name] = worker
        return worker

    def client(self) -> Any:
        """The tests' own Dask client of the scheduler (closed by :meth:`stop`)."""
        if self._client is None:
            from distributed import Client
            from distributed.security import Security

            security = None
            if self.certificates is not None:
                c = self.certificates
                security = Security(tls_ca_file=str(c.ca), tls_client_cert=str(c.cert),
                                    tls_client_key=str(c.key), require_encryption=True)
            self._client = Client(self.address, security=security, timeout=START_S,
                                  set_as_default=False)
        return self._client

    def wait(self) -> None:
        """Wait until every worker added has joined, and learn their addresses."""
        deadline = time.monotonic() + START_S
        while True:
            joined = {info["name"]: address for address, info in
                      self.client().scheduler_info(n_workers=-1)["workers"].items()}
            if all(name in joined for name in self.workers):
                for name, worker in self.workers.items():
                    worker.address = joined[name]
                return
            dead = [w.name for w in self.workers.values() if w.process.poll() is not None]
            if dead or time.monotonic() > deadline:
                raise RuntimeError(f"workers {dead or 'not all'} did not join:\n" + self.logs())
            time.sleep(0.2)

    def by_address(self, address: str) -> Worker:
        return next(w for w in self.workers.values() if w.address == address)

    def logs(self) -> str:
        return "\n".join(f"--- {log.name}\n{log.read_text(errors='replace')[-3000:]}"
                         for log in sorted(self.folder.glob("*.log")))

    def stop(self) -> None:
        """Stop every process this cluster started (workers first), each within bounds."""
        if self._client is not None:
            self._client.close(timeout=STOP_S)
            self._client = None
        # Workers first: a worker whose scheduler has gone first spends seconds reconnecting.
        self._stop([w.process for w in self.workers.values()])
        if self._scheduler is not None:
            self._stop([self._scheduler])

    @staticmethod
    def _stop(processes: list[subprocess.Popen[bytes]]) -> None:
        for process in processes:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGTERM)
        for process in processes:
            try:
                process.wait(timeout=STOP_S)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait(timeout=STOP_S)
            # What the process left in its group (a nanny's worker, a render process).
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)


def render_processes(local_directory: Path) -> list[int]:
    """Pids of render processes (``collision_lessons.pipeline.worker``) working for the Dask
    worker whose local directory is ``local_directory``."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            command = (proc / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if (b"collision_lessons.pipeline.worker" in command
                and any(str(local_directory).encode() in part for part in command)):
            found.append(int(proc.name))
    return found


def manifest(root: Path) -> dict[str, Any]:
    return json.loads((root / "media" / "manifest.json").read_text(encoding="utf-8"))


def published(root: Path) -> dict[str, str]:
    """Every published file under ``media/lessons`` -> its SHA-256."""
    base = root / "media" / "lessons"
    return {p.relative_to(base).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(base.rglob("*")) if p.is_file()}


def render_on(cluster: Cluster, root: Path, *args: str, timeout: float = 300
              ) -> subprocess.CompletedProcess[str]:
    tls = cluster.certificates.options() if cluster.certificates is not None else []
    return run_cli_process(root, "render", "--quality", "preview", "--scheduler",
                           cluster.address, *tls, *args, timeout=timeout)
