# Checks the values of a `crushband point` history against the model's closed forms, with the
# paper's constants written out here (docs/model.md §8), not the library's presets:
#   check_point.py CASE.toml HISTORY.csv
#  - every row before yielding and damage (eps_acc_p = d = 0): σ = σ_c·1 + λ tr ε·1 + 2μ ε, and on
#    the plane-strain path σ_yy − σ_c = E/(1 − ν²)·ε_yy and ε_xx = −ν/(1 − ν)·ε_yy;
#  - the plane-strain path holds σ_xx = σ_c (to the driver's 1e-9 |p_c0|);
#  - the final row: p and q are the mean and von Mises of its stresses; p = f(d)(σ_c + K0(ε_v −
#    ε_v^p)) (secant law, εᵉ0 = σ_c/(3K0)·1); d = d(κ) (Eq. 1); p_c = p_c0 exp(−ϑ ε_v^p)
#    exp((g(d) − 1)/λ_d); and a plastic last step ends on the yield surface q²/M² + p(p − p_c) = 0.
# Tolerances: 1e-9 relative for stresses (the lateral Newton's 1e-9 |p_c0|), 1e-9 p_c² for F
# (the return mapping's 1e-14 p_c², plus the p and q rounding), 1e-12 for d.
import csv
import math
import sys
import tomllib
from pathlib import Path

PRESETS = {  # E, ν, M, e, p_c0, θ, a, b, λ, κ̃, λ_d, κ0, k̄
    "bentheim": dict(E=19.2e9, nu=0.27, M=1.2, e=0.2953, pc0=-420e6, theta=0.88, a=1.0, b=380.0,
                     lam=0.12, kap=0.07, lam_d=2.2, kappa0=1.2e-4, kbar=1e-6),
    "berea": dict(E=9.24e9, nu=0.25, M=1.05, e=0.2658, pc0=-400e6, theta=0.85, a=1.0, b=385.0,
                  lam=0.21, kap=0.016, lam_d=2.5, kappa0=1.4e-4, kbar=1e-6),
    "tuffeau": dict(E=1.0e9, nu=0.14, M=1.65, e=1.096, pc0=-6.7e6, theta=0.9, a=1.0, b=390.0,
                    lam=0.1, kap=0.021, lam_d=1.0, kappa0=2.0e-4, kbar=1e-6),
}


def fail(message):
    sys.exit(f"check_point: {message}")


def near(what, value, expected, tolerance):
    if not abs(value - expected) <= tolerance:
        fail(f"{what} = {value!r}, expected {expected!r} within {tolerance:.3g}")


case = tomllib.loads(Path(sys.argv[1]).read_text())
with open(sys.argv[2]) as f:
    rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
m = PRESETS[case["material"]["preset"]]
path = case["path"]
sc = path["confining"]
E, nu = m["E"], m["nu"]
K0, mu0 = E / (3 * (1 - 2 * nu)), E / (2 * (1 + nu))
lame = K0 - 2 * mu0 / 3
plane_strain = path["type"] == "plane_strain_compression"
stress_tolerance = 1e-9 * abs(m["pc0"])
elastic_rows = 0

for r in rows:
    step = int(r["step"])
    if plane_strain:
        near(f"step {step}: sig_xx", r["sig_xx"], sc, stress_tolerance)
    if r["eps_acc_p"] > 0.0 or r["d"] > 0.0:
        continue
    elastic_rows += 1
    trace = r["eps_xx"] + r["eps_yy"] + r["eps_zz"]
    for c in ("xx", "yy", "zz"):
        near(f"step {step}: elastic sig_{c}", r[f"sig_{c}"], sc + lame * trace + 2 * mu0 * r[f"eps_{c}"], stress_tolerance)
    if plane_strain:
        near(f"step {step}: sig_yy - sigma_c", r["sig_yy"] - sc, E / (1 - nu**2) * r["eps_yy"], stress_tolerance)
        near(f"step {step}: eps_xx", r["eps_xx"], -nu / (1 - nu) * r["eps_yy"], 1e-9 * abs(r["eps_yy"]) + 1e-15)

last, before = rows[-1], rows[-2]
s = [last["sig_xx"], last["sig_yy"], last["sig_zz"]]
p = sum(s) / 3
q = math.sqrt(0.5 * ((s[0] - s[1]) ** 2 + (s[1] - s[2]) ** 2 + (s[2] - s[0]) ** 2) + 3 * last["sig_xy"] ** 2)
near("final p", last["p"], p, stress_tolerance)
near("final q", last["q"], q, stress_tolerance)
d, kappa = last["d"], last["kappa"]
if kappa > m["kappa0"]:
    expected_d = 1 - m["kappa0"] / kappa * ((1 - m["a"]) + m["a"] * math.exp(-m["b"] * (kappa - m["kappa0"])))
else:
    expected_d = 0.0
near("final d of kappa", d, expected_d, 1e-12)
if case.get("damage", {}).get("model") == "none":
    near("final d without damage", d, 0.0, 0.0)
g = (1 - m["kbar"]) * (1 - d) ** 2 + m["kbar"]
f = 1 - m["theta"] * (1 - g)
eps_v = last["eps_xx"] + last["eps_yy"] + last["eps_zz"]
near("final p of the elastic law", last["p"], f * (sc + K0 * (eps_v - last["eps_v_p"])), stress_tolerance)
vartheta = (1 + m["e"]) / (m["lam"] - m["kap"])
pc = m["pc0"] * math.exp(-vartheta * last["eps_v_p"]) * math.exp((g - 1) / m["lam_d"])
near("final p_c of the hardening law", last["pc"], pc, 1e-9 * abs(pc))
if last["eps_acc_p"] > before["eps_acc_p"]:
    near("final yield function", q**2 / m["M"] ** 2 + p * (p - pc), 0.0, 1e-9 * pc**2)
print(f"ok: {elastic_rows} elastic rows; final p = {p:.6g}, q = {q:.6g}, d = {d:.6g} of the closed forms")
