"""Automatic tuning: minimise the mean perception error index over drives, subject to the
peak stroke use and the guard time, on the sweep's Dask backend.

    python -m motioncue.tune --config config/motioncue_aggressive.toml --plant off \\
        --trials 300 --batch 10 --seed 1 --out tune/classical
    python -m motioncue.tune --space config/tuning/classical.toml --param cueing:tilt.x.max_angle_deg=5:25 ...

The search is Optuna's TPE (multivariate, constant liar, constraints) through batch ask/tell:
each round asks --batch trials, replays them all at once on the cluster (one task per trial:
its drives in one replay), then tells them in trial order. The sampler sees the
same history whatever the number of workers, so a seeded search is reproducible on one core
or a hundred. Trial 0 is the base configuration (when it lies in the space).

Objective: the mean over the drives of summary.json's perception error_index. Constraints:
max over the drives of the peak stroke use <= --stroke-bound ('base': the base
configuration's, measured first) and the total guard time <= --guard-max-s (0); with
--no-worse-than CONFIG also, on every drive, the false-cue time (s, summed over the six
axes), the peak perceived angular-rate error (rad/s, the largest of w_x, w_y, w_z) and the
peak stroke use no higher than CONFIG's on that drive (the MPC issue's guardrails against
the aggressive tuning, config/motioncue_aggressive.toml). Drives
default to the four shipped scenarios; --holdout drives (default mixed_drive.toml) are
replayed with the base and the best tuning at the end, not tuned on.

Outputs in --out: trials.csv (+ .parquet: parameters, objective, constraints, per drive
index), runs.jsonl (every replay: a restart with the same arguments re-asks the same trials
and replays none it already has), the best tuning as cueing_tuned.toml (the base's cueing
file with the new values, its scores in a comment) and motioncue_tuned.toml (the base engine
file pointing at it), history.png (best feasible index against evaluations, gnuplot).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
import warnings
from typing import Any, Callable, Sequence

from . import overrides as ov
from . import sweep as sw

DEFAULT_SPACE = sw.HERE / "config" / "tuning" / "classical.toml"
DEFAULT_CONFIG = sw.HERE / "config" / "motioncue_aggressive.toml"
DEFAULT_HOLDOUT = ["config/scenarios/mixed_drive.toml"]


@dataclasses.dataclass(frozen=True)
class Param:
    name: str          # FILE:KEY[i]
    low: float
    high: float
    log: bool = False
    integer: bool = False


def load_space(path: str | os.PathLike | None, extra: Sequence[str], base: ov.BaseConfig) -> list[Param]:
    """The [parameters] of a space file, then --param FILE:KEY=low:high[:log] (replacing one of
    the same name); each checked against the base's files."""
    entries: dict[str, dict] = {}
    if path:
        try:
            doc = tomllib.loads(pathlib.Path(path).read_text())
        except OSError as e:
            raise ov.OverrideError(f"{path}: cannot read the search space: {e.strerror}") from None
        except tomllib.TOMLDecodeError as e:
            raise ov.OverrideError(f"{path}: not TOML: {e}") from None
        unknown = set(doc) - {"parameters"}
        if unknown:
            raise ov.OverrideError(f"{path}: unknown table(s) {', '.join(sorted(unknown))}; the file has [parameters]")
        for name, e in doc.get("parameters", {}).items():
            if not isinstance(e, dict) or set(e) - {"low", "high", "log"} or not {"low", "high"} <= set(e):
                raise ov.OverrideError(f"{path}: [parameters] \"{name}\": write {{ low = L, high = H }} "
                                       f"(optionally log = true), not {e!r}")
            entries[name] = e
    for text in extra:
        r = sw.Range.parse(text)
        if r.choices:
            raise ov.OverrideError(f"--param '{text}': the tuner takes ranges low:high[:log]")
        entries[r.name] = {"low": r.low, "high": r.high, "log": r.log}
    if not entries:
        raise ov.OverrideError("no parameters to tune: give --space FILE or --param FILE:KEY=low:high")
    out = []
    for name, e in entries.items():
        where = f"{path}: [parameters] \"{name}\"" if path and name in entries else f"--param {name}"
        low, high, log = e["low"], e["high"], bool(e.get("log", False))
        if not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in (low, high)) \
                or low >= high or (log and low <= 0):
            raise ov.OverrideError(f"{where}: low {low}, high {high}: need finite numbers low < high (> 0 for log)")
        file, key, index, _ = ov.split_override(f"{name}=0")
        old = ov._lookup(base.doc_of(file), key, index, name, f"{low}..{high}", base.path_of(file))
        if isinstance(old, bool) or not isinstance(old, (int, float)):
            raise ov.OverrideError(f"{ov._describe(base.path_of(file))}: {name} is not a number "
                                   f"(now {old!r}): the tuner takes numeric keys")
        out.append(Param(name, float(low), float(high), log, isinstance(old, int)))
    return out


