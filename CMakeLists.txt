cmake_minimum_required(VERSION 3.20)
project(kspin VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 engine for the K-spin Hamiltonian")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Options default to ON only when kspin is the top-level project, so that a
# parent project using add_subdirectory() builds nothing but the library target.
option(KSPIN_BUILD_TESTS "Build the kspin unit tests" ${PROJECT_IS_TOP_LEVEL})
option(KSPIN_BUILD_EXAMPLES "Build the kspin example programs" ${PROJECT_IS_TOP_LEVEL})
option(KSPIN_BUILD_BENCHMARKS "Build the kspin benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(KSPIN_INSTALL "Generate kspin's install and export rules" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # the Max-Cut solver's --threads

# NLopt is needed only by the SLSQP baseline of kspin::mimo (kspin/mimo/slsqp.hpp).
find_package(NLopt QUIET)
option(KSPIN_WITH_NLOPT "Build the SLSQP beamforming baseline (kspin::slsqp) against NLopt" ${NLopt_FOUND})
if(KSPIN_WITH_NLOPT)
  find_package(NLopt REQUIRED)
else()
  message(STATUS "kspin: building without NLopt (Debian: libnlopt-dev): the SLSQP baseline "
                 "(kspin::slsqp, kspin/mimo/slsqp.hpp, kspin-mimo --methods slsqp) is left out")
endif()

# Only the project's own programs, tests and benchmarks need what follows; a parent project's
# add_subdirectory(kspin) looks for none of it.
if(KSPIN_BUILD_EXAMPLES OR KSPIN_BUILD_TESTS OR KSPIN_BUILD_BENCHMARKS)
  # MuJoCo (Debian: libmujoco-dev, 2.2.2) is needed only by the MuJoCo adapter example
  # (examples/mujoco/: kspin-mujoco, its tests and benchmark); kspin's headers never include it.
  # Found with find_path/find_library rather than Debian's mujocoConfig.cmake, which needs OpenGL
  # headers and libqhull-dev only to configure.
  find_path(KSPIN_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(KSPIN_MUJOCO_LIBRARY NAMES mujoco)
  if(KSPIN_MUJOCO_INCLUDE_DIR AND KSPIN_MUJOCO_LIBRARY)
    set(kspin_mujoco_found ON)
  else()
    set(kspin_mujoco_found OFF)
  endif()
  option(KSPIN_WITH_MUJOCO "Build the MuJoCo adapter example (kspin-mujoco) against MuJoCo 2.2" ${kspin_mujoco_found})
  if(KSPIN_WITH_MUJOCO AND NOT kspin_mujoco_found)
    message(FATAL_ERROR "kspin: KSPIN_WITH_MUJOCO is ON but MuJoCo was not found (Debian: apt-get install libmujoco-dev)")
  elseif(NOT KSPIN_WITH_MUJOCO AND (KSPIN_BUILD_EXAMPLES OR KSPIN_BUILD_TESTS))
    message(STATUS "kspin: MuJoCo not found (Debian: libmujoco-dev): the MuJoCo adapter example "
                   "(examples/mujoco/, kspin-mujoco) and its tests are left out")
  endif()

  # MPI (Debian: libopenmpi-dev) lets kspin-rl and kspin-mujoco split a seed sweep over ranks and
  # kspin-maxcut a search portfolio (mpirun -n R); without it they use threads only.
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the removed C++ bindings
  find_package(MPI QUIET COMPONENTS CXX)
  option(KSPIN_WITH_MPI "Build kspin-rl, kspin-mujoco and kspin-maxcut with MPI (seed sweeps, search portfolios)" ${MPI_CXX_FOUND})
  if(KSPIN_WITH_MPI)
    find_package(MPI REQUIRED COMPONENTS CXX)
  elseif(KSPIN_BUILD_EXAMPLES)
    message(STATUS "kspin: building without MPI (Debian: libopenmpi-dev): seed sweeps and searches run in threads only")
  endif()
endif()

# The Python module `kspin` (python/: pybind11 bindings of the one-call entry points and a small
# pure-Python package around them). ON when pybind11 and a Python interpreter with its development
# files are found. The interpreter is Debian's /usr/bin/python3 unless -DPython_EXECUTABLE=...
# names another (the first python3 on PATH may be a pyenv or conda shim without numpy); the tests
# run with it.
if(PROJECT_IS_TOP_LEVEL)
  if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED Python_ROOT_DIR AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the kspin module and its tests")
  endif()
  find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
  set(kspin_python_found OFF)  # pybind11 is looked for only with Python, so its finding implies both
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    set(kspin_python_found ${pybind11_FOUND})
  endif()
  option(KSPIN_BUILD_PYTHON "Build the Python module kspin (pybind11)" ${kspin_python_found})
  if(KSPIN_BUILD_PYTHON AND NOT kspin_python_found)
    message(FATAL_ERROR "kspin: KSPIN_BUILD_PYTHON is ON but pybind11 or Python's development files were not found "
                        "(Debian: apt-get install pybind11-dev python3-dev)")
  elseif(NOT KSPIN_BUILD_PYTHON)
    message(STATUS "kspin: the Python module is not built (KSPIN_BUILD_PYTHON is OFF; it needs Debian's pybind11-dev and python3-dev)")
  endif()
else()
  set(KSPIN_BUILD_PYTHON OFF)
endif()

# ---------------------------------------------------------------- library
add_library(kspin INTERFACE)
add_library(kspin::kspin ALIAS kspin)
target_compile_features(kspin INTERFACE cxx_std_20)
target_include_directories(kspin INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kspin INTERFACE Eigen3::Eigen Threads::Threads)

# kspin::slsqp: kspin plus NLopt, for code that includes kspin/mimo/slsqp.hpp. It defines
# KSPIN_WITH_NLOPT=1 so that a program can offer the baseline only when it is there.
if(KSPIN_WITH_NLOPT)
  add_library(kspin_slsqp INTERFACE)
  add_library(kspin::slsqp ALIAS kspin_slsqp)
  set_target_properties(kspin_slsqp PROPERTIES EXPORT_NAME slsqp)
  target_link_libraries(kspin_slsqp INTERFACE kspin NLopt::nlopt)
  target_compile_definitions(kspin_slsqp INTERFACE KSPIN_WITH_NLOPT=1)
endif()

# Warnings for the project's own targets only (never in the INTERFACE flags).
add_library(kspin_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kspin_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
endif()

# ---------------------------------------------------------------- install + export
if(KSPIN_INSTALL)
install(TARGETS kspin EXPORT kspinTargets)
if(KSPIN_WITH_NLOPT)
  install(TARGETS kspin_slsqp EXPORT kspinTargets)
endif()
install(DIRECTORY include/kspin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(KSPIN_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/kspin)
install(EXPORT kspinTargets NAMESPACE kspin:: DESTINATION ${KSPIN_CMAKE_DIR})
configure_package_config_file(cmake/kspinConfig.cmake.in
  ${PROJECT_BINARY_DIR}/kspinConfig.cmake INSTALL_DESTINATION ${KSPIN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kspinConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/kspinConfig.cmake ${PROJECT_BINARY_DIR}/kspinConfigVersion.cmake
  DESTINATION ${KSPIN_CMAKE_DIR})
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

# ---------------------------------------------------------------- project targets
if(KSPIN_WITH_MUJOCO AND (KSPIN_BUILD_EXAMPLES OR KSPIN_BUILD_TESTS OR KSPIN_BUILD_BENCHMARKS))
  include(examples/mujoco/adapter.cmake)  # the kspin_mujoco_adapter target (not installed)
endif()
if(KSPIN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KSPIN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(KSPIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KSPIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
