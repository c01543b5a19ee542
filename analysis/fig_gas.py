#!/usr/bin/python3
"""The pore gas against the dry DEM in a comparison study (docs/gas.md, "What the gas does to the
jet").

The study's medium granular_gas runs every curved granular bed again from the same prepared
packing with the pore gas (comparison.gas_reference), so each gas run has a dry twin on the same
grains and the difference is the gas alone. This module gives figures.py:
  gas_table(rows)        markdown: V_jet/U0 dry and with the gas at every (L_G, H, d), the
                         paired difference over the seeds with its standard error, and the share
                         of the impact energy the gas takes;
  fig_gas_pore_pressure  the pore-pressure excess p - p0 in the r-z plane of the DEM tube at the
                         gas runs' snapshots (granular_jet.gas_field_window_fractions; without
                         them, the end of the run), one row per L_G.
Standalone, `python3 analysis/fig_gas.py STUDY_DIR` prints the table (docs/results/gas_study.md).
Debian packages only (python3-matplotlib, python3-numpy).
"""
import csv
import math
import os


from fig_cavitation_grid import fnum  # noqa: E402 (beside this file)


def grid_of_columns(x, y, v):
    """(unique x, unique y, v on the len(y) x len(x) grid) of scattered rows (x, y, v); the
    cells no row names are NaN."""
    import numpy as np
    xs, ys = np.unique(x), np.unique(y)
    grid = np.full((len(ys), len(xs)), np.nan)
    ix = {a: i for i, a in enumerate(xs)}
    iy = {a: i for i, a in enumerate(ys)}
    for a, b, c in zip(x, y, v):
        grid[iy[b], ix[a]] = c
    return xs, ys, grid


def twin_name(gas_run):
    return "granular" + gas_run[len("granular_gas"):]


def paired(rows, key="vjet_over_U0_matched"):
    """{(L, H, d): [(dry, gas, gas energy share)]} over the seeds of the gas runs with an ok twin."""
    by_run = {r["run"]: r for r in rows if r["status"] == "ok"}
    out = {}
    for g in rows:
        if g["medium"] != "granular_gas" or g["status"] != "ok":
            continue
        d = by_run.get(twin_name(g["run"]))
        if d is None or fnum(d.get(key)) is None or fnum(g.get(key)) is None:
            continue
        k = (fnum(g["fill_height_m"]), fnum(g["drop_height_m"]), fnum(g["particle_diameter_m"]))
        out.setdefault(k, []).append((fnum(d[key]), fnum(g[key]),
                                      fnum(g.get("gas_energy_taken_fraction"))))
    return out


def mean_sd_se(v):
    n = len(v)
    if n == 0:
        return None, None, 0, None
    m = sum(v) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1)) if n > 1 else float("nan")
    return m, sd, n, sd / math.sqrt(n) if n > 1 else float("nan")


def gas_table(rows):
    """The markdown section of the pore gas against the dry DEM ('' without gas runs)."""
    pts = paired(rows)
    if not pts:
        return ""
    out = ["## The pore gas against the dry DEM\n",
           "The same prepared packings with and without the pore gas (granular.gas = darcy, the "
           "scaled tube's viscosity; docs/gas.md), V_jet/U0 over the matched window, tube frame. "
           "The difference is paired by packing; it counts above 2 se.\n",
           "| L_G [mm] | H [mm] | d [um] | n | dry | with the gas | gas - dry (se) | counts | "
           "impact energy the gas takes |",
           "|---|---|---|---|---|---|---|---|---|"]
    for (L, H, d), v in sorted(pts.items()):
        dry = mean_sd_se([a for a, _, _ in v])
        gas = mean_sd_se([b for _, b, _ in v])
        diff = mean_sd_se([b - a for a, b, _ in v])
        share = mean_sd_se([s for _, _, s in v if s is not None])
        counts = ("yes" if diff[3] is not None and diff[3] == diff[3] and
                  abs(diff[0]) > 2 * diff[3] else "no")
        sh = f"{share[0]:.3f}" if share[0] is not None else ""
        out.append(f"| {L * 1e3:.0f} | {H * 1e3:.0f} | {d * 1e6:.0f} | {diff[2]} | "
                   f"{dry[0]:.3f} +- {dry[1]:.3f} | {gas[0]:.3f} +- {gas[1]:.3f} | "
                   f"{diff[0]:+.3f} ({diff[3]:.3f}) | {counts} | {sh} |")
    return "\n".join(out) + "\n\n"


