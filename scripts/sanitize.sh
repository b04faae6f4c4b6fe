#!/usr/bin/env bash
# Sanitizer builds beyond CI's (docs/testing.md):
#   scripts/sanitize.sh tsan    ThreadSanitizer: builds build/tsan (Clang, -fsanitize=thread)
#                               and runs the daemon's tests (threads, lock-free hand-offs,
#                               memq://) with tests/sanitizers/tsan.supp
#   scripts/sanitize.sh asan    the ASan+UBSan unit tests of build/sanitize (what CI runs)
# Run scripts/setup.sh first (packages, .venv, .deps).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=$(nproc 2>/dev/null || echo 2)
proxsuite_dir=$(ls -d "$here"/.venv/lib/python3*/site-packages/cmeel.prefix/lib/cmake/proxsuite 2>/dev/null | head -1)
daqp_src="$here/.deps/daqp-0.11.0/csrc"
[[ -n "$proxsuite_dir" && -d "$daqp_src" ]] || { echo "run scripts/setup.sh first" >&2; exit 1; }
configure() {  # dir sanitizers [more cmake args]
  local dir=$1 san=$2
  shift 2
  cmake -S "$here" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_C_FLAGS_SANITIZE="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only" \
    -DMOTIONCUE_SANITIZE="$san" -DMOTIONCUE_BUILD_BENCHMARKS=OFF -DMOTIONCUE_BUILD_PYTHON=OFF -DMOTIONCUE_LCM_JAVA=OFF \
    -DMOTIONCUE_UNITY_BATCH_SIZE=6 \
    -Dproxsuite_DIR="$proxsuite_dir" -DMOTIONCUE_DAQP_SOURCE_DIR="$daqp_src" "$@" >/dev/null
}
case "${1:-}" in
  tsan)
    dir="$here/build/tsan"
    configure "$dir" thread
    cmake --build "$dir" --parallel "$jobs" --target motioncue_daemon_tests
    # halt_on_error: the first report fails the run; second_deadlock_stack for lock reports.
    export TSAN_OPTIONS="suppressions=$here/tests/sanitizers/tsan.supp halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
    "$dir/bin/motioncue_daemon_tests" "${@:2}"
    ;;
  asan)
    ctest --test-dir "$here/build/sanitize" --output-on-failure -j"$jobs" -LE "^(daemon|regression|install|benchmark)$"
    ;;
  *)
    echo "usage: scripts/sanitize.sh tsan [catch2 test spec] | asan" >&2
    exit 2
    ;;
esac
