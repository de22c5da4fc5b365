"""The table of benchmarks/pysph_plate.sh: both codes' speed and period error, the period measured
the same way from each code's tip deflection series against the same thin-plate theory.

usage: plate_table.py CRUSHBAND_RUN_DIR PYSPH_JSON
"""
import csv
import json
import math
import sys
import tomllib


def period(time, deflection):
    """T from the zero crossings of the tip, which starts at 0 moving up: crossings k = 1..n at kT/2
    (linear interpolation between samples), T = 2 t_n / n."""
    crossings = [time[k - 1] + (time[k] - time[k - 1]) * deflection[k - 1] / (deflection[k - 1] - deflection[k])
                 for k in range(1, len(time)) if deflection[k - 1] * deflection[k] < 0.0]
    return 2.0 * crossings[-1] / len(crossings) if crossings else math.nan


def theory_period(scene):
    """Thin-plate theory in plane strain: ω² = E H² k⁴ / (12 ρ (1 − ν²)), kL = 1.875."""
    m, g = scene["material"], scene["geometry"]
    k = 1.875 / g["length"]
    return 2.0 * math.pi / math.sqrt(m["E"] * g["thickness"] ** 2 * k ** 4 / (12.0 * m["rho0"] * (1.0 - m["nu"] ** 2)))


def main(run, pysph_json):
    scene = tomllib.loads(open(run + "/scene.toml").read())
    summary = json.load(open(run + "/summary.json"))
    rows = list(csv.DictReader(open(run + "/curve.csv")))
    ours = {"wall_seconds": summary["wall_seconds"], "steps": summary["steps"], "particles": summary["size"],
            "time": [float(r["time"]) for r in rows], "tip_deflection": [float(r["tip_deflection"]) for r in rows]}
    theirs = json.load(open(pysph_json))
    theory = theory_period(scene)
    print(f"oscillating plate, {ours['particles']} particles (plate + clamp), {ours['steps']} steps of "
          f"{ours['time'][-1] / ours['steps']:.4g} s to t = {ours['time'][-1]:.4g} s, one thread each; "
          f"thin-plate theory T = {theory:.5f} s")
    print(f"{'code':<10} {'particles':>9} {'steps':>7} {'wall [s]':>9} {'particle-steps/s':>17} {'period [s]':>11} "
          f"{'error':>8}")
    rate = {}
    for name, r in (("crushband", ours), ("PySPH", theirs)):
        rate[name] = r["particles"] * r["steps"] / r["wall_seconds"]
        t = period(r["time"], r["tip_deflection"])
        print(f"{name:<10} {r['particles']:>9} {r['steps']:>7} {r['wall_seconds']:>9.2f} {rate[name]:>17.4g} "
              f"{t:>11.5f} {100.0 * (t / theory - 1.0):>7.2f}%")
    print(f"ratio crushband/PySPH (particle-steps per second, one core each): {rate['crushband'] / rate['PySPH']:.2f}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
