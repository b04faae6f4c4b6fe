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
# Runs a replay on one core; prints "peak_rss_MiB run_rtf engine_rtf engine_wall_s".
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
# The same, three times: the run of the median whole-run real-time factor, and the spread.
# (Single runs on this shared machine spread by up to +-30 %.)
measure3() {
  local dir=$1; shift
  local runs=()
  for i in 1 2 3; do runs+=("$(measure "$dir" "$@")"); done
  printf '%s\n' "${runs[@]}" | sort -k2,2n | awk '{r[NR]=$0; f[NR]=$2} END {print r[2] "  (run x of 3: " f[1] " " f[2] " " f[3] ")"}'
}

{
  echo "# replay at fleet scale, $(date -u +%F) on $(nproc) cores ($(uname -m)); one core per run (taskset)"
  echo "# run: peak_rss_MiB run_real_time_factor engine_real_time_factor engine_wall_time_s"
  h1=$(drive 3600)
  for plant in off on; do
    echo "1h plant=$plant csv decimate 100: $(measure3 "$work/r1_$plant" --input "$h1" --plant "$plant" --decimate 100 --no-figures)"
    echo "1h plant=$plant hdf5 every tick: $(measure3 "$work/h1_$plant" --input "$h1" --plant "$plant" --format hdf5 --no-figures)"
  done
  echo "1h plant=off hdf5 every tick, no compression: $(measure3 "$work/z1_off" --input "$h1" --plant off --format hdf5 --hdf5-deflate 0 --no-figures)"
  echo "1h plant=off hdf5 every tick, figures: $(measure "$work/f1_off" --input "$h1" --plant off --format hdf5)"
  if [[ "${BENCH_LONG:-1}" == 1 ]]; then
    h10=$(drive 36000)
    for plant in off on; do
      echo "10h plant=$plant csv decimate 100: $(measure "$work/r10_$plant" --input "$h10" --plant "$plant" --decimate 100 --no-figures)"
    done
  fi
  # Python: the whole drive in one call vs the C++ replay's engine time (same drive, 600 s).
  # Nine pairs taken in turn, each pair back to back (the host's speed drifts between runs):
  # the C++ replay as a process (the CLI) and as the package's in-process call of the same
  # library function (motioncue.replay); the median of the pairs' ratios, and the fastest call
  # against the fastest replay.
  m10=$(drive 600)
  for plant in off on; do
    "${one_core[@]}" "$py" - "$m10" "$plant" "$cli" "$work/p_$plant" <<'PY'
import json, shutil, statistics, subprocess, sys
import motioncue
drive_file, plant, cli, out = sys.argv[1:5]
config = motioncue.load_engine_config(plant=plant)
drive = motioncue.load_vehicle_csv(drive_file, config.dt_s)
def cpp_engine(in_process):
    shutil.rmtree(out, ignore_errors=True)
    if in_process:
        motioncue.replay(config, "input", drive_file, out, decimate=100)
    else:
        subprocess.run([cli, "replay", "--quiet", "--out", out, "--input", drive_file, "--plant", plant, "--decimate",
                        "100", "--no-figures"], check=True)
    with open(out + "/summary.json") as f:
        return json.load(f)["engine_wall_time_s"]
for in_process in (False, True):
    calls, cpp = [], []
    for _ in range(9):
        calls.append(motioncue.run_drive(config, **drive, decimate=100).call_time_s)
        cpp.append(cpp_engine(in_process))
    ratios = [c / e for c, e in zip(calls, cpp)]
    how = "in-process motioncue.replay" if in_process else "CLI process"
    print(f"600s plant={plant} python run_drive(decimate=100) vs C++ replay ({how}), 9 pairs: call "
          f"{statistics.median(calls):.3f} s, C++ engine time {statistics.median(cpp):.3f} s (medians); "
          f"call/C++ engine: median of pairs {statistics.median(ratios):.3f} (quartiles "
          f"{statistics.quantiles(ratios, n=4)[0]:.3f}-{statistics.quantiles(ratios, n=4)[2]:.3f}), "
          f"fastest/fastest {min(calls) / min(cpp):.3f}")
PY
  done
} | tee "$out"
