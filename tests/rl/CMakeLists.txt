# Tests of include/kspin/rl/ (the folders under it) and of kspin-rl.
kspin_test_executable(kspin_rl_tests PREFIX rl SOURCES
  test_random.cpp
  nn/test_mlp.cpp
  nn/test_adam.cpp
  nn/test_serialize.cpp
  policy/test_gaussian.cpp
  policy/test_deterministic.cpp
  env/test_environment.cpp
  env/test_classic_control.cpp
  env/test_toy_mdps.cpp
  tabular/test_app_b.cpp
  hterm/test_segment_buffer.cpp
  hterm/test_h_gradient.cpp
  train/test_gae.cpp
  train/test_running_stats.cpp
  algo/test_config.cpp
  algo/test_checkpoint.cpp
  algo/test_statistics.cpp
  algo/test_ppo.cpp
  algo/test_runner.cpp
  algo/test_replay.cpp
  algo/test_ddpg.cpp)

# Replaces global operator new and makes Eigen throw on heap allocation: its own executable.
if(KSPIN_ALLOCATION_TESTS)
  kspin_test_executable(kspin_rl_allocation_tests PREFIX rl SOURCES test_allocations.cpp)
endif()

kspin_compile_fail_test(environment_without_step environment_without_step.cpp
  "an environment needs .StepResult step")

