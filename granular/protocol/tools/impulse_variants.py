#!/usr/bin/env python3
"""I_m/I_b of a granular.jet run under several definitions of the impulse (Fig. 8 of Kobayashi,
Pradipto & Tagawa, "Granular focused jet"), from its force_profile.csv.

Usage: impulse_variants.py RUN_DIR [front windows in us ...]   (default windows: 5 10 20 50)

F_s(t) is the plane-averaged contact-force magnitude of slab s (force_profile.csv), F_s(0) its
value at the stop (the static load). The meniscus slab is the slab 1 d below the surface on the
axis, the bottom slab the lowest (as the C++ run kind). A slab's arrival time t_a(s) is the first
time F_s - F_s(0) reaches arrival_fraction x that slab's own peak rise, searched from the arrival
at the slab below (linear interpolation; front_arrivals in granular/protocol/observables.hpp).
  to_arrival  : integral of F_s from the stop to the arrival at the meniscus
  to_peak     : integral of F_s from the stop to the meniscus slab's first force maximum after
                its arrival
  front(tau)  : integral of F_s - F_s(0) over [t_a(s), t_a(s) + tau] (each slab's own passage of
                the front; the C++ key impulse_ratio_meniscus_over_bottom with
                granular_jet.impulse_window_s = tau)
  fixed(T)    : integral of F_s - F_s(0) from the stop to T = 0.5 ms (every front has passed)
Trapezoid rule on the samples, interpolated at the ends. Standard library only.
"""
import json
import math
import os
import re
import sys


def load_profile(run):
    series = {}
    with open(os.path.join(run, "force_profile.csv")) as f:
        for line in f:
            if line.startswith("#") or line.startswith("t_s"):
                continue
            t, z, v = (float(a) for a in line.split(","))
            series.setdefault(z, []).append((t, v))
    zs = sorted(series)
    t = [p[0] for p in series[zs[0]]]
    return t, zs, [[p[1] for p in series[z]] for z in zs]


def case_real(run, key, default):
    try:
        txt = open(os.path.join(run, "case.resolved.toml")).read()
    except OSError:
        return default
    m = re.search(r"^\s*" + re.escape(key) + r"\s*=\s*([-+0-9.eE]+)", txt, re.M)
    return float(m.group(1)) if m else default


def interp(t, y, tq):
    for k in range(1, len(t)):
        if t[k] >= tq:
            a = (tq - t[k - 1]) / (t[k] - t[k - 1])
            return y[k - 1] + a * (y[k] - y[k - 1])
    return float("nan")


def integral(t, y, ta, tb):
    """Trapezoid integral of y over [ta, tb] (NaN if not covered)."""
    if not (t[0] <= ta <= tb <= t[-1] * (1 + 1e-12)):
        return float("nan")
    pts = [(ta, interp(t, y, ta) if ta > t[0] else y[0])]
    pts += [(a, b) for a, b in zip(t, y) if ta < a < tb]
    pts.append((tb, interp(t, y, tb)))
    return sum(0.5 * (pts[k][1] + pts[k - 1][1]) * (pts[k][0] - pts[k - 1][0])
               for k in range(1, len(pts)))


def front_arrivals(t, rise, frac):
    """Each slab's arrival, bottom up (as the C++ front_arrivals); NaN once the chain breaks."""
    ta = [float("nan")] * len(rise)
    start = t[0]
    for s, y in enumerate(rise):
        peak = max(y)
        if not peak > 0:
            break
        thr = frac * peak
        k = next((k for k in range(len(t)) if t[k] >= start and y[k] >= thr), None)
        if k is None:
            break
        a = t[k]
        if k > 0 and y[k - 1] < thr:
            a = max(start, t[k - 1] + (thr - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]))
        ta[s] = start = a
    return ta


def main():
    run = sys.argv[1]
    taus = [float(a) * 1e-6 for a in sys.argv[2:]] or [5e-6, 10e-6, 20e-6, 50e-6]
    s = json.load(open(os.path.join(run, "summary.json")))
    d = case_real(run, "particle_diameter_m", 45e-6)
    slab_d = case_real(run, "slab_thickness_d", 2.0)
    frac = case_real(run, "arrival_fraction", 0.1)
    t, zs, F = load_profile(run)
    dz = slab_d * d
    m = max(0, int(math.floor((s["surface_height_axis_m"] - d) / dz)))
    rise = [[v - f[0] for v in f] for f in F]
    ta = front_arrivals(t, rise, frac)
    out = {"run": run, "samples": len(t), "dt_sample_s": t[1] - t[0], "meniscus_slab": m,
           "t_arrival_meniscus_s": ta[m]}
    out["to_arrival"] = integral(t, F[m], 0, ta[m]) / integral(t, F[0], 0, ta[m])
    k = next((k for k in range(1, len(t) - 1)
              if t[k] >= ta[m] and F[m][k] >= F[m][k - 1] and F[m][k] > F[m][k + 1]), None)
    if k is not None:
        out["t_peak_meniscus_s"] = t[k]
        out["to_peak"] = integral(t, F[m], 0, t[k]) / integral(t, F[0], 0, t[k])
    for tau in taus:
        out["front_%gus" % (tau * 1e6)] = (integral(t, rise[m], ta[m], ta[m] + tau) /
                                           integral(t, rise[0], ta[0], ta[0] + tau))
    T = 5e-4
    out["fixed_0.5ms"] = integral(t, rise[m], 0, T) / integral(t, rise[0], 0, T)
    for key, v in out.items():
        print(f"{key} {v:.4g}" if isinstance(v, float) else f"{key} {v}")


if __name__ == "__main__":
    main()
