#!/usr/bin/env bash
# What publishing needs: `cargo package -p strato-core` (crates.io metadata, the readme and
# license files, no path-only dependency, and the packaged crate building on its own) and the
# workspace's rustdoc with warnings as errors.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
pass=0
fail=0
check() { # check NAME COMMAND...
  local name=$1
  shift
  if "$@"; then pass=$((pass + 1)); echo "[package] ok: $name"; else fail=$((fail + 1)); echo "[package] FAILED: $name"; fi
}
check "rustdoc of the workspace, warnings are errors" env RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps -q
# --allow-dirty: a working tree under edit packages as it is; a clean clone is clean anyway.
check "cargo package -p strato-core (and the packaged crate builds)" cargo package -p strato-core --allow-dirty -q
echo "package: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
