# Reads a run's outputs with meshio, as a user's script would, and checks what they hold.
#   read_outputs.py sph RUN_DIR PARTICLES   particles.xdmf/.h5 against curve.csv and scene.toml
#   read_outputs.py fem RUN_DIR CELLS       solution.pvd and its last VTU against curve.csv
# Run with Debian's /usr/bin/python3 (python3-meshio, python3-h5py).
import csv
import math
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import meshio
import numpy as np

SPH_FIELDS = {"velocity": 3, "stress": 9, "strain": 9, "damage": 1, "kappa": 1, "pc": 1, "eps_acc_p": 1,
              "density": 1, "nonlocal_eq_strain": 1, "kind": 1}
FEM_FIELDS = {"u": 3, "nonlocal_eq_strain": 1, "damage": 1, "kappa": 1, "pc": 1, "eps_acc_p": 1,
              "stress_xx": 1, "stress_yy": 1, "stress_zz": 1, "stress_xy": 1}


def fail(message):
    sys.exit(f"read_outputs: {message}")


def curve(run):
    with open(run / "curve.csv") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def check_fields(data, expected, n, what):
    for name, components in expected.items():
        if name not in data:
            fail(f"{what}: no field {name} (has {sorted(data)})")
        shape = data[name].shape
        if shape[0] != n or math.prod(shape[1:]) != components:
            fail(f"{what}: {name} has shape {shape}, expected {n} x {components}")
        if not np.all(np.isfinite(data[name])):
            fail(f"{what}: {name} is not finite")


def check_sph_times(run, reader, rows):
    """Every snapshot's XDMF time is the curve's γ_a at its step, its physical time the curve's time."""
    by_step = {int(r["step"]): r for r in rows}
    with h5py.File(run / "particles.h5") as h5:
        for k, grid in enumerate(reader.collection):
            step = int(grid.get("Name").removeprefix("step_"))
            gamma, _, _ = reader.read_data(k)
            seconds = float(grid.find("Information[@Name='time [s]']").get("Value"))
            group = h5[f"snapshots/step_{step:09d}"].attrs
            if step not in by_step:
                fail(f"snapshot step {step} has no curve row")
            if gamma != by_step[step]["axial_strain"] or float(group["axial_strain"]) != gamma:
                fail(f"step {step}: XDMF time {gamma!r}, curve γ_a {by_step[step]['axial_strain']!r}")
            if seconds != by_step[step]["time"] or float(group["time"]) != seconds:
                fail(f"step {step}: physical time {seconds!r}, curve time {by_step[step]['time']!r}")
    print(f"ok: {len(reader.collection)} snapshot times are the curve's γ_a (and its time [s]) at their steps")


def check_sph(run, particles):
    rows = curve(run)
    scene = tomllib.loads((run / "scene.toml").read_text())
    with meshio.xdmf.TimeSeriesReader(run / "particles.xdmf") as reader:
        reader.mesh_grid = reader.collection[-1]  # particles move: the geometry of the last step
        points, cells = reader.read_points_cells()
        gamma, data, _ = reader.read_data(reader.num_steps - 1)
        check_sph_times(run, reader, rows)
    step = int(reader.collection[-1].get("Name").removeprefix("step_"))
    with h5py.File(run / "particles.h5") as h5:
        rows_h5 = h5[f"snapshots/step_{step:09d}/position"].shape[0]
    if not (len(points) == rows_h5 == particles):
        fail(f"{len(points)} points in the XDMF, {rows_h5} rows in the HDF5, {particles} particles in the run")
    if len(cells) != 1 or cells[0].type != "vertex" or not np.array_equal(cells[0].data.ravel(), np.arange(particles)):
        fail(f"the topology is not one vertex per particle: {cells}")
    check_fields(data, SPH_FIELDS, particles, "SPH")
    check_sph_state(points, data, scene)
    print(f"ok: SPH step {step} (γ_a = {gamma:.6g}) read by meshio: {particles} particles, {len(data)} fields")


