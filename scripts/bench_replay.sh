#!/usr/bin/env bash
# Replay at fleet scale, measured (issue 17; docs/engine.md): peak RSS of 1 h and 10 h
# seeded drives (plant off and CVODE; the 10 h runs with --decimate 100), the whole-run
# real-time factor of the 1 h drive with the full time series in HDF5 (plant off, CVODE) on
# one core, and the Python package's whole-drive call against the C++ replay's engine time.
# Not part of CI (about 15 min on this machine). Results: output/benchmarks/replay_scale.txt.
#
#   scripts/bench_replay.sh            everything
#   BENCH_LONG=0 scripts/bench_replay.sh   without the 10 h runs
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MOTIONCUE_BUILD_DIR:-$here/build}
cli="$build/bin/motioncue"
py="$here/.venv/bin/python"
work=${BENCH_WORK:-$build/bench_replay}
out="$here/output/benchmarks/replay_scale.txt"
mkdir -p "$work" "$(dirname "$out")"
one_core=(taskset -c 0)

drive() {  # seconds -> file
  local f="$work/drive_$1s.csv"
  [[ -f "$f" ]] || "$py" "$here/scripts/seeded_drive.py" --seed 1 --duration-s "$1" --out "$f"
  echo "$f"
}
# Runs a replay on one core; prints "peak_rss_MiB run_rtf engine_rtf".
measure() {
  local dir=$1; shift
  rm -rf "$dir"
  /usr/bin/time -f "%M" -o "$dir.rss" "${one_core[@]}" "$cli" replay --quiet --out "$dir" "$@"
  "$py" - "$dir" <<'PY'
import json, sys, pathlib
d = pathlib.Path(sys.argv[1])
s = json.loads((d / "summary.json").read_text())
rss = int(pathlib.Path(str(d) + ".rss").read_text().split()[-1]) / 1024
print(f"{rss:.1f} {s['run_real_time_factor']:.0f} {s['real_time_factor']:.0f} {s['engine_wall_time_s']:.3f}")
PY
}

{
  echo "# replay at fleet scale, $(date -u +%F) on $(nproc) cores ($(uname -m)); one core per run (taskset)"
  echo "# run: peak_rss_MiB run_real_time_factor engine_real_time_factor engine_wall_time_s"
  h1=$(drive 3600)
  for plant in off on; do
    echo "1h plant=$plant csv decimate 100: $(measure "$work/r1_$plant" --input "$h1" --plant "$plant" --decimate 100 --no-figures)"
    echo "1h plant=$plant hdf5 every tick: $(measure "$work/h1_$plant" --input "$h1" --plant "$plant" --format hdf5 --no-figures)"
  done
  echo "1h plant=off hdf5 every tick, no compression: $(measure "$work/z1_off" --input "$h1" --plant off --format hdf5 --hdf5-deflate 0 --no-figures)"
  echo "1h plant=off hdf5 every tick, figures: $(measure "$work/f1_off" --input "$h1" --plant off --format hdf5)"
  if [[ "${BENCH_LONG:-1}" == 1 ]]; then
    h10=$(drive 36000)
    for plant in off on; do
      echo "10h plant=$plant csv decimate 100: $(measure "$work/r10_$plant" --input "$h10" --plant "$plant" --decimate 100 --no-figures)"
    done
  fi
  # Python: the whole drive in one call vs the C++ replay's engine time (same drive, 600 s).
  m10=$(drive 600)
  for plant in off on; do
    cpp=$(measure "$work/p_$plant" --input "$m10" --plant "$plant" --decimate 100 --no-figures)
    "${one_core[@]}" "$py" - "$m10" "$plant" "$cpp" <<'PY'
import sys, time, statistics
import motioncue
drive_file, plant, cpp = sys.argv[1], sys.argv[2], sys.argv[3].split()
config = motioncue.load_engine_config(plant=plant)
drive = motioncue.load_vehicle_csv(drive_file, config.dt_s)
calls, engine = [], []
for _ in range(3):
    r = motioncue.run_drive(config, **drive, decimate=100)
    calls.append(r.call_time_s)
    engine.append(r.engine_time_s)
c = statistics.median(calls)
print(f"600s plant={plant} python run_drive(decimate=100): call {c:.3f} s (median of 3), its engine time "
      f"{statistics.median(engine):.3f} s; C++ replay engine time {float(cpp[3]):.3f} s: "
      f"call/C++ engine = {c / float(cpp[3]):.3f}")
PY
  done
} | tee "$out"
