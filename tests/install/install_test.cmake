# Installs the build tree into a fresh prefix and uses it as a vendor would:
#  1. tests/install/consumer: find_package(motioncue), one program per exported target
#     (core, config, tools, the umbrella, lcmtypes, daemon), each run;
#  2. pkg-config: the same umbrella program and the daemon's, built with the compiler and
#     nothing but `pkg-config --cflags --libs` (PKG_CONFIG_PATH = the prefix);
#  3. the README: its vendor section's CMakeLists.txt and sim.cpp, copied into a fresh
#     folder, built against the prefix and run on the installed configuration;
#  4. the installed tools: --version, the installed config found from any folder, a replay;
#  5. the installed extras: systemd unit (with this prefix's paths), sysusers.d, the LCM
#     types for Python and Java.
# Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR, WITH_DAEMON, CXX.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
include("${CMAKE_CURRENT_LIST_DIR}/install_common.cmake")

run("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

# 1. find_package, a program per target.
if(WITH_DAEMON)
  set(daemon_flag ON)
else()
  set(daemon_flag OFF)
endif()
# The consumers are built without optimisation (-O0, no debug information): they check what
# is installed and how it links, not speed (GCC at -O3 spends most of its time optimising the
# Eigen code they include; not measured on its own).
run("consumer configure" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/consumer" -B "${WORK_DIR}/build"
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DWITH_DAEMON=${daemon_flag})
run("consumer build" ${CMAKE_COMMAND} --build "${WORK_DIR}/build" --parallel 2)
set(cfg "${prefix}/share/motioncue/config")
run("consumer (motioncue::motioncue)" "${WORK_DIR}/build/consumer" "${cfg}/platforms/default.toml")
run("consumer_core (motioncue::core)" "${WORK_DIR}/build/consumer_core")
run("consumer_config (motioncue::config)" "${WORK_DIR}/build/consumer_config" "${cfg}")
run("consumer_tools (motioncue::tools)" "${WORK_DIR}/build/consumer_tools")
if(WITH_DAEMON)
  run("consumer_lcmtypes (motioncue::lcmtypes)" "${WORK_DIR}/build/consumer_lcmtypes")
  run("consumer_daemon (motioncue::daemon)" "${WORK_DIR}/build/consumer_daemon" "${cfg}/motioncue.toml")
endif()

# 2. pkg-config only (the LCM types at -O2, as consumer_lcmtypes: the flag matters only when optimised).
set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
pkg_config_args(motioncue pc_args "-lmotioncue_core")
run("pkg-config build (motioncue)" ${CXX} -O0 "${SOURCE_DIR}/tests/install/consumer/main.cpp" -o "${WORK_DIR}/pc_consumer" ${pc_args})
run("pkg-config consumer" "${WORK_DIR}/pc_consumer" "${cfg}/platforms/default.toml")
if(WITH_DAEMON)
  pkg_config_args(motioncue-daemon pcd_args "-fno-strict-aliasing")
  run("pkg-config build (motioncue-daemon)" ${CXX} -O0 "${SOURCE_DIR}/tests/install/consumer/daemon.cpp" -o "${WORK_DIR}/pc_daemon" ${pcd_args})
  run("pkg-config daemon consumer" "${WORK_DIR}/pc_daemon" "${cfg}/motioncue.toml")
  run("pkg-config build (lcm types)" ${CXX} -O2 "${SOURCE_DIR}/tests/install/consumer/lcmtypes.cpp" -o "${WORK_DIR}/pc_lcmtypes" ${pcd_args})
  run("pkg-config lcm types consumer" "${WORK_DIR}/pc_lcmtypes")
endif()

# 3. The README's vendor section, in a fresh folder.
file(READ "${SOURCE_DIR}/README.md" readme)
function(readme_block marker lang out_file)
  string(FIND "${readme}" "<!-- tests/install: ${marker} -->" at)
  if(at LESS 0)
    message(FATAL_ERROR "README.md has no '<!-- tests/install: ${marker} -->' block")
  endif()
  string(SUBSTRING "${readme}" ${at} -1 rest)
  string(FIND "${rest}" "```${lang}\n" open)
  math(EXPR open "${open} + 4 + ${lang_len}")
  string(SUBSTRING "${rest}" ${open} -1 rest)
  string(FIND "${rest}" "```" close)
  string(SUBSTRING "${rest}" 0 ${close} block)
  file(WRITE "${out_file}" "${block}")
endfunction()
set(vendor "${WORK_DIR}/vendor")
file(MAKE_DIRECTORY "${vendor}")
string(LENGTH "cmake" lang_len)
readme_block("CMakeLists.txt" "cmake" "${vendor}/CMakeLists.txt")
string(LENGTH "cpp" lang_len)
readme_block("sim.cpp" "cpp" "${vendor}/sim.cpp")
if(WITH_DAEMON)
  run("README vendor configure" ${CMAKE_COMMAND} -S "${vendor}" -B "${vendor}/build" -DCMAKE_PREFIX_PATH=${prefix})
  run("README vendor build" ${CMAKE_COMMAND} --build "${vendor}/build" --parallel 2)
  run("README vendor program" "${vendor}/build/sim" "${cfg}/motioncue.toml")
  if(NOT run_out MATCHES "motioncue [0-9]+\\.[0-9]+\\.[0-9]+: leg 1 at")
    message(FATAL_ERROR "README vendor program printed: ${run_out}")
  endif()
endif()

# 4. The installed tools.
if(EXISTS "${prefix}/bin/motioncue")
  run("motioncue --version" "${prefix}/bin/motioncue" --version)
  if(NOT run_out MATCHES "^motioncue [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [^)]+\\)")
    message(FATAL_ERROR "motioncue --version printed: ${run_out}")
  endif()
  if(EXISTS "${prefix}/bin/motioncued")
    run("motioncued --version" "${prefix}/bin/motioncued" --version)
    if(NOT run_out MATCHES "^motioncued [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [^)]+\\)")
      message(FATAL_ERROR "motioncued --version printed: ${run_out}")
    endif()
  endif()
  # The installed tool finds the installed configuration from any folder...
  run("motioncue platform workspace" "${prefix}/bin/motioncue" platform workspace)
  if(NOT run_out MATCHES "share/motioncue/config/platforms/default.toml")
    message(FATAL_ERROR "installed motioncue did not use the installed config:\n${run_out}")
  endif()
  # ... and so does a replay, whose engine file names the other files relative to itself.
  run("motioncue replay" "${prefix}/bin/motioncue" replay --quiet --no-figures
      --scenario "${cfg}/scenarios/thesis_case1.toml" --out "${WORK_DIR}/replay")
  file(READ "${WORK_DIR}/replay/summary.json" summary)
  if(NOT summary MATCHES "share/motioncue/config/motioncue.toml")
    message(FATAL_ERROR "installed motioncue replay did not use the installed engine config:\n${summary}")
  endif()
  if(NOT summary MATCHES "\"motioncue_version\": \"[0-9]+\\.[0-9]+\\.[0-9]+\"" OR NOT summary MATCHES "\"git_revision\": \"[^\"]+\"")
    message(FATAL_ERROR "summary.json has no motioncue_version / git_revision:\n${summary}")
  endif()
endif()

# 5. The extras.
if(WITH_DAEMON AND EXISTS "${prefix}/bin/motioncued")
  set(unit "${prefix}/lib/systemd/system/motioncued.service")
  if(NOT EXISTS "${unit}" OR NOT EXISTS "${prefix}/lib/sysusers.d/motioncue.conf")
    message(FATAL_ERROR "the systemd unit or the sysusers.d file is not installed")
  endif()
  file(READ "${unit}" unit_text)
  if(NOT unit_text MATCHES "ExecStart=${prefix}/bin/motioncued --config ${prefix}/share/motioncue/config/motioncue.toml")
    message(FATAL_ERROR "the installed unit does not name this prefix's motioncued and config:\n${unit_text}")
  endif()
  foreach(f include/motioncue/version.hpp include/motioncue_lcmtypes/motioncue/vehicle_state_t.hpp
            share/motioncue/lcm/vehicle_state_t.lcm)
    if(NOT EXISTS "${prefix}/${f}")
      message(FATAL_ERROR "not installed: ${f}")
    endif()
  endforeach()
  file(GLOB py "${prefix}/lib/python*/site-packages/motioncue/lcmtypes/vehicle_state_t.py")
  if(NOT py)
    message(FATAL_ERROR "the Python LCM types (motioncue/lcmtypes) are not installed under ${prefix}/lib/python*/site-packages")
  endif()
  # Importable as motioncue.lcmtypes from the installed folder alone (an implicit namespace
  # package motioncue until the engine's Python package is installed beside it).
  get_filename_component(site "${py}" DIRECTORY)
  get_filename_component(site "${site}/../.." ABSOLUTE)
  find_program(PYTHON3 python3 REQUIRED)
  run("installed motioncue.lcmtypes" ${CMAKE_COMMAND} -E env "PYTHONPATH=${site}" ${PYTHON3} -c
      "import motioncue.lcmtypes as t; m = t.vehicle_state_t(); m.accel_mps2 = [1.5, 0, 0]; assert t.vehicle_state_t.decode(m.encode()).accel_mps2[0] == 1.5; print('decoded', t.__name__)")
  if(EXISTS "${BUILD_DIR}/generated/java/motioncue_lcmtypes.jar" AND NOT EXISTS "${prefix}/share/java/motioncue_lcmtypes.jar")
    message(FATAL_ERROR "motioncue_lcmtypes.jar is not installed")
  endif()
endif()
message(STATUS "install test: everything passed")
