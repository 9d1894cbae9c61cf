#!/usr/bin/env bash
# The whole test suite, from a fresh machine: installs what it needs, then runs every test.
set -euo pipefail
cd "$(dirname "$0")"
export CARGO_TERM_COLOR=never

# libclang for fmi-sys (bindgen); valgrind for the C memory checks.
tests/setup/apt.sh libclang-dev valgrind pkg-config

echo "== cargo test (workspace)"
# --release: the tests share one optimised build with the FMU, C and CLI artefacts below, and
# the scenario tests run at full speed.
cargo test --workspace --all-targets --release

for part in tests/*/run.sh; do
  echo "== $part"
  bash "$part"
done
echo "== all test suites passed"
