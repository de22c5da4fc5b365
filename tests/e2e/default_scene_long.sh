#!/usr/bin/env bash
# Long (label "long"): the README's main job, the default scene to the end. It must stay
# quasi-static after the start-up (E_kin/W_ext < 0.1 past γ_a = 0.1 %) and put the band through
# the neck (Gaussian centre within the notch opening at every section).
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$exe" run "$cases/bentheim_notched.toml" --out "$out/run" --no-figures
awk -F, 'NR > 1 && $3 > 0.001 && $11 > 0.1 { print "not quasi-static at gamma_a = " $3 ": " $11; bad = 1 } END { exit bad }' \
  "$out/run/curve.csv"
"$exe" bandwidth "$out/run" | tee "$out/band.txt"
awk '/centre y =/ { for (i = 1; i <= NF; ++i) if ($i == "y") { c = $(i + 2); if (c < 18.05 || c > 20.05) { print "band off the neck: " c; bad = 1 } } }
     END { exit bad }' "$out/band.txt"
