#!/usr/bin/env bash
# Side-by-side benchmark of the oscillating plate (Gray et al. 2001) against PySPH (README,
# "Benchmarks"): crushband runs cases/oscillating_plate.toml, then PySPH's solid-mechanics scheme
# runs on the same particles (plate and clamp, read from crushband's first snapshot), with the
# same kernel (Wendland C2), h, time step and end time, one after the other, on one thread each.
# Prints each code's particle-steps per second (all particles, plate and clamp/wall, per step),
# wall and CPU time, and period error against thin-plate theory, and the ratios.
#
# usage (from the repository root, after a Release build):
#   benchmarks/pysph_plate.sh [END_TIME_S]        # default: the scene's end_time (1 s)
# CRUSHBAND (default build/release/apps/crushband) and OUT (default a temporary folder) override.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
crushband=${CRUSHBAND:-build/release/apps/crushband}
scene=cases/oscillating_plate.toml
if ! /usr/bin/python3 -c "import pysph, h5py" 2>/dev/null; then
  echo "pysph_plate.sh: PySPH is not installed for /usr/bin/python3; install it with: apt-get install python3-pysph" >&2
  exit 1
fi
[ -x "$crushband" ] || { echo "pysph_plate.sh: no $crushband; build first (cmake --build build/release --target crushband)" >&2; exit 1; }
out=${OUT:-$(mktemp -d /tmp/pysph_plate.XXXXXX)}
mkdir -p "$out"
set_end=()
[ $# -ge 1 ] && set_end=(--set "loading.end_time=$1")

# CPU seconds (user + system) beside the wall time: on a loaded machine the wall time measures the load.
TIMEFORMAT='%U %S'
{ time OMP_NUM_THREADS=1 "$crushband" run "$scene" --out "$out/crushband" --overwrite --no-figures "${set_end[@]}" \
  > "$out/crushband.log" 2>&1; } 2> "$out/crushband.cpu"
read -r h dt tf E nu rho eps alpha beta < <(/usr/bin/python3 - "$out/crushband" <<'PY'
import csv, sys, tomllib
run = sys.argv[1]
s = tomllib.loads(open(run + "/scene.toml").read())
rows = list(csv.DictReader(open(run + "/curve.csv")))
dt = float(rows[-1]["time"]) / float(rows[-1]["step"])
sph, m = s["sph"], s["material"]
print(sph["delta"] * sph.get("kh", 1.5), dt, rows[-1]["time"], m["E"], m["nu"], m["rho0"], sph.get("artificial_stress", 0.0),
      sph.get("viscosity_alpha", 0.2), sph.get("viscosity_beta", 0.4))
PY
)
(cd "$out" && OMP_NUM_THREADS=1 /usr/bin/python3 "$here/pysph_plate.py" "$out/crushband/particles.h5" "$out/pysph" \
  "$h" "$dt" "$tf" "$E" "$nu" "$rho" "$eps" "$alpha" "$beta" > "$out/pysph.json" 2> "$out/pysph.log")
/usr/bin/python3 "$here/plate_table.py" "$out/crushband" "$out/crushband.cpu" "$out/pysph.json"
echo "(outputs in $out)"
