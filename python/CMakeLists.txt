# The Python module `enmpc` (docs/EMBEDDED.md, README): built when pybind11 and Python 3 with
# its development files are found. Debian's /usr/bin/python3 is preferred over a python3 on
# PATH (its NumPy and pytest come from apt). The main tool never needs it.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pybind11; print(pybind11.get_cmake_dir())"
                  OUTPUT_VARIABLE pybind11_hint OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  find_package(pybind11 CONFIG HINTS ${pybind11_hint})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "enmpc Python module: off (needs pybind11-dev and python3-dev)")
  return()
endif()
message(STATUS "enmpc Python module: on, for ${Python3_EXECUTABLE}")
# The module is a shared object: the simulation library it links is compiled position-independent.
set_target_properties(enmpc_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
pybind11_add_module(enmpc_python enmpc_python.cpp fcs_mpc_python.cpp)
set_target_properties(enmpc_python PROPERTIES OUTPUT_NAME enmpc
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(enmpc_python PRIVATE enmpc::sim enmpc::c enmpc_toml fmt::fmt)
target_compile_options(enmpc_python PRIVATE -Wno-shadow -Wno-conversion)
# enmpc.__version__: the project's version, the one `enmpc --version` prints (src/sim).
target_compile_definitions(enmpc_python PRIVATE ENMPC_VERSION="${enmpc_VERSION}")
configure_file(enmpc.pyi ${CMAKE_CURRENT_BINARY_DIR}/enmpc.pyi COPYONLY)
set(ENMPC_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)

if(ENMPC_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest)
    message(STATUS "enmpc Python tests: off (needs python3-pytest and python3-numpy)")
  else()
    add_test(NAME python_module
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_module PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};ENMPC_EXECUTABLE=$<TARGET_FILE:enmpc>;ENMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endif()
