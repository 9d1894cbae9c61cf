#!/usr/bin/env bash
# Builds the wasm package (wasm/pkg) and everything the demo page needs into wasm/www:
# cargo (wasm32-unknown-unknown, release) -> wasm-bindgen --target web -> wasm-opt (npm binaryen)
# -> copied with the page's npm dependencies (uPlot, three.js) into www/pkg and www/vendor.
# Installs its tools when missing: the wasm32 target, wasm-bindgen-cli of exactly the version
# pinned in wasm/Cargo.toml, and the page's npm packages (npm ci, from package-lock.json).
# STRATO_WASM_OPT=0 skips wasm-opt.
set -euo pipefail
wasm="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$wasm")"
cd "$root"
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
target_dir="${CARGO_TARGET_DIR:-$root/target}"

version="$(sed -n 's/^wasm-bindgen = "=\([0-9.]*\)".*/\1/p' wasm/Cargo.toml)"
[ -n "$version" ] || { echo "build.sh: no pinned wasm-bindgen = \"=x.y.z\" in wasm/Cargo.toml" >&2; exit 1; }

command -v npm >/dev/null || { echo "build.sh: needs node and npm (e.g. apt-get install nodejs npm)" >&2; exit 1; }
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  echo "[wasm] rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
# The CLI must be the crate's exact version, or the generated JS refuses the module.
# No --locked: the CLI's lockfile pins a crate the registry no longer serves.
if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $version" ]; then
  echo "[wasm] cargo install wasm-bindgen-cli --version $version (a few minutes, once)"
  # --force: a binary removed by hand leaves cargo believing it is still installed.
  cargo install --force wasm-bindgen-cli --version "$version"
fi
if [ ! -f wasm/www/node_modules/.package-lock.json ] || [ wasm/www/package-lock.json -nt wasm/www/node_modules/.package-lock.json ]; then
  echo "[wasm] npm ci (wasm/www)"
  (cd wasm/www && npm ci --no-audit --no-fund --loglevel=error)
fi

echo "[wasm] cargo build --release --target wasm32-unknown-unknown -p strato-wasm"
# For this build only (env and --config, so the shared release profile is untouched): one codegen
# unit and LTO for speed; the JSON boundary (serde, and this crate, where serde's generic code is
# instantiated) optimized for size, which keeps the .wasm well inside its 150 KB gzip budget while
# core's step keeps opt-level 3.
size_opt=()
for p in serde serde_core serde_json strato-wasm; do size_opt+=(--config "profile.release.package.$p.opt-level=\"z\""); done
CARGO_PROFILE_RELEASE_LTO=true CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
  cargo build --release --target wasm32-unknown-unknown -p strato-wasm "${size_opt[@]}"
raw="$target_dir/wasm32-unknown-unknown/release/strato_wasm.wasm"

echo "[wasm] wasm-bindgen --target web -> wasm/pkg"
find wasm/pkg -maxdepth 1 -type f ! -name package.json -delete 2>/dev/null || true
wasm-bindgen --target web --out-dir wasm/pkg --out-name strato_wasm "$raw"

if [ "${STRATO_WASM_OPT:-1}" != 0 ]; then
  echo "[wasm] wasm-opt -O3 (npm binaryen)"
  wasm/www/node_modules/.bin/wasm-opt -O3 wasm/pkg/strato_wasm_bg.wasm -o wasm/pkg/strato_wasm_bg.opt.wasm
  mv wasm/pkg/strato_wasm_bg.opt.wasm wasm/pkg/strato_wasm_bg.wasm
fi

echo "[wasm] copying the package and the page's npm dependencies into wasm/www"
rm -rf wasm/www/pkg wasm/www/vendor
mkdir -p wasm/www/pkg wasm/www/vendor/uplot wasm/www/vendor/three
cp wasm/pkg/strato_wasm.js wasm/pkg/strato_wasm_bg.wasm wasm/pkg/strato_wasm.d.ts wasm/www/pkg/
nm=wasm/www/node_modules
cp "$nm/uplot/dist/uPlot.esm.js" "$nm/uplot/dist/uPlot.min.css" "$nm/uplot/LICENSE" wasm/www/vendor/uplot/
cp "$nm/three/build/three.module.js" "$nm/three/build/three.core.js" "$nm/three/LICENSE" \
  "$nm/three/examples/jsm/controls/OrbitControls.js" wasm/www/vendor/three/

size="$(stat -c %s wasm/pkg/strato_wasm_bg.wasm)"
gz="$(gzip -9 -c wasm/pkg/strato_wasm_bg.wasm | wc -c)"
echo "[wasm] strato_wasm_bg.wasm: $size bytes, $gz bytes gzipped"
echo "[wasm] done: ./wasm/serve.sh serves wasm/www on http://127.0.0.1:8000/"
