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


def fig3(rows, out, captions):
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    srcs = []
    for medium, marker, fill in (("liquid", "o", "none"), ("granular", "s", None)):
        groups = {}
        for r in rows:
            if r["medium"] != medium or r["status"] != "ok" or fnum(r["vjet_over_U0"]) is None:
                continue
            key = (fnum(r["drop_height_m"]), fnum(r["particle_diameter_m"]))
            groups.setdefault(key, []).append(
                (fnum(r["fill_height_m"]), fnum(r["vjet_over_U0"]), r["run"]))
        for (H, d), pts in sorted(groups.items(), key=lambda kv: (kv[0][0], kv[0][1] or 0)):
            by_L = {}
            for L, v, run in pts:
                by_L.setdefault(L, []).append(v)
                srcs.append(run)
            Ls = sorted(by_L)
            mean = [np.mean(by_L[L]) for L in Ls]
            std = [np.std(by_L[L], ddof=1) if len(by_L[L]) > 1 else 0 for L in Ls]
            lab = f"{medium}, H = {H * 1e3:.0f} mm" + (f", d = {d * 1e6:.0f} um" if d else "")
            kw = dict(marker=marker, linestyle="-", capsize=3, label=lab)
            if fill == "none":
                kw["markerfacecolor"] = "none"
            ax.errorbar(np.array(Ls) * 1e3, mean, yerr=std, **kw)
    ax.axhline(ALPHA_PAPER, color="k", linestyle="--", linewidth=1, label=r"$\alpha$ = 1.95")
    ax.set_xlabel(r"$L_G$ [mm]")
    ax.set_ylabel(r"$V_{jet}/U_0$ (relative to the tube, Eq. 2)")
    ax.legend(fontsize=7)
    save(fig, out, "fig3", captions,
         "V_jet/U0 against the fill height L_G: granular (filled squares, mean and standard "
         "deviation over repeats) and liquid (open circles); dashed: the paper's alpha = 1.95. "
         "Granular L_G is the real-tube height the scaled DEM tube represents (same L_G/D_T).",
         srcs)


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
    ts, zs = np.unique(t), np.unique(z)
    grid = np.full((len(zs), len(ts)), np.nan)
    it = {v: i for i, v in enumerate(ts)}
    iz = {v: i for i, v in enumerate(zs)}
    for a, b, c in zip(t, z, f):
        grid[iz[b], it[a]] = c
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
    pts = [r for r in rows if r["medium"] in ("liquid", "liquid_cavitation") and r["status"] == "ok"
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
    seq = [r for r in rows if r["medium"] == medium + "_sequence" and r["status"] == "ok"]
    own = [r for r in rows if r["medium"] == medium and r["status"] == "ok"]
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


def claims(rows, summary):
    out = []

    def mean(vals):
        vals = [v for v in vals if v is not None]
        return (float(np.mean(vals)), len(vals)) if vals else (None, 0)

    liq = [r for r in rows if r["medium"] == "liquid" and r["status"] == "ok"]
    gra = [r for r in rows if r["medium"] == "granular" and r["status"] == "ok"]
    a, n = mean([fnum(r["vjet_over_U0"]) for r in liq
                 if 0.020 < fnum(r["fill_height_m"]) <= 0.060])
    out.append(("liquid alpha ~ 1.95 for 20 < L_G <= 60 mm",
                f"mean V_jet/U0 = {a:.3f} over {n} runs" if a is not None else "no run",
                None if a is None else abs(a - ALPHA_PAPER) <= 0.1))
    g, n = mean([fnum(r["vjet_over_U0"]) for r in gra if fnum(r["fill_height_m"]) <= 0.050])
    out.append(("granular V_jet/U0 ~ 2 at L_G <= 50 mm",
                f"mean V_jet/U0 = {g:.3f} over {n} runs" if g is not None else "no run",
                None if g is None else abs(g - 2.0) <= 0.3))
    # decline with L_G: compare the smallest and largest L_G at the same H and d
    res = []
    for key in {(r["drop_height_m"], r["particle_diameter_m"]) for r in gra}:
        pts = sorted((fnum(r["fill_height_m"]), fnum(r["vjet_over_U0"])) for r in gra
                     if (r["drop_height_m"], r["particle_diameter_m"]) == key
                     and fnum(r["vjet_over_U0"]) is not None)
        if len(pts) >= 2 and pts[-1][0] > 0.05:
            res.append((key, pts[0], pts[-1]))
    if res:
        txt = "; ".join(f"H={fnum(k[0]) * 1e3:.0f} mm: {a[1]:.3f} at {a[0] * 1e3:.0f} mm -> "
                        f"{b[1]:.3f} at {b[0] * 1e3:.0f} mm" for k, a, b in res)
        out.append(("granular V_jet/U0 falls past ~50 mm", txt, all(b[1] < a[1] for _, a, b in res)))
    else:
        out.append(("granular V_jet/U0 falls past ~50 mm", "no L_G above 50 mm run", None))
    ds = sorted({fnum(r["particle_diameter_m"]) for r in gra})
    if len(ds) >= 2:
        m = {d: mean([fnum(r["vjet_over_U0"]) for r in gra if fnum(r["particle_diameter_m"]) == d
                      and fnum(r["fill_height_m"]) > 0.05])[0] for d in ds}
        ok = None if None in m.values() else m[ds[0]] > m[ds[-1]]
        out.append(("jet faster for 45 um than 70 um at large L_G",
                    ", ".join(f"d={d * 1e6:.0f} um: {m[d]}" for d in ds), ok))
    else:
        out.append(("jet faster for 45 um than 70 um at large L_G", "one grain size only", None))
    cav = [r for r in rows if r["medium"] == "liquid_cavitation" and r["status"] == "ok"]
    src = cav if cav else liq
    hi = [(fnum(r["fill_height_m"]), fnum(r["vjet_over_U0"]), fnum(r["cavitation_number"]))
          for r in src]
    lo = [v for L, v, _ in hi if 0.020 < L <= 0.060 and v is not None]
    up = [(v, ca) for L, v, ca in hi if L > 0.060 and v is not None]
    lo_ca = [ca for L, _, ca in hi if 0.020 < L <= 0.060 and ca is not None]
    if lo and up:
        txt = (f"V_jet/U0 {np.mean(lo):.3f} at <= 60 mm, {np.mean([u[0] for u in up]):.3f} "
               f"above; Ca above 60 mm: "
               + ", ".join(f"{u[1]:.2g}" for u in up if u[1] is not None))
        if cav:
            inc = [fnum(r["vjet_over_U0"]) for r in liq if fnum(r["fill_height_m"]) > 0.060
                   and any(c["fill_height_m"] == r["fill_height_m"]
                           and c["drop_height_m"] == r["drop_height_m"] for c in cav)]
            inc = [v for v in inc if v is not None]
            txt += (" (with the cavitating bottom history"
                    + (f"; incompressible {np.mean(inc):.3f} above 60 mm" if inc else "")
                    + (f"; Ca at <= 60 mm: " + ", ".join(f"{c:.2g}" for c in lo_ca)
                       if lo_ca else "") + ")")
        else:
            txt += " (the jet model is incompressible: set comparison.liquid_cavitation_case)"
        # the claim has two halves: the rise above 60 mm, and Ca < 1 only there
        ok = np.mean([u[0] for u in up]) > np.mean(lo) + 0.05
        if cav and lo_ca:
            ok = ok and min(lo_ca) >= 1.0
        out.append(("liquid rise past ~60 mm with Ca < 1", txt, bool(ok)))
    else:
        out.append(("liquid rise past ~60 mm with Ca < 1", "no liquid run above 60 mm", None))
    ratios = sorted((fnum(r["fill_height_m"]), fnum(r["impulse_ratio_meniscus_over_bottom"]))
                    for r in gra if fnum(r["impulse_ratio_meniscus_over_bottom"]) is not None)
    if len({L for L, _ in ratios}) >= 2:
        first = np.mean([v for L, v in ratios if L == ratios[0][0]])
        last = np.mean([v for L, v in ratios if L == ratios[-1][0]])
        out.append(("I_m/I_b falls with depth", f"{first:.3f} at {ratios[0][0] * 1e3:.0f} mm -> "
                    f"{last:.3f} at {ratios[-1][0] * 1e3:.0f} mm", last < first))
    else:
        out.append(("I_m/I_b falls with depth", "fewer than two L_G", None))
    flat = [r for r in rows if r["medium"] == "granular_flat" and r["status"] == "ok"]
    if flat:
        f = flat[0]
        twin = next((r for r in gra if r["run"] == "granular" + f["run"][len("granular_flat"):]),
                    None)
        fv, cv = fnum(f["vjet_over_U0"]), fnum(twin["vjet_over_U0"]) if twin else None
        out.append(("a flat granular surface gives no jet",
                    f"flat {fv:.3f} against curved {cv:.3f} (same packing, "
                    f"L_G = {fnum(f['fill_height_m']) * 1e3:.0f} mm, "
                    f"H = {fnum(f['drop_height_m']) * 1e3:.0f} mm)"
                    if fv is not None and cv is not None else "flat run without V_jet",
                    # no verdict can pass when the curved surface itself gives no upward jet
                    None if fv is None or cv is None else (cv > 0 and fv < 0.5 * cv)))
    else:
        out.append(("a flat granular surface gives no jet", "no flat-surface run", None))
    # The window behind every granular verdict: the paper's Eq. 2 uses 10 ms.
    wins = sorted({fnum(r.get("vjet_window_s")) for r in gra if fnum(r.get("vjet_window_s"))})
    if wins and max(wins) < 9e-3:
        w = ", ".join(f"{x * 1e3:g} ms" for x in wins)
        out = [(c, v + (f" [DEM window {w}, not the paper's 10 ms]" if c.startswith(("granular", "I_m", "a flat", "jet faster")) else ""), ok)
               for c, v, ok in out]
    return out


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
    fig5(a.study, a.out, captions)
    fig6(rows, a.out, captions)
    fig7(a.study, rows, a.out, captions)
    fig8(a.study, rows, a.out, captions)
    fig_liquid_ca(rows, a.out, captions)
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
        f.write("## The paper's claims\n\n| claim | focusjet | verdict |\n|---|---|---|\n")
        for c, v, ok in claims(rows, summary):
            f.write(f"| {c} | {v} | {'n/a' if ok is None else ('pass' if ok else 'FAIL')} |\n")
    print(f"figures: {len(captions)} figures and report.md in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
