"""motioncue.sweep: bad overrides refused before anything runs; the table equals single-process
replays bit for bit; a restart skips done runs; a worker that dies is retried and reported."""
import csv
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys

import pyarrow.parquet as pq
import pytest

from conftest import AGGRESSIVE, DRIVES, ROOT
from motioncue import overrides as ov
from motioncue import sweep

VOLATILE = {"real_time_factor", "engine_wall_time_s", "run_real_time_factor", "run_wall_time_s",
            "motioncue_version", "git_revision", "config", "input"}


def flat(d, prefix=""):
    """summary.json flattened the plain way (independent of sweep.flatten)."""
    out = {}
    for k, v in d.items():
        if k in VOLATILE:
            continue
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flat(v, name + "."))
        elif isinstance(v, list):
            for i, x in enumerate(v, 1):
                out[f"{name}.{i}"] = x
        else:
            out[name] = v
    return out


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "motioncue.sweep", *args], capture_output=True, text=True, cwd=ROOT)


# ---- the documented commands' defaults -------------------------------------------------------
def test_defaults_are_the_source_trees_files_from_the_imported_copy():
    """docs/sweeps.md runs `python -m motioncue.tune --plant off ...` with no --motioncue, --config
    or --scenario: the package the venv imports is the build tree's copy (build/python), and
    its defaults must still be the source tree's config/ and build/bin/motioncue (they were
    build/config/... and build/build/bin/motioncue). In a build tree elsewhere (cmake -B
    /tmp/other) the tool is that build's own (ctest's MOTIONCUE_CLI), the config the source's."""
    from motioncue import tune
    assert sweep.HERE == ROOT, f"imported from {sweep.__file__}"
    exe = pathlib.Path(os.environ.get("MOTIONCUE_CLI", ROOT / "build" / "bin" / "motioncue"))
    assert pathlib.Path(sweep.DEFAULT_MOTIONCUE).resolve() == exe.resolve()
    assert pathlib.Path(sweep.__file__).resolve().parents[1] == exe.resolve().parents[1] / "python", \
        "the package is this build's copy, beside its tool"
    for s in sweep.SHIPPED_DRIVES:
        assert (sweep.HERE / s).is_file(), s
    assert tune.DEFAULT_SPACE.is_file() and tune.DEFAULT_CONFIG.is_file()


def test_a_build_tree_elsewhere_defaults_to_its_own_tool_and_the_recorded_source(tmp_path):
    """A copy of the package in a folder outside the source tree (as /tmp/other/python of
    `cmake -B /tmp/other`), with the _build_paths.py its build would write: the source tree is
    the recorded one and the tool that build's, not the source's build/bin/motioncue (the
    upward search alone finds no source tree from tmp_path and took the copy's grandparent). A
    build without a tool of its own asks for --motioncue instead of borrowing another's."""
    pkg = pathlib.Path(sweep.__file__).resolve().parent
    other = tmp_path / "other" / "python"
    shutil.copytree(pkg, other / "motioncue", ignore=shutil.ignore_patterns("__pycache__", "_build_paths.py"))
    probe = ("from motioncue import sweep, overrides as ov\n"
             "print(sweep.__file__); print(sweep.HERE); print(sweep.DEFAULT_MOTIONCUE)\n"
             "try:\n    sweep.Options()\n    print('no error')\n"
             "except ov.OverrideError as e:\n    print('error:', e)\n")
    env = dict(os.environ, PYTHONPATH=str(other), PYTHONDONTWRITEBYTECODE="1")

    def run(cli):
        (other / "motioncue" / "_build_paths.py").write_text(f"SOURCE_DIR = r{str(ROOT)!r}\nMOTIONCUE_CLI = {cli}\n")
        r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        return r.stdout.splitlines()

    tool = str(tmp_path / "other" / "bin" / "motioncue")
    imported, here, default, options = run(f"r{tool!r}")
    assert pathlib.Path(imported).resolve().parent == (other / "motioncue").resolve(), "the copy was imported"
    assert pathlib.Path(here) == ROOT
    assert default == tool
    assert options == "no error"
    _, here, default, options = run("None")
    assert pathlib.Path(here) == ROOT and default == "None"
    assert options.startswith("error:") and "--motioncue PATH" in options


# ---- bad input ------------------------------------------------------------------------------

def test_unknown_key_refused_naming_key_value_file(motioncue, tmp_path):
    r = run_cli("--motioncue", motioncue, "--config", AGGRESSIVE, "--scenario", DRIVES[0],
                "--grid", "cueing:translational.x.gian=0.3,0.5", "--out", str(tmp_path / "s"))
    assert r.returncode == 2, r.stderr
    assert "translational.x.gian" in r.stderr and "0.3" in r.stderr and "aggressive.toml" in r.stderr
    assert "did you mean gain" in r.stderr
    assert not (tmp_path / "s").exists()


