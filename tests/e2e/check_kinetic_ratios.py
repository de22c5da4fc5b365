# Checks the kinetic ratios of a curve.csv (SPH or FEM) against its energy columns:
#   check_kinetic_ratios.py CURVE.csv [--confinement-drives]
# ekin_over_wext = E_kin/W_ext and ekin_over_work = E_kin/(W_ext + W_cp), each 0 where its work is
# ≤ 0, to rounding (1e-12 relative; the CSV keeps 17 digits). With --confinement-drives the run
# is one where crushing compacts the rock under its confinement (Tuffeau on the cap): W_cp > 0 at
# the end, and E_kin exceeds W_ext at some row while staying below W_ext + W_cp at every row.
import csv
import sys


def fail(message):
    sys.exit(f"check_kinetic_ratios: {sys.argv[1]}: {message}")


def ratio(kinetic, work):
    return kinetic / work if work > 0.0 else 0.0


with open(sys.argv[1]) as f:
    rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
for r in rows:
    for column, work in (("ekin_over_wext", r["external_work"]),
                         ("ekin_over_work", r["external_work"] + r["confinement_work"])):
        expected = ratio(r["kinetic_energy"], work)
        if abs(r[column] - expected) > 1e-12 * max(abs(expected), 1e-300):
            fail(f"{column} = {r[column]!r} at step {r['step']:.0f}, E_kin/W = {expected!r}")
over_wext = max(r["ekin_over_wext"] for r in rows)
over_work = max(r["ekin_over_work"] for r in rows)
if "--confinement-drives" in sys.argv:
    if not rows[-1]["confinement_work"] > 0.0:
        fail(f"W_cp = {rows[-1]['confinement_work']} at the end, expected > 0 (compaction)")
    if not over_wext > 1.0 > over_work:
        fail(f"largest E_kin/W_ext {over_wext:.3g}, E_kin/(W_ext + W_cp) {over_work:.3g}: expected > 1 > ")
print(f"ok: {len(rows)} rows, largest E_kin/W_ext {over_wext:.3g}, E_kin/(W_ext + W_cp) {over_work:.3g}")
