"""Sweeps: drives x tunings on Dask, one row per run in a table (CSV and Parquet).

    python -m motioncue.sweep --config config/motioncue_aggressive.toml --plant off \\
        --grid cueing:translational.x.gain=0.3,0.4,0.5 --grid cueing:tilt.x.rate_limit_degps=6,8,10 \\
        --out sweep/gain_rate
    python -m motioncue.sweep --random 40 --seed 1 --range cueing:translational.x.gain=0.2:0.6 --out sweep/r
    python -m motioncue.sweep --list tunings.txt --scheduler tcp://head:8786 --out sweep/l

A tuning is a base engine TOML (--config, repeatable) plus overrides FILE:KEY=VALUE
(motioncue.overrides): a grid (--grid, the Cartesian product), a seeded random sample
(--random N --seed S --range ...) or a list (--list FILE, one tuning a line); --set adds an
override to every tuning. Every override is checked against the files, every tuning is
loaded by the C++ loader (`motioncue check`), before anything runs.

Each run (tuning, drive) is a replay of the tuning's two files, written into a temporary
folder on the worker — in the worker's own process through the native module (the default,
--runner module: motioncue.replay, the CLI's library calls) or as one `motioncue replay` per
task (--runner process, the default with another --motioncue); its summary.json and perception scores become a row of
OUT/runs.csv and OUT/runs.parquet with the overrides as columns (runs.jsonl is the journal:
a restarted sweep with the same --out skips the runs already in it). OUT/tunings.csv holds one
row per tuning (mean error index over its drives, worst peak stroke use, guard time) and
OUT/pareto.png plots error index against peak stroke use with the Pareto front marked
(gnuplot). A Dask LocalCluster (one single-threaded worker per core) runs it by default;
--scheduler tcp://host:8786 uses an existing cluster (docs/sweeps.md). A worker that dies
while running a run is replaced, the run retried, and both are reported.

Exit status: 0 all runs done, 1 some runs failed (reported; a restart retries them),
2 bad input (nothing ran).
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import hashlib
import itertools
import json
import math
import os
import pathlib
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from typing import Any, Callable, Iterable, Sequence

from . import overrides as ov



try:  # written by python/CMakeLists.txt into the build tree's copy of the package
    from . import _build_paths
except ImportError:  # the source tree's python/motioncue, imported directly
    _build_paths = None


def _project_root() -> pathlib.Path:
    """The source tree, where the shipped config/ is. This file is python/motioncue/sweep.py
    there, but the venv imports a build tree's copy, BUILD/python/motioncue/sweep.py: the build
    wrote the source tree's path beside it; without that, look upwards for the tree's markers."""
    if _build_paths is not None:
        p = pathlib.Path(_build_paths.SOURCE_DIR).resolve()
        if (p / "config" / "motioncue.toml").is_file():
            return p
    here = pathlib.Path(__file__).resolve()
    for p in here.parents:
        if (p / "scripts" / "setup.sh").is_file() and (p / "config" / "motioncue.toml").is_file():
            return p
    return here.parents[2]


HERE = _project_root()
# This build's motioncue tool (the build the package was imported from; build/bin/motioncue of
# the source tree for the source copy): the one whose library the "module" runner calls. None
# where the build has no tool of its own (MOTIONCUE_BUILD_APPS=OFF, a multi-config generator):
# then --motioncue is required (Options), never another build's tool.
DEFAULT_MOTIONCUE: str | None = (_build_paths.MOTIONCUE_CLI if _build_paths is not None
                                 else str(HERE / "build" / "bin" / "motioncue"))
SHIPPED_DRIVES = ["config/scenarios/thesis_case1.toml", "config/scenarios/thesis_case2.toml",
                  "config/scenarios/double_lane_change.toml", "config/scenarios/hard_brake.toml"]
# summary.json keys that measure the machine or name files, not the result (as
# tests/regression/baseline.py): left out of the table, which is then a function of the run.
VOLATILE = {"real_time_factor", "engine_wall_time_s", "run_real_time_factor", "run_wall_time_s",
            "motioncue_version", "git_revision", "config", "input"}
ERROR_INDEX = "perception.error_index"
PEAK_STROKE_USE = "peak_stroke_use"       # max over the legs of peak_stroke_use_per_leg
GUARD_S = "guard_active_s"
DEFAULT_DECIMATE = 1000                   # the time series is not kept: write little of it


class SweepError(RuntimeError):
    pass


# ---- what to run ----------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Drive:
    kind: str            # "scenario" or "input"
    path: str            # as given
    abspath: str
    digest: str          # of the file's content

    @classmethod
    def of(cls, kind: str, path: str) -> "Drive":
        p = pathlib.Path(path)
        try:
            data = p.read_bytes()
        except OSError as e:
            raise ov.OverrideError(f"{path}: cannot read the {kind}: {e.strerror}") from None
        return cls(kind, path, str(p.resolve()), hashlib.sha256(data).hexdigest()[:16])

    @property
    def stem(self) -> str:
        return pathlib.Path(self.path).stem


@dataclasses.dataclass
class Run:
    tuning_index: int
    tuning: ov.Tuning
    drive_index: int
    drive: Drive
    run_id: str


@dataclasses.dataclass
class Options:
    motioncue: str | None = DEFAULT_MOTIONCUE
    plant: str | None = None          # "on" / "off": override the configurations'
    decimate: int = DEFAULT_DECIMATE
    retries: int = 2                  # runner "process": extra attempts of a task whose replay was killed by a signal
    # "module": each run is motioncue.replay() in the worker's own process (the CLI's library
    # call, the GIL released: no process start per task); "process": `motioncue replay` of the
    # program `motioncue` (another build, or a worker without this package's native module).
    # None: "process" when `motioncue` is another program than this build's, else "module".
    runner: str | None = None
    # Tests only: a flag file; the first module-runner task that removes it kills its worker.
    test_kill_once: str | None = None

    def __post_init__(self):
        if self.motioncue is None:
            raise ov.OverrideError("this build of the package has no motioncue tool of its own "
                                   "(built with MOTIONCUE_BUILD_APPS=OFF or a multi-config generator): "
                                   "pass --motioncue PATH")
        if self.runner is None:
            same = DEFAULT_MOTIONCUE is not None and os.path.abspath(self.motioncue) == os.path.abspath(DEFAULT_MOTIONCUE)
            self.runner = "module" if same else "process"
        if self.runner not in ("module", "process"):
            raise ov.OverrideError(f"runner {self.runner!r}: must be 'module' or 'process'")


def run_id(t: ov.Tuning, d: Drive, o: Options) -> str:
    """Identifies a run by what decides its result: the two files, the drive's content, --plant."""
    h = hashlib.sha256(f"{t.digest()}|{d.digest}|{o.plant or ''}".encode()).hexdigest()
    return h[:16]