if(KSPIN_BUILD_EXAMPLES)
  kspin_cli_test("rl-cli: kspin-rl toy shortest-path with and without H" 0
    "\"problem\": \"shortest-path\", \"gamma\": 1, \"initial_values\": 12, \"without_h\": {\"terminal_fraction\": 0.416667}, \"with_h\": {\"terminal_fraction\": 0.583333}, \"with_paper_h\": {\"terminal_fraction\": 1.000000}}"
    COMMAND $<TARGET_FILE:kspin-rl> toy --problem shortest-path --json)
  kspin_cli_test("rl-cli: kspin-rl rejects a bad gamma" 2
    "kspin-rl: --gamma must lie in \\[0, 1\\], got 1.5"
    COMMAND $<TARGET_FILE:kspin-rl> toy --problem blackmailer --gamma 1.5)
  kspin_cli_test("rl-cli: kspin-rl rejects an unknown command" 2 "kspin-rl: unknown command 'fly'"
    COMMAND $<TARGET_FILE:kspin-rl> fly)
  # --help after the command prints the usage too (it was "unknown option: --help", exit 2)
  kspin_cli_test("rl-cli: kspin-rl train --help prints the usage" 0 "^usage: kspin-rl toy .*kspin-rl train "
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --help)
  # train: the benchmark's PPO configuration for a few rollouts, over 2 seeds in 2 threads
  # (stdout, with the JSON line, comes before stderr, with the progress, in what is matched)
  set(pendulum_ppo ${PROJECT_SOURCE_DIR}/bench/configs/pendulum-ppo.cfg)
  kspin_cli_test("rl-cli: kspin-rl train ppo on Pendulum prints the summary as JSON" 0
    "\\{\"env\": \"pendulum\", \"algo\": \"ppo\", \"steps\": 12288, \"seeds\": 2, \"first_seed\": 1, \"final_returns\": \\[-[0-9.]+, -[0-9.]+\\], \"mean\": -[0-9.]+, \"std\": [0-9.]+, \"variance\": [0-9.]+, \"iqm\": -[0-9.]+, \"ci95\": \\[-[0-9.]+, -[0-9.]+\\].*seed [12]: evaluation 10/10 at 12288 steps"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 12288 --seeds 2 --threads 2
            --config ${pendulum_ppo} --out ${CMAKE_CURRENT_BINARY_DIR}/pendulum-ppo --json)
  add_test(NAME "rl-cli: a fresh directory for the Pendulum run"
           COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/pendulum-ppo)
  set_tests_properties("rl-cli: a fresh directory for the Pendulum run" PROPERTIES FIXTURES_SETUP rl_pendulum_fresh)
  set_tests_properties("rl-cli: kspin-rl train ppo on Pendulum prints the summary as JSON" PROPERTIES
    FIXTURES_REQUIRED rl_pendulum_fresh FIXTURES_SETUP rl_pendulum_run LABELS learning)
  # The plot of that run (scripts/plot_returns.sh, gnuplot), as the paper's Fig. 2 is drawn.
  find_program(KSPIN_GNUPLOT gnuplot)
  if(KSPIN_GNUPLOT)
    add_test(NAME "rl-cli: scripts/plot_returns.sh renders the run as a PNG"
      COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_returns.sh
              -DRUN=${CMAKE_CURRENT_BINARY_DIR}/pendulum-ppo -DPNG=${CMAKE_CURRENT_BINARY_DIR}/pendulum-ppo.png
              -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_check.cmake)
    set_tests_properties("rl-cli: scripts/plot_returns.sh renders the run as a PNG" PROPERTIES
      FIXTURES_REQUIRED rl_pendulum_run LABELS learning)
  else()
    message(STATUS "kspin: gnuplot not found (Debian: gnuplot-nox): the plot test is left out")
  endif()
  # --out: the second run finds the seed finished and reports it
  set(rl_out ${CMAKE_CURRENT_BINARY_DIR}/kspin_rl_train_out)
  file(REMOVE_RECURSE ${rl_out})
  kspin_cli_test("rl-cli: kspin-rl train --out writes logs and a rerun continues from them" 0
    "\"final_returns\": \\[-?[0-9.]+\\]"
    COMMAND $<TARGET_FILE:kspin-rl> train --env mountaincar --algo ppo+h --steps 2048 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/data/mountaincar-small.cfg --out ${rl_out} --json
    THEN $<TARGET_FILE:kspin-rl> train --env mountaincar --algo ppo+h --steps 2048 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/data/mountaincar-small.cfg --out ${rl_out} --json
    THEN_REGEX "\"algo\": \"ppo\\+h\", \"steps\": 2048, .*\"seeds_reaching_goal\": [01].*seed 1: continued from")
  # Ctrl-C during training (SIGINT after 1 s of a run of about 6 s): the running seed saves its
  # checkpoint, exit 130; the same command then continues it to the end (that the resumed run ends
  # as the uninterrupted one is tests/rl/algo/test_runner.cpp's).
  find_program(KSPIN_TIMEOUT timeout)
  if(KSPIN_TIMEOUT)
    set(rl_interrupted ${CMAKE_CURRENT_BINARY_DIR}/kspin_rl_interrupted)
    set(rl_interrupted_train $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 262144 --seeds 1
        --config ${pendulum_ppo} --out ${rl_interrupted} --json)
    add_test(NAME "rl-cli: a fresh directory for the interrupted run" COMMAND ${CMAKE_COMMAND} -E rm -rf ${rl_interrupted})
    kspin_cli_test("rl-cli: kspin-rl train on SIGINT saves its checkpoint, exit 130, and the same command continues" 130
      "\"interrupted\": true\\}.*kspin-rl train: interrupted; 0 of 1 seeds finished, the others' checkpoints saved"
      COMMAND ${KSPIN_TIMEOUT} --foreground --preserve-status -s INT 1 ${rl_interrupted_train}
      THEN ${rl_interrupted_train}
      THEN_REGEX "\"steps\": 262144, \"seeds\": 1, .*seed 1: continued from")
    set_tests_properties("rl-cli: a fresh directory for the interrupted run" PROPERTIES FIXTURES_SETUP rl_interrupted_fresh)
    set_tests_properties("rl-cli: kspin-rl train on SIGINT saves its checkpoint, exit 130, and the same command continues"
      PROPERTIES FIXTURES_REQUIRED rl_interrupted_fresh)
  endif()
  kspin_cli_test("rl-cli: kspin-rl train refuses an unknown config key" 2
    "kspin-rl: .*bad-key.cfg:2: unknown key 'learning_rat' \\(known keys: hidden,"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-key.cfg)
  kspin_cli_test("rl-cli: kspin-rl train refuses a bad value" 2
    "bad-value.cfg:1: bad value '0.99.9' for key 'gamma' \\(expected a finite number\\)"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-value.cfg)
  kspin_cli_test("rl-cli: kspin-rl train refuses a layer width past the largest" 2
    "kspin-rl: .*hidden\\[1\\] must lie in \\[1, 65536\\], got 214748364864"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/data/huge-hidden.cfg)
  kspin_cli_test("rl-cli: kspin-rl train needs --steps" 2 "train needs --steps"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --seeds 1)
  kspin_cli_test("rl-cli: kspin-rl train rejects an unknown algorithm" 2
    "--algo must be ppo, ppo\\+h, ddpg or ddpg\\+h, got 'sac'"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo sac --steps 10 --seeds 1)
  kspin_cli_test("rl-cli: kspin-rl train rejects zero seeds" 2 "--seeds must lie in \\[1, [0-9]+\\], got 0"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 0)
  kspin_cli_test("rl-cli: kspin-rl toy rejects a zero gamma" 2 "kspin-rl: --gamma must lie in \\(0, 1\\], got 0"
    COMMAND $<TARGET_FILE:kspin-rl> toy --problem blackmailer --gamma 0)
  # I/O failures exit with 1, bad input with 2 (kspin/core/cli.hpp)
  kspin_cli_test("rl-cli: kspin-rl train fails on a config file that does not exist" 1
    "kspin-rl: kspin: .*no-such-file.cfg: cannot open the config file"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 1
            --config ${CMAKE_CURRENT_SOURCE_DIR}/data/no-such-file.cfg)
  kspin_cli_test("rl-cli: kspin-rl train fails on an --out that cannot be created" 1
    "kspin-rl: kspin: .*bad-value.cfg/out: cannot create the output directory"
    COMMAND $<TARGET_FILE:kspin-rl> train --env pendulum --algo ppo --steps 10 --seeds 1
            --out ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-value.cfg/out)
endif()

if(KSPIN_BUILD_EXAMPLES AND KSPIN_WITH_MPI)
  add_test(NAME "rl-cli: a 2-rank MPI sweep of kspin-rl train gives the single-process summary"
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kspin-rl> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi "-DENVIRONMENT=--env pendulum"
            -DCONFIG=${PROJECT_SOURCE_DIR}/bench/configs/pendulum-ppo.cfg
            -P ${PROJECT_SOURCE_DIR}/tests/mpi_check.cmake)
endif()