def base_value(base: ov.BaseConfig, p: Param):
    file, key, index, _ = ov.split_override(f"{p.name}=0")
    return ov._lookup(base.doc_of(file), key, index, p.name, "", base.path_of(file))


AXES = ("f_x", "f_y", "f_z", "w_x", "w_y", "w_z")


class FigureError(ValueError):
    """A run's summary lacks a figure the guardrails need, or holds a non-finite one."""


def _figure(row: dict, key: str) -> float:
    v = row.get(key)
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
        raise FigureError(f"{pathlib.Path(str(row.get('drive', '?'))).name}: summary.json's {key} is "
                          f"{'missing' if key not in row else repr(v)}; a finite number is needed")
    return float(v)


def false_cue_s(row: dict) -> float:
    """A run's false-cue time (s), summed over the six perception axes."""
    return sum(_figure(row, f"perception.axes.{k}.false_cue_s") for k in AXES)


def peak_rate_error(row: dict) -> float:
    """A run's peak perceived angular-rate error (rad/s), the largest of w_x, w_y, w_z."""
    return max(_figure(row, f"perception.axes.{k}.peak_error_radps") for k in AXES[3:])


@dataclasses.dataclass
class Scores:
    per_drive: list[dict]           # rows of the runs, in drive order
    mean_index: float
    max_stroke_use: float
    guard_s: float


def scores_of(rows: Sequence[dict]) -> Scores:
    idx = [r[sw.ERROR_INDEX] for r in rows]
    return Scores(list(rows), sum(idx) / len(idx), max(r[sw.PEAK_STROKE_USE] for r in rows),
                  sum(r[sw.GUARD_S] for r in rows))


def guardrail_excess(res: Scores, ref: Scores) -> tuple[float, float, float]:
    """How far res exceeds ref on its worst drive: false-cue time (s), peak perceived
    angular-rate error (rad/s) and peak stroke use (fraction); <= 0 when no drive is worse."""
    pairs = list(zip(res.per_drive, ref.per_drive, strict=True))
    fc = max(false_cue_s(a) - false_cue_s(b) for a, b in pairs)
    pk = max(peak_rate_error(a) - peak_rate_error(b) for a, b in pairs)
    st = max(_figure(a, sw.PEAK_STROKE_USE) - _figure(b, sw.PEAK_STROKE_USE) for a, b in pairs)
    return fc, pk, st


