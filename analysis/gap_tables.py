#!/usr/bin/python3
"""focusjet: the tables and the figure of the granular V_jet/U0 study (cases/granular/gap/).

Reads the run directories of the study's sweeps (one directory per factor under ROOT, as the
commands of cases/granular/gap/*.toml write them: ROOT/restitution, ROOT/rolling_friction,
ROOT/friction, ROOT/youngs_modulus, ROOT/youngs_modulus_staged, ROOT/cohesion, ROOT/cohesion_jkr,
ROOT/grains_across, ROOT/settle_friction, ROOT/crater, ROOT/glass, ROOT/grain_size, ROOT/handover,
ROOT/relax_state) and prints, for every factor, one row per value over its packings (seeds):
V_jet/U0 over the matched window (`vjet_over_U0_matched`, Eq. 2 of Kobayashi, Pradipto & Tagawa,
"Granular focused jet", tube frame) as mean, sample standard deviation, standard error and n; its
difference from the base value of that factor (the paper's, the reference row) with the standard
error of the difference, counted only above twice that error; the dissipated fraction of the impact
kinetic energy in total and by mechanism (the engine's buckets, `dissipated_total_*_J` /
`impact_kinetic_energy_J`); and the state of the bed at the stop (core packing fraction, rms grain
speed / U0, how relax ended); the bed's mass-weighted mean v_z relative to the tube at the end of
the window (`bed_mean_vz_end_over_U0`, its rebound); the jet's width in grains at the end of the
window (`jet_width_over_d`, the full width at half maximum of its rise) and the crater's roughness,
grain size over crater radius (`crater_roughness_d_over_Rc`; from the impact's re-run, scripts/
remeasure-jet.sh, for runs written before focusjet measured them; blank where neither exists).

Every granular.jet run found below a factor's directory (summary.json with status ok) is one
packing of the value its resolved case gives (case.resolved.toml); a run whose relax stage ended on
its time limit rather than on its criterion is listed but left out of the statistics (except in
ROOT/relax_state, where that cut is the factor).

Draws OUT (default ROOT/fig_gap.png): V_jet/U0 at the matched window for each factor against the
liquid solver's 1.98 (docs/jet.md, L_G = 25 mm) and the paper's ~2.

Usage: python3 analysis/gap_tables.py [ROOT] [--figure OUT] [--json OUT.json]
Debian's python3 with python3-matplotlib (the figure) only.
"""
import argparse
import json
import math
import os
import re
import sys
import tomllib

LIQUID_VJET_OVER_U0 = 1.98  # the liquid solver, L_G = 25 mm, H = 30 mm, 10 ms (docs/jet.md)
PAPER_VJET_OVER_U0 = 2.0  # the paper's granular V_jet/U0 at low L_G (Fig. 3), "~2"

MECHANISMS = ["normal_damping", "tangential_damping", "sliding", "rolling", "cohesion",
              "stiffness_change"]


def resolved_case(run_dir):
    """The resolved case of a run (case.resolved.toml, defaults uncommented) as nested dicts."""
    lines = []
    with open(os.path.join(run_dir, "case.resolved.toml"), encoding="utf-8") as f:
        for line in f:
            if re.match(r"^# [A-Za-z_]\w* = ", line):
                line = line[2:]
            lines.append(line)
    return tomllib.loads("".join(lines))


def key(case, dotted):
    section, name = dotted.split(".", 1)
    return case[section][name]


def cohesion_label(case):
    model = key(case, "granular_jet.cohesion")
    value = key(case, "granular_jet.cohesion_value")
    if model == "none" or value == 0:
        return "off"
    return f"{model} {value:g}"


def settle_friction(case):
    """The sliding friction the bed settled with (granular_jet.settle_friction; -1 or a run
    written before the key: the case's granular.friction)."""
    v = case["granular_jet"].get("settle_friction", -1.0)
    return v if v >= 0 else key(case, "granular.friction")


