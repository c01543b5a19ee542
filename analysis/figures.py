#!/usr/bin/python3
"""focusjet figures: the paper's figures regenerated from a comparison study.

Kobayashi, Pradipto & Tagawa, "Granular focused jet": Fig. 3 (V_jet/U0 against L_G, both media),
Fig. 5 (velocity field right after the stop: potential flow against coarse-grained DEM), Fig. 6
(V_jet against U0 for several L_G, DEM), Fig. 7 (force propagation map |F|(z, t)), Fig. 8
(I_m/I_b against depth), the liquid's V_jet/U0 against L_G with the cavitation number marked, and
the error-against-run-time plot of each solver that has a convergence study.

Reads only run directories (comparison.csv, field_comparison_*.csv, each run's CSV curves and
summary.json, converge tables); writes PNG + SVG per figure and report.md with captions, the
run time and error estimate behind every figure, and the paper's claims against focusjet's
numbers. Debian packages only (python3-matplotlib, python3-numpy, python3-h5py): a missing one
is an error naming it (exit 1), never a figure left out.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys
import tomllib

DEBIAN_PACKAGE = {"h5py": "python3-h5py", "matplotlib": "python3-matplotlib",
                  "numpy": "python3-numpy"}
try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as missing:
    top = (missing.name or "?").split(".")[0]
    sys.exit(f"figures.py: cannot import {missing.name} ({missing}): install Debian's "
             f"{DEBIAN_PACKAGE.get(top, 'package of ' + top)} (bash scripts/install-deps.sh)")

from fig_cavitation_grid import fig_cavitation_grid  # noqa: E402 (beside this file)
from fig_gas import fig_gas_pore_pressure, gas_table, grid_of_columns  # noqa: E402

ALPHA_PAPER = 1.95


def read_csv(path):
    with open(path) as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return list(csv.DictReader(lines))


def fnum(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def save(fig, out, name, captions, caption, sources):
    if fig.get_layout_engine() is None:
        fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=130)
    plt.close(fig)
    captions.append((name, caption, sources))


def load_summary(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def vjet_matched(r):
    """V_jet/U0 over the matched window (the paper's t U0 / R_T in the run's own tube)."""
    return fnum(r.get("vjet_over_U0_matched"))


def window_note(r):
    """' (to 4.2 ms)' when a run stopped before its matched window, else ''."""
    w, reached = fnum(r.get("matched_window_s")), fnum(r.get("matched_window_reached_s"))
    if w and reached is not None and reached < w * (1 - 1e-6):
        return f" (to {reached * 1e3:.2g} ms of {w * 1e3:.2g})"
    return ""


def reported(r):
    """A run the figures show: ok, or incomplete (stopped before its window with a stated reason,
    e.g. a liquid jet that pinched off; its window is noted beside it)."""
    return r["status"] in ("ok", "incomplete")


def liquid_points(rows):
    """(medium label, H, L, V_jet/U0 matched, run, note) of every liquid point: the impulsive runs,
    the cavitating runs, and the incompressible twins the cavitating runs carry where no impulsive
    run was planned at the same point."""
    out = []
    imp = {(r["fill_height_m"], r["drop_height_m"]) for r in rows
           if r["medium"] == "liquid" and reported(r)}
    for r in rows:
        if not reported(r) or r["medium"] not in ("liquid", "liquid_cavitation"):
            continue
        H, L = fnum(r["drop_height_m"]), fnum(r["fill_height_m"])
        if vjet_matched(r) is not None:
            out.append((r["medium"], H, L, vjet_matched(r), r["run"], window_note(r)))
        twin = fnum(r.get("vjet_over_U0_incompressible"))
        if (r["medium"] == "liquid_cavitation" and twin is not None
                and (r["fill_height_m"], r["drop_height_m"]) not in imp):
            out.append(("liquid", H, L, twin, r["run"], ""))
    return out


def fig3(rows, out, captions):
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    srcs = []
    liq = {}
    for medium, H, L, v, run, note in liquid_points(rows):
        liq.setdefault((medium, H), []).append((L, v, note))
        srcs.append(run)
    for (medium, H), pts in sorted(liq.items()):
        pts.sort()
        cav = medium == "liquid_cavitation"
        ax.plot([p[0] * 1e3 for p in pts], [p[1] for p in pts], "^-" if cav else "o-",
                markerfacecolor="none",
                label=f"liquid, H = {H * 1e3:.0f} mm" + (", cavitating" if cav else ""))
        for L, v, note in pts:
            if note:
                ax.annotate(note.strip(" ()"), (L * 1e3, v), fontsize=6, xytext=(3, -8),
                            textcoords="offset points")
    groups = {}
    for r in rows:
        if r["medium"] != "granular" or r["status"] != "ok" or vjet_matched(r) is None:
            continue
        key = (fnum(r["drop_height_m"]), fnum(r["particle_diameter_m"]))
        groups.setdefault(key, {}).setdefault(fnum(r["fill_height_m"]), []).append(
            (vjet_matched(r), fnum(r["vjet_over_U0"])))
        srcs.append(r["run"])
    for (H, d), by_L in sorted(groups.items()):
        Ls = sorted(by_L)
        st = [stats([v for v, _ in by_L[L]]) for L in Ls]
        ax.errorbar(np.array(Ls) * 1e3, [x[0] for x in st], yerr=[x[1] for x in st], marker="s",
                    linestyle="-", capsize=3,
                    label=f"granular, H = {H * 1e3:.0f} mm, d = {d * 1e6:.0f} um (n = "
                          f"{min(x[2] for x in st)}-{max(x[2] for x in st)})")
    ax.axhline(ALPHA_PAPER, color="k", linestyle="--", linewidth=1, label=r"$\alpha$ = 1.95")
    ax.set_xlabel(r"$L_G$ [mm]")
    ax.set_ylabel(r"$V_{jet}/U_0$ over the matched window (tube frame, Eq. 2)")
    ax.legend(fontsize=6)
    save(fig, out, "fig3", captions,
         "V_jet/U0 against the fill height L_G over the matched window, the paper's t U0 / R_T = "
         "10 ms x U0 / R_T in each run's own tube (10 ms in the 14.2 mm tube, 0.634 ms in the "
         "20-grain DEM tube): granular (filled squares, mean and sample standard deviation over "
         "the seeds) and liquid (open circles: impulsive stop; open triangles: the cavitating "
         "bottom history, annotated where the run stopped before its window); dashed: the "
         "paper's alpha = 1.95. Granular L_G is the real-tube height the scaled DEM tube "
         "represents (same L_G/D_T).",
         srcs)


def stats(vals):
    """(mean, sample std, n, standard error) of the finite values."""
    v = [x for x in vals if x is not None and math.isfinite(x)]
    if not v:
        return (None, None, 0, None)
    m = float(np.mean(v))
    sd = float(np.std(v, ddof=1)) if len(v) > 1 else 0.0
    return (m, sd, len(v), sd / math.sqrt(len(v)))


def tip_history(run_dir, medium):
    """(t U0 / R_T, tip velocity relative to the tube / U0) of a run, or None."""
    name, vcol = (("tip.csv", "u_tip_over_U0") if medium.startswith("liquid")
                  else ("tip_trajectory.csv", "tip_velocity_tube_frame_over_U0"))
    path = os.path.join(run_dir, name)
    if not os.path.exists(path):
        return None
    d = read_csv(path)
    if not d or "t_U0_over_R" not in d[0] or vcol not in d[0]:
        return None
    t = np.array([fnum(x["t_U0_over_R"]) or np.nan for x in d])
    v = np.array([fnum(x[vcol]) if fnum(x[vcol]) is not None else np.nan for x in d])
    return t, v, path


def fig_tip_history(study, rows, out, captions):
    """Tip velocity (tube frame) / U0 against t U0 / R_T, both media, at the first H."""
    Hs = sorted({fnum(r["drop_height_m"]) for r in rows if reported(r)
                 and r["medium"] in ("liquid", "granular")})
    if not Hs:
        return
    H = Hs[0]
    fig, ax = plt.subplots(figsize=(5.6, 3.8))
    srcs = []
    colours = {}
    for r in sorted(rows, key=lambda r: fnum(r["fill_height_m"])):
        if (not reported(r) or fnum(r["drop_height_m"]) != H or r["medium"] not in
                ("liquid", "granular") or r["repeat"] not in ("0", "0.0")):
            continue
        h = tip_history(os.path.join(study, "runs", r["run"]), r["medium"])
        if h is None:
            continue
        t, v, path = h
        L = fnum(r["fill_height_m"])
        col = colours.setdefault(L, f"C{len(colours)}")
        if r["medium"] == "granular":  # the grains' tip velocity is noisy: a running mean
            k = max(1, len(v) // 40)
            v = np.convolve(np.nan_to_num(v), np.ones(k) / k, mode="same")
        ax.plot(t, v, "-" if r["medium"] == "liquid" else "--", color=col, linewidth=1,
                label=f"{r['medium']}, L_G = {L * 1e3:.0f} mm")
        srcs.append(path)
    if not srcs:
        plt.close(fig)
        return
    U0 = next((fnum(r["U0_m_per_s"]) for r in rows if fnum(r["drop_height_m"]) == H
               and fnum(r["U0_m_per_s"])), math.sqrt(2 * 9.81 * H))
    tw = 10e-3 * U0 / 7.1e-3
    ax.axvline(tw, color="k", linestyle=":", linewidth=1, label="matched window (10 ms)")
    ax.set_xlim(0, 1.3 * tw)
    ax.set_xlabel(r"$t\,U_0 / R_T$")
    ax.set_ylabel("tip velocity relative to the tube / U0")
    ax.legend(fontsize=6)
    save(fig, out, "fig_tip_history", captions,
         f"Tip velocity relative to the tube / U0 against the dimensionless time t U0 / R_T, "
         f"H = {H * 1e3:.0f} mm, seed 0: liquid (solid, the free-surface apex) and granular "
         f"(dashed, the mean vertical velocity of the tip grains, running mean over 1/40 of the "
         f"record); dotted: the paper's 10 ms in the 14.2 mm tube.", srcs)


def fig5(study, out, captions):
    files = sorted(glob.glob(os.path.join(study, "field_comparison_LG*.csv")))
    if not files:
        return None
    path = files[0]
    with open(path) as f:
        header = f.readline().strip("# \n")
    rows = read_csv(path)
    xi = np.array([fnum(r["xi_r_over_R"]) for r in rows])
    ze = np.array([fnum(r["zeta_depth_over_R"]) for r in rows])
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 4.2), sharey=True, layout="constrained")
    for ax, (kr, kz, title) in zip(
            axes, (("dem_vr_over_U0", "dem_vz_over_U0", "DEM, coarse-grained"),
                   ("liquid_vr_over_U0", "liquid_vz_over_U0", "potential flow (pressure impulse)"))):
        vr = np.array([fnum(r[kr]) if fnum(r[kr]) is not None else np.nan for r in rows])
        vz = np.array([fnum(r[kz]) if fnum(r[kz]) is not None else np.nan for r in rows])
        sp = np.hypot(vr, vz)
        sc = ax.scatter(xi, -ze, c=sp, s=14, cmap="viridis", vmin=0, vmax=2.2, marker="s")
        ok = np.isfinite(vr) & np.isfinite(vz)
        ax.quiver(xi[ok], -ze[ok], vr[ok], vz[ok], angles="xy", scale=25, width=0.004)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("r / R")
        ax.set_xlim(0, 1)
    axes[0].set_ylabel("height above the contact line / R")
    fig.colorbar(sc, ax=axes, label="|v| / U0 (pre-impact frame)", shrink=0.8)
    save(fig, out, "fig5", captions,
         "Velocity right after the stop in the pre-impact frame, / U0: coarse-grained DEM grains "
         "(left) and the pressure-impulse potential flow (right) on the same grid in tube radii. "
         + header, [path])
    return path


def fig6(rows, out, captions):
    groups = {}
    for r in rows:
        if r["medium"] != "granular" or r["status"] != "ok":
            continue
        U0 = fnum(r["U0_m_per_s"])
        v = fnum(r["vjet_over_U0"])
        if U0 is None or v is None:
            continue
        groups.setdefault(fnum(r["fill_height_m"]), []).append((U0, v * U0, r["run"]))
    if not groups:
        return
    fig, ax = plt.subplots(figsize=(5, 3.8))
    srcs = []
    umax = 0
    for L, pts in sorted(groups.items()):
        pts.sort()
        srcs += [p[2] for p in pts]
        U = [p[0] for p in pts]
        umax = max(umax, max(U))
        ax.plot(U, [p[1] for p in pts], "s-", label=f"L_G = {L * 1e3:.0f} mm")
    uu = np.linspace(0, umax * 1.05, 10)
    ax.plot(uu, ALPHA_PAPER * uu, "k--", linewidth=1, label=r"$1.95\,U_0$")
    ax.set_xlabel(r"$U_0$ [m/s]")
    ax.set_ylabel(r"$V_{jet}$ [m/s] (relative to the tube)")
    ax.legend(fontsize=7)
    save(fig, out, "fig6", captions,
         "DEM: V_jet against U0 for several fill heights (paper Fig. 6).", srcs)


def granular_runs(study, rows):
    return [r for r in rows if r["medium"] == "granular" and r["status"] == "ok"]


def fig7(study, rows, out, captions):
    runs = [r for r in granular_runs(study, rows) if r["repeat"] in ("0", "0.0")]
    if not runs:
        return
    r = max(runs, key=lambda r: fnum(r["fill_height_m"]) or 0)
    path = os.path.join(study, "runs", r["run"], "force_profile.csv")
    if not os.path.exists(path):
        return
    d = read_csv(path)
    t = np.array([fnum(x["t_s"]) for x in d])
    z = np.array([fnum(x["z_m"]) for x in d])
    f = np.array([fnum(x["mean_force_N"]) for x in d])
    ts, zs, grid = grid_of_columns(t, z, f)
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    ext = [ts[0] * 1e6, ts[-1] * 1e6, zs[0] * 1e3, zs[-1] * 1e3]
    im = ax.imshow(np.log10(np.maximum(grid, 1e-30)), origin="lower", aspect="auto", extent=ext,
                   cmap="inferno", vmin=np.nanpercentile(np.log10(np.maximum(grid, 1e-30)), 20))
    fig.colorbar(im, ax=ax, label=r"log$_{10}$ slab-mean |F| [N]")
    ax.set_xlabel(r"t after the stop [$\mu$s]")
    ax.set_ylabel("z in the DEM tube [mm]")
    save(fig, out, "fig7", captions,
         f"Force propagation map: plane-averaged contact-force magnitude |F|(z, t) on horizontal "
         f"slabs after the stop (paper Fig. 7), run {r['run']}.", [path])


def fig8(study, rows, out, captions):
    runs = [r for r in granular_runs(study, rows) if r["repeat"] in ("0", "0.0")]
    if not runs:
        return
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.6))
    srcs = []
    for r in sorted(runs, key=lambda r: (fnum(r["fill_height_m"]), fnum(r["drop_height_m"]))):
        path = os.path.join(study, "runs", r["run"], "impulse.csv")
        if not os.path.exists(path):
            continue
        d = read_csv(path)
        z = np.array([fnum(x["z_m"]) for x in d])
        I = np.array([fnum(x["impulse_N_s"]) for x in d])
        if len(I) == 0 or not np.isfinite(I[0]) or I[0] <= 0:
            continue
        fill = fnum(r["dem_fill_height_m"]) or z.max()
        axes[0].plot((fill - z) / fill, I / I[0], ".-",
                     label=f"L_G = {fnum(r['fill_height_m']) * 1e3:.0f} mm, "
                           f"H = {fnum(r['drop_height_m']) * 1e3:.0f} mm")
        srcs.append(path)
    axes[0].set_xlabel("depth below the fill height / fill height")
    axes[0].set_ylabel(r"$I(z) / I_b$")
    axes[0].legend(fontsize=6)
    by = {}
    for r in runs:
        v = fnum(r["impulse_ratio_meniscus_over_bottom"])
        if v is not None:
            by.setdefault(fnum(r["drop_height_m"]), []).append((fnum(r["fill_height_m"]), v))
    for H, pts in sorted(by.items()):
        pts.sort()
        axes[1].plot([p[0] * 1e3 for p in pts], [p[1] for p in pts], "s-",
                     label=f"H = {H * 1e3:.0f} mm")
    axes[1].set_xlabel(r"$L_G$ [mm]")
    axes[1].set_ylabel(r"$I_m / I_b$")
    axes[1].legend(fontsize=7)
    save(fig, out, "fig8", captions,
         "Impulse carried up the pile: I(z)/I_b against depth (left) and the impulse reaching "
         "the meniscus, I_m/I_b, against L_G (right; paper Fig. 8).", srcs)


def fig_liquid_ca(rows, out, captions):
    pts = [r for r in rows if r["medium"] in ("liquid", "liquid_cavitation") and reported(r)
           and fnum(r["vjet_over_U0"]) is not None]
    if not pts:
        return
    has_cav = any(r["medium"] == "liquid_cavitation" for r in pts)
    fig, ax = plt.subplots(figsize=(5, 3.6))
    by = {}
    for r in pts:
        by.setdefault((r["medium"], fnum(r["drop_height_m"])), []).append(
            (fnum(r["fill_height_m"]), fnum(r["vjet_over_U0"]), fnum(r["cavitation_number"])))
    for (medium, H), p in sorted(by.items()):
        p.sort()
        cav = medium == "liquid_cavitation"
        ax.plot([x[0] * 1e3 for x in p], [x[1] for x in p], "s-" if cav else "o--",
                markerfacecolor=None if cav else "none",
                label=f"H = {H * 1e3:.0f} mm, " + ("with cavitation" if cav else "incompressible"))
        for L, v, ca in p:
            if ca is not None and ca < 1:
                ax.plot(L * 1e3, v, "x", color="r", markersize=9)
            if ca is not None and (cav or not has_cav):
                ax.annotate(f"Ca={ca:.2g}", (L * 1e3, v), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")
    ax.axhline(ALPHA_PAPER, color="k", linestyle="--", linewidth=1)
    ax.set_xlabel(r"$L_G$ [mm]")
    ax.set_ylabel(r"liquid $V_{jet}/U_0$")
    ax.legend(fontsize=6)
    save(fig, out, "fig_liquid_cavitation", captions,
         "Liquid V_jet/U0 against L_G with the cavitation number Ca = (p_r - p_v)/(rho a L_G) "
         "of each run (red crosses: Ca < 1, cavitation expected). "
         + ("Squares: the jet driven by the cavitating bottom history (impact deceleration of "
            "impact.model plus the column-separation cavity as a piston, liquid/cavitation); "
            "circles: the impulsive, incompressible stop." if has_cav else
            "The jet model is the incompressible impulsive stop (no comparison."
            "liquid_cavitation_case); Ca only marks where the paper saw the rise."),
         [r["run"] for r in pts])


def fig_error_runtime(converge_dirs, out, captions):
    tables = []
    for d in converge_dirs:
        for path in sorted(glob.glob(os.path.join(d, "*.csv"))):
            rows = read_csv(path)
            if not rows:
                continue
            cols = rows[0].keys()
            err = [c for c in cols if c.startswith("error") or c.startswith("err_")]
            tim = [c for c in cols if c in ("run_s", "assembly_s", "solve_s")]  # run time only
            if err and tim:
                tables.append((path, rows, err[0], tim))
    if not tables:
        return
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for path, rows, ecol, tcols in tables:
        groups = {}
        for r in rows:
            e = fnum(r[ecol])
            t = sum(fnum(r[c]) or 0 for c in tcols)
            if e is None or e <= 0 or t <= 0:
                continue
            key = r.get("order", r.get("element_order", ""))
            groups.setdefault(key, []).append((t, e))
        for k, p in sorted(groups.items()):
            p.sort()
            ax.loglog([x[0] for x in p], [x[1] for x in p], "o-",
                      label=f"{os.path.basename(os.path.dirname(path))} {ecol} "
                            + (f"P{k}" if k else ""))
    ax.set_xlabel("run time [s]")
    ax.set_ylabel("error")
    ax.legend(fontsize=6)
    save(fig, out, "fig_error_runtime", captions,
         "Error against run time under refinement (focusjet converge) for each solver with a "
         "convergence study.", [t[0] for t in tables])


def xdmf_times(path):
    import re
    try:
        with open(path) as f:
            return [float(v) for v in re.findall(r'<Time Value="([^"]+)"', f.read())]
    except OSError:
        return []


SEQ_MS = (-3, 0, 3, 9, 15, 21, 27)  # the paper's Figs. 2 and 4 [ms]


def sequence_ms(study):
    """The frame times of the study (comparison.sequence_times_s in its resolved case) [ms]."""
    try:
        with open(os.path.join(study, "case.resolved.toml"), "rb") as f:
            t = tomllib.load(f).get("comparison", {}).get("sequence_times_s")
        if t:
            return tuple(sorted(float(v) * 1e3 for v in t))
    except (OSError, ValueError):
        pass
    return SEQ_MS


def sequence_rows(rows, medium):
    """The dedicated sequence runs of `medium` (comparison.sequence_*) when the study has them,
    otherwise the study's own runs of that medium (their frames end with the V_jet window)."""
    seq = [r for r in rows if r["medium"] == medium + "_sequence" and reported(r)]
    own = [r for r in rows if r["medium"] == medium and reported(r)]
    runs = seq if seq else own
    runs.sort(key=lambda r: (fnum(r["fill_height_m"]), fnum(r["drop_height_m"])))
    return runs, bool(seq)


