#!/usr/bin/env bash
# The capacity curves of the two physical reference scenarios on both plants (docs/stress.md): runs
# `bagflow stress` into WORK_DIR (resuming what is there) and keeps each study's capacity.csv and stress.csv
# in results/ as stress-<scenario>-<plant>-{capacity,points}.csv. Usage: scripts/stress-results.sh BAGFLOW WORK_DIR
set -euo pipefail
bagflow=$(realpath "${1:?usage: stress-results.sh BAGFLOW WORK_DIR}")
work=${2:?usage: stress-results.sh BAGFLOW WORK_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work" "$root/results"
cd "$work"
study() {  # name scenario plant controllers demand-factors [fleet-factors]
  local fleet=()
  [ -n "${6:-}" ] && fleet=(--fleet-factors "$6")
  "$bagflow" stress "$root/scenarios/$2.yaml" --plant "$3" --controllers "$4" --demand-factors "$5" \
    "${fleet[@]}" --out "$1" --jobs 2 2>"$1.progress.log"
  cp "$1/capacity.csv" "$root/results/stress-$2-$3-capacity.csv"
  cp "$1/stress.csv" "$root/results/stress-$2-$3-points.csv"
}
study ch2-flow ch2-integrated flow static,soa,lp,ilp 0.5:2.0:0.1 0.2:1.2:0.1
study ch2-sumo ch2-integrated sumo static,soa,lp,ilp 0.5:2.0:0.25 0.25:1.25:0.25
study ch4-flow ch4-robust flow static,soa,mpc,tb-mpc,tb-mpc-opt 0.5:2.0:0.25 0.25:1.25:0.25
study ch4-sumo ch4-robust sumo static,soa,mpc,tb-mpc,tb-mpc-opt 0.5,1,1.5,2 0.25,0.5,0.75,1
