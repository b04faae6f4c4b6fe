cmake_minimum_required(VERSION 3.22)
project(motioncue VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Real-time motion-cueing engine for Stewart-platform driving simulators")

# ---- options -----------------------------------------------------------------
option(MOTIONCUE_BUILD_APPS "Build the motioncue command-line tools" ON)
option(MOTIONCUE_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(MOTIONCUE_BUILD_BENCHMARKS "Build the Catch2 benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(MOTIONCUE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(MOTIONCUE_BUILD_DAEMON "Build motioncued and the LCM messages (needs LCM)" ON)
option(MOTIONCUE_LCM_JAVA "Build the Java LCM types (motioncue_lcmtypes.jar, for lcm-spy; needs a JDK and liblcm-java)" ON)
# Unity build: each target's files compiled in batches, so that the Eigen, Catch2 and proxsuite
# templates they share are parsed and instantiated once per batch instead of once per file:
# the main build 2 290 -> about 1 060 CPU-s with the compiled-once LTI algebra (docs/testing.md).
option(MOTIONCUE_UNITY_BUILD "Compile each target's sources in batches (CMake's unity build)" ON)
set(MOTIONCUE_UNITY_BATCH_SIZE 12 CACHE STRING "Files per unity batch (0: a target's files in one)")
if(MOTIONCUE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${MOTIONCUE_UNITY_BATCH_SIZE})
endif()
option(BUILD_SHARED_LIBS "Build the motioncue libraries shared (SOVERSION major.minor) instead of static" OFF)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  set(_python_site "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
else()
  set(_python_site "lib/python3/site-packages")
endif()
set(MOTIONCUE_INSTALL_PYTHONDIR "${_python_site}" CACHE STRING
    "Where the Python LCM types (motioncue/lcmtypes) are installed, relative to the prefix (PYTHONPATH=<prefix>/this)")
set(MOTIONCUE_INSTALL_SYSTEMDDIR "lib/systemd/system" CACHE STRING
    "Where the systemd unit is installed, relative to the prefix (systemd reads /usr/local/lib/systemd/system and /lib/systemd/system)")
option(MOTIONCUE_BUILD_PYTHON "Build the Python package motioncue (needs pybind11, Python's headers)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# One code generation of the engine in every binary, the fastest measured (GCC 12, one core,
# the 600 s drive; docs/python.md "What a whole-drive call costs"):
# - no semantic interposition: in position-independent code GCC may then inline and call the
#   engine's own functions directly, as in an executable (Clang's default);
# - no strict aliasing: the LCM users (the CLI, the daemon) must have it (src/CMakeLists.txt),
#   and their copies of the header-only engine (the linker keeps one copy of each inline
#   function per binary) came out smaller and faster than the libraries' own (a profile of
#   the same drive counted 26 % more samples in the libraries' 6x6 LU, 14 % more in their
#   forward kinematics, 11 % more in their inverse dynamics). With the libraries built alike, the
#   Python module's tick (which has only the libraries' copies) costs what the CLI's does.
# Neither changes a result (the regression baseline is identical): x86-64 without -march has
# no FMA to contract into, and nothing is reassociated without -ffast-math. One exception,
# measured the other way: the MPC's QP file (src/CMakeLists.txt says what it costs).
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU>:-fno-semantic-interposition>
                    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-strict-aliasing>)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- dependencies (all from the system's packages; see scripts/setup.sh) -------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense
             sunmatrixband sunlinsolband)
find_package(tomlplusplus 3.3 REQUIRED CONFIG)
# Every JSON written or read (summary.json; the tests read it): nlohmann-json, header-only.
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(Threads REQUIRED)
# timeseries.h5 (motioncue replay --format hdf5): Debian's libhdf5-dev (serial), C API only.
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT TARGET hdf5::hdf5)
  add_library(hdf5::hdf5 INTERFACE IMPORTED)
  target_include_directories(hdf5::hdf5 INTERFACE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(hdf5::hdf5 INTERFACE ${HDF5_C_LIBRARIES})
  target_compile_definitions(hdf5::hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
endif()
set(MOTIONCUE_HDF5_LIBRARIES "${HDF5_C_LIBRARIES}")  # for the installed package's config
# timeseries.h5's chunks: libdeflate (Debian's libdeflate-dev, pkg-config only) for the
# Adler-32 of every chunk and the deflate of levels 2-9, the zlib stream HDF5's deflate filter
# reads, at twice zlib's speed; level 1 is the writer's own code (docs/engine.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate>=1.10)
# The MPC's QP solvers, from PyPI (scripts/setup.sh): DAQP's C sources (compiled here into a
# private static library) and proxsuite's headers (measured against DAQP: docs/cueing.md).
set(MOTIONCUE_DAQP_SOURCE_DIR "${PROJECT_SOURCE_DIR}/.deps/daqp-0.11.0/csrc" CACHE PATH
    "DAQP's C sources (csrc of the daqp PyPI sdist; scripts/setup.sh fetches them)")
if(NOT EXISTS "${MOTIONCUE_DAQP_SOURCE_DIR}/src/daqp.c")
  message(FATAL_ERROR "DAQP's sources are not in ${MOTIONCUE_DAQP_SOURCE_DIR}: run scripts/setup.sh "
                      "(it fetches them from PyPI), or set MOTIONCUE_DAQP_SOURCE_DIR")
endif()
find_package(proxsuite CONFIG COMPONENTS proxsuite)
if(MOTIONCUE_BUILD_DAEMON)
  # Debian 12's LCM 1.3.1 ships pkg-config only (no CMake package). lcm-gen comes from the
  # same release (liblcm-bin): bindings must match the library (docs/lcm.md).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm>=1.3)
  find_program(LCM_GEN lcm-gen REQUIRED)
  find_program(LCM_LOGGER lcm-logger)
  # HMAC-SHA256 of commands and vehicle states (docs/daemon.md, Security): OpenSSL's libcrypto.
  find_package(OpenSSL 3.0 REQUIRED COMPONENTS Crypto)
  # sd_notify (READY, WATCHDOG, STOPPING) for the systemd unit's Type=notify: libsystemd.
  pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
  if(MOTIONCUE_LCM_JAVA)
    # The Java types for lcm-spy (docs/lcm.md): javac and jar of a JDK, LCM's lcm.jar.
    find_package(Java 1.8 REQUIRED COMPONENTS Development)
    pkg_get_variable(_lcm_java_classpath lcm-java classpath)
    find_file(MOTIONCUE_LCM_JAR lcm.jar HINTS ${_lcm_java_classpath} /usr/share/java REQUIRED
              DOC "LCM's Java library (Debian: liblcm-java)")
  endif()
endif()

# ---- sanitizers and fuzzing (issue 20; docs/testing.md) ----------------------------
# scripts/setup.sh builds a second tree, build/sanitize, with Clang, ASan+UBSan and the
# libFuzzer harnesses; scripts/sanitize.sh tsan a third with ThreadSanitizer.
set(MOTIONCUE_SANITIZE "" CACHE STRING "Sanitizers for the whole tree: address,undefined or thread (empty: none)")
if(MOTIONCUE_SANITIZE)
  # Every finding stops the program (no recovery), with usable stack traces.
  add_compile_options(-fsanitize=${MOTIONCUE_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MOTIONCUE_SANITIZE})
endif()
option(MOTIONCUE_FUZZ "Build the libFuzzer harnesses of tests/fuzz (Clang; everything gets -fsanitize=fuzzer-no-link)" OFF)
if(MOTIONCUE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOTIONCUE_FUZZ needs Clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# The sanitizer tree's location, given to the main tree by scripts/setup.sh: its ASan+UBSan
# unit tests and a bounded run of every fuzz harness become tests of this tree's ctest.
set(MOTIONCUE_SANITIZER_BUILD_DIR "" CACHE PATH "The ASan+UBSan+libFuzzer tree whose tests this tree's ctest runs")

add_library(motioncue_warnings INTERFACE)
target_compile_options(motioncue_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<AND:$<BOOL:${MOTIONCUE_WARNINGS_AS_ERRORS}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)

# -O1 instead of -O3 for a target whose own files need no speed (the unit-test programs, the
# daemon's, motioncuectl's and the bridges' command-line glue): in an optimised GCC build most
# of their compile time is GCC optimising Catch2's expanded assertions, CLI11's header-only
# parser and the Eigen code they include, while what they run is in the libraries (-O3, as
# shipped). -O1 changes no result: x86-64 without -march has no FMA to contract into, and GCC
# reassociates nothing without -ffast-math. Not in a sanitizer tree (-O1 everywhere already).
function(motioncue_light_optimisation target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT MOTIONCUE_SANITIZE)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O1>)
  endif()
endfunction()

# ---- the layers (docs/architecture.md): core -> config -> tools, daemon -> apps ----------
# core:   the pipeline's stages and the Engine on plain parameter structs (header-only Eigen
#         kinematics and dynamics; the CVODE plant); no file formats, no I/O.
# config: every key, unit, default and range of the TOML files, once; ConfigError.
# tools:  replay reports, the OMCT, figures.   daemon: motioncued's runtime over LCM.
# motioncue::motioncue is the umbrella (core + config + tools) that vendors link.
add_subdirectory(src)

# ---- apps, tests -----------------------------------------------------------------
if(MOTIONCUE_BUILD_APPS)
  find_package(CLI11 2.1 REQUIRED CONFIG)
  add_subdirectory(apps)
endif()
if(MOTIONCUE_BUILD_TESTS OR MOTIONCUE_BUILD_BENCHMARKS)
  find_package(Catch2 2.13 REQUIRED CONFIG)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- the Python package (python/: pybind11 module + pure-Python modules) ------------
if(MOTIONCUE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---- install and export (find_package(motioncue CONFIG), pkg-config) --------------------
install(DIRECTORY include/motioncue DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/motioncue/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/motioncue)
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/motioncue/config PATTERN systemd EXCLUDE)
set(_motioncue_targets motioncue_core motioncue_daqp motioncue_config motioncue_tools motioncue)
if(MOTIONCUE_BUILD_DAEMON)
  list(APPEND _motioncue_targets motioncue_daemon motioncue_lcmtypes)
endif()
install(TARGETS ${_motioncue_targets} EXPORT motioncueTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT motioncueTargets NAMESPACE motioncue::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motioncue)
configure_package_config_file(cmake/motioncueConfig.cmake.in
  ${PROJECT_BINARY_DIR}/motioncueConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motioncue)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/motioncueConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/motioncueConfig.cmake
              ${PROJECT_BINARY_DIR}/motioncueConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motioncue)
# pkg-config: motioncue (core + config + tools) and motioncue-daemon (cmake/*.pc.in). With
# static libraries everything the final link needs is in Libs/Requires (plain
# `pkg-config --libs` works); shared, only what the headers need.
file(RELATIVE_PATH MOTIONCUE_PC_PREFIX_FROM_PCDIR "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
set(_sundials_libs "-lsundials_cvode -lsundials_nvecserial -lsundials_sunmatrixdense -lsundials_sunlinsoldense -lsundials_sunmatrixband -lsundials_sunlinsolband")
if(BUILD_SHARED_LIBS)
  set(MOTIONCUE_PC_REQUIRES "")
  set(MOTIONCUE_PC_REQUIRES_PRIVATE "tomlplusplus hdf5-serial libdeflate")
  set(MOTIONCUE_PC_LIBS "")
  set(MOTIONCUE_PC_LIBS_PRIVATE "-lmotioncue_daqp ${_sundials_libs} -lm")
  set(MOTIONCUE_PC_DAEMON_REQUIRES "")
  set(MOTIONCUE_PC_DAEMON_REQUIRES_PRIVATE "libcrypto libsystemd")
else()
  set(MOTIONCUE_PC_REQUIRES "tomlplusplus hdf5-serial libdeflate")
  set(MOTIONCUE_PC_REQUIRES_PRIVATE "")
  set(MOTIONCUE_PC_LIBS "-lmotioncue_daqp ${_sundials_libs} -lm")
  set(MOTIONCUE_PC_LIBS_PRIVATE "")
  set(MOTIONCUE_PC_DAEMON_REQUIRES "libcrypto libsystemd")
  set(MOTIONCUE_PC_DAEMON_REQUIRES_PRIVATE "")
endif()
foreach(_pc motioncue motioncue-daemon)
  if(_pc STREQUAL "motioncue-daemon" AND NOT MOTIONCUE_BUILD_DAEMON)
    continue()
  endif()
  configure_file(cmake/${_pc}.pc.in ${PROJECT_BINARY_DIR}/${_pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${_pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
# systemd: the unit and its system user (sysusers.d); docs/daemon.md. The unit names the
# programs by absolute path: configured here for the build's prefix (the copy the tests
# check), and again at install time for the prefix `cmake --install --prefix` is given.
if(MOTIONCUE_BUILD_DAEMON AND MOTIONCUE_BUILD_APPS)
  set(MOTIONCUE_UNIT_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}")
  set(MOTIONCUE_UNIT_CONFIGDIR "${CMAKE_INSTALL_FULL_DATADIR}/motioncue/config")
  configure_file(config/systemd/motioncued.service.in ${PROJECT_BINARY_DIR}/systemd/motioncued.service @ONLY)
  install(CODE "
    set(MOTIONCUE_UNIT_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    set(MOTIONCUE_UNIT_CONFIGDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/motioncue/config\")
    configure_file(\"${PROJECT_SOURCE_DIR}/config/systemd/motioncued.service.in\"
                   \"${PROJECT_BINARY_DIR}/systemd/install/motioncued.service\" @ONLY)")
  install(FILES ${PROJECT_BINARY_DIR}/systemd/install/motioncued.service DESTINATION ${MOTIONCUE_INSTALL_SYSTEMDDIR})
  install(FILES config/systemd/motioncue.sysusers.conf DESTINATION lib/sysusers.d RENAME motioncue.conf)
endif()

# The build tree mirrors the install layout (bin/, share/motioncue/config) so that the
# tools find the shipped configuration from either.
add_custom_target(motioncue_config_copy ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/config
          ${PROJECT_BINARY_DIR}/share/motioncue/config
  COMMENT "Copying config/ into the build tree")