def beyond(ax, t_end, reason):
    txt = "beyond\nthe run"
    if t_end is not None:
        txt += f"\n(ends {t_end * 1e3:.1f} ms" + (f",\n{reason})" if reason else ")")
    ax.text(0.5, 0.5, txt, ha="center", va="center", fontsize=5.5, transform=ax.transAxes)
    ax.set_xticks([])
    ax.set_yticks([])


def fig2_liquid_sequence(study, rows, out, captions):
    """Simulated counterpart of the paper's Fig. 2: the liquid interface at t = -3 ... 27 ms."""
    runs, dedicated = sequence_rows(rows, "liquid")
    if not runs:
        return
    seq = sequence_ms(study) if dedicated else SEQ_MS
    fig, axes = plt.subplots(len(runs), len(seq), figsize=(1.3 * len(seq), 3.4 * len(runs)),
                             squeeze=False, sharey="row")
    srcs = []
    for i, r in enumerate(runs):
        d = os.path.join(study, "runs", r["run"])
        times = xdmf_times(os.path.join(d, "interface.xdmf"))
        summ = load_summary(d)
        t_end = fnum(summ.get("t_end_s"))
        reason = summ.get("stop_reason", "")
        if reason in ("measurement_time", "reached_measurement_time"):
            reason = ""
        try:
            h5 = h5py.File(os.path.join(d, "interface.h5"), "r")
        except OSError:
            continue
        srcs.append(r["run"])
        R = 0.5 * 14.2
        profs = {}
        for k, tms in enumerate(seq):
            t = max(tms, 0) * 1e-3  # before the stop the meniscus is the static one (frame 0)
            if times and t <= times[-1] + 0.5 * (times[1] - times[0] if len(times) > 1 else 0):
                j = int(np.argmin([abs(x - t) for x in times]))
                profs[k] = h5[f"frame_{j}/profile_r_z_ur_uz"][:] * 1e3
                R = profs[k][-1, 0]  # the profile runs from the axis to the wall
        ztop = max([p[:, 1].max() for p in profs.values()] + [1.0]) * 1.05
        for k, tms in enumerate(seq):
            ax = axes[i][k]
            ax.set_xticks([])
            if k not in profs:
                beyond(ax, t_end if t_end is not None else (times[-1] if times else None),
                       reason.split(":")[0])
                ax.set_xlim(-1.15 * R, 1.15 * R)  # the same panel shape as the drawn frames
                ax.set_ylim(0, ztop)
                ax.set_aspect("equal")
            else:
                rr, zz = profs[k][:, 0], profs[k][:, 1]
                # the liquid: between the interface (axis -> wall), the wall and the bottom z = 0
                for sgn in (1, -1):
                    ax.fill(np.r_[sgn * rr, sgn * R, 0], np.r_[zz, 0, 0], color="#9ecae1", lw=0)
                    ax.plot(sgn * rr, zz, "k-", lw=0.6)
                    ax.plot([sgn * R, sgn * R], [0, ztop], color="0.4", lw=0.8)  # tube wall
                ax.set_xlim(-1.15 * R, 1.15 * R)
                ax.set_ylim(0, ztop)
                ax.set_aspect("equal")
            if i == 0:
                ax.set_title(f"{tms:g} ms", fontsize=7)
        axes[i][0].set_ylabel(f"L_G={fnum(r['fill_height_m']) * 1e3:.0f}, "
                              f"H={fnum(r['drop_height_m']) * 1e3:.0f} mm\nz [mm]", fontsize=6)
        h5.close()
    save(fig, out, "fig2_liquid_sequence", captions,
         "Simulated counterpart of the paper's Fig. 2: the liquid interface (tube frame) at "
         + ", ".join(f"{v:g}" for v in (sequence_ms(study) if dedicated else SEQ_MS))
         + " ms after the stop (before the stop: the static meniscus, "
         "the spherical cap of zero effective gravity in free fall); panels past the end of a run "
         "give its end time and stop reason"
         + (" (dedicated sequence runs, comparison.sequence_*)." if dedicated else
            " (the study's V_jet runs, which end at jet.measurement_time_s)."), srcs)


