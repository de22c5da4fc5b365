#!/usr/bin/env bash
# Long (label "long", needs ParaView: scripts/install-client-deps.sh): ParaView's default reader
# opens the pvtu series of `mpirun -np 2 crushband fem` as it opens the VTU series of one process
# (paraview_fem_series.py says what it compares). The run: the coarse notched specimen through
# first damage (the scene of e2e.fem_processes). Skips (exit 77) without pvbatch, xvfb-run or mpirun.
set -euo pipefail
exe=$1 cases=$2 here=$(dirname "$0") out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for tool in pvbatch xvfb-run mpirun; do
  command -v "$tool" > /dev/null || { echo "SKIP: no $tool; scripts/install-client-deps.sh installs ParaView"; exit 77; }
done
scene=("$cases/bentheim_notched.toml" --set fem.element_size=2.0e-3 --set loading.final_strain=0.0085)
"$exe" fem "${scene[@]}" --out "$out/one" --no-figures > /dev/null
mpirun --allow-run-as-root --oversubscribe -np 2 "$exe" fem "${scene[@]}" --out "$out/two" --no-figures > /dev/null
ls "$out/two"/solution_*.pvtu > /dev/null || { echo "2 processes wrote no pvtu"; exit 1; }
# pvbatch prints VTK's warnings on stderr; its exit status and the script's checks decide.
xvfb-run -a pvbatch "$here/paraview_fem_series.py" "$out/one/solution.pvd" "$out/two/solution.pvd"
