# ---- DAQP, the MPC's QP solver (C, MIT), private to core ----------------------------------
add_subdirectory(${MOTIONCUE_DAQP_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/daqp_src EXCLUDE_FROM_ALL)
add_library(motioncue_daqp STATIC ${daqp_src})
target_include_directories(motioncue_daqp PUBLIC $<BUILD_INTERFACE:${MOTIONCUE_DAQP_SOURCE_DIR}/include>)
target_link_libraries(motioncue_daqp PRIVATE m)
set_target_properties(motioncue_daqp PROPERTIES C_VISIBILITY_PRESET hidden)

# The libraries are static by default; -DBUILD_SHARED_LIBS=ON builds them shared, with
# SOVERSION major.minor (ABI may change with every minor version while the major is 0; the
# CMake package is SameMinorVersion-compatible alike). DAQP stays a private static library.
set(MOTIONCUE_SOVERSION "${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}")
function(motioncue_library_properties target export_name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name} VERSION ${PROJECT_VERSION}
                        SOVERSION ${MOTIONCUE_SOVERSION})
endfunction()

# The version header (cmake/version.hpp.in) and the revision compiled into core
# (src/core/version.cpp): `git describe` at configure time.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/motioncue/version.hpp @ONLY)
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE _git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR _git_describe STREQUAL "")
  set(_git_describe "unknown")
endif()
set(MOTIONCUE_GIT_REVISION "${_git_describe}" PARENT_SCOPE)

