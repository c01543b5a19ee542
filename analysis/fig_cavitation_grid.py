#!/usr/bin/python3
"""The liquid's V_jet/U0 against L_G at each drop height, impulsive and cavitating, with the
window each run reached (docs/cavitation.md, "The paper grid").

One panel per drop height H: the cavitating run (jet.bottom_forcing = "cavitation", triangles)
and its incompressible twin (the impulsive stop of the same case, circles), V_jet/U0 over the
window the cavitating run reached; a run that stopped before the measurement time is drawn open
and labelled with the window reached. Called by figures.py on a comparison study's rows
(fig_cavitation_grid), or standalone on a sweep of cases/liquid/cavitation_grid.toml:

    python3 analysis/fig_cavitation_grid.py SWEEP_DIR OUT_DIR

Debian packages only (python3-matplotlib).
"""
import json
import os
import sys


def fnum(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if v == v else None


def points_from_rows(rows):
    """(H, L, V cav, V twin same window, window reached [s], measurement time [s], run) of the
    comparison study's cavitating liquid runs (comparison.csv rows), ok or incomplete."""
    out = []
    for r in rows:
        if r.get("medium") != "liquid_cavitation" or r.get("status") not in ("ok", "incomplete"):
            continue
        twin = fnum(r.get("vjet_over_U0_incompressible_same_window"))
        if twin is None:
            twin = fnum(r.get("vjet_over_U0_incompressible"))
        out.append((fnum(r["drop_height_m"]), fnum(r["fill_height_m"]), fnum(r.get("vjet_over_U0")),
                    twin, fnum(r.get("t_end_s")), fnum(r.get("matched_window_s")), r.get("run", "")))
    return out


def points_from_sweep(sweep_dir):
    """The same from every finished point of a sweep (its summary.json and overrides)."""
    out = []
    root = os.path.join(sweep_dir, "points")
    for name in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        try:
            with open(os.path.join(root, name, "summary.json")) as f:
                s = json.load(f)
        except (OSError, ValueError):
            continue
        sets = dict(o.split("=", 1) for o in s.get("overrides", []))
        if "scene.drop_height_m" not in sets or "scene.fill_height_m" not in sets:
            continue
        out.append((float(sets["scene.drop_height_m"]), float(sets["scene.fill_height_m"]),
                    fnum(s.get("vjet_over_U0")),
                    fnum(s.get("vjet_over_U0_incompressible_same_window")),
                    fnum(s.get("t_end_s")), fnum(s.get("measurement_time_s")),
                    os.path.join(root, name)))
    return out


def draw(points, out, plt):
    """Draws fig_cavitation_grid.{png,svg} into out; returns the run list."""
    Hs = sorted({p[0] for p in points})
    fig, axes = plt.subplots(1, max(1, len(Hs)), figsize=(3.0 * max(1, len(Hs)), 3.4),
                             sharey=True, squeeze=False)
    for ax, H in zip(axes[0], Hs):
        pts = sorted(p for p in points if p[0] == H and p[2] is not None)
        Ls = [p[1] * 1e3 for p in pts]
        ax.plot(Ls, [p[3] for p in pts], "o-", color="tab:blue", markerfacecolor="none",
                label="incompressible twin")
        ax.plot(Ls, [p[2] for p in pts], "-", color="tab:red")
        ax.plot([], [], "^-", color="tab:red", label="cavitating")  # legend entry
        for H_, L, v, tw, t_end, t_meas, _ in pts:
            stopped = t_end is not None and t_meas and t_end < t_meas * (1 - 1e-9)
            ax.plot(L * 1e3, v, "^", color="tab:red",
                    markerfacecolor="none" if stopped else "tab:red")
            if stopped:
                ax.annotate(f"to {t_end * 1e3:.2g} ms", (L * 1e3, v), fontsize=6,
                            xytext=(3, 3), textcoords="offset points")
        ax.set_title(f"H = {H * 1e3:.0f} mm", fontsize=9)
        ax.set_xlabel(r"$L_G$ [mm]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(r"$V_{jet}/U_0$ (tube frame, window reached)")
    axes[0][0].legend(fontsize=6)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"fig_cavitation_grid.{ext}"), dpi=130)
    plt.close(fig)
    return [p[6] for p in points]


CAPTION = ("Liquid V_jet/U0 against L_G at each drop height: the cavitating bottom (the 1-D "
           "column's separation cavity as a piston; filled triangles: reached the measurement "
           "time, open: stopped early, labelled with the window reached) and its incompressible "
           "twin (the impulsive stop of the same case) over the same window.")


def fig_cavitation_grid(rows, out, captions, plt):
    """figures.py: the figure from a comparison study's rows (nothing when it has no cavitating
    liquid run)."""
    pts = points_from_rows(rows)
    if pts:
        captions.append(("fig_cavitation_grid", CAPTION, draw(pts, out, plt)))


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        sys.exit(f"fig_cavitation_grid.py: cannot import {e.name}: install python3-matplotlib")
    pts = points_from_sweep(argv[1])
    if not pts:
        print(f"fig_cavitation_grid.py: no finished point in {argv[1]}", file=sys.stderr)
        return 2
    os.makedirs(argv[2], exist_ok=True)
    draw(pts, argv[2], plt)
    print(f"fig_cavitation_grid.py: {len(pts)} runs -> {argv[2]}/fig_cavitation_grid.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
