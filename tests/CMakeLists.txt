find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One executable per include/ folder; its sources mirror include/kspin/<folder>/.
add_executable(kspin_core_tests
  main.cpp
  core/test_error.cpp
  core/test_transfer.cpp
  core/test_graph.cpp
  core/test_tensor.cpp
  core/test_local_terms.cpp
  core/test_hamiltonian.cpp
  core/test_domains.cpp
  core/test_flips.cpp
  core/test_problem.cpp
  core/test_estimator.cpp
  core/test_optimize.cpp
  core/test_finite_difference.cpp
  core/test_paper_example.cpp)
target_include_directories(kspin_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kspin_core_tests PRIVATE kspin::kspin kspin_warnings Catch2::Catch2)
catch_discover_tests(kspin_core_tests TEST_PREFIX "core: ")

# Replaces global operator new and makes Eigen throw on heap allocation: its own executable.
add_executable(kspin_core_allocation_tests main.cpp core/test_allocations.cpp)
target_include_directories(kspin_core_allocation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kspin_core_allocation_tests PRIVATE kspin::kspin kspin_warnings Catch2::Catch2)
catch_discover_tests(kspin_core_allocation_tests TEST_PREFIX "core: ")

# Compile-fail tests: misuse must be rejected with the library's own message.
function(kspin_compile_fail_test name source message)
  add_test(NAME "compile-fail: ${name}"
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
            -I${PROJECT_SOURCE_DIR}/include -I${EIGEN3_INCLUDE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${source})
  set_tests_properties("compile-fail: ${name}" PROPERTIES PASS_REGULAR_EXPRESSION "${message}")
endfunction()
get_target_property(EIGEN3_INCLUDE_DIR Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
kspin_compile_fail_test(transfer_without_transpose transfer_without_transpose.cpp
  "a transfer operator needs .void apply_transpose")
kspin_compile_fail_test(tensor_without_coefficient tensor_without_coefficient.cpp
  "a path-reward tensor needs .Scalar coefficient")
kspin_compile_fail_test(flip_deltas_need_multilinear flip_deltas_need_multilinear.cpp
  "exact only for multilinear local terms")
kspin_compile_fail_test(problem_without_gradient problem_without_gradient.cpp
  "an optimizer problem needs")

# The demo program on its embedded default, and its handling of bad arguments.
if(KSPIN_BUILD_EXAMPLES)
  add_test(NAME "demo: runs on the embedded default" COMMAND kspin-demo)
  set_tests_properties("demo: runs on the embedded default" PROPERTIES
    PASS_REGULAR_EXPRESSION "ground state by enumeration: H = -4 .*the replica minimization found the maximum cut")
  add_test(NAME "demo: rejects a bad argument" COMMAND kspin-demo --replicas 0)
  set_tests_properties("demo: rejects a bad argument" PROPERTIES
    PASS_REGULAR_EXPRESSION "kspin-demo: --replicas must lie in \\[1, 64\\], got 0")
  add_test(NAME "quickstart: the README example runs" COMMAND kspin-quickstart)
  set_tests_properties("quickstart: the README example runs" PROPERTIES
    PASS_REGULAR_EXPRESSION "replica 0 spins: +(1 +-1 +1 +-1|-1 +1 +-1 +1)\n")
  add_test(NAME "quickstart: README shows examples/quickstart/quickstart.cpp verbatim"
    COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
            -DSOURCE=${PROJECT_SOURCE_DIR}/examples/quickstart/quickstart.cpp
            -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_matches.cmake)
endif()

# Packaging: install this build into a scratch prefix, then configure, build and run a project
# outside the tree that finds it with find_package(kspin).
if(KSPIN_INSTALL)
  add_test(NAME "package: find_package(kspin) from an installed prefix"
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package-check -DCXX=${CMAKE_CXX_COMPILER}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check.cmake)
endif()
add_test(NAME "package: add_subdirectory(kspin) in a parent project"
  COMMAND ${CMAKE_COMMAND} -DKSPIN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/subdirectory
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/subdirectory-check -DCXX=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check.cmake)

# ---------------------------------------------------------------- kspin::rl (include/kspin/rl/)
add_executable(kspin_rl_tests
  main.cpp
  rl/test_random.cpp
  rl/nn/test_mlp.cpp
  rl/nn/test_adam.cpp
  rl/nn/test_serialize.cpp
  rl/policy/test_gaussian.cpp
  rl/policy/test_deterministic.cpp
  rl/env/test_environment.cpp
  rl/env/test_classic_control.cpp
  rl/env/test_toy_mdps.cpp
  rl/tabular/test_app_b.cpp
  rl/hterm/test_segment_buffer.cpp
  rl/hterm/test_h_gradient.cpp
  rl/train/test_gae.cpp
  rl/train/test_running_stats.cpp)
target_include_directories(kspin_rl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kspin_rl_tests PRIVATE kspin::kspin kspin_warnings Catch2::Catch2)
catch_discover_tests(kspin_rl_tests TEST_PREFIX "rl: ")

add_executable(kspin_rl_allocation_tests main.cpp rl/test_allocations.cpp)
target_include_directories(kspin_rl_allocation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kspin_rl_allocation_tests PRIVATE kspin::kspin kspin_warnings Catch2::Catch2)
catch_discover_tests(kspin_rl_allocation_tests TEST_PREFIX "rl: ")
if(KSPIN_BUILD_EXAMPLES)
  add_test(NAME "rl: kspin-rl toy shortest-path with and without H" COMMAND kspin-rl toy --problem shortest-path --json)
  set_tests_properties("rl: kspin-rl toy shortest-path with and without H" PROPERTIES
    PASS_REGULAR_EXPRESSION "\"problem\": \"shortest-path\", \"gamma\": 1, \"initial_values\": 12, \"without_h\": {\"terminal_fraction\": 0.416667}, \"with_h\": {\"terminal_fraction\": 0.583333}, \"with_paper_h\": {\"terminal_fraction\": 1.000000}}")
  add_test(NAME "rl: kspin-rl rejects a bad gamma" COMMAND kspin-rl toy --problem blackmailer --gamma 1.5)
  set_tests_properties("rl: kspin-rl rejects a bad gamma" PROPERTIES
    PASS_REGULAR_EXPRESSION "kspin-rl: --gamma must be a number in \\(0, 1\\], got '1.5'")
  add_test(NAME "rl: kspin-rl rejects an unknown command" COMMAND kspin-rl train)
  set_tests_properties("rl: kspin-rl rejects an unknown command" PROPERTIES
    PASS_REGULAR_EXPRESSION "kspin-rl: unknown command 'train'")
endif()
kspin_compile_fail_test(environment_without_step environment_without_step.cpp
  "an environment needs .StepResult step")
