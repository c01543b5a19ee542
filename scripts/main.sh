#!/usr/bin/env bash
# The README's main job: installs what is missing, builds (release) and runs the default
# comparison study, `focusjet figures --quick`: the paper's tube with silicone oil (liquid jet,
# pressure impulse) and with 45 um glass beads (DEM, scaled tube) side by side at
# L_G = 25 / 50 / 80 mm (DEM at H = 30 / 70 / 110 mm, liquid at 30 mm), the convergence
# studies, the paper's figures and
# report.md with its claims table, all under runs/main/. Resumable: started again, it reuses the
# finished runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
./build/focusjet info
./build/focusjet figures --quick -o runs/main
echo
sed -n '/## The paper/,$p' runs/main/report.md
