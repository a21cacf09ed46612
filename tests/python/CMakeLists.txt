# Tests of the Python module (python/): pytest with the module's interpreter, the package imported
# from the build tree (PYTHONPATH=<build>/python). They need numpy, pytest, networkx and scipy
# (Debian: python3-numpy python3-pytest python3-networkx python3-scipy); the torch test skips
# itself without torch. They never read ../shared/data.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest, networkx, scipy"
                RESULT_VARIABLE kspin_python_test_modules OUTPUT_QUIET ERROR_QUIET)
if(NOT kspin_python_test_modules EQUAL 0)
  message(STATUS "kspin: ${Python_EXECUTABLE} lacks numpy, pytest, networkx or scipy (Debian: python3-numpy "
                 "python3-pytest python3-networkx python3-scipy): the Python tests are left out")
  return()
endif()

set(kspin_python_environment "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "KSPIN_README=${PROJECT_SOURCE_DIR}/README.md")
if(TARGET kspin-maxcut)
  list(APPEND kspin_python_environment "KSPIN_MAXCUT_CLI=$<TARGET_FILE:kspin-maxcut>")
endif()
# One pytest run for every file: the interpreter's start and its imports (numpy, scipy, networkx)
# are most of the time of a file's tests (the suite: 6 s in one run, 11 s of CPU as one test a file).
add_test(NAME "python: the module's tests (pytest tests/python)"
         COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("python: the module's tests (pytest tests/python)" PROPERTIES ENVIRONMENT "${kspin_python_environment}")

# `cmake --install` of the module alone into a scratch prefix, imported from there by a fresh
# interpreter outside the build tree.
add_test(NAME "python: cmake --install puts an importable package into <prefix>/${KSPIN_PYTHON_INSTALL_DIR}"
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-check
          -DPACKAGE_DIR=${KSPIN_PYTHON_INSTALL_DIR} -DPYTHON=${Python_EXECUTABLE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
