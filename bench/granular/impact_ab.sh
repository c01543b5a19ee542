#!/usr/bin/env bash
# Side-by-side A/B timing of two focusjet binaries on the impact of a finished granular.jet run:
# each binary re-runs the first IMPACT_S of the impact from the run's own withdraw checkpoint
# (alternating, so both see the same load), and the table gives the median seconds of each timed
# section and the ratio NEW/OLD. A restart continues bitwise, so the last column says whether the
# two binaries wrote the same tip_trajectory.csv and dissipation.csv (a speed change must keep it).
#   bash bench/granular/impact_ab.sh OLD_FOCUSJET NEW_FOCUSJET RUN_DIR SCRATCH_DIR
# env: PAIRS (2), THREADS (2), IMPACT_S (1e-4: the window and the impact's length)
# RUN_DIR: a granular.jet run with checkpoints/withdraw.restart (the 56 d run of
# docs/granular_jet.md, "Cost and what is not measured").
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: $0 OLD_FOCUSJET NEW_FOCUSJET RUN_DIR SCRATCH_DIR" >&2
  exit 2
fi
old=$1 new=$2 run=$3 scratch=$4
PAIRS=${PAIRS:-2} THREADS=${THREADS:-2} IMPACT_S=${IMPACT_S:-1e-4}
if [ ! -f "$run/checkpoints/withdraw.restart" ] || [ ! -f "$run/case.resolved.toml" ]; then
  echo "error: $run has no checkpoints/withdraw.restart or case.resolved.toml" >&2
  exit 1
fi
mkdir -p "$scratch"
for k in $(seq "$PAIRS"); do
  for which in old new; do
    bin=$old
    [ "$which" = new ] && bin=$new
    out="$scratch/$which-$k"
    (cd "$run" && "$bin" -q --threads "$THREADS" run case.resolved.toml --force -o "$out" \
      --set granular_jet.from_checkpoint=checkpoints/withdraw.restart \
      --set granular_jet.write_checkpoints=false \
      --set granular_jet.measurement_time_s="$IMPACT_S" --set granular_jet.vjet_window_s="$IMPACT_S" \
      --set granular_jet.paper_window_s=1e-3)
    echo "pair $k $which: $(sed -n 's/^ *"wall_time_s": \([0-9.]*\).*/\1/p' "$out/summary.json") s"
  done
done
python3 - "$scratch" "$PAIRS" <<'PY'
import json, statistics, sys, filecmp, os
scratch, pairs = sys.argv[1], int(sys.argv[2])
runs = {w: [json.load(open(os.path.join(scratch, f"{w}-{k}", "summary.json")))
            for k in range(1, pairs + 1)] for w in ("old", "new")}
keys = sorted({k for s in runs["old"] + runs["new"] for k in s
               if k.startswith("time_") and k.endswith("_s") and not k.startswith("time_stage")}
              | {"wall_time_s"})
print(f"{'section':<28}{'old [s]':>10}{'new [s]':>10}{'new/old':>10}")
for k in keys:
    a = statistics.median(s.get(k, 0.0) for s in runs["old"])
    b = statistics.median(s.get(k, 0.0) for s in runs["new"])
    name = k[5:-2].replace("_", " ") if k.startswith("time_") else "total (wall)"
    print(f"{name:<28}{a:>10.2f}{b:>10.2f}{(b / a if a > 0 else float('nan')):>10.3f}")
same = all(filecmp.cmp(os.path.join(scratch, "old-1", f), os.path.join(scratch, f"{w}-{k}", f),
                       shallow=False)
           for f in ("tip_trajectory.csv", "dissipation.csv")
           for w in ("old", "new") for k in range(1, pairs + 1))
print("bitwise the same (tip_trajectory.csv, dissipation.csv):", "yes" if same else "NO")
PY
