#!/usr/bin/env bash
# Runs the benchmarks with enough samples and prints the medians (and Catch2's means): the
# full output on stderr, then every MEDIAN line (wherever it starts in a line) on stdout.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MOTIONCUE_BUILD_DIR:-$here/build}
"$build/bin/motioncue_bench" "[benchmark]" --benchmark-samples 100 "$@" | tee /dev/stderr | grep -o 'MEDIAN .*' || true
# The simulator bridges (issue 18): 20 000 packets/s for 3 s per bridge over UDP on lo.
"$build/bin/motioncue_bench_bridges" 20000 3 | tee /dev/stderr | grep -o 'MEDIAN .*' || true
