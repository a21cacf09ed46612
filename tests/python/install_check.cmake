# Installs the python component of BUILD_DIR into PREFIX and imports kspin from
# PREFIX/PACKAGE_DIR with PYTHON, in PREFIX (not the build tree), checking where it came from.
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}" --component python
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cmake --install failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${PREFIX}/${PACKAGE_DIR}" ${PYTHON} -c
                        "import kspin, kspin.tnco as t; print(kspin.__file__); print(t.einsum_path('ij,jk->ik', (2, 3), (3, 4)))"
                WORKING_DIRECTORY "${PREFIX}" RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT out MATCHES "^${PREFIX}/${PACKAGE_DIR}/kspin/__init__.py\n\\['einsum_path', \\(0, 1\\)\\]")
  message(FATAL_ERROR "the installed package does not import from ${PREFIX}/${PACKAGE_DIR}:\n${out}\n${err}")
endif()
message("${out}")
