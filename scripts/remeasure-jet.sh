#!/usr/bin/env bash
# Measures the jet width and the crater roughness (jet_width_over_d, crater_roughness_d_over_Rc;
# docs/granular_jet.md) of finished granular.jet runs written before focusjet measured them: each
# run's impact is run again from its own withdraw checkpoint, with its own resolved case, into
# RUN/remeasured/. A restart reproduces the impact bitwise at the same thread count, so the
# re-run's V_jet must equal the run's; analysis/gap_tables.py takes the width from there and says
# where the two V_jet differ. Resumable: a run already re-measured (or measured) is skipped.
# Usage: scripts/remeasure-jet.sh FOCUSJET ROOT...   (every run directory below each ROOT)
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 FOCUSJET ROOT..." >&2
  exit 2
fi
bin=$1
shift
done=0 skipped=0
while IFS= read -r -d '' summary; do
  run=$(dirname "$summary")
  case "$run" in */remeasured) continue ;; esac
  grep -q '"run_kind": "granular.jet"' "$summary" || continue
  grep -q '"status": "ok"' "$summary" || continue
  if grep -q '"jet_width_over_d"\|"jet_width_over_d_missing_reason"' "$summary" ||
     { [ -f "$run/remeasured/summary.json" ] &&
       grep -q '"status": "ok"' "$run/remeasured/summary.json"; }; then
    skipped=$((skipped + 1))
    continue
  fi
  if [ ! -f "$run/checkpoints/withdraw.restart" ]; then
    echo "error: $run has no checkpoints/withdraw.restart to re-run its impact from" >&2
    exit 1
  fi
  threads=$(sed -n 's/^ *"threads": \([0-9]*\).*/\1/p' "$summary" | head -n 1)
  "$bin" -q --threads "${threads:-1}" run "$run/case.resolved.toml" \
    --set granular_jet.from_checkpoint=checkpoints/withdraw.restart \
    --set granular_jet.write_checkpoints=false -o "$run/remeasured" --force
  done=$((done + 1))
  echo "re-measured $run"
done < <(find "$@" -name summary.json -print0 | sort -z)
echo "remeasure-jet: $done re-measured, $skipped already measured"
