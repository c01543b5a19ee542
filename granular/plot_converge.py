#!/usr/bin/env python3
"""Log-log plot of a DEM dt sweep (focusjet converge).

usage: plot_converge.py converge.csv converge.png [impact|jet]
impact (granular/module.cpp, the default): relative error in the peak normal force and the contact
time, absolute error in the normal restitution; jet (granular/protocol/module.cpp): relative error
in V_jet/U0 and in I_m/I_b against the finest dt. Left: against dt / T_R (with slope-1 and slope-2
guides); right: the same against run time."""
import csv
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("matplotlib is not installed")


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    kind = sys.argv[3] if len(sys.argv) > 3 else "impact"
    if kind == "jet":
        series = (("err_vjet_rel", "o-", "|V_jet - ref| / ref"),
                  ("err_impulse_ratio_rel", "s-", "|I_m/I_b - ref| / ref"))
        title = "DEM jet (impact stage): error against dt and run time"
    else:
        series = (("err_peak_force_rel", "o-", "|F_max - ref| / ref"),
                  ("err_contact_time_rel", "s-", "|t_c - ref| / ref"),
                  ("err_restitution_abs", "^-", "|e - ref|"))
        title = "DEM impact: error against dt and run time"
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for key, mk, label in series:
        rr = [r for r in rows if float(r[key]) > 0]
        if not rr:
            continue
        x = [float(r["dt_over_rayleigh_time"]) for r in rr]
        t = [float(r["run_s"]) for r in rr]
        y = [float(r[key]) for r in rr]
        ax[0].loglog(x, y, mk, label=label)
        ax[1].loglog(t, y, mk, label=label)
    xs = [float(r["dt_over_rayleigh_time"]) for r in rows]
    if xs:
        y0 = max(float(rows[0][series[0][0]]), 1e-12)
        for p, st in ((1, ":"), (2, "--")):
            ax[0].loglog(xs, [y0 * (x / xs[0]) ** p for x in xs], "k" + st, lw=0.8,
                         label=f"slope {p}")
    ax[0].set_xlabel("dt / Rayleigh time")
    ax[1].set_xlabel("run time [s]")
    for a in ax:
        a.set_ylabel("error")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
