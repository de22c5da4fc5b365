#!/usr/bin/env bash
# End-to-end: `crushband point` on every shipped case writes a CSV with a header and one row per
# step whose values follow the model's closed forms (check_point.py: the elastic rows from E and
# ν, the final p, q and d from the elastic, damage and hardening laws and the yield surface);
# `crushband bifurcation` writes 361 angles; bad input exits non-zero naming the key.
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d) here=$(dirname "$0")
trap 'rm -rf "$out"' EXIT
header="step,eps_xx,eps_yy,eps_zz,eps_xy,sig_xx,sig_yy,sig_zz,sig_xy,p,q,pc,d,kappa,eps_v_p,eps_acc_p"
for f in "$cases"/*.toml; do
  name=$(basename "$f" .toml)
  "$exe" point "$f" --out "$out/$name.csv" --bifurcation
  [ "$(head -1 "$out/$name.csv")" = "$header,min_det_ratio,beta_min_deg" ] || { echo "$name: bad header"; exit 1; }
  rows=$(($(wc -l < "$out/$name.csv") - 1))
  steps=$(awk -F= '/^steps/ {split($2, v, "#"); gsub(/ /, "", v[1]); print v[1]}' "$f")
  [ -z "$steps" ] && steps=$(($(wc -l < "$cases/$(awk -F'"' '/^file/ {print $2}' "$f")") - 1))
  [ "$rows" -eq $((steps + 1)) ] || { echo "$name: $rows rows for $steps steps"; exit 1; }
  if grep -qiE "nan|inf" "$out/$name.csv"; then echo "$name: non-finite values"; exit 1; fi
  echo "ok: $name ($rows rows)"
  python3 "$here/check_point.py" "$f" "$out/$name.csv" || { echo "$name: values off the closed forms"; exit 1; }
done
"$exe" bifurcation "$cases/tuffeau_plane_strain.toml" --out "$out/bif.csv"
[ "$(wc -l < "$out/bif.csv")" -eq 362 ] || { echo "bifurcation: wrong row count"; exit 1; }

printf '[material]\npreset = "bentheim"\nnu = 0.7\n[path]\ntype = "isotropic"\nstrain = -0.01\nsteps = 2\n' > "$out/bad.toml"
set +e
msg=$("$exe" point "$out/bad.toml" --out "$out/bad.csv" 2>&1)
rc=$?
set -e
[ "$rc" -ne 0 ] || { echo "bad input accepted"; exit 1; }
echo "$msg" | grep -q "bad.toml: key 'material.nu' = 0.7: must be in (-1, 0.5)" || { echo "unclear error: $msg"; exit 1; }
echo "ok: bad input rejected ($msg)"
