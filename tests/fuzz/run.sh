#!/usr/bin/env bash
# Runs one fuzz harness of a sanitizer tree for a bounded time:
#   tests/fuzz/run.sh SANITIZER_BUILD_DIR NAME SECONDS [CORPUS_DIR]
# on its seeds (tests/fuzz/corpus/NAME and the config/ files it reads) plus CORPUS_DIR, where
# new inputs go (default: a fresh temporary folder, removed afterwards; scripts/fuzz.sh keeps
# one per harness under the tree). Exit 0 when the time ran out clean; non-zero on any
# finding, whose input is kept as SANITIZER_BUILD_DIR/fuzz/artifacts/NAME-crash-*.
set -euo pipefail
build=$1 name=$2 seconds=$3 corpus=${4:-}
bin="$build/bin/fuzz_$name"
[[ -x "$bin" ]] || { echo "fuzz: $bin is not built (scripts/setup.sh builds the sanitizer tree)" >&2; exit 1; }
seeds=()
while IFS= read -r d; do
  [[ -n "$d" && -d "$d" ]] && seeds+=("$d")  # (an empty corpus folder is not in git)
done < "$build/fuzz/$name.seeds"
artifacts="$build/fuzz/artifacts"
mkdir -p "$artifacts"
tmp=""
if [[ -z "$corpus" ]]; then
  tmp=$(mktemp -d)
  corpus=$tmp
  trap 'rm -rf "$tmp"' EXIT
fi
mkdir -p "$corpus"
# -timeout: one input running 10 s is a finding (unbounded work); -rss_limit_mb: so is 2 GB.
# Leak detection stays on (ASan's default): a leak is a finding too.
# The fuzzer's stderr goes to a file and its last 120 lines to ours after it ended, so that
# whoever reads this script's output (ctest, scripts/fuzz.sh's count of executions) reads all
# of them, also after a finding. (A process substitution, as before, could still be writing
# when this script had exited.)
errlog=$(mktemp)
trap 'rm -rf "$tmp" "$errlog"' EXIT
rc=0
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
  -artifact_prefix="$artifacts/$name-" "$corpus" "${seeds[@]}" 2> "$errlog" || rc=$?
tail -n 120 "$errlog" >&2
exit $rc
