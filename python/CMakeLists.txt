# The `semireg` Python module (pybind11, docs/python.md): built into <build>/python, where the
# tests import it; `cmake --install` puts it into the interpreter's site directory.
# The Debian interpreter: the one python3-pybind11 and python3-numpy are packaged for (a pyenv
# shim earlier in PATH would build the module for another Python).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "SEMIREG_PYTHON: python3-dev or python3-pybind11 is missing (scripts/setup.sh "
                  "installs them): the semireg Python module is not built")
  return()
endif()

pybind11_add_module(semireg_python semireg_module.cpp)
set_target_properties(semireg_python PROPERTIES
  OUTPUT_NAME semireg
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
target_link_libraries(semireg_python PRIVATE semireg::multires semireg::domain TBB::tbb)
semireg_warnings(semireg_python)

# The interpreter's own directory for locally installed modules (Debian:
# /usr/local/lib/python3.11/dist-packages, on sys.path; /usr/lib/python3 belongs to dpkg).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE semireg_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SEMIREG_PYTHON_INSTALL_DIR "${semireg_platlib}" CACHE PATH
    "Where cmake --install puts the semireg Python module")
install(TARGETS semireg_python LIBRARY DESTINATION ${SEMIREG_PYTHON_INSTALL_DIR})

if(SEMIREG_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE semireg_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(semireg_pytest_missing)
    message(WARNING "SEMIREG_PYTHON: python3-pytest or python3-numpy is missing: no Python tests")
  else()
    # The module from the build tree, the tool it is checked against, the catalog meshes.
    add_test(NAME python_bindings
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    # RUN_SERIAL: the GIL test times two threads against one and needs both cores to itself (under
    # ctest -j2 another test on the second core made it fail: 0.30 s against 1.5 x 0.16 s).
    set_tests_properties(python_bindings PROPERTIES LABELS "python" TIMEOUT 600 RUN_SERIAL TRUE
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python:$ENV{PYTHONPATH};SEMIREG_TOOL=$<TARGET_FILE:semireg>;SEMIREG_MESH_DIR=${PROJECT_SOURCE_DIR}/data/meshes")
  endif()
endif()
