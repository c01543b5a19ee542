#!/usr/bin/python3
"""focusjet converge: the log-log plot of a convergence table (converge.csv -> converge.png).

usage: plot_converge.py converge.csv converge.png

The table's columns say which study wrote it:
  pressure impulse (liquid/impulse.cpp, FEM P1/P2 under h refinement): order, dofs, err_f,
    err_profile[, err_profile_r_below_0.9R], assembly_s, solve_s; left against dofs, right
    against assembly + solve time;
  liquid jet (liquid/jet/module.cpp, combined refinement): factor, err_vjet_rel, run_s; left
    against the resolution factor (slope -2 guide), right against run time;
  DEM impact (granular/module.cpp, dt sweep of the first contact): dt_over_rayleigh_time,
    err_peak_force_rel, err_contact_time_rel, err_restitution_abs, run_s;
  DEM jet (granular/protocol/module.cpp, dt sweep of the impact): dt_over_rayleigh_time,
    err_vjet_rel, err_impulse_ratio_rel, run_s; both DEM tables: left against dt / T_R (slope-1
    and slope-2 guides), right against run time.
Errors are against the finest level of each study. Exit 1 with a message on a missing Debian
package (python3-matplotlib), an unreadable table or one of none of these kinds; nothing is
written then.
"""
import csv
import math
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as missing:
    sys.exit(f"plot_converge.py: cannot import {missing.name} ({missing}): install Debian's "
             "python3-matplotlib (bash scripts/install-deps.sh)")


def positive(rows, key):
    """The rows whose `key` is a finite error > 0 (a log axis cannot show 0)."""
    out = []
    for r in rows:
        v = float(r[key])
        if math.isfinite(v) and v > 0:
            out.append(r)
    return out


def plot_impulse(rows, ax):
    for order, mk in (("1", "o"), ("2", "s")):
        rr = [r for r in rows if r["order"] == order]
        if not rr:
            continue
        dofs = [float(r["dofs"]) for r in rr]
        t = [float(r["assembly_s"]) + float(r["solve_s"]) for r in rr]
        ef = [max(float(r["err_f"]), 1e-16) for r in rr]
        ep = [max(float(r["err_profile"]), 1e-16) for r in rr]
        ax[0].loglog(dofs, ef, mk + "-", label=f"P{order}: |f - f_ref|")
        ax[0].loglog(dofs, ep, mk + "--", label=f"P{order}: max |du_n - ref| / U0")
        if "err_profile_r_below_0.9R" in rr[0]:
            ei = [max(float(r["err_profile_r_below_0.9R"]), 1e-16) for r in rr]
            ax[0].loglog(dofs, ei, mk + ":", label=f"P{order}: same, r <= 0.9 R")
        ax[1].loglog(t, ef, mk + "-", label=f"P{order}: |f - f_ref|")
    ax[0].set_xlabel("dofs")
    ax[1].set_xlabel("assembly + solve [s]")
    return "pressure impulse: error against dofs and run time"


def plot_liquid_jet(rows, ax):
    rr = positive(rows, "err_vjet_rel")
    f = [float(r["factor"]) for r in rr]
    e = [float(r["err_vjet_rel"]) for r in rr]
    t = [float(r["run_s"]) for r in rr]
    ax[0].loglog(f, e, "o-", label="|V_jet - V_ref| / V_ref")
    if f:
        ax[0].loglog(f, [e[0] * (x / f[0]) ** -2 for x in f], "k:", label="slope -2")
    ax[1].loglog(t, e, "s-", label="|V_jet - V_ref| / V_ref")
    ax[0].set_xlabel("resolution factor f (elements x f, spacings and CFL / f)")
    ax[1].set_xlabel("run time [s]")
    return "liquid jet: relative error of V_jet/U0 against refinement and run time"


def plot_dem(rows, ax, series, title):
    for key, mk, label in series:
        rr = positive(rows, key)
        if not rr:
            continue
        x = [float(r["dt_over_rayleigh_time"]) for r in rr]
        t = [float(r["run_s"]) for r in rr]
        y = [float(r[key]) for r in rr]
        ax[0].loglog(x, y, mk, label=label)
        ax[1].loglog(t, y, mk, label=label)
    xs = [float(r["dt_over_rayleigh_time"]) for r in rows]
    y0 = float(rows[0][series[0][0]]) if rows else float("nan")
    if xs and math.isfinite(y0) and y0 > 0:
        for p, st in ((1, ":"), (2, "--")):
            ax[0].loglog(xs, [y0 * (x / xs[0]) ** p for x in xs], "k" + st, lw=0.8,
                         label=f"slope {p}")
    ax[0].set_xlabel("dt / Rayleigh time")
    ax[1].set_xlabel("run time [s]")
    return title


DEM_IMPACT = (("err_peak_force_rel", "o-", "|F_max - ref| / ref"),
              ("err_contact_time_rel", "s-", "|t_c - ref| / ref"),
              ("err_restitution_abs", "^-", "|e - ref|"))
DEM_JET = (("err_vjet_rel", "o-", "|V_jet - ref| / ref"),
           ("err_impulse_ratio_rel", "s-", "|I_m/I_b - ref| / ref"))


def draw(rows, columns, ax):
    """Draws the table on the two axes by its kind; returns the title, None for an unknown kind."""
    if {"order", "dofs", "err_f", "err_profile", "assembly_s", "solve_s"} <= columns:
        return plot_impulse(rows, ax)
    if {"factor", "err_vjet_rel", "run_s"} <= columns:
        return plot_liquid_jet(rows, ax)
    if {"dt_over_rayleigh_time", "run_s"} <= columns:
        if {k for k, _, _ in DEM_IMPACT} <= columns:
            return plot_dem(rows, ax, DEM_IMPACT, "DEM impact: error against dt and run time")
        if {k for k, _, _ in DEM_JET} <= columns:
            return plot_dem(rows, ax, DEM_JET,
                            "DEM jet (impact stage): error against dt and run time")
    return None


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: plot_converge.py converge.csv converge.png")
    try:
        with open(argv[1], newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            columns = set(reader.fieldnames or [])
    except OSError as e:
        sys.exit(f"plot_converge.py: {argv[1]}: {e.strerror}")
    if not rows:
        sys.exit(f"plot_converge.py: {argv[1]}: no rows")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    try:
        title = draw(rows, columns, ax)
    except (KeyError, ValueError) as e:
        sys.exit(f"plot_converge.py: {argv[1]}: unreadable value ({e})")
    if title is None:
        sys.exit(f"plot_converge.py: {argv[1]}: columns {sorted(columns)} are not those of a "
                 "focusjet convergence table (pressure impulse, liquid jet, DEM impact, DEM jet)")
    for a in ax:
        a.set_ylabel("error")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
