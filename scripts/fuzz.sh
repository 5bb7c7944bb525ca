#!/usr/bin/env bash
# The scenario fuzz target (docs/testing.md, "Fuzzing"): builds build-fuzz with clang (libFuzzer, ASan,
# UBSan) and runs it over a scratch copy of fuzz/corpus for SECONDS (default 60). Exits non-zero on a crash,
# leaving the input in build-fuzz/artifacts/; prints libFuzzer's last status line (executions, coverage).
#
#   bash scripts/fuzz.sh          # the 60-s run of CI
#   bash scripts/fuzz.sh 3600     # a longer campaign
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
build="${BAGFLOW_FUZZ_BUILD:-build-fuzz}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DBAGFLOW_FUZZ=ON -DBAGFLOW_BUILD_TESTS=OFF -DBAGFLOW_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target bagflow_scenario_fuzz
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp fuzz/corpus/* "$work/"  # new inputs go to the scratch copy; the committed corpus stays as it is
mkdir -p "$build/artifacts"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
"$build/fuzz/bagflow_scenario_fuzz" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=16384 -timeout=20 -rss_limit_mb=4096 -malloc_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$build/artifacts/" "$work" >"$build/fuzz.log" 2>&1 || status=$?
grep -E "^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE)" "$build/fuzz.log" | tail -1
grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build/fuzz.log" || true
if [ "$status" -ne 0 ]; then
  echo "fuzz: the target failed (exit $status); see $build/fuzz.log and $build/artifacts/" >&2
  tail -40 "$build/fuzz.log" >&2
fi
exit "$status"