def split_values(text: str) -> list[str]:
    """'0.3,0.4,[1, 2]' -> ['0.3', '0.4', '[1, 2]']: commas outside brackets and quotes."""
    out, cur, depth, quote = [], [], 0, None
    for c in text:
        if quote:
            quote = None if c == quote else quote
        elif c in "\"'":
            quote = c
        elif c in "[{":
            depth += 1
        elif c in "]}":
            depth -= 1
        elif c == "," and depth == 0:
            out.append("".join(cur).strip())
            cur = []
            continue
        cur.append(c)
    out.append("".join(cur).strip())
    return [v for v in out if v]


def grid_sets(grids: Sequence[str]) -> list[list[str]]:
    """--grid FILE:KEY=v1,v2 ... -> the Cartesian product as override lists."""
    axes = []
    for g in grids:
        name, eq, values = g.partition("=")
        vals = split_values(values)
        if not eq or not vals:
            raise ov.OverrideError(f"--grid '{g}': write it FILE:KEY=v1,v2,...")
        axes.append([f"{name.strip()}={v}" for v in vals])
    return [list(c) for c in itertools.product(*axes)] if axes else [[]]


@dataclasses.dataclass(frozen=True)
class Range:
    name: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    choices: tuple[str, ...] = ()

    @classmethod
    def parse(cls, text: str) -> "Range":
        """FILE:KEY=lo:hi, FILE:KEY=lo:hi:log or FILE:KEY=a,b,c (a choice)."""
        name, eq, spec = text.partition("=")
        if not eq:
            raise ov.OverrideError(f"--range '{text}': write it FILE:KEY=low:high[:log] or FILE:KEY=a,b,c")
        name = name.strip()
        if "," in spec:
            return cls(name, choices=tuple(split_values(spec)))
        parts = spec.split(":")
        try:
            low, high = float(parts[0]), float(parts[1])
        except (IndexError, ValueError):
            raise ov.OverrideError(f"--range '{text}': '{spec}' is not low:high[:log] (numbers)") from None
        log = len(parts) > 2 and parts[2] == "log"
        if len(parts) > 3 or (len(parts) == 3 and not log) or not (math.isfinite(low) and math.isfinite(high)) \
                or low > high or (log and low <= 0):
            raise ov.OverrideError(f"--range '{text}': need finite low <= high (> 0 for log), optionally ':log'")
        return cls(name, low, high, log)


def _significant(x: float, digits: int = 6) -> float:
    return float(f"{x:.{digits}g}")


