include(Catch)

# In a sanitizer tree (MOTIONCUE_SANITIZE) the Catch2 tests tagged [slow] -- those over 1.5 s
# in Release, numerics run 20x slower and more under ASan+UBSan, and those over 15 s sanitized
# (the CVODE plant ran 70x slower: two of its three end-to-end tests) -- are not registered unless
# MOTIONCUE_SANITIZE_SLOW is ON (docs/testing.md): the short ones reach the same code.
option(MOTIONCUE_SANITIZE_SLOW "In a sanitizer tree, also register the [slow] Catch2 tests" OFF)
# -w NoTests: a ctest entry whose name matches no test case fails instead of passing with
# nothing run (a ';' in a TEST_CASE's name split it in two, and both halves "passed").
set(_catch_spec EXTRA_ARGS -w NoTests)
if(MOTIONCUE_SANITIZE AND NOT MOTIONCUE_SANITIZE_SLOW)
  list(PREPEND _catch_spec TEST_SPEC "~[slow]")
endif()

# In a fuzzing tree (MOTIONCUE_FUZZ) the test programs' own files get no coverage
# instrumentation: libFuzzer needs it in the libraries it fuzzes (and fuzz/ turns it back on
# for the harnesses), not in the unit tests, whose files it made 13 % slower to compile.
if(MOTIONCUE_FUZZ)
  get_property(_options DIRECTORY PROPERTY COMPILE_OPTIONS)
  list(REMOVE_ITEM _options -fsanitize=fuzzer-no-link)
  set_property(DIRECTORY PROPERTY COMPILE_OPTIONS ${_options})
endif()

# Shared test support: custom Catch2 main with --random-count, platform helpers.
add_library(motioncue_test_support STATIC support/main.cpp support/test_support.cpp)
# The Catch2 runner (Catch2 2.x's implementation, one file) is built without optimisation,
# alone: at -O3 it took 35 s of GCC and with ASan+UBSan at -O1 68 s of Clang, against 21 and
# 19 s at -O0, and how fast the runner itself runs does not matter.
set_source_files_properties(support/main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS -O0)
target_include_directories(motioncue_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motioncue_test_support PUBLIC motioncue::motioncue Catch2::Catch2 nlohmann_json::nlohmann_json motioncue_warnings)
target_compile_definitions(motioncue_test_support PUBLIC
  MOTIONCUE_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  MOTIONCUE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CATCH_CONFIG_ENABLE_BENCHMARKING)
# Servo-loop support (reference trajectories, closed-loop runner) for the hydraulics tests
# and benchmarks.
add_library(motioncue_servo_support STATIC servo/reference_trajectories.cpp servo/closed_loop.cpp)
target_link_libraries(motioncue_servo_support PUBLIC motioncue_test_support)

# The unit-test programs are compiled at -O1 in an optimised build (motioncue_light_optimisation,
# the top-level CMakeLists.txt; motioncue_tests' first batch: 82 s at -O3, 60 s at -O1). Not the
# benchmarks, the allocation tests (they check the Release code paths) or the support
# libraries the benchmarks share.

