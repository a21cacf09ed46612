# Tests of include/kspin/mimo/ and of kspin-mimo. The SLSQP baseline's tests need NLopt.
set(mimo_sources
  test_channel.cpp
  test_sum_rate.cpp
  test_baselines.cpp
  test_wmmse.cpp
  test_objective.cpp
  test_kspin_solve.cpp
  test_learned.cpp
  test_methods.cpp)
set(mimo_link "")
if(KSPIN_WITH_NLOPT)
  list(APPEND mimo_sources test_slsqp.cpp)
  set(mimo_link kspin::slsqp)
endif()
kspin_test_executable(kspin_mimo_tests PREFIX mimo SOURCES ${mimo_sources} LINK ${mimo_link})

if(KSPIN_BUILD_EXAMPLES)
  # slsqp is among the methods only in a build with NLopt.
  if(KSPIN_WITH_NLOPT)
    set(mimo_slsqp_json "\"slsqp\": .*")
  else()
    set(mimo_slsqp_json "")
  endif()
  kspin_cli_test("mimo: kspin-mimo --json prints every method" 0
    "\n\\{\"antennas\": 4, \"users\": 4, \"snr_db\": 10, \"samples\": 3, \"methods\": \\{\"mrt\": \\{\"sum_rate\": [0-9.e+-]+, \"time_s\": [0-9.e+-]+, \"channels\": 3\\}, \"zf\": .*\"mmse\": .*\"zf_wf\": .*\"wmmse\": .*${mimo_slsqp_json}\"kspin_solve\": .*\"kspin_learned\": \\{\"sum_rate\": [0-9.e+-]+, \"time_s\": [0-9.e+-]+, \"channels\": 3\\}\\}, \"interrupted\": false\\}\n$"
    COMMAND $<TARGET_FILE:kspin-mimo> --antennas 4 --users 4 --snr-db 10 --samples 3 --seed 2 --train-iterations 2
            --train-channels 4 --solve-iterations 20 --json)
  # A saved model for the size check below; model_round_trip.cmake saves and loads its own.
  set(mimo_model ${CMAKE_CURRENT_BINARY_DIR}/kspin_mimo_model.txt)
  add_test(NAME "mimo: kspin-mimo saves a trained model" COMMAND kspin-mimo --antennas 3 --users 3 --snr-db 10
           --samples 2 --methods kspin_learned --train-iterations 2 --train-channels 4 --steps 2 --save-model ${mimo_model})
  set_tests_properties("mimo: kspin-mimo saves a trained model" PROPERTIES FIXTURES_SETUP mimo_model)
  add_test(NAME "mimo: kspin-mimo loads the saved model: the same sum-rate"
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kspin-mimo>
                   -DMODEL=${CMAKE_CURRENT_BINARY_DIR}/kspin_mimo_round_trip.txt
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/model_round_trip.cmake)
  # Ctrl-C (SIGINT after 2 s of a comparison of about a minute; its channels are drawn in
  # milliseconds, so the signal lands among the solves): the figures over the channels solved so
  # far, "interrupted": true, exit 130 (timeout --foreground: one signal, see tests/maxcut).
  find_program(KSPIN_TIMEOUT timeout)
  if(KSPIN_TIMEOUT)
    kspin_cli_test("mimo: kspin-mimo stops at the next channel on SIGINT" 130
      "interrupted: kspin_solve [1-9][0-9]*/5000 channels solved\n.*\"kspin_solve\": \\{\"sum_rate\": [0-9.]+, \"time_s\": [0-9.e-]+, \"channels\": [1-9][0-9]*\\}\\}, \"interrupted\": true\\}"
      COMMAND ${KSPIN_TIMEOUT} --foreground --preserve-status -s INT 2 $<TARGET_FILE:kspin-mimo> --antennas 8 --users 8
              --snr-db 10 --samples 5000 --methods kspin_solve --solve-iterations 1000 --json)
  endif()
  # Bad arguments: exit code 2 (or the optional 4th argument: 1 for a file that cannot be read)
  # and a message on stderr (tests/mimo/cli_check.cmake checks both).
  function(kspin_mimo_cli_error name arguments message)
    set(code 2)
    if(ARGC GREATER 3)
      set(code ${ARGV3})
    endif()
    add_test(NAME "mimo: kspin-mimo rejects ${name}"
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kspin-mimo> "-DARGUMENTS=${arguments}"
              "-DMESSAGE=${message}" -DEXPECT_CODE=${code} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake)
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
                       "cannot open '/nonexistent/m.txt'" 1)
  kspin_mimo_cli_error("a model for another size" "--antennas 4 --users 4 --snr-db 10 --samples 1 --methods kspin_learned --load-model ${mimo_model}"
                       "is for N = 3, M = 3, not N = 4, M = 4")
  set_tests_properties("mimo: kspin-mimo rejects a model for another size" PROPERTIES FIXTURES_REQUIRED mimo_model)
  # Model options that would do nothing (a CLI probe's finding: they were ignored without a word)
  kspin_mimo_cli_error("--save-model without kspin_learned"
                       "--antennas 3 --users 3 --snr-db 10 --samples 1 --methods mmse --save-model ${CMAKE_CURRENT_BINARY_DIR}/unused.txt"
                       "load_model and save_model apply to kspin_learned, which methods leave out")
  kspin_mimo_cli_error("--load-model with --save-model"
                       "--antennas 3 --users 3 --snr-db 10 --samples 1 --methods kspin_learned --load-model ${mimo_model} --save-model ${CMAKE_CURRENT_BINARY_DIR}/copy.txt"
                       "load_model and save_model exclude each other")
  kspin_mimo_cli_error("--steps with --load-model"
                       "--antennas 3 --users 3 --snr-db 10 --samples 1 --methods kspin_learned --load-model ${mimo_model} --steps 6"
                       "--steps sets the training, which --load-model skips")
  set_tests_properties("mimo: kspin-mimo rejects --load-model with --save-model" "mimo: kspin-mimo rejects --steps with --load-model"
                       PROPERTIES FIXTURES_REQUIRED mimo_model)
  if(NOT KSPIN_WITH_NLOPT)
    kspin_mimo_cli_error("slsqp without NLopt" "--antennas 4 --users 4 --snr-db 10 --samples 2 --methods mrt,slsqp"
                         "slsqp needs kspin built with NLopt \\(KSPIN_WITH_NLOPT\\)")
  endif()
endif()
