#!/usr/bin/env bash
# Builds FMI++ (the PyPI package fmipp, a C++ importer with a SWIG Python interface) into the
# repository's venv for tests/fmu/fmipp (idempotent; prints what it skipped). PyPI has only its
# sdist for Linux. Its setup.py compiles and links the SUNDIALS CVODE integrators, which only its
# model-exchange wrappers use and whose API it does not build against with Debian 12's SUNDIALS 6;
# the edit below drops them, which leaves the co-simulation import these tests use untouched.
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
version=2.1.0
venv="$root/.venv"
py="$venv/bin/python"

tests_setup="$root/tests/setup"
bash "$tests_setup/apt.sh" swig g++ python3-dev libboost-filesystem-dev libboost-system-dev
bash "$tests_setup/python.sh"

installed=$("$py" -c 'import importlib.metadata as m; print(m.version("fmipp"))' 2>/dev/null || true)
if [ "$installed" = "$version" ] && "$py" -c 'import fmipp; fmipp.FMUCoSimulationV2' 2>/dev/null; then
  echo "[fmipp] fmipp $version is already in the venv: skipped the download, the patch and the build"
  exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "[fmipp] pip download fmipp==$version (sdist)"
"$venv/bin/pip" download -q --disable-pip-version-check --no-binary :all: --no-deps -d "$work" "fmipp==$version"
tar -xzf "$work/fmipp-$version.tar.gz" -C "$work"
src="$work/fmipp-$version"

echo "[fmipp] setup.py without SUNDIALS"
# Each edit must match exactly once: another sdist fails here instead of building something else.
"$py" - "$src/setup.py" <<'PY'
import sys
path = sys.argv[1]
text = open(path).read()
for old, new in [
    ("    ( 'USE_SUNDIALS', None ),\n", ""),
    ("'-outdir', 'fmipp', '-DUSE_SUNDIALS' ]", "'-outdir', 'fmipp' ]"),
    ("    '-lboost_system',\n    '-lsundials_cvode',\n    '-lsundials_nvecserial'\n",
     "    '-lboost_system',\n"),
]:
    assert text.count(old) == 1, f"{path}: expected exactly one {old!r}"
    text = text.replace(old, new)
assert "USE_SUNDIALS" not in text and "-lsundials" not in text, path
open(path, "w").write(text)
PY
# Two compiler processes (this machine has two cores): about half the build time.
printf '\n[build_ext]\nparallel = 2\n' >> "$src/setup.cfg"

echo "[fmipp] pip install (compiles FMI++ and its SWIG wrappers, about 1.5 min)"
"$venv/bin/pip" install -q --disable-pip-version-check --no-deps --no-cache-dir "$src"
"$py" -c 'import fmipp; fmipp.FMUCoSimulationV2; print("[fmipp] installed fmipp", fmipp.__file__)'