def random_sets(base: ov.BaseConfig, ranges: Sequence[Range], n: int, seed: int) -> list[list[str]]:
    """n seeded uniform samples (log-uniform for ':log') of the ranges; integer keys get integers."""
    rng = random.Random(seed)
    out = []
    kinds = {}
    for r in ranges:
        if not r.choices:
            file, key, index, _ = ov.split_override(f"{r.name}=0")
            old = ov._lookup(base.doc_of(file), key, index, r.name, "?", base.path_of(file))
            kinds[r.name] = int if isinstance(old, int) and not isinstance(old, bool) else float
    for _ in range(n):
        s = []
        for r in ranges:
            if r.choices:
                s.append(f"{r.name}={rng.choice(r.choices)}")
                continue
            u = rng.random()
            x = math.exp(math.log(r.low) + u * (math.log(r.high) - math.log(r.low))) if r.log \
                else r.low + u * (r.high - r.low)
            x = int(round(x)) if kinds[r.name] is int else _significant(x)
            s.append(f"{r.name}={ov.toml_value(x)}")
        out.append(s)
    return out


def list_sets(path: str) -> list[list[str]]:
    """A list file: one tuning a line, its overrides separated by spaces; '#' comments; a line
    '-' is the base configuration unchanged."""
    try:
        text = pathlib.Path(path).read_text()
    except OSError as e:
        raise ov.OverrideError(f"{path}: cannot read the list of tunings: {e.strerror}") from None
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        if line == "-":
            out.append([])
            continue
        items = line.split()
        for it in items:
            if "=" not in it or ":" not in it.split("=", 1)[0]:
                raise ov.OverrideError(f"{path}:{n}: '{it}' is not FILE:KEY=VALUE (no spaces inside an override)")
        out.append(items)
    if not out:
        raise ov.OverrideError(f"{path}: no tunings in it")
    return out


def plan(tunings: Sequence[ov.Tuning], drives: Sequence[Drive], o: Options) -> list[Run]:
    runs = []
    for ti, t in enumerate(tunings):
        for di, d in enumerate(drives):
            runs.append(Run(ti, t, di, d, run_id(t, d, o)))
    ids = [r.run_id for r in runs]
    if len(set(ids)) != len(ids):
        dup = next(i for i in ids if ids.count(i) > 1)
        a = [r for r in runs if r.run_id == dup]
        raise ov.OverrideError(f"two runs are the same (tunings {a[0].tuning_index} and {a[1].tuning_index} "
                               f"on {a[0].drive.path}): a tuning is given twice")
    return runs


# ---- one replay (on a worker) -------------------------------------------------------------

def flatten(summary: dict) -> dict[str, Any]:
    """summary.json -> flat columns ('perception.axes.f_x.rms_error_mps2', 'peak_stroke_use_per_leg.1', ...)."""
    out: dict[str, Any] = {}

    def walk(prefix: str, v: Any):
        if isinstance(v, dict):
            for k, x in v.items():
                if k in VOLATILE:
                    continue
                walk(f"{prefix}.{k}" if prefix else k, x)
        elif isinstance(v, list):
            for i, x in enumerate(v, 1):
                walk(f"{prefix}.{i}", x)
        else:
            out[prefix] = v
    walk("", summary)
    legs = summary.get("peak_stroke_use_per_leg")
    if legs:
        out[PEAK_STROKE_USE] = max(legs)
    return out


class ReplayFailed(RuntimeError):
    """A replay that exited non-zero; `retryable` when it was killed by a signal."""

    def __init__(self, message: str, retryable: bool):
        super().__init__(message)
        self.retryable = retryable


def replay_command(motioncue: str, engines: Sequence[str | os.PathLike], drives: Sequence[Drive],
                   out: str | os.PathLike, o: Options, jobs: int = 1) -> list[str]:
    cmd = [motioncue, "replay"]
    for e in engines:
        cmd += ["--config", str(e)]
    for d in drives:
        cmd += [f"--{d.kind}", d.abspath]
    cmd += ["--out", str(out), "--no-figures", "--quiet", "--jobs", str(jobs), "--decimate", str(o.decimate)]
    if o.plant:
        cmd += ["--plant", o.plant]
    return cmd


def read_summaries(out: pathlib.Path, engines: Sequence[pathlib.Path], drives: Sequence[Drive]) -> list[list[dict]]:
    """The summary.json of every (engine, drive) of one replay into `out`, found by the
    configuration and input each names (whatever folders the replay chose)."""
    found = {}
    for f in out.rglob("summary.json"):
        s = json.loads(f.read_text())
        found[(str(pathlib.Path(s.get("config", "")).resolve()), str(pathlib.Path(s.get("input", "")).resolve()))] = s
    result = []
    for e in engines:
        row = []
        for d in drives:
            s = found.get((str(pathlib.Path(e).resolve()), d.abspath))
            if s is None:
                raise ReplayFailed(f"no summary.json for {d.path} in {out}", retryable=False)
            row.append(s)
        result.append(row)
    return result


