#!/usr/bin/env bash
# Installs what is missing, builds bagflow and runs the main job: a SUMO co-simulation of the default reference
# scenario (terminal, ILP-MPC, `bagflow run` with no arguments), printing its KPI table. The run directory is
# runs/terminal-sumo-ilp/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD_DIR="${BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$BUILD_DIR" -j2 --target bagflow
"$BUILD_DIR/apps/bagflow" run