class Evaluator:
    """Replays tunings on drives through the sweep's machinery, with a run cache (the journal)."""

    def __init__(self, client, o: sw.Options, journal: sw.Journal, log: Callable[[str], None]):
        self.client, self.o, self.journal, self.log = client, o, journal, log
        self.replays = 0
        self.deaths: list[str] = []
        self.retried: list[str] = []

    def evaluate(self, tunings: Sequence[ov.Tuning], drives: Sequence[sw.Drive]) -> list[Scores | str]:
        """Scores per tuning, or the reason it failed (refused by the loader, replay failed)."""
        results: list[Scores | str | None] = [None] * len(tunings)
        with tempfile.TemporaryDirectory(prefix="motioncue-tune-check-") as d:
            ok = []
            for k, t in enumerate(tunings):
                try:
                    ov.check_tunings(self.o.motioncue, [t], pathlib.Path(d) / str(k))
                    ok.append(k)
                except ov.OverrideError as e:
                    results[k] = f"refused: {e}"
        runs = []
        for k in ok:
            for di, dr in enumerate(drives):
                runs.append(sw.Run(k, tunings[k], di, dr, sw.run_id(tunings[k], dr, self.o)))
        out = sw.execute(runs, self.o, self.client, self.journal.rows, on_row=self.journal.add)
        self.replays += out.ran
        self.deaths += out.worker_deaths
        self.retried += out.retried
        failed = {r.tuning_index: why for r, why in out.failed}
        by_id = {r["run_id"]: r for r in out.rows}
        for k in ok:
            if k in failed:
                results[k] = f"replay failed: {failed[k]}"
                continue
            rows = [by_id[r.run_id] for r in runs if r.tuning_index == k]
            results[k] = scores_of(rows)
        return results  # type: ignore[return-value]


def make_study(seed: int, startup: int):
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    # constraints: Trial.set_constraint (read by TPE; Optuna 5 deprecates constraints_func)
    sampler = optuna.samplers.TPESampler(seed=seed, multivariate=True, constant_liar=True,
                                         n_startup_trials=startup)
    return optuna.create_study(direction="minimize", sampler=sampler)


def tuning_of(base: ov.BaseConfig, params: Sequence[Param], values: dict[str, Any]) -> ov.Tuning:
    return ov.tuning(base, [ov.override_for(base, p.name, values[p.name]) for p in params])


def score_table(drives: Sequence[sw.Drive], holdout: Sequence[sw.Drive], base: Scores, best: Scores,
                base_hold: Scores | None, best_hold: Scores | None, base_name: str,
                rails: Scores | None = None, rails_name: str = "") -> list[str]:
    """The base against the best, per drive; with the guardrails' configuration (--no-worse-than)
    also its false-cue time, peak perceived angular-rate error and peak stroke use (to four
    places: the guardrail's margins can be a thousandth) against the best's."""
    head = f"| drive | error index: {base_name} | tuned | peak stroke use: {base_name} | tuned | guard s: tuned |"
    rule = "|---|---|---|---|---|---|"
    if rails is not None:
        head += (f" false cues s: {rails_name} | tuned | peak perceived angular-rate error deg/s: {rails_name} |"
                 f" tuned | peak stroke use: {rails_name} | tuned |")
        rule += "---|---|---|---|---|---|"

    def guard_cells(r: dict | None, b: dict | None) -> str:
        if rails is None:
            return ""
        if r is None:
            return " | | | | | |"
        return (f" {false_cue_s(r):.2f} | {false_cue_s(b):.2f} | {math.degrees(peak_rate_error(r)):.2f} | "
                f"{math.degrees(peak_rate_error(b)):.2f} | {_figure(r, sw.PEAK_STROKE_USE):.4f} | "
                f"{_figure(b, sw.PEAK_STROKE_USE):.4f} |")

    lines = [head, rule]
    rails_rows = rails.per_drive if rails is not None else [None] * len(drives)
    for d, a, b, r in zip(drives, base.per_drive, best.per_drive, rails_rows, strict=True):
        lines.append(f"| {d.stem} | {a[sw.ERROR_INDEX]:.3f} | {b[sw.ERROR_INDEX]:.3f} | "
                     f"{a[sw.PEAK_STROKE_USE]:.3f} | {b[sw.PEAK_STROKE_USE]:.3f} | {b[sw.GUARD_S]:.3g} |"
                     + guard_cells(r, b))
    lines.append(f"| **mean of the {len(drives)} tuned on** | {base.mean_index:.3f} | {best.mean_index:.3f} | "
                 f"{base.max_stroke_use:.3f} | {best.max_stroke_use:.3f} | {best.guard_s:.3g} |"
                 + guard_cells(None, None))
    if base_hold and best_hold:
        for d, a, b in zip(holdout, base_hold.per_drive, best_hold.per_drive):
            lines.append(f"| {d.stem} (not tuned on) | {a[sw.ERROR_INDEX]:.3f} | {b[sw.ERROR_INDEX]:.3f} | "
                         f"{a[sw.PEAK_STROKE_USE]:.3f} | {b[sw.PEAK_STROKE_USE]:.3f} | {b[sw.GUARD_S]:.3g} |"
                         + guard_cells(None, None))
    return lines


