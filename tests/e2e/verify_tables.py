# Checks the values of the tables `crushband verify kernel` and `crushband verify laplacian` write
# (standard library only):  verify_tables.py OUT   (OUT/kernel/*.csv, OUT/laplacian/laplacian.csv)
#  - continuous moments: A0 = 1, the odd moments 0, A2/h² and A4/h⁴ the exact fractions, to 1e-12
#    (the adaptive quadrature's own error estimate is below 1e-12);
#  - lattice sums at k_h = 1.5: Σ W V − 1 and the Morris checkerboard eigenvalue against a sum
#    over the lattice computed here, to 1e-12 (a few hundred terms of size ≤ 1);
#  - Morris Laplacian: the continuum floor at k_h = 6.4 falls as h² (order 2 ± 0.15), the 20 %
#    disordered set and the free surface grow as 1/Δ (order −1 ± 0.1 at the finest pair), and
#    each written order is the log-ratio of its row and the one before (5e-3: 6 and 3 digits).
import csv
import itertools
import math
import sys
from pathlib import Path


def fail(message):
    sys.exit(f"verify_tables: {message}")


def rows(file):
    with open(file) as f:
        return list(csv.DictReader(f))


def near(what, value, expected, tolerance):
    if not abs(value - expected) <= tolerance:
        fail(f"{what} = {value!r}, expected {expected!r} within {tolerance}")


def wendland(dim, r, h):
    """W and (dW/dr)/r of the Wendland C2 kernel (docs/model.md §3)."""
    R = r / h
    if R >= 2.0:
        return 0.0, 0.0
    phi = 7.0 / (4.0 * math.pi * h**2) if dim == 2 else 21.0 / (16.0 * math.pi * h**3)
    t = 1.0 - 0.5 * R
    return phi * t**4 * (2.0 * R + 1.0), -5.0 * phi * t**3 / h**2


def lattice_sums(dim, kh):
    """Σ_j W_ij and 2Σ_j (1 − (−1)^(j₁+…)) (dW/dr)/r over the unit lattice about a point."""
    reach = int(math.ceil(2.0 * kh))
    total, checkerboard = 0.0, 0.0
    for j in itertools.product(range(-reach, reach + 1), repeat=dim):
        w, slope = wendland(dim, math.sqrt(sum(c * c for c in j)), kh)
        total += w
        if any(j):
            checkerboard += 2.0 * (1.0 - (-1) ** (sum(j) % 2)) * slope
    return total, checkerboard


def check_kernel(out):
    exact = {"A0 = int W": (1.0, 1.0), "int x1 W": (0.0, 0.0), "int x1 x2 W": (0.0, 0.0),
             "int x1^3 W": (0.0, 0.0), "A2/h^2": (5 / 36, 2 / 15), "A4/h^4": (7 / 792, 4 / 495)}
    table = rows(out / "kernel" / "continuous_moments.csv")
    if len(table) != 2 * len(exact):
        fail(f"continuous_moments.csv has {len(table)} rows")
    for row in table:
        dim = int(row["dim"])
        near(f"{dim}D {row['moment']}", float(row["quadrature"]), exact[row["moment"]][dim - 2], 1e-12)
    for row in rows(out / "kernel" / "lattice_moments.csv"):
        dim, kh = int(row["dim"]), float(row["kh"])
        if kh != 1.5:
            continue
        total, checkerboard = lattice_sums(dim, kh)
        near(f"{dim}D lattice sum - 1 at k_h = 1.5", float(row["sum_minus_one"]), total - 1.0, 1e-12)
        near(f"{dim}D checkerboard eigenvalue at k_h = 1.5", float(row["checkerboard_eigenvalue"]), checkerboard, 1e-12)


def check_laplacian(out):
    series = {}
    for row in rows(out / "laplacian" / "laplacian.csv"):
        s = series.setdefault(int(row["series"]), [])
        delta, l2 = float(row["delta"]), float(row["l2_error"])
        if s:
            near(f"series {row['series']} order at {row['cells']} cells", float(row["l2_order"]),
                 math.log(s[-1][1] / l2) / math.log(s[-1][0] / delta), 5e-3)
        s.append((delta, l2))
    floor = [series[k][-1][1] for k in (3, 4, 5)]  # k_h = 6.4 at h = 0.16, 0.08, 0.04
    near("continuum floor order h = 0.16 to 0.08", math.log2(floor[0] / floor[1]), 2.0, 0.15)
    near("continuum floor order h = 0.08 to 0.04", math.log2(floor[1] / floor[2]), 2.0, 0.15)
    for k in (7, 8):
        (coarse_delta, coarse), (fine_delta, fine) = series[k][-2:]
        near(f"series {k} order at the finest pair", math.log(coarse / fine) / math.log(coarse_delta / fine_delta),
             -1.0, 0.1)


out = Path(sys.argv[1])
check_kernel(out)
check_laplacian(out)
print("ok: kernel moments, lattice sums and Laplacian orders")
