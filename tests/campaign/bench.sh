#!/usr/bin/env bash
# Benchmark (issue 6, not an assertion): cases per second of 60 s cases (bench60.toml: 40 sampled
# cases at dt = 1 ms), native `strato campaign --jobs 1` and `--jobs 2` (best of REPEAT runs),
# and the Dask/FMU path on a 2-worker LocalCluster. Run tests/campaign/run.sh first (builds).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
strato="$target/release/strato"
cfg=tests/campaign/bench60.toml
repeat=${REPEAT:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
runs=$(sed -n 's/^runs = //p' "$cfg")
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
TIMEFORMAT='%R %U %S'
for jobs in 1 2; do
  best=
  for _ in $(seq "$repeat"); do
    rm -rf "$out/n"
    t=$( { time "$strato" campaign "$cfg" --out "$out/n" --jobs "$jobs" >/dev/null 2>&1; } 2>&1 )
    best=$(python3 -c "t='$t'.split(); b='$best'.split(); print(' '.join(t if not b or float(t[0]) < float(b[0]) else b))")
  done
  python3 -c "w, u, s = map(float, '$best'.split()); print(f'native --jobs $jobs: $runs cases in {w:.2f} s wall = {$runs/w:.2f} cases/s (CPU {u+s:.2f} s = {$runs/(u+s):.2f} cases per CPU-second)')"
done
if [ "${DASK:-1}" = 1 ]; then
  rm -rf "$out/d"
  s=$(date +%s.%N)
  STRATO="$strato" STRATO_FMU_DIR="${STRATO_FMU_DIR:-$target/campaign-tests/fmu}" \
    "$root/.venv/bin/python" python/strato_campaign.py "$cfg" --out "$out/d" --workers 2 >/dev/null
  e=$(date +%s.%N)
  python3 -c "t=$e-$s; print(f'dask/FMU, 2 workers (incl. cluster start): $runs cases in {t:.2f} s = {$runs/t:.2f} cases/s')"
  cmp -s "$out/n/cases.csv" "$out/d/cases.csv" && echo "dask/FMU CSV = native CSV (bytes)" || echo "dask/FMU CSV differs from native"
fi
