#!/usr/bin/env python3
"""The refactoring guard: thesis Cases 1 and 2, plant on (CVODE) and off, replayed by the
built `motioncue`; each run's timeseries.csv must be byte-identical to the baseline (its
SHA-256 in tests/data/baseline/sha256.txt) and its summary.json equal key by key to the stored
one, except the timings and the version (which describe the machine and the build, not the
result).

    baseline.py MOTIONCUE SOURCE_DIR             check (a ctest test)
    baseline.py MOTIONCUE SOURCE_DIR --update    regenerate the baseline

A change that is meant to change behaviour regenerates the baseline in the same commit and
says so in its message; a refactoring never does.
"""
import hashlib
import json
import pathlib
import subprocess
import sys
import tempfile

RUNS = [("thesis_case1", "on"), ("thesis_case1", "off"), ("thesis_case2", "on"), ("thesis_case2", "off")]
# Keys that measure the machine or name the build, not the result.
VOLATILE = {"real_time_factor", "engine_wall_time_s", "run_real_time_factor", "run_wall_time_s",
            "motioncue_version", "git_revision", "config", "input"}


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in VOLATILE}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def differences(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'the baseline' if k in a else 'this run'}")
            else:
                out += differences(a[k], b[k], f"{path}/{k}")
        return out
    return [] if a == b else [f"{path}: baseline {a!r}, this run {b!r}"]


def main():
    tool, src = sys.argv[1], pathlib.Path(sys.argv[2])
    update = "--update" in sys.argv[3:]
    data = src / "tests/data/baseline"
    sums = {}
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        for drive, plant in RUNS:
            name = f"{drive}_plant_{plant}"
            out = pathlib.Path(tmp) / name
            subprocess.run([tool, "replay", "--config", str(src / "config/motioncue.toml"), "--plant", plant,
                            "--scenario", str(src / f"config/scenarios/{drive}.toml"), "--out", str(out),
                            "--no-figures", "--quiet"], check=True)
            sums[name] = hashlib.sha256((out / "timeseries.csv").read_bytes()).hexdigest()
            summary = strip(json.loads((out / "summary.json").read_text()))
            stored = data / f"{name}.summary.json"
            if update:
                stored.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
                continue
            d = differences(strip(json.loads(stored.read_text())), summary)
            print(f"{name}: timeseries.csv sha256 {sums[name]}; summary.json: {len(d)} differences")
            failures += [f"{name} summary.json {x}" for x in d[:10]]
    sum_file = data / "sha256.txt"
    if update:
        sum_file.write_text("".join(f"{v}  {k}\n" for k, v in sums.items()))
        print(f"baseline written to {data}")
        return 0
    expected = dict(reversed(line.split()) for line in sum_file.read_text().splitlines() if line.strip())
    for k, v in sums.items():
        if expected.get(k) != v:
            failures.append(f"{k} timeseries.csv: sha256 {v}, baseline {expected.get(k)}")
    for f in failures:
        print("DIFFERS: " + f)
    print("baseline: " + ("identical" if not failures else f"{len(failures)} differences"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
