# Tests of include/kspin/maxcut/ and of kspin-maxcut.
kspin_test_executable(kspin_maxcut_tests PREFIX maxcut SOURCES
  test_graph_io.cpp
  test_cut.cpp
  test_search.cpp
  test_replica.cpp
  test_solver.cpp
  test_reduction.cpp
  test_elite.cpp
  test_qubo.cpp
  test_qubo_io.cpp
  test_qubo_generators.cpp
  test_dense_cut.cpp
  test_dense_integer.cpp)

kspin_compile_fail_test(qubo_callback_with_wrong_hook qubo_callback_with_wrong_hook.cpp
  "a solve_qubo callback needs at least one of")

# The Max-Cut command line on the embedded Petersen graph (its maximum cut is 12).
if(KSPIN_BUILD_EXAMPLES)
  set(MAXCUT_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
  kspin_cli_test("maxcut-cli: solves the Petersen graph with --json" 0
    "\\{\"instance\": \"petersen\", \"n\": 10, \"m\": 15, \"cut\": 12, \"time_s\": [0-9.e-]+, .*\"seed\": 7.*\"kernel_n\": 10, \"kernel_m\": 15, \"tabu_descent\": false, \"path\": \"sparse\", \"dense_integer\": false, \"exchanges\": 0, \"status\": \"iteration_limit\", \"interrupted\": false\\}"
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
  # Finite weights whose sum overflows: refused, both to solve and to evaluate (it printed "cut inf")
  kspin_cli_test("maxcut-cli: weights whose sum overflows are refused" 2
    "kspin-maxcut: kspin: symmetric_adjacency: the weights' absolute sum exceeds 1e307 at edges\\[0\\]"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/overflowing-weights.txt --time-limit 0.1)
  kspin_cli_test("maxcut-cli: --evaluate refuses weights whose sum overflows" 2 "the weights' absolute sum exceeds 1e307"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/overflowing-weights.txt --evaluate ${MAXCUT_DATA}/short.partition)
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
  # QUBOs (kspin/maxcut/qubo_io.hpp): data/ten.qubo has minimum -13 and maximum 65 (brute force
  # over 2^10), and the second problem of data/two.orlib (the same numbers as x'Qx) maximum 87.
  kspin_cli_test("maxcut-cli: minimizes a qbsolv .qubo file with --json" 0
    "\\{\"instance\": \"ten\", \"format\": \"qubo\", \"n\": 10, \"couplings\": 18, \"sense\": \"minimize\", \"objective\": -13, \"time_s\": [0-9.e-]+, \"time_to_best_s\": [0-9.e-]+, \"seed\": 3, .*\"status\": \"iteration_limit\", \"interrupted\": false\\}"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/ten.qubo --json --seed 3 --time-limit 5 --move-limit 2000)
  kspin_cli_test("maxcut-cli: --sense max maximizes it" 0 "best objective [0-9-]+ at .*objective 65 \\(maximize; best found at"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/ten.qubo --sense max --time-limit 5 --move-limit 2000)
  kspin_cli_test("maxcut-cli: the second problem of an OR-Library file" 0
    "\"instance\": \"two#2\", \"format\": \"orlib\", \"n\": 10, \"couplings\": 18, \"sense\": \"maximize\", \"objective\": 87,"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/two.orlib --format orlib --problem 2 --json --quiet --move-limit 2000)
  kspin_cli_test("maxcut-cli: a QUBO --solution then --evaluate recounts the objective" 0 "objective -13 "
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/ten.qubo --time-limit 5 --move-limit 2000
            --solution ${CMAKE_CURRENT_BINARY_DIR}/ten.solution
    THEN $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/ten.qubo --evaluate ${CMAKE_CURRENT_BINARY_DIR}/ten.solution
    THEN_REGEX "^objective -13\n$")
  kspin_cli_test("maxcut-cli: a QUBO file read as another format names the line" 2
    "kspin-maxcut: kspin: [^\n]*ten.qubo:1: the header must be \"n m\" \\(2 numbers\\), found [0-9]+ tokens"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/ten.qubo --format mqlib)
  kspin_cli_test("maxcut-cli: --problem beyond the file's problems" 2 "two.orlib:1: the file holds 2 problems; problem 3"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/two.orlib --format orlib --problem 3)
  # Palubeckis's generator (kspin/maxcut/qubo_generators.hpp): 12:100:31000 has maximum 508 and 65
  # couplings, 14:50:5 maximum 982 (brute force over 2^12 and 2^14, by a separate script).
  kspin_cli_test("maxcut-cli: --palubeckis solves a generated QUBO on the dense path" 0
    "\\{\"instance\": \"palubeckis:12:100:31000\", \"format\": \"palubeckis\", \"n\": 12, \"couplings\": 65, \"sense\": \"maximize\", \"objective\": 508, .*\"path\": \"dense\", \"dense_integer\": true, \"start\": \"random\", \"exchanges\": 0, \"status\": \"iteration_limit\", \"interrupted\": false\\}"
    COMMAND $<TARGET_FILE:kspin-maxcut> --palubeckis 12:100:31000 --json --time-limit 5 --move-limit 3000)
  kspin_cli_test("maxcut-cli: --write-problem writes what --format mqlib reads back" 0 "objective 982 "
    COMMAND $<TARGET_FILE:kspin-maxcut> --palubeckis 14:50:5 --time-limit 5 --move-limit 3000 --path sparse
            --write-problem ${CMAKE_CURRENT_BINARY_DIR}/palubeckis14.mqlib --solution ${CMAKE_CURRENT_BINARY_DIR}/palubeckis14.x
    THEN $<TARGET_FILE:kspin-maxcut> ${CMAKE_CURRENT_BINARY_DIR}/palubeckis14.mqlib --format mqlib
            --evaluate ${CMAKE_CURRENT_BINARY_DIR}/palubeckis14.x
    THEN_REGEX "^objective 982\n$")
  kspin_cli_test("maxcut-cli: a published Palubeckis instance carries its best known value" 0
    "\"instance\": \"p3000.1\", .*\"best_known\": 3931583, \"objective\": [0-9]+"
    COMMAND $<TARGET_FILE:kspin-maxcut> --palubeckis p3000.1 --json --time-limit 5 --move-limit 1)
  kspin_cli_test("maxcut-cli: a bad --palubeckis is refused" 2
    "kspin-maxcut: --palubeckis must be a published instance \\(p3000.1 .. p7000.3\\) or N:DENSITY:SEED, got 'p9000.1'"
    COMMAND $<TARGET_FILE:kspin-maxcut> --palubeckis p9000.1)
  kspin_cli_test("maxcut-cli: a --palubeckis density above 100 is refused" 2
    "kspin-maxcut: --palubeckis DENSITY must lie in \\[0, 100\\], got 101"
    COMMAND $<TARGET_FILE:kspin-maxcut> --palubeckis 10:101:5)
  kspin_cli_test("maxcut-cli: --palubeckis with a FILE is refused" 2 "kspin-maxcut: --palubeckis replaces FILE"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/ten.qubo --palubeckis 10:50:5)
  kspin_cli_test("maxcut-cli: a bad --path is refused" 2 "kspin-maxcut: --path must be auto, sparse or dense, got 'fast'"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --path fast)
  kspin_cli_test("maxcut-cli: --path dense solves the Petersen graph" 0
    "\"cut\": 12, .*\"path\": \"dense\", \"dense_integer\": true"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --json --path dense --time-limit 5 --move-limit 2000)
  kspin_cli_test("maxcut-cli: --no-dense-integer keeps the dense path on floats" 0
    "\"cut\": 12, .*\"path\": \"dense\", \"dense_integer\": false"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --json --path dense --no-dense-integer
            --time-limit 5 --move-limit 2000)
  kspin_cli_test("maxcut-cli: --sense on a graph is refused" 2 "kspin-maxcut: --sense applies to QUBO formats only"
    COMMAND $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt --sense max)
  # Ctrl-C (SIGINT after 1 s of a 60 s run) gives back the best cut, status interrupted, exit 130
  # (SIGTERM: 143).
  # --foreground: without it, timeout signals the program and then its whole process group, two
  # SIGINTs, and a second one ends a kspin program at once by design (kspin/core/interrupt.hpp).
  find_program(KSPIN_TIMEOUT timeout)
  if(KSPIN_TIMEOUT)
    kspin_cli_test("maxcut-cli: SIGINT gives back the best cut so far" 130
      "\"cut\": 12, .*\"status\": \"interrupted\", \"interrupted\": true\\}"
      COMMAND ${KSPIN_TIMEOUT} --foreground --preserve-status -s INT 1 $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt
              --time-limit 60 --json --quiet)
    kspin_cli_test("maxcut-cli: SIGTERM gives back the best cut so far, exit 143" 143
      "\"cut\": 12, .*\"status\": \"interrupted\", \"interrupted\": true\\}"
      COMMAND ${KSPIN_TIMEOUT} --foreground --preserve-status -s TERM 1 $<TARGET_FILE:kspin-maxcut> ${MAXCUT_DATA}/petersen.txt
              --time-limit 60 --json --quiet)
  endif()
  # A portfolio over 2 MPI ranks is the single process's 2 searches (tests/maxcut/mpi_portfolio_check.cmake).
  if(KSPIN_WITH_MPI)
    add_test(NAME "maxcut-cli: 2 MPI ranks give the cut and partition of 2 threads"
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kspin-maxcut> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
              -DGRAPH=${MAXCUT_DATA}/random60.txt "-DOPTIONS=--polish local --start random --trial-limit 4 --seed 4"
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi
              -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_portfolio_check.cmake)
    # Alone: oversubscribed ranks poll at full speed while they wait.
    set_tests_properties("maxcut-cli: 2 MPI ranks give the cut and partition of 2 threads" PROPERTIES RUN_SERIAL TRUE)
    # The ranks exchange their best partitions during the search (tests/maxcut/mpi_exchange_check.cmake).
    add_test(NAME "maxcut-cli: 2 MPI ranks exchange their best partitions"
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kspin-maxcut> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
              -DGRAPH=${MAXCUT_DATA}/random60.txt -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi-exchange
              -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_exchange_check.cmake)
    set_tests_properties("maxcut-cli: 2 MPI ranks exchange their best partitions" PROPERTIES RUN_SERIAL TRUE)
  endif()
endif()
