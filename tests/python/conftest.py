"""Shared fixtures of the sweep and tuner tests: the motioncue tool, the short drives, one
LocalCluster of two single-threaded workers for the whole session."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(__file__).resolve().parent / "data"
DRIVES = [str(DATA / "short_brake.toml"), str(DATA / "short_turn.toml")]
AGGRESSIVE = str(ROOT / "config" / "motioncue_aggressive.toml")


@pytest.fixture(scope="session")
def motioncue():
    exe = os.environ.get("MOTIONCUE_CLI", str(ROOT / "build" / "bin" / "motioncue"))
    if not pathlib.Path(exe).exists():
        pytest.fail(f"{exe}: no motioncue tool (build it, or set MOTIONCUE_CLI)")
    return exe


@pytest.fixture(scope="session")
def client():
    from motioncue import sweep
    c, cluster = sweep.make_client(workers=2)
    yield c
    c.close()
    cluster.close()
