#!/usr/bin/env python3
"""V_jet of the paper's Eq. 2 over several windows, from a granular.jet run's tip_trajectory.csv.

Usage: vjet_windows.py RUN_DIR [U0_m_per_s] [windows in ms ...]
Prints, per window dt (from the impact): V_jet/U0 relative to the tube (the tip displacement over
dt), the same in the pre-impact frame (+1), and the least-squares slope over the second half of the
window. U0 defaults to summary.json's U0_m_per_s. Standard library only.
"""
import json
import os
import sys


def load(run):
    t, z = [], []
    with open(os.path.join(run, "tip_trajectory.csv")) as f:
        for line in f:
            if line.startswith("#") or line.startswith("t_s"):
                continue
            a = line.split(",")
            t.append(float(a[0]))
            z.append(float(a[1]))
    return t, z


def interp(t, z, tq):
    for k in range(1, len(t)):
        if t[k] >= tq:
            a = (tq - t[k - 1]) / (t[k] - t[k - 1])
            return z[k - 1] + a * (z[k] - z[k - 1])
    raise ValueError("window beyond the trajectory")


def slope(t, z, ta, tb):
    pts = [(a, b) for a, b in zip(t, z) if ta <= a <= tb]
    n = len(pts)
    st = sum(p[0] for p in pts)
    sz = sum(p[1] for p in pts)
    stt = sum(p[0] * p[0] for p in pts)
    stz = sum(p[0] * p[1] for p in pts)
    return (n * stz - st * sz) / (n * stt - st * st)


def main():
    run = sys.argv[1]
    u0 = float(sys.argv[2]) if len(sys.argv) > 2 and sys.argv[2] != "-" else json.load(
        open(os.path.join(run, "summary.json")))["U0_m_per_s"]
    wins = [float(w) * 1e-3 for w in (sys.argv[3:] or [0.1, 0.2, 0.4, 1, 2, 3, 10])]
    t, z = load(run)
    print("window_ms vjet_tube_over_U0 vjet_preimpact_over_U0 late_slope_tube_over_U0")
    for w in wins:
        if w > t[-1] * (1 + 1e-9):
            continue
        v = (interp(t, z, w) - z[0]) / w / u0
        s = slope(t, z, 0.5 * w, w) / u0
        print(f"{w * 1e3:.2f} {v:.3f} {1 + v:.3f} {s:.3f}")


if __name__ == "__main__":
    main()