if(MOTIONCUE_BUILD_TESTS)
  add_executable(motioncue_tests
    kinematics/test_rotation.cpp
    kinematics/test_inverse_kinematics.cpp
    kinematics/test_forward_kinematics.cpp
    kinematics/test_workspace.cpp
    dynamics/test_inverse_dynamics.cpp
    config/test_platform_config.cpp
    config/test_csv_table.cpp
    config/test_input_hardening.cpp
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
    tools/test_gnuplot.cpp
    tools/test_timeseries_hdf5.cpp
  )
  target_link_libraries(motioncue_tests PRIVATE motioncue_test_support PkgConfig::LIBDEFLATE hdf5::hdf5)
  motioncue_light_optimisation(motioncue_tests)
  catch_discover_tests(motioncue_tests ${_catch_spec})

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
  motioncue_light_optimisation(motioncue_hydraulics_tests)
  catch_discover_tests(motioncue_hydraulics_tests ${_catch_spec})

  # Objective cueing evaluation: OMCT and perception error (issue 7).
  add_executable(motioncue_evaluation_tests evaluation/test_omct.cpp evaluation/test_perception_error.cpp
    evaluation/test_tunings.cpp)
  target_link_libraries(motioncue_evaluation_tests PRIVATE motioncue_test_support)
  motioncue_light_optimisation(motioncue_evaluation_tests)
  catch_discover_tests(motioncue_evaluation_tests ${_catch_spec})

  # The daemon (issue 6): state machine, hand-offs, motion core, in-process over memq://.
  if(MOTIONCUE_BUILD_DAEMON)
    add_executable(motioncue_daemon_tests daemon/test_state_machine.cpp daemon/test_lockfree.cpp daemon/test_lcm_types.cpp
      daemon/test_input_gate.cpp daemon/test_daemon_security.cpp
      daemon/test_motion_core.cpp daemon/test_daemon_memq.cpp daemon/test_service_notify.cpp daemon/test_lcm_log.cpp
      daemon/test_lcm_log_stream.cpp)
    target_link_libraries(motioncue_daemon_tests PRIVATE motioncue_test_support motioncue_daemon)
    motioncue_light_optimisation(motioncue_daemon_tests)
    catch_discover_tests(motioncue_daemon_tests TEST_PREFIX "daemon: " ${_catch_spec})
    # The simulator bridges (issue 18): golden packets from the public protocol descriptions,
    # the generic mappings, the runner's counters, and end to end into the daemon.
    add_executable(motioncue_bridge_tests bridges/test_bridges.cpp bridges/test_bridge_daemon.cpp)
    target_link_libraries(motioncue_bridge_tests PRIVATE motioncue_test_support motioncue_bridges)
    motioncue_light_optimisation(motioncue_bridge_tests)
    catch_discover_tests(motioncue_bridge_tests TEST_PREFIX "bridge_" ${_catch_spec})
    # The three commands as a user runs them (dry runs, exit codes, SIGTERM, UDP on lo).
    add_test(NAME bridge_commands COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bridges/bridge_cli.py ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(bridge_commands PROPERTIES TIMEOUT 120 LABELS bridge)
    # Real UDP multicast on lo, the Python client (PyPI lcm 1.5.3), lcm-logger, SIGTERM,
    # and the log replayed by `motioncue replay --lcm-log`.
    add_test(NAME daemon_udp_python_client_sigterm_and_log_replay
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon/udp_integration.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(daemon_udp_python_client_sigterm_and_log_replay PROPERTIES TIMEOUT 180 LABELS daemon COST 100)
    # Issue 13's fault injection against the real daemon over UDP on lo: bad seqs, restarts,
    # takeover attempts, oversized fragments, refused and forged senders, spoofed sources
    # with and without HMAC, SIGHUP/SIGQUIT, SIGKILL and restart with a base simulator, a
    # 50 kHz flood, motioncuectl and the audit log. Prints the measured figures.
    add_test(NAME daemon_fault_injection
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon/fault_injection.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(daemon_fault_injection PROPERTIES TIMEOUT 900 LABELS daemon COST 300)
    if(MOTIONCUE_LCM_JAVA)
      # The Python (motioncue.lcmtypes) and Java bindings; lcm-spy's decoder on a log, and the
      # lcm-spy command of docs/lcm.md started headlessly.
      add_test(NAME lcm_bindings_python_java_spy
               COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/lcm/lcm_bindings_test.py
                       ${PROJECT_BINARY_DIR}/generated/python ${PROJECT_BINARY_DIR}/generated/java/motioncue_lcmtypes.jar
                       ${MOTIONCUE_LCM_JAR} ${Java_JAVA_EXECUTABLE} ${Java_JAVAC_EXECUTABLE}
                       ${CMAKE_CURRENT_BINARY_DIR}/lcm_bindings)
      set_tests_properties(lcm_bindings_python_java_spy PROPERTIES TIMEOUT 300 LABELS lcm)
    endif()
    if(MOTIONCUE_BUILD_APPS)
      # The systemd unit: systemd-analyze security (offline) and the directives the issue asks for.
      find_program(SYSTEMD_ANALYZE systemd-analyze)
      find_package(Python3 REQUIRED COMPONENTS Interpreter)
      add_test(NAME systemd_unit_hardening_and_watchdog
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/test_systemd_unit.py
                       ${PROJECT_BINARY_DIR}/systemd/motioncued.service ${PROJECT_SOURCE_DIR}/config/motioncue.toml
                       "${SYSTEMD_ANALYZE}")
      set_tests_properties(systemd_unit_hardening_and_watchdog PROPERTIES TIMEOUT 120 LABELS daemon)
    endif()
  endif()

  # Allocation tests: their own binary, with malloc and operator new interposed. Not in a
  # sanitizer build, by design: ASan and TSan replace malloc themselves, and the counting
  # replacement runs during the sanitizer runtime's start-up, before it can serve it (the
  # process dies before main). They run in every normal build (Release: what ships).
  if(MOTIONCUE_SANITIZE)
    message(STATUS "motioncue: allocation tests not built (MOTIONCUE_SANITIZE=${MOTIONCUE_SANITIZE} replaces malloc)")
  else()
  add_executable(motioncue_alloc_tests test_no_allocation.cpp support/alloc_counter.cpp
    hydraulics/test_plant_no_allocation.cpp)
  target_link_libraries(motioncue_alloc_tests PRIVATE motioncue_test_support)
  if(MOTIONCUE_BUILD_DAEMON)
    target_sources(motioncue_alloc_tests PRIVATE daemon/test_daemon_no_allocation.cpp)
    target_link_libraries(motioncue_alloc_tests PRIVATE motioncue_daemon)
  endif()
  catch_discover_tests(motioncue_alloc_tests TEST_PREFIX "alloc: " ${_catch_spec})
  endif()

  if(MOTIONCUE_BUILD_APPS)
    add_executable(motioncue_cli_tests apps/test_cli.cpp apps/test_replay.cpp apps/test_replay_hardening.cpp)
    target_link_libraries(motioncue_cli_tests PRIVATE motioncue_test_support)
    target_compile_definitions(motioncue_cli_tests PRIVATE MOTIONCUE_CLI="$<TARGET_FILE:motioncue_cli>"
                               MOTIONCUE_WITH_DAEMON=$<BOOL:${MOTIONCUE_BUILD_DAEMON}>)
    add_dependencies(motioncue_cli_tests motioncue_cli motioncue_config_copy)
    motioncue_light_optimisation(motioncue_cli_tests)
    catch_discover_tests(motioncue_cli_tests ${_catch_spec})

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
    motioncue_light_optimisation(motioncue_evaluation_cli_tests)
    catch_discover_tests(motioncue_evaluation_cli_tests ${_catch_spec})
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
  set_tests_properties(benchmarks_smoke PROPERTIES LABELS benchmark COST 150)
  if(MOTIONCUE_BUILD_DAEMON)
    # The bridges' throughput and added latency over UDP on lo (scripts/bench.sh); a short
    # smoke run in CI (bridge_benchmark_smoke: 0.3 s per bridge at 2 kHz).
    add_executable(motioncue_bench_bridges benchmarks/bench_bridges.cpp)
    target_include_directories(motioncue_bench_bridges PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(motioncue_bench_bridges PRIVATE MOTIONCUE_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
    target_link_libraries(motioncue_bench_bridges PRIVATE motioncue_bridges motioncue_warnings)
    add_test(NAME bridge_benchmark_smoke COMMAND motioncue_bench_bridges 2000 0.3)
    set_tests_properties(bridge_benchmark_smoke PROPERTIES LABELS benchmark TIMEOUT 120)
  endif()
endif()

if(MOTIONCUE_BUILD_TESTS)
  # Installs this build into a fresh prefix; a consumer links each exported target, pkg-config
  # builds a second one, the README's vendor section is followed in a fresh folder.
  add_test(NAME install_and_find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DWITH_DAEMON=${MOTIONCUE_BUILD_DAEMON}
                   -DCXX=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
  set_tests_properties(install_and_find_package PROPERTIES LABELS install TIMEOUT 600 COST 500)
  # A second, shared-library build of the libraries alone (no apps, tests, benchmarks or Java),
  # installed and consumed the same way (SOVERSION checked).
  add_test(NAME install_shared_libraries
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_shared
                   -DWITH_DAEMON=${MOTIONCUE_BUILD_DAEMON} -Dproxsuite_DIR=${proxsuite_DIR}
                   -DDAQP_DIR=${MOTIONCUE_DAQP_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_shared_test.cmake)
  # COST: ctest -j starts the longest tests first (a fresh clone has no timing data), so they
  # overlap the many short ones instead of running alone at the end.
  set_tests_properties(install_shared_libraries PROPERTIES LABELS install TIMEOUT 1200 COST 1000)
endif()

if(MOTIONCUE_BUILD_TESTS AND MOTIONCUE_BUILD_APPS)
  add_test(NAME example_vendor_loop COMMAND motioncue_example_vendor_loop)
  set_tests_properties(example_vendor_loop PROPERTIES PASS_REGULAR_EXPRESSION "t = 3.000 s")
endif()

# ---- fuzzing and the sanitizer tree (issue 20; docs/testing.md) -------------------------
if(MOTIONCUE_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MOTIONCUE_BUILD_TESTS AND MOTIONCUE_SANITIZER_BUILD_DIR)
  # The unit tests built with ASan+UBSan (Clang, -O1) in the sanitizer tree: every Catch2 test
  # of that tree but those that are not unit tests (labels: the UDP and fault-injection runs,
  # the baseline, install, benchmarks; and the allocation tests, not built there).
  # With MOTIONCUE_SANITIZER_TREE_ALL (MOTIONCUE_SANITIZERS=all) the tree has every test binary
  # and its whole ctest runs; without (MOTIONCUE_SANITIZERS=1, CI) it has the core and
  # configuration binary and the harnesses, and that binary runs, its [slow] tests excluded.
  option(MOTIONCUE_SANITIZER_TREE_ALL "The sanitizer tree has every test binary (not only motioncue_tests)" OFF)
  if(MOTIONCUE_SANITIZER_TREE_ALL)
    add_test(NAME sanitizers_asan_ubsan_unit_tests
             COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${MOTIONCUE_SANITIZER_BUILD_DIR} --output-on-failure -j2
                     -LE "^(daemon|regression|install|benchmark|python)$")
  else()
    add_test(NAME sanitizers_asan_ubsan_unit_tests
             COMMAND ${MOTIONCUE_SANITIZER_BUILD_DIR}/bin/motioncue_tests "~[slow]" --reporter compact)
  endif()
  set_tests_properties(sanitizers_asan_ubsan_unit_tests PROPERTIES TIMEOUT 1500 LABELS sanitizers COST 300)
  # Every fuzz harness for a bounded time on its seeds (a crash, a sanitizer finding, a leak or
  # a non-ConfigError exception fails the test; the input is kept under
  # <sanitizer tree>/fuzz/artifacts). MOTIONCUE_FUZZ_SECONDS: the time of each.
  # 10 s: in CI the eleven harnesses were 220 CPU-s of the suite at 20 s each; the long runs
  # are scripts/fuzz.sh's (docs/testing.md).
  set(MOTIONCUE_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz harness runs in ctest")
  include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/harnesses.cmake)
  foreach(h ${MOTIONCUE_FUZZ_NAMES})
    add_test(NAME fuzz_${h} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh ${MOTIONCUE_SANITIZER_BUILD_DIR} ${h}
                                    ${MOTIONCUE_FUZZ_SECONDS})
    set_tests_properties(fuzz_${h} PROPERTIES TIMEOUT 600 LABELS fuzz COST 200)
  endforeach()
endif()

# The Python sweeps and tuner (python/motioncue, issue 19): pytest in the project venv made by
# scripts/setup.sh, on two 3 s drives (40 s to 160 s on these 2 loaded cores: three LocalClusters start).
# Only where this tree builds the package (elsewhere the venv would import another build's)
# and has one tool for it (a multi-config generator has one per configuration: the package
# then names none, docs/sweeps.md).
get_property(_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(MOTIONCUE_BUILD_TESTS AND MOTIONCUE_BUILD_APPS AND MOTIONCUE_BUILD_PYTHON AND NOT _multi_config)
  if(EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python)
    add_test(NAME python_sweep_and_tune
             COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sweep.py ${CMAKE_CURRENT_SOURCE_DIR}/python/test_tune.py)
    # COST: started among the first (it runs two Dask workers for about 40 s), not last, where
    # a fresh clone's ctest (no timing data) put it behind every short test.
    set_tests_properties(python_sweep_and_tune PROPERTIES LABELS python TIMEOUT 600 COST 150
                         ENVIRONMENT "MOTIONCUE_CLI=$<TARGET_FILE:motioncue_cli>;PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  else()
    message(STATUS "no ${PROJECT_SOURCE_DIR}/.venv (scripts/setup.sh makes it): the Python sweep tests are not registered")
  endif()
endif()
