include(Catch)

# Shared test support: custom Catch2 main with --random-count, platform helpers.
add_library(motioncue_test_support STATIC support/main.cpp support/test_support.cpp)
target_include_directories(motioncue_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motioncue_test_support PUBLIC motioncue::motioncue Catch2::Catch2 motioncue_warnings)
target_compile_definitions(motioncue_test_support PUBLIC
  MOTIONCUE_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  MOTIONCUE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CATCH_CONFIG_ENABLE_BENCHMARKING)
# Servo-loop support (reference trajectories, closed-loop runner) for the hydraulics tests
# and benchmarks.
add_library(motioncue_servo_support STATIC servo/reference_trajectories.cpp servo/closed_loop.cpp)
target_link_libraries(motioncue_servo_support PUBLIC motioncue_test_support)

if(MOTIONCUE_BUILD_TESTS)
  add_executable(motioncue_tests
    kinematics/test_rotation.cpp
    kinematics/test_inverse_kinematics.cpp
    kinematics/test_forward_kinematics.cpp
    kinematics/test_workspace.cpp
    dynamics/test_inverse_dynamics.cpp
    config/test_platform_config.cpp
    config/test_csv_table.cpp
    config/test_cueing_config.cpp
    config/test_engine_config.cpp
    cueing/test_lti_filter.cpp
    cueing/test_scaling.cpp
    cueing/test_euler_rates.cpp
    cueing/test_classical_washout.cpp
    cueing/test_thesis_cases.cpp
    cueing/test_mpc.cpp
    vehicle/test_half_car.cpp
    vehicle/test_head_motion.cpp
    vehicle/test_specific_force.cpp
    vehicle/test_angular_acceleration.cpp
    vehicle/test_input_conditioning.cpp
    config/test_vehicle_csv.cpp
    perception/test_vestibular.cpp
    engine/test_workspace_guard.cpp
    engine/test_engine.cpp
  )
  target_link_libraries(motioncue_tests PRIVATE motioncue_test_support)
  catch_discover_tests(motioncue_tests)

  # Hydraulic plant and leg servo (issue 4).
  add_executable(motioncue_hydraulics_tests
    hydraulics/test_actuator_model.cpp
    hydraulics/test_actuator_load.cpp
    hydraulics/test_hydraulic_plant.cpp
    hydraulics/test_capacity_monitor.cpp
    hydraulics/test_hydraulic_config.cpp
    servo/test_leg_servo.cpp
    servo/test_servo_config.cpp
    servo/test_tracking.cpp
  )
  target_link_libraries(motioncue_hydraulics_tests PRIVATE motioncue_servo_support)
  catch_discover_tests(motioncue_hydraulics_tests)

  # Objective cueing evaluation: OMCT and perception error (issue 7).
  add_executable(motioncue_evaluation_tests evaluation/test_omct.cpp evaluation/test_perception_error.cpp
    evaluation/test_tunings.cpp)
  target_link_libraries(motioncue_evaluation_tests PRIVATE motioncue_test_support)
  catch_discover_tests(motioncue_evaluation_tests)

  # The daemon (issue 6): state machine, hand-offs, motion core, in-process over memq://.
  if(MOTIONCUE_BUILD_DAEMON)
    add_executable(motioncue_daemon_tests daemon/test_state_machine.cpp daemon/test_lockfree.cpp daemon/test_lcm_types.cpp
      daemon/test_input_gate.cpp daemon/test_daemon_security.cpp
      daemon/test_motion_core.cpp daemon/test_daemon_memq.cpp daemon/test_lcm_log_stream.cpp)
    target_link_libraries(motioncue_daemon_tests PRIVATE motioncue_test_support motioncue_daemon)
    catch_discover_tests(motioncue_daemon_tests TEST_PREFIX "daemon: ")
    # Real UDP multicast on lo, the Python client (PyPI lcm 1.5.3), lcm-logger, SIGTERM,
    # and the log replayed by `motioncue replay --lcm-log`.
    add_test(NAME daemon_udp_python_client_sigterm_and_log_replay
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon/udp_integration.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(daemon_udp_python_client_sigterm_and_log_replay PROPERTIES TIMEOUT 180 LABELS daemon)
    # Issue 13's fault injection against the real daemon over UDP on lo: bad seqs, restarts,
    # takeover attempts, oversized fragments, refused and forged senders, spoofed sources
    # with and without HMAC, SIGHUP/SIGQUIT, SIGKILL and restart with a base simulator, a
    # 50 kHz flood, motioncuectl and the audit log. Prints the measured figures.
    add_test(NAME daemon_fault_injection
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon/fault_injection.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(daemon_fault_injection PROPERTIES TIMEOUT 900 LABELS daemon)
  endif()

  # Allocation tests: their own binary, with malloc and operator new interposed.
  add_executable(motioncue_alloc_tests test_no_allocation.cpp support/alloc_counter.cpp
    hydraulics/test_plant_no_allocation.cpp)
  target_link_libraries(motioncue_alloc_tests PRIVATE motioncue_test_support)
  if(MOTIONCUE_BUILD_DAEMON)
    target_sources(motioncue_alloc_tests PRIVATE daemon/test_daemon_no_allocation.cpp)
    target_link_libraries(motioncue_alloc_tests PRIVATE motioncue_daemon)
  endif()
  catch_discover_tests(motioncue_alloc_tests TEST_PREFIX "alloc: ")

  if(MOTIONCUE_BUILD_APPS)
    add_executable(motioncue_cli_tests apps/test_cli.cpp apps/test_replay.cpp)
    target_link_libraries(motioncue_cli_tests PRIVATE motioncue_test_support)
    target_compile_definitions(motioncue_cli_tests PRIVATE MOTIONCUE_CLI="$<TARGET_FILE:motioncue_cli>")
    add_dependencies(motioncue_cli_tests motioncue_cli motioncue_config_copy)
    catch_discover_tests(motioncue_cli_tests)

    # The refactoring guard: Cases 1 and 2, plant on and off, byte-identical time series and
    # equal summaries against tests/data/baseline (regenerated only by a change meant to
    # change behaviour, in the same commit: tests/regression/baseline.py --update).
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    add_test(NAME baseline_cases_byte_identical
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/regression/baseline.py
                     $<TARGET_FILE:motioncue_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(baseline_cases_byte_identical PROPERTIES LABELS regression TIMEOUT 300)

    # The OMCT command (its shortened run) and the replay's perception scores (issue 7).
    add_executable(motioncue_evaluation_cli_tests evaluation/test_evaluation_cli.cpp)
    target_link_libraries(motioncue_evaluation_cli_tests PRIVATE motioncue_test_support)
    target_compile_definitions(motioncue_evaluation_cli_tests PRIVATE MOTIONCUE_CLI="$<TARGET_FILE:motioncue_cli>")
    add_dependencies(motioncue_evaluation_cli_tests motioncue_cli motioncue_config_copy)
    catch_discover_tests(motioncue_evaluation_cli_tests)
  endif()
endif()

# The full OMCT of the shipped configuration (docs/evaluation.md) is its own target, not part
# of the default test run (which runs the shortened form):
#   cmake --build build --target omct_full    ->  build/omct_full/omct.csv and the Bode plots
# With -DMOTIONCUE_OMCT_FULL=ON it is also a ctest test, labelled omct_full, that fails when a
# limit, the guard or the plant acted during any of its runs.
if(MOTIONCUE_BUILD_APPS)
  add_custom_target(omct_full
    COMMAND motioncue_cli omct --config ${PROJECT_SOURCE_DIR}/config/motioncue.toml --out ${PROJECT_BINARY_DIR}/omct_full
    DEPENDS motioncue_cli motioncue_config_copy
    USES_TERMINAL
    COMMENT "Full OMCT of config/motioncue.toml into ${PROJECT_BINARY_DIR}/omct_full")
  option(MOTIONCUE_OMCT_FULL "Add the full OMCT run to the ctest tests (label omct_full)" OFF)
  if(MOTIONCUE_OMCT_FULL AND MOTIONCUE_BUILD_TESTS)
    add_test(NAME omct_full COMMAND motioncue_cli omct --config ${PROJECT_SOURCE_DIR}/config/motioncue.toml
                                    --out ${CMAKE_CURRENT_BINARY_DIR}/omct_full)
    set_tests_properties(omct_full PROPERTIES LABELS omct_full TIMEOUT 3600
                         FAIL_REGULAR_EXPRESSION "limit, the guard or the plant acted")
  endif()
endif()

if(MOTIONCUE_BUILD_BENCHMARKS)
  add_executable(motioncue_bench benchmarks/bench_kinematics.cpp benchmarks/bench_cueing.cpp
    benchmarks/bench_hydraulics.cpp benchmarks/bench_engine.cpp benchmarks/bench_mpc.cpp)
  target_link_libraries(motioncue_bench PRIVATE motioncue_test_support motioncue_servo_support)
  if(TARGET proxsuite::proxsuite)
    # The MPC's QP solved with proxsuite too: the measurement behind choosing DAQP.
    target_link_libraries(motioncue_bench PRIVATE proxsuite::proxsuite)
    target_compile_definitions(motioncue_bench PRIVATE MOTIONCUE_BENCH_PROXSUITE)
  endif()
  # A smoke run (few samples) keeps the benchmarks building and running in CI; the real
  # measurement is scripts/bench.sh.
  add_test(NAME benchmarks_smoke COMMAND motioncue_bench [benchmark] --benchmark-samples 3 --benchmark-no-analysis)
  set_tests_properties(benchmarks_smoke PROPERTIES LABELS benchmark)
endif()

if(MOTIONCUE_BUILD_TESTS)
  add_test(NAME install_and_find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
  set_tests_properties(install_and_find_package PROPERTIES LABELS install TIMEOUT 600)
endif()

if(MOTIONCUE_BUILD_TESTS AND MOTIONCUE_BUILD_APPS)
  add_test(NAME example_vendor_loop COMMAND motioncue_example_vendor_loop)
  set_tests_properties(example_vendor_loop PROPERTIES PASS_REGULAR_EXPRESSION "t = 3.000 s")
endif()
