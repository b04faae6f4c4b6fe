# The shared-library build: the libraries alone (no apps, tests, benchmarks, Python or Java: the
# smallest build that has every library) configured with -DBUILD_SHARED_LIBS=ON, installed
# into a fresh prefix, each library checked for its SONAME (SOVERSION major.minor), and the
# consumer of tests/install built against it with find_package and with pkg-config, and run.
# Inputs: SOURCE_DIR, WORK_DIR, WITH_DAEMON, proxsuite_DIR, DAQP_DIR, GENERATOR.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(build "${WORK_DIR}/build")
set(prefix "${WORK_DIR}/prefix")
include("${CMAKE_CURRENT_LIST_DIR}/install_common.cmake")
if(WITH_DAEMON)
  set(daemon_flag ON)
else()
  set(daemon_flag OFF)
endif()
# Built without optimisation (-O0, no debug info): this test is about what is installed and
# how a consumer links it, not speed; -O3 cost 7-8 min of the suite's 2 cores. Each library's
# files in one unity batch: the templates they share instantiated once per library. Built by
# Clang where there is one (scripts/setup.sh installs it for the sanitizer tree): at -O0 it
# compiles these Eigen-heavy files in less than half GCC's time, and the consumers below,
# built by the default compiler (GCC), then also check that the two link together.
find_program(CLANG_CXX clang++)
find_program(CLANG_C clang)
set(compiler_flags "")
if(CLANG_CXX AND CLANG_C)
  set(compiler_flags -DCMAKE_CXX_COMPILER=${CLANG_CXX} -DCMAKE_C_COMPILER=${CLANG_C})
endif()
run("shared configure" ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${build}" -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Debug ${compiler_flags}
    -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DCMAKE_C_FLAGS_DEBUG=-O0
    -DMOTIONCUE_UNITY_BATCH_SIZE=0 -DBUILD_SHARED_LIBS=ON -DMOTIONCUE_BUILD_APPS=OFF -DMOTIONCUE_BUILD_TESTS=OFF -DMOTIONCUE_BUILD_BENCHMARKS=OFF
    -DMOTIONCUE_LCM_JAVA=OFF -DMOTIONCUE_BUILD_PYTHON=OFF -DMOTIONCUE_BUILD_DAEMON=${daemon_flag} -Dproxsuite_DIR=${proxsuite_DIR}
    -DMOTIONCUE_DAQP_SOURCE_DIR=${DAQP_DIR})
run("shared build" ${CMAKE_COMMAND} --build "${build}" --parallel 2)
run("shared install" ${CMAKE_COMMAND} --install "${build}" --prefix "${prefix}")

file(STRINGS "${SOURCE_DIR}/CMakeLists.txt" project_line REGEX "^project\\(motioncue VERSION")
string(REGEX MATCH "VERSION ([0-9]+)\\.([0-9]+)\\.([0-9]+)" _ "${project_line}")
set(soversion "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}")
set(libs core config tools)
if(WITH_DAEMON)
  list(APPEND libs daemon)
endif()
find_program(READELF readelf REQUIRED)
foreach(l ${libs})
  set(so "${prefix}/lib/libmotioncue_${l}.so")
  if(NOT EXISTS "${so}" OR NOT IS_SYMLINK "${so}" OR NOT EXISTS "${so}.${soversion}")
    message(FATAL_ERROR "shared library ${so} (and its .${soversion} link) not installed")
  endif()
  run("readelf ${l}" ${READELF} -d "${so}")
  if(NOT run_out MATCHES "Library soname: \\[libmotioncue_${l}\\.so\\.${soversion}\\]")
    message(FATAL_ERROR "libmotioncue_${l}.so: SONAME is not libmotioncue_${l}.so.${soversion}:\n${run_out}")
  endif()
endforeach()
if(EXISTS "${prefix}/lib/libmotioncue_core.a")
  message(FATAL_ERROR "a static core was installed by the shared build")
endif()

set(cfg "${prefix}/share/motioncue/config")
# A prefix outside the dynamic loader's paths (not /usr/local/lib, no ldconfig): the programs
# find the installed libraries through LD_LIBRARY_PATH, as docs/architecture.md tells a vendor.
set(ENV{LD_LIBRARY_PATH} "${prefix}/lib")
run("consumer configure" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/consumer" -B "${WORK_DIR}/consumer"
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DWITH_DAEMON=${daemon_flag})
run("consumer build" ${CMAKE_COMMAND} --build "${WORK_DIR}/consumer" --parallel 2)
run("consumer (shared)" "${WORK_DIR}/consumer/consumer" "${cfg}/platforms/default.toml")
run("consumer_config (shared)" "${WORK_DIR}/consumer/consumer_config" "${cfg}")
if(WITH_DAEMON)
  run("consumer_daemon (shared)" "${WORK_DIR}/consumer/consumer_daemon" "${cfg}/motioncue.toml")
  run("ldd consumer_daemon" ldd "${WORK_DIR}/consumer/consumer_daemon")
  if(NOT run_out MATCHES "libmotioncue_daemon\\.so\\.${soversion} => ${prefix}/lib/")
    message(FATAL_ERROR "consumer_daemon does not load the installed shared daemon:\n${run_out}")
  endif()
endif()
# pkg-config, shared: no private libraries in --libs.
set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
pkg_config_args(motioncue pc_args "-lmotioncue_core")
if(pc_args MATCHES "sundials|daqp")
  message(FATAL_ERROR "pkg-config --libs of the shared build names private libraries: ${pc_args}")
endif()
run("pkg-config build (shared)" c++ -O0 "${SOURCE_DIR}/tests/install/consumer/main.cpp" -o "${WORK_DIR}/pc_consumer" ${pc_args})
run("pkg-config consumer (shared)" ${CMAKE_COMMAND} -E env "LD_LIBRARY_PATH=${prefix}/lib" "${WORK_DIR}/pc_consumer"
    "${cfg}/platforms/default.toml")
message(STATUS "shared install test: everything passed")