def contact_set(case):
    """"paper" (e 0.2, mu 0.5, mu_r 0.05, E 630 MPa, sjkr 1e-3: Table I), "glass" (e 0.9, mu 0.1,
    mu_r 0.001, E 63 GPa, no cohesion: glass.toml), or None for a run of neither set."""
    e, mu, mur, E = (key(case, "granular." + k) for k in ("restitution", "friction",
                                                           "rolling_friction", "youngs_modulus_Pa"))
    coh = cohesion_label(case)
    if (e, mu, mur, E, coh) == (0.2, 0.5, 0.05, 630e6, "sjkr 0.001"):
        return "paper"
    if (e, mu, mur, E, coh) == (0.9, 0.1, 0.001, 63e9, "off"):
        return "glass"
    return None


def grain_size_in_the_wide_tube(case):
    """"45 um, 28 d" / "70 um, 18 d" for a run in the DEM tube of 1.26 mm (the experiment's ratio
    of grains across, 315 : 203), else None."""
    d = key(case, "granular.particle_diameter_m")
    n = grains_across(case)
    if abs(key(case, "granular_jet.tube_diameter_m") - 1.26e-3) > 0.01e-3:
        return None
    return f"{d * 1e6:.0f} um, {n:.0f} d"


def grains_across(case):
    return round(key(case, "granular_jet.tube_diameter_m") /
                 key(case, "granular.particle_diameter_m"), 3)


# factor: (title, [sweep directories], the value of a run, the base value (the paper's where it
# has one), axis label)
FACTORS = {
    "restitution": ("normal restitution e", ["restitution"],
                    lambda c: key(c, "granular.restitution"), 0.2, "e"),
    "rolling_friction": ("rolling friction mu_r (epsd2)", ["rolling_friction"],
                         lambda c: key(c, "granular.rolling_friction"), 0.05, "mu_r"),
    "friction": ("sliding friction mu", ["friction"],
                 lambda c: key(c, "granular.friction"), 0.5, "mu"),
    "youngs_modulus": ("Young's modulus E [Pa]", ["youngs_modulus"],
                       lambda c: key(c, "granular.youngs_modulus_Pa"), 630e6, "E [Pa]"),
    "youngs_modulus_staged": ("Young's modulus E [Pa], the hand-over in 6 steps",
                              ["youngs_modulus_staged"],
                              lambda c: key(c, "granular.youngs_modulus_Pa"), 630e6,
                              "E [Pa], hand-over in 6 steps"),
    "cohesion": ("cohesion (sjkr k [J/m^3], jkr W [J/m^2])", ["cohesion", "cohesion_jkr"],
                 cohesion_label, "sjkr 0.001", "cohesion"),
    "grains_across": ("grains across the tube D_T/d (L_G/D_T = 1.76)", ["grains_across"],
                      grains_across, 20.0, "D_T/d"),
    "settle_friction": ("packing by the fill: the sliding friction while settling",
                        ["settle_friction"], settle_friction, 0.5, "settle mu"),
    "crater": ("the crater: the hemisphere (0) or a sphere meeting the wall at theta [deg]",
               ["crater"], lambda c: key(c, "granular_jet.crater_contact_angle_deg"), 0.0,
               "crater theta [deg]"),
    "glass": ("the contact set: the paper's (seeds 1-3) against glass beads' values together "
              "(e 0.9, mu 0.1, mu_r 0.001, E 63 GPa, no cohesion; fresh seeds 4-6)",
              ["restitution", "glass"], contact_set, "paper", "contact set"),
    "grain_size": ("the grain size in one DEM tube (1.26 mm) at the experiment's ratio of grains "
                   "across (315 : 203 as 28 : 18)", ["grains_across", "grain_size"],
                   grain_size_in_the_wide_tube, "45 um, 28 d", "d, D_T/d"),
    "handover": ("the hand-over from the pouring modulus (5 MPa) to 630 MPa: at once (1) or in "
                 "steps held 0.2 ms each", ["handover"],
                 lambda c: c["granular_jet"].get("handover_stages", 1), 1, "hand-over steps"),
    "relax_state": ("the bed at the stop: relax to 0.005 U0 (limit 0.05 s) or cut at 2e-4 s",
                    ["relax_state"], lambda c: key(c, "granular_jet.relax_max_time_s"), 0.05,
                    "relax limit [s]"),
}
# Factors whose rows keep the runs whose relax stage ended on its time limit (the factor itself).
RELAX_ON_TIME_IS_THE_FACTOR = {"relax_state"}