def plot_history(trials: Sequence[dict], png: pathlib.Path) -> None:
    gp = shutil.which("gnuplot")
    if not gp:
        return
    data = png.with_suffix(".dat")
    best = math.inf
    with open(data, "w") as f:
        f.write("# evaluation objective feasible best_feasible\n")
        for t in trials:
            v = t.get("mean_error_index")
            if v is None:
                continue
            if t["feasible"]:
                best = min(best, v)
            f.write(f"{t['trial']} {v!r} {1 if t['feasible'] else 0} {best if math.isfinite(best) else 'NaN'}\n")
    script = f"""set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,10'
set output '{png}'
set title 'motioncue.tune: mean error index per evaluation' noenhanced
set xlabel 'evaluation (trial)'
set ylabel 'mean perception error index'
set grid
plot '{data}' using 1:($3==1?$2:1/0) with points pt 7 ps 0.6 lc rgb '#1f77b4' title 'feasible', \\
     '{data}' using 1:($3==0?$2:1/0) with points pt 1 ps 0.6 lc rgb '#aaaaaa' title 'infeasible', \\
     '{data}' using 1:4 with steps lw 2 lc rgb '#d62728' title 'best feasible'
"""
    subprocess.run([gp], input=script, text=True, capture_output=True)


def relpath_for(target: pathlib.Path, folder: pathlib.Path) -> str:
    try:
        return os.path.relpath(target, folder)
    except ValueError:
        return str(target)


def write_results(out: pathlib.Path, base: ov.BaseConfig, best_t: ov.Tuning, table: list[str], summary: list[str]):
    header = ["# motioncue cueing tuning found by python -m motioncue.tune (docs/sweeps.md), from",
              f"# {relpath_for(base.cueing_path, out)} with these values changed:"]
    for o in best_t.overrides:
        was = ov._lookup(base.doc_of(o.file), o.key, o.index, o.text, "", base.path_of(o.file))
        if o.file == "cueing" and was != o.value:
            header.append(f"#   {o.key}{''.join(f'[{i}]' for i in o.index)} = {ov.toml_value(o.value)}")
    header += ["#"] + [f"# {s}" for s in summary] + ["#"] + [f"# {line}" for line in table] + ["#", ""]
    cue = out / "cueing_tuned.toml"
    cue.write_text(best_t.cueing_text("\n".join(header) + "\n"))
    # the engine file: the base's, its [files] relative to the output folder, cueing the tuned file
    changes = best_t.changes("engine")
    for k, v in base.engine_doc.get("files", {}).items():
        if isinstance(v, str):
            changes[f"files.{k}"] = relpath_for((base.engine_path.parent / v).resolve(), out)
    changes["files.cueing"] = cue.name
    eng = out / "motioncue_tuned.toml"
    eng.write_text(f"# {base.engine_path.name} with the tuned cueing file (python -m motioncue.tune)\n"
                   + ov.render(base.engine_text, base.engine_doc, changes))
    return cue, eng