def fig4_granular_sequence(study, rows, out, captions):
    """Simulated counterpart of the paper's Fig. 4: grains in a slice through the axis."""
    runs, dedicated = sequence_rows(rows, "granular")
    runs = [r for r in runs if glob.glob(os.path.join(study, "runs", r["run"], "grains_*.h5"))]
    if not runs:
        return
    snaps_of = {}
    for r in runs:
        snaps = []
        for p in sorted(glob.glob(os.path.join(study, "runs", r["run"], "grains_*.h5"))):
            with h5py.File(p, "r") as f:
                snaps.append((float(f.attrs.get("time_s", np.nan)), p))
        snaps.sort()
        snaps_of[r["run"]] = snaps
    seq = sequence_ms(study) if dedicated else SEQ_MS
    if dedicated:  # the requested frame times; before the stop: the prepared bed at rest
        ncol = len(seq)
    else:
        ncol = min(max(len(v) for v in snaps_of.values()), 7)
    fig, axes = plt.subplots(len(runs), ncol, figsize=(1.5 * ncol, 2.4 * len(runs)), squeeze=False)
    srcs = []
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle
    for i, r in enumerate(runs):
        snaps = snaps_of[r["run"]]
        summ = load_summary(os.path.join(study, "runs", r["run"]))
        d = fnum(r["particle_diameter_m"])
        U0 = fnum(r["U0_m_per_s"]) or 1
        if dedicated:
            pick = []
            for tms in seq:
                t = max(tms, 0) * 1e-3
                k = int(np.argmin([abs(x - t) for x, _ in snaps]))
                # within half a snapshot spacing of the last snapshot, else past the run
                half = 0.5 * (snaps[1][0] - snaps[0][0]) if len(snaps) > 1 else 0.0
                ok = t <= snaps[-1][0] + half + 1e-12
                pick.append((tms * 1e-3, snaps[k][1] if ok else None, tms < 0))
        else:
            pick = [(snaps[int(round(k * (len(snaps) - 1) / max(1, ncol - 1)))] + (False,))
                    for k in range(ncol)]
        row_top = 0.0
        for k, (t, p, before) in enumerate(pick):
            ax = axes[i][k]
            ax.set_title(f"{t * 1e3:.3g} ms", fontsize=7)
            if p is None:
                beyond(ax, fnum(summ.get("measurement_time_s")) or (snaps[-1][0] if snaps else None),
                       "")
                continue
            with h5py.File(p, "r") as f:
                x = f["position_m"][:]
                v = f["velocity_m_per_s"][:]
            sl = np.abs(x[:, 1]) < 0.5 * d
            # before the stop every grain falls with the tube: at rest in the tube frame
            sp = np.zeros(int(sl.sum())) if before else np.linalg.norm(v[sl], axis=1) / U0
            pc = PatchCollection([Circle((a * 1e3, b * 1e3), 0.5 * d * 1e3)
                                  for a, b in zip(x[sl, 0], x[sl, 2])], cmap="viridis",
                                 linewidths=0)
            pc.set_array(sp)
            pc.set_clim(0, 1.5)
            ax.add_collection(pc)
            if sl.any():
                ax.set_xlim(x[sl, 0].min() * 1e3 - d * 1e3, x[sl, 0].max() * 1e3 + d * 1e3)
                row_top = max(row_top, x[sl, 2].max() * 1e3 + d * 1e3)
            ax.set_aspect("equal")
            ax.set_xticks([])
            srcs.append(p)
        for ax in axes[i]:  # one height scale per row, as in the paper's sequences
            if ax.collections:
                ax.set_ylim(0, row_top)
        axes[i][0].set_ylabel(f"L_G={fnum(r['fill_height_m']) * 1e3:.0f}, "
                              f"H={fnum(r['drop_height_m']) * 1e3:.0f} mm\nz [mm]", fontsize=6)
    save(fig, out, "fig4_granular_sequence", captions,
         "Simulated counterpart of the paper's Fig. 4: grains within half a diameter of a plane "
         "through the axis (scaled DEM tube, tube frame), coloured by speed / U0 (0 to 1.5)"
         + (", at t = " + ", ".join(f"{v:g}" for v in seq)
            + " ms (dedicated sequence runs, comparison.sequence_*; "
            "before the stop: the prepared bed, at rest in the falling tube; panels past the end "
            "of a run say so)." if dedicated else
            ", at the snapshot times of each run (the study's V_jet runs; set "
            "comparison.sequence_* for the paper's frame times)."), srcs)


