#!/usr/bin/env bash
# C/C++ tests of libstrato (issue 4): the paper's closed loop in C against `strato simulate`
# (shared and static linking, and through the installed pkg-config files), the header as C++17,
# valgrind memcheck, AddressSanitizer/UBSan, the bad-argument program, and the C timing figures.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
here=tests/c
"$root/tests/setup/apt.sh" gcc g++ valgrind pkg-config python3

echo "[c] cargo build --release -p strato-ffi -p strato-cli"
cargo build --release -q -p strato-ffi -p strato-cli
release="${CARGO_TARGET_DIR:-$root/target}/release"
out="${CARGO_TARGET_DIR:-$root/target}/c-tests"
rm -rf "$out" && mkdir -p "$out"

CFLAGS=(-std=c99 -Wall -Wextra -Werror -pedantic -O2 -I ffi/include)
STATIC_LIBS=(-lpthread -ldl -lm -lrt -lutil)
failures=0
pass=0
ok() { pass=$((pass + 1)); echo "[c] ok: $*"; }
fail() { failures=$((failures + 1)); echo "[c] FAILED: $*"; }

# The version macros of the header are the package version of Cargo.toml.
version=$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n1)
header_version=$(python3 -c "
import re,sys
h=open('ffi/include/strato.h').read()
print('.'.join(re.search(r'#define STRATO_VERSION_%s (\d+)' % k, h).group(1) for k in ('MAJOR','MINOR','PATCH')))")
[ "$version" = "$header_version" ] && ok "header version $header_version = Cargo.toml" || fail "header version $header_version != Cargo.toml $version"

echo "[c] compile (C99 pedantic, shared and static; C++17 header)"
cc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/closed_loop_shared" -L"$release" -lstrato -Wl,-rpath,"$release" -lm
cc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/closed_loop_static" "$release/libstrato.a" "${STATIC_LIBS[@]}"
cc "${CFLAGS[@]}" $here/bad_arguments.c -o "$out/bad_arguments" -L"$release" -lstrato -Wl,-rpath,"$release" -lm
cc "${CFLAGS[@]}" $here/bench_step.c -o "$out/bench_step" "$release/libstrato.a" "${STATIC_LIBS[@]}"
c++ -std=c++17 -Wall -Wextra -Werror -pedantic -I ffi/include $here/header_cpp.cpp -o "$out/header_cpp" -L"$release" -lstrato -Wl,-rpath,"$release"
ldd "$out/closed_loop_shared" | grep -q 'libstrato.so' && ok "closed_loop_shared loads libstrato.so" || fail "closed_loop_shared does not load libstrato.so"
ldd "$out/closed_loop_static" | grep -q 'libstrato' && fail "closed_loop_static depends on libstrato.so" || ok "closed_loop_static has libstrato linked in"

"$out/header_cpp" && ok "C++17 program" || fail "C++17 program"

# The example of ffi/README.md must stay a working program.
python3 -c "
import re,sys
sys.stdout.write(re.search(r'\x60\x60\x60c\n(.*?)\x60\x60\x60', open('ffi/README.md').read(), re.S).group(1))" > "$out/readme_example.c"
cc "${CFLAGS[@]}" "$out/readme_example.c" -o "$out/readme_example" -L"$release" -lstrato -Wl,-rpath,"$release"
"$out/readme_example" && ok "ffi/README.md example" || fail "ffi/README.md example"

# The native reference: the CLI's sampled simulation (same scenario, same 20 s).
compare() { # name c_json native_json
  if python3 $here/compare_metrics.py "$2" "$3" --rel 1e-9; then ok "$1"; else fail "$1"; fi
}
for law in bnftsmc bsmc; do
  "$release/strato" simulate --measurement sampled --duration 20 --json --law $law > "$out/native_$law.json" 2>/dev/null
  "$out/closed_loop_shared" 20 $law > "$out/shared_$law.json"
  "$out/closed_loop_static" 20 $law > "$out/static_$law.json"
  compare "closed loop 20 s $law (shared) = strato simulate" "$out/shared_$law.json" "$out/native_$law.json"
  compare "closed loop 20 s $law (static) = strato simulate" "$out/static_$law.json" "$out/native_$law.json"
done

echo "[c] bad arguments"
"$out/bad_arguments" && ok "bad_arguments" || fail "bad_arguments"

echo "[c] valgrind memcheck (2 s closed loop, bad arguments)"
"$release/strato" simulate --measurement sampled --duration 2 --json > "$out/native_2s.json" 2>/dev/null
VG=(valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible)
if "${VG[@]}" "$out/closed_loop_shared" 2 > "$out/valgrind_2s.json"; then
  compare "closed loop under valgrind = strato simulate" "$out/valgrind_2s.json" "$out/native_2s.json"
else
  fail "valgrind closed_loop (exit $?)"
fi
"${VG[@]}" "$out/bad_arguments" > /dev/null && ok "valgrind bad_arguments" || fail "valgrind bad_arguments"

echo "[c] AddressSanitizer + UBSan (gcc)"
SAN=(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
gcc "${CFLAGS[@]}" "${SAN[@]}" $here/closed_loop.c -o "$out/closed_loop_asan" -L"$release" -lstrato -Wl,-rpath,"$release" -lm
gcc "${CFLAGS[@]}" "${SAN[@]}" $here/bad_arguments.c -o "$out/bad_arguments_asan" -L"$release" -lstrato -Wl,-rpath,"$release" -lm
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:exitcode=98 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
if "$out/closed_loop_asan" 20 > "$out/asan_20s.json"; then
  compare "closed loop under ASan/UBSan = strato simulate" "$out/asan_20s.json" "$out/native_bnftsmc.json"
else
  fail "ASan closed_loop"
fi
"$out/bad_arguments_asan" > /dev/null && ok "ASan/UBSan bad_arguments" || fail "ASan/UBSan bad_arguments"
unset ASAN_OPTIONS UBSAN_OPTIONS

echo "[c] install + pkg-config"
prefix="$out/prefix"
bash ffi/install.sh "$prefix" > /dev/null
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
[ "$(pkg-config --modversion strato)" = "$version" ] && ok "pkg-config --modversion strato = $version" || fail "pkg-config version"
# shellcheck disable=SC2046
cc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/app_pkgconfig" $(pkg-config --cflags --libs strato) -lm
# shellcheck disable=SC2046
cc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/app_pkgconfig_static" $(pkg-config --cflags --libs strato-static)
LD_LIBRARY_PATH="$prefix/lib" "$out/app_pkgconfig" 2 > "$out/pkgconfig_2s.json"
compare "installed shared library via pkg-config" "$out/pkgconfig_2s.json" "$out/native_2s.json"
"$out/app_pkgconfig_static" 2 > "$out/pkgconfig_static_2s.json"
compare "installed static library via pkg-config" "$out/pkgconfig_static_2s.json" "$out/native_2s.json"
unset PKG_CONFIG_PATH

echo "[c] timing (reported, not asserted)"
"$out/bench_step" 51 || fail "bench_step"

echo "c: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
