# Tests of the Python module (python/): pytest with the module's interpreter, one CTest test per
# file, the package imported from the build tree (PYTHONPATH=<build>/python). They need numpy,
# pytest, networkx and scipy (Debian: python3-numpy python3-pytest python3-networkx python3-scipy);
# the torch test skips itself without torch. They never read ../shared/data.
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
file(GLOB kspin_python_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file IN LISTS kspin_python_tests)
  string(REGEX REPLACE "^test_(.*)\\.py$" "\\1" name "${test_file}")
  add_test(NAME "python: ${name}"
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("python: ${name}" PROPERTIES ENVIRONMENT "${kspin_python_environment}")
endforeach()

# `cmake --install` of the module alone into a scratch prefix, imported from there by a fresh
# interpreter outside the build tree.
add_test(NAME "python: cmake --install puts an importable package into <prefix>/${KSPIN_PYTHON_INSTALL_DIR}"
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-check
          -DPACKAGE_DIR=${KSPIN_PYTHON_INSTALL_DIR} -DPYTHON=${Python_EXECUTABLE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
