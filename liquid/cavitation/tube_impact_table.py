#!/usr/bin/env python3
"""Ca and St against L_G with impact.model = tube (docs/cavitation.md, "The impact from the tube").

Usage: python3 liquid/cavitation/tube_impact_table.py BUILD_DIR [WALL_THICKNESS_M]
Runs BUILD_DIR/focusjet on cases/liquid/cavitation.toml (column only, 0.2 ms, no bubbles) for
H = 30, 70, 110, 150 mm and L_G = 5-100 mm; prints a markdown table (tau, peak/mean acceleration,
Ca, St, and the Hertz-rigid-mass tau and Ca for comparison) and the L_G where Ca = 1
(log-log interpolation between the bracketing fills).
"""
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE = os.path.join(ROOT, "cases", "liquid", "cavitation.toml")
HS = [0.03, 0.07, 0.11, 0.15]
LS = [0.005, 0.01, 0.015, 0.02, 0.025, 0.04, 0.05, 0.06, 0.08, 0.1]


def run(build, model, H, L, wall):
    with tempfile.TemporaryDirectory() as d:
        cmd = [os.path.join(build, "focusjet"), "-q", "--threads", "1", "run", CASE, "-o", d,
               "--set", "impact.model=" + model, "--set", "cavitation.tube_wall_thickness_m=" + wall,
               "--set", "bubble.include=off", "--set", "cavitation.end_time_s=2e-4",
               "--set", "scene.drop_height_m=%g" % H, "--set", "scene.fill_height_m=%g" % L]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(d, "summary.json")) as f:
            return json.load(f)


def crossing(rows):
    for (l0, c0), (l1, c1) in zip(rows, rows[1:]):
        if (c0 - 1) * (c1 - 1) <= 0:
            a = math.log(c0) / (math.log(c0) - math.log(c1))
            return math.exp(math.log(l0) + a * (math.log(l1) - math.log(l0)))
    return float("nan")


def main():
    build = sys.argv[1]
    wall = sys.argv[2] if len(sys.argv) > 2 else "1.2e-3"
    print("| H [mm] | L_G [mm] | tau tube [us] | peak/mean a | Ca tube | St tube | tau Hertz [us] "
          "| Ca Hertz |")
    print("|---|---|---|---|---|---|---|---|")
    cross = []
    for H in HS:
        ct, ch = [], []
        for L in LS:
            t = run(build, "tube", H, L, wall)
            h = run(build, "hertz", H, L, wall)
            ct.append((L, t["cavitation_number"]))
            ch.append((L, h["cavitation_number"]))
            print("| %g | %g | %.1f | %.2f | %.3f | %.3f | %.1f | %.3f |" % (
                H * 1e3, L * 1e3, t["impact_duration_s"] * 1e6,
                t["impact_peak_acceleration_m_per_s2"] / t["impact_acceleration_m_per_s2"],
                t["cavitation_number"], t["strouhal_number"], h["impact_duration_s"] * 1e6,
                h["cavitation_number"]))
        cross.append((H, crossing(ct), crossing(ch)))
    print()
    print("| H [mm] | L_G where Ca = 1, tube [mm] | Hertz rigid mass [mm] |")
    print("|---|---|---|")
    def fmt(x):
        return "< %g" % (LS[0] * 1e3) if math.isnan(x) else "%.1f" % (x * 1e3)
    for H, a, b in cross:
        print("| %g | %s | %s |" % (H * 1e3, fmt(a), fmt(b)))


if __name__ == "__main__":
    main()
