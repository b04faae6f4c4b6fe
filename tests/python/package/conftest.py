"""Shared fixtures: the C++ tool (for comparisons), the source tree, a case-1 drive."""

import os
import pathlib
import shutil

import pytest

SOURCE = pathlib.Path(os.environ.get("MOTIONCUE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[3]))


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    return SOURCE


@pytest.fixture(scope="session")
def cli() -> str:
    exe = os.environ.get("MOTIONCUE_CLI", str(SOURCE / "build" / "bin" / "motioncue"))
    if not os.access(exe, os.X_OK):
        pytest.skip(f"the C++ tool {exe} is not built")
    return exe


@pytest.fixture()
def config_copy(tmp_path: pathlib.Path) -> pathlib.Path:
    """A private copy of the shipped config/ folder, to break one key in."""
    dst = tmp_path / "config"
    shutil.copytree(SOURCE / "config", dst)
    return dst
