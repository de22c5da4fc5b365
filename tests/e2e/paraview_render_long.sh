#!/usr/bin/env bash
# Long (label "long", needs ParaView: scripts/install-client-deps.sh): ParaView's default reader
# for particles.xdmf (what OpenDataFile picks, as a double-click in the GUI does) draws the
# damage map of the last snapshot. The run: the default scene with damage driven by the total
# strain and a tiny threshold, so that 230 steps give a damage front instead of hours of loading.
# Skips (exit 77) without pvbatch or xvfb-run. The image stays in the test's working directory.
set -euo pipefail
exe=$1 cases=$2 here=$(dirname "$0") out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for tool in pvbatch xvfb-run; do
  command -v "$tool" > /dev/null || { echo "SKIP: no $tool; scripts/install-client-deps.sh installs ParaView"; exit 77; }
done
sed -e 's/^driver = "plastic"/driver = "total"/' -e 's/^preset = "bentheim"/&\nkappa0 = 4.0e-9/' \
  "$cases/bentheim_notched.toml" > "$out/damage.toml"
"$exe" run "$out/damage.toml" --out "$out/run" --steps 230 --no-figures > /dev/null
# pvbatch prints VTK's warnings on stderr; its exit status and our checks decide.
xvfb-run -a pvbatch "$here/paraview_damage_map.py" "$out/run/particles.xdmf" "$PWD/paraview_damage_map.png"
# The specimen fills about 23 % of the 600 x 1000 image; a damage front gives hundreds of shades.
/usr/bin/python3 "$here/image_not_blank.py" "$PWD/paraview_damage_map.png" 0.10 16
