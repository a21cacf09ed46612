# The Python module kspin: one extension (kspin._kspin, a single translation unit: src/module.cpp)
# and the pure-Python package around it (kspin/). The build tree holds the importable package in
# <build>/python/kspin, so the tests run with PYTHONPATH=<build>/python; `cmake --install` puts it
# into <prefix>/${KSPIN_PYTHON_INSTALL_DIR}.

# Where `cmake --install` puts the package, relative to the prefix. The default is where the
# interpreter looks under a prefix: on Debian lib/python3.X/dist-packages (on Debian python3's
# sys.path for the prefixes /usr/local, the default, and /usr), elsewhere lib/python3.X/site-packages.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sys, sysconfig; print('lib/python%d.%d/%s' % (sys.version_info[0], sys.version_info[1], 'dist-packages' if 'deb_system' in sysconfig.get_scheme_names() else 'site-packages'))"
  OUTPUT_VARIABLE kspin_python_default_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(KSPIN_PYTHON_INSTALL_DIR "${kspin_python_default_dir}" CACHE STRING
    "Where cmake --install puts the Python package kspin, relative to the install prefix")

set(kspin_python_package_dir ${CMAKE_CURRENT_BINARY_DIR}/kspin)
# NO_EXTRAS: no link-time optimization (pybind11 adds -flto by default: for one translation unit it
# compiles the code twice, at no gain in speed for bindings that call into templates compiled here).
pybind11_add_module(kspin_python MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(kspin_python PRIVATE kspin::kspin kspin_warnings)
set_target_properties(kspin_python PROPERTIES OUTPUT_NAME _kspin LIBRARY_OUTPUT_DIRECTORY ${kspin_python_package_dir})

# The pure-Python files, copied next to the extension (a change re-runs the configure step).
file(GLOB kspin_python_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/kspin CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kspin/*.py)
foreach(source IN LISTS kspin_python_sources)
  configure_file(kspin/${source} ${kspin_python_package_dir}/${source} COPYONLY)
endforeach()

if(KSPIN_INSTALL)
  install(TARGETS kspin_python LIBRARY DESTINATION ${KSPIN_PYTHON_INSTALL_DIR}/kspin COMPONENT python)
  list(TRANSFORM kspin_python_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/kspin/)
  install(FILES ${kspin_python_sources} DESTINATION ${KSPIN_PYTHON_INSTALL_DIR}/kspin COMPONENT python)
endif()