def check_sph_state(points, data, scene):
    """Positions in the specimen box plus the platen layers; tensors row-major and plane strain."""
    sph, g = scene["sph"], scene["geometry"]
    delta = sph["delta"]
    layers = sph.get("boundary_layers", math.ceil(2.0 * sph.get("kh", 1.5) - 1e-12))
    x, y = points[:, 0], points[:, 1]
    # The lattice spans round(W/Δ)·Δ, within Δ/2 of W; the platen layers lie within layers·Δ of the faces.
    half = 0.5 * g["width"] + delta
    if not (np.all(np.isfinite(points)) and np.all(np.abs(x) <= half)
            and np.all(y >= -layers * delta) and np.all(y <= g["height"] + (layers + 0.5) * delta)):
        fail(f"positions outside the specimen and platens: x in [{x.min()}, {x.max()}], y in [{y.min()}, {y.max()}]")
    stress = data["stress"].reshape(-1, 3, 3)
    if not np.allclose(stress, stress.transpose(0, 2, 1), rtol=0, atol=1e-9 * np.abs(stress).max()):
        fail("stress is not symmetric: not 9 row-major components")
    if np.abs(stress[:, [0, 1, 2, 2], [2, 2, 0, 1]]).max() != 0.0:
        fail("out-of-plane shear stress in plane strain: components out of order")
    domain = data["kind"] == 0
    if not stress[domain, 1, 1].mean() < stress[domain, 0, 0].mean():
        fail("σ_yy is not more compressive than σ_xx under the platen: components out of order")
    if not (np.all(data["damage"] >= 0.0) and np.all(data["damage"] <= 1.0)):
        fail("damage outside [0, 1]")


def check_fem(run, cells):
    rows = curve(run)
    scene = tomllib.loads((run / "scene.toml").read_text())
    g, load = scene["geometry"], scene["loading"]
    series = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(run / "solution.pvd").iter("DataSet")]
    strains = np.array([r["axial_strain"] for r in rows])
    # Both printed to 17 digits; the pvd's is the load path's Σ Δγ_a, the curve's −u_y/H: equal
    # but for the rounding of u_y = −γ_a·H.
    for gamma, file in series:
        if np.abs(strains - gamma).min() > 1e-12 * abs(gamma):
            fail(f"pvd time {gamma!r} of {file} is no γ_a of the curve")
    gamma, file = series[-1]
    mesh = meshio.read(run / file)
    quads = sum(len(b.data) for b in mesh.cells if b.type == "quad")
    if quads != 4 * cells or len(mesh.cells) != 1:  # degree 2: each cell a 2 x 2 patch
        fail(f"{file}: {mesh.cells}, expected {4 * cells} quads")
    x, y = mesh.points[:, 0], mesh.points[:, 1]  # the reference configuration
    if not (np.all(np.abs(x) <= 0.5 * g["width"] * (1 + 1e-6)) and np.all(y >= -1e-9) and np.all(y <= g["height"] * (1 + 1e-6))):
        fail(f"{file}: points outside the specimen")
    check_fields(mesh.point_data, FEM_FIELDS, len(mesh.points), file)
    # Displacement control throughout this short run: every step's dt = Δγ·H/v, so t = γ_a·H/v.
    time = float(mesh.field_data["TIME"][0])
    expected = gamma * g["height"] / load["platen_speed"]
    if abs(time - expected) > 1e-6 * expected:  # TIME is Float32
        fail(f"{file}: TIME {time} s, expected γ_a·H/v = {expected} s")
    print(f"ok: FEM {file} (γ_a = {gamma:.6g}, t = {time:.6g} s) read by meshio: {len(mesh.points)} points, "
          f"{quads} quads, {len(mesh.point_data)} fields")


if __name__ == "__main__":
    kind, run, count = sys.argv[1], Path(sys.argv[2]), int(sys.argv[3])
    check_sph(run, count) if kind == "sph" else check_fem(run, count)
