# libFuzzer harnesses (issue 20; docs/testing.md): each TOML loader, the recorded-drive CSV
# reader, the LCM-log reader and the daemon's receive path. Built only with Clang and
# -DMOTIONCUE_FUZZ=ON (scripts/setup.sh's sanitizer tree, build/sanitize, which also has
# ASan+UBSan), where everything is compiled with -fsanitize=fuzzer-no-link.
#
# Each harness's seeds: its corpus/ folder here (crafted cases, committed) and the shipped
# config/ files it reads. Runs write new inputs into a scratch folder, never into the tree.
# The harnesses' own files are instrumented for coverage too (tests/ turned it off for the
# unit-test programs).
add_compile_options(-fsanitize=fuzzer-no-link)

function(motioncue_fuzz name)
  cmake_parse_arguments(F "" "LOADER" "SOURCES;LIBS;SEEDS" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} motioncue_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(fuzz_${name} PRIVATE MOTIONCUE_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  if(F_LOADER)
    target_compile_definitions(fuzz_${name} PRIVATE MOTIONCUE_FUZZ_LOADER=${F_LOADER})
  endif()
  # The seed folders, one a line, for tests/fuzz/run.sh.
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  foreach(s ${F_SEEDS})
    list(APPEND seeds ${PROJECT_SOURCE_DIR}/${s})
  endforeach()
  list(JOIN seeds "\n" lines)
  file(WRITE ${PROJECT_BINARY_DIR}/fuzz/${name}.seeds "${lines}\n")
endfunction()

set(_toml fuzz_toml_loader.cpp)
motioncue_fuzz(platform_config  SOURCES ${_toml} LOADER 1 LIBS motioncue::config SEEDS config/platforms)
motioncue_fuzz(hydraulic_config SOURCES ${_toml} LOADER 2 LIBS motioncue::config SEEDS config/platforms)
motioncue_fuzz(cueing_config    SOURCES ${_toml} LOADER 3 LIBS motioncue::config SEEDS config/cueing)
motioncue_fuzz(vehicle_config   SOURCES ${_toml} LOADER 4 LIBS motioncue::config SEEDS config/vehicles)
motioncue_fuzz(servo_config     SOURCES ${_toml} LOADER 5 LIBS motioncue::config SEEDS config/servo)
motioncue_fuzz(scenario         SOURCES ${_toml} LOADER 6 LIBS motioncue::config SEEDS config/scenarios)
motioncue_fuzz(engine_config    SOURCES ${_toml} LOADER 7 LIBS motioncue::config SEEDS config)
motioncue_fuzz(csv              SOURCES fuzz_csv.cpp LIBS motioncue::config SEEDS config/drives)
if(MOTIONCUE_BUILD_DAEMON)
  motioncue_fuzz(daemon_config  SOURCES ${_toml} LOADER 8 LIBS motioncue_daemon SEEDS config)
  motioncue_fuzz(lcm_log        SOURCES fuzz_lcm_log.cpp LIBS motioncue_daemon)
  motioncue_fuzz(daemon_decode  SOURCES fuzz_daemon_decode.cpp LIBS motioncue_daemon)
  target_include_directories(fuzz_daemon_decode PRIVATE ${PROJECT_SOURCE_DIR}/src/daemon)
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(fuzz_make_seeds PRIVATE motioncue_daemon)
endif()

# Every harness (and the seed writer), for `cmake --build <tree> --target motioncue_fuzz_all`.
include(${CMAKE_CURRENT_SOURCE_DIR}/harnesses.cmake)
add_custom_target(motioncue_fuzz_all)
foreach(h ${MOTIONCUE_FUZZ_NAMES})
  if(TARGET fuzz_${h})
    add_dependencies(motioncue_fuzz_all fuzz_${h})
  endif()
endforeach()
if(TARGET fuzz_make_seeds)
  add_dependencies(motioncue_fuzz_all fuzz_make_seeds)
endif()
