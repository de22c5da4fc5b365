# pvbatch script: ParaView's default reader (OpenDataFile, as a double-click in the GUI) opens the
# solution.pvd of a one-process FEM run (a VTU per snapshot) and of the same run on N processes
# (a pvtu per snapshot, a piece per process). Both must give the same times and, at the last,
# the same cells and points (every cell once, each with its own points) and each field's range to
# 1e-6 of its largest magnitude: the runs differ by round-off (1e-13), written as Float32 (6e-8).
# Usage: pvbatch paraview_fem_series.py ONE/solution.pvd N/solution.pvd
import os
import sys

from paraview.simple import OpenDataFile, servermanager

FIELDS = ["u", "nonlocal_eq_strain", "damage", "eps_acc_p", "stress_yy"]


def last_snapshot(pvd):
    reader = OpenDataFile(os.path.abspath(pvd))
    times = list(reader.TimestepValues)
    reader.UpdatePipeline(times[-1])
    grid = servermanager.Fetch(reader)
    ranges = {f: grid.GetPointData().GetArray(f).GetRange(-1) for f in FIELDS}  # -1: the magnitude
    return reader.GetXMLName(), times, grid.GetNumberOfCells(), grid.GetNumberOfPoints(), ranges


one, many = last_snapshot(sys.argv[1]), last_snapshot(sys.argv[2])
print(f"one process: {one[0]}, {len(one[1])} times, {one[2]} cells, {one[3]} points; "
      f"N processes: {many[0]}, {len(many[1])} times, {many[2]} cells, {many[3]} points")
if one[1] != many[1]:
    sys.exit(f"the series' times differ: {one[1]} and {many[1]}")
if one[2:4] != many[2:4] or one[2] == 0:
    sys.exit(f"the last snapshots differ in cells or points: {one[2:4]} and {many[2:4]}")
for field in FIELDS:
    (a_min, a_max), (b_min, b_max) = one[4][field], many[4][field]
    scale = max(abs(a_min), abs(a_max), 1e-300)
    if abs(a_min - b_min) > 1e-6 * scale or abs(a_max - b_max) > 1e-6 * scale:
        sys.exit(f"{field}: range [{a_min}, {a_max}] on one process, [{b_min}, {b_max}] on N")
print(f"ok: ParaView reads the pvtu series as the VTU one; damage up to {one[4]['damage'][1]:.3g}")
