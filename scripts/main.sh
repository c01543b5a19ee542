#!/usr/bin/env bash
# The README's main job: installs what is missing, builds (release) and runs the comparison study
# at the paper's size (cases/comparison/figures_quick.toml): the paper's tube with silicone oil
# (liquid jet at H = 30 mm impulsive and 110 mm cavitating, pressure impulse) and with 45 um glass
# beads in the paper's DEM tube 20 grains across (3 packings per L_G, H = 30 and 110 mm, the
# flat surface), L_G = 25 / 50 / 80 (/ 100 liquid) mm, over the matched window; then the
# convergence studies, the paper's figures and report.md with its claims table, all under
# runs/main/. The study's runs are dealt to one MPI rank per core (one thread each); `focusjet
# figures` then finds them finished, runs the convergence studies and draws. Resumable: started
# again, it reuses the finished runs.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
t1=$(date +%s)
./build/focusjet info
ranks=${FOCUSJET_RANKS:-$(nproc)}
# Open MPI refuses root unless told (the study's ranks are this machine's own processes).
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_warn_on_fork=0 \
  mpirun -np "$ranks" --oversubscribe ./build/focusjet --threads 1 run \
  cases/comparison/figures_quick.toml -o runs/main/study
t2=$(date +%s)
./build/focusjet figures --quick -o runs/main
t3=$(date +%s)
echo
sed -n '/## V_jet\/U0 over the matched window/,$p' runs/main/report.md
echo
echo "== main job: build $((t1 - t0)) s, study runs $((t2 - t1)) s on $ranks rank(s)," \
     "convergence studies and figures $((t3 - t2)) s, total $((t3 - t0)) s"
