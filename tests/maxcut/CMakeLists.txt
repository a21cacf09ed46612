# Tests of include/kspin/maxcut/ and of kspin-maxcut.
kspin_test_executable(kspin_maxcut_tests PREFIX maxcut SOURCES
  test_graph_io.cpp
  test_cut.cpp
  test_search.cpp
  test_replica.cpp
  test_solver.cpp
  test_reduction.cpp
  test_elite.cpp)

# The Max-Cut command line on the embedded Petersen graph (its maximum cut is 12).
if(KSPIN_BUILD_EXAMPLES)
  set(MAXCUT_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
  kspin_cli_test("maxcut-cli: solves the Petersen graph with --json" 0
    "\\{\"instance\": \"petersen\", \"n\": 10, \"m\": 15, \"cut\": 12, \"time_s\": [0-9.e-]+, .*\"seed\": 7.*\"kernel_n\": 10, \"kernel_m\": 15, \"tabu_descent\": false, \"status\": \"iteration_limit\"\\}"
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
  kspin_cli_test("maxcut-cli: rejects a negative --tabu-descent-below" 2
    "kspin-maxcut: --tabu-descent-below must lie in \\[0, [0-9]+\\], got -1"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --tabu-descent-below -1)
  kspin_cli_test("maxcut-cli: --tabu-descent-below 0 solves the Petersen graph" 0 "cut 12 "
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --time-limit 5 --move-limit 2000 --tabu-descent-below 0)
  # A file that cannot be opened or written is an I/O failure (exit 1), not bad input (exit 2).
  kspin_cli_test("maxcut-cli: rejects a missing file" 1 "kspin-maxcut: kspin: /nonexistent.txt: cannot open"
    COMMAND $<TARGET_FILE:kspin-maxcut> /nonexistent.txt)
  kspin_cli_test("maxcut-cli: a --solution that cannot be written exits 1" 1
    "kspin-maxcut: kspin: [^\n]*/no-such-folder/petersen.partition: cannot open the file for writing"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --quiet --time-limit 5 --move-limit 200
            --solution ${CMAKE_CURRENT_BINARY_DIR}/no-such-folder/petersen.partition)
endif()
