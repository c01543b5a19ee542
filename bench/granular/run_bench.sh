#!/usr/bin/env bash
# Tube-scene DEM benchmark: focusjet against Debian's LIGGGHTS 3.8 side by side, same packings,
# same physics (hertz + tangential history + cohesion sjkr + rolling_friction epsd2, glass
# E 630 MPa, e 0.2, mu 0.5, mu_r 0.05), same dt (0.2 Rayleigh time) and skin (0.1 d), mesh walls
# tube.stl + bottom.stl; see the baseline's README.md and in.bench.liggghts.
#
#   FOCUSJET_DEM_BASELINE=/path/to/dem-baseline bash bench/granular/run_bench.sh [BUILD_DIR]
#   (BUILD_DIR default: ./build). FOCUSJET_DEM_BASELINE (required; not part of the repository):
#   the LIGGGHTS baseline folder with in.bench.liggghts, meshes/ and data/settled_N*.data.gz.
# env: NLIST ("10000 20000 35000"), THREADS ("1 2"), NSTEPS (1000), WARMUP (100), REPS (3),
#      SCRATCH (BUILD_DIR/bench-granular),
#      PIN (both: in every round the 1-thread / 1-rank runs of both codes run twice, pinned with
#      taskset to CPU 0 and to CPU 1, the order alternating by round; alt: one of them, CPU 0 in
#      odd rounds and CPU 1 in even ones; a number: always that CPU; empty: not pinned)
# Pinning: the two vCPUs of the CI machines often run at speeds up to 30 % apart, changing within
# minutes; unpinned, a 1-thread run lands on either, so a per-core ratio then also measures
# which vCPU each code got. Pinned, both codes run on the same vCPU seconds apart.
# Thread scaling on such vCPUs: a 2-thread run uses both, so the most it can reach is the sum of
# the two 1-thread rates. Against the 1-thread run on the faster vCPU that is below 2 (1.77 when
# they differ by 30 %), against the slower one above 2 (2.3). PIN=both therefore reports the
# scaling of each round against each vCPU and against the mean of the two 1-thread rates (the
# expected rate of an unpinned 1-thread run; its ceiling is exactly 2 for any speed difference).
# INTERLEAVE (12; 0: skip): after the rounds, focusjet's 1 -> 2 thread scaling is also measured
# within one process (bench_dem_scene --interleave: rounds of 1 thread on CPU 0, 1 thread on
# CPU 1 and 2 threads, 200 steps each, one trajectory), which no change of the machine's speed
# between separate runs enters; the "thread scaling ... (interleaved in one process)" lines.
# Each (N, threads) pair runs focusjet and LIGGGHTS back to back, REPS times over the whole list
# (the rounds interleave, so a slow spell of the machine hits both codes); the table gives the
# medians over the rounds and the ratio of the medians, the spread line the range of the per-round
# ratios.
# Needs: apt-get install -y liggghts (brings openmpi). Rates are wall-clock particle-steps per
# second of the timed loop (LIGGGHTS: "Loop time" of its 2nd run; focusjet: the driver's loop);
# the cpu columns divide by the loop's CPU seconds instead (LIGGGHTS 1 rank: process CPU of the
# run minus that of a 0-step run; focusjet: process CPU clock around the loop), which is less
# sensitive to other jobs on the cores. Memory: LIGGGHTS' "Memory usage per processor" x ranks / N;
# focusjet: growth of the resident set from before the particles were added to after warm-up / N.
# focusjet runs twice per (N, threads, round): as the LIGGGHTS deck, without per-contact energy
# bookkeeping (--no-energy; the deck computes none), the "focusjet" columns; and with it (the
# default of focusjet cases: elastic energy and five dissipation buckets), the "fj+energy"
# columns. Both give bitwise the same trajectories (the driver's traj_hash).
# The last line is exactly: speedup_vs_liggghts N=20000 threads=1: <ratio>  (wall-clock rates,
# focusjet as the deck: no energy bookkeeping).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$(cd "${1:-$HERE/../../build}" && pwd)
ANCHOR=${FOCUSJET_DEM_BASELINE:-}
if [ -z "$ANCHOR" ] || [ ! -f "$ANCHOR/in.bench.liggghts" ]; then
  echo "run_bench.sh: set FOCUSJET_DEM_BASELINE=/path/to/dem-baseline (the LIGGGHTS baseline" \
       "folder with in.bench.liggghts, meshes/ and data/settled_N*.data.gz); got '$ANCHOR'" >&2
  exit 2
