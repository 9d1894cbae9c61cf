#!/usr/bin/env bash
# Creates .venv at the repository root with what the Python tests need and the strato-campaign
# package (idempotent).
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
# The strato-campaign package from python/ (not editable: the Dask workers must not see the
# checkout), reinstalled when its files change; its dependencies are the pinned ones above.
pkg_stamp="$venv/.strato-campaign-package"
pkg_hash="$(cat "$root/python/pyproject.toml" "$root/python/strato_campaign.py" | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$pkg_stamp" 2>/dev/null)" != "$pkg_hash" ]; then
  echo "[setup] pip install ./python (strato-campaign)"
  "$venv/bin/pip" install -q --disable-pip-version-check --no-deps --force-reinstall "$root/python"
  "$venv/bin/pip" check -q --disable-pip-version-check >/dev/null || "$venv/bin/pip" check
  echo "$pkg_hash" >"$pkg_stamp"
fi
