#!/usr/bin/env bash
# Builds the demo (wasm/build.sh) and serves wasm/www on http://127.0.0.1:8000/ (Ctrl-C stops).
# Python's http.server sends .wasm as application/wasm, which streaming instantiation needs.
set -euo pipefail
wasm="$(cd "$(dirname "$0")" && pwd)"
"$wasm/build.sh"
port="${PORT:-8000}"
echo "[wasm] open http://127.0.0.1:$port/"
cd "$wasm/www"
exec python3 -m http.server "$port" --bind 127.0.0.1
