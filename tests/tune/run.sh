#!/usr/bin/env bash
# The tuned gain files strato paper's "Tuned" section runs (scenarios/tuned/) against the code:
# scenarios/tuned/regenerate.sh runs here at a small budget (a full regeneration, budget 240 per
# law, is 280 CPU-seconds: too slow for every run), its files must be scenarios strato accepts,
# name their tune on the line tune/output.rs writes, and agree with the shipped files on every
# line but the comments and the tuned gains (the base scenario and the file format have not
# drifted). That a tune is deterministic (the same seed and budget give the same bytes at any
# --jobs) is cli/tests/tune.rs's, on a shorter campaign: one budget-16 regeneration here.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
cargo build --release -q -p strato-cli
export STRATO="$root/target/release/strato"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); echo "[tune] ok: $1"; else fail=$((fail + 1)); echo "[tune] FAILED: $1"; fi; }

BUDGET=16 DEST="$out/a" scenarios/tuned/regenerate.sh
# Lines that a tune moves: the gains of either law.
gains='^(r1|r2|k1|k2|c1|c2|rho_s|eta) = '
for law in bnftsmc bsmc; do
  fresh="$out/a/$law.toml"
  shipped="scenarios/tuned/$law.toml"
  check "$law: the fresh file is a valid scenario" "'$STRATO' scenario --check '$fresh'"
  check "$law: the shipped file is a valid scenario" "'$STRATO' scenario --check '$shipped'"
  check "$law: the fresh file names its tune" "grep -q '^# Tuned by \`strato tune paper.toml --law $law --budget 16 --seed 1\`' '$fresh'"
  check "$law: the shipped file names its tune with a budget and a seed" \
    "grep -Eq '^# Tuned by \`strato tune paper.toml --law $law --budget [0-9]+ --seed [0-9]+\`' '$shipped'"
  check "$law: the shipped file agrees with a fresh tune outside the gains (else run scenarios/tuned/regenerate.sh)" \
    "diff <(grep -v '^#' '$shipped' | grep -Ev '$gains') <(grep -v '^#' '$fresh' | grep -Ev '$gains')"
done
echo "tune: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
