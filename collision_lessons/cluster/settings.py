"""Where the Dask scheduler is and how to reach it safely: checked before anything connects.

A Dask scheduler runs whatever pickled task reaches it, and so does every worker it feeds: an
open scheduler port is remote code execution for anyone who can reach it. So:

* ``tls://HOST:PORT`` is the address for a network. It needs the CA certificate, and this
  client's own certificate and key (mutual TLS: the scheduler, started with the same CA, turns
  away a client without a certificate that CA signed). They come from options or environment
  variables (:data:`ENV`), and are handed to Dask's own :class:`distributed.security.Security`.
* ``tcp://HOST:PORT`` is refused unless ``HOST`` is a loopback address (``127.0.0.0/8``,
  ``::1``, ``localhost``): a scheduler on this machine only. ``insecure=True`` (``--insecure``)
  accepts a plain address on a network the user trusts, and the render says so.

Nothing here imports Dask: the command line checks its options with this module alone.
"""

from __future__ import annotations

import ipaddress
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from collision_lessons.pipeline.project import ProjectError

__all__ = ["DEFAULT_PORT", "ENV", "SCHEMES", "ClusterError", "ClusterSettings", "is_loopback",
           "settings_from"]

#: The port ``dask scheduler`` listens on by default.
DEFAULT_PORT = 8786
#: The address schemes accepted (Dask has others: ``inproc``, ``ucx``; not for this tool).
SCHEMES = ("tcp", "tls")
#: Option -> the environment variable it falls back to.
ENV = {
    "scheduler": "COLLISION_LESSONS_SCHEDULER",
    "tls_ca_file": "COLLISION_LESSONS_TLS_CA_FILE",
    "tls_cert": "COLLISION_LESSONS_TLS_CERT",
    "tls_key": "COLLISION_LESSONS_TLS_KEY",
}
_FLAGS = {"tls_ca_file": "--tls-ca-file", "tls_cert": "--tls-cert", "tls_key": "--tls-key"}
DOCS = "docs/CLUSTER.md"


class ClusterError(ProjectError):
    """The cluster cannot be used as asked; the message names the option, the value and the fix
    (a :class:`ProjectError`: the command exits 2, nothing rendered)."""


def is_loopback(host: str) -> bool:
    """Whether ``host`` is this machine only: ``localhost``, ``127.0.0.0/8`` or ``::1``
    (another name is not resolved: what it resolves to can change)."""
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@dataclass(frozen=True)
class ClusterSettings:
    """A checked scheduler address and the TLS files to reach it with.

    ``address`` is normalised to ``scheme://host:port``; ``tls_*`` are set exactly when the
    scheme is ``tls``; ``insecure`` is the user's word that a plain ``tcp://`` address off this
    machine is on a trusted network.
    """

    address: str
    tls_ca_file: Path | None = None
    tls_cert: Path | None = None
    tls_key: Path | None = None
    insecure: bool = False

    def __post_init__(self) -> None:
        scheme, host, port = _split(self.address)
        object.__setattr__(self, "address", f"{scheme}://{_host_text(host)}:{port}")
        given = {name: getattr(self, name) for name in _FLAGS}
        if scheme == "tcp":
            extra = [_FLAGS[name] for name, value in given.items() if value is not None]
            if extra:
                raise ClusterError(
                    f"--scheduler {self.address}: {', '.join(extra)} given for a plain tcp:// "
                    f"address; write tls://{_host_text(host)}:{port} to use TLS")
            if not is_loopback(host) and not self.insecure:
                raise ClusterError(
                    f"--scheduler {self.address}: a plain tcp:// address that is not loopback is "
                    "refused. A Dask scheduler runs any pickled code it receives, so an open "
                    "tcp:// port on a network lets anyone who can reach it run code on the "
                    f"cluster. Use tls://{_host_text(host)}:{port} with --tls-ca-file, "
                    "--tls-cert and --tls-key (see " + DOCS + "), or pass --insecure if every "
                    "machine that can reach that port is trusted")
            return
        if self.insecure:
            raise ClusterError(f"--insecure applies to tcp:// addresses only; {self.address} "
                               "is already encrypted and authenticated: leave --insecure out")
        missing = [f"{_FLAGS[name]} (or ${ENV[name]})" for name, value in given.items()
                   if value is None]
        if missing:
            raise ClusterError(
                f"--scheduler {self.address} needs {', '.join(missing)}: the CA certificate "
                "that signed the scheduler's and workers' certificates, and this client's "
                f"certificate and key signed by it (see {DOCS})")
        for name, value in given.items():
            assert value is not None
            path = Path(value)
            if not path.is_file():
                raise ClusterError(f"{_FLAGS[name]} {value}: no such file")
            try:
                path.open("rb").close()
            except OSError as error:
                raise ClusterError(f"{_FLAGS[name]} {value}: cannot be read "
                                   f"({error.strerror})") from error

    @property
    def scheme(self) -> str:
        return self.address.split("://", 1)[0]

    @property
    def host(self) -> str:
        return _split(self.address)[1]

    @property
    def is_local(self) -> bool:
        """The scheduler is on this machine (a loopback address)."""
        return is_loopback(self.host)

    def security(self) -> Any:
        """Dask's :class:`~distributed.security.Security` for this address (None for tcp)."""
        if self.scheme != "tls":
            return None
        from distributed.security import Security

        return Security(tls_ca_file=str(self.tls_ca_file), tls_client_cert=str(self.tls_cert),
                        tls_client_key=str(self.tls_key), require_encryption=True)


