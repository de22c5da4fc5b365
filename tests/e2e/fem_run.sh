#!/usr/bin/env bash
# End-to-end: `crushband fem` on a coarse, short version of the default scene writes the curve,
# the VTU series with its pvd index, the cell table and the figures (PNG + PDF, redrawn by their
# scripts from another folder); the curve's elastic rows have a modulus within the plane-strain
# bounds of the notched specimen (check_fem_curve.py); the kinetic ratios of a crushing run are
# those of its energies (check_kinetic_ratios.py); bad [fem] values exit 2.
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d) here=$(dirname "$0")
trap 'rm -rf "$out"' EXIT
# Quasi-static, since the curve's check is static elasticity (in dynamics the reaction has inertia).
sed -e 's/^element_size = 0.5e-3 .*/element_size = 2.0e-3/' -e 's/^final_strain = 0.018 .*/final_strain = 0.002/' \
  -e 's/^dynamics = "implicit" .*/dynamics = "quasi_static"/' "$cases/bentheim_notched.toml" > "$out/coarse.toml"
(cd "$out" && "$exe" fem coarse.toml --out fem > fem.log 2>&1)
for f in curve.csv solution.pvd solution_0.vtu final_cells.csv force_strain.png final_state.png \
  force_strain.pdf final_state.pdf; do
  [ -s "$out/fem/$f" ] || { echo "no $f"; cat "$out/fem.log"; exit 1; }
done
for fig in force_strain final_state; do
  rm "$out/fem/$fig.png" "$out/fem/$fig.pdf"
  (cd /tmp && gnuplot "$out/fem/$fig.gp") || { echo "$fig.gp fails when run from /tmp"; exit 1; }
  for ext in png pdf; do [ -s "$out/fem/$fig.$ext" ] || { echo "$fig.gp run from /tmp wrote no $fig.$ext"; exit 1; }; done
done
rows=$(($(wc -l < "$out/fem/curve.csv") - 1))
[ "$rows" -ge 2 ] || { echo "curve has $rows rows"; exit 1; }
python3 "$here/check_fem_curve.py" "$out/coarse.toml" "$out/fem"
grep -q 'Name="eps_acc_p"' "$out/fem/solution_0.vtu" || { echo "no eps_acc_p in the VTU"; exit 1; }
echo "ok: fem run ($(grep finished "$out/fem.log"))"
# Tuffeau on the cap (−4 MPa), 7 mm, through its crushing snap: the confinement's work on the
# compaction drives the collapse, so E_kin passes W_ext but not W_ext + W_cp.
"$exe" fem "$cases/tuffeau_4p0.toml" --out "$out/cap" --no-figures --set fem.element_size=7e-3 \
  --set loading.final_strain=0.008 > "$out/cap.log" 2>&1 || { cat "$out/cap.log"; exit 1; }
python3 "$here/check_kinetic_ratios.py" "$out/cap/curve.csv" --confinement-drives
sed -e 's/^degree_displacement = 2/degree_displacement = 7/' "$cases/bentheim_notched.toml" > "$out/bad_fem.toml"
set +e
msg=$("$exe" fem "$out/bad_fem.toml" --out "$out/bad" 2>&1)
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "bad [fem] exited $rc: $msg"; exit 1; }
echo "$msg" | grep -qF "bad_fem.toml: key 'fem.degree_displacement' = 7" || { echo "unclear error: $msg"; exit 1; }
echo "ok: rejected ($msg)"