def find_runs(top):
    """Every finished granular.jet run directory below `top`."""
    runs = []
    for dirpath, _, files in os.walk(top):
        if "summary.json" not in files or "case.resolved.toml" not in files:
            continue
        if os.path.basename(dirpath) == "remeasured":  # a run's impact re-run, not a packing
            continue
        try:
            with open(os.path.join(dirpath, "summary.json"), encoding="utf-8") as f:
                s = json.load(f)
        except (OSError, json.JSONDecodeError):
            continue
        if s.get("run_kind") == "granular.jet" and s.get("status") == "ok":
            runs.append((dirpath, s))
    return sorted(runs)


def take_remeasured(run_dir, row):
    """The jet width and crater roughness of a run written before focusjet measured them, from
    its impact re-run (scripts/remeasure-jet.sh: RUN/remeasured/summary.json); row["remeasure"]
    says whether that re-run reproduced the run's V_jet (it must, bitwise)."""
    row["remeasure"] = ""
    path = os.path.join(run_dir, "remeasured", "summary.json")
    if not math.isnan(row["jet_width"]) or not os.path.exists(path):
        return
    with open(path, encoding="utf-8") as f:
        s = json.load(f)
    if s.get("status") != "ok":
        return
    v = s.get("vjet_over_U0_matched", math.nan)
    same = v == row["vjet"]
    row["remeasure"] = "re-measured" if same else f"re-measured, V_jet DIFFERS: {v:.6g}"
    if same:
        row["jet_width"] = s.get("jet_width_over_d", math.nan)
        row["roughness"] = s.get("crater_roughness_d_over_Rc", math.nan)


def stats(x):
    """n, mean, sample standard deviation, standard error (NaN where undefined)."""
    n = len(x)
    if n == 0:
        return 0, math.nan, math.nan, math.nan
    mean = sum(x) / n
    std = math.sqrt(sum((v - mean) ** 2 for v in x) / (n - 1)) if n > 1 else math.nan
    return n, mean, std, std / math.sqrt(n) if n > 1 else math.nan


def sort_key(v):
    return (0, v) if isinstance(v, (int, float)) else (1, str(v))


def collect(root, factor):
    """{value: [row per run]} for one factor."""
    _, dirs, value_of, _, _ = FACTORS[factor]
    by_value = {}
    for d in dirs:
        for run_dir, s in find_runs(os.path.join(root, d)):
            case = resolved_case(run_dir)
            ke = s.get("impact_kinetic_energy_J", math.nan)
            row = {
                "dir": os.path.relpath(run_dir, root),
                "seed": key(case, "granular.seed"),
                "vjet": s.get("vjet_over_U0_matched", math.nan),
                "late_slope": s.get("vjet_late_slope_over_U0", math.nan),
                "dissipated": s.get("dissipated_energy_fraction", math.nan),
                "phi": s.get("packing_fraction", math.nan),
                "prestop": s.get("prestop_rms_speed_over_U0", math.nan),
                "relax": s.get("stage_relax_ended_by", "?"),
                "grains": s.get("n_particles", 0),
                "window_s": s.get("matched_window_s", math.nan),
                "wall_s": s.get("wall_time_s", math.nan),
                "steps": s.get("time_steps", 0),
                "jet_width": s.get("jet_width_over_d", math.nan),
                "bed_vz_end": s.get("bed_mean_vz_end_over_U0", math.nan),
                "roughness": s.get("crater_roughness_d_over_Rc", math.nan),
            }
            for m in MECHANISMS:
                row[m] = s.get(f"dissipated_total_{m}_J", math.nan) / ke if ke else math.nan
            take_remeasured(run_dir, row)
            value = value_of(case)
            if value is not None:
                by_value.setdefault(value, []).append(row)
    for rows in by_value.values():
        rows.sort(key=lambda r: r["seed"])
    return by_value


