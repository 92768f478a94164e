"""The set-up script behind the README's commands says what to do when it cannot install."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BOOTSTRAP = ROOT / "tools" / "bootstrap.sh"
# A package name Debian does not have, so the script always finds it missing.
ABSENT = "collision-lessons-no-such-package"


def _bootstrap(folder: Path, *, as_nobody: bool, path: str) -> subprocess.CompletedProcess[str]:
    """Run a copy of the script from ``folder`` (readable by everyone): the user nobody may not
    enter the clone itself, which may sit in a home folder of mode 0700."""
    tools = folder / "tools"
    tools.mkdir()
    script = tools / BOOTSTRAP.name
    shutil.copy(BOOTSTRAP, script)
    script.chmod(0o755)
    env = {
        "PATH": path,
        "BOOTSTRAP_PACKAGES": f"pkg-config {ABSENT}",
        "HOME": "/tmp",
    }
    setpriv = shutil.which("setpriv") or "setpriv"
    prefix = [setpriv, "--reuid=nobody", "--regid=nogroup", "--clear-groups"] if as_nobody else []
    return subprocess.run(
        [*prefix, "bash", str(script), "--system-only"],
        env=env,
        capture_output=True,
        text=True,
        check=False,
        cwd="/",
    )


def _path_without_sudo(tmp_path: Path) -> str:
    """A PATH holding only the tools the script needs, and no sudo."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for tool in ("bash", "dpkg-query", "id", "dirname", "cat"):
        found = shutil.which(tool)
        assert found, f"{tool} is needed by this test"
        (bin_dir / tool).symlink_to(found)
    return str(bin_dir)


def test_without_root_or_sudo_it_stops_with_the_exact_command() -> None:
    # pytest's tmp_path sits in a folder only root may enter; nobody needs to read this one.
    with tempfile.TemporaryDirectory(dir="/tmp") as folder:
        os.chmod(folder, 0o755)
        # As root (CI) drop to the user nobody; as anyone else the test already is not root.
        result = _bootstrap(Path(folder), as_nobody=os.geteuid() == 0,
                            path=_path_without_sudo(Path(folder)))
    assert result.returncode == 1
    assert "not root and no sudo" in result.stderr
    assert f"apt-get install -y --no-install-recommends {ABSENT}" in result.stderr


def test_with_sudo_it_installs_only_what_is_missing_through_sudo() -> None:
    with tempfile.TemporaryDirectory(dir="/tmp") as folder:
        os.chmod(folder, 0o755)
        path = _path_without_sudo(Path(folder))
        # A stand-in sudo that records what it was asked to run instead of running it.
        fake_sudo = Path(folder) / "bin" / "sudo"
        fake_sudo.write_text('#!/bin/bash\nprintf "sudo %s\\n" "$*"\n')
        fake_sudo.chmod(0o755)
        result = _bootstrap(Path(folder), as_nobody=os.geteuid() == 0, path=path)
    assert result.returncode == 0, result.stderr
    assert (
        f"sudo DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends {ABSENT}"
        in result.stdout
    )
    assert "pkg-config" not in result.stdout.split("missing:")[-1]