def fig_contact_angle(theta_dir, out, captions):
    """The liquid's V_jet/U0 against the contact angle of the meniscus."""
    if not theta_dir or not os.path.isdir(theta_dir):
        return
    import re
    pts = []
    for d in sorted(glob.glob(os.path.join(theta_dir, "theta*"))):
        m = re.match(r"theta([0-9.]+)_", os.path.basename(d))
        s = load_summary(d)
        if not m or s.get("status") != "ok":
            continue
        pts.append((float(m.group(1)), s.get("vjet_over_U0"), s.get("apex_velocity_over_U0"),
                    os.path.basename(d), s.get("wall_time_s", 0)))
    if not pts:
        return
    pts.sort()
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", markerfacecolor="none",
            label=r"$V_{jet}/U_0$ (tube frame, Eq. 2)")
    ax.plot([p[0] for p in pts], [p[2] for p in pts], "s--", markerfacecolor="none",
            label="apex velocity after the stop / U0 (pre-impact frame)")
    ax.axhline(ALPHA_PAPER, color="k", linestyle=":", linewidth=1)
    ax.set_xlabel(r"contact angle $\theta$ [deg] (0 = hemisphere, 90 = flat)")
    ax.set_ylabel("/ U0")
    ax.legend(fontsize=7)
    save(fig, out, "fig_liquid_contact_angle", captions,
         "Liquid: V_jet/U0 and the apex velocity right after the stop against the contact angle "
         "of the meniscus (spherical cap), at the study's middle L_G and first H.",
         [p[3] for p in pts])
    return pts


