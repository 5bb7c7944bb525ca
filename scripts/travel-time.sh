#!/usr/bin/env bash
# The travel-time jam experiment of docs/travel-time.md on ch4-robust (defaults of `bagflow travel-time`:
# ramp to 3 x peak, held 3600 s, bottleneck tracks at 0.3 m/s, gridlock stop off). Keeps the printed table,
# travel_time.csv, travel_time_fit.yaml, fundamental_diagram.csv and the plots in results/travel-time/;
# the SUMO run stays in WORK_DIR. Usage: scripts/travel-time.sh BAGFLOW WORK_DIR
set -euo pipefail
bagflow=${1:?usage: travel-time.sh BAGFLOW WORK_DIR}
work=${2:?usage: travel-time.sh BAGFLOW WORK_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
kept="$root/results/travel-time"
mkdir -p "$work" "$kept"
"$bagflow" travel-time "$root/scenarios/ch4-robust.yaml" --out "$work/ch4-robust" \
  >"$kept/ch4-robust-travel_time.txt"
for f in travel_time.csv travel_time_fit.yaml fundamental_diagram.csv travel_time.png \
  travel_time_scatter.png fundamental_diagram.png; do
  cp "$work/ch4-robust/$f" "$kept/ch4-robust-$f"
done
cat "$kept/ch4-robust-travel_time.txt"
