#!/usr/bin/env bash
# Chooses the capacity factor f of scenarios/ch4-stress.yaml by its fixed rule and writes the scenario:
# ch4-robust with every track capacity and u_max scaled by the largest f in {0.9, 0.8, …, 0.3} at which the
# nominal MPC loses bags (loss share > 1e-6, above an LP's dust) on the flow plant under at least four of
# the disturbances I–VII. Then runs the Table 4.61 comparison of the chosen scenario on the flow plant
# (and on SUMO with --sumo), keeping the rule's verdicts and each comparison (compare.csv and the printed
# table) in results/ch4-stress/. Usage: scripts/ch4-stress.sh BAGFLOW WORK_DIR [--sumo]
set -euo pipefail
bagflow=${1:?usage: ch4-stress.sh BAGFLOW WORK_DIR [--sumo]}
work=${2:?usage: ch4-stress.sh BAGFLOW WORK_DIR [--sumo]}
sumo=${3:-}
root=$(cd "$(dirname "$0")/.." && pwd)
base="$root/scenarios/ch4-robust.yaml"
kept="$root/results/ch4-stress"
mkdir -p "$work" "$kept"
: >"$kept/rule.txt"
loss() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['kpi']['loss_share'])" "$1"; }
chosen=""
for f in 0.9 0.8 0.7 0.6 0.5 0.4 0.3; do
  losing=0
  left=7
  for d in I II III IV V VI VII; do
    # Four are out of reach (or already met): the rest cannot change this f's verdict.
    if [ $((losing + left)) -lt 4 ] || [ "$losing" -ge 4 ]; then break; fi
    left=$((left - 1))
    out="$work/rule/f$f-$d"
    [ -f "$out/summary.json" ] || "$bagflow" run "$base" --plant flow --controller mpc --disturbance "$d" \
      --capacity-factor "$f" --out "$out" --no-plots >"$work/rule-f$f-$d.log" 2>&1
    l=$(loss "$out/summary.json")
    echo "f=$f $d loss_share=$l" | tee -a "$kept/rule.txt"
    if python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 1e-6 else 1)" "$l"; then losing=$((losing + 1)); fi
  done
  echo "f=$f: MPC loses bags under $losing of I-VII (checked until the verdict was certain)" | tee -a "$kept/rule.txt"
  if [ "$losing" -ge 4 ]; then chosen=$f; break; fi
done
[ -n "$chosen" ] || { echo "no f in 0.9 … 0.3 meets the rule" >&2; exit 1; }
echo "chosen f = $chosen"
python3 - "$base" "$chosen" "$root/scenarios/ch4-stress.yaml" <<'PY'
import math, re, sys
base, f, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
text = open(base).read()
tracks = text[text.index("\ntracks:"):text.index("\nstations:")]
scaled = re.sub(r"capacity_carts: (\d+)",
                lambda m: "capacity_carts: %d" % max(1, math.floor(f * int(m.group(1)) + 1e-9)), tracks)
text = text.replace(tracks, scaled)
text = re.sub(r"u_max_carts_per_min: ([0-9.]+)", lambda m: "u_max_carts_per_min: %g" % (f * float(m.group(1))),
              text)
text = text.replace("name: ch4-robust", "name: ch4-stress", 1)
head = ("# ch4-stress: ch4-robust with every track capacity and u_max scaled by f = %g, the largest f in\n"
        "# {0.9, 0.8, ..., 0.3} at which the nominal MPC loses bags on the flow plant under at least four of\n"
        "# the disturbances I-VII (written by scripts/ch4-stress.sh; docs/stress.md, \"ch4-stress\").\n" % f)
open(out, "w").write(head + text)
PY
"$bagflow" validate "$root/scenarios/ch4-stress.yaml" >/dev/null
ctl=mpc,tb-mpc,tb-mpc-opt
dist=nominal,I,II,III,IV,V,VI,VII
compare() {  # plant
  "$bagflow" compare "$root/scenarios/ch4-stress.yaml" --plant "$1" --controllers "$ctl" --disturbance "$dist" \
    --out "$work/compare-$1" | tee "$kept/compare-$1.txt"
  cp "$work/compare-$1/compare.csv" "$kept/compare-$1.csv"
}
compare flow
if [ "$sumo" = "--sumo" ]; then compare sumo; fi
