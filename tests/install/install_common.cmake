# Helpers of the install tests (install_test.cmake, install_shared_test.cmake).

# run(WHAT COMMAND...): runs it in WORK_DIR, fails the test with its output if it fails;
# its stdout and stderr in run_out.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY "${WORK_DIR}")
  if(rc)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok ${out}")
  set(run_out "${out}${err}" PARENT_SCOPE)
endfunction()

# pkg_config_args(MODULE OUT MUST_MATCH): `pkg-config --cflags --libs MODULE` (with the
# PKG_CONFIG_PATH of the environment) as a list of arguments; fails unless it matches.
function(pkg_config_args module out must_match)
  find_program(PKG_CONFIG pkg-config REQUIRED)
  execute_process(COMMAND ${PKG_CONFIG} --cflags --libs ${module} OUTPUT_VARIABLE pc OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(rc OR NOT pc MATCHES "${must_match}")
    message(FATAL_ERROR "pkg-config --cflags --libs ${module}: ${rc} '${pc}' ${err}")
  endif()
  message(STATUS "pkg-config --cflags --libs ${module}: ${pc}")
  separate_arguments(args UNIX_COMMAND "${pc}")
  set(${out} ${args} PARENT_SCOPE)
endfunction()
