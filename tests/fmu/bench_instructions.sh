#!/usr/bin/env bash
# Load-independent cost of the FMI layer: instructions per controller step (valgrind callgrind's
# instruction count, N steps minus 0 steps, divided by N) through the packaged FMU and through
# TrackingController::step directly. Needs the rust-fmi harness built (see run.sh).
set -euo pipefail
bin=${1:?path to strato-fmu-import}
n=${2:-2000}
ir() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" only "$1" "$2" 2>&1 | awk '/Collected/ {print $4}'
}
per_step() {
  local a b
  a=$(ir "$1" 0)
  b=$(ir "$1" "$n")
  echo $(( (b - a) / n ))
}
fs=$(per_step fmu-step); cs=$(per_step core-step); fa=$(per_step fmu-sample); ca=$(per_step core-sample)
awk -v fs="$fs" -v cs="$cs" -v fa="$fa" -v ca="$ca" 'BEGIN {
  printf "instructions per step: fmi2DoStep %d vs TrackingController::step %d (ratio %.3f, %+.1f %%)\n", fs, cs, fs / cs, (fs / cs - 1) * 100
  printf "instructions per sample: set y + get u + fmi2DoStep %d vs TrackingController::step %d (ratio %.3f, %+.1f %%)\n", fa, ca, fa / ca, (fa / ca - 1) * 100
}'
