#!/usr/bin/env bash
# Regenerates results/ from scratch: the current figures that README.md and docs/ link to instead of copying.
# Builds what is missing (as scripts/run.sh does), wipes results/, then runs
#   - bagflow compare on the reference scenarios, both plants:
#       ch2-integrated (node view)  flow: static, soa, lp, ilp, nlp            SUMO: static, soa, ilp, sumo-reroute
#       ch4-robust (link view)      flow: static, soa, mpc, tb-mpc, tb-mpc-opt under nominal and I–VII
#                                   SUMO: static, soa, sumo-reroute, mpc, tb-mpc, tb-mpc-opt, nominal
#       ch3-single-od (vertical)    flow: vlp, two-level, nominal and perturbed
#     keeping results/<scenario>-<plant>/compare.csv (run_dir rewritten to runs/<run>), each run's
#     summary.json under runs/, the printed table (compare.txt) and, for ch4 on the flow plant, Fig. 4.65;
#   - bagflow two-level-study, travel-time (both physical scenarios), export-sumo --json (the physics report),
#     synth-feedback (ch4-robust, Y2 = 0, terminal set) and synth-l2 (the 4x4 example's trade-off sweep);
#   - bagflow-bench --json (every bench, no filter) into results/bench.jsonl;
#   - scripts/results_summary.py, which writes results/README.md (markdown tables, machine, commit).
# Run directories go to a temporary directory that is removed at the end; only the files above are kept.
#
#   bash scripts/results.sh            # BUILD_DIR=build by default; SKIP_DEPS=1 skips scripts/install-deps.sh
#
# Duration: about 9 minutes (530 s and 546 s in two runs) on the development machine, 2 cores shared with two
# other engineers' builds while it ran (load average 3.5–6); most of it is ch4-robust on the flow plant
# (40 runs), ch2's NLP-MPC and the benchmarks. results/timings.tsv records each step's wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${SKIP_DEPS:-0}" != 1 ]; then bash scripts/install-deps.sh; fi
BUILD_DIR="${BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD_DIR" -j2 --target bagflow bagflow-bench
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"

bagflow="$BUILD_DIR/apps/bagflow"
bench="$BUILD_DIR/bench/bagflow-bench"
out=results
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rm -rf "$out"
mkdir -p "$out"
printf 'step\twall_s\n' >"$out/timings.tsv"
cat /proc/loadavg >"$out/loadavg-at-start.txt"
start_all=$(date +%s)

# step NAME COMMAND...: runs COMMAND, logs its wall time under NAME.
step() {
  local name="$1" t0 ds
  shift
  echo "results: $name" >&2
  t0=$(date +%s%N)
  "$@"
  ds=$((($(date +%s%N) - t0) / 100000000))  # tenths of a second
  printf '%s\t%d.%d\n' "$name" $((ds / 10)) $((ds % 10)) >>"$out/timings.tsv"
}

# compare NAME SCENARIO PLANT CONTROLLERS [ARGS…]: bagflow compare into $work/NAME, keeps compare.csv (with
# run_dir relative to results/NAME), every run's summary.json, the printed table and any figure it drew.
compare() {
  local name="$1" scenario="$2" plant="$3" controllers="$4"
  shift 4
  mkdir -p "$out/$name"
  "$bagflow" compare "scenarios/$scenario.yaml" --plant "$plant" --controllers "$controllers" "$@" \
    --out "$work/$name" >"$out/$name/compare.txt"
  python3 scripts/results_summary.py keep-compare "$work/$name" "$out/$name"
}

step ch2-integrated-flow compare ch2-integrated-flow ch2-integrated flow static,soa,lp,ilp,nlp
step ch2-integrated-sumo compare ch2-integrated-sumo ch2-integrated sumo static,soa,ilp,sumo-reroute
step ch4-robust-flow compare ch4-robust-flow ch4-robust flow static,soa,mpc,tb-mpc,tb-mpc-opt \
  --disturbance nominal,I,II,III,IV,V,VI,VII
step ch4-robust-sumo compare ch4-robust-sumo ch4-robust sumo static,soa,sumo-reroute,mpc,tb-mpc,tb-mpc-opt
step ch3-single-od-flow compare ch3-single-od-flow ch3-single-od flow vlp,two-level --disturbance nominal,perturbed

two_level_study() {
  mkdir -p "$out/ch3-single-od-two-level-study"
  "$bagflow" two-level-study scenarios/ch3-single-od.yaml --out "$work/two-level-study" \
    >"$out/ch3-single-od-two-level-study/study.txt"
  cp "$work/two-level-study/study.json" "$work/two-level-study/origin_queue.png" \
    "$out/ch3-single-od-two-level-study/"
}
step ch3-two-level-study two_level_study

travel_time() {
  local scenario="$1"
  mkdir -p "$out/$scenario-travel-time"
  "$bagflow" travel-time "scenarios/$scenario.yaml" --experiment ramp --out "$work/$scenario-travel-time" \
    >"$out/$scenario-travel-time/travel_time.txt"
  cp "$work/$scenario-travel-time/travel_time.csv" "$work/$scenario-travel-time/travel_time.png" \
    "$out/$scenario-travel-time/"
}
step ch2-integrated-travel-time travel_time ch2-integrated
step ch4-robust-travel-time travel_time ch4-robust

physics() {
  local scenario="$1"
  mkdir -p "$out/physics"
  "$bagflow" export-sumo "scenarios/$scenario.yaml" --out "$work/export-$scenario" --json \
    >"$work/export-$scenario.json"
  python3 scripts/results_summary.py keep-physics "$work/export-$scenario.json" "$out/physics/$scenario.json"
}
step ch2-integrated-physics physics ch2-integrated
step ch4-robust-physics physics ch4-robust

synth_feedback() {
  "$bagflow" synth-feedback scenarios/ch4-robust.yaml --y2-zero --terminal >"$out/ch4-robust-synth-feedback.txt"
}
step ch4-robust-synth-feedback synth_feedback

l2_sweep() {
  mkdir -p "$out/l2-4x4"
  "$bagflow" synth-l2 --A tests/data/l2-4x4/A.csv --B1 tests/data/l2-4x4/B1.csv --B2 tests/data/l2-4x4/B2.csv \
    --sweep-c-gamma 0.1:100 --plot "$work/tradeoff.png" --json >"$work/l2-sweep.json"
  python3 scripts/results_summary.py keep-l2 "$work/l2-sweep.json" "$out/l2-4x4/sweep.json"
  cp "$work/tradeoff.png" "$out/l2-4x4/"
}
step l2-4x4-sweep l2_sweep

run_bench() { "$bench" --json >"$out/bench.jsonl"; }
step bench run_bench

printf '%s\t%d\n' total "$(($(date +%s) - start_all))" >>"$out/timings.tsv"
# The printed tables name the temporary run directories; keep the names relative.
find "$out" -name '*.txt' -exec sed -i "s|$work/||g" {} +
python3 scripts/results_summary.py readme "$out" >"$out/README.md"
echo "results: written to $out/ (summary: $out/README.md)" >&2
