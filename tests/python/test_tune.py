"""motioncue.tune: a seeded search is the same on one worker and on two, with either runner; the best tuning is
written as a cueing file that loads, with its score table in a comment."""
import csv
import math
import subprocess
import sys
import tomllib

import pytest

from conftest import AGGRESSIVE, DRIVES, ROOT


def tune(motioncue, out, workers, runner):
    args = [sys.executable, "-m", "motioncue.tune", "--motioncue", motioncue, "--runner", runner, "--config", AGGRESSIVE,
            "--space", "", "--param", "cueing:translational.x.gain=0.2:0.6",
            "--param", "cueing:tilt.x.rate_limit_degps=3:12", "--plant", "off",
            "--trials", "6", "--batch", "3", "--startup", "3", "--seed", "7", "--no-holdout",
            "--workers", str(workers), "--out", str(out)]
    for d in DRIVES:
        args += ["--scenario", d]
    r = subprocess.run(args, capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return r


def test_seeded_search_is_the_same_for_any_worker_count(motioncue, tmp_path):
    # and whichever runner replays the trials (the workers' own processes; a process per task)
    tune(motioncue, tmp_path / "one", 1, "module")
    r = tune(motioncue, tmp_path / "two", 2, "module")
    tune(motioncue, tmp_path / "proc", 2, "process")
    one = (tmp_path / "one" / "trials.csv").read_text()
    assert one == (tmp_path / "two" / "trials.csv").read_text()
    assert one == (tmp_path / "proc" / "trials.csv").read_text()
    with open(tmp_path / "one" / "trials.csv", newline="") as f:
        trials = list(csv.DictReader(f))
    assert len(trials) == 6
    # trial 0 is the base tuning itself: its stroke use is the bound, so it is feasible
    assert float(trials[0]["cueing:translational.x.gain"]) == 0.4 and trials[0]["feasible"] == "true"
    assert len({t["cueing:translational.x.gain"] for t in trials}) == 6  # the sampler moved
    feasible = [t for t in trials if t["feasible"] == "true"]
    best = min(feasible, key=lambda t: float(t["mean_error_index"]))
    # the written tuning: the best trial's values, loads, and carries the score table
    text = (tmp_path / "two" / "cueing_tuned.toml").read_text()
    doc = tomllib.loads(text)
    assert doc["translational"]["x"]["gain"] == float(best["cueing:translational.x.gain"])
    assert doc["tilt"]["x"]["rate_limit_degps"] == float(best["cueing:tilt.x.rate_limit_degps"])
    assert "# | drive | error index" in text and "short_brake" in text
    assert f"{float(best['mean_error_index']):.3f}" in text
    c = subprocess.run([motioncue, "check", "--config", str(tmp_path / "two" / "motioncue_tuned.toml")],
                       capture_output=True, text=True)
    assert c.returncode == 0, c.stderr
    assert "best tuning" in r.stdout


def summary_row(fc, pk, stroke=0.5):
    """A flattened summary.json with the given false-cue times (s) and angular-rate peaks (rad/s) per axis,
    and a peak stroke use."""
    from motioncue import tune as tn
    from motioncue import sweep as sw
    row = {sw.PEAK_STROKE_USE: stroke}
    for k, a in enumerate(tn.AXES):
        row[f"perception.axes.{a}.false_cue_s"] = fc[k]
        if a.startswith("w_"):
            row[f"perception.axes.{a}.peak_error_radps"] = pk[k - 3]
    return row


def test_guardrails_compare_each_drive_with_the_reference():
    from motioncue import tune as tn
    ref = tn.Scores([summary_row([1, 0, 0, 0, 1, 0], [0.1, 0.2, 0.1]),       # drive 1: 2 s, 0.2 rad/s
                     summary_row([0, 0, 0, 0, 0.5, 0], [0.05, 0.05, 0.3])],  # drive 2: 0.5 s, 0.3 rad/s
                    1.0, 0.5, 0.0)
    same = tn.Scores(ref.per_drive, 1.0, 0.5, 0.0)
    assert tn.guardrail_excess(same, ref) == (0.0, 0.0, 0.0)
    # Better on drive 1, worse on drive 2 by 0.25 s and 0.05 rad/s: the worst drive counts,
    # not the sum (drive 1's 1.5 s of slack does not buy drive 2's excess).
    mixed = tn.Scores([summary_row([0.5, 0, 0, 0, 0, 0], [0.1, 0.1, 0.1]),
                       summary_row([0, 0.25, 0, 0, 0.5, 0], [0.05, 0.35, 0.1])], 1.0, 0.5, 0.0)
    fc, pk, st = tn.guardrail_excess(mixed, ref)
    assert abs(fc - 0.25) < 1e-12 and abs(pk - 0.05) < 1e-12 and st == 0.0
    # Better everywhere: negative, the smallest slack.
    better = tn.Scores([summary_row([0.5, 0, 0, 0, 0, 0], [0.1, 0.1, 0.1]),
                        summary_row([0, 0, 0, 0, 0.25, 0], [0.05, 0.2, 0.1])], 1.0, 0.5, 0.0)
    fc, pk, st = tn.guardrail_excess(better, ref)
    assert abs(fc + 0.25) < 1e-12 and abs(pk + 0.1) < 1e-12 and st == 0.0
    # The peak stroke use per drive, the same way: the lane change at 0.23 may not become 0.25
    # because another drive has stroke to spare.
    ref_st = tn.Scores([summary_row([0] * 6, [0] * 3, 0.72), summary_row([0] * 6, [0] * 3, 0.23)], 1.0, 0.72, 0.0)
    res_st = tn.Scores([summary_row([0] * 6, [0] * 3, 0.60), summary_row([0] * 6, [0] * 3, 0.25)], 1.0, 0.60, 0.0)
    assert abs(tn.guardrail_excess(res_st, ref_st)[2] - 0.02) < 1e-12
    assert abs(tn.guardrail_excess(ref_st, res_st)[2] - 0.12) < 1e-12  # the other way round: drive 1 is worse
    better_st = tn.Scores([summary_row([0] * 6, [0] * 3, 0.70), summary_row([0] * 6, [0] * 3, 0.20)], 1.0, 0.70, 0.0)
    assert abs(tn.guardrail_excess(better_st, ref_st)[2] + 0.02) < 1e-12  # better on both: the smallest slack
    # A drive without the figure is an error of that trial (FigureError), not a silent 0 or NaN.
    broken = tn.Scores([summary_row([0] * 6, [0] * 3, 0.70), summary_row([0] * 6, [0] * 3, float("nan"))], 1.0, 0.70, 0.0)
    with pytest.raises(tn.FigureError):
        tn.guardrail_excess(broken, ref_st)


def test_no_worse_than_constrains_every_trial(motioncue, tmp_path):
    # The reference is the base itself: trial 0 meets it exactly and is feasible; every trial is
    # feasible exactly when no drive has more false-cue time, a higher angular-rate peak or a
    # higher peak stroke use than trial 0's (and its stroke and guard bounds hold), recomputed
    # here from its columns.
    args = [sys.executable, "-m", "motioncue.tune", "--motioncue", motioncue, "--config", AGGRESSIVE,
            "--space", "", "--param", "cueing:translational.x.gain=0.2:0.6",
            "--param", "cueing:tilt.x.rate_limit_degps=3:12", "--plant", "off", "--stroke-bound", "1",
            "--no-worse-than", AGGRESSIVE, "--trials", "6", "--batch", "3", "--startup", "3", "--seed", "7",
            "--no-holdout", "--workers", "1", "--out", str(tmp_path / "t")]
    for d in DRIVES:
        args += ["--scenario", d]
    r = subprocess.run(args, capture_output=True, text=True, cwd=ROOT)
    assert r.returncode in (0, 1), r.stderr  # 1: no feasible tuning but the base (cannot happen: it is trial 0)
    assert "guardrails of motioncue_aggressive.toml" in r.stderr
    with open(tmp_path / "t" / "trials.csv", newline="") as f:
        trials = list(csv.DictReader(f))
    assert len(trials) == 6
    stems = ["short_brake", "short_turn"]
    base = trials[0]
    assert float(base["false_cue_s_over_guardrail"]) == 0.0 and float(base["peak_rate_error_radps_over_guardrail"]) == 0.0
    assert float(base["peak_stroke_use_over_guardrail"]) == 0.0
    assert base["feasible"] == "true"
    for t in trials:
        fc = max(float(t[f"false_cue_s.{s}"]) - float(base[f"false_cue_s.{s}"]) for s in stems)
        pk = max(float(t[f"peak_rate_error_radps.{s}"]) - float(base[f"peak_rate_error_radps.{s}"]) for s in stems)
        st = max(float(t[f"peak_stroke_use.{s}"]) - float(base[f"peak_stroke_use.{s}"]) for s in stems)
        assert abs(fc - float(t["false_cue_s_over_guardrail"])) < 1e-12
        assert abs(pk - float(t["peak_rate_error_radps_over_guardrail"])) < 1e-12
        assert abs(st - float(t["peak_stroke_use_over_guardrail"])) < 1e-12
        ok = fc <= 0 and pk <= 0 and st <= 0 and float(t["max_peak_stroke_use"]) <= 1 and float(t["guard_active_s"]) <= 0
        assert (t["feasible"] == "true") == ok
    assert r.returncode == 0 and "per drive false-cue time, peak perceived angular-rate error and peak stroke use" in r.stdout
    # The score table shows the guardrails against the best trial's figures, per drive.
    best = min((t for t in trials if t["feasible"] == "true"), key=lambda t: float(t["mean_error_index"]))
    line = next(x for x in r.stdout.splitlines() if x.startswith("| short_turn |"))
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert len(cells) == 12
    assert cells[6] == f"{float(base['false_cue_s.short_turn']):.2f}"
    assert cells[7] == f"{float(best['false_cue_s.short_turn']):.2f}"
    assert cells[9] == f"{math.degrees(float(best['peak_rate_error_radps.short_turn'])):.2f}"
    assert cells[10] == f"{float(base['peak_stroke_use.short_turn']):.4f}"  # the base is the guardrails' file here
    assert cells[11] == f"{float(best['peak_stroke_use.short_turn']):.4f}"


def test_no_worse_than_a_missing_or_broken_file_is_refused_before_anything_runs(motioncue, tmp_path):
    r = subprocess.run([sys.executable, "-m", "motioncue.tune", "--no-worse-than", str(tmp_path / "nope.toml"),
                        "--out", str(tmp_path / "t")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2
    assert "--no-worse-than" in r.stderr and "nope.toml" in r.stderr and "no such file" in r.stderr
    assert not (tmp_path / "t").exists()
    bad = tmp_path / "bad.toml"
    bad.write_text("[files\nplatform = 1\n")
    r = subprocess.run([sys.executable, "-m", "motioncue.tune", "--motioncue", motioncue, "--config", AGGRESSIVE,
                        "--space", "", "--param", "cueing:translational.x.gain=0.2:0.6", "--no-worse-than", str(bad),
                        "--scenario", DRIVES[0], "--no-holdout", "--trials", "1", "--out", str(tmp_path / "t")],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2, r.stderr
    assert "--no-worse-than" in r.stderr and "bad.toml" in r.stderr
    assert not (tmp_path / "t").exists()  # refused before the output folder and the cluster


def test_a_summary_without_a_guardrail_figure_is_a_clear_error():
    from motioncue import tune as tn
    row = summary_row([0, 0, 0, 0, 0, 0], [0.1, 0.1, 0.1])
    row["drive"] = "/x/short_turn.toml"
    del row["perception.axes.w_y.peak_error_radps"]
    with pytest.raises(tn.FigureError, match="short_turn.toml.*w_y.peak_error_radps is missing"):
        tn.peak_rate_error(row)
    row["perception.axes.w_y.peak_error_radps"] = None  # a non-finite figure: summary.json writes null
    with pytest.raises(tn.FigureError, match="is None"):
        tn.peak_rate_error(row)
    row["perception.axes.w_y.peak_error_radps"] = float("nan")
    with pytest.raises(tn.FigureError, match="nan"):
        tn.peak_rate_error(row)
