# A simulator vendor's programs, built against an installed motioncue: one per exported
# target, so that each target's usage requirements are proven on their own.
cmake_minimum_required(VERSION 3.22)
project(motioncue_consumer LANGUAGES CXX)
option(WITH_DAEMON "The installed motioncue has the daemon and the LCM types" ON)
find_package(motioncue 0.1 CONFIG REQUIRED)
foreach(t core config tools)
  if(NOT TARGET motioncue::${t})
    message(FATAL_ERROR "motioncue::${t} is not exported")
  endif()
endforeach()
add_executable(consumer main.cpp)                       # the umbrella
target_link_libraries(consumer PRIVATE motioncue::motioncue)
add_executable(consumer_core core.cpp)                  # core alone
target_link_libraries(consumer_core PRIVATE motioncue::core)
add_executable(consumer_config config.cpp)              # config (and core through it)
target_link_libraries(consumer_config PRIVATE motioncue::config)
add_executable(consumer_tools tools.cpp)                # tools
target_link_libraries(consumer_tools PRIVATE motioncue::tools)
if(WITH_DAEMON)
  add_executable(consumer_lcmtypes lcmtypes.cpp)        # the generated messages alone
  target_link_libraries(consumer_lcmtypes PRIVATE motioncue::lcmtypes)
  # Optimised, unlike the others: at -O0 GCC does no strict-aliasing optimisation, so only at
  # -O2 does this program prove that the installed target's -fno-strict-aliasing reaches it
  # (LCM's coretypes read double arrays through uint64_t pointers; docs/lcm.md). The
  # target's INTERFACE flag comes after this one on the command line.
  target_compile_options(consumer_lcmtypes PRIVATE -O2)
  add_executable(consumer_daemon daemon.cpp)            # the daemon's runtime
  target_link_libraries(consumer_daemon PRIVATE motioncue::daemon)
endif()
