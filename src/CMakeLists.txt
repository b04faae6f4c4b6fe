# ---- DAQP, the MPC's QP solver (C, MIT), private to core ----------------------------------
add_subdirectory(${MOTIONCUE_DAQP_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/daqp_src EXCLUDE_FROM_ALL)
add_library(motioncue_daqp STATIC ${daqp_src})
target_include_directories(motioncue_daqp PUBLIC $<BUILD_INTERFACE:${MOTIONCUE_DAQP_SOURCE_DIR}/include>)
target_link_libraries(motioncue_daqp PRIVATE m)
set_target_properties(motioncue_daqp PROPERTIES C_VISIBILITY_PRESET hidden)

# ---- core: the stages and the Engine -------------------------------------------------
add_library(motioncue_core STATIC
  core/cueing/classical_washout.cpp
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
add_library(motioncue::core ALIAS motioncue_core)
set_target_properties(motioncue_core PROPERTIES EXPORT_NAME core)
target_include_directories(motioncue_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(motioncue_core PUBLIC cxx_std_17)
target_link_libraries(motioncue_core
  PUBLIC Eigen3::Eigen
  PRIVATE motioncue_daqp SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband $<BUILD_INTERFACE:motioncue_warnings>)

# ---- config: the TOML files ---------------------------------------------------------------
add_library(motioncue_config STATIC
  config/toml_reader.cpp
  config/platform_config.cpp
  config/hydraulic_config.cpp
  config/servo_config.cpp
  config/cueing_config.cpp
  config/vehicle_config.cpp
  config/scenario_config.cpp
  config/engine_config.cpp
  config/csv_table.cpp
  config/vehicle_csv.cpp
  config/config_paths.cpp
  config/loaders.cpp
)
add_library(motioncue::config ALIAS motioncue_config)
set_target_properties(motioncue_config PROPERTIES EXPORT_NAME config)
target_include_directories(motioncue_config PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motioncue_config PUBLIC motioncue_core
                      PRIVATE tomlplusplus::tomlplusplus $<BUILD_INTERFACE:motioncue_warnings>)

# ---- tools: replay reports, OMCT, figures ---------------------------------------------------
add_library(motioncue_tools STATIC
  tools/report/gnuplot.cpp
  tools/report/replay.cpp
  tools/report/timeseries.cpp
  tools/report/timeseries_hdf5.cpp
  tools/report/summary.cpp
  tools/report/figures.cpp
  tools/evaluation/omct.cpp
  tools/evaluation/omct_report.cpp
)
add_library(motioncue::tools ALIAS motioncue_tools)
set_target_properties(motioncue_tools PROPERTIES EXPORT_NAME tools)
target_include_directories(motioncue_tools PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motioncue_tools PUBLIC motioncue_core motioncue_config Threads::Threads
                      PRIVATE hdf5::hdf5 $<BUILD_INTERFACE:motioncue_warnings>)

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
  set(_lcm_types vehicle_state_t actuator_command_t platform_status_t engine_command_t actuator_feedback_t)
  set(_lcm_types_v1 vehicle_state_t platform_status_t engine_command_t)
  set(_gen ${PROJECT_BINARY_DIR}/generated)
  set(_hpp "")
  set(_py "")
  set(_lcm_files "")
  set(_lcm_files_v1 "")
  foreach(t ${_lcm_types})
    list(APPEND _hpp ${_gen}/lcmtypes/motioncue/${t}.hpp)
    list(APPEND _py ${_gen}/python/motioncue/${t}.py)
    list(APPEND _lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/lcm/types/${t}.lcm)
  endforeach()
  foreach(t ${_lcm_types_v1})
    list(APPEND _hpp_v1 ${_gen}/lcmtypes/motioncue_v1/${t}.hpp)
    list(APPEND _lcm_files_v1 ${CMAKE_CURRENT_SOURCE_DIR}/lcm/types/v1/${t}.lcm)
  endforeach()
  add_custom_command(
    OUTPUT ${_hpp} ${_py} ${_hpp_v1}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}/lcmtypes ${_gen}/python
    COMMAND ${LCM_GEN} --cpp --cpp-hpath ${_gen}/lcmtypes ${_lcm_files} ${_lcm_files_v1}
    COMMAND ${LCM_GEN} --python --ppath ${_gen}/python ${_lcm_files}
    DEPENDS ${_lcm_files} ${_lcm_files_v1}
    COMMENT "lcm-gen (LCM ${LCM_VERSION}): C++ and Python bindings of the motioncue messages")
  add_custom_target(motioncue_lcmtypes_gen DEPENDS ${_hpp} ${_py} ${_hpp_v1})
  # For the Python package (python/CMakeLists.txt: motioncue.lcmtypes).
  set(MOTIONCUE_LCM_TYPES ${_lcm_types} PARENT_SCOPE)
  set(MOTIONCUE_LCM_PY_DIR ${_gen}/python PARENT_SCOPE)
  add_library(motioncue_lcmtypes INTERFACE)
  add_dependencies(motioncue_lcmtypes motioncue_lcmtypes_gen)
  target_include_directories(motioncue_lcmtypes INTERFACE $<BUILD_INTERFACE:${_gen}/lcmtypes>)
  target_link_libraries(motioncue_lcmtypes INTERFACE PkgConfig::LCM)
  # LCM 1.3.1's lcm_coretypes.h reads double arrays through uint64_t pointers (a strict-
  # aliasing violation): GCC 12 at -O2 and above then encodes and decodes them as zeros.
  # Every user of the generated types needs -fno-strict-aliasing (docs/lcm.md; tested).
  target_compile_options(motioncue_lcmtypes INTERFACE -fno-strict-aliasing)

  add_library(motioncue_daemon STATIC daemon/daemon_params.cpp daemon/daemon_config.cpp daemon/motion_core.cpp
                                      daemon/daemon.cpp daemon/receive_thread.cpp daemon/udp_receiver.cpp
                                      daemon/realtime_thread.cpp daemon/publish_thread.cpp daemon/message_auth.cpp
                                      daemon/lcm_log.cpp daemon/lcm_log_stream.cpp)
  target_include_directories(motioncue_daemon PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(motioncue_daemon PUBLIC motioncue_core motioncue_config motioncue_tools motioncue_lcmtypes
                        Threads::Threads PRIVATE OpenSSL::Crypto motioncue_warnings)
  # The software version in platform_status_t: the project version and `git describe` at
  # configure time (re-run cmake to refresh it).
  execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _git_rc)
  if(NOT _git_rc EQUAL 0 OR _git_describe STREQUAL "")
    set(_git_describe "unknown")
  endif()
  target_compile_definitions(motioncue_daemon PRIVATE MOTIONCUE_VERSION="${PROJECT_VERSION}"
                             MOTIONCUE_GIT_DESCRIBE="${_git_describe}")

  # Other programs generate their own bindings from the installed .lcm files.
  install(FILES ${_lcm_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/motioncue/lcm)
  install(FILES ${_hpp} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/motioncue_lcmtypes/motioncue)
  install(FILES ${_hpp_v1} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/motioncue_lcmtypes/motioncue_v1)
  install(FILES ${_lcm_files_v1} DESTINATION ${CMAKE_INSTALL_DATADIR}/motioncue/lcm/v1)
endif()
