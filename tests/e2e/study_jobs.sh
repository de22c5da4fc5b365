#!/usr/bin/env bash
# End-to-end: `crushband verify --plan` and `--jobs` on a tiny compare study (one SPH and one FEM
# run of the coarse notched scene to gamma_a = 0.02 %). The plan names exactly the run folders
# the suite makes, runs nothing, and once its lines have run by hand the suite makes no run and
# writes the same table; --jobs 2 makes both runs in child processes and writes the table of
# --jobs 1. Tables are compared byte for byte but for wall_s, the machine's time, not a result;
# every study is run from its own folder with --runs runs, so the run paths in them are equal.
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
study=(verify compare --cases "$cases" --runs runs --out verify --final-strain 2e-4 --speed-scale 8000 --no-figures
       --set sph.delta=1.5e-3 --set fem.element_size=2.0e-3 --set sph.output_interval=1e-4)
fail() { echo "FAIL: $1"; exit 1; }
table() { cut -d, -f3 --complement "$out/$1/verify/compare/compare.csv"; }  # without wall_s
folders() { (cd "$out/$1/runs" && find . -mindepth 1 -maxdepth 1 -type d -printf 'runs/%P\n' | sort); }
study_in() { mkdir -p "$out/$1" && (cd "$out/$1" && "$exe" "${study[@]}" "${@:2}" > log 2>&1) || fail "$1: $(tail -3 "$out/$1/log")"; }

study_in one --jobs 1
grep -q 'solver runs: 2, 0 found finished in the cache, 2 made in this process' "$out/one/log" || fail "--jobs 1: $(grep 'solver runs' "$out/one/log")"

study_in hand --plan plan.txt
[ ! -e "$out/hand/runs" ] || fail "--plan made runs: $(ls "$out/hand/runs")"
planned=$({ grep -o -- '--out [^ ]*' "$out/hand/plan.txt" || true; } | cut -d' ' -f2 | sort)
[ "$planned" = "$(folders one)" ] || fail "the plan's folders: $planned; the suite's: $(folders one)"
echo "ok: the plan lists the suite's $(wc -l < "$out/hand/plan.txt") runs and runs nothing"
(cd "$out/hand" && bash plan.txt > hand.log 2>&1) || fail "the plan's lines: $(tail -3 "$out/hand/hand.log")"
touch "$out/hand/marker"
study_in hand
grep -q 'solver runs: 2, 2 found finished in the cache, 0 made in this process' "$out/hand/log" ||
  fail "after the plan: $(grep 'solver runs' "$out/hand/log")"
[ -z "$(find "$out/hand/runs" -newer "$out/hand/marker" -name summary.json)" ] || fail "the suite ran again after the plan"
[ "$(table hand)" = "$(table one)" ] || fail "the plan's runs give another table: $(diff <(table one) <(table hand))"
study_in hand --plan again.txt
[ ! -s "$out/hand/again.txt" ] || fail "a plan after the runs still lists: $(cat "$out/hand/again.txt")"
echo "ok: after the plan's lines the suite made no run and wrote the same table; a new plan is empty"

study_in two --jobs 2
grep -q '2 made in 2 child processes at once, 0 made in this process' "$out/two/log" ||
  fail "--jobs 2: $(grep 'solver runs' "$out/two/log")"
[ "$(table two)" = "$(table one)" ] || fail "--jobs 2 gives another table: $(diff <(table one) <(table two))"
echo "ok: --jobs 2 made both runs in child processes and wrote the table of --jobs 1"

# A bad --jobs or --plan is an input error (exit 2) that says why.
check_refused() {
  local rc=0 message=$1; shift
  (cd "$out" && "$exe" "${study[@]}" "$@") > "$out/refused.log" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] && grep -q "$message" "$out/refused.log" || fail "$*: exit $rc, $(cat "$out/refused.log")"
}
check_refused 'must be in' --jobs 0
check_refused 'is a folder' --plan "$out"
check_refused 'no folder' --plan "$out/missing/plan.txt"
echo "ok: --jobs 0, a folder and a missing folder as --plan are refused with exit 2"
