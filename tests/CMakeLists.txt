# kspin's tests. Each family has its folder, mirroring include/kspin/<family>/, with its own
# CMakeLists.txt: adding a family means adding a folder and one add_subdirectory line below.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Learning-heavy tests are tagged [learning]: they train agents or solve to a threshold and are
# run once, in the optimized build; a sanitized build passes -DKSPIN_TEST_SPEC="~[learning]".
set(KSPIN_TEST_SPEC "" CACHE STRING "Catch2 test spec applied to every unit-test executable")
option(KSPIN_PACKAGE_TESTS "Test find_package(kspin) and add_subdirectory(kspin) (configures and builds consumers)" ON)
# One unity translation unit per test executable: a family's test files instantiate the same
# templates (trainers, searches, Eigen's kernels), and one unit instantiates and optimizes them
# once. Against two or three units per executable this saved 181 of 610 CPU-seconds at -O2.
option(KSPIN_UNITY_TESTS "Compile each test executable as one unity translation unit" ON)
# Two kinds of test that a second, instrumented build of the same sources (CI's sanitized one)
# may leave out: the allocation tests replace the global operator new to show that hot loops do
# not allocate, a property of the code that the optimized build shows; the compile-fail tests run
# the compiler on a file and do not depend on how the tests were built.
option(KSPIN_ALLOCATION_TESTS "Build the no-heap-allocation tests (their own executables)" ON)
option(KSPIN_COMPILE_FAIL_TESTS "Run the compile-fail tests (misuse rejected with the library's message)" ON)

# Catch2's main(), compiled once for every test executable. It is Catch2's runner, not kspin's
# code: unoptimized and uninstrumented it compiles in half the time (18 s; 35 s at -O2, 34 s at
# -O0 with the sanitizers), and the tests themselves keep the build's flags.
add_library(kspin_catch_main OBJECT main.cpp)
target_link_libraries(kspin_catch_main PUBLIC Catch2::Catch2)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kspin_catch_main PRIVATE -O0 -fno-sanitize=all)
endif()

# kspin_test_executable(<target> PREFIX <ctest prefix> SOURCES <files...> [LINK <libraries...>])
function(kspin_test_executable target)
  cmake_parse_arguments(ARG "" "PREFIX" "SOURCES;LINK" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE kspin_catch_main kspin::kspin kspin_warnings Catch2::Catch2 ${ARG_LINK})
  if(KSPIN_UNITY_TESTS)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  if(KSPIN_TEST_SPEC)
    catch_discover_tests(${target} TEST_PREFIX "${ARG_PREFIX}: " TEST_SPEC "${KSPIN_TEST_SPEC}")
  else()
    catch_discover_tests(${target} TEST_PREFIX "${ARG_PREFIX}: ")
  endif()
endfunction()

# Compile-fail tests: misuse must be rejected with the library's own message.
get_target_property(KSPIN_EIGEN3_INCLUDE_DIR Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
function(kspin_compile_fail_test name source message)
  if(NOT KSPIN_COMPILE_FAIL_TESTS)
    return()
  endif()
  add_test(NAME "compile-fail: ${name}"
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
            -I${PROJECT_SOURCE_DIR}/include -I${KSPIN_EIGEN3_INCLUDE_DIR}
            ${PROJECT_SOURCE_DIR}/tests/compile_fail/${source})
  set_tests_properties("compile-fail: ${name}" PROPERTIES PASS_REGULAR_EXPRESSION "${message}")
endfunction()

# A program run: COMMAND's exit code must be <code> and its stdout + stderr match <regex>;
# optionally a second command THEN (after the first succeeds) must match THEN_REGEX. The regexes
# may hold ';' (PARSE_ARGV keeps it inside its argument; it is escaped again for add_test, which
# would otherwise split the -D value there and drop the rest of the pattern).
function(kspin_cli_test name code regex)
  cmake_parse_arguments(PARSE_ARGV 3 ARG "" "THEN_REGEX" "COMMAND;THEN")
  if(ARG_UNPARSED_ARGUMENTS OR regex STREQUAL "" OR (ARG_THEN AND ARG_THEN_REGEX STREQUAL ""))
    message(FATAL_ERROR "kspin_cli_test(${name}): an empty regex, or arguments it does not take: ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  string(REPLACE ";" "\\;" command_list "${ARG_COMMAND}")
  string(REPLACE ";" "\\;" then_list "${ARG_THEN}")
  string(REPLACE ";" "\\;" regex_escaped "${regex}")
  string(REPLACE ";" "\\;" then_regex_escaped "${ARG_THEN_REGEX}")
  add_test(NAME "${name}" COMMAND ${CMAKE_COMMAND} -DCOMMAND=${command_list} -DEXPECT_CODE=${code}
           -DEXPECT_REGEX=${regex_escaped} -DTHEN=${then_list} -DTHEN_REGEX=${then_regex_escaped}
           -P ${PROJECT_SOURCE_DIR}/tests/run_expect.cmake)
endfunction()

add_subdirectory(core)
add_subdirectory(maxcut)
add_subdirectory(mimo)
add_subdirectory(rl)
add_subdirectory(tnco)
add_subdirectory(fuzz)  # the readers' fuzz targets, their corpora replayed
if(KSPIN_BUILD_PYTHON)
  add_subdirectory(python)  # python/, the Python module (pytest)
endif()
if(KSPIN_WITH_MUJOCO)
  add_subdirectory(mujoco)  # examples/mujoco/, the MuJoCo adapter example
endif()

# Packaging (configures and builds a consumer project each, so the optimized build runs them):
# install this build into a scratch prefix and build a project that finds it with
# find_package(kspin); build a parent project that adds kspin with add_subdirectory().
if(KSPIN_PACKAGE_TESTS)
  if(KSPIN_INSTALL)
    set(installed_programs "")
    if(KSPIN_BUILD_EXAMPLES)
      set(installed_programs "kspin-demo,kspin-maxcut,kspin-mimo,kspin-rl,kspin-tnco")
      if(TARGET kspin-mujoco)
        string(APPEND installed_programs ",kspin-mujoco")
      endif()
    endif()
    add_test(NAME "package: find_package(kspin) from an installed prefix, and the installed programs"
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
              -DEXPECT_PROGRAMS=${installed_programs}
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package-check -DCXX=${CMAKE_CXX_COMPILER}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check.cmake)
  endif()
  add_test(NAME "package: add_subdirectory(kspin) in a parent project"
    COMMAND ${CMAKE_COMMAND} -DKSPIN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/subdirectory
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subdirectory-check -DCXX=${CMAKE_CXX_COMPILER}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check.cmake)
  # The longest tests (a consumer build each): started first, so that they do not run alone at
  # the end of `ctest -j` (a fresh build has no timings for ctest to order by).
  get_property(package_tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS package_tests)
    if(test MATCHES "^package: ")
      set_tests_properties("${test}" PROPERTIES COST 1000)
    endif()
  endforeach()
endif()
