#!/usr/bin/env bash
# Long (label "long"): `crushband fem` on every shipped scene with an [fem] section, at its shipped
# mesh and settings, to its final strain. Prints one row per scene from its summary.json (status,
# γ_a reached, dofs, steps, wall time, peak q_d and its strain, max E_kin/W_ext) and fails if any
# run did not finish. Hours on two cores: outside the default test set.
set -euo pipefail
exe=$1 cases=$2 out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
failed=0
for scene in "$cases"/*.toml; do
  grep -q '^\[fem\]' "$scene" || continue
  name=$(basename "$scene" .toml)
  "$exe" fem "$scene" --out "$out/$name" --no-figures > "$out/$name.log" 2>&1 || failed=1
done
python3 - "$out" <<'PY'
import json, pathlib, sys
print("| scene | status | gamma_a reached | dofs | steps | wall [s] | peak q_d [MPa] | at gamma_a | max Ekin/Wext | max Ekin/(Wext+Wcp) |")
print("|---|---|---|---|---|---|---|---|---|---|")
for summary in sorted(pathlib.Path(sys.argv[1]).glob("*/summary.json")):
    s = json.loads(summary.read_text())
    print(f"| {s['scene_name']} | {s['status']} {s['reason']} | {100 * s['final_strain']:.3f} % | {s['size']} | "
          f"{s['steps']} | {s['wall_seconds']:.0f} | {s['peak_differential_stress_Pa'] / 1e6:.3f} | "
          f"{100 * s['strain_at_peak']:.3f} % | {s['max_ekin_over_wext']:.3g} | {s['max_ekin_over_work']:.3g} |")
PY
exit $failed
