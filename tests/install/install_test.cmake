# Installs the build tree into a fresh prefix, builds the consumer against it with
# find_package(motioncue), and runs it on the installed default platform.
# Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/consumer" -B "${WORK_DIR}/build"
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "consumer configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "consumer build failed:\n${out}\n${err}")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" "${prefix}/share/motioncue/config/platforms/default.toml"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(rc)
  message(FATAL_ERROR "consumer failed: ${rc}")
endif()
# The installed tool finds the installed configuration from any folder.
if(EXISTS "${prefix}/bin/motioncue")
  execute_process(COMMAND "${prefix}/bin/motioncue" platform workspace WORKING_DIRECTORY "${WORK_DIR}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc OR NOT out MATCHES "share/motioncue/config/platforms/default.toml")
    message(FATAL_ERROR "installed motioncue did not use the installed config: ${rc}\n${out}\n${err}")
  endif()
endif()
# ... and so does a replay, whose engine file names the other files relative to itself
# (the scenario too is read from the installed config).
if(EXISTS "${prefix}/bin/motioncue")
  execute_process(COMMAND "${prefix}/bin/motioncue" replay --quiet --no-figures
                          --scenario "${prefix}/share/motioncue/config/scenarios/thesis_case1.toml" --out "${WORK_DIR}/replay"
                  WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc OR NOT EXISTS "${WORK_DIR}/replay/summary.json")
    message(FATAL_ERROR "installed motioncue replay failed: ${rc}\n${out}\n${err}")
  endif()
  file(READ "${WORK_DIR}/replay/summary.json" summary)
  if(NOT summary MATCHES "share/motioncue/config/motioncue.toml")
    message(FATAL_ERROR "installed motioncue replay did not use the installed engine config:\n${summary}")
  endif()
endif()
