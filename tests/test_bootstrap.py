"""The set-up script behind the README's commands says what to do when it cannot install."""

from __future__ import annotations

import json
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


def _fake_debian(folder: Path, installed: tuple[str, ...], tools: tuple[str, ...]) -> str:
    """A PATH whose dpkg-query knows only ``installed`` and that holds stand-ins of ``tools``
    (``node``, ``npm``), so what the script asks for does not depend on this machine."""
    path = _path_without_sudo(folder)
    bin_dir = Path(path)
    (bin_dir / "dpkg-query").unlink()
    known = " ".join(installed)
    (bin_dir / "dpkg-query").write_text(
        '#!/bin/bash\nfor pkg in ' + known + '; do\n'
        '  if [[ "${@: -1}" == "$pkg" ]]; then printf "install ok installed"; exit 0; fi\n'
        'done\nexit 1\n')
    for tool in tools:
        (bin_dir / tool).write_text("#!/bin/bash\nexit 0\n")
    for file in bin_dir.iterdir():
        if not file.is_symlink():
            file.chmod(0o755)
    return path


def test_without_node_it_asks_for_debians_nodejs_and_npm() -> None:
    with tempfile.TemporaryDirectory(dir="/tmp") as folder:
        os.chmod(folder, 0o755)
        path = _fake_debian(Path(folder), installed=("pkg-config",), tools=())
        result = _bootstrap(Path(folder), as_nobody=os.geteuid() == 0, path=path)
    assert result.returncode == 1
    assert f"apt-get install -y --no-install-recommends {ABSENT} nodejs npm" in result.stderr


def test_with_a_node_of_its_own_it_asks_for_no_debian_node() -> None:
    with tempfile.TemporaryDirectory(dir="/tmp") as folder:
        os.chmod(folder, 0o755)
        path = _fake_debian(Path(folder), installed=("pkg-config",), tools=("node", "npm"))
        result = _bootstrap(Path(folder), as_nobody=os.geteuid() == 0, path=path)
    assert result.returncode == 1
    assert result.stderr.rstrip().endswith("then run this command again")
    assert f"apt-get install -y --no-install-recommends {ABSENT}\n" in result.stderr


def test_the_set_up_installs_the_scorm_tests_runtime_from_its_lock_file() -> None:
    script = BOOTSTRAP.read_text(encoding="utf-8")
    lock = json.loads((ROOT / "tests" / "scorm" / "package-lock.json").read_text("utf-8"))
    package = json.loads((ROOT / "tests" / "scorm" / "package.json").read_text("utf-8"))
    assert "(cd tests/scorm && npm ci " in script  # the lock file's exact versions, no others
    pinned = package["dependencies"]["scorm-again"]
    assert pinned[0].isdigit()  # an exact version, not a range
    assert lock["packages"]["node_modules/scorm-again"]["version"] == pinned
    assert "tests/scorm/package-lock.json" in (ROOT / "Makefile").read_text(encoding="utf-8")
