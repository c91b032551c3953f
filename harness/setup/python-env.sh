#!/bin/bash
# Create the project's virtual environment with the pinned dependencies of
# pyproject.toml and install the project into it (editable). Skips the work when
# the environment is newer than pyproject.toml.
#
# Usage: python-env.sh VENV_DIR
set -euo pipefail
venv="$1"
repo="$(cd "$(dirname "$0")/../.." && pwd)"
stamp="$venv/.installed"

if [ -f "$stamp" ] && [ "$stamp" -nt "$repo/pyproject.toml" ] && [ -x "$venv/bin/harness" ]; then
    echo "setup: Python environment ready at $venv"
    exit 0
fi

python="${PYTHON:-python3}"
"$python" -c 'import sys; assert sys.version_info >= (3, 11), sys.version' \
    || { echo "setup: Python >= 3.11 required ($python)" >&2; exit 1; }
[ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
"$venv/bin/python" -m pip install -q -e "$repo"
touch "$stamp"
echo "setup: Python environment ready at $venv"
