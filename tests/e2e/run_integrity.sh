#!/usr/bin/env bash
# End-to-end: a result is never lost or half-trusted. Each check below is one of the probes that
# main failed (two runs into one folder, a silently replaced run, a trusted corrupted checkpoint,
# a continued half-written curve, a repeated curve row, SIGTERM without a checkpoint, a crash on a
# full disk, nonsense input accepted), run as a user meets it on the command line.
set -uo pipefail
exe=$1 cases=$2 work=$(mktemp -d)
trap 'umount "$work/full" 2>/dev/null; rm -rf "$work"' EXIT
scene=$cases/bentheim_notched.toml
# About 900 particles, a snapshot and checkpoint every 39 steps, a curve row every 2.
small=(--set sph.delta=1.0e-3 --set sph.output_interval=5e-5 --no-figures)
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# expect NAME RC FRAGMENT COMMAND...: the command exits RC and its output holds FRAGMENT.
expect() {
  local name=$1 rc=$2 fragment=$3
  shift 3
  local out got
  out=$("$@" 2>&1)
  got=$?
  if [ "$got" -ne "$rc" ]; then fail "$name: exit $got, expected $rc: ${out:0:400}"; return; fi
  if ! grep -qF -- "$fragment" <<< "$out"; then fail "$name: no '$fragment' in: ${out:0:400}"; return; fi
  echo "ok: $name"
}
status_of() { sed -n 's/.*"status": "\(.*\)".*/\1/p' "$1/summary.json"; }
# Every row whole (13 finite numbers) and the steps strictly increasing.
curve_sound() {
  awk -F, 'NR > 1 { if (NF != 15 || (NR > 2 && $1 + 0 <= last)) exit 1; for (i = 1; i <= NF; ++i) if ($i !~ /^-?[0-9.e+-]+$/) exit 1;
           last = $1 + 0 }' "$1/curve.csv"
}

# --- Run folders are owned ---------------------------------------------------------------------
expect "a short run" 0 "stopped after --steps" "$exe" run "$scene" --out "$work/a" --steps 120 "${small[@]}"
[ "$(status_of "$work/a")" = step_limit ] || fail "summary.json of a --steps run says $(status_of "$work/a")"
curve_sound "$work/a" || fail "curve of a short run"
row_step=$(sed -n 3p "$work/a/curve.csv" | cut -d, -f1)
expect "--steps ending on a curve row" 0 "" "$exe" run "$scene" --out "$work/b" --steps $((10 * row_step)) "${small[@]}"
curve_sound "$work/b" || fail "a run ending on a row step repeats its last row"

"$exe" run "$scene" --out "$work/c" "${small[@]}" > "$work/c.log" 2>&1 &
pid=$!
for _ in $(seq 100); do [ -s "$work/c/checkpoint.h5" ] && break; sleep 0.2; done
expect "a second run into a running run's folder" 2 "another crushband run is writing" \
  "$exe" run "$scene" --out "$work/c" --steps 10 "${small[@]}"
sleep 1
kill -TERM $pid
wait $pid
rc=$?
[ "$rc" -eq 143 ] || fail "SIGTERM: exit $rc, expected 143: $(cat "$work/c.log")"
[ "$(status_of "$work/c")" = interrupted ] || fail "summary.json after SIGTERM says $(status_of "$work/c")"
curve_sound "$work/c" || fail "the first run's curve after a refused second run and SIGTERM"
expect "resume after SIGTERM" 0 "stopped after --steps" "$exe" run --resume "$work/c" --steps 100
curve_sound "$work/c" || fail "a resumed curve repeats or breaks a row"
# A scene without `name` is named by its file; a resumed run (its folder's scene.toml) keeps that name.
sed '/^name = /d' "$scene" > "$work/unnamed_specimen.toml"
expect "a run of a scene without a name" 0 "stopped after --steps" "$exe" run "$work/unnamed_specimen.toml" --out "$work/u" --steps 40 "${small[@]}"
expect "its resume" 0 "stopped after --steps" "$exe" run --resume "$work/u" --steps 40
grep -q '"scene_name": "unnamed_specimen"' "$work/u/summary.json" || fail "the resumed run is named $(grep scene_name "$work/u/summary.json")"

expect "a run into a folder holding a run" 2 "holds a run already" "$exe" run "$scene" --out "$work/a" --steps 5 "${small[@]}"
touch "$work/a/stale_figure.png"
expect "--overwrite replaces it" 0 "stopped after --steps" \
  "$exe" run "$scene" --out "$work/a" --overwrite --steps 120 "${small[@]}"
[ -e "$work/a/stale_figure.png" ] && fail "--overwrite left a stale figure"
mkdir -p "$work/thesis" && touch "$work/thesis/chapter1.tex"
expect "--overwrite of a folder that holds no run" 2 "holds files but no crushband run" \
  "$exe" run "$scene" --out "$work/thesis" --overwrite --steps 5 "${small[@]}"
