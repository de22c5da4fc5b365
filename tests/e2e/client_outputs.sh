#!/usr/bin/env bash
# End-to-end: the outputs open in a client other than ours. meshio (python3-meshio, through
# Debian's /usr/bin/python3) reads a short SPH run's particles.xdmf/.h5 time series and a short
# FEM run's solution.pvd and last VTU; read_outputs.py says what it checks.
set -euo pipefail
exe=$1 cases=$2 here=$(dirname "$0") out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python=/usr/bin/python3
"$python" -c "import meshio, h5py" || { echo "no python3-meshio/python3-h5py: run scripts/install-deps.sh"; exit 1; }

# A snapshot every ~31 steps (instead of every 0.1 % of γ_a), so that the series has several.
sed -e 's/^output_interval = .*/output_interval = 2.0e-6/' "$cases/bentheim_notched.toml" > "$out/sph.toml"
"$exe" run "$out/sph.toml" --out "$out/sph" --steps 100 --no-figures > "$out/sph.log"
particles=$(sed -n 's/.*, \([0-9]*\) specimen + \([0-9]*\) platen particles.*/\1 + \2/p' "$out/sph.log")
[ -n "$particles" ] || { echo "no particle count in the run's summary"; cat "$out/sph.log"; exit 1; }
"$python" "$here/read_outputs.py" sph "$out/sph" $((particles))

sed -e 's/^element_size = 0.5e-3 .*/element_size = 2.0e-3/' -e 's/^final_strain = 0.018 .*/final_strain = 0.002/' \
  "$cases/bentheim_notched.toml" > "$out/fem.toml"
"$exe" fem "$out/fem.toml" --out "$out/fem" --no-figures > "$out/fem.log" 2>&1
cells=$(sed -n 's/.*(FEM), \([0-9]*\) cells.*/\1/p' "$out/fem.log")
[ -n "$cells" ] || { echo "no cell count in the FEM run's summary"; cat "$out/fem.log"; exit 1; }
"$python" "$here/read_outputs.py" fem "$out/fem" "$cells"