fi
NLIST=${NLIST:-"10000 20000 35000"}
THREADS=${THREADS:-"1 2"}
NSTEPS=${NSTEPS:-1000}
WARMUP=${WARMUP:-100}
REPS=${REPS:-3}
SCRATCH=${SCRATCH:-$BUILD/bench-granular}
DRIVER=$BUILD/bench/granular/bench_dem_scene
MPIRUN="mpirun --allow-run-as-root --oversubscribe"
PIN=${PIN-both}
INTERLEAVE=${INTERLEAVE:-12}
CPU=0  # (the CPU of the next 1-thread runs, set per round and run)
pin() { if [ "$1" = 1 ] && [ -n "$PIN" ]; then echo "taskset -c $CPU"; fi; }  # pin THREADS

mkdir -p "$SCRATCH/data" "$SCRATCH/logs"
cp "$ANCHOR/in.bench.liggghts" "$SCRATCH/"
cp -r "$ANCHOR/meshes" "$SCRATCH/"
chmod -R u+w "$SCRATCH"
for N in $NLIST; do
  [ -f "$SCRATCH/data/settled_N$N.data" ] || zcat "$ANCHOR/data/settled_N$N.data.gz" > "$SCRATCH/data/settled_N$N.data"
done
cd "$SCRATCH"
have_lig=1; command -v liggghts > /dev/null || { have_lig=0; echo "liggghts not installed (apt-get install -y liggghts): LIGGGHTS columns n/a"; }
have_fj=1; [ -x "$DRIVER" ] || { have_fj=0; echo "driver $DRIVER not built: focusjet columns n/a"; }

cpu_of() { awk '{print $1 + $2}' "$1"; }  # user + sys seconds from /usr/bin/time -f "%U %S"

# liggghts_run N NP NSTEPS TAG -> logs/TAG.log (+ .time)
liggghts_run() {
  local N=$1 np=$2 ns=$3 tag=$4
  local cmd=(liggghts -in in.bench.liggghts -var N "$N" -var PX "$np" -var NSTEPS "$ns" -var WARMUP "$WARMUP" -log "logs/$tag.log")
  # (LIGGGHTS 3.8 crashes reading STL under -screen none: the screen goes to a file)
  if [ "$np" = 1 ]; then /usr/bin/time -f "%U %S" -o "logs/$tag.time" $(pin 1) "${cmd[@]}" < /dev/null > "logs/$tag.screen" 2>&1
  else /usr/bin/time -f "%U %S" -o "logs/$tag.time" $MPIRUN -np "$np" "${cmd[@]}" < /dev/null > "logs/$tag.screen" 2>&1; fi
}

declare -A FJ FJC FJM LG LGC LGM RR FJR LGR FJE RRE FJER setup_cpu
if [ $have_lig = 1 ]; then
  for N in $NLIST; do
    liggghts_run "$N" 1 0 "lig_N${N}_setup" || echo "LIGGGHTS set-up run failed (N=$N)"
    setup_cpu[$N]=$(cpu_of "logs/lig_N${N}_setup.time" 2>/dev/null || echo "")
  done
