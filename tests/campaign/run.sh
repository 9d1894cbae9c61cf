#!/usr/bin/env bash
# Lint and format of the Python package and its tests (ruff), then the Dask campaign runner
# (python/strato_campaign.py, installed from python/) against the native `strato campaign`:
# native mode on a scheduler and two worker processes (the example campaign, a killed worker, a
# resume) and FMU mode (the packaged FMUs, a plant FMU with other names). The FMUs are packaged
# into a private folder so that a parallel repackaging of target/fmu cannot change them under the
# test.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
"$root/tests/setup/apt.sh" libclang-dev python3 python3-venv
"$root/tests/setup/python.sh"
target="${CARGO_TARGET_DIR:-$root/target}"
echo "[campaign] cargo build --release -p strato-cli"
cargo build --release -q -p strato-cli
echo "[campaign] package the FMUs"
cargo run --release -q -p strato-fmu --bin package-fmus -- --out "$target/campaign-tests/fmu" >/dev/null
export STRATO="$target/release/strato" STRATO_FMU_DIR="$target/campaign-tests/fmu"
echo "[campaign] ruff check, ruff format --check (python/, tests/campaign/)"
"$root/.venv/bin/ruff" check python tests/campaign
"$root/.venv/bin/ruff" format --check python tests/campaign
echo "[campaign] pytest tests/campaign"
"$root/.venv/bin/python" -m pytest -c python/pyproject.toml --rootdir "$root" tests/campaign
