#!/usr/bin/env bash
# Regenerates what README.md shows of `strato paper`: docs/paper-output.txt (its printed tables,
# without the run-time line), the README block between the paper-output markers, and the figures
# in docs/figures/. tests/docs/run.sh fails when any of them drifts from what the code produces.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/paper}
cargo build --release -q -p strato-cli
target/release/strato paper --out "$out" | grep -v '^[0-9]* runs in ' > docs/paper-output.txt
mkdir -p docs/figures
for f in $(cat docs/figures/LIST); do
  cp "$out/$f.svg" docs/figures/
done
python3 - <<'PY'
import re
readme = open("README.md").read()
block = open("docs/paper-output.txt").read()
new, n = re.subn(r"(<!-- paper-output:start -->\n```text\n).*?(```\n<!-- paper-output:end -->)",
                 lambda m: m.group(1) + block + m.group(2), readme, flags=re.S)
if n != 1:
    raise SystemExit("README.md needs exactly one paper-output block")
open("README.md", "w").write(new)
# docs/control.md's "Measurement noise" shows the "With real sensors" section of the output.
control = open("docs/control.md").read()
section = block[block.index("With real sensors:"):].rstrip() + "\n"
new, n = re.subn(r"(<!-- real-sensors:start -->\n```text\n).*?(```\n<!-- real-sensors:end -->)",
                 lambda m: m.group(1) + section + m.group(2), control, flags=re.S)
if n != 1:
    raise SystemExit("docs/control.md needs exactly one real-sensors block")
open("docs/control.md", "w").write(new)
PY
echo "updated docs/paper-output.txt, docs/figures/, the README block and the real-sensors block of docs/control.md"