fi
# per-round values are appended (space separated) and reduced to medians below
for r in $(seq "$REPS"); do
for N in $NLIST; do
  lig_setup_cpu=${setup_cpu[$N]:-}
  # the runs of this round: threads[@cpu]; with PIN=both the 1-thread ones on each CPU
  runs=""
  for T in $THREADS; do
    if [ "$T" = 1 ] && [ "$PIN" = both ]; then
      if (( r % 2 )); then runs+=" 1@0 1@1"; else runs+=" 1@1 1@0"; fi
    elif [ "$T" = 1 ] && [ "$PIN" = alt ]; then runs+=" 1@$(( (r - 1) % 2 ))"
    elif [ "$T" = 1 ] && [ -n "$PIN" ]; then runs+=" 1@$PIN"
    else runs+=" $T"; fi
  done
  for run in $runs; do
    T=${run%@*}
    if [ "$run" != "$T" ]; then CPU=${run#*@}; fi
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    fj="" fje="" lg=""
    if [ $have_fj = 1 ]; then
      line=$(OMP_NUM_THREADS=$T OMP_PROC_BIND=false $(pin "$T") "$DRIVER" --data "data/settled_N$N.data" --meshes meshes \
             --steps "$NSTEPS" --warmup "$WARMUP" --threads "$T" 2> "logs/fje_N${N}_t$T.err" | grep '^FOCUSJET' || true)
      echo "$line" > "logs/fje_N${N}_t${T}_r$r.log"
      if [ -n "$line" ]; then
        fje=$(sed -n 's/.*psteps_per_s=\([^ ]*\).*/\1/p' <<< "$line")
        FJE[$N,$T]+=" $fje"
      else
        echo "focusjet (energy on) failed N=$N threads=$T: $(tail -1 logs/fje_N${N}_t$T.err)"
      fi
      line=$(OMP_NUM_THREADS=$T OMP_PROC_BIND=false $(pin "$T") "$DRIVER" --data "data/settled_N$N.data" --meshes meshes \
             --steps "$NSTEPS" --warmup "$WARMUP" --threads "$T" --no-energy 2> "logs/fj_N${N}_t$T.err" | grep '^FOCUSJET' || true)
      echo "$line" > "logs/fj_N${N}_t${T}_r$r.log"
      if [ -n "$line" ]; then
        fj=$(sed -n 's/.*psteps_per_s=\([^ ]*\).*/\1/p' <<< "$line")
        FJ[$N,$T]+=" $fj"
        FJC[$N,$T]+=" $(sed -n 's/.*psteps_per_cpu_s=\([^ ]*\).*/\1/p' <<< "$line")"
        FJM[$N,$T]+=" $(sed -n 's/.*bytes_per_particle=\([^ ]*\).*/\1/p' <<< "$line")"
      else
        echo "focusjet failed N=$N threads=$T: $(tail -1 logs/fj_N${N}_t$T.err)"
      fi
    fi
    if [ $have_lig = 1 ]; then
      if liggghts_run "$N" "$T" "$NSTEPS" "lig_N${N}_np${T}_r$r"; then
        log=logs/lig_N${N}_np${T}_r$r.log
        loop=$(grep '^Loop time' "$log" | tail -1 | awk '{print $4}')
        mem=$(grep '^Memory usage per processor' "$log" | tail -1 | awk '{print $6}')
        lg=$(awk -v n="$N" -v s="$NSTEPS" -v l="$loop" 'BEGIN{printf "%.4e", n*s/l}')
        LG[$N,$T]+=" $lg"
        LGM[$N,$T]+=" $(awk -v m="$mem" -v p="$T" -v n="$N" 'BEGIN{printf "%.1f", m*1048576*p/n}')"
        if [ "$T" = 1 ] && [ -n "$lig_setup_cpu" ]; then
          c=$(cpu_of "logs/lig_N${N}_np1_r$r.time")
          LGC[$N,$T]+=" $(awk -v n="$N" -v s="$NSTEPS" -v c="$c" -v c0="$lig_setup_cpu" 'BEGIN{d=c-c0; if (d>0) printf "%.4e", n*s/d}')"
        fi
      else
        echo "LIGGGHTS failed N=$N np=$T (see $SCRATCH/logs/lig_N${N}_np${T}_r$r.screen)"
      fi
    fi
    if [ -n "$fj" ] && [ -n "$lg" ]; then RR[$N,$T]+=" $(awk -v a="$fj" -v b="$lg" 'BEGIN{printf "%.2f", a/b}')"; fi
    if [ -n "$fje" ] && [ -n "$lg" ]; then RRE[$N,$T]+=" $(awk -v a="$fje" -v b="$lg" 'BEGIN{printf "%.2f", a/b}')"; fi
    # per round and run: the 1-thread ones by CPU (u: unpinned)
    c=u; if [ "$run" != "$T" ]; then c=$CPU; fi
    FJR[$N,$T,$r,$c]=$fj LGR[$N,$T,$r,$c]=$lg FJER[$N,$T,$r,$c]=$fje
    echo "round $r: ran N=$N threads=$T$( [ "$c" != u ] && echo " on CPU $CPU") (loadavg before: $load) focusjet ${fj:-n/a} fj+energy ${fje:-n/a} LIGGGHTS ${lg:-n/a}"
  done
done
done
# (the mean of the two middle values for an even count)
median() { printf '%s\n' $1 | awk 'NF' | sort -g | awk '{a[NR]=$1} END{if (NR % 2) print a[(NR+1)/2]; else if (NR) printf "%.4e\n", (a[NR/2] + a[NR/2+1]) / 2}'; }
for key in "${!FJ[@]}"; do FJ[$key]=$(median "${FJ[$key]}"); done
for key in "${!FJE[@]}"; do FJE[$key]=$(median "${FJE[$key]}"); done
for key in "${!FJC[@]}"; do FJC[$key]=$(median "${FJC[$key]}"); done
for key in "${!FJM[@]}"; do FJM[$key]=$(median "${FJM[$key]}" | awk '{printf "%.1f", $1}'); done
for key in "${!LG[@]}"; do LG[$key]=$(median "${LG[$key]}"); done
for key in "${!LGC[@]}"; do LGC[$key]=$(median "${LGC[$key]}"); done
for key in "${!LGM[@]}"; do LGM[$key]=$(median "${LGM[$key]}" | awk '{printf "%.1f", $1}'); done

ratio() { awk -v a="${1:-}" -v b="${2:-}" 'BEGIN{if (a+0>0 && b+0>0) printf "%.2f", a/b; else print "n/a"}'; }
echo
echo "Tube scene, dense packing, $NSTEPS steps after $WARMUP warm-up; particle-steps per second (medians of $REPS rounds$( [ "$PIN" = both ] && echo "; 1 thread: of the runs on both CPUs"))"
echo "focusjet: no energy bookkeeping, as the LIGGGHTS deck; fj+energy: with it (the default of focusjet cases)"
printf "%-7s %-3s | %-11s %-11s %-6s | %-11s %-6s | %-11s %-11s %-6s | %-9s %-9s\n" N thr focusjet liggghts ratio fj+energy ratio fj_cpu lig_cpu ratio fj_B/part lig_B/part
for N in $NLIST; do
  for T in $THREADS; do
    printf "%-7s %-3s | %-11s %-11s %-6s | %-11s %-6s | %-11s %-11s %-6s | %-9s %-9s\n" "$N" "$T" \
      "${FJ[$N,$T]:-n/a}" "${LG[$N,$T]:-n/a}" "$(ratio "${FJ[$N,$T]:-}" "${LG[$N,$T]:-}")" \
      "${FJE[$N,$T]:-n/a}" "$(ratio "${FJE[$N,$T]:-}" "${LG[$N,$T]:-}")" \
      "${FJC[$N,$T]:-n/a}" "${LGC[$N,$T]:-n/a}" "$(ratio "${FJC[$N,$T]:-}" "${LGC[$N,$T]:-}")" \
      "${FJM[$N,$T]:-n/a}" "${LGM[$N,$T]:-n/a}"
  done
done
for N in $NLIST; do
  for T in $THREADS; do
    echo "per-round ratios N=$N threads=$T: focusjet${RR[$N,$T]:- n/a} (median $(median "${RR[$N,$T]:-}" | awk '{printf "%.2f", $1}')); fj+energy${RRE[$N,$T]:- n/a} (median $(median "${RRE[$N,$T]:-}" | awk '{printf "%.2f", $1}'))"
  done
done
# thread scaling within each round (the 1- and 2-thread runs of a round are minutes apart at
# most, so a slow spell of the machine between rounds does not enter), and its median: the
# 2-thread rate over the round's 1-thread rate, against the mean of the 1-thread rates on both
# CPUs when there are both (PIN=both; see the top), and against each CPU's alone
# scale2 A2 B1 [C1]: A2 / B1, or A2 / mean(B1, C1)
scale2() { awk -v a="${1:-}" -v b="${2:-}" -v c="${3:-}" 'BEGIN{if (c != "") { if (c+0>0) b = (b + c) / 2; else b = 0 }
  if (a+0>0 && b+0>0) printf "%.2f", a/b}'; }
# scaling_line N LABEL CPUS...: a CPU each: against it; two: their mean; "round": the round's one
# 1-thread run, on the CPU it was pinned to (PIN=alt or a number) or unpinned
scaling_line() {
  local N=$1 label=$2 fs="" fes="" ls=""; shift 2
  for r in $(seq "$REPS"); do
    local k1=() k2=() k3=() c
    for c in "$@"; do
      if [ "$c" = round ]; then
        c=u; if [ "$PIN" = alt ]; then c=$(( (r - 1) % 2 )); elif [ -n "$PIN" ]; then c=$PIN; fi
      fi
      k1+=("${FJR[$N,1,$r,$c]:-}"); k2+=("${FJER[$N,1,$r,$c]:-}"); k3+=("${LGR[$N,1,$r,$c]:-}")
    done
    fs+=" $(scale2 "${FJR[$N,2,$r,u]:-}" "${k1[@]}")"
    fes+=" $(scale2 "${FJER[$N,2,$r,u]:-}" "${k2[@]}")"
    ls+=" $(scale2 "${LGR[$N,2,$r,u]:-}" "${k3[@]}")"
  done
  echo "thread scaling per round N=$N$label: focusjet${fs} (median $(median "$fs" | awk '{printf "%.2f", $1}')), fj+energy${fes} (median $(median "$fes" | awk '{printf "%.2f", $1}')), LIGGGHTS${ls} (median $(median "$ls" | awk '{printf "%.2f", $1}'))"
}
for N in $NLIST; do
  if [ "$PIN" = both ]; then
    scaling_line "$N" " (against the mean of the 1-thread runs on CPU 0 and CPU 1)" 0 1
    scaling_line "$N" " (against the 1-thread run on CPU 0)" 0
    scaling_line "$N" " (against the 1-thread run on CPU 1)" 1
  else
    scaling_line "$N" "" round
  fi
done
for N in $NLIST; do
  echo "thread scaling N=$N (ratio of the medians): focusjet 1->2: $(ratio "${FJ[$N,2]:-}" "${FJ[$N,1]:-}")x, fj+energy 1->2: $(ratio "${FJE[$N,2]:-}" "${FJE[$N,1]:-}")x, LIGGGHTS 1->2 ranks: $(ratio "${LG[$N,2]:-}" "${LG[$N,1]:-}")x"
done
if [ $have_fj = 1 ] && [ "$INTERLEAVE" -gt 0 ] && [[ " $THREADS " == *" 2 "* ]]; then
  for N in $NLIST; do
    line=$(OMP_NUM_THREADS=2 OMP_PROC_BIND=false "$DRIVER" --data "data/settled_N$N.data" --meshes meshes \
           --steps 200 --warmup "$WARMUP" --threads 2 --no-energy --interleave "$INTERLEAVE" \
           2> "logs/fj_interleave_N$N.err" | tee "logs/fj_interleave_N$N.log" | grep '^INTERLEAVE' || true)
    if [ -n "$line" ]; then
      get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$line"; }
      echo "thread scaling N=$N (interleaved in one process, $INTERLEAVE rounds of 200 steps): focusjet 1->2: median $(get scaling_median)x against the mean of the 1-thread rates on CPU 0 and CPU 1 (rounds $(get scaling_min) to $(get scaling_max)); $(get scaling_vs_cpu0_median)x against CPU 0, $(get scaling_vs_cpu1_median)x against CPU 1"
    else
      echo "focusjet interleaved scaling failed N=$N: $(tail -1 "logs/fj_interleave_N$N.err")"
    fi
  done
fi
echo "loadavg now: $(cut -d' ' -f1-3 /proc/loadavg) (timing is only meaningful on idle cores)"
echo "speedup_vs_liggghts N=20000 threads=1: $(ratio "${FJ[20000,1]:-}" "${LG[20000,1]:-}")"