[ -e "$work/thesis/chapter1.tex" ] || fail "--overwrite deleted a user's file"
expect "--out ''" 2 "empty path" "$exe" run "$scene" --out "" --steps 5
expect "a name with separators" 2 "plain file name" "$exe" run "$scene" --set 'name="../../../x"' --steps 5

sed -e 's/^element_size = 0.5e-3 .*/element_size = 2.0e-3/' -e 's/^final_strain = 0.018 .*/final_strain = 0.001/' \
  "$scene" > "$work/coarse_fem.toml"
expect "an FEM run" 0 "finished" "$exe" fem "$work/coarse_fem.toml" --out "$work/fem" --no-figures
[ "$(status_of "$work/fem")" = finished ] || fail "summary.json of a finished FEM run says $(status_of "$work/fem")"
expect "an FEM run into a folder holding a run" 2 "holds a run already" \
  "$exe" fem "$work/coarse_fem.toml" --out "$work/fem" --no-figures

# --- Nothing written is half-trusted -------------------------------------------------------------
size=$(stat -c %s "$work/a/checkpoint.h5")
cp -r "$work/a" "$work/flipped"
printf '\xde\xad\xbe\xef\xde\xad\xbe\xef' | dd of="$work/flipped/checkpoint.h5" bs=1 seek=$((size / 2)) conv=notrunc status=none
expect "8 flipped bytes in the checkpoint" 2 "corrupted checkpoint" "$exe" run --resume "$work/flipped" --steps 5
cp -r "$work/a" "$work/garbage"
head -c 4096 /dev/urandom | dd of="$work/garbage/checkpoint.h5" bs=1 seek=$((size / 4)) conv=notrunc status=none
expect "4 kB of garbage in the checkpoint" 2 "corrupted checkpoint" "$exe" run --resume "$work/garbage" --steps 5

cp -r "$work/a" "$work/torn"
kept=$(wc -l < "$work/torn/curve.csv")
printf '%s' "99999,1.5,2" >> "$work/torn/curve.csv"  # a row cut by a crash after the checkpoint
expect "resume over a half-written last row" 0 "" "$exe" run --resume "$work/torn" --steps 40
curve_sound "$work/torn" || fail "the half-written row survived the resume"
[ "$(head -n "$kept" "$work/torn/curve.csv")" = "$(cat "$work/a/curve.csv")" ] || fail "resume lost rows before the checkpoint"
cp -r "$work/a" "$work/cut"
head -n 3 "$work/a/curve.csv" > "$work/cut/curve.csv"
expect "resume of a curve cut before its checkpoint" 2 "cannot be continued" "$exe" run --resume "$work/cut" --steps 5

if mkdir -p "$work/full" && mount -t tmpfs -o size=400k tmpfs "$work/full" 2> /dev/null; then
  expect "a full disk" 1 "No space left on device" "$exe" run "$scene" --out "$work/full/run" --steps 5000 "${small[@]}"
else
  echo "skipped: a full disk (cannot mount a small tmpfs here)"
fi

# --- Size and value guards -----------------------------------------------------------------------
expect "geometry.width = 1e300" 2 "e+305 particles" "$exe" run "$scene" --set geometry.width=1e300 --steps 1
expect "sph.delta = 1.0 (one particle)" 2 "at least 10 are needed" "$exe" run "$scene" --set sph.delta=1.0 --steps 1
expect "sph.delta = 1e-7 (refused before allocating)" 2 "GB of memory" \
  timeout 20 "$exe" run "$scene" --set sph.delta=1e-7 --steps 1
expect "fem.element_size = 1e-7" 2 "dofs" "$exe" fem "$scene" --set fem.element_size=1e-7
expect "a --set value with a line break" 2 "line break" "$exe" run "$scene" --set $'sph.C0=0.1\n[x]' --steps 1
expect "fem --threads -3" 2 "-3 must be in [0, inf)" "$exe" fem "$scene" --threads -3
msg=$("$exe" run "$scene" --steps 0 2>&1)
[ ${#msg} -lt 200 ] && grep -qF "0 must be in [1, inf)" <<< "$msg" && echo "ok: a short CLI range error" ||
  fail "CLI range error: $msg"
printf 'eps_xx,eps_yy,eps_zz,eps_xy\n0,-1e300,0,0\n' > "$work/table.csv"
printf '[material]\npreset = "tuffeau"\n[path]\ntype = "strain_table"\nfile = "table.csv"\n' > "$work/table.toml"
expect "a strain table with -1e300" 2 "must be in [-0.5, 0.5]" "$exe" point "$work/table.toml" --out "$work/table_out.csv"
sed '4s/^\([^,]*\),[^,]*,/\1,nan,/' "$work/a/curve.csv" > "$work/nan_curve.csv"
expect "compare with a NaN" 2 "not a finite number" "$exe" compare "$work/a/curve.csv" "$work/nan_curve.csv"

echo "$failures failed"
[ "$failures" -eq 0 ]
