#!/usr/bin/env bash
# Runs the reference runs (ch2 and ch4 on both plants with static, soa and the MPCs; ch3 on the flow plant)
# and prints one line per run and output file: "<run> <file> <sha-256>" (summary.json without its wall-clock
# times and provenance), plus the run's fallback count. Two builds whose fingerprints agree produce
# byte-identical bags.csv, timeseries.csv and traversals.csv and the same KPIs: the check that a refactoring
# changed no behaviour.
#
#   bash scripts/fingerprint.sh [BAGFLOW] > before.txt   # … change the code, rebuild …
#   bash scripts/fingerprint.sh [BAGFLOW] > after.txt && diff before.txt after.txt
set -euo pipefail
cd "$(dirname "$0")/.."
bagflow="${1:-build/apps/bagflow}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"

runs=(
  "ch2-integrated flow static" "ch2-integrated flow soa" "ch2-integrated flow lp" "ch2-integrated flow ilp"
  "ch2-integrated sumo static" "ch2-integrated sumo soa" "ch2-integrated sumo ilp"
  "ch2-integrated sumo sumo-reroute"
  "ch4-robust flow static" "ch4-robust flow soa" "ch4-robust flow mpc" "ch4-robust flow tb-mpc"
  "ch4-robust flow tb-mpc-opt"
  "ch4-robust sumo static" "ch4-robust sumo soa" "ch4-robust sumo mpc" "ch4-robust sumo tb-mpc"
  "ch3-single-od flow vlp" "ch3-single-od flow two-level"
  "ch4-robust flow tb-mpc V" "ch4-robust sumo mpc IV" "ch3-single-od flow two-level perturbed"
)

for r in "${runs[@]}"; do
  read -r scenario plant controller disturbance <<<"$r"
  disturbance="${disturbance:-nominal}"
  name="$scenario-$plant-$controller-$disturbance"
  dir="$work/$name"
  "$bagflow" run "scenarios/$scenario.yaml" --plant "$plant" --controller "$controller" \
    --disturbance "$disturbance" --out "$dir" --no-plots >/dev/null 2>"$dir.err" ||
    { echo "$name FAILED"; cat "$dir.err" >&2; continue; }
  for f in bags.csv timeseries.csv traversals.csv; do
    if [ -f "$dir/$f" ]; then echo "$name $f $(sha256sum <"$dir/$f" | cut -d' ' -f1)"; fi
  done
  python3 - "$dir/summary.json" "$name" <<'PY'
import hashlib, json, sys
s = json.load(open(sys.argv[1]))
k = s["kpi"]
# summary.json without what may differ between builds: wall-clock times and provenance.
bare = {key: value for key, value in s.items() if key not in ("provenance", "status")}
bare["kpi"] = {key: value for key, value in k.items() if key != "controller_ms"}
digest = hashlib.sha256(json.dumps(bare, sort_keys=True).encode()).hexdigest()
print(f"{sys.argv[2]} summary.json {digest}")
print(f"{sys.argv[2]} kpi fallbacks={k['fallbacks']} delivered={k['bags_delivered']:.6g} "
      f"on_time={k['bags_on_time']:.6g} cost={k['closed_loop_cost']}")
PY
done
