# The Python package `motioncue` (docs/python.md), assembled in BUILD/python/motioncue:
# the pure-Python modules of python/motioncue/, the native module _core (pybind11 2.13
# from PyPI, in the venv) and the LCM types as motioncue.lcmtypes. scripts/setup.sh puts BUILD/python
# on the project venv's path (a .pth file); nothing is installed into the venv's bin/.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.13 REQUIRED CONFIG)  # PyPI, in the venv (scripts/setup.sh): NumPy 2 support

set(_pkg ${PROJECT_BINARY_DIR}/python/motioncue)
# NO_EXTRAS: no link-time optimisation of the whole engine into the module (a serial LTO link,
# for a module whose hot loop is one C++ call into the already optimised libraries).
pybind11_add_module(motioncue_python MODULE NO_EXTRAS src/core_module.cpp)
set_target_properties(motioncue_python PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
set_target_properties(motioncue_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${_pkg})
target_link_libraries(motioncue_python PRIVATE motioncue::motioncue motioncue_warnings)
# The engine's static libraries are linked into the module with their symbols made local:
# otherwise every call between the engine's own functions (default visibility, so
# interposable in a shared object) goes through the PLT, about 2 % of a plant-off tick that
# the CLI, an executable, does not pay (docs/python.md "What a whole-drive call costs").
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT BUILD_SHARED_LIBS)
  target_link_options(motioncue_python PRIVATE "LINKER:--exclude-libs,ALL")
endif()
target_compile_definitions(motioncue_python PRIVATE
  MOTIONCUE_PY_BUILD_CONFIG_DIR="${PROJECT_BINARY_DIR}/share/motioncue/config"
  MOTIONCUE_PY_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(motioncue_python motioncue_config_copy)

# The pure-Python modules (re-globbed at build time: a new module needs no re-configure).
file(GLOB _py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motioncue/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/motioncue/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/motioncue/py.typed)
set(_py_outputs "")
foreach(f ${_py_sources})
  get_filename_component(_name ${f} NAME)
  add_custom_command(OUTPUT ${_pkg}/${_name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${_pkg}/${_name}
                     DEPENDS ${f} COMMENT "python/motioncue/${_name}")
  list(APPEND _py_outputs ${_pkg}/${_name})
endforeach()

# motioncue.lcmtypes: lcm-gen's Python bindings of src/lcm/types, which src/CMakeLists.txt
# generates as the subpackage motioncue/lcmtypes (the one generation, also installed).
if(MOTIONCUE_BUILD_DAEMON)
  set(_lcm_py "")
  foreach(f ${MOTIONCUE_LCM_TYPES} __init__)
    add_custom_command(OUTPUT ${_pkg}/lcmtypes/${f}.py
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${MOTIONCUE_LCM_PY_DIR}/motioncue/lcmtypes/${f}.py
                               ${_pkg}/lcmtypes/${f}.py
                       DEPENDS ${MOTIONCUE_LCM_PY_DIR}/motioncue/lcmtypes/${f}.py motioncue_lcmtypes_gen)
    list(APPEND _lcm_py ${_pkg}/lcmtypes/${f}.py)
  endforeach()
  list(APPEND _py_outputs ${_lcm_py})
endif()
add_custom_target(motioncue_python_files ALL DEPENDS ${_py_outputs})
add_dependencies(motioncue_python motioncue_python_files)
if(MOTIONCUE_BUILD_DAEMON)
  add_dependencies(motioncue_python_files motioncue_lcmtypes_gen)
endif()

# pytest, through ctest (the README's test command): the project venv's Python (it sees
# Debian's numpy, h5py and pytest), with this build's package first on the path.
if(MOTIONCUE_BUILD_TESTS AND MOTIONCUE_BUILD_APPS)
  set(_venv_python ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  if(NOT EXISTS ${_venv_python})
    set(_venv_python ${Python_EXECUTABLE})
  endif()
  add_test(NAME python_package
           COMMAND ${_venv_python} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python/package)
  set_tests_properties(python_package PROPERTIES LABELS python TIMEOUT 600 COST 150
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOTIONCUE_CLI=$<TARGET_FILE:motioncue_cli>;MOTIONCUE_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
