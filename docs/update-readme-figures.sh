#!/usr/bin/env bash
# Regenerates the figures and the Table 2 text shown in README.md from `strato paper`.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release -q -- paper --out out/paper | tee docs/paper-output.txt
mkdir -p docs/figures
for f in fig08_position_error fig13_torques fig14_observer_error_position; do
  cp "out/paper/$f.svg" docs/figures/
done
