#!/usr/bin/env bash
# End-to-end: [sph] output_crushed_interval. A coarse Tuffeau specimen (Δ = 4 mm) crushes by
# about a quarter within 0.01 % of γ_a; snapshots every 0.04 % miss that. With the key at 0.02 a
# snapshot is written as soon as the crushed fraction (d ≥ 0.5 in the specimen) has grown by 0.02
# since the last, so, read back with h5py as a user would, no two snapshots are more than 0.02
# plus one step's growth apart, every snapshot is in the XDMF, and the regular ones are still there.
set -euo pipefail
export OMP_NUM_THREADS=1
exe=$1 cases=$2 out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run=("$exe" run "$cases/tuffeau_2p5.toml" --no-figures --set sph.delta=4e-3 --set loading.final_strain=0.008)
"${run[@]}" --out "$out/regular" --set sph.output_interval=4e-4 --set sph.output_crushed_interval=0 > /dev/null
"${run[@]}" --out "$out/crushing" --set sph.output_interval=4e-4 --set sph.output_crushed_interval=0.02 > /dev/null
/usr/bin/python3 - "$out/regular" "$out/crushing" <<'PY'
import re, sys
import h5py
import numpy as np

def crushed_by_step(run):
    with h5py.File(f"{run}/particles.h5", "r") as h5:
        snaps = h5["snapshots"]
        rows = []
        for name in snaps:
            kind, damage = snaps[name]["kind"][()], snaps[name]["damage"][()]
            rows.append((int(name.split("_")[1]), float(np.mean(damage[kind == 0] >= 0.5))))
    return sorted(rows)

regular, crushing = crushed_by_step(sys.argv[1]), crushed_by_step(sys.argv[2])
jump = max(b[1] - a[1] for a, b in zip(regular, regular[1:]))
# The scene must crush fast, or the test shows nothing: one regular gap holds 10 % of the specimen.
if jump < 0.10 or regular[-1][1] < 0.15:
    sys.exit(f"the test scene no longer crushes fast (largest regular gap {jump:.3f}, end {regular[-1][1]:.3f})")
gaps = [b[1] - a[1] for a, b in zip(crushing, crushing[1:])]
# The rule fires on the first step past +0.02; one step here crushes at most a few of the 612
# specimen particles (0.16 % each), well under 0.02: so every gap stays below 2 x 0.02.
if max(gaps) >= 0.04:
    sys.exit(f"snapshots {max(gaps):.3f} of the specimen apart with output_crushed_interval = 0.02")
if not {s for s, _ in regular} <= {s for s, _ in crushing}:
    sys.exit("a snapshot of the output interval is missing with output_crushed_interval")
extra = len(crushing) - len(regular)
if extra < int(crushing[-1][1] / 0.04):
    sys.exit(f"only {extra} extra snapshots for {crushing[-1][1]:.3f} of the specimen crushed")
xdmf = open(f"{sys.argv[2]}/particles.xdmf").read()
listed = {int(s) for s in re.findall(r"step_(\d+)/damage", xdmf)}
if listed != {s for s, _ in crushing}:
    sys.exit(f"the XDMF lists {len(listed)} snapshots, the HDF5 holds {len(crushing)}")
print(f"ok: {len(regular)} snapshots by γ_a; with output_crushed_interval = 0.02, {extra} more, "
      f"largest crushed-fraction gap {max(gaps):.3f} (regular {jump:.3f}), all in the XDMF")
PY
