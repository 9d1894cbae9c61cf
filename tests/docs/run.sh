#!/usr/bin/env bash
# The docs against the code:
#  - every command block of the READMEs runs as written (tests/docs/commands.py), README.md's
#    `cargo run --release -- paper` among them, whose stdout must be docs/paper-output.txt;
#  - the generated artefacts the repository commits: docs/paper-output.txt, the README block that
#    copies it and docs/figures/ must be what `strato paper` produces today (regenerate them with
#    docs/update-readme-figures.sh);
#  - figures the prose quotes: the time after which BNFTSMC stays below 1e-5 m, measured with
#    `strato simulate --csv`; the README's list of core/src files is every .rs file under it; the TOML
#    example of docs/scenario.md is a valid scenario.
# It repackages target/fmu, installs libstrato under /usr/local and rebuilds wasm/www (README
# commands), so ./test.sh runs it after the suites that read those.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
tests/setup/apt.sh sudo pkg-config gcc python3 python3-venv
cargo build --release -q -p strato-cli
strato="$root/target/release/strato"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); echo "[docs] ok: $1"; else fail=$((fail + 1)); echo "[docs] FAILED: $1"; fi; }

# The command blocks, in a scratch folder kept for the figure checks below.
scratch="$out/scratch"
if STRATO_DOCS_SCRATCH="$scratch" python3 tests/docs/commands.py | tee "$out/commands.log"; then
  pass=$((pass + 1))
  echo "[docs] ok: every command block of the READMEs that is run passes"
else
  fail=$((fail + 1))
  echo "[docs] FAILED: command blocks (above)"
fi

# The figures of the README's paper run (or of a run here, if that block did not run).
paper="$scratch/out/paper"
if [ ! -f "$paper/report.html" ]; then
  paper="$out/paper"
  "$strato" paper --out "$paper" | grep -v '^[0-9]* runs in ' > "$out/paper-output.txt"
  check "docs/paper-output.txt is the output of strato paper (run docs/update-readme-figures.sh)" \
    "diff -u docs/paper-output.txt '$out/paper-output.txt'"
fi
check "README.md shows docs/paper-output.txt" "python3 -c \"import sys; r=open('README.md').read(); b=open('docs/paper-output.txt').read(); sys.exit(0 if '<!-- paper-output:start -->\n\x60\x60\x60text\n' + b + '\x60\x60\x60\n<!-- paper-output:end -->' in r else 1)\""
check "docs/control.md shows the real-sensors section of docs/paper-output.txt" "python3 -c \"import sys; c=open('docs/control.md').read(); b=open('docs/paper-output.txt').read(); b=b[b.index('With real sensors:'):].rstrip() + '\n'; sys.exit(0 if '<!-- real-sensors:start -->\n\x60\x60\x60text\n' + b + '\x60\x60\x60\n<!-- real-sensors:end -->' in c else 1)\""
for f in $(cat docs/figures/LIST); do
  check "docs/figures/$f.svg is current (run docs/update-readme-figures.sh)" "cmp -s docs/figures/$f.svg '$paper/$f.svg'"
done
for f in docs/figures/*.svg; do
  name=$(basename "$f" .svg)
  check "docs/figures/$name.svg is listed in docs/figures/LIST" "grep -qx '$name' docs/figures/LIST"
done

# The last sample of the paper's continuous BNFTSMC run with |zeta_e| >= 1e-5 m, as the docs
# quote it (to 0.1 s).
"$strato" simulate --csv "$out/continuous.csv" > /dev/null
last=$(python3 - "$out/continuous.csv" <<'PY'
import csv, math, sys
rows = csv.reader(open(sys.argv[1]))
head = next(rows)
t, e, u = head.index("t"), [head.index(c) for c in ("e_x", "e_y", "e_z")], head.index("u_Fx")
last = None
for r in rows:
    if r[u] and math.sqrt(sum(float(r[i]) ** 2 for i in e)) >= 1e-5:
        last = float(r[t])
print(f"{last:.1f}")
PY
)
rm -f "$out/continuous.csv"
echo "[docs] BNFTSMC (continuous) is last at or above 1e-5 m at t = $last s"
for f in README.md docs/scenario.md docs/control.md; do
  check "$f quotes it (below 1e-5 m after t = $last s)" "grep -Pzq '1e-5 m[\s\S]{0,80}?after t = $last s' $f"
done

# The README's list of core's files.
listed=$(sed -n '/^Inside `core\/src\/`/,/checks that this list is/p' README.md | grep -o '`[a-z0-9_/]*\.rs`' | tr -d '`' | sort)
actual=$(cd core/src && find . -name '*.rs' | sed 's|^\./||' | sort)
check "README.md lists every file of core/src (and no other)" "[ \"\$listed\" = \"\$actual\" ] || { diff <(echo \"\$listed\") <(echo \"\$actual\"); false; }"

# The TOML blocks of docs/scenario.md are scenarios strato accepts.
python3 - "$out" <<'PY'
import re, sys
for k, block in enumerate(re.findall(r"^```toml\n(.*?)^```", open("docs/scenario.md").read(), re.M | re.S)):
    open(f"{sys.argv[1]}/scenario-{k}.toml", "w").write(block)
PY
for f in "$out"/scenario-*.toml; do
  check "docs/scenario.md TOML block $(basename "$f" .toml) passes strato scenario --check" "'$strato' scenario --check '$f'"
done

echo "docs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
