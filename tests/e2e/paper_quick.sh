#!/usr/bin/env bash
# End-to-end: `crushband verify paper` on a tiny quick tier (every paper run, coarsened with
# --set to Δ = 1.5 mm and γ_a = 0.05 %): the plan lists each run once with the tier's settings,
# the FEM reference of the scenes the tier has it for, the suite writes one scorecard row per
# scored quantity with its tier and the FEM's value where it has one, the particle order of
# both kernel-correction runs, the band-growth table and a figure sheet per run. No band forms at
# this travel, so every measured row fails and reads "none" where nothing was measured: this
# checks the plumbing; the measures have their own tests (BandAngles.*, ParticleOrder.*, ...).
set -euo pipefail
export OMP_NUM_THREADS=1  # 24 small runs: threads would only wait for each other
exe=$1 cases=$2 out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $1"; exit 1; }
suite=(verify paper --cases "$cases" --runs runs --out verify --final-strain 5e-4
       --set sph.delta=1.5e-3 --set sph.output_interval=1e-4)
cd "$out"

"$exe" "${suite[@]}" --tier quick --plan quick.txt > plan.log
"$exe" "${suite[@]}" --plan full.txt > plan.log
sph_runs=24  # 4 Δ + 5 l + 2 more θ + kernel correction + 3 Berea + 9 Tuffeau (the shipped Bentheim once)
fem_runs=4 full_fem_runs=5  # quick: Bentheim and the 3 Berea at 1 mm; full: and Tuffeau -2.5 MPa, as shipped
runs=$((sph_runs + fem_runs))
[ "$(wc -l < quick.txt)" -eq $runs ] || fail "the quick plan has $(wc -l < quick.txt) runs, not $runs"
[ "$(grep -o -- '--out [^ ]*' quick.txt | sort -u | wc -l)" -eq $runs ] || fail "a run is planned twice"
[ "$(grep -c 'sph.C0=0.5' quick.txt)" -eq $runs ] && [ "$(grep -c 'sph.speed_scale=2000' quick.txt)" -eq $sph_runs ] ||
  fail "the quick tier's settings are missing from a line: $(head -1 quick.txt)"
[ "$(grep -c '^[^ ]* fem .*fem.element_size=1e-3' quick.txt)" -eq $fem_runs ] ||
  fail "the quick plan's FEM runs: $(grep ' fem ' quick.txt)"
! grep -q 'sph.C0=0.5' full.txt || fail "the full tier carries the quick tier's time step"
[ "$(wc -l < full.txt)" -eq $((sph_runs + full_fem_runs)) ] && [ "$(grep -c '^[^ ]* fem ' full.txt)" -eq $full_fem_runs ] &&
  ! grep -q 'fem.element_size' full.txt && grep -q '^[^ ]* fem [^ ]*/tuffeau_2p5\.toml ' full.txt || fail "the full plan's FEM runs: $(grep ' fem ' full.txt)"
"$exe" "${suite[@]}" --no-fem --plan sph.txt > plan.log
[ "$(wc -l < sph.txt)" -eq $sph_runs ] && ! grep -q '^[^ ]* fem ' sph.txt || fail "--no-fem plans $(wc -l < sph.txt) runs"
echo "ok: the plans list $runs (quick), $((sph_runs + full_fem_runs)) (full) and $sph_runs (--no-fem) runs, each once, with their tier's settings"

"$exe" "${suite[@]}" --tier quick > suite.log 2>&1 || fail "the suite: $(tail -3 suite.log)"
grep -q "solver runs: $runs, 0 found finished in the cache, $runs made in this process" suite.log ||
  fail "$(grep 'solver runs' suite.log)"
# 4 + 5 widths, 3 θ modes, 3 × 3 Berea, 7 modes + 6 Tuffeau onsets/angles, 4 material-point angles
card=verify/paper/scorecard.csv rows=38
[ "$(($(wc -l < $card) - 1))" -eq $rows ] || fail "$card has $(($(wc -l < $card) - 1)) rows, not $rows"
[ "$(grep -c ',quick; SPH speed scale 2000;' $card)" -eq $((rows - 4)) ] &&
  [ "$(grep -c ',material point (every tier),' $card)" -eq 4 ] || fail "a row does not name its tier"
[ "$(grep -c '^| ' verify/paper/scorecard.md)" -eq $((rows + 2)) ] || fail "scorecard.md is not the CSV's table"
grep -q '^Tuffeau -2.5 MPa: first band (1 % of particles crushed) at gamma_a \[%\],.*,1.09,none,,' $card ||
  fail "an onset that did not happen does not read none: $(grep 'first band' $card | head -1)"