def _replay_in_process(engines: Sequence[pathlib.Path], drives: Sequence[Drive], out: pathlib.Path, o: Options) -> None:
    """What `motioncue replay --config E... --scenario/--input D... --plant P --decimate N
    --no-figures` does, in this process: the same library calls (configuration loader, drive
    reader, run_replay), so the same summary.json to the bit."""
    try:
        import motioncue
        motioncue.replay  # noqa: B018 (a worker with an older build of the package has none)
    except (ImportError, AttributeError) as err:
        raise ReplayFailed(f"this worker cannot run the replay in its process ({err}); give the sweep "
                           "--runner process (and --motioncue PATH of the tool on the workers)", retryable=False) from None
    if o.test_kill_once:
        try:
            os.remove(o.test_kill_once)
        except FileNotFoundError:
            pass
        else:
            os.kill(os.getpid(), signal.SIGKILL)
    for k, e in enumerate(engines):
        try:
            config = motioncue.load_engine_config(str(e), plant=o.plant)
        except motioncue.ConfigError as err:
            raise ReplayFailed(f"motioncue.replay: {err}", retryable=False) from None
        for j, d in enumerate(drives):
            try:  # a folder per drive by its place (two drives may share a file name)
                motioncue.replay(config, d.kind, d.abspath, out / f"t{k}" / f"d{j}", decimate=o.decimate)
            except motioncue.ConfigError as err:  # names its own file and line
                raise ReplayFailed(f"motioncue.replay: {err}", retryable=False) from None
            except Exception as err:  # the run's own failure (a C++ exception), not the worker's
                raise ReplayFailed(f"motioncue.replay: {d.path}: {type(err).__name__}: {err}", retryable=False) from None


def replay_task(tunings: Sequence[ov.Tuning], drives: Sequence[Drive], o: Options,
                keep: Sequence[str] | None = None) -> dict:
    """Replays tunings on drives, one engine at a time (in this process, or one `motioncue
    replay` for them all with runner "process"), in a private temporary folder; returns
    {'summaries': [[per drive] per tuning], 'worker': ..., 'seconds': ...}."""
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="motioncue-sweep-") as tmp:
        engines = [ov.write_tuning(t, pathlib.Path(tmp) / f"t{k}") for k, t in enumerate(tunings)]
        out = pathlib.Path(tmp) / "report"
        if o.runner == "module":
            _replay_in_process(engines, drives, out, o)
        else:  # "process" (Options checks the name)
            r = subprocess.run(replay_command(o.motioncue, engines, drives, out, o), capture_output=True, text=True)
            if r.returncode != 0:
                why = f"killed by signal {-r.returncode}" if r.returncode < 0 else f"exit {r.returncode}"
                raise ReplayFailed(f"motioncue replay {why}: {r.stderr.strip()[-2000:]}", retryable=r.returncode < 0)
        summaries = read_summaries(out, engines, drives)
        for k, dest in enumerate(keep or []):
            dest = pathlib.Path(dest)
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.rmtree(dest, ignore_errors=True)
            shutil.copytree(engines[k].parent, dest)
            shutil.copytree(out, dest / "report", dirs_exist_ok=True)
    try:
        from distributed import get_worker
        worker = get_worker().address
    except (ImportError, ValueError):
        worker = "local"
    return {"summaries": summaries, "worker": worker, "seconds": time.perf_counter() - t0}


# ---- the table ------------------------------------------------------------------------------

def row_of(run: Run, summary: dict) -> dict[str, Any]:
    row: dict[str, Any] = {
        "run_id": run.run_id,
        "tuning": run.tuning_index,
        "tuning_id": run.tuning.digest(),
        "config": run.tuning.base.given,
        "drive": run.drive.path,
    }
    row.update(run.tuning.values())
    row.update(flatten(summary))
    return row


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    return str(v)


def parse_cell(s: str) -> Any:
    """A CSV cell back to the value written (floats by repr: exact)."""
    if s == "":
        return None
    if s in ("true", "false"):
        return s == "true"
    try:
        return int(s)
    except ValueError:
        pass
    try:
        return float(s)
    except ValueError:
        return s


def columns_of(rows: Sequence[dict]) -> list[str]:
    cols: dict[str, None] = {}
    for r in rows:
        for k in r:
            cols.setdefault(k, None)
    return list(cols)


def _atomic_write(path: pathlib.Path, write: Callable[[pathlib.Path], None]) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    write(tmp)
    os.replace(tmp, path)


def write_csv(path: pathlib.Path, rows: Sequence[dict], cols: Sequence[str] | None = None) -> None:
    cols = list(cols or columns_of(rows))

    def w(p):
        with open(p, "w", newline="") as f:
            wr = csv.writer(f, lineterminator="\n")
            wr.writerow(cols)
            for r in rows:
                wr.writerow([_cell(r.get(c)) for c in cols])
    _atomic_write(path, w)


def read_csv(path: pathlib.Path) -> list[dict]:
    with open(path, newline="") as f:
        return [{k: parse_cell(v) for k, v in r.items()} for r in csv.DictReader(f)]


