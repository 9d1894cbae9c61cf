#!/usr/bin/env bash
# Regenerates the tuned gain files that `strato paper`'s "Tuned" section runs: both laws tuned by
# `strato tune` on paper.toml (the paper scenario, objective IAE of zeta_e) with the same seed and
# budget, each tuned.toml copied to bnftsmc.toml and bsmc.toml here. Then run
# docs/update-readme-figures.sh: the paper output quotes these files.
#   scenarios/tuned/regenerate.sh            # the shipped files (budget 240 each, seed 1)
#   BUDGET=16 DEST=/tmp/x scenarios/tuned/regenerate.sh   # a quick check elsewhere (CI)
# STRATO names the binary (default: target/release/strato, built first).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
budget=${BUDGET:-240}
seed=${SEED:-1}
dest=${DEST:-$here}
if [ -z "${STRATO:-}" ]; then
  (cd "$root" && cargo build --release -q -p strato-cli)
  STRATO="$root/target/release/strato"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$dest"
for law in bnftsmc bsmc; do
  "$STRATO" tune "$here/paper.toml" --law "$law" --budget "$budget" --seed "$seed" --out "$work/$law" --quiet \
    > "$work/$law.txt"
  { echo "# scenarios/tuned/$law.toml: made by scenarios/tuned/regenerate.sh from paper.toml beside it; strato paper's"
    echo "# \"Tuned\" section runs it (tests/tune/run.sh checks it against a fresh tune of a smaller budget)."
    cat "$work/$law/tuned.toml"; } > "$dest/$law.toml"
  grep '^best:' "$work/$law.txt" | sed "s/^/$law /"
done
echo "wrote $dest/bnftsmc.toml and $dest/bsmc.toml (budget $budget, seed $seed)"
