"""The table of benchmarks/pysph_plate.sh: both codes' speed and period error, the period measured
the same way from each code's tip deflection series against the same thin-plate theory.

usage: plate_table.py CRUSHBAND_RUN_DIR CRUSHBAND_CPU_FILE PYSPH_JSON
"""
import csv
import json
import math
import sys
import tomllib


def period(time, deflection):
    """T from the zero crossings of the tip, which starts at 0 moving up: crossings k = 1..n at kT/2
    (linear interpolation between samples after t = 0), T = 2 t_n / n."""
    crossings = [time[k - 1] + (time[k] - time[k - 1]) * deflection[k - 1] / (deflection[k - 1] - deflection[k])
                 for k in range(1, len(time)) if time[k - 1] > 0.0 and deflection[k - 1] * deflection[k] < 0.0]
    return 2.0 * crossings[-1] / len(crossings) if crossings else math.nan


def theory_period(scene):
    """Thin-plate theory in plane strain: ω² = E H² k⁴ / (12 ρ (1 − ν²)), kL = 1.875."""
    m, g = scene["material"], scene["geometry"]
    k = 1.875 / g["length"]
    return 2.0 * math.pi / math.sqrt(m["E"] * g["thickness"] ** 2 * k ** 4 / (12.0 * m["rho0"] * (1.0 - m["nu"] ** 2)))


def main(run, cpu_file, pysph_json):
    scene = tomllib.loads(open(run + "/scene.toml").read())
    summary = json.load(open(run + "/summary.json"))
    rows = list(csv.DictReader(open(run + "/curve.csv")))
    ours = {"wall_seconds": summary["wall_seconds"], "cpu_seconds": sum(map(float, open(cpu_file).read().split())),
            "steps": summary["steps"], "particles": summary["size"],
            "time": [float(r["time"]) for r in rows], "tip_deflection": [float(r["tip_deflection"]) for r in rows]}
    theirs = json.load(open(pysph_json))
    theory = theory_period(scene)
    print(f"oscillating plate, {ours['particles']} particles (plate + clamp), {ours['steps']} steps of "
          f"{ours['time'][-1] / ours['steps']:.4g} s to t = {ours['time'][-1]:.4g} s, one thread each; "
          f"thin-plate theory T = {theory:.5f} s")
    print(f"{'code':<10} {'particles':>9} {'steps':>7} {'wall [s]':>9} {'CPU [s]':>8} {'p-steps/s (wall)':>17} "
          f"{'p-steps/s (CPU)':>16} {'period [s]':>11} {'error':>8}")
    wall, cpu = {}, {}
    for name, r in (("crushband", ours), ("PySPH", theirs)):
        wall[name] = r["particles"] * r["steps"] / r["wall_seconds"]
        cpu[name] = r["particles"] * r["steps"] / r["cpu_seconds"]
        t = period(r["time"], r["tip_deflection"])
        print(f"{name:<10} {r['particles']:>9} {r['steps']:>7} {r['wall_seconds']:>9.2f} {r['cpu_seconds']:>8.2f} "
              f"{wall[name]:>17.4g} {cpu[name]:>16.4g} {t:>11.5f} {100.0 * (t / theory - 1.0):>7.2f}%")
    print(f"ratio crushband/PySPH, particle-steps per second on one core each: {wall['crushband'] / wall['PySPH']:.2f} "
          f"(wall time), {cpu['crushband'] / cpu['PySPH']:.2f} (CPU time)")
    print("crushband's wall and CPU time are the whole run (setup and outputs included), PySPH's its solve "
          "(compilation and setup excluded)")


if __name__ == "__main__":
    main(*sys.argv[1:4])
