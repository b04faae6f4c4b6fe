cmake_minimum_required(VERSION 3.22)
project(motioncue VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Real-time motion-cueing engine for Stewart-platform driving simulators")

# ---- options -----------------------------------------------------------------
option(MOTIONCUE_BUILD_APPS "Build the motioncue command-line tools" ON)
option(MOTIONCUE_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(MOTIONCUE_BUILD_BENCHMARKS "Build the Catch2 benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(MOTIONCUE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(MOTIONCUE_BUILD_DAEMON "Build motioncued and the LCM messages (needs LCM)" ON)
option(MOTIONCUE_BUILD_PYTHON "Build the Python package motioncue (needs pybind11, Python's headers)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- dependencies (all from the system's packages; see scripts/setup.sh) -------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense
             sunmatrixband sunlinsolband)
find_package(tomlplusplus 3.3 REQUIRED CONFIG)
find_package(Threads REQUIRED)
# timeseries.h5 (motioncue replay --format hdf5): Debian's libhdf5-dev (serial), C API only.
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT TARGET hdf5::hdf5)
  add_library(hdf5::hdf5 INTERFACE IMPORTED)
  target_include_directories(hdf5::hdf5 INTERFACE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(hdf5::hdf5 INTERFACE ${HDF5_C_LIBRARIES})
  target_compile_definitions(hdf5::hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
endif()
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
endif()

add_library(motioncue_warnings INTERFACE)
target_compile_options(motioncue_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<AND:$<BOOL:${MOTIONCUE_WARNINGS_AS_ERRORS}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)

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

# ---- install and export (find_package(motioncue CONFIG)) -------------------------
install(DIRECTORY include/motioncue DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/motioncue/config)
install(TARGETS motioncue_core motioncue_daqp motioncue_config motioncue_tools motioncue EXPORT motioncueTargets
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

# The build tree mirrors the install layout (bin/, share/motioncue/config) so that the
# tools find the shipped configuration from either.
add_custom_target(motioncue_config_copy ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/config
          ${PROJECT_BINARY_DIR}/share/motioncue/config
  COMMENT "Copying config/ into the build tree")
