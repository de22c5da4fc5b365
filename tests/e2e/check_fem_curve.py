# Checks the first rows of a FEM curve of the notched biaxial scene against plane-strain
# elasticity, with E and ν written out here (docs/model.md §8), not the library's presets:
#   check_fem_curve.py SCENE.toml RUN_DIR        (RUN_DIR/curve.csv, RUN_DIR/final_cells.csv)
# Before yielding (γ_a ≤ 1e-3 here; the rock yields near q_d ≈ 250 MPa) the step from the
# pre-stressed state σ_c·1 is linear elastic with zero traction increments on the lateral and
# notch faces and the platens bonded. Its apparent modulus q_d/γ_a is bounded on both sides:
#  - above by the constrained modulus E(1 − ν)/((1 + ν)(1 − 2ν)): the field u = (0, −γ_a y)
#    (no lateral motion) is admissible, lies in the FE space, and stores ½ M_c γ_a² per volume;
#  - below by E/(1 − ν²)·w/W, w the narrowest width of the mesh (between the notches): the
#    uniaxial stress σ_yy in the column |x| < w/2 with σ_xx = 0 is statically admissible, so the
#    complementary energy bounds the exact response from below, and the FE one is stiffer still.
# So also: F = σ_c W at γ_a = 0 and one modulus for all those rows (linear: to 1e-6, the Newton
# tolerance's order).
import csv
import math
import sys
import tomllib
from collections import defaultdict
from pathlib import Path

ELASTIC = {"bentheim": (19.2e9, 0.27), "berea": (9.24e9, 0.25), "tuffeau": (1.0e9, 0.14)}


def fail(message):
    sys.exit(f"check_fem_curve: {message}")


def table(file):
    with open(file) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


scene = tomllib.loads(Path(sys.argv[1]).read_text())
run = Path(sys.argv[2])
E, nu = ELASTIC[scene["material"]["preset"]]
sc, W = scene["loading"]["confining"], scene["geometry"]["width"]
row_width = defaultdict(float)
for c in table(run / "final_cells.csv"):
    row_width[round(c["y"], 12)] += c["width"]
w = min(row_width.values())
lower, upper = E / (1 - nu**2) * w / W, E * (1 - nu) / ((1 + nu) * (1 - 2 * nu))
curve = table(run / "curve.csv")
if not abs(curve[0]["axial_force"] - sc * W) <= 1e-9 * abs(sc * W):
    fail(f"F = {curve[0]['axial_force']} at gamma_a = 0, expected sigma_c W = {sc * W}")
elastic = [r for r in curve[1:] if r["axial_strain"] <= 1e-3 * (1 + 1e-9)]
if len(elastic) < 2:
    fail(f"{len(elastic)} rows with gamma_a <= 1e-3")
first = elastic[0]["differential_stress"] / elastic[0]["axial_strain"]
if not lower <= first <= upper:
    fail(f"apparent modulus {first:.5g} Pa outside [{lower:.5g}, {upper:.5g}] (E/(1-nu^2) w/W, M_c)")
for r in elastic:
    modulus = r["differential_stress"] / r["axial_strain"]
    if not abs(modulus / first - 1) <= 1e-6:
        fail(f"modulus {modulus:.8g} at gamma_a = {r['axial_strain']:.4g}, {first:.8g} at the first step")
print(f"ok: apparent modulus {first / 1e9:.4f} GPa in [{lower / 1e9:.4f}, {upper / 1e9:.4f}] over {len(elastic)} rows")