def summarise(by_value, ref, keep_relax_on_time=False):
    """One summary per value; the difference from the reference value's mean."""
    out = {}
    for v in sorted(by_value, key=sort_key):
        used = [r for r in by_value[v] if keep_relax_on_time or r["relax"] == "criterion"]
        n, mean, std, se = stats([r["vjet"] for r in used])
        out[v] = {"n": n, "mean": mean, "std": std, "se": se,
                  "seeds": [r["seed"] for r in used],
                  "left_out": [r["seed"] for r in by_value[v] if r not in used]}
        for k in ["dissipated", "phi", "prestop", "grains", "window_s", "wall_s",
                  "steps", "bed_vz_end"] + MECHANISMS:
            out[v][k] = stats([r[k] for r in used])[1]
        for k in ["jet_width", "roughness"]:  # (runs written before these observables lack them)
            out[v][k] = stats([r[k] for r in used if not math.isnan(r[k])])[1]
    if ref in out:
        r = out[ref]
        for v, o in out.items():
            o["diff"] = o["mean"] - r["mean"]
            o["diff_se"] = math.sqrt(o["se"] ** 2 + r["se"] ** 2)
            o["significant"] = (None if v == ref or math.isnan(o["diff_se"])
                                else abs(o["diff"]) > 2 * o["diff_se"])
    return out


def fmt(x, p=3):
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{p}f}"


def print_table(factor, summ, by_value):
    title, _, _, ref, label = FACTORS[factor]
    print(f"\n## {title}  (base value: {ref})\n")
    print(f"| {label} | n (seeds) | V_jet/U0 mean | std | s.e. | - base (s.e.) | "
          "> 2 s.e. | dissipated | normal damp. | tang. damp. | sliding | rolling | cohesion | "
          "stiffness | core phi | rms/U0 at stop | grains at the stop | bed v_z/U0 at the end | "
          "jet width [d] | d / R_c |")
    print("|" + "---|" * 20)
    for v, o in summ.items():
        seeds = ",".join(str(s) for s in o["seeds"])
        if o["left_out"]:
            seeds += " (relax on time: " + ",".join(str(s) for s in o["left_out"]) + ")"
        diff = "" if "diff" not in o or v == ref else f"{o['diff']:+.3f} ({fmt(o['diff_se'])})"
        sig = {True: "yes", False: "no"}.get(o.get("significant"), "")
        vs = f"{v:g}" if isinstance(v, float) else str(v)
        print(f"| {vs} | {o['n']} ({seeds}) | {fmt(o['mean'])} | {fmt(o['std'])} | "
              f"{fmt(o['se'])} | {diff} | {sig} | {fmt(o['dissipated'])} | "
              + " | ".join(fmt(o[m]) for m in MECHANISMS)
              + f" | {fmt(o['phi'])} | {fmt(o['prestop'], 4)} | {fmt(o['grains'], 0)} | "
              f"{fmt(o['bed_vz_end'])} | {fmt(o['jet_width'], 1)} | {fmt(o['roughness'])} |")
    print("\nper run: value, seed, V_jet/U0, late slope, dissipated, relax ended by, wall [s], "
          "run dir")
    for v in sorted(by_value, key=sort_key):
        for r in by_value[v]:
            vs = f"{v:g}" if isinstance(v, float) else str(v)
            print(f"  {vs:>10} seed {r['seed']}: {fmt(r['vjet'], 4)}  {fmt(r['late_slope'])}  "
                  f"{fmt(r['dissipated'])}  {r['relax']}  {fmt(r['wall_s'], 0)}  {r['dir']}"
                  + (f"  ({r['remeasure']})" if r["remeasure"] else ""))


