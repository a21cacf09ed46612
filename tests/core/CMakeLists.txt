# Tests of include/kspin/core/ and of the programs built on core alone (demo, quickstart).
kspin_test_executable(kspin_core_tests PREFIX core SOURCES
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
  test_schedule.cpp
  test_cpu.cpp
  test_interrupt.cpp)

# Replaces global operator new and makes Eigen throw on heap allocation: its own executable.
if(KSPIN_ALLOCATION_TESTS)
  kspin_test_executable(kspin_core_allocation_tests PREFIX core SOURCES test_allocations.cpp)
endif()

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
  # (kspin_cli_test, not PASS_REGULAR_EXPRESSION: that alone would pass a run that prints the
  # lines and then exits non-zero)
  kspin_cli_test("demo: runs on the embedded default" 0 "ground state by enumeration: H = -4 .*the replica minimization found the maximum cut"
    COMMAND $<TARGET_FILE:kspin-demo>)
  kspin_cli_test("demo: rejects a bad argument" 2 "kspin-demo: --replicas must lie in \\[1, 64\\], got 0"
    COMMAND $<TARGET_FILE:kspin-demo> --replicas 0)
  # --help and -h print the usage on stdout and exit 0 (cli::exit_with_usage_on_help), even
  # before a bad option
  kspin_cli_test("demo: --help prints the usage" 0 "^usage: kspin-demo"
    COMMAND $<TARGET_FILE:kspin-demo> --help --replicas 0)
  kspin_cli_test("maxcut-cli: -h prints the usage" 0 "^usage: kspin-maxcut FILE"
    COMMAND $<TARGET_FILE:kspin-maxcut> -h)
  kspin_cli_test("tnco-cli: --help prints the usage" 0 "^usage: kspin-tnco"
    COMMAND $<TARGET_FILE:kspin-tnco> --help)
  # The README's snippets (examples/quickstart/), one per family, in the order main.cpp runs them.
  kspin_cli_test("quickstart: the README's snippets run" 0
    "replica 0 spins: +(1 +-1 +1 +-1|-1 +1 +-1 +1)\n.*max-cut: cut 12 of the Petersen graph \\(time_limit\\)\nqubo: f = 12, x = 1 0 1 0 1 0\ntnco: optimal, F = 64, opt_einsum path \\[\\[0, 1\\], \\[1, 0\\]\\]\ncontract: 81 in 3 slices\nPPO\\+H: 1024 steps, H\\^ of the last segments -?[0-9.e+-]+\nmimo: sum-rate [0-9.]+ bit/s/Hz \\(WMMSE alone [0-9.]+\\)\n$"
    COMMAND $<TARGET_FILE:kspin-quickstart>)
  foreach(snippet engine maxcut qubo tnco contract rl mimo)
    add_test(NAME "quickstart: README shows examples/quickstart/${snippet}.cpp verbatim"
      COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DNAME=${snippet}
              -DSOURCE=${PROJECT_SOURCE_DIR}/examples/quickstart/${snippet}.cpp
              -P ${PROJECT_SOURCE_DIR}/tests/readme_matches.cmake)
  endforeach()
endif()
