#!/usr/bin/env bash
# Creates .venv at the repository root with what the Python tests need (idempotent).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
venv="$root/.venv"
stamp="$venv/.strato-requirements"
req="$root/tests/setup/requirements.txt"
if [ ! -x "$venv/bin/python" ]; then
  echo "[setup] python venv"
  python3 -m venv "$venv"
fi
if ! cmp -s "$req" "$stamp" 2>/dev/null; then
  echo "[setup] pip install -r tests/setup/requirements.txt"
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$req"
  cp "$req" "$stamp"
fi
