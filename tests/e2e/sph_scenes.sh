#!/usr/bin/env bash
# End-to-end: `crushband run` on every shipped scene (a short run of each) writes the curve,
# snapshots (HDF5 + XDMF) and, for the default scene, the figures (PNG + PDF, with scripts that
# redraw them from any folder) and a clean progress log; an interrupted run resumes
# to the same state as an uninterrupted one; Ctrl-C leaves a checkpoint; bad scenes exit 2
# naming the file and key.
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
specimen_header="step,time,axial_strain,axial_force,axial_stress,differential_stress,von_mises_q,bottom_force,kinetic_energy,external_work,confinement_work,ekin_over_wext,ekin_over_work,max_damage,crushed_fraction"
plate_header="step,time,tip_deflection,kinetic_energy,elastic_energy,viscous_work"
for f in "$cases"/*.toml; do
  name=$(basename "$f" .toml)
  header=$specimen_header
  [ "$name" = oscillating_plate ] && header=$plate_header
  figures=--no-figures
  [ "$name" = bentheim_notched ] && figures=
  # From $out with a relative --out, so that the figure scripts' paths are tested for that case.
  (cd "$out" && "$exe" run "$f" --out "$name" --steps 40 $figures > "$name.log" 2> "$name.err")
  [ "$(head -1 "$out/$name/curve.csv")" = "$header" ] || { echo "$name: bad curve header"; exit 1; }
  [ "$(tail -1 "$out/$name/curve.csv" | cut -d, -f1)" = 40 ] || { echo "$name: curve does not end at step 40"; exit 1; }
  if grep -qiE "nan|inf" "$out/$name/curve.csv"; then echo "$name: non-finite values"; exit 1; fi
  [ "$header" = "$specimen_header" ] && python3 "$(dirname "$0")/check_kinetic_ratios.py" "$out/$name/curve.csv" > /dev/null
  grep -q 'Format="HDF">particles.h5:/snapshots/step_000000040/stress' "$out/$name/particles.xdmf" \
    || { echo "$name: no final snapshot in the XDMF"; exit 1; }
  [ -s "$out/$name/checkpoint.h5" ] || { echo "$name: no checkpoint"; exit 1; }
  # The plate has no platen (γ_a stays 0): its XDMF time is the simulated time, the curve's at step 40.
  [ "$header" = "$plate_header" ] && python3 - "$out/$name" <<'PY'
import re, sys
run = sys.argv[1]
times = [float(t) for t in re.findall(r'<Time Value="([^"]*)"', open(f"{run}/particles.xdmf").read())]
last = float(open(f"{run}/curve.csv").read().split()[-1].split(",")[1])
if len(times) < 2 or times[-1] != last or any(b <= a for a, b in zip(times, times[1:])):
    sys.exit(f"plate XDMF times {times} do not rise to the curve's time {last} at step 40")
PY
  echo "ok: $name ($(head -1 "$out/$name.log"))"
done
# Progress in a log file: plain lines (no carriage return) that count the 40 steps asked for.
err=$out/bentheim_notched.err
if grep -q $'\r' "$err"; then echo "carriage return in the progress log"; exit 1; fi
grep -q "^step 40/40 " "$err" || { echo "no progress line 'step 40/40'"; cat "$err"; exit 1; }
echo "ok: progress log ($(grep '^step' "$err" | tail -1))"
# Figures: the maps on viridis, damage on [0, 1], the scene and γ_a in the title; a PDF beside
# each PNG, redrawn by its script run from another folder.
run=$out/bentheim_notched
grep -q "set palette defined (0 '#440154'" "$run/final_state.gp" || { echo "final_state.gp: not viridis"; exit 1; }
grep -q 'set cbrange \[0:1\]' "$run/final_state.gp" || { echo "final_state.gp: damage not on [0:1]"; exit 1; }
grep -q 'title "bentheim notched (SPH) at γ_a = ' "$run/final_state.gp" || { echo "final_state.gp: no γ_a in the title"; exit 1; }
for fig in force_strain final_state bands; do
  for ext in png pdf; do [ -s "$run/$fig.$ext" ] || { echo "no $fig.$ext"; exit 1; }; done
  rm "$run/$fig.png" "$run/$fig.pdf"
  (cd /tmp && gnuplot "$run/$fig.gp") || { echo "$fig.gp fails when run from /tmp"; exit 1; }
  for ext in png pdf; do [ -s "$run/$fig.$ext" ] || { echo "$fig.gp run from /tmp wrote no $fig.$ext"; exit 1; }; done
done
echo "ok: figures (PNG + PDF) redrawn from /tmp"

# Resume: 60 + 40 steps equal 100 steps (same threads).
scene=$cases/tuffeau_2p5_het1.toml
"$exe" run "$scene" --out "$out/straight" --steps 100 --no-figures > /dev/null
"$exe" run "$scene" --out "$out/parts" --steps 60 --no-figures > /dev/null
"$exe" run --resume "$out/parts" --steps 40 --no-figures > /dev/null
cmp "$out/straight/final_particles.csv" "$out/parts/final_particles.csv" || { echo "resume differs"; exit 1; }
[ "$(tail -1 "$out/straight/curve.csv")" = "$(tail -1 "$out/parts/curve.csv")" ] || { echo "resumed curve differs"; exit 1; }
echo "ok: resumed run matches the uninterrupted one"

# Ctrl-C: exit 130 with a checkpoint that resumes.
"$exe" run "$cases/bentheim_notched.toml" --out "$out/interrupted" --no-figures > "$out/interrupted.log" 2>&1 &
pid=$!
sleep 3
kill -INT $pid
set +e
wait $pid
rc=$?
set -e
[ "$rc" -eq 130 ] || { echo "interrupted run exited $rc"; cat "$out/interrupted.log"; exit 1; }
grep -q "continue with: crushband run --resume" "$out/interrupted.log" || { echo "no resume hint"; exit 1; }
"$exe" run --resume "$out/interrupted" --steps 5 --no-figures > /dev/null
echo "ok: Ctrl-C wrote a checkpoint that resumes"

# Bad scenes.
check_bad() {  # file, expected message fragment
  set +e
  msg=$("$exe" run "$1" --out "$out/bad" --steps 1 2>&1)
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "bad scene $1 exited $rc: $msg"; exit 1; }
  echo "$msg" | grep -qF "$2" || { echo "unclear error: $msg"; exit 1; }
  echo "ok: rejected ($msg)"
}
sed 's/^kh = 1.5/kh = 5.0/' "$cases/bentheim_notched.toml" > "$out/bad_kh.toml"
check_bad "$out/bad_kh.toml" "bad_kh.toml: key 'sph.kh' = 5"
awk '/^\[sph\]/ {skip = 1} /^\[fem\]/ {skip = 0} !skip' "$cases/bentheim_notched.toml" > "$out/no_sph.toml"
check_bad "$out/no_sph.toml" "no_sph.toml: the SPH solver needs a [sph] section"

# Gradient damage with l = 3Δ: the explicit Eq. 33 amplifies particle-scale noise, and the run says so.
sed -e 's/^model = "integral"/model = "gradient"\nl_over_delta = 3.0/' "$cases/bentheim_notched.toml" > "$out/gradient_l3.toml"
"$exe" run "$out/gradient_l3.toml" --out "$out/gradient_l3" --steps 2 --no-figures 2> "$out/gradient_l3.err" > /dev/null
grep -q "amplifies particle-scale noise" "$out/gradient_l3.err" || { echo "no l/delta warning"; cat "$out/gradient_l3.err"; exit 1; }
sed -e 's/^model = "integral"/model = "gradient"/' "$cases/bentheim_notched.toml" > "$out/gradient_a2.toml"
"$exe" run "$out/gradient_a2.toml" --out "$out/gradient_a2" --steps 2 --no-figures 2> "$out/gradient_a2.err" > /dev/null
if grep -q "particle-scale noise" "$out/gradient_a2.err"; then echo "warning at the default l^2 = A2"; exit 1; fi
echo "ok: l/delta warning for l = 3 delta, none at l^2 = A2"
