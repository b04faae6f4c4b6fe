"""replay --format hdf5 read back with h5py against the CSV of the same run; the package's shape."""

import csv
import os
import pathlib
import resource
import subprocess
import sys

import h5py
import numpy as np
import pytest

import motioncue


def replay(cli, source_dir, out, *extra):
    subprocess.run([cli, "replay", "--scenario", str(source_dir / "config/scenarios/thesis_case2.toml"), "--out", str(out),
                    "--no-figures", "--quiet", *extra], check=True)


def expected_unit(name: str) -> str:
    for suffix, unit in (("_mps2", "m/s^2"), ("_radps", "rad/s"), ("_mps", "m/s"), ("_rad", "rad"), ("_mA", "mA"),
                         ("_bar", "bar"), ("_N", "N"), ("_m", "m"), ("_s", "s")):
        if name.endswith(suffix):
            return unit
    return "1"


def test_hdf5_time_series_equals_the_csv_of_the_same_run(cli, source_dir, tmp_path):
    # Case 2's 20 000 rows: two full chunks of 8 192 and a partial one padded with zeros, all
    # shuffled and coded by the writer itself (zlib_fast_planes) and stored as they are: h5py's
    # own shuffle and deflate filters read them.
    replay(cli, source_dir, tmp_path / "csv", "--plant", "on")
    replay(cli, source_dir, tmp_path / "h5", "--plant", "on", "--format", "hdf5")
    assert not (tmp_path / "h5" / "timeseries.csv").exists()
    with open(tmp_path / "csv" / "timeseries.csv") as f:
        rows = list(csv.reader(f))
    header, table = rows[0], np.array(rows[1:], dtype=float)
    with h5py.File(tmp_path / "h5" / "timeseries.h5", "r") as h:
        assert list(h.attrs["columns"]) == header
        assert h.attrs["tick_s"] == pytest.approx(1e-3) and h.attrs["decimate"] == 1
        assert h.attrs["name"] == "thesis_case2"
        for k, name in enumerate(header):
            d = h[name]
            assert d.ndim == 1 and d.shape[0] == table.shape[0], name
            assert d.attrs["units"] == expected_unit(name), name
            assert d.chunks is not None and d.compression == "gzip" and d.shuffle, name
            values = d[:]
            if name in ("status", "guard_active", "engine_flags"):
                assert values.dtype == np.int64 and (values == table[:, k]).all(), name
            elif name == "time_s":
                assert np.abs(values - table[:, k]).max() < 5.1e-4
            else:  # the CSV rounds to 9 significant digits; HDF5 keeps every bit
                assert np.allclose(values, table[:, k], rtol=1e-8, atol=1e-300), name
    # The summaries agree (timings aside).
    import json
    a = json.loads((tmp_path / "csv" / "summary.json").read_text())
    b = json.loads((tmp_path / "h5" / "summary.json").read_text())
    for key in ("max_leg_length_error_m", "max_leg_force_N", "perception"):
        assert a[key] == b[key]


def test_hdf5_without_compression_holds_the_same_bits(cli, source_dir, tmp_path):
    replay(cli, source_dir, tmp_path / "z1", "--plant", "off", "--format", "hdf5")
    replay(cli, source_dir, tmp_path / "z0", "--plant", "off", "--format", "hdf5", "--hdf5-deflate", "0")
    replay(cli, source_dir, tmp_path / "z6", "--plant", "off", "--format", "hdf5", "--hdf5-deflate", "6")
    with h5py.File(tmp_path / "z1" / "timeseries.h5", "r") as a, h5py.File(tmp_path / "z0" / "timeseries.h5", "r") as b, \
            h5py.File(tmp_path / "z6" / "timeseries.h5", "r") as c:
        assert list(a.attrs["columns"]) == list(b.attrs["columns"]) == list(c.attrs["columns"])
        for name in a.attrs["columns"]:
            assert a[name].compression == "gzip" and b[name].compression is None and not b[name].shuffle, name
            assert c[name].compression == "gzip" and c[name].shuffle, name
            assert b[name].chunks is not None, name
            assert np.array_equal(a[name][:], b[name][:]) and np.array_equal(c[name][:], b[name][:]), name
    # Level 6 (libdeflate after the stored planes) is smaller than level 1 (runs only).
    assert (tmp_path / "z6" / "timeseries.h5").stat().st_size < (tmp_path / "z1" / "timeseries.h5").stat().st_size
    assert (tmp_path / "z0" / "timeseries.h5").stat().st_size > (tmp_path / "z1" / "timeseries.h5").stat().st_size
    # The full chunk's stream as stored (docs/engine.md): for a measured signal its random low
    # byte planes are stored deflate blocks (the block header right after the zlib header is
    # 0x00: not final, stored), and zlib's own inflate, which HDF5's filter calls, reads it
    # to the shuffled bytes of the uncompressed file's chunk.
    import zlib
    with h5py.File(tmp_path / "z1" / "timeseries.h5", "r") as a, h5py.File(tmp_path / "z0" / "timeseries.h5", "r") as b:
        stored = 0
        for name in ("leg1_length_m", "head_x_m", "perceived_f_sim_x_mps2", "guard_active"):
            mask, stream = a[name].id.read_direct_chunk((0,))
            assert mask == 0, name
            raw = np.asarray(b[name][: a[name].chunks[0]]).tobytes()
            n = len(raw) // 8
            shuffled = bytes(raw[i * 8 + j] for j in range(8) for i in range(n))
            assert zlib.decompress(stream) == shuffled, name
            stored += stream[2] == 0x00
        assert stored >= 2  # the three signals (the flag column's planes are runs)
    r = subprocess.run([cli, "replay", "--scenario", str(source_dir / "config/scenarios/thesis_case2.toml"), "--out",
                        str(tmp_path / "bad"), "--format", "hdf5", "--hdf5-deflate", "10"], capture_output=True, text=True)
    assert r.returncode != 0 and "--hdf5-deflate" in r.stderr and not (tmp_path / "bad").exists()


