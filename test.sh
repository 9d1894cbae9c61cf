#!/usr/bin/env bash
# The whole test suite, from a fresh machine: installs what it needs, then runs every test.
# Setup runs once (one apt-get, rustup targets, the shared Python venv) while fmt and clippy
# run, then the independent suites run concurrently (they share target/; cargo serializes on its lock),
# each writing its own log, printed whole when it ends with a pass/fail line. tests/docs runs
# last, alone: it repackages target/fmu and rebuilds wasm/www, which the fmu and wasm suites
# read. The end is a table of wall times and counts. Exit status 1 if any part failed.
set -euo pipefail
cd "$(dirname "$0")"
root=$PWD
export CARGO_TERM_COLOR=never
start=$SECONDS
logs="${CARGO_TARGET_DIR:-$root/target}/test-logs"
rm -rf "$logs" && mkdir -p "$logs"

names=()
declare -A seconds status
part() { # part NAME COMMAND...: runs it in the foreground, logged like a suite
  local name=$1 t0=$SECONDS rc=0
  shift
  echo "== $name"
  "$@" > "$logs/$name.log" 2>&1 || rc=$?
  finish "$name" "$rc" $((SECONDS - t0))
}
finish() { # finish NAME RC SECONDS: prints the log and the verdict
  names+=("$1")
  seconds[$1]=$3
  status[$1]=$2
  cat "$logs/$1.log"
  if [ "$2" -eq 0 ]; then echo "== $1: passed in $3 s"; else echo "== $1: FAILED (exit $2) in $3 s"; fi
}
setup() {
  # Every Debian package of every suite in one apt-get run; each suite asks again for its own
  # (a no-op then), so a suite still runs alone from a fresh machine.
  tests/setup/apt.sh libclang-dev valgrind pkg-config gcc g++ python3 python3-venv python3-dev file sudo \
    gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user qemu-system-arm binutils-arm-none-eabi clang \
    binutils libc6-dev gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 wine64 \
    swig libboost-filesystem-dev libboost-system-dev chromium
  command -v npm > /dev/null || tests/setup/apt.sh nodejs npm
  local installed
  installed=$(rustup target list --installed)
  for target in aarch64-unknown-linux-gnu thumbv7em-none-eabihf x86_64-pc-windows-gnu wasm32-unknown-unknown; do
    grep -qx "$target" <<< "$installed" || rustup target add "$target"
  done
  # The venv that the campaign and fmu suites share, made before they run side by side.
  bash tests/setup/python.sh
}

# Downloads and installs (network and disk) overlap with fmt and clippy (CPU), which need only
# the Rust toolchain.
installed_components=$(rustup component list --installed 2>/dev/null)
for component in rustfmt clippy; do
  grep -q "^$component" <<< "$installed_components" || rustup component add "$component"
done
setup_t0=$SECONDS
setup > "$logs/setup.log" 2>&1 &
setup_pid=$!
part fmt cargo fmt --all --check
# The dev profile: clippy runs nothing, so nothing of it needs optimising.
part clippy cargo clippy --workspace --all-targets -q -- -D warnings
setup_rc=0
wait "$setup_pid" || setup_rc=$?
finish setup "$setup_rc" $((SECONDS - setup_t0))
if [ "$setup_rc" -ne 0 ]; then
  echo "== setup failed: no suite can run"
  exit 1
fi

# What most suites run first, built before they start so that their own work overlaps the
# workspace tests' build instead of queueing behind it on cargo's lock.
part build cargo build --release -q -p strato-cli -p strato-ffi

# The concurrent suites: the workspace's cargo tests and every tests/*/run.sh but docs, the
# longest first so that the short ones fill in behind them.
declare -A suite=()
order=()
for f in tests/fmu/run.sh tests/c/run.sh tests/wasm/run.sh tests/*/run.sh; do
  name=$(basename "$(dirname "$f")")
  if [ "$name" != docs ] && [ -z "${suite[$name]:-}" ]; then
    suite[$name]="bash $f"
    order+=("$name")
  fi
done
suite[workspace]="cargo test --workspace --all-targets --release"
order+=(workspace)
declare -A pid_of began
for name in "${order[@]}"; do
  began[$name]=$SECONDS
  bash -c "${suite[$name]}" > "$logs/$name.log" 2>&1 &
  pid_of[$!]=$name
  echo "== started $name (pid $!)"
done
while [ ${#pid_of[@]} -gt 0 ]; do
  rc=0
  wait -n -p done_pid "${!pid_of[@]}" || rc=$?
  name=${pid_of[$done_pid]}
  unset "pid_of[$done_pid]"
  finish "$name" "$rc" $((SECONDS - began[$name]))
done

part docs bash tests/docs/run.sh

# Counts of the tests inside each part, read from its log (cargo test, pytest, node:test and the
# scripts' own "N passed, N failed" lines); a part without such a line shows "-".
echo
echo "== summary ($((SECONDS - start)) s in all)"
printf '%-10s %-7s %8s %8s %8s\n' part result seconds passed failed
ok=0
bad=0
for name in "${names[@]}"; do
  read -r p f < <(python3 - "$logs/$name.log" <<'PY'
import re, sys
text = open(sys.argv[1], errors="replace").read()
pats = [r"test result: \w+\. (\d+) passed; (\d+) failed",  # cargo test
        r"^\w*:? ?(\d+) passed, (\d+) failed",               # the scripts' own lines
        r"^ℹ pass (\d+)\n(?:.*\n)*?ℹ fail (\d+)"]            # node:test
p = f = 0
found = False
for pat in pats:
    for m in re.finditer(pat, text, re.M):
        p, f, found = p + int(m.group(1)), f + int(m.group(2)), True
for m in re.finditer(r"^=*\s*((?:\d+ \w+,? ?)+)in [\d.]+s", text, re.M):  # pytest's closing line
    found = True
    p += sum(int(n) for n in re.findall(r"(\d+) passed", m.group(1)))
    f += sum(int(n) for n in re.findall(r"(\d+) (?:failed|error)", m.group(1)))
print(f"{p} {f}" if found else "- -")
PY
  )
  result=passed
  if [ "${status[$name]}" -ne 0 ]; then result=FAILED; bad=$((bad + 1)); else ok=$((ok + 1)); fi
  printf '%-10s %-7s %8s %8s %8s\n' "$name" "$result" "${seconds[$name]}" "$p" "$f"
done
echo "$ok passed, $bad failed (parts; logs in $logs)"
[ "$bad" -eq 0 ]
