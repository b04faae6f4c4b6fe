add_executable(motioncue_cli
  motioncue/main.cpp
  motioncue/platform_commands.cpp
  motioncue/replay_command.cpp
  motioncue/omct_command.cpp
  motioncue/engine_options.cpp
  motioncue/check_command.cpp
)
set_target_properties(motioncue_cli PROPERTIES OUTPUT_NAME motioncue)
target_link_libraries(motioncue_cli PRIVATE motioncue::motioncue CLI11::CLI11 motioncue_warnings)
# replay --lcm-log reads the daemon's logs: only where the daemon is built (it needs LCM).
if(MOTIONCUE_BUILD_DAEMON)
  target_link_libraries(motioncue_cli PRIVATE motioncue_daemon)
  target_compile_definitions(motioncue_cli PRIVATE MOTIONCUE_WITH_DAEMON=1)
else()
  target_compile_definitions(motioncue_cli PRIVATE MOTIONCUE_WITH_DAEMON=0)
endif()
install(TARGETS motioncue_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The vendor's loop of the README, built by CI.
add_executable(motioncue_example_vendor_loop example/vendor_loop.cpp)
target_link_libraries(motioncue_example_vendor_loop PRIVATE motioncue::motioncue motioncue_warnings)

# The daemon's, motioncuectl's and the bridges' own code is command-line glue, compiled at -O1
# (motioncue_light_optimisation; CLI11 at -O3 was 22 s of motioncuectl's 26). The motioncue
# command keeps -O3: its ik, fk and dynamics commands run the header-only kinematics in its
# own files.

# The daemon, motioncuectl and the bridges need LCM: only with MOTIONCUE_BUILD_DAEMON.
if(MOTIONCUE_BUILD_DAEMON)
  # motioncued: the headless daemon.
  add_executable(motioncued motioncued/main.cpp motioncued/latency_test.cpp)
  target_link_libraries(motioncued PRIVATE motioncue_daemon CLI11::CLI11 motioncue_warnings)
  motioncue_light_optimisation(motioncued)
  install(TARGETS motioncued RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # motioncuectl: the operator's engage | park | reset | status, acknowledged.
  add_executable(motioncuectl motioncuectl/main.cpp)
  target_link_libraries(motioncuectl PRIVATE motioncue_daemon CLI11::CLI11 motioncue_warnings)
  motioncue_light_optimisation(motioncuectl)
  install(TARGETS motioncuectl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # The simulator bridges (docs/integrations.md): one command per source.
  foreach(_b beamng lfs generic)
    add_executable(motioncue_bridge_${_b} bridges/${_b}_main.cpp)
    set_target_properties(motioncue_bridge_${_b} PROPERTIES OUTPUT_NAME motioncue-bridge-${_b})
    target_link_libraries(motioncue_bridge_${_b} PRIVATE motioncue_bridges CLI11::CLI11 motioncue_warnings)
    motioncue_light_optimisation(motioncue_bridge_${_b})
    install(TARGETS motioncue_bridge_${_b} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endforeach()
endif()