# ---- core: the stages and the Engine -------------------------------------------------
add_library(motioncue_core
  core/version.cpp
  core/cueing/classical_washout.cpp
  core/cueing/lti_filter.cpp
  core/cueing/mpc_cueing.cpp
  core/cueing/mpc_qp.cpp
  core/vehicle/half_car.cpp
  core/vehicle/scenario.cpp
  core/hydraulics/hydraulic_plant.cpp
  core/hydraulics/plant_cvode.cpp
  core/hydraulics/plant_block_solver.cpp
  core/hydraulics/plant_rk4.cpp
  core/hydraulics/plant_trapezoidal.cpp
  core/engine/engine.cpp
)
# The three heaviest files compile on their own, beside the batches (they would be the tail of
# a unity build on two cores).
set_source_files_properties(core/cueing/mpc_qp.cpp core/engine/engine.cpp core/cueing/lti_filter.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The one exception to the tree's -fno-strict-aliasing (top-level CMakeLists.txt): the MPC's
# re-linearisation, condensing and QP, Eigen's dynamic-size products, measured 9 % faster per
# solve with strict aliasing (motioncue_bench "mpc cueing", alternating runs: 0.73 against
# 0.80 ms median). The price: the inline functions it shares with the tick (37 of them, among
# them leg_state and rotation_from_rpy) exist in two compilations, the same arithmetic
# scheduled differently, and which one a binary keeps depends on the link order (a review
# found the CLI, the daemon and the Python module keeping mpc_qp.cpp's leg_state, the
# benchmark program engine.cpp's). No result depends on it; a speed comparison between
# binaries may, by a little.
set_source_files_properties(core/cueing/mpc_qp.cpp PROPERTIES COMPILE_OPTIONS
                            $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fstrict-aliasing>)
add_library(motioncue::core ALIAS motioncue_core)
motioncue_library_properties(motioncue_core core)
target_include_directories(motioncue_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_source_files_properties(core/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "MOTIONCUE_BUILD_VERSION=\"${PROJECT_VERSION}\";MOTIONCUE_GIT_REVISION=\"${_git_describe}\"")
target_compile_features(motioncue_core PUBLIC cxx_std_17)
target_link_libraries(motioncue_core
  PUBLIC Eigen3::Eigen
  PRIVATE motioncue_daqp SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband $<BUILD_INTERFACE:motioncue_warnings>)

# ---- config: the TOML files ---------------------------------------------------------------
add_library(motioncue_config
  config/toml_reader.cpp
  config/platform_config.cpp
  config/hydraulic_config.cpp
  config/servo_config.cpp
  config/cueing_config.cpp
  config/vehicle_config.cpp
  config/scenario_config.cpp
  config/engine_config.cpp
  config/csv_table.cpp
  config/drive_limits.cpp
  config/vehicle_csv.cpp
  config/config_paths.cpp
  config/loaders.cpp
)
add_library(motioncue::config ALIAS motioncue_config)
motioncue_library_properties(motioncue_config config)
target_include_directories(motioncue_config PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The last place default_config_dir() looks (config_paths.hpp): this build's install prefix.
set_source_files_properties(config/config_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "MOTIONCUE_INSTALL_CONFIG_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/motioncue/config\"")
target_link_libraries(motioncue_config PUBLIC motioncue_core
                      PRIVATE tomlplusplus::tomlplusplus $<BUILD_INTERFACE:motioncue_warnings>)

# ---- tools: replay reports, OMCT, figures ---------------------------------------------------
add_library(motioncue_tools
  tools/report/gnuplot.cpp
  tools/report/replay.cpp
  tools/report/timeseries.cpp
  tools/report/timeseries_hdf5.cpp
  tools/report/summary.cpp
  tools/report/figures.cpp
  tools/report/comparison.cpp
  tools/evaluation/omct.cpp
  tools/evaluation/omct_report.cpp
)
add_library(motioncue::tools ALIAS motioncue_tools)
motioncue_library_properties(motioncue_tools tools)
target_include_directories(motioncue_tools PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motioncue_tools PUBLIC motioncue_core motioncue_config Threads::Threads
                      PRIVATE hdf5::hdf5 PkgConfig::LIBDEFLATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                              $<BUILD_INTERFACE:motioncue_warnings>)

# ---- the umbrella ---------------------------------------------------------------------------
add_library(motioncue INTERFACE)
add_library(motioncue::motioncue ALIAS motioncue)
set_target_properties(motioncue PROPERTIES EXPORT_NAME motioncue)
target_link_libraries(motioncue INTERFACE motioncue_core motioncue_config motioncue_tools)

# ---- the daemon: LCM types (lcm-gen at build time) and the runtime ----------------------
if(MOTIONCUE_BUILD_DAEMON)
  # Today's types (package motioncue) and, for reading logs of the round-1 fingerprints,
  # the round-1 definitions as package motioncue_v1 (same fields, so the same fingerprints:
  # LCM's fingerprint does not depend on the package; tests/daemon/test_lcm_types.cpp).
  # Bindings (docs/lcm.md): C++ (installed headers, target motioncue::lcmtypes), Python (the
  # subpackage motioncue.lcmtypes: lcm-gen's package `motioncue` moved one level down, since
  # the name motioncue is the engine's Python package) and Java (motioncue_lcmtypes.jar, for
  # lcm-spy). Generated at build time, never committed.
  set(_lcm_types vehicle_state_t actuator_command_t platform_status_t engine_command_t actuator_feedback_t)
  set(_lcm_types_v1 vehicle_state_t platform_status_t engine_command_t)
  set(_gen ${PROJECT_BINARY_DIR}/generated)
  set(_hpp "")
  set(_py ${_gen}/python/motioncue/lcmtypes/__init__.py)
  set(_java "")
  set(_lcm_files "")
  set(_lcm_files_v1 "")
  foreach(t ${_lcm_types})
    list(APPEND _hpp ${_gen}/lcmtypes/motioncue/${t}.hpp)
    list(APPEND _py ${_gen}/python/motioncue/lcmtypes/${t}.py)
    list(APPEND _java ${_gen}/java/motioncue/${t}.java)
    list(APPEND _lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/lcm/types/${t}.lcm)
  endforeach()
  foreach(t ${_lcm_types_v1})
    list(APPEND _hpp_v1 ${_gen}/lcmtypes/motioncue_v1/${t}.hpp)
    list(APPEND _lcm_files_v1 ${CMAKE_CURRENT_SOURCE_DIR}/lcm/types/v1/${t}.lcm)
  endforeach()
  add_custom_command(
    OUTPUT ${_hpp} ${_py} ${_hpp_v1}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}/lcmtypes ${_gen}/lcmgen_python ${_gen}/python/motioncue
    COMMAND ${LCM_GEN} --cpp --cpp-hpath ${_gen}/lcmtypes ${_lcm_files} ${_lcm_files_v1}
    COMMAND ${LCM_GEN} --python --ppath ${_gen}/lcmgen_python ${_lcm_files}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_gen}/python/motioncue/lcmtypes
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${_gen}/lcmgen_python/motioncue ${_gen}/python/motioncue/lcmtypes
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/lcm/python_build_tree_init.py ${_gen}/python/motioncue/__init__.py
    DEPENDS ${_lcm_files} ${_lcm_files_v1} ${CMAKE_CURRENT_SOURCE_DIR}/lcm/python_build_tree_init.py
    COMMENT "lcm-gen (LCM ${LCM_VERSION}): C++ and Python (motioncue.lcmtypes) bindings of the motioncue messages")
  set(_gen_outputs ${_hpp} ${_py} ${_hpp_v1})
  if(MOTIONCUE_LCM_JAVA)
    set(_jar ${_gen}/java/motioncue_lcmtypes.jar)
    add_custom_command(
      OUTPUT ${_jar}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${_gen}/java
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}/java/classes
      COMMAND ${LCM_GEN} --java --jpath ${_gen}/java ${_lcm_files}
      COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -source 8 -target 8 -cp ${MOTIONCUE_LCM_JAR} -d ${_gen}/java/classes ${_java}
      COMMAND ${Java_JAR_EXECUTABLE} cf ${_jar} -C ${_gen}/java/classes .
      DEPENDS ${_lcm_files}
      COMMENT "lcm-gen + javac: motioncue_lcmtypes.jar (lcm-spy decodes the channels with it)")
    list(APPEND _gen_outputs ${_jar})
  endif()
  add_custom_target(motioncue_lcmtypes_gen ALL DEPENDS ${_gen_outputs})
  # The generated C++ types: header-only, on LCM (pkg-config), with the flag they need.
  # For the Python package (python/CMakeLists.txt copies motioncue/lcmtypes into it).
  set(MOTIONCUE_LCM_TYPES ${_lcm_types} PARENT_SCOPE)
  set(MOTIONCUE_LCM_PY_DIR ${_gen}/python PARENT_SCOPE)
  add_library(motioncue_lcmtypes INTERFACE)
  add_library(motioncue::lcmtypes ALIAS motioncue_lcmtypes)
  set_target_properties(motioncue_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
  add_dependencies(motioncue_lcmtypes motioncue_lcmtypes_gen)
  target_include_directories(motioncue_lcmtypes INTERFACE $<BUILD_INTERFACE:${_gen}/lcmtypes>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/motioncue_lcmtypes>)
  target_link_libraries(motioncue_lcmtypes INTERFACE PkgConfig::LCM)
  # LCM 1.3.1's lcm_coretypes.h reads double arrays through uint64_t pointers (a strict-
  # aliasing violation): GCC 12 at -O2 and above then encodes and decodes them as zeros.
  # Every user of the generated types needs -fno-strict-aliasing: the target carries it to
  # every consumer, installed too (docs/lcm.md; tested in the build and in tests/install).
  target_compile_options(motioncue_lcmtypes INTERFACE -fno-strict-aliasing)

  add_library(motioncue_daemon daemon/daemon_params.cpp daemon/daemon_config.cpp daemon/motion_core.cpp
                               daemon/daemon.cpp daemon/receive_thread.cpp daemon/udp_receiver.cpp
                               daemon/realtime_thread.cpp daemon/publish_thread.cpp daemon/message_auth.cpp
                               daemon/lcm_log.cpp daemon/lcm_log_stream.cpp daemon/lcm_eventlog_reader.cpp
                               daemon/service_notify.cpp)
  add_library(motioncue::daemon ALIAS motioncue_daemon)
  motioncue_library_properties(motioncue_daemon daemon)
  target_include_directories(motioncue_daemon PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(motioncue_daemon PUBLIC motioncue_core motioncue_config motioncue_tools motioncue_lcmtypes
                        Threads::Threads PRIVATE OpenSSL::Crypto PkgConfig::SYSTEMD $<BUILD_INTERFACE:motioncue_warnings>)

  # ---- bridges: simulators' telemetry (BeamNG MotionSim, LFS OutSim, generic CSV/JSON lines)
  # converted into vehicle_state_t (docs/integrations.md). After the daemon layer: they use
  # its LCM types and message authentication; toml++ (mappings) and nlohmann/json (JSON lines).
  find_package(nlohmann_json 3.10 REQUIRED CONFIG)
  add_library(motioncue_bridges STATIC bridges/bridge_sample.cpp bridges/beamng_motionsim.cpp bridges/lfs_outsim.cpp
                                       bridges/generic_mapping.cpp bridges/bridge_runner.cpp)
  target_link_libraries(motioncue_bridges PUBLIC motioncue_core motioncue_daemon motioncue_lcmtypes
                        PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json motioncue_warnings)

  # Other programs generate their own bindings from the installed .lcm files.
  # Other programs generate their own bindings from the installed .lcm files, or use ours:
  # include/motioncue_lcmtypes (C++), MOTIONCUE_INSTALL_PYTHONDIR/motioncue/lcmtypes (Python),
  # share/java/motioncue_lcmtypes.jar (Java).
  install(FILES ${_lcm_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/motioncue/lcm)
  install(FILES ${_hpp} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/motioncue_lcmtypes/motioncue)
  install(FILES ${_hpp_v1} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/motioncue_lcmtypes/motioncue_v1)
  install(FILES ${_lcm_files_v1} DESTINATION ${CMAKE_INSTALL_DATADIR}/motioncue/lcm/v1)
  install(FILES ${_py} DESTINATION ${MOTIONCUE_INSTALL_PYTHONDIR}/motioncue/lcmtypes)
  if(MOTIONCUE_LCM_JAVA)
    install(FILES ${_jar} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
  endif()
endif()
