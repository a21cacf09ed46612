# Tests of include/kspin/core/ and of the programs built on core alone (demo, quickstart).
kspin_test_executable(kspin_core_tests PREFIX core BATCH 7 SOURCES
  test_error.cpp
  test_transfer.cpp
  test_graph.cpp
  test_tensor.cpp
  test_local_terms.cpp
  test_entropy.cpp
  test_hamiltonian.cpp
  test_domains.cpp
  test_flips.cpp
  test_problem.cpp
  test_estimator.cpp
  test_optimize.cpp
  test_finite_difference.cpp
  test_paper_example.cpp
  test_random.cpp
  test_cli.cpp
  test_worker_pool.cpp
  test_json.cpp
  test_text_io.cpp
  test_schedule.cpp)

# Replaces global operator new and makes Eigen throw on heap allocation: its own executable.
kspin_test_executable(kspin_core_allocation_tests PREFIX core SOURCES test_allocations.cpp)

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
  kspin_cli_test("demo: rejects a bad argument" 2 "kspin-demo: --replicas must lie in \\[1, 64\\], got 0"
    COMMAND $<TARGET_FILE:kspin-demo> --replicas 0)
  add_test(NAME "quickstart: the README example runs" COMMAND kspin-quickstart)
  set_tests_properties("quickstart: the README example runs" PROPERTIES
    PASS_REGULAR_EXPRESSION "replica 0 spins: +(1 +-1 +1 +-1|-1 +1 +-1 +1)\n")
  add_test(NAME "quickstart: README shows examples/quickstart/quickstart.cpp verbatim"
    COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
            -DSOURCE=${PROJECT_SOURCE_DIR}/examples/quickstart/quickstart.cpp
            -P ${PROJECT_SOURCE_DIR}/tests/readme_matches.cmake)
endif()
