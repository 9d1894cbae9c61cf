#!/usr/bin/env bash
# C/C++ tests of libstrato: the paper's closed loop in C at 100 Hz with the discrete observer and
# at 1 kHz with the paper's ESO against `strato simulate` (bit for bit; shared and static linking,
# and through the installed pkg-config files), the 5 Hz run ending DIVERGED, the header as C++17,
# a program built against the version-1 header refused, valgrind memcheck, AddressSanitizer/UBSan,
# the bad-argument program, and the C timing figures. A 10 Hz GNSS under the 100 Hz loop
# (strato_controller_step_fresh) against `strato simulate` with `[sensors] position_rate = 10`,
# and a program built against the version-2 header refused. A held wind against `strato
# simulate` with that `[wind] mean`, and a program built against the version-2 airship config.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
here=tests/c
"$root/tests/setup/apt.sh" gcc g++ valgrind pkg-config python3 file \
  gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user qemu-system-arm binutils-arm-none-eabi clang
installed_targets=$(rustup target list --installed)
for target in aarch64-unknown-linux-gnu thumbv7em-none-eabihf; do
  grep -qx "$target" <<< "$installed_targets" || rustup target add "$target"
done

echo "[c] cargo build --release -p strato-ffi -p strato-cli"
cargo build --release -q -p strato-ffi -p strato-cli
release="${CARGO_TARGET_DIR:-$root/target}/release"
out="${CARGO_TARGET_DIR:-$root/target}/c-tests"
rm -rf "$out" && mkdir -p "$out"

CFLAGS=(-std=c99 -Wall -Wextra -Werror -pedantic -O2 -I ffi/include)
STATIC_LIBS=(-lpthread -ldl -lm -lrt -lutil)
SHARED=(-L"$release" -lstrato -Wl,-rpath,"$release" -lm)
failures=0
pass=0
ok() { pass=$((pass + 1)); echo "[c] ok: $*"; }
fail() { failures=$((failures + 1)); echo "[c] FAILED: $*"; }
strato() { "$release/strato" "$@"; }
quiet() { # log command...: run it with its output in log, shown only if it fails
  local log=$1; shift
  "$@" > "$log" 2>&1 || { cat "$log"; return 1; }
}

