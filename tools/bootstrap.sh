#!/usr/bin/env bash
# Set-up behind `make lessons` and `make test`: the Debian packages Manim needs, a virtual
# environment in .venv and the project installed into it in editable mode. Every machine of a
# render cluster (docs/CLUSTER.md) is set up by this same script, from the same commit.
#
# Usage: tools/bootstrap.sh [--system-only]
#
# Make calls this only when .venv/.setup-stamp is missing or older than pyproject.toml or this
# script, so a second run with nothing changed costs nothing. Run it by hand to repair a set-up.
set -euo pipefail

cd "$(dirname "$0")/.."

VENV=.venv
STAMP="$VENV/.setup-stamp"
PYTHON=${PYTHON:-python3}
MIN_PY=3.11

# What Manim needs to build its wheels (pycairo, manimpango), what MathTex needs (latex with
# standalone.cls, dvisvgm) and the browser the page test drives. Node and npm (for the SCORM
# tests' LMS runtime, tests/scorm/) come from Debian's nodejs and npm when `node` is missing.
# BOOTSTRAP_PACKAGES replaces the list; the tests use it to check the messages.
if [[ -n "${BOOTSTRAP_PACKAGES:-}" ]]; then
    read -r -a DEBIAN_PACKAGES <<<"$BOOTSTRAP_PACKAGES"
else
    DEBIAN_PACKAGES=(
        libcairo2-dev libpango1.0-dev pkg-config
        texlive-latex-base texlive-latex-extra texlive-fonts-recommended dvisvgm
        chromium
    )
fi

say() { printf 'setup: %s\n' "$*"; }
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }

missing_packages() {
    local pkg
    for pkg in "$@"; do
        if [[ "$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null)" != "install ok installed" ]]; then
            printf '%s\n' "$pkg"
        fi
    done
}

install_debian_packages() {
    command -v dpkg-query >/dev/null 2>&1 || die "this is not a Debian or Ubuntu system; install by hand \
the equivalents of: ${DEBIAN_PACKAGES[*]} (cairo and pango headers, pkg-config, LaTeX with \
standalone.cls, dvisvgm, Chromium), then run this again with SKIP_SYSTEM_PACKAGES=1"
    local wanted=("${DEBIAN_PACKAGES[@]}")
    # Debian splits venv out of its python3; a Python of our own (pyenv, conda) has it.
    if command -v "$PYTHON" >/dev/null 2>&1 && ! "$PYTHON" -c 'import ensurepip' >/dev/null 2>&1; then
        wanted+=(python3-venv)
    fi
    # A Node of our own (nvm, a distribution's) will do; without one, Debian's.
    if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
        wanted+=(nodejs npm)
    fi
    mapfile -t missing < <(missing_packages "${wanted[@]}")
    if ((${#missing[@]} == 0)); then
        say "Debian packages: all ${#wanted[@]} present"
        return
    fi
    local cmd=(apt-get install -y --no-install-recommends "${missing[@]}")
    say "Debian packages missing: ${missing[*]}"
    if [[ $(id -u) -eq 0 ]]; then
        DEBIAN_FRONTEND=noninteractive apt-get update -qq
        DEBIAN_FRONTEND=noninteractive "${cmd[@]}"
    elif command -v sudo >/dev/null 2>&1; then
        say "installing them with sudo (you may be asked for your password)"
        sudo apt-get update -qq
        sudo DEBIAN_FRONTEND=noninteractive "${cmd[@]}"
    else
        die "not root and no sudo: ask an administrator to run
    apt-get update && ${cmd[*]}
then run this command again"
    fi
}

check_python() {
    command -v "$PYTHON" >/dev/null 2>&1 || die "no $PYTHON found; install Python >= $MIN_PY \
(or set PYTHON=/path/to/python3.11)"
    "$PYTHON" - "$MIN_PY" <<'PY' || die "$PYTHON is too old; Python >= $MIN_PY is needed (set PYTHON=...)"
import sys
major, minor = map(int, sys.argv[1].split("."))
sys.exit(0 if sys.version_info[:2] >= (major, minor) else 1)
PY
}

main() {
    local t0=$SECONDS
    if [[ -n "${SKIP_SYSTEM_PACKAGES:-}" ]]; then
        say "SKIP_SYSTEM_PACKAGES is set: not checking Debian packages"
    else
        install_debian_packages
    fi
    if [[ "${1:-}" == "--system-only" ]]; then
        return
    fi
    check_python
    if [[ ! -x "$VENV/bin/python" ]]; then
        say "creating the virtual environment in $VENV"
        "$PYTHON" -m venv "$VENV"
    fi
    say "installing the project into $VENV (editable, with the test, bench and cluster extras)"
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -e '.[test,bench,cluster]'
    kpsewhich standalone.cls >/dev/null 2>&1 || die "LaTeX is installed but standalone.cls is \
missing; install texlive-latex-extra"
    command -v npm >/dev/null 2>&1 || die "npm is missing (the SCORM tests need it); install \
Debian's nodejs and npm, or a Node of your own"
    say "installing the SCORM tests' LMS runtime (npm ci in tests/scorm)"
    (cd tests/scorm && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
    touch "$STAMP"
    say "done in $((SECONDS - t0)) s"
}

main "$@"
