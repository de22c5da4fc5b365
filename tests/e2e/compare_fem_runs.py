# Two FEM runs of one scene against each other, as made on different numbers of processes:
#   compare_fem_runs.py RUN_A RUN_B
# They must take the same load steps (γ_a in every row of curve.csv, to 1e-9) and agree on every
# measured column, on the last snapshot's fields (read with meshio) and on final_cells.csv (the
# same cells in the same order), to 1e-6 of the column's (or field's) largest magnitude.
# A snapshot of N processes is a pvtu whose pieces (one per process) meshio reads one by one:
# every cell in exactly one piece, so the pieces' points joined are a one-process VTU's in another
# order, and both are compared sorted by position. The runs differ only in the order of their sums
# over the processes, about 1e-13 relative; Newton stops at residuals of 1e-8 of its reference,
# so 1e-6 is far above rounding and far below any missing term. Run with Debian's /usr/bin/python3.
import csv
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

TOLERANCE = 1e-6
FIELDS = ["u", "nonlocal_eq_strain", "damage", "eps_acc_p", "stress_yy"]
CELL_PLACE = ["x", "y", "width", "height"]
CELL_FIELDS = ["eps_acc_p", "damage", "pc", "kappa"]
COLUMNS = ["axial_force", "bottom_force", "face_force", "von_mises_q", "max_damage", "kinetic_energy",
           "external_work", "confinement_work"]


def fail(message):
    sys.exit(f"compare_fem_runs: {message}")


def curve_like(file):
    with open(file) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def curve(run):
    return curve_like(run / "curve.csv")


def last_snapshot(run):
    """The last snapshot's points and point fields, sorted by position, and how many pieces."""
    file = run / list(ET.parse(run / "solution.pvd").getroot().iter("DataSet"))[-1].get("file")
    pieces = [file] if file.suffix == ".vtu" else [run / p.get("Source") for p in ET.parse(file).iter("Piece")]
    meshes = [meshio.read(p) for p in pieces]
    points = np.concatenate([m.points for m in meshes])
    fields = {f: np.concatenate([m.point_data[f] for m in meshes]) for f in FIELDS}
    # A point shared by cells is written once per cell, with the same values; positions rounded
    # far below the element size (2 mm) so that one point's copies sort together.
    key = np.round(points / np.max(np.abs(points)), 9)
    order = np.lexsort((key[:, 1], key[:, 0]))
    return points[order], {f: v[order] for f, v in fields.items()}, len(pieces)


def relative_difference(a, b):
    scale = max(np.max(np.abs(a)), 1e-300)
    return float(np.max(np.abs(a - b))) / scale


a_dir, b_dir = Path(sys.argv[1]), Path(sys.argv[2])
a, b = curve(a_dir), curve(b_dir)
if len(a) != len(b):
    fail(f"{len(a)} rows against {len(b)}")
# Under displacement control the steps' strains are the same numbers; under a path control they
# are solved for, to round-off that the dissipation control amplifies (1.2e-11 measured through
# the snap). A cut step moves them by a step, 1e-3 of the strain or more.
if relative_difference(np.array([r["axial_strain"] for r in a]), np.array([r["axial_strain"] for r in b])) > 1e-9:
    fail("the load steps differ")
if a[-1]["max_damage"] <= 0.0:
    fail("the runs never damage: the comparison would not reach the nonlocal terms")
for column in COLUMNS:
    d = relative_difference(np.array([r[column] for r in a]), np.array([r[column] for r in b]))
    if d > TOLERANCE:
        fail(f"{column} differs by {d:.3g} of its largest value")
(pa, fa, na), (pb, fb, nb) = last_snapshot(a_dir), last_snapshot(b_dir)
if pa.shape != pb.shape or relative_difference(pa, pb) > 1e-12:
    fail(f"the last snapshots have different points ({len(pa)} in {na} pieces, {len(pb)} in {nb})")
for field in FIELDS:
    d = relative_difference(fa[field], fb[field])
    if d > TOLERANCE:
        fail(f"the last snapshot's {field} differs by {d:.3g} of its largest value")
# final_cells.csv: every cell in one order (deal.II's CellId, whatever the partition), the same
# centres and extents, the fields to the bound.
cells_a, cells_b = curve_like(a_dir / "final_cells.csv"), curve_like(b_dir / "final_cells.csv")
if len(cells_a) != len(cells_b) or any(x[k] != y[k] for x, y in zip(cells_a, cells_b) for k in CELL_PLACE):
    fail(f"final_cells.csv lists other cells or another order ({len(cells_a)} and {len(cells_b)} rows)")
for column in CELL_FIELDS:
    d = relative_difference(np.array([r[column] for r in cells_a]), np.array([r[column] for r in cells_b]))
    if d > TOLERANCE:
        fail(f"final_cells.csv's {column} differs by {d:.3g} of its largest value")
worst = max(relative_difference(np.array([r[c] for r in a]), np.array([r[c] for r in b])) for c in COLUMNS)
print(f"compare_fem_runs: {len(a)} rows, the same steps; largest difference {worst:.2g} (bound {TOLERANCE:g}); "
      f"the last snapshots' fields agree ({na} and {nb} pieces), and the end cells; max damage {a[-1]['max_damage']:.3g}")