def test_out_of_range_refused_by_the_loader_before_anything_runs(motioncue, tmp_path):
    # gain is allowed in [0, 1] (docs/config.md); 1.5 is only known bad to the C++ loader
    r = run_cli("--motioncue", motioncue, "--config", AGGRESSIVE, "--scenario", DRIVES[0],
                "--grid", "cueing:translational.x.gain=0.5,1.5", "--out", str(tmp_path / "s"))
    assert r.returncode == 2, r.stderr
    line = next(ln for ln in r.stderr.splitlines() if "1.5" in ln)
    assert "cueing:translational.x.gain=1.5" in line and "aggressive.toml" in line and "gain" in line
    assert "0.5," not in r.stderr  # the good tuning is not blamed
    assert not (tmp_path / "s").exists()
    # an engine key, too
    r = run_cli("--motioncue", motioncue, "--config", AGGRESSIVE, "--scenario", DRIVES[0],
                "--set", "engine:guard.stroke_margin_m=-0.01", "--out", str(tmp_path / "s"))
    assert r.returncode == 2 and "engine:guard.stroke_margin_m=-0.01" in r.stderr
    assert "motioncue_aggressive.toml" in r.stderr and not (tmp_path / "s").exists()


def test_wrong_type_bad_index_and_files_refused():
    base = ov.BaseConfig.load(AGGRESSIVE)
    for text, words in [("cueing:tilt.x.gain=fast", ["tilt.x.gain", "fast", "number", "aggressive.toml"]),
                        ("cueing:reference.head_in_platform_m[3]=1.0", ["[3]", "3 elements"]),
                        ("cueing:rotational.roll.hp_order=1.5", ["hp_order", "integer"]),
                        ("engine:files.cueing=x.toml", ["[files]", "--config"]),
                        ("vehicle:a.b=1", ["'vehicle'", "engine, cueing"])]:
        with pytest.raises(ov.OverrideError) as e:
            ov.tuning(base, [text])
        for w in words:
            assert w in str(e.value), (text, str(e.value))


def test_edited_file_keeps_comments_and_reads_back_exactly():
    base = ov.BaseConfig.load(AGGRESSIVE)
    t = ov.tuning(base, ["cueing:translational.x.gain=0.123456789012345", "cueing:reference.head_in_platform_m[2]=1.1",
                         "engine:guard.stroke_margin_m=3e-2"])
    engine, cueing = t.texts("/somewhere/cueing.toml")
    import tomllib
    c = tomllib.loads(cueing)
    assert c["translational"]["x"]["gain"] == 0.123456789012345
    assert c["reference"]["head_in_platform_m"] == [0.0, 0.0, 1.1]
    assert "# on the deviation from the at-rest specific force" in cueing  # the comment stays
    assert cueing.count("\n") == base.cueing_text.count("\n")
    e = tomllib.loads(engine)
    assert e["guard"]["stroke_margin_m"] == 0.03 and e["files"]["cueing"] == "/somewhere/cueing.toml"
    assert pathlib.Path(e["files"]["platform"]).is_absolute()


# ---- the table ------------------------------------------------------------------------------

def reference_replay(motioncue, tmp, gain):
    """The same runs without the sweep: a copy of config/ with the cueing file edited by hand,
    one `motioncue replay` per tuning, both drives, default --decimate."""
    cfg = tmp / f"config_{gain}"
    shutil.copytree(ROOT / "config", cfg)
    f = cfg / "cueing" / "aggressive.toml"
    text = f.read_text()
    assert text.count("\ngain = 0.4 ") == 1  # [translational.x]'s
    f.write_text(text.replace("\ngain = 0.4 ", f"\ngain = {gain} "))
    out = tmp / f"ref_{gain}"
    cmd = [motioncue, "replay", "--config", str(cfg / "motioncue_aggressive.toml"), "--plant", "off",
           "--out", str(out), "--no-figures", "--quiet", "--jobs", "1"]
    for d in DRIVES:
        cmd += ["--scenario", d]
    subprocess.run(cmd, check=True)
    return {pathlib.Path(d).stem: json.loads((out / pathlib.Path(d).stem / "summary.json").read_text()) for d in DRIVES}


