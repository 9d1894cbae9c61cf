#!/usr/bin/env bash
# The whole test suite, from a fresh machine: installs what it needs, then runs every test.
set -euo pipefail
cd "$(dirname "$0")"
export CARGO_TERM_COLOR=never

# libclang for fmi-sys (bindgen); valgrind for the C memory checks.
tests/setup/apt.sh libclang-dev valgrind pkg-config

echo "== cargo test (workspace)"
cargo test --workspace --all-targets

for part in tests/*/run.sh; do
  echo "== $part"
  bash "$part"
done
echo "== all test suites passed"
