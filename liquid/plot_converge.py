#!/usr/bin/env python3
"""Log-log plot of the pressure-impulse convergence table (liquid/impulse.cpp: converge).

usage: plot_converge.py converge.csv converge.png
Left: error in f and in the surface-velocity profile against dofs; right: against run time
(assembly + solve seconds)."""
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
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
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
    for a in ax:
        a.set_ylabel("error")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("pressure impulse: error against dofs and run time")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
