#!/usr/bin/env bash
# A longer fuzz run of every harness (docs/testing.md), after scripts/setup.sh built the
# sanitizer tree:
#   scripts/fuzz.sh [TOTAL_SECONDS=3600] [PARALLEL=1]
# TOTAL_SECONDS is shared equally by the harnesses (3600: an hour in all, 327 s each); PARALLEL
# harnesses run at a time, at nice 19. Each keeps what it found in
# build/sanitize/fuzz/corpus/NAME (grown run after run, not in the tree); findings go to
# build/sanitize/fuzz/artifacts/. Prints each harness's executions and time; exits non-zero
# when any harness found something.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$here/build/sanitize"
total=${1:-3600}
parallel=${2:-1}
mapfile -t names < <(sed -n 's/^set(MOTIONCUE_FUZZ_NAMES //p; s/^    \(.*\))$/\1/p' "$here/tests/fuzz/harnesses.cmake" | tr ' ' '\n' | sed '/^$/d')
each=$(( total / ${#names[@]} ))
logs="$build/fuzz/logs"
mkdir -p "$logs"
echo "fuzz: ${#names[@]} harnesses, ${each} s each, ${parallel} at a time; logs in $logs"
run_one() {
  local n=$1
  if nice -n 19 "$here/tests/fuzz/run.sh" "$build" "$n" "$each" "$build/fuzz/corpus/$n" > "$logs/$n.log" 2>&1; then
    echo "$n: clean: $(grep -E 'stat::number_of_executed_units' "$logs/$n.log" | awk '{print $2}') executions in ${each} s"
  else
    echo "$n: FINDING (see $logs/$n.log and $build/fuzz/artifacts/)"
    return 1
  fi
}
export -f run_one
export here build each logs
printf '%s\n' "${names[@]}" | xargs -P "$parallel" -I{} bash -c 'run_one {}'
