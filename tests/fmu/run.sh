#!/usr/bin/env bash
# FMU tests: package both FMUs (linux64 and win64) and the SSP, fuzz the FMI call sequences, then
# check the FMUs through fmpy and fmpy.ssp, fmu-manipulation-toolbox, fmipp, a C importer (natively, as
# win64 under wine, under valgrind) and rust-fmi, and measure the FMI layer's cost. Run from
# anywhere; installs what it needs (idempotent).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export CARGO_TERM_COLOR=never

# mingw-w64 and rustup's GNU Windows target build the win64 DLLs; wine runs them.
tests/setup/apt.sh libclang-dev binutils gcc libc6-dev valgrind gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 wine64
installed_targets=$(rustup target list --installed)
grep -qx x86_64-pc-windows-gnu <<< "$installed_targets" || rustup target add x86_64-pc-windows-gnu
bash tests/setup/python.sh

echo "[fmu] build strato (the native reference) and package the FMUs"
cargo build --release -p strato-cli
cargo build --release -p strato-fmu --bin package-fmus
target/release/package-fmus | tee "$root/target/package-fmus.log"
# Both platforms must be built here (the packager skips one only when its toolchain is absent).
if grep -q skipped "$root/target/package-fmus.log"; then echo "[fmu] a platform was skipped"; exit 1; fi

echo "[fmu] call-sequence fuzzing (10 000 random sequences per FMU, fixed seed), then a sample under valgrind"
cargo test --release -p strato-fmu --test call_sequences -- --nocapture 2>&1 | grep -E "sequences|test result"
fuzz_bin=$(cargo test --release -p strato-fmu --test call_sequences --no-run --message-format=json 2>/dev/null \
  | sed -n 's/.*"executable":"\([^"]*call_sequences[^"]*\)".*/\1/p' | tail -1)
STRATO_FUZZ_CASES=300 valgrind -q --error-exitcode=9 --leak-check=full --show-leak-kinds=definite \
  --errors-for-leak-kinds=definite "$fuzz_bin" --test-threads=1 --nocapture 2>&1 | grep -E "sequences|test result|==[0-9]+=="

echo "[fmu] build the rust-fmi harness (second importer, native grid reference, benchmark)"
export STRATO_FMU_DIR="$root/target/fmu"
export CARGO_TARGET_DIR="$root/target/fmu-import"
cargo build --release --manifest-path tests/fmu/import/Cargo.toml
export STRATO_FMU_HARNESS="$CARGO_TARGET_DIR/release/strato-fmu-import"

echo "[fmu] fmipp (FMI++), built from its PyPI sdist without SUNDIALS"
bash tests/fmu/fmipp/install.sh

echo "[fmu] pytest (fmpy, fmpy.ssp, fmu-manipulation-toolbox, fmipp)"
.venv/bin/python -m pytest -q tests/fmu

echo "[fmu] rust-fmi importer: the packaged controller against strato-core, both observers, varying H"
cargo test --release --manifest-path tests/fmu/import/Cargo.toml

echo "[fmu] the same run under valgrind memcheck: no invalid access, no definite leak"
test_bin=$(ls -t "$CARGO_TARGET_DIR"/release/deps/controller_fmu-* | grep -v '\.d$' | sed -n 1p)
valgrind -q --error-exitcode=9 --leak-check=full --show-leak-kinds=definite --errors-for-leak-kinds=definite "$test_bin"

echo "[fmu] no heap allocation per step"
bash tests/fmu/no_allocation_per_step.sh "$CARGO_TARGET_DIR/release/strato-fmu-import"

echo "[fmu] benchmark: the FMI layer's cost per controller step"
cargo run -q --release --manifest-path tests/fmu/import/Cargo.toml -- 20000 15
bash tests/fmu/bench_instructions.sh "$CARGO_TARGET_DIR/release/strato-fmu-import"