PAPER_SIZE_MIN_GRAINS = 9000     # the paper's DEM: ~10k grains and more
PAPER_SIZE_MIN_ACROSS = 19.5     # the paper's DEM tube: 20 grains across
DT_ERROR_MAX = 0.02              # a verdict needs the time-step error of V_jet/U0 below 2 %
GRANULAR_BAND = 0.3              # "V_jet/U0 ~ 2": the paper's scatter, +-0.3
LIQUID_BAND = 0.1                # "alpha ~ 1.95": +-0.1


def paper_size(r):
    n, D, d = (fnum(r.get("dem_n_particles")), fnum(r.get("dem_tube_diameter_m")),
               fnum(r.get("particle_diameter_m")))
    return (n is not None and D and d and n >= PAPER_SIZE_MIN_GRAINS
            and D / d >= PAPER_SIZE_MIN_ACROSS)


def run_dt_fraction(study, run):
    """granular_jet.dt_rayleigh_fraction of a run, from its case.resolved.toml (None if absent)."""
    import re
    try:
        with open(os.path.join(study, "runs", run, "case.resolved.toml")) as f:
            text = f.read()
    except OSError:
        return None
    sec = text.split("[granular_jet]", 1)
    m = re.search(r"^\s*#?\s*dt_rayleigh_fraction\s*=\s*([-+0-9.eE]+)", sec[-1], re.M)
    return float(m.group(1)) if m else None


def dem_dt_error(study, gra, converge_dirs):
    """(relative time-step error of V_jet/U0 at the runs' dt, dt fraction, source) from the
    granular.jet convergence study; (None, None, reason) when there is none."""
    fr = {run_dt_fraction(study, r["run"]) for r in gra}
    fr.discard(None)
    if len(fr) != 1:
        return None, None, "the runs' time step is unknown or not one value"
    f = fr.pop()
    for d in converge_dirs:
        path = os.path.join(d, "converge.csv")
        if not os.path.exists(path):
            continue
        rows = read_csv(path)
        if not rows or "impulse_ratio_meniscus_over_bottom" not in rows[0]:
            continue  # not the granular jet's study
        for r in rows:
            if fnum(r["dt_over_rayleigh_time"]) and abs(fnum(r["dt_over_rayleigh_time"]) - f) < 1e-9:
                return fnum(r["err_vjet_rel"]), f, os.path.basename(d)
    return None, f, "no granular.jet convergence study at the runs' dt"


def verdict_diff(d, se, want_positive=True):
    """pass / FAIL / n/a for a difference d of means with standard error se (2 se needed)."""
    if d is None or se is None:
        return "n/a"
    if abs(d) <= 2 * se:
        return "n/a"
    return "pass" if (d > 0) == want_positive else "FAIL"


def fmt_stat(st):
    m, sd, n, se = st
    return "no run" if m is None else f"{m:.3f} +- {sd:.3f} (n = {n}, se {se:.3f})"


def granular_groups(gra, key="vjet_over_U0_matched"):
    """{(H, d): {L: stats}} of a granular summary key over the seeds."""
    g = {}
    for r in gra:
        g.setdefault((fnum(r["drop_height_m"]), fnum(r["particle_diameter_m"])), {}).setdefault(
            fnum(r["fill_height_m"]), []).append(fnum(r.get(key)))
    return {k: {L: stats(v) for L, v in by.items()} for k, by in g.items()}


