# Tests of include/kspin/tnco/ and of kspin-tnco.
kspin_test_executable(kspin_tnco_tests PREFIX tnco BATCH 8 SOURCES
  test_network.cpp
  test_cost.cpp
  test_greedy.cpp
  test_kspin_order.cpp)
