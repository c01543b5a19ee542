#!/usr/bin/env bash
# Smoke test of one documented case: `focusjet check` and `focusjet run` must succeed, with the
# overrides of the case's `# smoke: --set k=v ...` line (to shrink it), and summary.json must say
# status ok. Then the run's case.resolved.toml is run again (from the case's directory, where its
# relative paths point) and must give the same case hash and the same numbers.
# Usage: run_case.sh FOCUSJET CASE OUTDIR (absolute paths)
set -euo pipefail
bin=$1 case=$2 out=$3
overrides=$(sed -n 's/^# *smoke: *//p' "$case" | head -n 1)
rm -rf "$out"
# shellcheck disable=SC2086
"$bin" check "$case" $overrides >/dev/null
# shellcheck disable=SC2086
"$bin" -q run "$case" -o "$out" $overrides
test -s "$out/summary.json"
test -s "$out/case.resolved.toml"
test -s "$out/log.txt"
grep -q '"status": "ok"' "$out/summary.json"
if grep -q 'non_finite_keys' "$out/summary.json"; then
  echo "summary.json has non-finite values:"; grep -A3 non_finite_keys "$out/summary.json"; exit 1
fi
(cd "$(dirname "$case")" && "$bin" -q run "$out/case.resolved.toml" -o "$out/resolved")
python3 "$(dirname "$0")/same_numbers.py" "$out/summary.json" "$out/resolved/summary.json"
echo "smoke ok: $case $overrides"