def claim_liquid_alpha(rows):
    """alpha ~ 1.95 at every drop height: each H's mean over 20 < L_G <= 60 mm within the band."""
    c = "liquid alpha ~ 1.95 for 20 < L_G <= 60 mm"
    by_H = {}
    for m, H, L, v, _, note in liquid_points(rows):
        if m == "liquid" and 0.020 < L <= 0.060:
            by_H.setdefault(H, []).append((L, v, note))
    if not by_H:
        return (c, "no run", "n/a")
    parts, ok = [], True
    for H, pts in sorted(by_H.items()):
        a = float(np.mean([v for _, v, _ in pts]))
        ok = ok and abs(a - ALPHA_PAPER) <= LIQUID_BAND
        parts.append(f"H = {H * 1e3:.0f} mm: mean {a:.3f} ("
                     + ", ".join(f"{v:.3f} at {L * 1e3:.0f} mm{n}" for L, v, n in sorted(pts))
                     + ")")
    return (c, "V_jet/U0 over the matched window (10 ms), impulsive: " + "; ".join(parts)
            + f" (band 1.95 +- {LIQUID_BAND})", "pass" if ok else "FAIL")


def claim_granular_two(groups, gate):
    c = "granular V_jet/U0 ~ 2 at L_G <= 50 mm"
    if gate:
        return (c, gate, "n/a")
    parts, verdicts = [], []
    for (H, d), by in sorted(groups.items()):
        for L, st in sorted(by.items()):
            if L > 0.050 or st[2] < 3:
                continue
            m, _, _, se = st
            parts.append(f"H = {H * 1e3:.0f} mm, L_G = {L * 1e3:.0f} mm: {fmt_stat(st)}")
            dev = abs(m - 2.0)
            verdicts.append("pass" if dev + 2 * se <= GRANULAR_BAND else
                            "FAIL" if dev - 2 * se > GRANULAR_BAND else "n/a")
    if not verdicts:
        return (c, "no point with 3 seeds at L_G <= 50 mm", "n/a")
    v = "FAIL" if "FAIL" in verdicts else "pass" if all(x == "pass" for x in verdicts) else "n/a"
    why = ("; why: the dry DEM bed dissipates most of the impact energy within the window, all of "
           "it at the glass modulus (63 GPa), and its ~1 U0 at the paper's softened 630 MPa holds "
           "the bed's elastic rebound; no factor measured (grains across the tube, contact "
           "parameters, packing, crater, preparation) reaches ~2: docs/granular_jet.md, 'What sets "
           "the granular V_jet/U0'" if v == "FAIL" else "")
    return (c, "; ".join(parts) + f" (band 2 +- {GRANULAR_BAND})" + why, v)


def claim_granular_falls(groups, gate):
    c = "granular V_jet/U0 falls past ~50 mm"
    if gate:
        return (c, gate, "n/a")
    parts, verdicts = [], []
    for (H, d), by in sorted(groups.items()):
        lo = [L for L in by if L <= 0.050 and by[L][2] >= 3]
        hi = [L for L in by if L > 0.050 and by[L][2] >= 3]
        if not lo or not hi:
            continue
        a, b = by[max(lo)], by[max(hi)]
        diff, se = a[0] - b[0], math.hypot(a[3], b[3])
        parts.append(f"H = {H * 1e3:.0f} mm: {a[0]:.3f} at {max(lo) * 1e3:.0f} mm -> {b[0]:.3f} "
                     f"at {max(hi) * 1e3:.0f} mm (difference {diff:+.3f}, 2 se = {2 * se:.3f})")
        verdicts.append(verdict_diff(diff, se))
    if not verdicts:
        return (c, "no pair of points with 3 seeds on both sides of 50 mm", "n/a")
    v = "FAIL" if "FAIL" in verdicts else "pass" if all(x == "pass" for x in verdicts) else "n/a"
    return (c, "; ".join(parts), v)


def claim_grain_size(gra, gate):
    c = "jet slower for 45 um than 70 um at large L_G"
    ds = sorted({fnum(r["particle_diameter_m"]) for r in gra})
    if gate:
        return (c, gate, "n/a")
    if len(ds) < 2:
        return (c, "one grain size only (figures_full runs both)", "n/a")
    st = {d: stats([vjet_matched(r) for r in gra if fnum(r["particle_diameter_m"]) == d
                    and fnum(r["fill_height_m"]) > 0.05]) for d in ds}
    a, b = st[ds[0]], st[ds[-1]]
    if a[0] is None or b[0] is None or min(a[2], b[2]) < 3:
        return (c, "fewer than 3 seeds per grain size above 50 mm", "n/a")
    # the paper: "the lower velocities observed for 45 um particles compared with 70 um"
    return (c, f"d = {ds[0] * 1e6:.0f} um: {fmt_stat(a)}; d = {ds[-1] * 1e6:.0f} um: "
            f"{fmt_stat(b)}", verdict_diff(b[0] - a[0], math.hypot(a[3], b[3])))


IMPACT_MODEL_NAME = {"hertz": "the Hertz contact of the tube and contents as one rigid mass",
                     "tube": "the tube's own impact (Hertz in series with its bottom shell, "
                             "coupled to the liquid column)",
                     "pulse": "a prescribed half-sine pulse", "table": "a tabulated a(t)"}


def run_impact_model(study, run):
    """impact.model of a run, from its case.resolved.toml (None if absent)."""
    try:
        with open(os.path.join(study, "runs", run, "case.resolved.toml"), "rb") as f:
            return tomllib.load(f).get("impact", {}).get("model")
    except (OSError, tomllib.TOMLDecodeError):
        return None


def why_ca_below_one(study, cav, lo):
    """The cause of Ca < 1 at L_G <= 60 mm in numbers: the pulse each run's impact model gives,
    the fill at which Ca = 1 falls with it (Ca ~ 1 / (tau L_G) at a given U0), and the pulse that
    would put Ca = 1 at the longest fill at or below 60 mm; '' if a number is missing."""
    shortest = min(lo, key=lambda r: fnum(r["fill_height_m"]))
    longest = max(lo, key=lambda r: fnum(r["fill_height_m"]))
    tau = fnum(shortest.get("forcing_impact_duration_s"))
    ca_s, ca_l = fnum(shortest.get("cavitation_number")), fnum(longest.get("cavitation_number"))
    tau_l = fnum(longest.get("forcing_impact_duration_s"))
    if not (tau and ca_s and ca_l and tau_l):
        return ""
    models = sorted({m for m in (run_impact_model(study, r["run"]) for r in cav) if m})
    model = " / ".join(IMPACT_MODEL_NAME.get(m, m) for m in models) or "its impact model"
    return (f"; Ca < 1 already at L_G <= 60 mm ({min(fnum(r['cavitation_number']) for r in lo):.2g}):"
            f" with {model} the pulse lasts {tau * 1e6:.0f} us at "
            f"{fnum(shortest['fill_height_m']) * 1e3:.0f} mm, so Ca = 1 falls near L_G = "
            f"{ca_s * fnum(shortest['fill_height_m']) * 1e3:.0f} mm; Ca = 1 at "
            f"{fnum(longest['fill_height_m']) * 1e3:.0f} mm would need a pulse of "
            f"{tau_l / ca_l * 1e3:.2f} ms (docs/cavitation.md, 'The impact from the tube itself')")