def fit_grains_across(summ):
    """Least-squares line V = a + b (d / D_T) through the means (weights 1/s.e.^2 where every
    value has one); its value at the experiment's 315 (45 um) and 203 (70 um) grains across."""
    pts = [(1.0 / v, o["mean"], o["se"]) for v, o in summ.items() if o["n"] > 0]
    if len(pts) < 3:
        return None
    w = [1.0 / se ** 2 if se and not math.isnan(se) and se > 0 else 1.0 for _, _, se in pts]
    if any(not (se and se > 0) for _, _, se in pts):
        w = [1.0] * len(pts)
    sw = sum(w)
    xm = sum(wi * x for wi, (x, _, _) in zip(w, pts)) / sw
    ym = sum(wi * y for wi, (_, y, _) in zip(w, pts)) / sw
    sxx = sum(wi * (x - xm) ** 2 for wi, (x, _, _) in zip(w, pts))
    b = sum(wi * (x - xm) * (y - ym) for wi, (x, y, _) in zip(w, pts)) / sxx
    a = ym - b * xm
    return {"intercept": a, "slope_per_d_over_DT": b,
            "at_315": a + b / 315.0, "at_203": a + b / 203.0, "points": len(pts)}


def draw(results, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        sys.exit(f"gap_tables.py: cannot import matplotlib ({e}): install Debian's "
                 "python3-matplotlib")
    factors = [f for f in FACTORS if results.get(f)]
    if not factors:
        return False
    ncol = min(4, len(factors))
    nrow = (len(factors) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.0 * ncol + 0.6, 3.2 * nrow), sharey=True,
                             squeeze=False)
    for ax in axes.flat[len(factors):]:
        ax.set_visible(False)
    for ax, f in zip(axes.flat, factors):
        _, _, _, ref, label = FACTORS[f]
        summ = results[f]
        vals = list(summ)
        x = list(range(len(vals)))
        ax.errorbar(x, [summ[v]["mean"] for v in vals],
                    yerr=[0 if math.isnan(summ[v]["std"]) else summ[v]["std"] for v in vals],
                    fmt="o", color="tab:brown", capsize=3, label="DEM, mean +- std over seeds")
        ax.axhline(LIQUID_VJET_OVER_U0, color="tab:blue", ls="--", label="liquid 1.98")
        ax.axhline(PAPER_VJET_OVER_U0, color="k", ls=":", label="paper ~2")
        ax.set_xticks(x)
        ax.set_xticklabels([(f"{v:g}" if isinstance(v, float) else str(v))
                            + (" *" if v == ref else "") for v in vals], rotation=30, fontsize=8)
        ax.set_xlabel(label + " (* base case)")
        ax.set_ylim(0, 2.3)
        ax.grid(alpha=0.3)
    for row in axes:
        row[0].set_ylabel("V_jet/U0 (matched window)")
    axes[0][0].legend(fontsize=7, loc="lower left")
    fig.suptitle("Granular V_jet/U0 by factor (20 d, L_G/D_T = 1.76, H = 30 mm unless varied)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("root", nargs="?", default="runs/gap", help="the study's output (runs/gap)")
    ap.add_argument("--figure", default="", help="figure file (default ROOT/fig_gap.png)")
    ap.add_argument("--json", default="", help="also write the summaries as JSON here")
    a = ap.parse_args()
    if not os.path.isdir(a.root):
        sys.exit(f"gap_tables.py: {a.root} is not a directory (the study's output, e.g. runs/gap)")
    results, dump = {}, {}
    for f in FACTORS:
        by_value = collect(a.root, f)
        if not by_value:
            continue
        summ = summarise(by_value, FACTORS[f][3], f in RELAX_ON_TIME_IS_THE_FACTOR)
        results[f] = summ
        print_table(f, summ, by_value)
        dump[f] = {str(v): o for v, o in summ.items()}
        if f == "grains_across":
            fit = fit_grains_across(summ)
            if fit:
                print(f"\nline V = a + b d/D_T through {fit['points']} tube sizes: a = "
                      f"{fit['intercept']:.3f}, b = {fit['slope_per_d_over_DT']:.2f}; at 315 "
                      f"grains across {fit['at_315']:.3f}, at 203 {fit['at_203']:.3f} "
                      "(an extrapolation far beyond the measured sizes)")
                dump[f]["fit"] = fit
    if not results:
        sys.exit(f"gap_tables.py: no finished granular.jet runs under {a.root}")
    figure = a.figure or os.path.join(a.root, "fig_gap.png")
    if draw(results, figure):
        print(f"\nfigure: {figure}")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(dump, f, indent=1, default=str)


if __name__ == "__main__":
    main()
