#!/usr/bin/env bash
# Side-by-side benchmark of the pressure-impulse FEM (the goal: focusjet >= 5x
# faster than FreeFEM at the same problem and accuracy). Runs, in one go, on one thread each:
#  - focusjet (build/bench/liquid/bench_liquid_compare): P2 isoparametric, mapped graded mesh,
#    CHOLMOD, f from the Galerkin boundary flux;
#  - FreeFEM (bench/liquid/freefem/pressure_impulse.edp): P2, buildmesh on graded borders, the
#    direct solver named by FF_SOLVERS (default "CHOLMOD UMFPACK"), f from FreeFEM's pointwise
#    gradient dy(P) at the apex (f_point) and from the Galerkin boundary flux (f_flux);
# on the hemispherical meniscus (theta = 0), depth DEPTH R under the apex (default the paper case
# L_G = 40 mm, 4.633803 R). Error in f against the Bessel collocation (liquid/series, 200 modes).
# Prints the table and the time ratio at matched error.
# Usage: bench/liquid/run_freefem_compare.sh [BUILD_DIR=build] [REPEATS=3]
#   env: DEPTH, FJ_H="0.4 0.2 0.1 0.05 0.025", FF_H="0.1 0.05 0.025 0.0125 0.00625",
#        FF_SOLVERS="CHOLMOD UMFPACK", FF_A=0.99 (border grading), TARGET_ERR=1e-6
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
repeats="${2:-3}"
depth="${DEPTH:-4.633803}"
fj_h="${FJ_H:-0.4 0.2 0.1 0.05 0.025}"
ff_h="${FF_H:-0.1 0.05 0.025 0.0125 0.00625}"
ff_solvers="${FF_SOLVERS:-CHOLMOD UMFPACK}"
ff_a="${FF_A:-0.99}"
target="${TARGET_ERR:-1e-6}"
ff="${FREEFEM:-/usr/bin/FreeFem++}"
exe="$build/bench/liquid/bench_liquid_compare"
[[ -x "$exe" ]] || { echo "missing $exe (cmake --build $build --target bench_liquid_compare)" >&2; exit 2; }
[[ -x "$ff" ]] || { echo "missing FreeFEM at $ff (apt-get install freefem++)" >&2; exit 2; }
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "load before: $(uptime)"
# shellcheck disable=SC2086
"$exe" "$depth" "$repeats" $fj_h > "$out/fj.txt"
for s in $ff_solvers; do
  for h in $ff_h; do
    for ((k = 0; k < repeats; ++k)); do
      # FreeFEM's mesher (bamg) can lose an edge in the theta = 0 cusp at the contact line on
      # strongly graded fine borders: fall back to milder grading, and say so.
      line=""
      for a in $ff_a 0.97 0.9; do
        t0=$(date +%s.%N)
        line=$("$ff" -nw -v 0 "$here/freefem/pressure_impulse.edp" -h "$h" -depth "$depth" \
          -solver "$s" -a "$a" 2>&1 | grep FFRESULT || true)
        t1=$(date +%s.%N)
        [[ -n "$line" ]] && break
        echo "FreeFEM h=$h a=$a: mesh generation failed, trying milder grading" >&2
      done
      if [[ -n "$line" ]]; then
        echo "$line a=$a wall_s=$(echo "$t1 - $t0" | bc -l)" >> "$out/ff.txt"
      else
        echo "FreeFEM h=$h solver=$s failed" >&2
      fi
    done
  done
done
echo "load after:  $(uptime)"
python3 - "$out/fj.txt" "$out/ff.txt" "$target" <<'PY'
import math, sys
def kv(line):
    return dict(t.split("=", 1) for t in line.split()[1:] if "=" in t)
fj = open(sys.argv[1]).read().splitlines()
fref = float(kv([l for l in fj if l.startswith("FJREFERENCE")][0])["f_collocation"])
target = float(sys.argv[3])
rows = []  # (method, h, dofs, err, time, solve, wall)
for l in fj:
    if l.startswith("FJRESULT"):
        d = kv(l)
        t = float(d["assembly_s"]) + float(d["solve_s"])
        full = t + float(d["mesh_s"]) + float(d["recovery_s"])
        rows.append(("focusjet P2 CHOLMOD", float(d["h"]), int(d["dofs"]),
                     abs(float(d["f"]) - fref), t, float(d["solve_s"]), full, "-"))
