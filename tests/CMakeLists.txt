find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One executable per include/ folder; its sources mirror include/kspin/<folder>/.
function(kspin_test_executable folder)
  add_executable(kspin_${folder}_tests main.cpp ${ARGN})
  target_include_directories(kspin_${folder}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(kspin_${folder}_tests PRIVATE kspin::kspin kspin_warnings Catch2::Catch2)
  catch_discover_tests(kspin_${folder}_tests TEST_PREFIX "${folder}: ")
endfunction()

kspin_test_executable(core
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
  core/test_paper_example.cpp
  core/test_random.cpp)

kspin_test_executable(maxcut
  maxcut/test_graph_io.cpp
  maxcut/test_cut.cpp
  maxcut/test_search.cpp
  maxcut/test_replica.cpp
  maxcut/test_solver.cpp
  maxcut/test_reduction.cpp
  maxcut/test_elite.cpp)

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

# The Max-Cut command line on the embedded Petersen graph (its maximum cut is 12).
if(KSPIN_BUILD_EXAMPLES)
  set(MAXCUT_DATA ${CMAKE_CURRENT_SOURCE_DIR}/maxcut/data)
  function(kspin_cli_test name code regex)
    cmake_parse_arguments(ARG "" "THEN_REGEX" "COMMAND;THEN" ${ARGN})
    string(REPLACE ";" "\\;" command_list "${ARG_COMMAND}")
    string(REPLACE ";" "\\;" then_list "${ARG_THEN}")
    add_test(NAME "${name}" COMMAND ${CMAKE_COMMAND} -DCOMMAND=${command_list} -DEXPECT_CODE=${code}
             -DEXPECT_REGEX=${regex} -DTHEN=${then_list} -DTHEN_REGEX=${ARG_THEN_REGEX}
             -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
  endfunction()
  kspin_cli_test("maxcut-cli: solves the Petersen graph with --json" 0
    "\\{\"instance\": \"petersen\", \"n\": 10, \"m\": 15, \"cut\": 12, \"time_s\": [0-9.e-]+, .*\"seed\": 7"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --json --seed 7 --time-limit 5 --move-limit 2000)
  kspin_cli_test("maxcut-cli: prints progress then the final cut" 0
    "best cut [0-9]+ at [0-9.]+ s\n.*cut 12 \\(best found at"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --time-limit 5 --move-limit 2000)
  kspin_cli_test("maxcut-cli: reads a 0-based edge list" 0 "cut 12 "
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen-edges0.txt --format edges0 --time-limit 5
            --move-limit 2000 --threads 2)
  kspin_cli_test("maxcut-cli: --solution then --evaluate recounts the same cut" 0 "cut 12 "
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --time-limit 5 --move-limit 2000
            --solution ${CMAKE_CURRENT_BINARY_DIR}/petersen.partition
    THEN $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --evaluate ${CMAKE_CURRENT_BINARY_DIR}/petersen.partition
    THEN_REGEX "^cut 12\n$")
  kspin_cli_test("maxcut-cli: the ablations run" 0 "cut 12 .*; 4 trials, 0 tabu moves"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --polish none --replicas 1 --trial-limit 1)
  kspin_cli_test("maxcut-cli: a malformed file names its line" 2
    "kspin-maxcut: kspin: [^\n]*malformed.txt:4: vertex id 'x' is not an integer"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/malformed.txt)
  kspin_cli_test("maxcut-cli: a partition of the wrong size is rejected" 2
    "short.partition: has 3 spins, the graph has 10 vertices"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --evaluate ${MAXCUT_DATA}/short.partition)
  kspin_cli_test("maxcut-cli: rejects a bad argument" 2 "kspin-maxcut: --threads must lie in \\[1, 1024\\], got 0"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --threads 0)
  kspin_cli_test("maxcut-cli: rejects a missing file" 2 "kspin-maxcut: kspin: /nonexistent.txt: cannot open"
    COMMAND $<TARGET_FILE:kspin-maxcut> /nonexistent.txt)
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

# ---------------------------------------------------------------- mimo (App. F)
find_package(NLopt REQUIRED)
add_executable(kspin_mimo_tests
  main.cpp
  mimo/test_channel.cpp
  mimo/test_sum_rate.cpp
  mimo/test_baselines.cpp
  mimo/test_wmmse.cpp
  mimo/test_objective.cpp
  mimo/test_kspin_solve.cpp
  mimo/test_learned.cpp
  mimo/test_slsqp.cpp)
target_include_directories(kspin_mimo_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kspin_mimo_tests PRIVATE kspin::kspin kspin_warnings Catch2::Catch2 NLopt::nlopt)
catch_discover_tests(kspin_mimo_tests TEST_PREFIX "mimo: ")

if(KSPIN_BUILD_EXAMPLES)
  add_test(NAME "mimo: kspin-mimo --json prints every method" COMMAND kspin-mimo --antennas 4 --users 4 --snr-db 10
           --samples 3 --seed 2 --train-iterations 2 --train-channels 4 --solve-iterations 20 --json)
  set_tests_properties("mimo: kspin-mimo --json prints every method" PROPERTIES PASS_REGULAR_EXPRESSION
    "\n\\{\"antennas\": 4, \"users\": 4, \"snr_db\": 10, \"samples\": 3, \"methods\": \\{\"mrt\": \\{\"sum_rate\": [0-9.e+-]+, \"time_s\": [0-9.e+-]+\\}, \"zf\": .*\"mmse\": .*\"zf_wf\": .*\"wmmse\": .*\"slsqp\": .*\"kspin_solve\": .*\"kspin_learned\": \\{\"sum_rate\": [0-9.e+-]+, \"time_s\": [0-9.e+-]+\\}\\}\\}\n$")
  # Trained parameters saved by one run and loaded by the next (the file is checked on load).
  set(mimo_model ${CMAKE_CURRENT_BINARY_DIR}/kspin_mimo_model.txt)
  add_test(NAME "mimo: kspin-mimo saves a trained model" COMMAND kspin-mimo --antennas 3 --users 3 --snr-db 10
           --samples 2 --methods kspin_learned --train-iterations 2 --train-channels 4 --steps 2 --save-model ${mimo_model})
  add_test(NAME "mimo: kspin-mimo loads the saved model" COMMAND kspin-mimo --antennas 3 --users 3 --snr-db 10
           --samples 2 --methods mmse,kspin_learned --load-model ${mimo_model} --json)
  set_tests_properties("mimo: kspin-mimo saves a trained model" PROPERTIES FIXTURES_SETUP mimo_model)
  set_tests_properties("mimo: kspin-mimo loads the saved model" PROPERTIES FIXTURES_REQUIRED mimo_model
    PASS_REGULAR_EXPRESSION "\"kspin_learned\": \\{\"sum_rate\": [0-9.]+")
  # Bad arguments: exit code 2 and a message on stderr (tests/mimo/cli_check.cmake checks both).
  function(kspin_mimo_cli_error name arguments message)
    add_test(NAME "mimo: kspin-mimo rejects ${name}"
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kspin-mimo> "-DARGUMENTS=${arguments}"
              "-DMESSAGE=${message}" -P ${CMAKE_CURRENT_SOURCE_DIR}/mimo/cli_check.cmake)
  endfunction()
  kspin_mimo_cli_error("zero antennas" "--antennas 0 --users 4 --snr-db 10 --samples 2"
                       "--antennas must lie in \\[1, 256\\], got 0")
  kspin_mimo_cli_error("a missing --antennas" "--users 4 --snr-db 10 --samples 2" "--antennas is required")
  kspin_mimo_cli_error("a non-numeric SNR" "--antennas 4 --users 4 --snr-db x --samples 2"
                       "--snr-db needs a number, got 'x'")
  kspin_mimo_cli_error("an unknown method" "--antennas 4 --users 4 --snr-db 10 --samples 2 --methods mrt,foo"
                       "unknown method 'foo'")
  kspin_mimo_cli_error("ZF with more users than antennas" "--antennas 2 --users 4 --snr-db 10 --samples 2 --methods zf"
                       "method zf needs --users <= --antennas")
  kspin_mimo_cli_error("an unknown option" "--antennas 4 --users 4 --snr-db 10 --samples 2 --bogus 1"
                       "unknown option --bogus")
  kspin_mimo_cli_error("a missing model file"
                       "--antennas 4 --users 4 --snr-db 10 --samples 1 --methods kspin_learned --load-model /nonexistent/m.txt"
                       "cannot open '/nonexistent/m.txt'")
  kspin_mimo_cli_error("a model for another size" "--antennas 4 --users 4 --snr-db 10 --samples 1 --methods kspin_learned --load-model ${mimo_model}"
                       "is for N = 3, M = 3, not N = 4, M = 4")
  set_tests_properties("mimo: kspin-mimo rejects a model for another size" PROPERTIES FIXTURES_REQUIRED mimo_model)
endif()
# ---------------------------------------------------------------- kspin::rl (include/kspin/rl/)
kspin_test_executable(rl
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
  rl/train/test_running_stats.cpp
  rl/algo/test_config.cpp
  rl/algo/test_checkpoint.cpp
  rl/algo/test_statistics.cpp
  rl/algo/test_ppo.cpp
  rl/algo/test_runner.cpp
  rl/algo/test_replay.cpp
  rl/algo/test_ddpg.cpp)

add_executable(kspin_rl_allocation_tests main.cpp rl/test_allocations.cpp)
target_include_directories(kspin_rl_allocation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kspin_rl_allocation_tests PRIVATE kspin::kspin kspin_warnings Catch2::Catch2)
catch_discover_tests(kspin_rl_allocation_tests TEST_PREFIX "rl: ")

if(KSPIN_BUILD_EXAMPLES)
  kspin_cli_test("rl-cli: kspin-rl toy shortest-path with and without H" 0
    "\"problem\": \"shortest-path\", \"gamma\": 1, \"initial_values\": 12, \"without_h\": {\"terminal_fraction\": 0.416667}, \"with_h\": {\"terminal_fraction\": 0.583333}, \"with_paper_h\": {\"terminal_fraction\": 1.000000}}"
    COMMAND $<TARGET_FILE:kspin-rl> toy --problem shortest-path --json)
  kspin_cli_test("rl-cli: kspin-rl rejects a bad gamma" 2
    "kspin-rl: --gamma must be a number in \\(0, 1\\], got '1.5'"
    COMMAND $<TARGET_FILE:kspin-rl> toy --problem blackmailer --gamma 1.5)
  kspin_cli_test("rl-cli: kspin-rl rejects an unknown command" 2 "kspin-rl: unknown command 'fly'"
    COMMAND $<TARGET_FILE:kspin-rl> fly)
  # train: the benchmark's PPO configuration for a few rollouts, over 2 seeds in 2 threads
  # (stdout, with the JSON line, comes before stderr, with the progress, in what is matched)
  set(pendulum_ppo ${PROJECT_SOURCE_DIR}/bench/configs/pendulum-ppo.cfg)
  kspin_cli_test("rl-cli: kspin-rl train ppo on Pendulum prints the summary as JSON" 0
    "\\{\"env\": \"pendulum\", \"algo\": \"ppo\", \"steps\": 12288, \"seeds\": 2, \"first_seed\": 1, \"final_returns\": \\[-[0-9.]+, -[0-9.]+\\], \"mean\": -[0-9.]+, \"std\": [0-9.]+, \"variance\": [0-9.]+, \"iqm\": -[0-9.]+, \"ci95\": \\[-[0-9.]+, -[0-9.]+\\].*seed [12]: evaluation 10/10 at 12288 steps"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 12288 --seeds 2 --threads 2
            --config ${pendulum_ppo} --json)
  # --out: the second run finds the seed finished and reports it
  set(rl_out ${CMAKE_CURRENT_BINARY_DIR}/kspin_rl_train_out)
  file(REMOVE_RECURSE ${rl_out})
  kspin_cli_test("rl-cli: kspin-rl train --out writes logs and a rerun continues from them" 0
    "\"final_returns\": \\[-?[0-9.]+\\]"
    COMMAND $<TARGET_FILE:kspin-rl> train --env mountaincar --algo ppo+h --steps 2048 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/rl/data/mountaincar-small.cfg --out ${rl_out} --json
    THEN $<TARGET_FILE:kspin-rl> train --env mountaincar --algo ppo+h --steps 2048 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/rl/data/mountaincar-small.cfg --out ${rl_out} --json
    THEN_REGEX "\"algo\": \"ppo\\+h\", \"steps\": 2048, .*\"seeds_reaching_goal\": [01].*seed 1: continued from")
  kspin_cli_test("rl-cli: kspin-rl train refuses an unknown config key" 2
    "kspin-rl: .*bad-key.cfg:2: unknown key 'learning_rat' \\(known keys: hidden,"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/rl/data/bad-key.cfg)
  kspin_cli_test("rl-cli: kspin-rl train refuses a bad value" 2
    "bad-value.cfg:1: bad value '0.99.9' for key 'gamma' \\(expected a finite number\\)"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/rl/data/bad-value.cfg)
  kspin_cli_test("rl-cli: kspin-rl train needs --steps" 2 "train needs --steps"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --seeds 1)
  kspin_cli_test("rl-cli: kspin-rl train rejects an unknown algorithm" 2
    "--algo must be ppo, ppo\\+h, ddpg or ddpg\\+h, got 'sac'"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo sac --steps 10 --seeds 1)
  kspin_cli_test("rl-cli: kspin-rl train rejects zero seeds" 2 "--seeds must be an integer >= 1, got '0'"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 0)
endif()
kspin_compile_fail_test(environment_without_step environment_without_step.cpp
  "an environment needs .StepResult step")
