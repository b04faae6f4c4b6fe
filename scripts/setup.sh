#!/usr/bin/env bash
# motioncue setup: installs the system packages the build needs (Debian 12), then
# configures and builds into ./build. Idempotent: a second run installs nothing
# and rebuilds only what changed. Prints every step it takes.
#
#   scripts/setup.sh            install what is missing, configure, build
#   MOTIONCUE_BUILD_DIR=dir     build somewhere else (default: build)
#   MOTIONCUE_SKIP_APT=1        do not touch the system packages
#   MOTIONCUE_SANITIZERS=1      also build the sanitizer tree's CI part (build/sanitize: Clang,
#                               ASan+UBSan: the core and configuration unit tests and the fuzz
#                               harnesses); ctest then runs those tests and each harness for a
#                               bounded time. The README's test command (CI) sets it.
#   MOTIONCUE_SANITIZERS=all    the whole sanitizer tree (every test binary; ctest runs that
#                               tree's whole ctest but the labels docs/testing.md names)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${MOTIONCUE_BUILD_DIR:-$here/build}
say() { printf '[setup] %s\n' "$*" >&2; }

# ---- system packages -----------------------------------------------------------
packages=(
  g++ cmake ninja-build pkg-config          # toolchain
  libeigen3-dev                             # Eigen 3.4: kinematics and dynamics
  libsundials-dev                           # SUNDIALS 6.4: CVODE for the hydraulic plant
  libtomlplusplus-dev                       # toml++ 3.3: configuration files
  libcli11-dev                              # CLI11 2.1: command lines
  nlohmann-json3-dev                        # nlohmann/json 3.11: JSON lines of the generic bridge
  catch2                                    # Catch2 2.13: tests and benchmarks
  liblcm-dev liblcm-bin                     # LCM 1.3.1: library, lcm-gen, lcm-logger
  libcereal-dev                             # cereal 1.3: proxsuite's CMake config requires it (the MPC QP benchmark)
  libglib2.0-dev                            # lcm.pc requires glib-2.0 (not a dependency of liblcm-dev)
  libssl-dev                                # OpenSSL 3 libcrypto: HMAC-SHA256 of commands and vehicle states (motioncued)
  libsystemd-dev                            # sd_notify: the systemd unit's Type=notify and watchdog (motioncued)
  nlohmann-json3-dev                        # nlohmann-json 3.11: every JSON written or read (summary.json)
  default-jdk-headless liblcm-java          # the Java LCM types (motioncue_lcmtypes.jar) for lcm-spy
  libjchart2d-java                          # lcm-spy's charts (Debian's lcm-spy names the jar; docs/lcm.md)
  iproute2                                  # ip: the multicast route on lo for the UDP tests
  gnuplot-nox                               # figures (PNG via pngcairo)
  python3 python3-venv                      # LCM test client (venv with lcm==1.5.3)
  clang libclang-rt-14-dev                  # Clang 14 and its runtimes: ASan+UBSan, TSan, libFuzzer (docs/testing.md)
  libomp-14-dev                             # OpenMP for Clang: SUNDIALS's CMake config requires it
  libhdf5-dev                               # HDF5 1.10 (C): replay --format hdf5 (timeseries.h5)
  libdeflate-dev                            # libdeflate 1.14: timeseries.h5's chunks, deflated at twice zlib's speed
  python3-dev                               # Python's headers: the native module motioncue._core
)
if [[ "${MOTIONCUE_SKIP_APT:-0}" != 1 ]]; then
  missing=()
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if ((${#missing[@]})); then
    sudo=""
    if [[ $(id -u) -ne 0 ]]; then
      command -v sudo >/dev/null || { say "need root or sudo to install: ${missing[*]}"; exit 1; }
      sudo="sudo"
    fi
    say "installing: ${missing[*]}"
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    say "system packages: all present"
  fi
fi

# ---- Python test client: a venv with PyPI's lcm 1.5.3 ------------------------------
# The daemon links Debian's LCM 1.3.1 (and its lcm-gen); the Python client is written
# against PyPI's lcm, the same wire protocol (docs/lcm.md).
# Everything Python beyond the interpreter is in the venv, pinned (NumPy, h5py, pytest
# included: Debian's h5py is built against Debian's NumPy 1.24, which Dask and pyarrow have
# outgrown; docs/python.md says why).
venv="$here/.venv"
py=/usr/bin/python3
[[ -x "$py" ]] || py=$(command -v python3)
if [[ ! -x "$venv/bin/python" ]]; then
  say "creating $venv"
  "$py" -m venv "$venv"
elif grep -q "include-system-site-packages = true" "$venv/pyvenv.cfg"; then
  say "making $venv see only its own packages (a venv made by an earlier setup saw Debian's)"
  "$py" -m venv --upgrade "$venv"
fi
if ! "$venv/bin/python" -c "import lcm" 2>/dev/null; then
  say "installing lcm==1.5.3 into $venv"
  "$venv/bin/pip" install -q "lcm==1.5.3"
else
  say "python client venv: lcm present"
fi

# ---- the Python package's dependencies (docs/python.md, docs/sweeps.md) ---------------------
# Dask (LocalCluster and remote schedulers), pyarrow (Parquet tables: Debian 12 has no
# pyarrow), Optuna (the tuner), NumPy, h5py and pandas (the HDF5 time series read back) and
# pytest (the package's tests), pinned: one consistent set from PyPI, since Debian's NumPy 1.24
# is older than Dask and pyarrow accept; and pybind11 (headers and CMake config, for
# motioncue._core): Debian's 2.10 predates NumPy 2 and writes NumPy 2's arrays wrongly.
py_requirements=("dask[distributed]==2026.8.0" "distributed==2026.8.0" "optuna==5.0.0" "pyarrow==26.0.1" "numpy==2.4.6"
                 "pytest==9.2.0" "h5py==3.16.0" "pandas==3.1.2" "pybind11==2.13.6")
if ! "$venv/bin/python" - "${py_requirements[@]}" <<'PY' 2>/dev/null
import importlib.metadata as m, re, sys
for req in sys.argv[1:]:
    name, version = re.sub(r"\[.*\]", "", req).split("==")
    if m.version(name) != version:
        sys.exit(1)
PY
then
  say "installing ${py_requirements[*]} into $venv"
  "$venv/bin/pip" install -q "${py_requirements[@]}"
else
  say "python sweep/tune packages present"
fi
# An earlier setup made the source folder python/ importable; the package now lives in the
# build tree (below), with the native module beside the pure-Python modules.
rm -f "$venv"/lib/python3*/site-packages/motioncue-python.pth

# ---- PyPI-only C++ packages, into the project's prefix -------------------------------
# proxsuite (the MPC's QP solver, header-only, BSD-2; docs/cueing.md says why): Debian 12 has
# no package. Its wheel ships the headers and a CMake config under a cmeel prefix; the build
# finds it there (-Dproxsuite_DIR) and uses it privately (nothing of it is installed).
proxsuite_version=0.8.0
if ! "$venv/bin/python" -c "import importlib.metadata as m, sys; sys.exit(m.version('proxsuite') != '$proxsuite_version')" 2>/dev/null; then
  say "installing proxsuite==$proxsuite_version (headers and CMake config) into $venv"
  # --no-deps: only its headers and CMake config are used, not its Python module (whose
  # dependency SciPy is large and used by nothing here).
  "$venv/bin/pip" install -q --no-deps "proxsuite==$proxsuite_version"
else
  say "proxsuite $proxsuite_version present"
fi
proxsuite_dir=$("$venv/bin/python" - <<'PY'
import pathlib, site
for d in site.getsitepackages():
    c = pathlib.Path(d) / "cmeel.prefix" / "lib" / "cmake" / "proxsuite"
    if (c / "proxsuiteConfig.cmake").exists():
        print(c)
        break
PY
)
[[ -n "$proxsuite_dir" ]] || { say "proxsuite's CMake config not found in $venv"; exit 1; }
# DAQP (the MPC's QP solver: a dual active-set method, C, MIT; docs/cueing.md measures it
# against proxsuite): its PyPI source distribution carries the C library, which the build
# compiles from .deps/ into a private static library.
daqp_version=0.11.0
daqp_src="$here/.deps/daqp-$daqp_version/csrc"
if [[ ! -f "$daqp_src/src/daqp.c" ]]; then
  say "fetching the DAQP $daqp_version sources (PyPI sdist) into $here/.deps"
  mkdir -p "$here/.deps"
  # The sdist itself, from PyPI's simple index, checked against this SHA-256: `pip download
  # --no-binary` would first build the package's build requirements (Cython) from source,
  # minutes of CPU for a tarball.
  "$venv/bin/python" - "$daqp_version" "$here/.deps" <<'PY'
import hashlib, pathlib, re, sys, urllib.request
version, dest = sys.argv[1], pathlib.Path(sys.argv[2])
sha256 = "2f27baf18d2acca14186498e651b34e0bed455627e777d3fd8ba655e7e40f920"  # daqp-0.11.0.tar.gz
index = urllib.request.urlopen("https://pypi.org/simple/daqp/", timeout=60).read().decode()
m = re.search(r'href="([^"#]*/daqp-' + re.escape(version) + r'\.tar\.gz)#sha256=([0-9a-f]{64})"', index)
if not m:
    sys.exit(f"daqp {version}: no source distribution on https://pypi.org/simple/daqp/")
data = urllib.request.urlopen(m.group(1), timeout=120).read()
if hashlib.sha256(data).hexdigest() != sha256:
    sys.exit(f"daqp {version}: the sdist's SHA-256 is not the pinned {sha256}")
(dest / f"daqp-{version}.tar.gz").write_bytes(data)
PY
  tar -xzf "$here/.deps/daqp-$daqp_version.tar.gz" -C "$here/.deps"
else
  say "DAQP $daqp_version sources present"
fi

# ---- the Python package: BUILD/python on the venv's path ------------------------------
# The build assembles the package motioncue (pure-Python modules, the native _core, the
# LCM types) in $build_dir/python; a .pth file makes the venv import it from there, so a
# rebuild is all an edit needs. No console script goes into $venv/bin (docs/python.md).
site=$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
if [[ "$(cat "$site/motioncue-build.pth" 2>/dev/null)" != "$build_dir/python" ]]; then
  say "python package: $site/motioncue-build.pth -> $build_dir/python"
  printf '%s\n' "$build_dir/python" >"$site/motioncue-build.pth"
fi

# ---- configure and build -------------------------------------------------------
generator=()
if [[ ! -f "$build_dir/CMakeCache.txt" ]] && command -v ninja >/dev/null; then
  generator=(-G Ninja)
fi
san_dir=""
[[ "${MOTIONCUE_SANITIZERS:-0}" != 0 ]] && san_dir="$build_dir/sanitize"
say "configuring $build_dir"
pybind11_dir=$("$venv/bin/python" -m pybind11 --cmakedir)
cmake -S "$here" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -Dproxsuite_DIR="$proxsuite_dir" \
  -Dpybind11_DIR="$pybind11_dir" -DPython_EXECUTABLE="$venv/bin/python" \
  -DMOTIONCUE_DAQP_SOURCE_DIR="$daqp_src" -DMOTIONCUE_SANITIZER_BUILD_DIR="$san_dir" \
  -DMOTIONCUE_SANITIZER_TREE_ALL="$([[ "${MOTIONCUE_SANITIZERS:-0}" == all ]] && echo ON || echo OFF)" >/dev/null
jobs=$(nproc 2>/dev/null || echo 2)
say "building with $jobs jobs"
cmake --build "$build_dir" --parallel "$jobs"
say "built: $build_dir/bin"

# ---- the sanitizer tree: ASan+UBSan unit tests and the libFuzzer harnesses (Clang) -------
# ctest in $build_dir runs its unit tests and each harness for a bounded time (docs/testing.md).
if [[ -n "$san_dir" ]]; then
  san_generator=()
  if [[ ! -f "$san_dir/CMakeCache.txt" ]] && command -v ninja >/dev/null; then
    san_generator=(-G Ninja)
  fi
  # Batches of 6 here: sanitized Clang -O1 took more CPU with 12 (932 against 844 CPU-s).
  say "configuring $san_dir (clang, ASan+UBSan, libFuzzer harnesses)"
  cmake -S "$here" -B "$san_dir" "${san_generator[@]}" -DCMAKE_BUILD_TYPE=Sanitize \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_C_FLAGS_SANITIZE="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only" \
    -DMOTIONCUE_SANITIZE=address,undefined -DMOTIONCUE_FUZZ=ON -DMOTIONCUE_BUILD_BENCHMARKS=OFF \
    -DMOTIONCUE_BUILD_PYTHON=OFF -DMOTIONCUE_LCM_JAVA=OFF -DMOTIONCUE_UNITY_BATCH_SIZE=6 \
    -Dproxsuite_DIR="$proxsuite_dir" -DMOTIONCUE_DAQP_SOURCE_DIR="$daqp_src" >/dev/null
  # MOTIONCUE_SANITIZERS=1 (the README's test command, CI): the core and configuration unit
  # tests and the harnesses, what fits CI's time; =all: every target of the tree.
  san_targets=(--target motioncue_tests motioncue_fuzz_all motioncue_config_copy)
  [[ "${MOTIONCUE_SANITIZERS}" == all ]] && san_targets=()
  say "building $san_dir with $jobs jobs (${san_targets[*]:-every target})"
  cmake --build "$san_dir" --parallel "$jobs" "${san_targets[@]}"
  say "built: $san_dir/bin (sanitized tests, fuzz_* harnesses)"
fi