grep -q "scorecard: $rows rows, " suite.log || fail "no scorecard line in the summary"
# FEM values: the shipped Bentheim scene's width (Δ = 0.5 mm) and mode (θ = 0.88), 3 × 3 Berea
fem_cells=$(python3 -c 'import csv, sys; print(sum(1 for r in csv.DictReader(open(sys.argv[1])) if r["FEM"]))' $card)
[ "$fem_cells" -eq 11 ] || fail "$card has $fem_cells FEM values, not 11"
berea_fem=$(python3 -c 'import csv, sys
print([r["FEM"] for r in csv.DictReader(open(sys.argv[1])) if r["quantity"] == "Berea bands at sigma_c = -250 MPa"])' $card)
[ "$berea_fem" = "['no band']" ] || fail "the Berea FEM bands at -250 MPa, 0.05 % travel: $berea_fem, not ['no band']"
necks=$(python3 -c 'import csv, sys
print([(r["SPH"], r["FEM"], r["result"]) for r in csv.DictReader(open(sys.argv[1])) if r["quantity"].startswith("Berea neck")])' $card)
[ "$necks" = "[('no band', 'no band', 'fail'), ('no band', 'no band', 'fail'), ('no band', 'no band', 'fail')]" ] ||
  fail "a neck without a band must not read intact: $necks"
echo "ok: the scorecard has its $rows rows with the tier, and $fem_cells FEM values; no band, no intact neck"

order=verify/paper/particle_order.csv
[ "$(wc -l < $order)" -eq 5 ] && grep -q '^bentheim_notched_kernel_correction,true,outside the band,' $order ||
  fail "particle order: $(cat $order)"
head -1 verify/paper/band_growth.csv | grep -q '^run_index,run,axial_strain_pct,crushed_fraction,fwhm_x-6_mm' ||
  fail "band_growth.csv: $(head -1 verify/paper/band_growth.csv)"
for png in eps_acc_p damage curve; do
  [ "$(find verify/paper/sheets -name "$png.png" | wc -l)" -eq $sph_runs ] || fail "not every SPH run has its $png sheet"
done
echo "ok: particle order, band growth and $sph_runs figure sheets written"

rc=0; "$exe" verify kernel --tier quick > refused.log 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q 'tiers are the paper suite' refused.log || fail "--tier on another suite: exit $rc, $(cat refused.log)"
rc=0; "$exe" verify kernel --no-fem > refused.log 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q 'the FEM column is the paper suite' refused.log || fail "--no-fem on another suite: exit $rc, $(cat refused.log)"
echo "ok: --tier and --no-fem on another suite are refused with exit 2"

# Last, as it rewrites verify/: --no-fem collects the cached SPH runs, makes none, and leaves every FEM cell empty
"$exe" "${suite[@]}" --tier quick --no-fem --no-figures > sph_only.log 2>&1 || fail "--no-fem: $(tail -3 sph_only.log)"
grep -q "solver runs: $sph_runs, $sph_runs found finished in the cache, 0 made in this process" sph_only.log &&
  grep -q 'FEM column: empty' sph_only.log || fail "--no-fem: $(grep 'solver runs\|FEM column' sph_only.log)"
fem_cells=$(python3 -c 'import csv, sys; print(sum(1 for r in csv.DictReader(open(sys.argv[1])) if r["FEM"]))' verify/paper/scorecard.csv)
[ "$fem_cells" -eq 0 ] || fail "--no-fem left $fem_cells FEM values"
echo "ok: --no-fem scores the $sph_runs cached SPH runs with no FEM cell"

# --collect scores what the cache holds and makes nothing: without the -6 MPa Tuffeau run its
# mode row reads "not run" and every other row is scored as before
rm -rf runs/tuffeau_6p0*
"$exe" "${suite[@]}" --tier quick --no-fem --no-figures --collect > collect.log 2>&1 || fail "--collect: $(tail -3 collect.log)"
grep -q "solver runs: $sph_runs, $((sph_runs - 1)) found finished in the cache, 1 not run (--collect)" collect.log &&
  grep -q "scorecard: $rows rows, .* 1 not run" collect.log && grep -q 'not run (--collect: .*): tuffeau_6p0' collect.log ||
  fail "--collect: $(grep 'solver runs\|scorecard\|not run' collect.log)"
not_run=$(python3 -c 'import csv, sys
print([r["quantity"] for r in csv.DictReader(open(sys.argv[1])) if r["result"] == "not run"])' verify/paper/scorecard.csv)
[ -z "$(ls -d runs/tuffeau_6p0* 2> /dev/null)" ] &&
  [ "$not_run" = "['Tuffeau mode at sigma_c = -6 MPa, when the band has crossed the specimen']" ] ||
  fail "--collect made a run or scored a missing one: $not_run"
echo "ok: --collect scores the cached runs, makes none, and marks the missing run's row not run"

# The figures are scored against the shipped scenes in order: a swapped confinement is refused
cp -r "$cases" damaged_cases
sed -i 's/^confining_MPa = \[-150.0, -200.0, -250.0\]/confining_MPa = [-150.0, -250.0, -200.0]/' damaged_cases/paper/figures.toml
rc=0; "$exe" verify paper --cases damaged_cases --runs runs --out damaged --collect > damaged.log 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q 'figures.toml: \[berea.band_angles\] confining_MPa must list the confinements' damaged.log ||
  fail "swapped Berea confinements: exit $rc, $(cat damaged.log)"
echo "ok: figures that do not match the shipped scenes are refused with exit 2"
