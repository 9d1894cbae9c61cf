#!/usr/bin/env bash
# Tests of the wasm package and the demo page, from a fresh machine:
#  - installs Chromium (apt) and playwright-core, eslint and prettier (npm ci,
#    tests/wasm/package-lock.json), and lints and format-checks the page and these tests,
#  - builds the package and the page (wasm/build.sh) and the CLI (release),
#  - writes the CLI's metrics for both laws as the reference: 60 s continuous and sampled (the
#    paper's ESO at 1 kHz and 200 Hz), and the 200 s paper scenario sampled at 100 Hz (discrete
#    observer and the paper's ESO) and 1 kHz (the paper's ESO), and with real sensors (SBAS and
#    GPS with the AHRS at 100 Hz, default and declared noise, a 10 Hz GNSS), and in a 10 m/s wind
#    with and without turbulence,
#  - runs the node test of the package and the Playwright test of the page (node:test).
# Outputs (reference JSON, screenshots) go to target/wasm-test/.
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
# Lint and format of the page and its tests first: they need no build (configurations and the
# pinned eslint and prettier in tests/wasm).
echo "[wasm] eslint, prettier --check (wasm/www, tests/wasm)"
tests/wasm/node_modules/.bin/eslint -c tests/wasm/eslint.config.mjs wasm/www tests/wasm
tests/wasm/node_modules/.bin/prettier --config tests/wasm/.prettierrc.json --check \
  wasm/www/*.js wasm/www/*.css wasm/www/*.html tests/wasm/*.mjs tests/wasm/*.js
./wasm/build.sh
cargo build --release -p strato-cli

target_dir="${CARGO_TARGET_DIR:-$root/target}"
strato="$target_dir/release/strato"
out="$target_dir/wasm-test"
mkdir -p "$out"
# The observer is set in scenario files (core's `controller.observer` key), so each reference
# says which observer it ran; the CLI's flags set the rest.
printf '[controller]\nobserver = "eso"\n' >"$out/eso.toml"
printf '[controller]\nobserver = "discrete"\n' >"$out/discrete.toml"
ref() { # ref NAME ARGS...: the CLI's metrics as JSON; stderr (the CLI's sampling advice) apart
  local name="$1"
  shift
  # The package returns the discrete observer's report apart (observerReport()): the CLI's
  # "observer" field goes to its own file (absent: null); the rest the package's metrics() must
  # equal key for key.
  "$strato" simulate "$@" --json 2>"$out/cli-$name.stderr" | python3 -c '
import json, sys
d = json.load(sys.stdin)
with open(sys.argv[1], "w") as f:
    json.dump(d.pop("observer", None), f)
print(json.dumps(d))' "$out/cli-$name.observer.json" >"$out/cli-$name.json"
}
for law in bnftsmc bsmc; do
  # 60 s, the paper's continuous analysis, and sampled at 1 kHz with the paper's ESO.
  ref "$law-continuous" --duration 60 --law "$law" --measurement continuous
  ref "$law-sampled-eso" "$out/eso.toml" --duration 60 --law "$law" --measurement sampled
  # A lower sample rate (200 Hz) for the page's rate control: the paper's ESO is biased there.
  ref "$law-sampled-eso-200hz" "$out/eso.toml" --duration 60 --law "$law" --measurement sampled --dt 0.005
  # The whole 200 s paper scenario as deployed: 100 Hz with the discrete observer (the page's
  # default state), 100 Hz with the paper's ESO (lost), 1 kHz with the paper's ESO.
  ref "$law-discrete-100hz-200s" "$out/discrete.toml" --law "$law" --measurement sampled --dt 0.01
  ref "$law-eso-100hz-200s" "$out/eso.toml" --law "$law" --measurement sampled --dt 0.01
  ref "$law-eso-1khz-200s" "$out/eso.toml" --law "$law" --measurement sampled --dt 0.001
done
# The plant stepped at the sample time (plant_max_step = 10 ms) at 100 Hz.
printf 'plant_max_step = 0.01\n[controller]\nobserver = "discrete"\n' >"$out/discrete-plant10ms.toml"
ref bnftsmc-discrete-100hz-plant10ms-200s "$out/discrete-plant10ms.toml" --measurement sampled --dt 0.01
# Issue 17, real sensors at 100 Hz (SBAS + AHRS, GPS + AHRS): the default gains, the noise declared
# at the classes' std (the figures of core's sensor classes, written here as docs/scenario.md
# gives them, so that a page declaring anything else fails), a 10 Hz GNSS, and with GPS the error
# formed from the estimate (controller.error_source).
sensor_toml() { # sensor_toml NAME POSITION [LINES...]: a 100 Hz scenario with that sensor class
  local name="$1" position="$2"
  shift 2
  { printf 'measurement = "sampled"\ndt = 0.01\n[sensors]\nposition = "%s"\nattitude = "ahrs"\n' "$position"
    for line in "$@"; do printf '%s\n' "$line"; done; } >"$out/$name.toml"
}
sensor_toml sbas sbas
sensor_toml sbas-declared sbas '[controller]' 'measurement_noise = [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017]'
sensor_toml sbas-declared-10hz sbas 'position_rate = 10' '[controller]' \
  'measurement_noise = [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017]'
sensor_toml gps gps
sensor_toml gps-declared gps '[controller]' 'measurement_noise = [2.5, 2.5, 2.5, 0.0035, 0.0035, 0.017]'
sensor_toml gps-declared-estimate gps '[controller]' \
  'measurement_noise = [2.5, 2.5, 2.5, 0.0035, 0.0035, 0.017]' 'error_source = "estimate"'
for law in bnftsmc bsmc; do
  for name in sbas sbas-declared sbas-declared-10hz gps gps-declared gps-declared-estimate; do
    ref "$law-$name" "$out/$name.toml" --law "$law"
  done
done
# Issue 20, wind: 10 m/s blowing north (the page's wind control at direction 0, which sets exactly
# this mean), 60 s at 100 Hz; and with the page's turbulence on (turbulence_probability = 1e-4).
printf 'measurement = "sampled"\ndt = 0.01\nduration = 60\n[wind]\nmean = [10.0, 0.0, 0.0]\n' >"$out/wind-10.toml"
printf 'measurement = "sampled"\ndt = 0.01\nduration = 60\n[wind]\nmean = [10.0, 0.0, 0.0]\nturbulence_probability = 1e-4\n' \
  >"$out/wind-10-turbulent.toml"
for law in bnftsmc bsmc; do
  ref "$law-wind-10" "$out/wind-10.toml" --law "$law"
  ref "$law-wind-10-turbulent" "$out/wind-10-turbulent.toml" --law "$law"
done
# A sensor rate that does not divide the sample rate: the CLI's refusal, compared with the wasm's.
sensor_toml sensors-bad-rate sbas 'position_rate = 30'
rc=0
"$strato" simulate "$out/sensors-bad-rate.toml" --json >/dev/null 2>"$out/cli-sensors-bad-rate.stderr" || rc=$?
echo "$rc" >"$out/cli-sensors-bad-rate.rc"
# BNFTSMC sampled at 5 Hz diverges: the CLI must exit 2 with core's reason (compared with the wasm's).
rc=0
"$strato" simulate --measurement sampled --dt 0.2 --json >"$out/cli-bnftsmc-5hz.json" 2>"$out/cli-bnftsmc-5hz.stderr" || rc=$?
echo "$rc" >"$out/cli-bnftsmc-5hz.rc"

export STRATO_ROOT="$root" STRATO_WASM_TEST_OUT="$out"
node --test --test-reporter=spec tests/wasm/package.test.mjs tests/wasm/page.test.mjs
