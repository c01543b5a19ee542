#!/usr/bin/env bash
# Whole-run tables for the liquid jet (docs/jet.md). Usage, from the source tree:
#   bench/jet/run_table.sh BUILD_DIR [converge|theta|paper]
# converge: V_jet/U0 against surface resolution and CFL with CPU time (paper case, 10 ms)
# theta:    V_jet/U0 against the contact angle next to 1 + cos(theta) (table + PNG)
# paper:    the paper grid H in {30, 110} mm x L_G in {25, 40, 60} mm
# hsweep:   V_jet/U0 against H at L_G = 40 mm (H = 10, 30, 60, 110, 150 mm)
# similarity: H = 110 mm with sigma and/or g scaled to the Weber/Froude numbers of H = 30 mm
#           (g is scaled through scene.gravity_m_per_s2 with H lowered so U0 stays 1.469 m/s)
# cavitation: V_jet/U0 with the cavitating bottom history against L_G at H = 110 mm
#           (cases/liquid/jet_cavitation.toml; vjet_over_U0_incompressible next to it)
set -euo pipefail
B=${1:?build dir}; MODE=${2:-converge}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${OUT:-/tmp/focusjet_jet_bench}; mkdir -p "$OUT"
run() {  # name, --set args...
  local name=$1; shift
  local t0=$(date +%s.%N)
  "$B/focusjet" run "$SRC/cases/liquid/jet.toml" -o "$OUT/$name" -q "$@" >/dev/null 2>&1 || true
  local t1=$(date +%s.%N)
  /usr/bin/python3 - "$OUT/$name/summary.json" "$name" "$t0" "$t1" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<28} vjet/U0={s['vjet_over_U0']:.4f} apex f={s['apex_velocity_over_U0']:.4f} "
      f"tipmax/U0={s['tip_velocity_max_over_U0']:.3f} t_end={s['t_end_s']:.4g} steps={s['time_steps']} "
      f"wall={float(sys.argv[4])-float(sys.argv[3]):.1f}s  stop={s['stop_reason'][:40]}")
PY
}
case $MODE in
  converge)
    for n in 20 40 80; do run "n$n" --set jet.surface_elements=$n; done
    for c in 0.5 0.125; do run "cfl$c" --set jet.cfl=$c; done ;;
  theta)
    for th in 0 15 30 45 60; do run "theta$th" --set liquid.contact_angle_deg=$th; done
    /usr/bin/python3 - "$OUT" <<'PY'
import json, sys, math
import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt
out = sys.argv[1]; th = [0, 15, 30, 45, 60]
v = [json.load(open(f"{out}/theta{t}/summary.json"))["vjet_over_U0"] for t in th]
f = [json.load(open(f"{out}/theta{t}/summary.json"))["apex_velocity_over_U0"] for t in th]
print("theta_deg  vjet_over_U0  apex_f  1+cos(theta)")
for t, a, b in zip(th, v, f): print(f"{t:9d}  {a:12.4f}  {b:6.4f}  {1+math.cos(math.radians(t)):12.4f}")
plt.plot(th, v, "o-", label="BEM V_jet/U0 (tube frame, 10 ms)")
plt.plot(th, f, "s--", label="apex jump f (t = 0+)")
plt.plot(th, [1 + math.cos(math.radians(t)) for t in th], "k:", label="1 + cos(theta)")
plt.xlabel("contact angle theta [deg]"); plt.ylabel("velocity / U0"); plt.legend()
plt.savefig(f"{out}/vjet_vs_theta.png", dpi=120); print(f"{out}/vjet_vs_theta.png")
PY
    ;;
  hsweep)
    for H in 0.01 0.03 0.06 0.11 0.15; do run "H$H" --set scene.drop_height_m=$H; done ;;
  similarity)
    run "H0.11_real" --set scene.drop_height_m=0.11
    run "H0.11_sigma" --set scene.drop_height_m=0.11 --set liquid.surface_tension_N_per_m=0.0737
    run "H0.11_g" --set scene.drop_height_m=0.03 --set scene.gravity_m_per_s2=35.97
    run "H0.11_both" --set scene.drop_height_m=0.03 --set scene.gravity_m_per_s2=35.97 \
      --set liquid.surface_tension_N_per_m=0.0737
    run "H0.11_both_t" --set scene.drop_height_m=0.03 --set scene.gravity_m_per_s2=35.97 \
      --set liquid.surface_tension_N_per_m=0.0737 --set jet.measurement_time_s=5.2223e-3 ;;
  cavitation)
    for L in 0.025 0.04 0.06 0.08 0.10; do
      "$B/focusjet" run "$SRC/cases/liquid/jet_cavitation.toml" -o "$OUT/cav_L$L" -q \
        --set scene.fill_height_m=$L >/dev/null 2>&1 || true
      /usr/bin/python3 - "$OUT/cav_L$L/summary.json" "$L" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"L_G={float(sys.argv[2])*1e3:5.0f} mm Ca={s.get('cavitation_number', float('nan')):.3f} "
      f"vjet/U0 cav={s.get('vjet_over_U0', float('nan')):.4f} "
      f"incompressible={s.get('vjet_over_U0_incompressible', float('nan')):.4f} "
      f"piston max={s.get('bottom_piston_max_m_per_s', float('nan')):.3f} m/s status={s['status']}")
PY
    done ;;
  paper)
    for H in 0.03 0.11; do for L in 0.025 0.04 0.06; do
      run "H${H}_L${L}" --set scene.drop_height_m=$H --set scene.fill_height_m=$L; done; done ;;
esac
