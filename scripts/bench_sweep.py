#!/usr/bin/env python3
"""Sweep throughput: the same runs (N tunings x the four shipped drives) through
`python -m motioncue.sweep`'s engine on a Dask LocalCluster and through one
`motioncue replay --jobs W` with every tuning as a --config, alternately, R times; prints the
medians and their ratio (docs/sweeps.md, "Measured"), and appends them to
output/benchmarks/sweep_throughput.txt.

    .venv/bin/python scripts/bench_sweep.py [--tunings 8] [--workers 2] [--repeats 3] [--plant off]

The LocalCluster is started once, before the timing (its start-up is reported apart); the
replay's time includes its start-up. Each repetition uses new tunings (another seed), so that
neither path finds a run done already.
"""
import argparse
import datetime
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(HERE / "python"))
from motioncue import overrides as ov  # noqa: E402
from motioncue import sweep  # noqa: E402


def tunings(base, n, seed):
    ranges = [sweep.Range.parse(r) for r in ("cueing:translational.x.gain=0.2:0.6",
                                             "cueing:tilt.x.rate_limit_degps=4:10",
                                             "cueing:translational.y.gain=0.15:0.35")]
    return [ov.tuning(base, s) for s in sweep.random_sets(base, ranges, n, seed)]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--config", default=str(HERE / "config/motioncue_aggressive.toml"))
    p.add_argument("--tunings", type=int, default=8)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--plant", choices=["on", "off"])
    p.add_argument("--motioncue", default=sweep.DEFAULT_MOTIONCUE, required=sweep.DEFAULT_MOTIONCUE is None,
                   help="the motioncue program (default: this build's; required where the build has none)")
    p.add_argument("--tunings-per-task", type=int, default=1)
    p.add_argument("--runner", choices=["module", "process"], default="module",
                   help="the sweep's: replays in the workers' processes (module) or a motioncue replay per task")
    a = p.parse_args()
    base = ov.BaseConfig.load(a.config)
    drives = [sweep.Drive.of("scenario", str(HERE / d)) for d in sweep.SHIPPED_DRIVES]
    o = sweep.Options(motioncue=a.motioncue, plant=a.plant, runner=a.runner)
    t0 = time.perf_counter()
    client, cluster = sweep.make_client(workers=a.workers)
    startup = time.perf_counter() - t0
    dask_s, replay_s = [], []
    n_runs = a.tunings * len(drives)
    try:
        for k in range(a.repeats):
            for mode in ("replay", "dask") if k % 2 == 0 else ("dask", "replay"):
                ts = tunings(base, a.tunings, seed=1000 + 2 * k + (mode == "dask"))
                with tempfile.TemporaryDirectory(prefix="motioncue-bench-") as d:
                    if mode == "dask":
                        runs = sweep.plan(ts, drives, o)
                        t = time.perf_counter()
                        out = sweep.execute(runs, o, client, tunings_per_task=a.tunings_per_task)
                        dask_s.append(time.perf_counter() - t)
                        assert out.ran == n_runs and not out.failed, out.failed
                    else:
                        engines = [ov.write_tuning(t_, pathlib.Path(d) / f"t{i}") for i, t_ in enumerate(ts)]
                        cmd = [a.motioncue, "replay"]
                        for e in engines:
                            cmd += ["--config", str(e)]
                        for dr in drives:
                            cmd += ["--scenario", dr.abspath]
                        cmd += ["--out", str(pathlib.Path(d) / "out"), "--no-figures", "--quiet",
                                "--jobs", str(a.workers), "--decimate", str(o.decimate)]
                        if a.plant:
                            cmd += ["--plant", a.plant]
                        t = time.perf_counter()
                        subprocess.run(cmd, check=True)
                        replay_s.append(time.perf_counter() - t)
                print(f"repeat {k + 1} {mode}: {(dask_s if mode == 'dask' else replay_s)[-1]:.2f} s", file=sys.stderr)
    finally:
        client.close()
        cluster.close()
    md, mr = statistics.median(dask_s), statistics.median(replay_s)
    line = (f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC: {n_runs} runs "
            f"({a.tunings} tunings x {len(drives)} shipped drives, plant {a.plant or 'as configured'}), "
            f"{a.workers} workers, {a.repeats} repeats, {a.tunings_per_task} tuning(s) per task, runner {a.runner}: LocalCluster median {md:.2f} s ({n_runs / md:.2f} runs/s; "
            f"all {', '.join(f'{x:.2f}' for x in dask_s)}), replay --jobs {a.workers} median {mr:.2f} s "
            f"({n_runs / mr:.2f} runs/s; all {', '.join(f'{x:.2f}' for x in replay_s)}): "
            f"throughput ratio {mr / md:.2f}x; cluster start-up {startup:.1f} s (not in the timing)")
    print(line)
    out = HERE / "output" / "benchmarks" / "sweep_throughput.txt"
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "a") as f:
        f.write(line + "\n")


if __name__ == "__main__":
    main()
