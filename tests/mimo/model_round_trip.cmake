# kspin-mimo's trained model, saved by one run and loaded by the next: the loading run must print
# the saving run's kspin_learned sum-rate to the last digit on the same channels (the same seed).
# A loader that trained afresh instead (the default 30 iterations) prints another figure.
#   cmake -DPROGRAM=kspin-mimo -DMODEL=FILE -P model_round_trip.cmake
set(common --antennas 3 --users 3 --snr-db 10 --samples 2 --seed 1 --json)
file(REMOVE ${MODEL})
execute_process(COMMAND ${PROGRAM} ${common} --methods kspin_learned --train-iterations 2 --train-channels 4 --steps 2
                        --save-model ${MODEL}
                RESULT_VARIABLE code OUTPUT_VARIABLE saving ERROR_VARIABLE err)
if(NOT code EQUAL 0 OR NOT EXISTS ${MODEL})
  message(FATAL_ERROR "the saving run failed (exit ${code}):\n${saving}\n${err}")
endif()
execute_process(COMMAND ${PROGRAM} ${common} --methods mmse,kspin_learned --load-model ${MODEL}
                RESULT_VARIABLE code OUTPUT_VARIABLE loading ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "the loading run failed (exit ${code}):\n${loading}\n${err}")
endif()
set(rate_pattern "\"kspin_learned\": {\"sum_rate\": ([0-9.e+-]+),")
if(NOT saving MATCHES "${rate_pattern}")
  message(FATAL_ERROR "no kspin_learned sum_rate in the saving run's JSON:\n${saving}")
endif()
set(saved_rate ${CMAKE_MATCH_1})
if(NOT loading MATCHES "${rate_pattern}")
  message(FATAL_ERROR "no kspin_learned sum_rate in the loading run's JSON:\n${loading}")
endif()
if(NOT CMAKE_MATCH_1 STREQUAL saved_rate)
  message(FATAL_ERROR "the loaded model gives sum_rate ${CMAKE_MATCH_1}, the saved one gave ${saved_rate}")
endif()
message(STATUS "saved and loaded: sum_rate ${saved_rate}")
