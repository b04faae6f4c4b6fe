"""The engine from Python: steps, whole drives in one call, against the C++ tool."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import motioncue


@pytest.fixture(scope="module")
def case1(source_dir):
    config = motioncue.load_engine_config(plant="off")
    scenario = motioncue.load_scenario(source_dir / "config" / "scenarios" / "thesis_case1.toml")
    return config, scenario, motioncue.scenario_drive(scenario, config)


def test_engine_at_rest_stays_at_neutral():
    config = motioncue.load_engine_config(plant="off")
    e = motioncue.Engine(config)
    e.step([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    neutral = list(e.legs_command_m)
    for _ in range(500):
        s = e.step([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        assert s.code == "ok" and not s.is_error
    assert np.allclose(e.legs_command_m, neutral, atol=1e-12)
    assert e.tick == 501 and e.time_s == pytest.approx(0.501)
    assert e.usable_stroke_min_m < min(neutral) <= max(neutral) < e.usable_stroke_max_m
    # The platform's weight is carried: the legs push (+), in total about m·g/cos of their angle.
    assert all(f > 0 for f in e.force_N)


def test_run_drive_is_the_step_loop(case1):
    config, _, drive = case1
    n = 3000
    part = {k: (None if v is None else v[:n]) for k, v in drive.items()}
    r = motioncue.run_drive(config, **part)
    e = motioncue.Engine(config)
    for i in range(n):
        e.step(part["a_mps2"][i], part["w_radps"][i], dw_radps2=part["dw_radps2"][i], roll_rad=part["roll_rad"][i],
               pitch_rad=part["pitch_rad"][i], speed_mps=part["speed_mps"][i], time_s=part["time_s"][i])
        if i % 500 == 0 or i == n - 1:
            row = e.output()
            for name in ("leg1_length_cmd_m", "x_m", "pitch_rad", "perceived_f_sim_x_mps2", "engine_flags"):
                assert r.timeseries[name][i] == row[name], (i, name)
    assert r.ticks == n and len(r.timeseries["time_s"]) == n


def read_csv(path: pathlib.Path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.parametrize("plant", ["off", "on"])
def test_whole_drive_equals_the_cpp_replay(case1, cli, source_dir, tmp_path, plant):
    config, scenario, drive = case1
    config = motioncue.load_engine_config(plant=plant)
    out = tmp_path / "case1"
    subprocess.run([cli, "replay", "--scenario", str(source_dir / "config/scenarios/thesis_case1.toml"), "--plant", plant,
                    "--out", str(out), "--no-figures", "--quiet", "--decimate", "7"], check=True)
    header, table = read_csv(out / "timeseries.csv")
    r = motioncue.run_drive(config, **drive, decimate=7, name=scenario.name)
    assert list(r.timeseries) == header
    for k, name in enumerate(header):
        got = r.timeseries[name]
        assert got.shape == table[:, k].shape, name
        tol = 5e-4 if name == "time_s" else 0.0
        # The CSV holds 9 significant digits (a relative rounding of at most 5e-9).
        assert np.allclose(got, table[:, k], rtol=1e-8, atol=tol + 1e-300), name
    import json
    summary = json.loads((out / "summary.json").read_text())
    for key in ("max_leg_force_N", "min_stroke_margin_m", "guard_active_s", "max_leg_length_error_m"):
        assert r.summary[key] == pytest.approx(summary[key], rel=1e-8, abs=1e-15), key
    assert r.scores.error_index == pytest.approx(summary["perception"]["error_index"], rel=1e-8)


def test_run_drive_rejects_bad_shapes(case1):
    config, _, drive = case1
    with pytest.raises(ValueError, match="w_radps"):
        motioncue.run_drive(config, drive["a_mps2"], drive["w_radps"][:10])
    with pytest.raises(ValueError, match="decimate"):
        motioncue.run_drive(config, drive["a_mps2"], drive["w_radps"], decimate=0)


def test_timeseries_units_follow_the_names():
    units = motioncue.timeseries_units()
    assert units["time_s"] == "s" and units["leg3_force_N"] == "N" and units["ax_mps2"] == "m/s^2"
    assert units["wz_radps"] == "rad/s" and units["leg1_pressure_bar"] == "bar" and units["engine_flags"] == "1"


def test_perception_scores_of_known_signals():
    n, dt = 20000, 1e-3
    t = np.arange(n) * dt
    g = 9.81
    rest = np.zeros((n, 6))
    veh = rest.copy()
    veh[:, 0] = 0.5 * np.sin(2 * np.pi * 0.5 * t)
    sim = veh.copy()
    s = motioncue.perception_scores(veh, sim, dt, gravity_mps2=g)
    assert s.axes["f_x"].rms_error == 0.0 and s.axes["f_x"].correlation == pytest.approx(1.0)
    sim[:, 0] += 0.1  # a constant error of 0.1 m/s²: RMS 0.1, below the 0.17 m/s² threshold
    s = motioncue.perception_scores(veh, sim, dt, gravity_mps2=g)
    assert s.axes["f_x"].rms_error == pytest.approx(0.1, rel=1e-9)
    assert s.axes["f_x"].above_threshold_time_s == 0.0
    assert s.samples == n and s.duration_s == pytest.approx(n * dt)
    # error index: sqrt(mean over six axes of (rms/threshold)^2)
    th = s.axes["f_x"].threshold
    assert s.error_index == pytest.approx(np.sqrt((0.1 / th) ** 2 / 6), rel=1e-9)


def test_omct_cueing_chain_matches_its_linear_model():
    config = motioncue.load_engine_config(plant="off")
    r = motioncue.omct(config, tests=["surge", "pitch"], short=True, jobs=1)
    assert len(r["test"]) == 24
    for k in range(24):
        if r["cueing_limits"][k] != "none":
            continue
        assert r["cueing_gain"][k] == pytest.approx(r["linear_gain"][k], rel=2e-3), (r["test"][k], r["omega_radps"][k])
    assert np.isnan(r["whole_gain"]).all()  # plant off: no actual motion
    assert set(motioncue.omct_tests()) >= {"surge", "pitch", "sway_to_roll"}


def test_replay_in_process_writes_the_clis_report(cli, source_dir, tmp_path):
    """motioncue.replay is `motioncue replay` of one drive: the same summary.json (but for the
    wall times and the tool's own version), the same time series text, and its errors name
    the file, line and value."""
    import json
    drive = source_dir / "config/scenarios/double_lane_change.toml"
    subprocess.run([cli, "replay", "--scenario", str(drive), "--plant", "off", "--out", str(tmp_path / "cli"),
                    "--no-figures", "--quiet", "--decimate", "50"], check=True)
    config = motioncue.load_engine_config(plant="off")
    assert motioncue.replay(config, "scenario", str(drive), tmp_path / "mod", decimate=50) == []
    volatile = {"real_time_factor", "engine_wall_time_s", "run_real_time_factor", "run_wall_time_s", "config"}
    a = json.loads((tmp_path / "cli" / "summary.json").read_text())
    b = json.loads((tmp_path / "mod" / "summary.json").read_text())
    assert {k: v for k, v in a.items() if k not in volatile} == {k: v for k, v in b.items() if k not in volatile}
    assert a["perception"]["error_index"] > 1.0  # a real run, not two empty ones
    assert (tmp_path / "cli" / "timeseries.csv").read_text() == (tmp_path / "mod" / "timeseries.csv").read_text()
    # bad input: a wrong kind, a bad row, a bad decimate; nothing written
    with pytest.raises(motioncue.ConfigError, match="neither"):
        motioncue.replay(config, "lcm", str(drive), tmp_path / "x")
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,fx_mps2,fy_mps2,fz_mps2,wx_radps,wy_radps,wz_radps\n0,0,0,9.81,0,0,0\n0.01,0,nan?,9.81,0,0,0\n")
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.replay(config, "input", str(bad), tmp_path / "y")
    assert e.value.line == 3 and "nan?" in str(e.value)
    with pytest.raises(motioncue.ConfigError, match="decimate"):
        motioncue.replay(config, "scenario", str(drive), tmp_path / "z", decimate=0)
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists() and not (tmp_path / "z").exists()