def arrow_table(rows: Sequence[dict], cols: Sequence[str] | None = None):
    """The rows as a pyarrow Table: numbers float64 where any is fractional, else int64."""
    import pyarrow as pa
    cols = list(cols or columns_of(rows))
    arrays = []
    for c in cols:
        vals = [r.get(c) for r in rows]
        present = [v for v in vals if v is not None]
        if present and all(isinstance(v, bool) for v in present):
            arrays.append(pa.array(vals, type=pa.bool_()))
        elif present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
            arrays.append(pa.array(vals, type=pa.int64()))
        elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
            arrays.append(pa.array([None if v is None else float(v) for v in vals], type=pa.float64()))
        else:
            arrays.append(pa.array([None if v is None else _cell(v) for v in vals], type=pa.string()))
    return pa.table(arrays, names=cols)


def write_parquet(path: pathlib.Path, rows: Sequence[dict], cols: Sequence[str] | None = None) -> None:
    import pyarrow.parquet as pq
    table = arrow_table(rows, cols)
    _atomic_write(path, lambda p: pq.write_table(table, p))


class Journal:
    """OUT/runs.jsonl: one JSON line per finished run, appended and flushed as it finishes, so
    that an interrupted sweep loses nothing it had finished (JSON floats are exact)."""

    def __init__(self, path: pathlib.Path):
        self.path = path
        self.rows: dict[str, dict] = {}
        if path.exists():
            with open(path) as f:
                for line in f:
                    line = line.strip()
                    if not line:
                        continue
                    try:
                        r = json.loads(line)
                    except json.JSONDecodeError:
                        continue  # a line cut by the interruption: that run runs again
                    self.rows[r["run_id"]] = r
        csv_path = path.with_suffix(".csv")
        if csv_path.exists():  # a table from elsewhere (or the journal removed): its rows count as done
            for r in read_csv(csv_path):
                if isinstance(r.get("run_id"), str):
                    self.rows.setdefault(r["run_id"], r)
        self._f = None

    def add(self, row: dict) -> None:
        if self._f is None:
            self._f = open(self.path, "a")
        self._f.write(json.dumps(row, allow_nan=True) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())
        self.rows[row["run_id"]] = row

    def close(self):
        if self._f:
            self._f.close()
            self._f = None


def tuning_rows(rows: Sequence[dict]) -> list[dict]:
    """One row per tuning: its overrides, mean error index over its drives, the worst peak
    stroke use and the total guard time, the number of drives."""
    by: dict[Any, list[dict]] = {}
    for r in rows:
        by.setdefault((r["tuning_id"], r["config"]), []).append(r)
    fixed = {"run_id", "tuning", "tuning_id", "config", "drive"}
    out = []
    for (tid, cfg), rs in by.items():
        first = rs[0]
        o = {"tuning": first["tuning"], "tuning_id": tid, "config": cfg, "drives": len(rs)}
        o.update({k: v for k, v in first.items() if ":" in k and k not in fixed})
        idx = [r.get(ERROR_INDEX) for r in rs]
        o["mean_error_index"] = sum(idx) / len(idx) if all(isinstance(x, (int, float)) for x in idx) else None
        o["max_peak_stroke_use"] = max((r.get(PEAK_STROKE_USE) or 0.0) for r in rs)
        o["guard_active_s"] = sum((r.get(GUARD_S) or 0.0) for r in rs)
        out.append(o)
    out.sort(key=lambda r: (r["tuning"], r["config"]))
    pareto = pareto_front([(r["max_peak_stroke_use"], r["mean_error_index"]) for r in out])
    for k, r in enumerate(out):
        r["pareto"] = k in pareto
    return out


def pareto_front(points: Sequence[tuple[float, float]]) -> set[int]:
    """Indices of the points no other point beats in both coordinates (both minimised)."""
    front = set()
    for i, (x, y) in enumerate(points):
        if x is None or y is None:
            continue
        dominated = any(px is not None and py is not None and px <= x and py <= y and (px < x or py < y)
                        for j, (px, py) in enumerate(points) if j != i)
        if not dominated:
            front.add(i)
    return front


def plot_pareto(tunings_csv: pathlib.Path, png: pathlib.Path, title: str = "sweep") -> bool:
    """pareto.png with gnuplot: every tuning, the Pareto front joined and marked. False when
    gnuplot is missing (the tables are written all the same)."""
    gp = shutil.which("gnuplot")
    if not gp:
        return False
    rows = read_csv(tunings_csv)
    pts = [(r["max_peak_stroke_use"], r["mean_error_index"], r["tuning"], bool(r["pareto"])) for r in rows
           if r.get("mean_error_index") is not None]
    data = png.with_suffix(".dat")
    front = sorted((p for p in pts if p[3]), key=lambda p: p[0])
    with open(data, "w") as f:
        f.write("# peak_stroke_use mean_error_index tuning\n")
        for p in pts:
            f.write(f"{p[0]!r} {p[1]!r} {p[2]}\n")
        f.write("\n\n")
        for p in front:
            f.write(f"{p[0]!r} {p[1]!r} {p[2]}\n")
    script = f"""set terminal pngcairo size 900,650 enhanced font 'DejaVu Sans,10'
set output '{png}'
set title '{title}: {len(pts)} tunings, {len(front)} on the Pareto front' noenhanced
set xlabel 'peak stroke use, worst leg and drive (1 = a stroke end)'
set ylabel 'mean perception error index over the drives'
set grid
set key top right
plot '{data}' index 0 using 1:2 with points pt 7 ps 0.7 lc rgb '#7f7f7f' title 'tunings', \\
     '{data}' index 1 using 1:2 with linespoints pt 6 ps 1.6 lw 2 lc rgb '#d62728' title 'Pareto front', \\
     '{data}' index 1 using 1:2:3 with labels offset 1.2,0.8 font ',8' notitle
"""
    r = subprocess.run([gp], input=script, text=True, capture_output=True)
    if r.returncode != 0:
        print(f"motioncue.sweep: gnuplot failed: {r.stderr.strip()}", file=sys.stderr)
        return False
    return True


