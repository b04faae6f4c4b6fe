"""Configuration from Python: the C++ loaders, their ConfigErrors as Python exceptions."""

import pathlib

import pytest

import motioncue


def line_of(path: pathlib.Path, needle: str) -> int:
    for i, text in enumerate(path.read_text().splitlines(), start=1):
        if text.strip().startswith(needle):
            return i
    raise AssertionError(f"{needle} not in {path}")


def test_default_config_loads_with_its_tick():
    c = motioncue.load_engine_config()
    assert c.dt_s == pytest.approx(1e-3)
    assert c.plant_enabled
    assert c.integrator == "cvode"
    off = motioncue.load_engine_config(plant="off", integrator="rk4")
    assert not off.plant_enabled and off.integrator == "rk4"


def test_config_error_is_a_value_error_naming_file_line_key(config_copy):
    engine = config_copy / "motioncue.toml"
    text = engine.read_text().replace("stroke_margin_m = 0.02", "stroke_margin_m = 0.5")
    engine.write_text(text)
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.load_engine_config(engine)
    err = e.value
    assert isinstance(err, ValueError)
    assert pathlib.Path(err.file) == engine
    assert err.line == line_of(engine, "stroke_margin_m")
    assert "stroke_margin_m" in err.key
    assert "0.5" in str(err)


def test_bad_key_in_a_referenced_file_names_that_file(config_copy):
    platform = config_copy / "platforms" / "default.toml"
    lines = platform.read_text().splitlines()
    n = line_of(platform, "leg_length_max_m")
    lines[n - 1] = "leg_length_max_m = -1.0"
    platform.write_text("\n".join(lines) + "\n")
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.load_engine_config(config_copy / "motioncue.toml")
    assert pathlib.Path(e.value.file) == platform
    assert e.value.line == n
    assert "leg_length_max_m" in e.value.key


def test_override_values_are_checked():
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.load_engine_config(plant="maybe")
    assert e.value.key == "plant"


def test_scenario_errors_name_the_line(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('[scenario]\nname = "bad"\nmanoeuvre = "profile"\nduration_s = -3.0\ninitial_speed_mps = 0.0\n'
                 "[profile]\nblend_s = 0.2\naccel_mps2 = [[0.0, 0.0]]\nyaw_rate_radps = [[0.0, 0.0]]\n")
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.load_scenario(f)
    assert e.value.line == 4 and "duration_s" in e.value.key


def test_vehicle_csv_errors_name_line_and_column(tmp_path):
    f = tmp_path / "drive.csv"
    rows = ["time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps"]
    rows += [f"{0.01 * i:.2f},0.1,0,0,0,0,0" for i in range(10)]
    rows[6] = "0.05,0.1,zero,0,0,0,0"
    f.write_text("\n".join(rows) + "\n")
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.load_vehicle_csv(f, 1e-3)
    assert (e.value.line, e.value.key) == (7, "ay_mps2")
    # A truncated last line (the file cut inside a row) names that line.
    rows[6] = "0.05,0.1,0,0,0,0,0"
    f.write_text("\n".join(rows) + "\n" + "0.10,0.1,0")
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.load_vehicle_csv(f, 1e-3)
    assert e.value.line == 12 and "truncated" in str(e.value)
    # Time going backwards.
    rows[8] = "0.01,0.1,0,0,0,0,0"
    f.write_text("\n".join(rows) + "\n")
    with pytest.raises(motioncue.ConfigError) as e:
        motioncue.load_vehicle_csv(f, 1e-3)
    assert (e.value.line, e.value.key) == (9, "time_s")


def test_vehicle_csv_is_interpolated_at_the_tick(tmp_path):
    f = tmp_path / "ramp.csv"
    # a_x = 2·t exactly, sampled at 10 Hz from t0 = 0.5 s: linear interpolation is exact.
    rows = ["time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps,speed_mps"]
    rows += [f"{0.5 + 0.1 * i:.1f},{2 * (0.5 + 0.1 * i):.1f},0,0,0,0,0.01,3" for i in range(11)]
    f.write_text("\n".join(rows) + "\n")
    d = motioncue.load_vehicle_csv(f, 1e-3)
    t = d["time_s"]
    assert len(t) == 1000  # t0 + k·dt, k = 1..1000, up to the last row's 1.5 s
    assert t[0] == pytest.approx(0.501) and t[-1] == pytest.approx(1.5)
    assert abs(d["a_mps2"][:, 0] - 2 * t).max() < 1e-12
    assert d["dw_radps2"] is None
    assert (d["speed_mps"] == 3).all()