def claim_liquid_rise(study, rows):
    c = "liquid rise past ~60 mm with Ca < 1"
    cav = [r for r in rows if r["medium"] == "liquid_cavitation" and reported(r)
           and vjet_matched(r) is not None]
    if not cav:
        return (c, "no cavitating liquid run", "n/a")
    lo = [r for r in cav if 0.020 < fnum(r["fill_height_m"]) <= 0.060]
    up = [r for r in cav if fnum(r["fill_height_m"]) > 0.060]
    if not lo or not up:
        return (c, "no cavitating run on both sides of 60 mm", "n/a")
    def ratio(r):
        inc = fnum(r.get("vjet_over_U0_incompressible_same_window"))
        return vjet_matched(r) / inc if inc else None
    txt = "; ".join(
        f"L_G = {fnum(r['fill_height_m']) * 1e3:.0f} mm, H = {fnum(r['drop_height_m']) * 1e3:.0f}"
        f" mm: {vjet_matched(r):.3f}{window_note(r)}, x{ratio(r) or float('nan'):.3f} the "
        f"incompressible run, Ca = {fnum(r['cavitation_number']) or float('nan'):.2g}"
        for r in sorted(cav, key=lambda r: (fnum(r["drop_height_m"]), fnum(r["fill_height_m"]))))
    rise = np.mean([vjet_matched(r) for r in up]) > np.mean([vjet_matched(r) for r in lo]) + 0.05
    ca_lo = [fnum(r["cavitation_number"]) for r in lo if fnum(r["cavitation_number"]) is not None]
    if not rise:
        return (c, txt, "FAIL")
    if ca_lo and min(ca_lo) < 1.0:
        why = why_ca_below_one(study, cav, [r for r in lo if fnum(r["cavitation_number"])])
        return (c, txt + why, "explained" if why else "FAIL")
    return (c, txt, "pass")


def claim_impulse_ratio(groups, gate):
    c = "I_m/I_b falls with depth"
    if gate:
        return (c, gate, "n/a")
    parts, verdicts = [], []
    for (H, d), by in sorted(groups.items()):
        Ls = sorted(L for L in by if by[L][2] >= 3)
        if len(Ls) < 2:
            continue
        a, b = by[Ls[0]], by[Ls[-1]]
        parts.append(f"H = {H * 1e3:.0f} mm: {fmt_stat(a)} at {Ls[0] * 1e3:.0f} mm -> "
                     f"{fmt_stat(b)} at {Ls[-1] * 1e3:.0f} mm")
        verdicts.append(verdict_diff(a[0] - b[0], math.hypot(a[3], b[3])))
    if not verdicts:
        return (c, "fewer than two L_G with 3 seeds", "n/a")
    v = "FAIL" if "FAIL" in verdicts else "pass" if all(x == "pass" for x in verdicts) else "n/a"
    return (c, "; ".join(parts), v)


def claim_flat(rows, gra, gate):
    c = "a flat granular surface gives no jet"
    if gate:
        return (c, gate, "n/a")
    flat = [r for r in rows if r["medium"] == "granular_flat" and r["status"] == "ok"
            and paper_size(r)]
    if not flat:
        return (c, "no flat-surface run at the paper's size", "n/a")
    f0 = flat[0]
    twins = [r for r in gra if r["fill_height_m"] == f0["fill_height_m"]
             and r["drop_height_m"] == f0["drop_height_m"]
             and r["particle_diameter_m"] == f0["particle_diameter_m"]
             and any(r["run"] == "granular" + f["run"][len("granular_flat"):] for f in flat)]
    fs_, cs = stats([vjet_matched(r) for r in flat]), stats([vjet_matched(r) for r in twins])
    if min(fs_[2], cs[2]) < 3:
        return (c, f"flat {fmt_stat(fs_)} against curved {fmt_stat(cs)}: fewer than 3 seeds",
                "n/a")
    txt = (f"flat {fmt_stat(fs_)} against curved {fmt_stat(cs)} (same packings, L_G = "
           f"{fnum(f0['fill_height_m']) * 1e3:.0f} mm, H = {fnum(f0['drop_height_m']) * 1e3:.0f} mm)")
    v = verdict_diff(cs[0] - fs_[0], math.hypot(cs[3], fs_[3]))
    if v == "pass" and not fs_[0] < 0.5 * cs[0]:
        v = "FAIL"  # a flat jet of more than half the curved one is a jet
    return (c, txt, v)


def claims(study, rows, converge_dirs):
    """The paper's claims against the study: (claim, focusjet's numbers, verdict) with verdict
    pass, FAIL, explained (a FAIL whose measured cause is named, with its number) or n/a (the
    runs cannot decide: the reason is given). Granular verdicts use only runs at the paper's size
    (>= 9000 grains, 20 grains across) whose time-step error is below 2 %, at least 3 seeds per
    point, and a difference counts only above twice its standard error."""
    gra_all = [r for r in rows if r["medium"] == "granular" and r["status"] == "ok"]
    gra = [r for r in gra_all if paper_size(r) and vjet_matched(r) is not None]
    gate = ""
    if not gra:
        gate = (f"no granular run at the paper's size (>= {PAPER_SIZE_MIN_GRAINS} grains, 20 "
                f"grains across) with a matched-window V_jet")
    else:
        err, f, src = dem_dt_error(study, gra, converge_dirs)
        if err is None:
            gate = f"time-step error unknown: {src}"
        elif err >= DT_ERROR_MAX:
            gate = (f"time-step error {err * 100:.1f} % at dt = {f:g} T_R ({src}), above "
                    f"{DT_ERROR_MAX * 100:.0f} %")
    groups = granular_groups(gra)
    gas = [r for r in rows if r["medium"] == "granular_gas" and r["status"] == "ok"
           and paper_size(r) and vjet_matched(r) is not None]
    with_gas = []
    if gas:  # the same claims on the same packings with the pore gas (the same time-step gate)
        ggroups = granular_groups(gas)
        for c, v, verdict in (claim_granular_two(ggroups, gate),
                              claim_granular_falls(ggroups, gate), claim_grain_size(gas, gate)):
            with_gas.append((c + ", with the pore gas", v, verdict))
    return [claim_liquid_alpha(rows),
            claim_granular_two(groups, gate),
            claim_granular_falls(groups, gate),
            claim_grain_size(gra, gate),
            claim_liquid_rise(study, rows),
            claim_impulse_ratio(granular_groups(gra, "impulse_ratio_meniscus_over_bottom"), gate),
            claim_flat(rows, gra, gate)] + with_gas


