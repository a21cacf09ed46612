# kspin_bench and kspin_rl_bench need Google Benchmark; the table programs below do not.
find_package(benchmark 1.7 QUIET)
if(benchmark_FOUND)
  add_executable(kspin_bench kspin_bench.cpp)
  target_link_libraries(kspin_bench PRIVATE kspin::kspin kspin_warnings benchmark::benchmark)
  add_executable(kspin_rl_bench rl_bench.cpp)
  target_link_libraries(kspin_rl_bench PRIVATE kspin::kspin kspin_warnings benchmark::benchmark)
  target_compile_definitions(kspin_rl_bench PRIVATE KSPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "kspin: Google Benchmark not found (Debian: libbenchmark-dev); kspin_bench and kspin_rl_bench are "
                 "not built, the other benchmark programs are")
endif()

# The paper's Table 12 grid for the MIMO beamformers (markdown table on stdout); SLSQP only with NLopt.
add_executable(mimo_table mimo_table.cpp)
if(KSPIN_WITH_NLOPT)
  target_link_libraries(mimo_table PRIVATE kspin::slsqp kspin_warnings)
else()
  target_link_libraries(mimo_table PRIVATE kspin::kspin kspin_warnings)
endif()

# Contraction ordering (issue 10): the speed table; bench/tnco_table.py makes the cost tables.
add_executable(tnco_speed tnco_speed.cpp)
target_link_libraries(tnco_speed PRIVATE kspin::kspin kspin_warnings)
target_compile_definitions(tnco_speed PRIVATE KSPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The MuJoCo adapter (examples/mujoco/mujoco_env.hpp): its cost over bare MuJoCo and its 2-thread
# scaling, table on stdout (mujoco_speed --smoke for CI); only when MuJoCo is there.
if(TARGET kspin_mujoco_adapter)
  add_executable(mujoco_speed mujoco_speed.cpp)
  target_link_libraries(mujoco_speed PRIVATE kspin_mujoco_adapter kspin_warnings)
  target_compile_definitions(mujoco_speed PRIVATE KSPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