# ---- the cluster ----------------------------------------------------------------------------

def make_client(scheduler: str | None = None, workers: int | None = None):
    """A Dask client: of the scheduler at `scheduler` (tcp://host:8786), or of a new
    LocalCluster with `workers` single-threaded worker processes (default: one per core)."""
    import logging
    from distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler, timeout="30s"), None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    client = Client(cluster)
    try:  # the native module (and NumPy) loaded now, not by each worker's first task
        client.run(_import_native_module)
    except Exception:
        pass
    return client, cluster


def _import_native_module() -> None:
    import motioncue  # noqa: F401


def _suspicious_counts(client, keys: Sequence[str]) -> dict[str, int]:
    """How many workers died while running each task (the scheduler's count); {} when the
    scheduler will not say."""
    def ask(dask_scheduler, keys):
        out = {}
        for k in keys:
            ts = dask_scheduler.tasks.get(k)
            if ts is not None:
                out[k] = ts.suspicious
        return out
    try:
        return client.run_on_scheduler(ask, keys=list(keys))
    except Exception:  # an older or locked-down scheduler: the deaths then show as retries only
        return {}


@dataclasses.dataclass
class Outcome:
    rows: list[dict]                  # every row of the table (including earlier ones)
    ran: int                          # runs done now
    skipped: int                      # runs found in the table already
    failed: list[tuple[Run, str]]     # runs given up, why
    worker_deaths: list[str]          # one line per run whose worker died under it
    retried: list[str]                # one line per retried replay
    seconds: float


