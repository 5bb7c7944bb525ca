#!/usr/bin/env bash
# Installs what is missing, builds bagflow and runs the main job on the default reference scenario.
# Until the SUMO co-simulation exists (issue 7) the main job is `bagflow validate` of ch2-integrated.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD_DIR="${BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$BUILD_DIR" -j2 --target bagflow
"$BUILD_DIR/apps/bagflow" validate scenarios/ch2-integrated.yaml