def test_hdf5_is_readable_by_pandas_through_h5py(cli, source_dir, tmp_path):
    pd = pytest.importorskip("pandas")
    replay(cli, source_dir, tmp_path / "h5", "--plant", "off", "--format", "hdf5", "--decimate", "10")
    with h5py.File(tmp_path / "h5" / "timeseries.h5", "r") as h:
        frame = pd.DataFrame({c: h[c][:] for c in h.attrs["columns"]})
    assert len(frame) == 2000 and frame["time_s"].iloc[0] == pytest.approx(0.001)


def peak_rss_kib(cmd) -> int:
    code = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True); "
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    out = subprocess.run([sys.executable, "-c", code, *cmd], check=True, capture_output=True, text=True)
    return int(out.stdout.split()[-1])


def test_replay_memory_does_not_grow_with_the_drive(cli, source_dir, tmp_path):
    # Case 1's 20 s and the same profile held ten times as long (200 s): streamed, the peak
    # RSS differs by far less than the ~60 MiB that holding 180 000 more states and their
    # CSV rows took before.
    long = tmp_path / "long.toml"
    text = (source_dir / "config/scenarios/thesis_case1.toml").read_text()
    long.write_text(text.replace('name = "thesis_case1"', 'name = "long"').replace("duration_s = 20.0", "duration_s = 200.0"))
    base = [cli, "replay", "--plant", "off", "--no-figures", "--quiet", "--decimate", "100"]
    short_kib = peak_rss_kib(base + ["--scenario", str(source_dir / "config/scenarios/thesis_case1.toml"),
                                     "--out", str(tmp_path / "s")])
    long_kib = peak_rss_kib(base + ["--scenario", str(long), "--out", str(tmp_path / "l")])
    assert long_kib - short_kib < 4 * 1024, (short_kib, long_kib)


def test_a_failed_replay_leaves_no_partial_result(cli, source_dir, tmp_path):
    drive = tmp_path / "bad.csv"
    rows = ["time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps"]
    rows += [f"{0.01 * i:.2f},0.5,0,0,0,0,0" for i in range(2000)]
    rows[1500] = "14.99,0.5,0,0,nan,0,0"  # far into the drive: found while streaming
    drive.write_text("\n".join(rows) + "\n")
    out = tmp_path / "out"
    r = subprocess.run([cli, "replay", "--input", str(drive), "--out", str(out), "--no-figures", "--quiet", "--format",
                        "hdf5"], capture_output=True, text=True)
    assert r.returncode != 0
    assert "bad.csv:1501" in r.stderr and "wx_radps" in r.stderr
    assert not out.exists() or list(out.iterdir()) == []


def test_package_layout():
    assert motioncue.__file__.endswith("__init__.py")
    # motioncue.lcmtypes: the daemon's messages, encoded and decoded.
    from motioncue import lcmtypes
    v = lcmtypes.vehicle_state_t()
    v.utime = 123
    back = lcmtypes.vehicle_state_t.decode(v.encode())
    assert back.utime == 123
    # No console script shadows the C++ tool.
    venv_bin = pathlib.Path(sys.prefix) / "bin"
    assert not (venv_bin / "motioncue").exists()
    # Typed: stubs and the PEP 561 marker ship with the package.
    pkg = pathlib.Path(motioncue.__file__).parent
    assert (pkg / "_core.pyi").exists() and (pkg / "py.typed").exists()
    assert "m/s^2" in motioncue.run_drive.__doc__ or "(N, 3)" in motioncue.run_drive.__doc__


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ELF symbol tables: Linux builds only")
def test_the_native_module_exports_none_of_the_engines_symbols():
    """The module links the engine's static libraries with their symbols local
    (--exclude-libs,ALL; docs/python.md "What a whole-drive call costs"): a motioncue or Eigen
    function exported from it would mean every call between the engine's own functions goes
    through the PLT, about 2 % of a plant-off tick the CLI does not pay."""
    import shutil
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("binutils' nm is not installed")
    from motioncue import _core
    out = subprocess.run([nm, "-D", "--defined-only", _core.__file__], check=True, capture_output=True,
                         text=True).stdout
    exported = [line.split()[-1] for line in out.splitlines() if line.strip()]
    assert "PyInit__core" in exported
    engine = [s for s in exported if s.startswith(("_ZN9motioncue", "_ZNK9motioncue", "_ZN5Eigen", "_ZNK5Eigen"))]
    assert engine == [], f"{len(engine)} of the engine's symbols exported, e.g. {engine[:3]}"