def execute(runs: Sequence[Run], o: Options, client, done: dict[str, dict] | None = None,
            on_row: Callable[[dict], None] | None = None, log: Callable[[str], None] | None = None,
            keep_dir: pathlib.Path | None = None, tunings_per_task: int = 1) -> Outcome:
    """Runs what is not in `done` (run_id -> row) on the client's cluster: one task per
    `tunings_per_task` tunings (with the same pending drives), one replay each. Returns the
    rows of every run of `runs`, ordered as `runs`."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker
    log = log or (lambda s: None)
    done = dict(done or {})
    t0 = time.perf_counter()
    by_tuning: dict[int, list[Run]] = {}
    skipped = 0
    for r in runs:
        if r.run_id in done:
            skipped += 1
        else:
            by_tuning.setdefault(r.tuning_index, []).append(r)
    # tasks: tunings with the same pending drives, tunings_per_task at a time
    same: dict[tuple, list[int]] = {}
    for ti, rs in by_tuning.items():
        same.setdefault(tuple(r.drive_index for r in rs), []).append(ti)
    pending: dict[int, list[list[Run]]] = {}
    for tis in same.values():
        for lo in range(0, len(tis), max(1, tunings_per_task)):
            pending[len(pending)] = [by_tuning[ti] for ti in tis[lo:lo + max(1, tunings_per_task)]]
    futures = {}
    attempts: dict[int, int] = {}

    def submit(task: int):
        group = pending[task]
        keep = [str(keep_dir / rs[0].tuning.digest()) for rs in group] if keep_dir else None
        attempts[task] = attempts.get(task, 0) + 1
        first = group[0][0]
        f = client.submit(replay_task, [rs[0].tuning for rs in group], [r.drive for r in group[0]], o, keep,
                          key=f"motioncue-replay-{first.tuning.digest()}-{attempts[task]}-{first.run_id}", pure=False)
        futures[f] = task
        return f

    ac = as_completed([submit(task) for task in pending])
    failed: list[tuple[Run, str]] = []
    deaths: list[str] = []
    retried: list[str] = []
    n_total = sum(len(rs) for group in pending.values() for rs in group)
    n_done = 0
    next_report = 0.0
    # Finished tasks are held (not released) until the scheduler is asked, in one call per few
    # seconds, how many workers died under each: a round trip per task would cost throughput.
    held: list[tuple[Any, str]] = []
    last_ask = time.perf_counter()

    def ask_deaths(force: bool):
        nonlocal last_ask
        if not held or (not force and len(held) < 64 and time.perf_counter() - last_ask < 2.0):
            return
        counts = _suspicious_counts(client, [f.key for f, _ in held])
        for f, what in held:
            died = counts.get(f.key, 0)
            if died:
                deaths.append(f"{what}: the worker it was running or queued on died ({died} time(s)); rerun elsewhere")
            f.release()
        held.clear()
        last_ask = time.perf_counter()

    for f in ac:
        task = futures.pop(f)
        group = pending[task]
        what = "; ".join(f"tuning {rs[0].tuning_index} ({', '.join(o_.text for o_ in rs[0].tuning.overrides) or 'base'})"
                         for rs in group)
        if f.status == "error":
            exc = f.exception()
            retry = isinstance(exc, ReplayFailed) and exc.retryable
            if isinstance(exc, KilledWorker):
                deaths.append(f"{what}: gave up after its workers died: {exc}")
            if retry and attempts[task] <= o.retries:
                retried.append(f"{what}: {exc}; attempt {attempts[task] + 1}")
                log(f"retrying {what}: {exc}")
                ac.add(submit(task))
            else:
                for rs in group:
                    for r in rs:
                        failed.append((r, f"{type(exc).__name__}: {exc}"))
                log(f"FAILED {what}: {exc}")
            held.append((f, what))
            ask_deaths(False)
            continue
        res = f.result()
        held.append((f, what))
        ask_deaths(False)
        for rs, summaries in zip(group, res["summaries"]):
            for r, s in zip(rs, summaries):
                row = row_of(r, s)
                done[r.run_id] = row
                if on_row:
                    on_row(row)
            n_done += len(rs)
        if n_done / max(1, n_total) >= next_report or n_done == n_total:
            log(f"{n_done}/{n_total} runs done ({time.perf_counter() - t0:.1f} s)")
            next_report += 0.1
    ask_deaths(True)
    rows = [done[r.run_id] for r in runs if r.run_id in done]
    return Outcome(rows, n_done, skipped, failed, deaths, retried, time.perf_counter() - t0)


def validate(tunings: Sequence[ov.Tuning], motioncue: str) -> None:
    """Every tuning through the C++ loader (`motioncue check`), before anything runs."""
    if not pathlib.Path(motioncue).exists() and not shutil.which(motioncue):
        raise ov.OverrideError(f"{motioncue}: no such program (build it: scripts/setup.sh, or give --motioncue)")
    with tempfile.TemporaryDirectory(prefix="motioncue-check-") as d:
        ov.check_tunings(motioncue, tunings, d)


def sweep(tunings: Sequence[ov.Tuning], drives: Sequence[Drive], out: str | os.PathLike, o: Options | None = None,
          client=None, scheduler: str | None = None, workers: int | None = None, title: str = "sweep",
          log: Callable[[str], None] | None = None, keep_reports: bool = False,
          tunings_per_task: int = 1) -> Outcome:
    """The Python API: validates, runs what OUT's table does not hold yet, writes OUT/runs.csv,
    runs.parquet, tunings.csv and pareto.png. Raises OverrideError (nothing ran) on bad input."""
    o = o or Options()
    log = log or (lambda s: print(f"motioncue.sweep: {s}", file=sys.stderr))
    runs = plan(tunings, drives, o)
    validate(tunings, o.motioncue)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    journal = Journal(out / "runs.jsonl")
    own = None
    if client is None:
        client, own = make_client(scheduler, workers)
    try:
        outcome = execute(runs, o, client, journal.rows, on_row=journal.add, log=log,
                          keep_dir=(out / "reports") if keep_reports else None, tunings_per_task=tunings_per_task)
    finally:
        journal.close()
        if own is not None:
            client.close()
            own.close()
    # the table: this sweep's runs in plan order, then rows of earlier sweeps into the same folder
    ours = {r.run_id for r in runs}
    rows = outcome.rows + [r for k, r in journal.rows.items() if k not in ours]
    cols = columns_of(rows)
    write_csv(out / "runs.csv", rows, cols)
    write_parquet(out / "runs.parquet", rows, cols)
    trows = tuning_rows(rows)
    write_csv(out / "tunings.csv", trows)
    if trows:
        plot_pareto(out / "tunings.csv", out / "pareto.png", title)
    outcome.rows = rows
    return outcome


# ---- command line ---------------------------------------------------------------------------

def build_tunings(a) -> list[ov.Tuning]:
    bases = [ov.BaseConfig.load(c) for c in (a.config or [str(HERE / "config" / "motioncue.toml")])]
    modes = sum(bool(x) for x in (a.grid, a.random, a.list))
    if modes > 1:
        raise ov.OverrideError("give one of --grid, --random or --list (with --set for every tuning)")
    if a.range and not a.random:
        raise ov.OverrideError("--range needs --random N")
    if a.random and not a.range:
        raise ov.OverrideError("--random N needs at least one --range FILE:KEY=low:high")
    out = []
    for base in bases:
        if a.grid:
            sets = grid_sets(a.grid)
        elif a.random:
            sets = random_sets(base, [Range.parse(r) for r in a.range], a.random, a.seed)
        elif a.list:
            sets = list_sets(a.list)
        else:
            sets = [[]]
        for s in sets:
            out.append(ov.tuning(base, list(a.set or []) + s))
    return out


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m motioncue.sweep", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", action="append", help="base engine TOML (repeatable; default config/motioncue.toml)")
    p.add_argument("--scenario", action="append", default=[], help="scenario TOML (repeatable)")
    p.add_argument("--input", action="append", default=[], help="recorded drive CSV (repeatable)")
    p.add_argument("--grid", action="append", help="FILE:KEY=v1,v2,...: one axis of a grid (repeatable)")
    p.add_argument("--random", type=int, metavar="N", help="N seeded random tunings over the --range's")
    p.add_argument("--range", action="append", help="FILE:KEY=low:high[:log] or FILE:KEY=a,b,c (with --random)")
    p.add_argument("--seed", type=int, default=1, help="the random sample's seed (default 1)")
    p.add_argument("--list", help="file of tunings, one a line: overrides separated by spaces")
    p.add_argument("--set", action="append", help="FILE:KEY=VALUE for every tuning (repeatable)")
    p.add_argument("--plant", choices=["on", "off"], help="override the configurations' plant")
    p.add_argument("--out", required=True, help="the sweep's folder (its table: a restart skips the runs in it)")
    p.add_argument("--scheduler", help="an existing Dask scheduler, tcp://host:8786 (default: a LocalCluster)")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--motioncue", help="the motioncue program (same path on every worker; another than this build's "
                                       "implies --runner process; default: this build's tool, which checks the tunings; "
                                       "required where the build has none)")
    p.add_argument("--runner", choices=["module", "process"],
                   help="module: each run in the Dask worker's process through the native module (the default); "
                        "process: `motioncue replay` per task (the default with another --motioncue)")
    p.add_argument("--decimate", type=int, default=DEFAULT_DECIMATE, help="replay --decimate (the time series is not kept)")
    p.add_argument("--retries", type=int, default=2,
                   help="--runner process: extra attempts of a task whose replay was killed by a signal (a worker's death "
                        "is retried by Dask, up to its allowed-failures, with either runner)")
    p.add_argument("--tunings-per-task", type=int, default=1,
                   help="tunings replayed by one task, one process (default 1; more: less start-up per run)")
    p.add_argument("--keep-reports", action="store_true", help="keep each tuning's files and reports in OUT/reports/")
    p.add_argument("--check", action="store_true", help="validate the tunings and print the plan; run nothing")
    a = p.parse_args(argv)
    try:
        if a.workers is not None and a.workers < 1:
            raise ov.OverrideError(f"--workers {a.workers}: need at least 1")
        if a.tunings_per_task < 1:
            raise ov.OverrideError(f"--tunings-per-task {a.tunings_per_task}: need at least 1")
        if a.decimate < 1:
            raise ov.OverrideError(f"--decimate {a.decimate}: need at least 1")
        tunings = build_tunings(a)
        drives = [Drive.of("scenario", s) for s in a.scenario] + [Drive.of("input", s) for s in a.input]
        if not drives:
            drives = [Drive.of("scenario", str(HERE / s)) for s in SHIPPED_DRIVES]
        o = Options(motioncue=a.motioncue or DEFAULT_MOTIONCUE, plant=a.plant, decimate=a.decimate, retries=a.retries,
                    runner=a.runner)
        if a.check:
            runs = plan(tunings, drives, o)
            validate(tunings, o.motioncue)
            print(f"{len(tunings)} tunings x {len(drives)} drives = {len(runs)} runs; every tuning loads")
            return 0
        outcome = sweep(tunings, drives, a.out, o, scheduler=a.scheduler, workers=a.workers,
                        title=pathlib.Path(a.out).name, keep_reports=a.keep_reports,
                        tunings_per_task=a.tunings_per_task)
    except ov.OverrideError as e:
        print(f"motioncue.sweep: error: {e}", file=sys.stderr)
        return 2
    for line in outcome.worker_deaths:
        print(f"motioncue.sweep: worker died: {line}", file=sys.stderr)
    for line in outcome.retried:
        print(f"motioncue.sweep: retried: {line}", file=sys.stderr)
    for r, why in outcome.failed:
        print(f"motioncue.sweep: failed: tuning {r.tuning_index} on {r.drive.path}: {why}", file=sys.stderr)
    out = pathlib.Path(a.out)
    print(f"{outcome.ran} runs done, {outcome.skipped} already in the table, {len(outcome.failed)} failed "
          f"({outcome.seconds:.1f} s); table {out / 'runs.csv'} (and .parquet), {out / 'tunings.csv'}, "
          f"{out / 'pareto.png'}")
    return 1 if outcome.failed else 0


if __name__ == "__main__":
    sys.exit(main())
