#!/usr/bin/env bash
# Creates target/pyenv, the Python environment of the cross-checks (Pinocchio, ...), once.
# The Rust tests that call Python find it there (or at $VDYN_PYTHON).
set -euo pipefail
cd "$(dirname "$0")/.."
env_dir=target/pyenv
stamp="$env_dir/.requirements"
if [ -x "$env_dir/bin/python" ] && cmp -s tests/requirements.txt "$stamp"; then
  exit 0
fi
python3 -m venv "$env_dir"
"$env_dir/bin/pip" install --quiet --disable-pip-version-check -r tests/requirements.txt
cp tests/requirements.txt "$stamp"
