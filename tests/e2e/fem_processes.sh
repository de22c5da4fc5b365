#!/usr/bin/env bash
# End-to-end: `mpirun -np 2 crushband fem` on the coarse notched specimen through yield, first
# damage and its growth (about 150 steps) gives the run of one process: the same load steps, the curve
# and the last VTU's fields to the bound of compare_fem_runs.py. A run stopped by SIGTERM on 2
# processes resumes on 1, and one stopped on 1 resumes on 2, each to the same run; so do both
# path controls. UMFPACK on 2 processes is refused with exit 2, naming the key.
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d) here=$(dirname "$0")
trap 'rm -rf "$out"' EXIT
python=/usr/bin/python3
"$python" -c "import meshio" || { echo "no python3-meshio: run scripts/install-deps.sh"; exit 1; }
command -v mpirun > /dev/null || { echo "no mpirun: run scripts/install-deps.sh (openmpi-bin)"; exit 1; }
two=(mpirun --allow-run-as-root --oversubscribe -np 2)
# Refined in the neck, so that the processes hold different cells and hanging nodes at their
# boundaries; p_c0 heterogeneous (2 %), so that its draw is held to be that of one process too.
scene=("$cases/bentheim_notched.toml" --set fem.element_size=2.0e-3 --set fem.neck_element_size=1.0e-3
  --set loading.final_strain=0.0075
  --set 'heterogeneity.field="pc0"' --set heterogeneity.relative_sd=0.02 --set heterogeneity.seed=20262)
fail() { echo "$1"; cat "$out"/*.log; exit 1; }
field() { "$python" -c "import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1/summary.json" "$2"; }
status() { field "$1" status; }

"$exe" fem "${scene[@]}" --out "$out/one" --no-figures > "$out/one.log" 2>&1 || fail "1 process failed"
"${two[@]}" "$exe" fem "${scene[@]}" --out "$out/two" --no-figures > "$out/two.log" 2>&1 || fail "2 processes failed"
grep -q '^finished: .* on 2 processes$' "$out/two.log" || fail "2 processes: no 'finished ... on 2 processes'"
[ "$(grep -c '^finished: ' "$out/two.log")" -eq 1 ] || fail "2 processes: more than one report"
[ "$(status "$out/two")" = finished ] || fail "2 processes: summary.json says $(status "$out/two")"
[ "$(field "$out/two" processes)" = 2 ] && [ "$(field "$out/one" processes)" = 1 ] ||
  fail "summary.json's processes: $(field "$out/two" processes) and $(field "$out/one" processes), not 2 and 1"
"$python" "$here/compare_fem_runs.py" "$out/one" "$out/two" || fail "2 processes differ from 1"
echo "ok: 2 processes give the run of 1"

# SIGTERM once the curve has 30 rows (mpirun passes it on to the processes), then the resume.
stop_after_30_rows() {
  local run=$1; shift
  "$@" fem "${scene[@]}" --out "$out/$run" --no-figures > "$out/$run.log" 2>&1 &
  local pid=$!
  until [ -f "$out/$run/curve.csv" ] && [ "$(wc -l < "$out/$run/curve.csv")" -gt 30 ]; do
    kill -0 $pid 2> /dev/null || fail "$run ended before SIGTERM"
    sleep 0.05
  done
  kill -TERM $pid
  wait $pid || true
  [ "$(status "$out/$run")" = interrupted ] || fail "$run: summary.json says $(status "$out/$run")"
  [ -s "$out/$run/checkpoint" ] || fail "$run: no checkpoint"
}
stop_after_30_rows from_two "${two[@]}" "$exe"
"$exe" fem --resume "$out/from_two" --no-figures > "$out/resumed_on_one.log" 2>&1 || fail "resume on 1 failed"
"$python" "$here/compare_fem_runs.py" "$out/one" "$out/from_two" || fail "stopped on 2, resumed on 1: another run"
stop_after_30_rows from_one "$exe"
"${two[@]}" "$exe" fem --resume "$out/from_one" --no-figures > "$out/resumed_on_two.log" 2>&1 ||
  fail "resume on 2 failed"
"$python" "$here/compare_fem_runs.py" "$out/one" "$out/from_one" || fail "stopped on 1, resumed on 2: another run"
echo "ok: a checkpoint of 2 processes resumes on 1, and one of 1 on 2"

# The path controls (quasi-static), whose bordered Newton reads the platen's derivatives and the
# neck gauge across the processes: to γ_a = 0.64 %, where both have taken over from the platen
# (the dissipation control stops at 0.648 % on this mesh).
for control in neck dissipation; do
  path=("${scene[@]}" --set 'fem.dynamics="quasi_static"' --set "fem.control=\"$control\""
    --set loading.final_strain=0.0064)
  "$exe" fem "${path[@]}" --out "$out/$control-one" --no-figures > "$out/$control-one.log" 2>&1 ||
    fail "$control control, 1 process, failed"
  "${two[@]}" "$exe" fem "${path[@]}" --out "$out/$control-two" --no-figures > "$out/$control-two.log" 2>&1 ||
    fail "$control control, 2 processes, failed"
  "$python" "$here/compare_fem_runs.py" "$out/$control-one" "$out/$control-two" ||
    fail "$control control: 2 processes differ from 1"
done
echo "ok: under both path controls 2 processes give the run of 1"

set +e
msg=$("${two[@]}" "$exe" fem "${scene[@]}" --set 'fem.linear_solver="umfpack"' --out "$out/umfpack" 2>&1)
rc=$?
set -e
[ "$rc" -ne 0 ] || fail "UMFPACK on 2 processes ran"
echo "$msg" | grep -qF "key 'fem.linear_solver' = \"umfpack\" runs on one process" || fail "unclear error: $msg"
echo "ok: UMFPACK on 2 processes refused"
