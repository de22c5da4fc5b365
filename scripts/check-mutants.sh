#!/usr/bin/env bash
# Puts each bug of the list below into a scratch copy of HEAD, one at a time, rebuilds, runs the
# GoogleTest suites and prints the tests that fail. A bug that no test catches ("SURVIVED") makes
# the script exit 1. About 3 minutes a bug on 2 cores (ccache helps). README: "Contributing".
#   bash scripts/check-mutants.sh [BUILD_PRESET]
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
preset=${1:-release}
scratch=$(mktemp -d)
trap 'git -C "$repo" worktree remove --force "$scratch/tree" >/dev/null 2>&1 || true; rm -rf "$scratch"' EXIT
git -C "$repo" worktree add -q --detach "$scratch/tree" HEAD
cd "$scratch/tree"
export OMP_NUM_THREADS=1
cmake --preset "$preset" > "$scratch/configure.log"
build=build/$preset  # the presets' binaryDir

# name | file | line as it is | line with the bug
mutants=(
  "continuity sign|sph/src/solver.cpp|      drho += p_.mass[j] * vij.dot(g);|      drho -= p_.mass[j] * vij.dot(g);"
  "no objective rotation|sph/src/solver.cpp|for (Tensor2* t : {&s.strain, &s.elastic_strain, &s.plastic_strain, &s.stress}) rotate(*t, rotation);|(void)rotation;"
  "stress not rotated|sph/src/solver.cpp|for (Tensor2* t : {&s.strain, &s.elastic_strain, &s.plastic_strain, &s.stress}) rotate(*t, rotation);|for (Tensor2* t : {&s.strain, &s.elastic_strain, &s.plastic_strain}) rotate(*t, rotation);"
  "plastic driver fed the total strain|shared_material/src/damage_driver.cpp|if (o.driver == DamageDriver::plastic) return state_n.plastic_strain;|if (o.driver == DamageDriver::plastic) return strain_new;"
  "no confinement shift in the momentum|sph/src/solver.cpp|(in_plane(p_.stress[k]) - sigma_c * Eigen::Matrix2d::Identity())|(in_plane(p_.stress[k]))"
  "no kernel correction of L|sph/src/solver.cpp|correct ? Eigen::Matrix2d(L * moment.inverse()) : L;|L;"
  "no gate in the gated driver|shared_material/src/material_point.cpp|if (grows && o.driver == DamageDriver::gated) {|if (false) {"
)

survived=0
for m in "${mutants[@]}"; do
  IFS='|' read -r name file from to <<< "$m"
  python3 - "$file" "$from" "$to" <<'PY'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if old not in text:
    sys.exit(f"{path}: the line to break is no longer there: {old}")
open(path, "w").write(text.replace(old, new, 1))
PY
  if ! cmake --build "$build" -j2 > "$scratch/build.log" 2>&1; then
    echo "$name: does not build"; tail -5 "$scratch/build.log"; git checkout -q -- .; continue
  fi
  failed=$(for t in shared_material_tests sph_tests verification_tests fem_tests; do
             "$build/tests/$t" --gtest_brief=1 2>&1 | sed -n 's/^\[  FAILED  \] \([A-Za-z0-9_]*\.[A-Za-z0-9_/]*\).*/\1/p'
           done | sort -u | tr '\n' ' ')
  if [ -z "$failed" ]; then echo "$name: SURVIVED"; survived=1; else echo "$name: caught by $failed"; fi
  git checkout -q -- .
done
exit $survived
