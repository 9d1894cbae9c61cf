#!/usr/bin/env bash
# FMU tests (issue 3): package both FMUs, then check them through fmpy (pytest) and through a
# second importer (rust-fmi), and measure the FMI layer's cost. Run from anywhere; installs what
# it needs (idempotent).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export CARGO_TERM_COLOR=never

tests/setup/apt.sh libclang-dev binutils gcc libc6-dev
bash tests/setup/python.sh

echo "[fmu] build strato (the native reference) and package the FMUs"
cargo build --release -p strato-cli
cargo build --release -p strato-fmu --bin package-fmus
target/release/package-fmus

echo "[fmu] pytest (fmpy)"
.venv/bin/python -m pytest -q tests/fmu

echo "[fmu] rust-fmi importer: the packaged controller, 1 s against strato-core"
export STRATO_FMU_DIR="$root/target/fmu"
export CARGO_TARGET_DIR="$root/target/fmu-import"
cargo test --release --manifest-path tests/fmu/import/Cargo.toml

echo "[fmu] benchmark: the FMI layer's cost per controller step"
cargo run -q --release --manifest-path tests/fmu/import/Cargo.toml -- 100000
