# The fuzz targets of kspin's readers (targets.hpp). Every build replays corpus/<target>/ through
# its target (kspin_fuzz_replay, one ctest per target), so each finding, once saved there, is
# checked on every run. With -DKSPIN_FUZZ=ON and clang (CMAKE_CXX_COMPILER=clang++) kspin_fuzz is
# the libFuzzer binary for campaigns (bench/fuzz_campaign.sh).
set(kspin_fuzz_targets maxcut_targets.cpp tnco_targets.cpp rl_targets.cpp)
set(kspin_fuzz_target_names gset edge_list partition qubo_orlib qubo_mqlib qubo_qbsolv qubo_coo assignment einsum
    cotengra_json rlsolver linear_path ssa_path qsim npy sliced_plan rl_config_ppo rl_config_ddpg rl_checkpoint_ppo
    rl_checkpoint_ddpg rl_evaluations rl_result)
# The MuJoCo adapter's targets (mujoco_targets.cpp) where the adapter is built.
if(TARGET kspin_mujoco_adapter)
  list(APPEND kspin_fuzz_targets mujoco_targets.cpp)
  list(APPEND kspin_fuzz_target_names mujoco_task_choice mujoco_config)
endif()

add_executable(kspin_fuzz_replay replay.cpp ${kspin_fuzz_targets})
target_link_libraries(kspin_fuzz_replay PRIVATE kspin::kspin kspin_warnings)
if(TARGET kspin_mujoco_adapter)
  target_link_libraries(kspin_fuzz_replay PRIVATE kspin_mujoco_adapter)
  target_compile_definitions(kspin_fuzz_replay PRIVATE KSPIN_FUZZ_MUJOCO=1)
endif()
if(KSPIN_UNITY_TESTS)
  set_target_properties(kspin_fuzz_replay PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()

# Each file's outcome (parsed, or refused with a part of the message) is expected.txt's.
foreach(target IN LISTS kspin_fuzz_target_names)
  add_test(NAME "fuzz-corpus: ${target}"
           COMMAND kspin_fuzz_replay --expect ${CMAKE_CURRENT_SOURCE_DIR}/expected.txt ${target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
endforeach()
# The expectations are checked: a file refused where expected.txt says parsed fails, as does a
# file without a line there.
set(fuzz_scratch ${CMAKE_CURRENT_BINARY_DIR}/expect-check)
file(MAKE_DIRECTORY ${fuzz_scratch})
file(WRITE ${fuzz_scratch}/wrong.txt "gset/nan-weight.txt parsed\n")
kspin_cli_test("fuzz-corpus: a file whose outcome is not the manifest's fails" 1
  "nan-weight.txt: refused \\(kspin: fuzz:2: weight 'nan' is not a finite number\\), but .*wrong.txt expects parsed"
  COMMAND $<TARGET_FILE:kspin_fuzz_replay> --expect ${fuzz_scratch}/wrong.txt gset ${CMAKE_CURRENT_SOURCE_DIR}/corpus/gset/nan-weight.txt)
kspin_cli_test("fuzz-corpus: a file without a line in the manifest fails" 1
  "wrong.txt has no line for gset/valid-path.txt \\(it was parsed\\)"
  COMMAND $<TARGET_FILE:kspin_fuzz_replay> --expect ${fuzz_scratch}/wrong.txt gset ${CMAKE_CURRENT_SOURCE_DIR}/corpus/gset/valid-path.txt)

option(KSPIN_FUZZ "Build the libFuzzer binary kspin_fuzz (clang: -fsanitize=fuzzer,address,undefined)" OFF)
if(KSPIN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KSPIN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_executable(kspin_fuzz libfuzzer.cpp ${kspin_fuzz_targets})
  target_link_libraries(kspin_fuzz PRIVATE kspin::kspin)
  if(TARGET kspin_mujoco_adapter)
    target_link_libraries(kspin_fuzz PRIVATE kspin_mujoco_adapter)
    target_compile_definitions(kspin_fuzz PRIVATE KSPIN_FUZZ_MUJOCO=1)
  endif()
  target_compile_options(kspin_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)
  target_link_options(kspin_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