def _host_text(host: str) -> str:
    return f"[{host}]" if ":" in host else host


def _split(address: str) -> tuple[str, str, int]:
    """``(scheme, host, port)`` of ``address``; the error says what is wrong and what to write."""
    example = "write tls://HOST:PORT (or tcp://127.0.0.1:PORT for a scheduler on this machine)"
    if not isinstance(address, str) or "://" not in address:
        raise ClusterError(f"--scheduler {address!r} has no scheme; {example}")
    parts = urlsplit(address)
    if parts.scheme not in SCHEMES:
        raise ClusterError(f"--scheduler {address}: scheme {parts.scheme!r} is not supported; "
                           f"{example}")
    if parts.path not in ("", "/") or parts.query or parts.fragment or parts.username:
        raise ClusterError(f"--scheduler {address}: only scheme://host:port is accepted; "
                           f"{example}")
    try:
        port = parts.port
    except ValueError:
        raise ClusterError(f"--scheduler {address}: the port must be a number from 1 to "
                           f"65535; {example}") from None
    host = parts.hostname
    if not host:
        raise ClusterError(f"--scheduler {address} names no host; {example}")
    if port == 0:
        raise ClusterError(f"--scheduler {address}: port 0 is not a scheduler's port; {example}")
    return parts.scheme, host, DEFAULT_PORT if port is None else port


def settings_from(*, scheduler: str | None, tls_ca_file: str | None, tls_cert: str | None,
                  tls_key: str | None, insecure: bool,
                  environ: Mapping[str, str] | None = None) -> ClusterSettings | None:
    """The cluster settings from options, falling back to :data:`ENV`; None without a
    scheduler (a local render). TLS options without a scheduler are an error."""
    env = os.environ if environ is None else environ
    options = {"tls_ca_file": tls_ca_file, "tls_cert": tls_cert, "tls_key": tls_key}
    address = scheduler if scheduler is not None else env.get(ENV["scheduler"]) or None
    if address is None:
        given = [_FLAGS[name] for name, value in options.items() if value is not None]
        if given or insecure:
            flags = ", ".join(given + (["--insecure"] if insecure else []))
            raise ClusterError(f"{flags} given without --scheduler (or ${ENV['scheduler']}); "
                               "they apply to a render on a Dask cluster only")
        return None
    if address.startswith("tcp://"):
        # Certificates in the environment are for tls:// addresses: a tcp:// one ignores them
        # (given as options, they are an error: ClusterSettings says so).
        files = options
    else:
        files = {name: value if value is not None else env.get(ENV[name]) or None
                 for name, value in options.items()}
    return ClusterSettings(address, insecure=insecure,
                           **{name: Path(value) if value is not None else None
                              for name, value in files.items()})
