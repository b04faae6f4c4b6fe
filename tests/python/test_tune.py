"""motioncue.tune: a seeded search is the same on one worker and on two, with either runner; the best tuning is
written as a cueing file that loads, with its score table in a comment."""
import csv
import subprocess
import sys
import tomllib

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
