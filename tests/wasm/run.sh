#!/usr/bin/env bash
# Tests of the wasm package and the demo page (issue 5), from a fresh machine:
#  - installs Chromium (apt) and playwright-core (npm ci, tests/wasm/package-lock.json),
#  - builds the package and the page (wasm/build.sh) and the CLI (release),
#  - writes the CLI's 60 s metrics for both laws and both measurement modes as the reference,
#  - runs the node test of the package and the Playwright test of the page (node:test).
# Outputs (reference JSON, screenshot) go to target/wasm-test/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

tests/setup/apt.sh chromium
# node and npm come with the machine image; Debian's packages are the fallback.
command -v npm >/dev/null || tests/setup/apt.sh nodejs npm
if [ ! -f tests/wasm/node_modules/.package-lock.json ] || [ tests/wasm/package-lock.json -nt tests/wasm/node_modules/.package-lock.json ]; then
  (cd tests/wasm && npm ci --no-audit --no-fund --loglevel=error)
fi
./wasm/build.sh
cargo build --release -p strato-cli

target_dir="${CARGO_TARGET_DIR:-$root/target}"
strato="$target_dir/release/strato"
out="$target_dir/wasm-test"
mkdir -p "$out"
for law in bnftsmc bsmc; do
  for m in continuous sampled; do
    # stderr carries the CLI's sampled-mode bias warning, not part of the JSON.
    "$strato" simulate --duration 60 --json --law "$law" --measurement "$m" \
      >"$out/cli-$law-$m.json" 2>"$out/cli-$law-$m.stderr"
  done
done
# A lower sample rate (200 Hz) for the page's rate control: the sampled observer's bias grows.
"$strato" simulate --duration 60 --json --measurement sampled --dt 0.005 \
  >"$out/cli-bnftsmc-sampled-200hz.json" 2>"$out/cli-bnftsmc-sampled-200hz.stderr"
"$strato" simulate --duration 60 --json --law bsmc --measurement sampled --dt 0.005 \
  >"$out/cli-bsmc-sampled-200hz.json" 2>"$out/cli-bsmc-sampled-200hz.stderr"

export STRATO_ROOT="$root" STRATO_WASM_TEST_OUT="$out"
node --test --test-reporter=spec tests/wasm/package.test.mjs tests/wasm/page.test.mjs