def test_table_equals_single_process_replays_bit_for_bit(motioncue, client, tmp_path):
    base = ov.BaseConfig.load(AGGRESSIVE)
    gains = ["0.3", "0.55"]
    tunings = [ov.tuning(base, [f"cueing:translational.x.gain={g}"]) for g in gains]
    drives = [sweep.Drive.of("scenario", d) for d in DRIVES]
    o = sweep.Options(motioncue=motioncue, plant="off")
    out = sweep.sweep(tunings, drives, tmp_path / "s", o, client=client)
    assert out.ran == 4 and not out.failed
    with open(tmp_path / "s" / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    parquet = pq.read_table(tmp_path / "s" / "runs.parquet").to_pylist()
    assert len(rows) == len(parquet) == 4
    compared = 0
    for g in gains:
        ref = reference_replay(motioncue, tmp_path, g)
        for drive, summary in ref.items():
            row = next(r for r in rows if r["cueing:translational.x.gain"] == g and pathlib.Path(r["drive"]).stem == drive)
            prow = parquet[rows.index(row)]
            expect = flat(summary)
            assert set(expect) <= set(row), set(expect) - set(row)
            for k, v in expect.items():
                if v is None:
                    assert row[k] == "" and prow[k] is None, k
                elif isinstance(v, str):
                    assert row[k] == v == prow[k], k
                else:  # bit for bit: the CSV's text reads back as the very double, and so does Parquet's
                    assert float(row[k]) == float(v) == float(prow[k]), (k, row[k], v, prow[k])
                    compared += 1
            assert float(row["peak_stroke_use"]) == max(summary["peak_stroke_use_per_leg"])
    assert compared > 100
    # two tunings per task (one replay of both): the same table
    again = sweep.sweep(tunings, drives, tmp_path / "s2", o, client=client, tunings_per_task=2)
    assert again.ran == 4
    assert (tmp_path / "s2" / "runs.csv").read_text() == (tmp_path / "s" / "runs.csv").read_text()
    # the other runner (a `motioncue replay` process per task instead of the worker's own
    # process): the same table, to the character
    assert o.runner == "module"
    proc = sweep.sweep(tunings, drives, tmp_path / "s3", sweep.Options(motioncue=motioncue, plant="off", runner="process"),
                       client=client)
    assert proc.ran == 4
    assert (tmp_path / "s3" / "runs.csv").read_text() == (tmp_path / "s" / "runs.csv").read_text()
    # and with the plant on (CVODE): one tuning, one drive, both runners
    for runner in ("module", "process"):
        on = sweep.sweep(tunings[:1], drives[:1], tmp_path / f"on_{runner}", sweep.Options(motioncue=motioncue, runner=runner,
                                                                                        plant="on"), client=client)
        assert on.ran == 1 and not on.failed
    on_rows = (tmp_path / "on_module" / "runs.csv").read_text()
    assert on_rows == (tmp_path / "on_process" / "runs.csv").read_text()
    row = next(csv.DictReader(on_rows.splitlines()))
    assert row["plant"].startswith("on (cvode") and float(row["peak_hydraulic_power_W"]) > 1000  # the plant ran
    # the per-tuning table and the plot
    with open(tmp_path / "s" / "tunings.csv", newline="") as f:
        t = list(csv.DictReader(f))
    assert len(t) == 2 and all(r["drives"] == "2" for r in t)
    for r in t:
        mine = [x for x in rows if x["tuning_id"] == r["tuning_id"]]
        assert math.isclose(float(r["mean_error_index"]), sum(float(x["perception.error_index"]) for x in mine) / 2,
                            rel_tol=0, abs_tol=1e-15)
    if shutil.which("gnuplot"):
        assert (tmp_path / "s" / "pareto.png").stat().st_size > 1000


def test_restart_skips_the_runs_in_the_table(motioncue, client, tmp_path):
    base = ov.BaseConfig.load(AGGRESSIVE)
    drives = [sweep.Drive.of("scenario", d) for d in DRIVES]
    o = sweep.Options(motioncue=motioncue, plant="off")
    first = [ov.tuning(base, [f"cueing:tilt.x.rate_limit_degps={r}"]) for r in (6, 10)]
    a = sweep.sweep(first, drives, tmp_path / "s", o, client=client)
    assert (a.ran, a.skipped) == (4, 0)
    before = (tmp_path / "s" / "runs.csv").read_text()
    # an interruption: the journal's last line cut in the middle, the table not yet rewritten
    j = tmp_path / "s" / "runs.jsonl"
    lines = j.read_text().splitlines(keepends=True)
    j.write_text("".join(lines[:-1]) + lines[-1][:40])
    (tmp_path / "s" / "runs.csv").unlink()
    b = sweep.sweep(first, drives, tmp_path / "s", o, client=client)
    assert (b.ran, b.skipped) == (1, 3)  # the cut run only
    assert (tmp_path / "s" / "runs.csv").read_text() == before
    # the sweep grown by a tuning: only its runs run
    c = sweep.sweep(first + [ov.tuning(base, ["cueing:tilt.x.rate_limit_degps=12"])], drives, tmp_path / "s", o,
                    client=client)
    assert (c.ran, c.skipped) == (2, 4)
    assert (tmp_path / "s" / "runs.csv").read_text().startswith(before)


def test_a_dying_worker_is_retried_and_reported(motioncue, client, tmp_path):
    # runner "process": the replay's wrapper kills its parent, the Dask worker, the first time it runs a replay
    flag = tmp_path / "kill-once"
    flag.write_text("")
    wrapper = tmp_path / "motioncue"
    wrapper.write_text(f"""#!/bin/sh
if [ "$1" = replay ] && rm "{flag}" 2>/dev/null; then kill -9 $PPID; sleep 10; exit 1; fi
exec "{motioncue}" "$@"
""")
    wrapper.chmod(0o755)
    assert_one_death_retried(sweep.Options(motioncue=str(wrapper), plant="off", runner="process"), flag, motioncue,
                             client, tmp_path)


def assert_one_death_retried(o, flag, motioncue, client, tmp_path):
    """Three runs under options `o` whose first task kills its worker (and removes `flag`):
    all done, the death reported, the table the same as without it."""
    base = ov.BaseConfig.load(AGGRESSIVE)
    tunings = [ov.tuning(base, [f"cueing:translational.y.gain={g}"]) for g in (0.2, 0.3, 0.4)]
    drives = [sweep.Drive.of("scenario", DRIVES[0])]
    out = sweep.sweep(tunings, drives, tmp_path / "s", o, client=client)
    assert not flag.exists()
    assert out.ran == 3 and not out.failed
    # the run that was running, and one queued behind it on the same worker, if any
    assert 1 <= len(out.worker_deaths) <= 2 and all("worker it was running or queued on died" in d
                                                    for d in out.worker_deaths)
    # the rerun's row is the run's: the same as without the death
    ok = sweep.sweep(tunings, drives, tmp_path / "t", sweep.Options(motioncue=motioncue, plant="off"), client=client)
    assert (tmp_path / "s" / "runs.csv").read_text() == (tmp_path / "t" / "runs.csv").read_text()
    assert not ok.worker_deaths


def test_a_worker_dying_in_its_own_replay_is_retried_and_reported(motioncue, client, tmp_path):
    # runner "module" (the default): the replay runs in the worker's process, which the first
    # task kills (as a crash in the engine would)
    flag = tmp_path / "kill-once"
    flag.write_text("")
    o = sweep.Options(motioncue=motioncue, plant="off", test_kill_once=str(flag))
    assert o.runner == "module"
    assert_one_death_retried(o, flag, motioncue, client, tmp_path)


def test_a_bad_drive_fails_its_runs_naming_the_file_and_line(motioncue, client, tmp_path):
    # runner "module": the C++ reader's ConfigError is the run's failure (not retried), with
    # its file and line
    bad = tmp_path / "bad_drive.csv"
    bad.write_text("time_s,fx_mps2,fy_mps2,fz_mps2,wx_radps,wy_radps,wz_radps\n0,0,0,9.81,0,0,0\n0.01,zero,0,9.81,0,0,0\n")
    base = ov.BaseConfig.load(AGGRESSIVE)
    drives = [sweep.Drive.of("input", str(bad))]
    good = sweep.Drive.of("scenario", DRIVES[0])
    o = sweep.Options(motioncue=motioncue, plant="off")
    out = sweep.sweep([ov.tuning(base, [])], drives, tmp_path / "s", o, client=client)
    assert out.ran == 0 and len(out.failed) == 1 and not out.retried
    why = out.failed[0][1]
    assert why.startswith("ReplayFailed: motioncue.replay: ") and "bad_drive.csv:3:" in why and "zero" in why, why
    # the same bad drive beside a good one, in another sweep's tuning: the good run's row is there
    both = sweep.sweep([ov.tuning(base, ["cueing:translational.x.gain=0.3"])], [good], tmp_path / "t", o, client=client)
    assert both.ran == 1 and not both.failed and float(both.rows[0]["perception.error_index"]) > 0


def test_the_runner_follows_the_program_unless_given(motioncue):
    assert sweep.Options().runner == "module"
    assert sweep.Options(motioncue=sweep.DEFAULT_MOTIONCUE).runner == "module"
    assert sweep.Options(motioncue="/opt/other-build/bin/motioncue").runner == "process"
    assert sweep.Options(motioncue="/opt/other-build/bin/motioncue", runner="module").runner == "module"
    with pytest.raises(ov.OverrideError, match="runner 'fork'"):
        sweep.Options(runner="fork")