def matched_table(rows):
    """Markdown table: V_jet/U0 over the matched window of both media at every L_G and H."""
    cols, cells = [], {}
    for m, H, L, v, _, note in liquid_points(rows):
        col = ("liquid, cavitating" if m == "liquid_cavitation" else "liquid") + \
            f" H = {H * 1e3:.0f} mm"
        cells.setdefault(col, {})[L] = f"{v:.3f}{note}"
    for medium, name in (("granular", "granular"), ("granular_gas", "granular with the gas")):
        for (H, d), by in sorted(granular_groups(
                [r for r in rows if r["medium"] == medium and r["status"] == "ok"]).items()):
            col = f"{name} H = {H * 1e3:.0f} mm, d = {d * 1e6:.0f} um"
            for L, st in by.items():
                if st[0] is not None:
                    cells.setdefault(col, {})[L] = f"{st[0]:.3f} +- {st[1]:.3f} (n = {st[2]})"
    for r in rows:
        if r["medium"] == "granular_flat" and r["status"] == "ok" and vjet_matched(r) is not None:
            col = f"granular flat H = {fnum(r['drop_height_m']) * 1e3:.0f} mm"
            cells.setdefault(col, {}).setdefault(fnum(r["fill_height_m"]), []).append(
                vjet_matched(r))
    for col, by in cells.items():
        for L, v in by.items():
            if isinstance(v, list):
                st = stats(v)
                by[L] = f"{st[0]:.3f} +- {st[1]:.3f} (n = {st[2]})"
    cols = sorted(cells)
    if not cols:
        return ""
    Ls = sorted({L for c in cols for L in cells[c]})
    out = ["| L_G [mm] | " + " | ".join(cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for L in Ls:
        out.append(f"| {L * 1e3:.0f} | " + " | ".join(cells[c].get(L, "") for c in cols) + " |")
    return ("## V_jet/U0 over the matched window\n\nThe paper's Eq. 2 at t U0 / R_T of its 10 ms "
            "in each run's own tube (10 ms in the 14.2 mm tube, 0.634 ms in the 20-grain DEM "
            "tube), tube frame; granular: mean +- sample standard deviation over the seeds.\n\n"
            + "\n".join(out) + "\n\n")


def dem_prestop_line(rows):
    """The rms grain speed at the stop (the state the relax stage leaves), by L_G and H."""
    g = granular_groups([r for r in rows if r["medium"] == "granular" and r["status"] == "ok"
                         and paper_size(r)], "prestop_rms_speed_over_U0")
    parts = [f"{L * 1e3:.0f} mm, H = {H * 1e3:.0f} mm: {st[0]:.3f}"
             for (H, d), by in sorted(g.items()) for L, st in sorted(by.items())
             if st[0] is not None]
    return ("DEM rms grain speed at the stop / U0 (mean over the seeds; the relax stage's "
            "residual motion, granular_jet.relax_rms_speed_over_U0): " + "; ".join(parts)
            + ".\n\n") if parts else ""


def dem_time_step_line(study, rows, converge_dirs):
    gra = [r for r in rows if r["medium"] == "granular" and r["status"] == "ok" and paper_size(r)]
    if not gra:
        return ""
    err, f, src = dem_dt_error(study, gra, converge_dirs)
    if err is None:
        return f"DEM time-step error: unknown ({src}).\n\n"
    return (f"DEM time-step error of V_jet/U0 at the runs' dt = {f:g} T_R: {err * 100:.2f} % "
            f"against the finest dt ({src}).\n\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", required=True, help="comparison run directory")
    ap.add_argument("--converge", nargs="*", default=[], help="converge run directories")
    ap.add_argument("--out", required=True)
    ap.add_argument("--mode", default="quick")
    ap.add_argument("--theta", default="", help="directory of contact-angle runs")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cpath = os.path.join(a.study, "comparison.csv")
    if not os.path.exists(cpath):
        print(f"figures: {cpath}: no comparison.csv (did the study run?)", file=sys.stderr)
        return 2
    rows = read_csv(cpath)
    summary = load_summary(a.study)
    captions = []
    fig3(rows, a.out, captions)
    fig_tip_history(a.study, rows, a.out, captions)
    fig5(a.study, a.out, captions)
    fig6(rows, a.out, captions)
    fig7(a.study, rows, a.out, captions)
    fig8(a.study, rows, a.out, captions)
    fig_liquid_ca(rows, a.out, captions)
    fig_cavitation_grid(rows, a.out, captions, plt)
    fig_gas_pore_pressure(a.study, rows, a.out, captions, plt, save)
    fig_error_runtime(a.converge, a.out, captions)
    fig_contact_angle(a.theta, a.out, captions)
    fig2_liquid_sequence(a.study, rows, a.out, captions)
    fig4_granular_sequence(a.study, rows, a.out, captions)
    tpath = os.path.join(a.study, "comparison_timing.csv")
    wall = {r["run"]: fnum(r["wall_time_s"]) for r in read_csv(tpath)} if os.path.exists(tpath) else {}
    err = {r["run"]: fnum(r["fem_error_estimate"]) for r in rows}
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write(f"# focusjet figures ({a.mode})\n\n")
        f.write(f"Study: `{a.study}`; focusjet {summary.get('focusjet_version', '?')}, git sha "
                f"`{summary.get('git_sha', '?')}`; study wall time "
                f"{summary.get('wall_time_s', float('nan')):.1f} s.\n\n")
        if "field_correlation" in summary:
            f.write(f"Field comparison (Fig. 5), L_G = {summary['field_fill_height_m'] * 1e3:.0f}"
                    f" mm, DEM at t = {summary['field_dem_time_s'] * 1e6:.0f} us: correlation "
                    f"{summary['field_correlation']:.3f} (mean of v_r "
                    f"{summary.get('field_correlation_vr', float('nan')):.3f} and v_z "
                    f"{summary.get('field_correlation_vz', float('nan')):.3f}), normalised L2 "
                    f"difference "
                    f"{summary['field_relative_l2']:.3f} over {summary['field_points']} points.\n\n")
        f.write("## Figures\n\n")
        for name, cap, srcs in captions:
            runs = sorted({os.path.basename(os.path.dirname(s)) if s.endswith(".csv") else s
                           for s in srcs})
            t = sum(wall.get(r) or 0 for r in runs)
            e = [err[r] for r in runs if err.get(r)]
            f.write(f"### {name}\n\n![{name}]({name}.png)\n\n{cap}\n\n"
                    f"Runs: {', '.join(runs[:12])}{' ...' if len(runs) > 12 else ''}. "
                    f"Run time of these runs: {t:.1f} s." +
                    (f" FEM error estimate (largest): {max(e):.2g}." if e else "") + "\n\n")
        f.write(matched_table(rows))
        f.write(dem_time_step_line(a.study, rows, a.converge))
        f.write(dem_prestop_line(rows))
        f.write(gas_table(rows))
        f.write("## The paper's claims\n\n| claim | focusjet | verdict |\n|---|---|---|\n")
        for c, v, verdict in claims(a.study, rows, a.converge):
            f.write(f"| {c} | {v} | {verdict} |\n")
    print(f"figures: {len(captions)} figures and report.md in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