best = {}
for l in open(sys.argv[2]).read().splitlines():
    d = kv(l)
    key = (d["solver"], float(d["h"]))
    t = float(d["mesh_s"]) + float(d["assembly_s"]) + float(d["solve_s"])
    cur = (t, float(d["solve_s"]), float(d["wall_s"]), d)
    if key not in best or t < best[key][0]:
        best[key] = cur
for (s, h), (t, ts, wall, d) in sorted(best.items(), key=lambda x: (x[0][0], -x[0][1])):
    for how in ("f_point", "f_flux"):
        rows.append((f"FreeFEM P2 {s} {how}", h, int(d["dofs"]), abs(float(d[how]) - fref), t, ts,
                     wall, d["a"]))
print(f"reference f (Bessel collocation, 200 modes) = {fref:.12f}")
print("time: focusjet = assembly + solve (mesh + recovery in 'full'); FreeFEM = mesh + assembly + "
      "solve by its clock() (CPU s, 1 thread), 'full' = wall time of the whole FreeFem++ process")
print(f"{'method':34s} {'h/R':>8s} {'dofs':>9s} {'|f-f_ref|':>10s} {'time_s':>9s} {'solve_s':>9s}"
      f" {'full_s':>9s} {'ff_grading_a':>12s}")
for r in rows:
    print(f"{r[0]:34s} {r[1]:8.5g} {r[2]:9d} {r[3]:10.3e} {r[4]:9.4f} {r[5]:9.4f} {r[6]:9.4f} {r[7]:>12s}")
def curve(name):
    c = sorted([(r[2], r[3], r[4]) for r in rows if r[0] == name])
    return [(e, t) for _, e, t in c]
def time_at(c, e):
    """Time to reach error e on a refinement curve: log-log interpolation between the first level
    at or below e and the one before; None if never reached; the coarsest time if the coarsest
    level is already below e (an upper bound)."""
    for i, (ei, ti) in enumerate(c):
        if ei <= e:
            if i == 0:
                return ti, "coarsest level already below (upper bound)"
            e0, t0 = c[i - 1]
            w = (math.log(e) - math.log(e0)) / (math.log(ei) - math.log(e0))
            return math.exp(math.log(t0) + w * (math.log(ti) - math.log(t0))), "interpolated"
    return None, "not reached"
fjc = curve("focusjet P2 CHOLMOD")
print()
print("per FreeFEM level: focusjet's time to the same error (log-log interpolation) and the ratio")
for r in rows:
    if r[0].startswith("FreeFEM"):
        tj, how_j = time_at(fjc, r[3])
        ratio = f"{r[4] / tj:8.1f}" if tj else "     n/a"
        tjs = f"{tj:.4f}" if tj else "n/a"
        print(f"  {r[0]:34s} h={r[1]:<8.5g} err={r[3]:.2e}  FreeFEM {r[4]:.4f} s  focusjet {tjs} s"
              f"  ratio {ratio}  ({how_j})")
print()
for name in sorted({r[0] for r in rows if r[0].startswith("FreeFEM")}):
    c = curve(name)
    emin = min(e for e, _ in c)
    tf, how_f = time_at(c, target)
    if tf is not None:
        tj, how_j = time_at(fjc, target)
        if tj is None:
            print(f"{name}: reaches {target:.1e} in {tf:.4f} s; focusjet does not reach it")
            continue
        print(f"{name}: at error {target:.1e}: FreeFEM {tf:.4f} s ({how_f}), focusjet {tj:.4f} s "
              f"({how_j}); ratio FreeFEM/focusjet = {tf / tj:.1f}")
    else:
        tff = [t for e, t in c if e == emin][0]
        tj, how_j = time_at(fjc, emin)
        if tj is None:
            print(f"{name}: best {emin:.2e} in {tff:.4f} s; focusjet does not reach it")
            continue
        print(f"{name}: does not reach {target:.1e} (best {emin:.2e}, "
              f"{tff:.4f} s); focusjet reaches {emin:.2e} in {tj:.4f} s ({how_j}); "
              f"ratio FreeFEM/focusjet at {emin:.2e} = {tff / tj:.0f} (a lower bound at {target:.0e})")
PY