# The version macros of the header are the package version of Cargo.toml.
version=$(sed -n '0,/^version = /s/^version = "\(.*\)"/\1/p' Cargo.toml)
header_version=$(python3 -c "
import re,sys
h=open('ffi/include/strato.h').read()
print('.'.join(re.search(r'#define STRATO_VERSION_%s (\d+)' % k, h).group(1) for k in ('MAJOR','MINOR','PATCH')))")
[ "$version" = "$header_version" ] && ok "header version $header_version = Cargo.toml" || fail "header version $header_version != Cargo.toml $version"

echo "[c] compile (C99 pedantic, shared and static; C++17 header; the version-1 header)"
cc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/closed_loop_shared" "${SHARED[@]}"
cc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/closed_loop_static" "$release/libstrato.a" "${STATIC_LIBS[@]}"
cc "${CFLAGS[@]}" $here/bad_arguments.c -o "$out/bad_arguments" "${SHARED[@]}"
cc "${CFLAGS[@]}" $here/diverged.c -o "$out/diverged" "${SHARED[@]}"
cc "${CFLAGS[@]}" $here/bench_step.c -o "$out/bench_step" "$release/libstrato.a" "${STATIC_LIBS[@]}"
# old_header.c sees only the version-1 header (no -I ffi/include).
cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -I $here $here/old_header.c -o "$out/old_header" "${SHARED[@]}"
cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -I $here $here/old_header_v2.c -o "$out/old_header_v2" "${SHARED[@]}"
cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -I $here $here/old_header_v3.c -o "$out/old_header_v3" "${SHARED[@]}"
cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -I $here $here/old_header_v4.c -o "$out/old_header_v4" "${SHARED[@]}"
c++ -std=c++17 -Wall -Wextra -Werror -pedantic -I ffi/include $here/header_cpp.cpp -o "$out/header_cpp" -L"$release" -lstrato -Wl,-rpath,"$release"
# ldd's output is read whole before grep: with pipefail, `ldd | grep -q` fails when grep stops
# reading early and ldd dies of SIGPIPE.
ldd "$out/closed_loop_shared" > "$out/ldd_shared.txt"
ldd "$out/closed_loop_static" > "$out/ldd_static.txt"
grep -q 'libstrato.so' "$out/ldd_shared.txt" && ok "closed_loop_shared loads libstrato.so" || fail "closed_loop_shared does not load libstrato.so"
grep -q 'libstrato' "$out/ldd_static.txt" && fail "closed_loop_static depends on libstrato.so" || ok "closed_loop_static has libstrato linked in"

"$out/header_cpp" && ok "C++17 program" || fail "C++17 program"

# The native references: the CLI's sampled simulation of the same scenario.
compare() { # name c_json native_json [--bits]: exactly equal metrics (doubles round-trip)
  if python3 $here/compare_metrics.py "$2" "$3" --rel 0 ${4:-}; then ok "$1"; else fail "$1"; fi
}
printf '[controller]\nobserver = "eso"\n' > "$out/eso.toml"
for law in bnftsmc bsmc; do
  # 100 Hz, the discrete observer (the default of both sides), the whole 200 s.
  strato simulate --measurement sampled --dt 0.01 --duration 200 --json --law $law > "$out/native_100hz_$law.json" 2>/dev/null
  "$out/closed_loop_shared" 200 $law 0.01 discrete > "$out/shared_100hz_$law.json"
  "$out/closed_loop_static" 200 $law 0.01 discrete > "$out/static_100hz_$law.json"
  compare "100 Hz discrete 200 s $law (shared) = strato simulate" "$out/shared_100hz_$law.json" "$out/native_100hz_$law.json"
  compare "100 Hz discrete 200 s $law (static) = shared, bit for bit" "$out/static_100hz_$law.json" "$out/shared_100hz_$law.json" --bits
  # 1 kHz with the paper's ESO (the observer of the version-1 default), 20 s.
  strato simulate "$out/eso.toml" --measurement sampled --duration 20 --json --law $law > "$out/native_eso_$law.json" 2>/dev/null
  "$out/closed_loop_shared" 20 $law 0.001 eso > "$out/shared_eso_$law.json"
  "$out/closed_loop_static" 20 $law 0.001 eso > "$out/static_eso_$law.json"
  compare "1 kHz eso 20 s $law (shared) = strato simulate" "$out/shared_eso_$law.json" "$out/native_eso_$law.json"
  compare "1 kHz eso 20 s $law (static) = shared, bit for bit" "$out/static_eso_$law.json" "$out/shared_eso_$law.json" --bits
done
# A 10 Hz GNSS under the 100 Hz loop: the position group fresh every tenth sample and held in
# between (strato_controller_step_fresh), the native run with `[sensors] position_rate = 10`.
# (The file names the sampled measurement itself: [sensors] rates are checked against the file's
# own settings, before the command line's.)
printf 'measurement = "sampled"\ndt = 0.01\n\n[sensors]\nposition_rate = 10\n' > "$out/gnss_10hz.toml"
for law in bnftsmc bsmc; do
  strato simulate "$out/gnss_10hz.toml" --measurement sampled --dt 0.01 --duration 200 --json --law $law > "$out/native_gnss_$law.json" 2>/dev/null
  "$out/closed_loop_shared" 200 $law 0.01 discrete 10 > "$out/shared_gnss_$law.json"
  compare "10 Hz GNSS under 100 Hz, 200 s $law (strato_controller_step_fresh) = strato simulate position_rate = 10" \
    "$out/shared_gnss_$law.json" "$out/native_gnss_$law.json"
done
# A wind held through strato_airship_set_wind (the airship FMU's wind inputs) is the native run
# with the same wind as the scenario's mean: 200 s at 100 Hz, both laws, every metric exactly.
printf '[wind]\nmean = [3.0, -8.0, 0.25]\n' > "$out/wind.toml"
for law in bnftsmc bsmc; do
  strato simulate "$out/wind.toml" --measurement sampled --dt 0.01 --duration 200 --json --law $law > "$out/native_wind_$law.json" 2>/dev/null
  "$out/closed_loop_shared" 200 $law 0.01 discrete 1 3.0 -8.0 0.25 > "$out/shared_wind_$law.json"
  compare "held wind (3, -8, 0.25) m/s, 200 s at 100 Hz $law (strato_airship_set_wind) = strato simulate [wind] mean" \
    "$out/shared_wind_$law.json" "$out/native_wind_$law.json"
done
if python3 - "$out/shared_wind_bnftsmc.json" "$out/shared_100hz_bnftsmc.json" <<'PY'
import json, sys
w, still = (json.load(open(p)) for p in sys.argv[1:])
print(f"[c]   in the wind: final |zeta_e| = {w['final_position_error']:.3e} m (still air {still['final_position_error']:.3e} m), "
      f"airspeed {w['air_data'][0]:.3f} m/s (still air {still['air_data'][0]:.3f} m/s), wind {w['wind']}")
sys.exit(0 if w["wind"] == [3.0, -8.0, 0.25] and w["air_data"][0] != still["air_data"][0] and w["bits"] != still["bits"] else 1)
PY
then ok "the held wind is the wind at the airship and changes the run and its airspeed"; else fail "held wind readouts"; fi

# aarch64 Linux (the flight computers' other architecture): libstrato cross-built, the same
# closed loop cross-compiled, run under qemu-aarch64, and every printed double (the final state,
# every metric, and the digest of every y and u of the run) equal to the x86_64 run's bits.
echo "[c] aarch64: cross-build, run under qemu-aarch64, compare with x86_64 bit for bit"
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
cargo build --release -q -p strato-ffi --target aarch64-unknown-linux-gnu
a64="${CARGO_TARGET_DIR:-$root/target}/aarch64-unknown-linux-gnu/release"
a64_formats=$(aarch64-linux-gnu-objdump -f "$a64/libstrato.a" 2>/dev/null | sed -n 's/.*file format //p' | sort -u)
if file -L "$a64/libstrato.so" | grep -q 'ARM aarch64' && [ "$a64_formats" = elf64-littleaarch64 ]; then
  ok "libstrato.so and libstrato.a built for aarch64"
else
  fail "aarch64 libraries: $(file -L "$a64/libstrato.so")"
fi
# (A static glibc program draws linker warnings about std's unused user and host lookups.)
quiet "$out/a64_link.log" aarch64-linux-gnu-gcc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/closed_loop_a64_static" "$a64/libstrato.a" -static "${STATIC_LIBS[@]}"
aarch64-linux-gnu-gcc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/closed_loop_a64_shared" -L"$a64" -lstrato -lm
# The C side only passes data: contracting its arithmetic into fused multiply-adds (which
# aarch64 has in hardware) must change nothing that libstrato computes.
quiet "$out/a64_link.log" aarch64-linux-gnu-gcc "${CFLAGS[@]}" -O3 -ffp-contract=fast $here/closed_loop.c -o "$out/closed_loop_a64_fma" "$a64/libstrato.a" -static "${STATIC_LIBS[@]}"
QEMU=(qemu-aarch64 -L /usr/aarch64-linux-gnu)
for law in bnftsmc bsmc; do
  for observer in discrete eso; do
    x86="$out/x86_100hz_${law}_$observer.json"
    "$out/closed_loop_static" 200 $law 0.01 $observer > "$x86"
    # Emulated runs are slow: the static library for every law and observer proves the bits;
    # the FMA-contracted C side and the shared library (the same library code) once each.
    kinds="static"
    [ "$law/$observer" = bnftsmc/discrete ] && kinds="static fma shared"
    for kind in $kinds; do
      arm="$out/a64_${kind}_100hz_${law}_$observer.json"
      if LD_LIBRARY_PATH="$a64" "${QEMU[@]}" "$out/closed_loop_a64_$kind" 200 $law 0.01 $observer > "$arm"; then
        compare "aarch64 ($kind) = x86_64 bit for bit: 200 s at 100 Hz, $law, $observer" "$arm" "$x86" --bits
      else
        fail "aarch64 ($kind) closed_loop $law $observer under qemu"
      fi
    done
  done
done
python3 - "$out"/x86_100hz_*.json <<'PY'
import json, sys
for p in sys.argv[1:]:
    d = json.load(open(p))
    print(f"[c]   {p.rsplit('/', 1)[1]}: |zeta_e| = {d['final_position_error']:.3e} m, trace {d['bits']['trace']}, x1 {' '.join(d['bits']['x1'][:3])} ...")
PY

# Bare metal: the library without std (no heap; handles in caller storage) for a Cortex-M4F/M7,
# built by exactly the documented command, linked into a freestanding C image. The same sources
# without std on the host: the closed loop equals the hosted library's bit for bit, and the
# linked program holds no allocator, so the no-heap claim is true at link time.
echo "[c] bare metal: thumbv7em-none-eabihf and the host build without std"
# (cargo warns that a cdylib cannot be made for a target without dynamic linking.)
quiet "$out/thumb_build.log" cargo build --release -p strato-ffi --no-default-features --target thumbv7em-none-eabihf
thumb="${CARGO_TARGET_DIR:-$root/target}/thumbv7em-none-eabihf/release"
# The code that only the build without std compiles, linted like the rest.
quiet "$out/thumb_clippy.log" cargo clippy --release -p strato-ffi --no-default-features --target thumbv7em-none-eabihf -- -D warnings \
  && ok "clippy clean without std" || fail "clippy without std"
thumb_formats=$(arm-none-eabi-objdump -f "$thumb/libstrato.a" 2>/dev/null | sed -n 's/.*file format //p' | sort -u)
[ "$thumb_formats" = elf32-littlearm ] && ok "libstrato.a built for thumbv7em-none-eabihf" || fail "thumbv7em libstrato.a: $thumb_formats"
ALLOCATOR='__rust_alloc|__rust_dealloc|__rust_realloc|__rg_alloc|__rdl_alloc|NoHeap|(^| )(malloc|calloc|realloc|free|posix_memalign|aligned_alloc)(@|$)'
clang --target=thumbv7em-none-eabihf -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffreestanding -fno-builtin \
  -std=c99 -Wall -Wextra -Werror -pedantic -O2 -ffunction-sections -fdata-sections -I ffi/include \
  -c $here/bare_metal.c -o "$out/bare_metal.o"
if arm-none-eabi-ld --gc-sections -e reset_handler "$out/bare_metal.o" "$thumb/libstrato.a" -o "$out/bare_metal.elf"; then
  undefined=$(arm-none-eabi-nm -u "$out/bare_metal.elf")
  [ -z "$undefined" ] && ok "bare-metal image links with no C library (nothing undefined)" || fail "bare-metal image needs: $undefined"
  arm-none-eabi-nm "$out/bare_metal.elf" > "$out/bare_metal.nm"
  if grep -E "$ALLOCATOR" "$out/bare_metal.nm"; then
    fail "bare-metal image holds an allocator"
  else
    ok "bare-metal image (controller only) holds no allocator symbol"
  fi
  echo "[c]   bare-metal controller image (arm-none-eabi-size; bss is the controller's static storage):"
  arm-none-eabi-size "$out/bare_metal.elf" | sed 's/^/[c]     /'
  sizes=""
  while read -r _ size _ name; do sizes+="${name#strato_sizeof_} $((16#$size)), "; done \
    < <(arm-none-eabi-nm -S "$out/bare_metal.o" | grep strato_sizeof_)
  echo "[c]   sizeof on thumbv7em: ${sizes%, }"
  for f in controller airship metrics; do
    # The storage size is a constant in the function's code (movw r0, #N).
    code=$(arm-none-eabi-objdump -d --disassemble=strato_${f}_storage_size "$thumb/libstrato.a" 2>/dev/null)
    n=$(grep -oE '#[0-9]+' <<< "$code" | sed -n 1p | tr -d '#')
    echo "[c]   strato_${f}_storage_size() on thumbv7em: $n bytes"
  done
else
  fail "bare-metal image does not link"
fi
# The bare-metal library run on an emulated Cortex-M4F (QEMU's mps2-an386): the closed loop,
# all three handles in static storage, bit for bit with x86_64, and its stack painted. Emulated
# soft-float doubles are slow (a 200 s run takes about 2.5 minutes), so the suite runs 20 s
# (STRATO_CORTEX_M_SECONDS=200 runs the whole scenario).
cm_seconds=${STRATO_CORTEX_M_SECONDS:-20}
echo "[c] Cortex-M4F under qemu-system-arm (mps2-an386): $cm_seconds s at 100 Hz, bit for bit with x86_64"
clang --target=thumbv7em-none-eabihf -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffreestanding -fno-builtin \
  -std=c99 -Wall -Wextra -Werror -pedantic -O2 -ffunction-sections -fdata-sections -I ffi/include \
  -c $here/cortex_m.c -o "$out/cortex_m.o"
arm-none-eabi-ld --gc-sections -T $here/cortex_m.ld "$out/cortex_m.o" "$thumb/libstrato.a" -o "$out/cortex_m.elf"
rm -f "$out/cortex_m.txt"
if timeout 1800 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none -chardev file,id=semihosting,path="$out/cortex_m.txt" \
  -semihosting-config enable=on,target=native,chardev=semihosting -kernel "$out/cortex_m.elf" -append "$cm_seconds 1"; then
  ok "Cortex-M4F program ran to the end"
else
  cat "$out/cortex_m.txt"; fail "Cortex-M4F program"
fi
for law in bnftsmc bsmc; do
  for observer in discrete eso; do
    "$out/closed_loop_static" "$cm_seconds" $law 0.01 $observer > "$out/x86_${cm_seconds}s_${law}_$observer.json"
    sed -n "s/^run $law $observer //p" "$out/cortex_m.txt" > "$out/cortex_m_${law}_$observer.json"
    if [ -s "$out/cortex_m_${law}_$observer.json" ] && python3 tests/c/compare_metrics.py "$out/cortex_m_${law}_$observer.json" \
      "$out/x86_${cm_seconds}s_${law}_$observer.json" --bits-only > /dev/null; then
      ok "Cortex-M4F = x86_64 bit for bit: $cm_seconds s at 100 Hz, $law, $observer"
    else
      fail "Cortex-M4F $law $observer differs from x86_64"
    fi
  done
done
sed -n 's/^stack /[c]   thumbv7em (Cortex-M4F, qemu-system-arm): stack /p' "$out/cortex_m.txt"

export CARGO_PROFILE_RELEASE_PANIC=abort # without std, panics cannot unwind (the bare-metal target aborts by default)
cargo build --release -q -p strato-ffi --no-default-features --target x86_64-unknown-linux-gnu
unset CARGO_PROFILE_RELEASE_PANIC
nostd="${CARGO_TARGET_DIR:-$root/target}/x86_64-unknown-linux-gnu/release"
cc "${CFLAGS[@]}" -DSTRATO_NO_STD $here/closed_loop.c -o "$out/closed_loop_nostd" "$nostd/libstrato.a" -Wl,--gc-sections -lm
cc "${CFLAGS[@]}" $here/closed_loop.c -o "$out/closed_loop_std_gc" "$release/libstrato.a" -Wl,--gc-sections "${STATIC_LIBS[@]}"
for observer in discrete eso; do
  "$out/closed_loop_nostd" 200 bnftsmc 0.01 $observer > "$out/nostd_$observer.json"
  compare "library without std (handles in static storage) = hosted library, bit for bit, 100 Hz $observer" \
    "$out/nostd_$observer.json" "$out/x86_100hz_bnftsmc_$observer.json" --bits
done
# The check can see an allocator: the hosted library's program has Rust's and libc's.
nm "$out/closed_loop_std_gc" > "$out/closed_loop_std_gc.nm"
nm "$out/closed_loop_nostd" > "$out/closed_loop_nostd.nm"
if grep -qE "$ALLOCATOR" "$out/closed_loop_std_gc.nm" && ! grep -E "$ALLOCATOR" "$out/closed_loop_nostd.nm"; then
  ok "closed loop on the library without std links no allocator (the hosted build's does)"
else
  fail "allocator symbols in the program without std, or the check cannot see the hosted one's"
fi

# The C example converges: BNFTSMC at 100 Hz with the discrete observer holds the helix to
# below a millimetre after 200 s (the discrete observer has no sampling bias).
"$out/closed_loop_shared" > "$out/default.json"
if python3 - "$out/default.json" "$out/shared_100hz_bnftsmc.json" <<'PY'
import json, sys
d, ref = (json.load(open(p)) for p in sys.argv[1:])
e = d["final_position_error"]
print(f"[c] closed_loop (defaults: 200 s, 100 Hz, BNFTSMC, discrete): final |zeta_e| = {e:.3e} m")
print("[c]   final x1 bits:", " ".join(d["bits"]["x1"]))
print("[c]   final error bits:", " ".join(d["bits"]["final_error"]))
sys.exit(0 if e < 1e-3 and d["bits"] == ref["bits"] else 1)
PY
then ok "closed_loop defaults converge (< 1 mm) and equal the explicit 100 Hz run"; else fail "closed_loop defaults"; fi

# The example of ffi/README.md must stay a working program, and it is the same loop.
python3 -c "
import re,sys
sys.stdout.write(re.search(r'\x60\x60\x60c\n(.*?)\x60\x60\x60', open('ffi/README.md').read(), re.S).group(1))" > "$out/readme_example.c"
cc "${CFLAGS[@]}" "$out/readme_example.c" -o "$out/readme_example" "${SHARED[@]}"
if "$out/readme_example" > "$out/readme_example.txt"; then
  cat "$out/readme_example.txt"
  if python3 - "$out/readme_example.txt" "$out/default.json" <<'PY'
import json, re, sys
text, ref = open(sys.argv[1]).read(), json.load(open(sys.argv[2]))
e = float(re.search(r"final \|zeta_e\| = (\S+) m", text).group(1))
bits = re.findall(r"0x([0-9a-f]{16})", text)
sys.exit(0 if e < 1e-3 and bits == ref["bits"]["x1"] else 1)
PY
  then ok "ffi/README.md example converges (< 1 mm), bit-identical to closed_loop"; else fail "ffi/README.md example result"; fi
else
  fail "ffi/README.md example"
fi

# The C++17 wrapper: the closed loop through strato.hpp, with g++ and clang++, with statuses and
# with exceptions, equal to the C loop bit for bit and allocating nothing in the loop.
echo "[c] C++ wrapper (strato.hpp): g++ and clang++, statuses and exceptions"
CXXFLAGS=(-std=c++17 -Wall -Wextra -Werror -pedantic -O2 -I ffi/include)
python3 -c "
import re,sys
sys.stdout.write(re.search(r'\x60\x60\x60cpp\n(.*?)\x60\x60\x60', open('ffi/README.md').read(), re.S).group(1))" > "$out/readme_example.cpp"
for cxx in g++ clang++; do
  for exceptions in 0 1; do
    bin="$out/closed_loop_cpp_${cxx}_$exceptions"
    $cxx "${CXXFLAGS[@]}" -DSTRATO_HPP_EXCEPTIONS=$exceptions $here/closed_loop.cpp -o "$bin" "${SHARED[@]}"
    if "$bin" > "$bin.json" && python3 - "$bin.json" "$out/x86_100hz_bnftsmc_discrete.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
sys.exit(0 if a["bits"] == b["bits"] and a["allocations_in_loop"] == 0 else 1)
PY
    then ok "C++ closed loop ($cxx, exceptions=$exceptions) = C loop bit for bit, no allocation in the loop"
    else fail "C++ closed loop ($cxx, exceptions=$exceptions)"; fi
  done
  $cxx "${CXXFLAGS[@]}" "$out/readme_example.cpp" -o "$out/readme_example_cpp_$cxx" "${SHARED[@]}"
  if "$out/readme_example_cpp_$cxx" > "$out/readme_example_cpp.txt"; then
    e=$(sed -n 's/^final |zeta_e| = \(.*\) m$/\1/p' "$out/readme_example_cpp.txt")
    python3 -c "import sys; sys.exit(0 if float('$e') < 1e-3 else 1)" && ok "ffi/README.md C++ example ($cxx) converges: $e m" || fail "C++ README example ($cxx): $e"
  else
    fail "C++ README example ($cxx)"
  fi
done
# The header in the bare-metal mode (no heap constructors) and without exceptions.
g++ "${CXXFLAGS[@]}" -DSTRATO_NO_STD -fno-exceptions -fno-rtti -fsyntax-only -x c++ - <<< '#include "strato.hpp"
int f(void *m, std::size_t n, const strato::ControllerConfig &c, strato::Controller &o) { return strato::Controller::create_in(m, n, c, o).ok(); }' \
  && ok "strato.hpp compiles with STRATO_NO_STD, -fno-exceptions" || fail "strato.hpp with STRATO_NO_STD"

echo "[c] 5 Hz: the run ends with STRATO_STATUS_DIVERGED, never NaN"
if "$out/diverged" > "$out/diverged.txt"; then ok "diverged"; else fail "diverged"; fi
cat "$out/diverged.txt"
native_rc=0
strato simulate --measurement sampled --dt 0.2 --json > /dev/null 2> "$out/native_5hz.err" || native_rc=$?
# The same sample time and core's same words for what diverged (the CLI words the rest itself).
at=$(sed -n 's/^diverged at t = \(.*\) s (sample [0-9]*): .*/\1/p' "$out/diverged.txt")
message=$(sed -n 's/^diverged at t = .* s (sample [0-9]*): diverged: //p' "$out/diverged.txt")
if [ "$native_rc" -ne 0 ] && [ -n "$message" ] && grep -qF -- "$message" "$out/native_5hz.err" \
  && grep -qF -- "t = $at s" "$out/native_5hz.err"; then
  ok "5 Hz diverges at t = $at s like strato simulate, with its message ($message)"
else
  fail "5 Hz: C says '$message', strato simulate (exit $native_rc) says: $(cat "$out/native_5hz.err")"
fi

echo "[c] bad arguments, config versions"
"$out/bad_arguments" && ok "bad_arguments" || fail "bad_arguments"
"$out/old_header" && ok "a program built against the version-1 header is refused" || fail "old_header"
"$out/old_header_v2" && ok "a program built against the version-2 header is refused" || fail "old_header_v2"
"$out/old_header_v3" && ok "a program built against the version-2 airship config (header v3) is refused" || fail "old_header_v3"
"$out/old_header_v4" && ok "a program built against the version-3 controller config (header v4) is refused" || fail "old_header_v4"

echo "[c] API fuzzing: every exported function in random order with random arguments (fixed seed)"
cc "${CFLAGS[@]}" $here/fuzz_api.c -o "$out/fuzz_api" "${SHARED[@]}"
if "$out/fuzz_api" 20000 > "$out/fuzz_api.txt"; then
  ok "fuzz_api: $(sed -n 's/^fuzz_api: \([0-9]* sequences, [0-9]* calls, [0-9]* functions\):.*/\1/p' "$out/fuzz_api.txt"), no failed check"
else
  cat "$out/fuzz_api.txt"; fail "fuzz_api"
fi
# What the fuzzer saw each function return is what strato.h documents for it ("Statuses:").
if python3 - "$out/fuzz_api.txt" ffi/include/strato.h <<'PY'
import re, sys
seen_text, header = (open(p).read() for p in sys.argv[1:])
codes = {name: int(v) for name, v in re.findall(r"STRATO_STATUS_(\w+) = (\d+)", header)}
documented = {}
for doc, fn in re.findall(r"/\*\*((?:(?!\*/).)*?)\*/\s*\n(?:#if[^\n]*\n)?[^;{]*?\b(strato_\w+)\(", header, re.S):
    m = re.search(r"Statuses: ([A-Z_, ]+)\.", doc.replace("\n *", " "))
    if m:
        documented[fn] = {codes[n.strip()] for n in m.group(1).split(",")}
bad = 0
for fn, count, statuses in re.findall(r"(strato_\w+) (\d+) \[([\d ]*)\]", seen_text):
    got = {int(c) for c in statuses.split()}
    if fn in documented and not got <= documented[fn]:
        print(f"[c]   {fn} returned {sorted(got - documented[fn])}, not in its Statuses line"); bad += 1
    if fn not in documented and got != {0}:
        print(f"[c]   {fn} returned {sorted(got)} but documents no Statuses line"); bad += 1
print(f"[c]   {len(documented)} functions document their statuses; every status the fuzzer saw is documented" if not bad else "")
sys.exit(1 if bad else 0)
PY
then ok "every status returned while fuzzing is documented in strato.h"; else fail "undocumented statuses"; fi

echo "[c] valgrind memcheck (20 s closed loop at 100 Hz, bad arguments, diverged, old header, fuzzing, C++)"
strato simulate --measurement sampled --dt 0.01 --duration 20 --json > "$out/native_20s.json" 2>/dev/null
VG=(valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible)
if "${VG[@]}" "$out/closed_loop_shared" 20 > "$out/valgrind_20s.json"; then
  compare "closed loop under valgrind = strato simulate" "$out/valgrind_20s.json" "$out/native_20s.json"
else
  fail "valgrind closed_loop (exit $?)"
fi
"${VG[@]}" "$out/bad_arguments" > /dev/null && ok "valgrind bad_arguments" || fail "valgrind bad_arguments"
"${VG[@]}" "$out/diverged" > /dev/null && ok "valgrind diverged" || fail "valgrind diverged"
"${VG[@]}" "$out/old_header" > /dev/null && ok "valgrind old_header" || fail "valgrind old_header"
"${VG[@]}" "$out/old_header_v2" > /dev/null && ok "valgrind old_header_v2" || fail "valgrind old_header_v2"
"${VG[@]}" "$out/old_header_v3" > /dev/null && ok "valgrind old_header_v3" || fail "valgrind old_header_v3"
if "${VG[@]}" "$out/closed_loop_shared" 20 bnftsmc 0.01 discrete 10 > "$out/valgrind_gnss.json"; then
  ok "valgrind closed loop with a 10 Hz GNSS (strato_controller_step_fresh)"
else
  fail "valgrind closed loop with a 10 Hz GNSS"
fi
"${VG[@]}" "$out/fuzz_api" 2000 > /dev/null && ok "valgrind fuzz_api (2000 sequences)" || fail "valgrind fuzz_api"
"$out/closed_loop_shared" 20 > "$out/c_20s.json"
for bin in "$out/closed_loop_cpp_g++_0" "$out/closed_loop_cpp_clang++_1"; do
  if "${VG[@]}" "$bin" 20 > "$bin.vg.json" && python3 tests/c/compare_metrics.py "$bin.vg.json" "$out/c_20s.json" --bits-only; then
    ok "valgrind $(basename "$bin") (20 s) = C bit for bit"
  else
    fail "valgrind $(basename "$bin")"
  fi
done

echo "[c] AddressSanitizer + UBSan (gcc)"
SAN=(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
gcc "${CFLAGS[@]}" "${SAN[@]}" $here/closed_loop.c -o "$out/closed_loop_asan" "${SHARED[@]}"
gcc "${CFLAGS[@]}" "${SAN[@]}" $here/bad_arguments.c -o "$out/bad_arguments_asan" "${SHARED[@]}"
gcc "${CFLAGS[@]}" "${SAN[@]}" $here/diverged.c -o "$out/diverged_asan" "${SHARED[@]}"
gcc "${CFLAGS[@]}" "${SAN[@]}" $here/fuzz_api.c -o "$out/fuzz_api_asan" "${SHARED[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:exitcode=98 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
if "$out/closed_loop_asan" > "$out/asan_200s.json"; then
  compare "closed loop under ASan/UBSan = strato simulate" "$out/asan_200s.json" "$out/native_100hz_bnftsmc.json"
else
  fail "ASan closed_loop"
fi
"$out/bad_arguments_asan" > /dev/null && ok "ASan/UBSan bad_arguments" || fail "ASan/UBSan bad_arguments"
"$out/diverged_asan" > /dev/null && ok "ASan/UBSan diverged" || fail "ASan/UBSan diverged"
"$out/fuzz_api_asan" 20000 > /dev/null && ok "ASan/UBSan fuzz_api (20000 sequences)" || fail "ASan/UBSan fuzz_api"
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
LD_LIBRARY_PATH="$prefix/lib" "$out/app_pkgconfig" 20 > "$out/pkgconfig_20s.json"
compare "installed shared library via pkg-config" "$out/pkgconfig_20s.json" "$out/native_20s.json"
"$out/app_pkgconfig_static" 20 > "$out/pkgconfig_static_20s.json"
compare "installed static library via pkg-config" "$out/pkgconfig_static_20s.json" "$out/native_20s.json"
# shellcheck disable=SC2046
c++ -std=c++17 -Wall -Wextra -Werror -pedantic -O2 $here/closed_loop.cpp -o "$out/app_pkgconfig_cpp" $(pkg-config --cflags --libs strato)
LD_LIBRARY_PATH="$prefix/lib" "$out/app_pkgconfig_cpp" 20 > "$out/pkgconfig_cpp_20s.json"
python3 tests/c/compare_metrics.py "$out/pkgconfig_cpp_20s.json" "$out/c_20s.json" --bits-only > /dev/null \
  && ok "installed strato.hpp via pkg-config" || fail "installed strato.hpp via pkg-config"
unset PKG_CONFIG_PATH

# The worst-case figures of ffi/README.md: measured and printed here, never asserted.
echo "[c] worst case: sizes, stack (painted), step time distribution, instructions per step"
cc "${CFLAGS[@]}" $here/worst_case.c -o "$out/worst_case" "$release/libstrato.a" "${STATIC_LIBS[@]}"
cc "${CFLAGS[@]}" -DSTRATO_NO_STD $here/worst_case.c -o "$out/worst_case_nostd" "$nostd/libstrato.a" -Wl,--gc-sections -lm
quiet "$out/a64_link.log" aarch64-linux-gnu-gcc "${CFLAGS[@]}" $here/worst_case.c -o "$out/worst_case_a64" "$a64/libstrato.a" -static "${STATIC_LIBS[@]}"
figures() { # label command...: prints the figures, fails the suite only if the program fails
  local label=$1; shift
  if "$@" > "$out/figures.txt"; then sed "s/^/[c]   $label: /" "$out/figures.txt"; else fail "worst_case ($label)"; fi
}
figures "x86_64" "$out/worst_case"
figures "x86_64 without std" "$out/worst_case_nostd" stack bnftsmc discrete
figures "aarch64 (qemu)" "${QEMU[@]}" "$out/worst_case_a64" sizes
figures "aarch64 (qemu)" "${QEMU[@]}" "$out/worst_case_a64" stack bnftsmc discrete
for observer in discrete eso; do
  figures "aarch64 (qemu; not target timings)" "${QEMU[@]}" "$out/worst_case_a64" timing bnftsmc $observer
done
for law in bnftsmc bsmc; do
  for observer in discrete eso; do
    # Only the instructions inside strato_controller_step (and what it calls) are counted.
    valgrind --tool=callgrind --toggle-collect=strato_controller_step --callgrind-out-file="$out/callgrind.out" \
      "$out/worst_case" steps $law $observer > "$out/steps.txt" 2> "$out/callgrind.log" || fail "callgrind $law $observer"
    calls=$(sed -n 's/^steps .*: \([0-9]*\) calls.*/\1/p' "$out/steps.txt")
    total=$(sed -n 's/^totals: \([0-9]*\)/\1/p' "$out/callgrind.out")
    echo "[c]   x86_64 (callgrind): $law $observer: $((total / calls)) instructions per strato_controller_step (mean of $calls at 100 Hz)"
  done
done

echo "[c] timing (reported, not asserted)"
"$out/bench_step" 51 || fail "bench_step"

echo "c: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