def read_field(path):
    """(r [m], z [m], p [Pa] on the nz x nr grid) of a gas_field*.csv."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return grid_of_columns([float(x["r_m"]) for x in rows], [float(x["z_m"]) for x in rows],
                           [float(x["p_Pa"]) for x in rows])


def field_files(run_dir):
    """[(label, path)] of a gas run's snapshots in time order, then the end of the run."""
    import json
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    window = s.get("matched_window_s") or float("nan")
    out = []
    for name, t in zip(s.get("gas_field_snapshot_files", []),
                       s.get("gas_field_snapshot_times_after_stop_s", [])):
        out.append((f"{float(t) / window:.2f} of the window", os.path.join(run_dir, name)))
    if not out:
        out.append(("end of the run", os.path.join(run_dir, s["gas_field_table"])))
    return out, s


def fig_gas_pore_pressure(study, rows, out, captions, plt, save):
    """Pore-pressure excess in the DEM tube, first seed, largest H, first d, every L_G."""
    import numpy as np
    gas = [r for r in rows if r["medium"] == "granular_gas" and r["status"] == "ok"
           and fnum(r.get("repeat")) == 0]
    if not gas:
        return
    H = max(fnum(r["drop_height_m"]) for r in gas)
    d = min(fnum(r["particle_diameter_m"]) for r in gas)
    runs = sorted([r for r in gas if fnum(r["drop_height_m"]) == H
                   and fnum(r["particle_diameter_m"]) == d], key=lambda r: fnum(r["fill_height_m"]))
    panels = [(r, *field_files(os.path.join(study, "runs", r["run"]))) for r in runs]
    ncol = max(len(f) for _, f, _ in panels)
    fig, axes = plt.subplots(len(panels), ncol, figsize=(2.4 * ncol + 1, 2.6 * len(panels)),
                             squeeze=False, layout="constrained")
    sources = []
    for i, (r, files, s) in enumerate(panels):
        fields = [(lab, *read_field(p)) for lab, p in files]
        p0 = 101325.0
        lim = max(np.nanmax(np.abs(g - p0)) for _, _, _, g in fields) or 1.0
        for j, (lab, rs, zs, g) in enumerate(fields):
            ax = axes[i][j]
            R = rs[-1] + 0.5 * (rs[-1] - rs[-2] if len(rs) > 1 else rs[0])
            # mirrored about the axis: the full tube section
            im = ax.imshow(np.hstack([g[:, ::-1], g]) - p0, origin="lower", aspect="auto",
                           extent=[-R * 1e3, R * 1e3, 0, zs[-1] * 1e3 + 0.5 * (zs[1] - zs[0]) * 1e3],
                           cmap="RdBu_r", vmin=-lim, vmax=lim)
            ax.axhline(fnum(r.get("dem_fill_height_m")) * 1e3, color="k", lw=0.6, ls=":")
            ax.set_title(f"L_G = {fnum(r['fill_height_m']) * 1e3:.0f} mm, {lab}", fontsize=7)
            ax.set_xlabel("r [mm]", fontsize=7)
            if j == 0:
                ax.set_ylabel("z [mm]", fontsize=7)
            ax.tick_params(labelsize=6)
            sources.append(files[j][1])
        for j in range(len(fields), ncol):
            axes[i][j].axis("off")
        fig.colorbar(im, ax=list(axes[i]), label="p - p0 [Pa]", shrink=0.9)
    save(fig, out, "fig_gas_pore_pressure", captions,
         f"Pore-pressure excess p - p0 in the DEM tube (mirrored about the axis) after the stop, "
         f"H = {H * 1e3:.0f} mm, d = {d * 1e6:.0f} um, first packing, one row per L_G, at the "
         f"fractions of the matched window of granular_jet.gas_field_window_fractions (the "
         f"study's comparison.gas_field_window_fractions); dotted: the bed's fill height at the "
         f"wall.", sources)


def main(argv):
    """python3 analysis/fig_gas.py STUDY_DIR: prints the gas table of a study's comparison.csv."""
    import sys
    if len(argv) != 2:
        print(main.__doc__, file=sys.stderr)
        return 2
    path = os.path.join(argv[1], "comparison.csv")
    if not os.path.exists(path):
        print(f"fig_gas.py: {path}: no comparison.csv (did the study run?)", file=sys.stderr)
        return 2
    with open(path) as f:
        text = gas_table(list(csv.DictReader(f)))
    if not text:
        print(f"fig_gas.py: {path}: no granular_gas run with an ok dry twin", file=sys.stderr)
        return 1
    print(text.split("\n", 2)[2].strip())  # without the section heading
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(main(sys.argv))