def tune(a, log: Callable[[str], None]) -> int:
    import optuna
    base = ov.BaseConfig.load(a.config)
    params = load_space(a.space, a.param or [], base)
    drives = [sw.Drive.of("scenario", s) for s in a.scenario] + [sw.Drive.of("input", s) for s in a.input]
    if not drives:
        drives = [sw.Drive.of("scenario", str(sw.HERE / s)) for s in sw.SHIPPED_DRIVES]
    holdout = [sw.Drive.of("scenario", s if pathlib.Path(s).exists() else str(sw.HERE / s))
               for s in (a.holdout if a.holdout is not None else DEFAULT_HOLDOUT)]
    o = sw.Options(motioncue=a.motioncue or sw.DEFAULT_MOTIONCUE, plant=a.plant, decimate=a.decimate,
                   retries=a.retries, runner=a.runner)
    # before anything runs: the corners of the box through the C++ loader
    corners = [tuning_of(base, params, {p.name: (int(p.low) if p.integer else p.low) for p in params}),
               tuning_of(base, params, {p.name: (int(p.high) if p.integer else p.high) for p in params})]
    sw.validate(corners, o.motioncue)
    rails_t = None
    if a.no_worse_than is not None:  # the guardrails' configuration, loaded and checked before anything runs
        try:
            rails_t = ov.tuning(ov.BaseConfig.load(a.no_worse_than), [])
            sw.validate([rails_t], o.motioncue)
        except ov.OverrideError as e:
            raise ov.OverrideError(f"--no-worse-than {a.no_worse_than}: {e}") from None
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    journal = sw.Journal(out / "runs.jsonl")
    client, cluster = sw.make_client(a.scheduler, a.workers)
    t_start = time.perf_counter()
    try:
        ev = Evaluator(client, o, journal, log)
        base_t = ov.tuning(base, [])
        ref = ev.evaluate([base_t], drives)[0]
        if isinstance(ref, str):
            raise ov.OverrideError(f"the base configuration {a.config}: {ref}")
        bound = ref.max_stroke_use if a.stroke_bound == "base" else float(a.stroke_bound)
        log(f"base {pathlib.Path(a.config).name}: mean error index {ref.mean_index:.4f}, peak stroke use "
            f"{ref.max_stroke_use:.4f}, guard {ref.guard_s:.3g} s; bound: peak stroke use <= {bound:.4f}, "
            f"guard <= {a.guard_max_s:g} s")
        rails = None
        if rails_t is not None:
            rails = ev.evaluate([rails_t], drives)[0]
            if isinstance(rails, str):
                raise ov.OverrideError(f"--no-worse-than {a.no_worse_than}: {rails}")
            try:
                log(f"guardrails of {pathlib.Path(a.no_worse_than).name}, per drive: "
                    + ", ".join(f"{d.stem} {false_cue_s(r):.2f} s of false cues, peak perceived angular-rate error "
                                f"{math.degrees(peak_rate_error(r)):.2f} deg/s, peak stroke use "
                                f"{_figure(r, sw.PEAK_STROKE_USE):.4f}" for d, r in zip(drives, rails.per_drive)))
            except FigureError as e:
                raise ov.OverrideError(f"--no-worse-than {a.no_worse_than}: {e}") from None
        study = make_study(a.seed, a.startup)
        in_box = {p.name: base_value(base, p) for p in params}
        if all(p.low <= v <= p.high for p, v in zip(params, in_box.values())):
            study.enqueue_trial(in_box)
        trials: list[dict] = []
        best_idx, best_val = None, math.inf
        t_search = time.perf_counter()
        while len(trials) < a.trials:
            batch = [study.ask() for _ in range(min(a.batch, a.trials - len(trials)))]
            values = []
            for tr in batch:
                v = {}
                for p in params:
                    if p.integer:
                        v[p.name] = tr.suggest_int(p.name, int(math.ceil(p.low)), int(math.floor(p.high)), log=p.log)
                    else:
                        v[p.name] = tr.suggest_float(p.name, p.low, p.high, log=p.log)
                values.append(v)
            tunings = [tuning_of(base, params, v) for v in values]
            results = ev.evaluate(tunings, drives)
            for tr, v, res in zip(batch, values, results):  # told in trial order: reproducible
                row: dict[str, Any] = {"trial": tr.number}
                row.update(v)
                if not isinstance(res, str):
                    try:  # the guardrails' figures, checked before the trial is told
                        figures = [(false_cue_s(r), peak_rate_error(r)) for r in res.per_drive]
                        excess = guardrail_excess(res, rails) if rails is not None else None
                    except FigureError as e:
                        res = f"no guardrail figures: {e}"
                if isinstance(res, str):
                    row.update({"mean_error_index": None, "max_peak_stroke_use": None, "guard_active_s": None,
                                "feasible": False, "state": "failed", "why": res})
                    study.tell(tr, state=optuna.trial.TrialState.FAIL)
                else:
                    c = [res.max_stroke_use - bound, res.guard_s - a.guard_max_s]
                    if excess is not None:
                        c += list(excess)
                    feasible = all(x <= 0 for x in c)
                    tr.set_constraint("peak_stroke_use_over_bound", c[0])
                    tr.set_constraint("guard_s_over_max", c[1])
                    if rails is not None:
                        tr.set_constraint("false_cue_s_over_guardrail", c[2])
                        tr.set_constraint("peak_rate_error_radps_over_guardrail", c[3])
                        tr.set_constraint("peak_stroke_use_over_guardrail", c[4])
                    study.tell(tr, res.mean_index)
                    row.update({"mean_error_index": res.mean_index, "max_peak_stroke_use": res.max_stroke_use,
                                "guard_active_s": res.guard_s, "feasible": feasible, "state": "complete", "why": ""})
                    if rails is not None:
                        row["false_cue_s_over_guardrail"], row["peak_rate_error_radps_over_guardrail"] = c[2], c[3]
                        row["peak_stroke_use_over_guardrail"] = c[4]
                    for d, r, (fc_s, pk_r) in zip(drives, res.per_drive, figures, strict=True):
                        row[f"error_index.{d.stem}"] = r[sw.ERROR_INDEX]
                        row[f"peak_stroke_use.{d.stem}"] = r[sw.PEAK_STROKE_USE]
                        row[f"false_cue_s.{d.stem}"] = fc_s
                        row[f"peak_rate_error_radps.{d.stem}"] = pk_r
                    if feasible and res.mean_index < best_val:
                        best_idx, best_val = len(trials), res.mean_index
                trials.append(row)
            sw.write_csv(out / "trials.csv", trials)  # after every round: an interrupted search keeps its trials
            log(f"{len(trials)}/{a.trials} evaluations, best feasible mean error index "
                f"{best_val:.4f} ({time.perf_counter() - t_search:.0f} s)")
        search_s = time.perf_counter() - t_search
        cols = sw.columns_of(trials)
        sw.write_csv(out / "trials.csv", trials, cols)
        sw.write_parquet(out / "trials.parquet", trials, cols)
        plot_history(trials, out / "history.png")
        if best_idx is None:
            log("no feasible tuning found")
            return 1
        best_v = {p.name: trials[best_idx][p.name] for p in params}
        best_t = tuning_of(base, params, best_v)
        best = ev.evaluate([best_t], drives)[0]
        base_hold = best_hold = None
        if holdout:
            base_hold, best_hold = ev.evaluate([base_t, best_t], holdout)
            if isinstance(base_hold, str) or isinstance(best_hold, str):
                log(f"hold-out replay failed: {base_hold if isinstance(base_hold, str) else best_hold}")
                base_hold = best_hold = None
        total_s = time.perf_counter() - t_start
        n_workers = len(client.scheduler_info()["workers"])
        base_name = pathlib.Path(a.config).stem.replace("motioncue_", "")
        table = score_table(drives, holdout, ref, best, base_hold, best_hold, base_name, rails,
                            pathlib.Path(a.no_worse_than).stem.replace("motioncue_", "") if rails is not None else "")
        summary = [f"trial {trials[best_idx]['trial']} of {len(trials)} (TPE, seed {a.seed}, batch {a.batch}); "
                   f"objective: mean error index over {len(drives)} drives, plant {a.plant or 'as configured'}",
                   f"constraints: peak stroke use <= {bound:.4f} ({'the base' if a.stroke_bound == 'base' else 'given'}), "
                   f"guard time <= {a.guard_max_s:g} s"
                   + (f"; per drive false-cue time, peak perceived angular-rate error and peak stroke use <= "
                      f"{pathlib.Path(a.no_worse_than).name}'s" if rails is not None else ""),
                   f"search: {search_s:.0f} s for {len(trials)} evaluations ({ev.replays} replays in all) "
                   f"on {n_workers} worker(s)"]
        cue, eng = write_results(out, base, best_t, table, summary)
    finally:
        journal.close()
        client.close()
        if cluster is not None:
            cluster.close()
    for line in ev.deaths:
        log(f"worker died: {line}")
    for line in ev.retried:
        log(f"retried: {line}")
    print("\n".join(summary))
    print("\n".join(table))
    print(f"best tuning: {cue} (engine file {eng}); trials: {out / 'trials.csv'}; total {total_s:.0f} s")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m motioncue.tune", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default=str(DEFAULT_CONFIG), help="base engine TOML (default the aggressive tuning's)")
    p.add_argument("--space", default=str(DEFAULT_SPACE), help="search space TOML (default config/tuning/classical.toml)")
    p.add_argument("--param", action="append", help="FILE:KEY=low:high[:log]: add or replace a parameter (repeatable)")
    p.add_argument("--scenario", action="append", default=[], help="drive to tune on (repeatable; default the four shipped)")
    p.add_argument("--input", action="append", default=[], help="recorded drive CSV to tune on (repeatable)")
    p.add_argument("--holdout", action="append", help="drive replayed with the base and the best only "
                                                      "(repeatable; default config/scenarios/mixed_drive.toml)")
    p.add_argument("--no-holdout", action="store_const", const=[], dest="holdout", help="no hold-out drive")
    p.add_argument("--plant", choices=["on", "off"], help="override the configuration's plant (the goal: off)")
    p.add_argument("--trials", type=int, default=300, help="evaluations (default 300)")
    p.add_argument("--batch", type=int, default=10, help="trials asked per round (fixes the search: keep it to reproduce)")
    p.add_argument("--startup", type=int, default=30, help="random trials before TPE models (default 30)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--stroke-bound", default="base", help="max peak stroke use: a number or 'base' (default)")
    p.add_argument("--guard-max-s", type=float, default=0.0, help="max total guard time (default 0)")
    p.add_argument("--no-worse-than", metavar="CONFIG",
                   help="engine TOML whose false-cue time, peak perceived angular-rate error and peak stroke "
                        "use no drive may exceed (e.g. config/motioncue_aggressive.toml); replayed with its own "
                        "engine file, --plant applied")
    p.add_argument("--out", required=True)
    p.add_argument("--scheduler", help="an existing Dask scheduler, tcp://host:8786 (default: a LocalCluster)")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--motioncue", help="the motioncue program (another than this build's implies --runner process; "
                                       "default: this build's tool, which checks the tunings; required where the build has none)")
    p.add_argument("--runner", choices=["module", "process"],
                   help="as python -m motioncue.sweep's: each replay in the worker's process (module, the default) or "
                        "a `motioncue replay` per task (process, the default with another --motioncue)")
    p.add_argument("--decimate", type=int, default=sw.DEFAULT_DECIMATE)
    p.add_argument("--retries", type=int, default=2)
    a = p.parse_args(argv)

    def log(s):
        print(f"motioncue.tune: {s}", file=sys.stderr, flush=True)
    try:
        if a.trials < 1 or a.batch < 1 or a.startup < 0:
            raise ov.OverrideError("--trials and --batch need at least 1, --startup at least 0")
        if a.stroke_bound != "base":
            try:
                float(a.stroke_bound)
            except ValueError:
                raise ov.OverrideError(f"--stroke-bound {a.stroke_bound}: a number or 'base'") from None
        if a.no_worse_than is not None and not pathlib.Path(a.no_worse_than).is_file():
            what = "a folder" if pathlib.Path(a.no_worse_than).is_dir() else "no such file"
            raise ov.OverrideError(f"--no-worse-than {a.no_worse_than}: {what}; give an engine TOML "
                                   "(e.g. config/motioncue_aggressive.toml)")
        return tune(a, log)
    except ov.OverrideError as e:
        print(f"motioncue.tune: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
