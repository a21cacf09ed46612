find_package(benchmark 1.7 REQUIRED)

add_executable(kspin_bench kspin_bench.cpp)
target_link_libraries(kspin_bench PRIVATE kspin::kspin kspin_warnings benchmark::benchmark)

add_executable(kspin_rl_bench rl_bench.cpp)
target_link_libraries(kspin_rl_bench PRIVATE kspin::kspin kspin_warnings benchmark::benchmark)
