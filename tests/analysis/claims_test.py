#!/usr/bin/python3
"""analysis/figures.py's claims and analysis/fig_gas.py's table on synthetic comparison rows.

usage: claims_test.py SOURCE_DIR

Checks:
  * "jet slower for 45 um than 70 um at large L_G" (the paper: lower velocities for 45 um) passes
    when the 45 um jets are slower by more than 2 se, fails when they are faster, and is n/a
    within 2 se or with one grain size;
  * the gas table pairs each gas run with its dry twin of the same packing: the paired
    difference, its standard error and whether it counts (above 2 se).
"""
import math
import os
import sys

SRC = sys.argv[1]
sys.path.insert(0, os.path.join(SRC, "analysis"))
import fig_gas  # noqa: E402
import figures  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def row(run, medium, L, d, v, H=0.03, repeat=0, **extra):
    r = {"run": run, "medium": medium, "fill_height_m": str(L), "drop_height_m": str(H),
         "particle_diameter_m": str(d), "repeat": str(repeat), "status": "ok",
         "vjet_over_U0_matched": str(v)}
    r.update({k: str(x) for k, x in extra.items()})
    return r


def grain_rows(v45, v70):
    out = []
    for k, (a, b) in enumerate(zip(v45, v70)):
        out.append(row(f"g45_{k}", "granular", 0.08, 45e-6, a, repeat=k))
        out.append(row(f"g70_{k}", "granular", 0.08, 70e-6, b, repeat=k))
    return out


verdict = figures.claim_grain_size(grain_rows([0.40, 0.42, 0.41], [0.60, 0.61, 0.59]), "")[2]
check(verdict == "pass", f"45 um slower than 70 um: {verdict}, want pass")
verdict = figures.claim_grain_size(grain_rows([0.60, 0.61, 0.59], [0.40, 0.42, 0.41]), "")[2]
check(verdict == "FAIL", f"45 um faster than 70 um: {verdict}, want FAIL")
verdict = figures.claim_grain_size(grain_rows([0.50, 0.60, 0.40], [0.52, 0.62, 0.42]), "")[2]
check(verdict == "n/a", f"45 um and 70 um within 2 se: {verdict}, want n/a")
verdict = figures.claim_grain_size([r for r in grain_rows([0.4] * 3, [0.6] * 3)
                                    if r["particle_diameter_m"] == str(45e-6)], "")[2]
check(verdict == "n/a", f"one grain size: {verdict}, want n/a")

# gas runs against their dry twins: differences -0.30, -0.32, -0.28 (mean -0.30, se 0.0115)
rows = []
for k, (dry, gas) in enumerate([(0.70, 0.40), (0.72, 0.40), (0.68, 0.40)]):
    rows.append(row(f"granular_LG25_H30_d45_r0{k}", "granular", 0.025, 45e-6, dry, repeat=k))
    rows.append(row(f"granular_gas_LG25_H30_d45_r0{k}", "granular_gas", 0.025, 45e-6, gas,
                    repeat=k, gas_energy_taken_fraction=0.15))
# a gas run whose twin failed is left out
rows.append(row("granular_gas_LG25_H30_d45_r03", "granular_gas", 0.025, 45e-6, 0.1, repeat=3))
pts = fig_gas.paired(rows)
check(list(pts) == [(0.025, 0.03, 45e-6)], f"paired points: {list(pts)}")
diffs = [g - d for d, g, _ in pts[(0.025, 0.03, 45e-6)]]
check(len(diffs) == 3, f"pairs: {len(diffs)}, want 3 (the twinless run left out)")
m, sd, n, se = fig_gas.mean_sd_se(diffs)
check(abs(m + 0.30) < 1e-12 and abs(se - 0.02 / math.sqrt(3)) < 1e-12, f"mean {m}, se {se}")
table = fig_gas.gas_table(rows)
check("| 25 | 30 | 45 | 3 | 0.700 +- 0.020 | 0.400 +- 0.000 | -0.300 (0.012) | yes | 0.150 |"
      in table, "gas table row:\n" + table)

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("claims and gas table: all checks passed")
