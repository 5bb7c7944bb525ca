#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (docs/testing.md, "Sanitizers"):
# builds build-asan (gcc, -fsanitize=address,undefined, no recovery) and runs ctest there. Arguments go to
# ctest, e.g. `bash scripts/sanitize.sh -R 'Validation|Reliability'`. BAGFLOW_ASAN_TARGETS="network_test
# core_test" builds only those test programs and runs them directly (the fast suites, without ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BAGFLOW_ASAN_BUILD:-build-asan}"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBAGFLOW_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
if [ -n "${BAGFLOW_ASAN_TARGETS:-}" ]; then
  # shellcheck disable=SC2086 # a list of target names
  cmake --build "$build" -j"${JOBS:-2}" --target $BAGFLOW_ASAN_TARGETS
else
  cmake --build "$build" -j"${JOBS:-2}"
fi
# The CLI tests run the sanitized bagflow as a child process: it inherits these.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
if [ -n "${BAGFLOW_ASAN_TARGETS:-}" ]; then
  status=0
  for target in $BAGFLOW_ASAN_TARGETS; do
    program="$(find "$build/tests" -name "$target" -type f -perm -u+x | head -1)"
    echo "== $program"
    "$program" --gtest_brief=1 || status=1
  done
  exit "$status"
else
  ctest --test-dir "$build" -j"${JOBS:-2}" --output-on-failure --timeout 1800 "$@"
fi
