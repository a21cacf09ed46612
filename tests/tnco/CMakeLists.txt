# Tests of include/kspin/tnco/ and of kspin-tnco.
kspin_test_executable(kspin_tnco_tests PREFIX tnco SOURCES
  test_network.cpp
  test_cost.cpp
  test_greedy.cpp
  test_bisection.cpp
  test_partition.cpp
  test_tree.cpp
  test_contract.cpp
  test_einsum.cpp
  test_cotengra_json.cpp
  test_rlsolver.cpp
  test_generators.cpp
  test_path_io.cpp
  test_qsim.cpp
  test_kspin_order.cpp
  test_optimizer_paths.cpp
  test_find_path.cpp
  test_simplify.cpp
  test_slicing.cpp
  test_slice_finder.cpp
  test_plan_io.cpp
  test_executor.cpp
  test_npy_io.cpp)

# The contraction-ordering command line on small embedded networks.
if(KSPIN_BUILD_EXAMPLES)
  set(TNCO_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
  # A B C with dimensions 2 3 4 5, output a d: the optimum is (A B) first, F = 24 + 40.
  kspin_cli_test("tnco-cli: the optimum of a chain from an einsum file, as JSON" 0
    "\\{\"instance\": \"chain\", \"tensors\": 3, \"indices\": 4, \"log10_flops\": 1.806180, \"log10_opt_einsum_cost\": 2.107210, \"log2_width\": 3.322, .*\"method\": \"optimal\".*\"status\": \"completed\", \"interrupted\": false\\}"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/chain.einsum --json)
  # One tensor: no pairwise step, so F = 0 (its log10 is null in JSON, "F 0" in text) and the
  # width is the tensor's own, log2(2 * 3).
  kspin_cli_test("tnco-cli: a network of one tensor has a defined cost" 0
    "\"log10_flops\": null, .*\"log2_width\": 2.585, .*\"flops\": 0, .*\"status\": \"completed\""
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/one.einsum --json)
  kspin_cli_test("tnco-cli: a network of one tensor prints F 0 and its width" 0
    "\nF 0, width 2.6, at [0-9.]+ s\nF 0 \\(no pairwise step: the network is one tensor\\), width 2.6; optimal"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/one.einsum)
  kspin_cli_test("tnco-cli: prints each improvement then the final cost" 0
    "log10 F [0-9.]+, width [0-9.]+, at [0-9.]+ s\n.*log10 F [0-9.]+ \\(opt_einsum's cost: log10 [0-9.]+\\), width [0-9.]+; partition"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --method partition --trial-limit 4 --threads 2)
  kspin_cli_test("tnco-cli: --path then --evaluate recounts the same cost" 0 "log10 F 1.8573 "
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --method random-greedy --trial-limit 8 --seed 3
            --path ${CMAKE_CURRENT_BINARY_DIR}/k4.path
    THEN $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --evaluate ${CMAKE_CURRENT_BINARY_DIR}/k4.path
    THEN_REGEX "^log10 F 1.8573 \\(opt_einsum's cost: log10 2.1584\\), width 4.0\n$")
  # (small.qsim's 3-qubit amplitude simplifies to one scalar: line12's keeps pairwise steps)
  kspin_cli_test("tnco-cli: a qsim circuit becomes a simplified amplitude network" 0
    "^qsim amplitude network: 164 tensors, 196 indices; simplified to 31 tensors, 61 indices\n.*log10 F 4.0769 .*width 7.0; greedy"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/line12.qsim --bitstring 010011010110 --method greedy
    THEN $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/small.qsim --bitstring 101 --method greedy
    THEN_REGEX "simplified to 1 tensors, 0 indices\n.*F 0 \\(no pairwise step: the network is one tensor\\)")
  kspin_cli_test("tnco-cli: the tensor train's optimum, (N+1) log10 2" 0 "\"log10_flops\": 30.404030"
    COMMAND $<TARGET_FILE:kspin-tnco> --tensor-train 100 --method greedy --json)
  # Cut short, the partition search alone ends above greedy's optimum (log10 F 303.67 at 0.2 s
  # before find_path kept the better of the two); --method auto must give greedy's 301.3310.
  kspin_cli_test("tnco-cli: auto is never worse than greedy on a tensor train" 0 "^log10 F 301.3310 .*; partition,"
    COMMAND $<TARGET_FILE:kspin-tnco> --tensor-train 1000 --method auto --time-limit 0.2 --quiet)
  # (ring6's optimum, --method optimal: F = 48; the path written is recounted by --evaluate)
  kspin_cli_test("tnco-cli: the paper's K-spin formulation returns a valid path" 0
    "\"log10_flops\": 1.681241, .*\"flops\": 48, .*\"method\": \"kspin\".*\"trials\": 2, \"status\": \"iteration_limit\""
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --method kspin --trial-limit 2 --path ${CMAKE_CURRENT_BINARY_DIR}/ring6-kspin.path --json
    THEN $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --evaluate ${CMAKE_CURRENT_BINARY_DIR}/ring6-kspin.path
    THEN_REGEX "^log10 F 1.6812 .*, width 2.0\n")
  kspin_cli_test("tnco-cli: a malformed einsum file names its line" 2
    "kspin-tnco: kspin: [^\n]*bad.einsum:[0-9]+: "
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/bad.einsum)
  kspin_cli_test("tnco-cli: an asymmetric adjacency list is refused" 2 "asymmetric.txt:[0-9]+: "
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/asymmetric.txt)
  kspin_cli_test("tnco-cli: a path for another network is refused" 2 "bad.path: step 1 names position 3, outside the current list of 3"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --evaluate ${TNCO_DATA}/bad.path)
  kspin_cli_test("tnco-cli: rejects a bad argument" 2 "kspin-tnco: --method must be greedy, random-greedy, optimal, kspin, partition or auto, got 'best'"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --method best)
  kspin_cli_test("tnco-cli: the exact optimum refuses a large network" 2 "at most 16 tensors"
    COMMAND $<TARGET_FILE:kspin-tnco> --tensor-ring 40 --method optimal)
  # Slicing: K4's intermediates have up to 4 indices of 2; within 2^3.
  kspin_cli_test("tnco-cli: a plan within --max-width reports its slices" 0
    "\"log2_width\": [0-3]\\.000, .*\"sliced_indices\": \\[\"i[0-9]\".*\\], \"slices\": [0-9]+, \"slices_exact\": true, \"log10_flops_per_slice\": [0-9.]+, \"slicing_overhead\": [0-9.]+, \"max_log2_width\": 3.000"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --method greedy --max-width 3 --json)
  # ring6's plan for 3 slices or more names cotengra's indices (c and e: 4 slices of 18 multiply-adds,
  # 1.5 times the path's unsliced 48); --evaluate recounts it.
  kspin_cli_test("tnco-cli: --plan then --evaluate recounts the sliced plan" 0 "log10 F 1.8573 .*, width 1.0; 4 slices \\(c e\\), log10 F per slice 1.2553, overhead 1.500"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --method optimal --min-slices 3 --plan ${CMAKE_CURRENT_BINARY_DIR}/ring6.plan
    THEN $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --evaluate ${CMAKE_CURRENT_BINARY_DIR}/ring6.plan
    THEN_REGEX "^log10 F 1.8573 .*, width 1.0; 4 slices \\(c e\\), log10 F per slice 1.2553, overhead 1.500\n$")
  kspin_cli_test("tnco-cli: with a target the partition search gives 80% of its trials to sliced trials" 0
    "\"slicing_overhead\": [0-9.]+, \"time_s\": .*\"trials\": 1, \"sliced_trials\": 3, \"status\": \"iteration_limit\""
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --method partition --trial-limit 4 --min-slices 3 --json)
  kspin_cli_test("tnco-cli: --memory in bytes of --dtype and --min-slices" 0
    "\"log2_width\": 0.000, .*\"slices\": 64, .*\"max_log2_width\": 3.000"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --method greedy --memory 128 --dtype complex128 --min-slices 64 --json)
  kspin_cli_test("tnco-cli: a target below an input tensor exits 2 with the reason" 2
    "kspin-tnco: kspin: chain: input tensor 2 has log2 size 4.321928, above the target width 4.000000"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/chain.einsum --max-width 4)
  kspin_cli_test("tnco-cli: more --min-slices than the indices give exits 2" 2
    "min_slices 65 is more than the 64 slices of every sliceable index together"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --min-slices 65)
  kspin_cli_test("tnco-cli: a plan naming an unknown index is refused" 2
    "k4_unknown.plan:2: sliced index \"zz\" is not an index of the network"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --evaluate ${TNCO_DATA}/k4_unknown.plan)
  kspin_cli_test("tnco-cli: --dtype needs --memory" 2 "kspin-tnco: --dtype is for --memory"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --dtype float32)
  # --contract: small.qsim's amplitude <101|C|000> from the closed network and as the last of the
  # four amplitudes with qubits 0 and 2 open (the library's state-vector tests check the values).
  kspin_cli_test("tnco-cli: --contract prints a circuit's amplitude" 0
    "\"dtype\": \"complex128\", \"output_size\": 1, \"values\": \\[\\[0.33281971759095[0-9]*, -0.3203426201378[0-9]*\\]\\], .*\"contract_status\": \"completed\""
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/small.qsim --bitstring 101 --contract --dtype complex128 --json)
  kspin_cli_test("tnco-cli: --open-qubits gives the 2^k amplitudes" 0
    "\"output_size\": 4, \"values\": \\[\\[[^]]*\\], \\[[^]]*\\], \\[[^]]*\\], \\[0.33281971759095[0-9]*, -0.3203426201378[0-9]*\\]\\]"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/small.qsim --open-qubits 0,2 --contract --dtype complex128 --json)
  # A 12-qubit, depth-8 random circuit: the same amplitude unsliced and in 4 slices on 2 threads.
  kspin_cli_test("tnco-cli: a sliced contraction gives the unsliced amplitude" 0
    "\nvalue \\[-0.006046828127019[0-9]*, -0.006145743317449[0-9]*\\]\ncomplex128, 1 slices in "
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/line12.qsim --bitstring 010011010110 --method greedy --contract --dtype complex128 --quiet
    THEN $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/line12.qsim --bitstring 010011010110 --method greedy --max-width 6 --threads 2
         --contract --dtype complex128 --quiet
    THEN_REGEX "([2-9]|[1-9][0-9]+) slices \\(q[0-9.]+( q[0-9.]+)*\\).*\nvalue \\[-0.006046828127019[0-9]*, -0.006145743317449[0-9]*\\]\ncomplex128, ([2-9]|[1-9][0-9]+) slices in .* on 1 rank x 2 threads")
  kspin_cli_test("tnco-cli: --evaluate PLAN --contract contracts a saved plan" 0 "; 4 slices \\(c e\\)"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --method optimal --min-slices 3 --plan ${CMAKE_CURRENT_BINARY_DIR}/ring6-contract.plan --quiet
    THEN $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/ring6.json --evaluate ${CMAKE_CURRENT_BINARY_DIR}/ring6-contract.plan --contract --dtype float64 --json
    THEN_REGEX "\"values\": \\[-0.028591727310871354\\], .*\"slices_contracted\": 4,")
  # chain.einsum with its tensors from .npy files (float64, float32, complex128; made by numpy:
  # the expected values are numpy.einsum's, 90+45i first).
  kspin_cli_test("tnco-cli: --npy contracts the entries of .npy files" 0
    "\"values\": \\[\\[90, 45\\], \\[102, 51\\], \\[114, 57\\], \\[126, 63\\], \\[138, 69\\], \\[360, 180\\], \\[408, 204\\], \\[456, 228\\], \\[504, 252\\], \\[552, 276\\]\\]"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/chain.einsum --contract --npy ${TNCO_DATA}/chain-npy --dtype complex128 --json)
  kspin_cli_test("tnco-cli: --npy of the wrong shape exits 2" 2 "0.npy: the array has the shape \\(2, 3\\), tensor 0 of the network \\(2, 2, 2\\)"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/k4.txt --contract --npy ${TNCO_DATA}/chain-npy)
  kspin_cli_test("tnco-cli: a contraction beyond the machine's memory exits 2 before allocating" 2
    "contract: the plan needs about [0-9]+ bytes on 1 thread, above memory_limit_bytes [0-9]+"
    COMMAND $<TARGET_FILE:kspin-tnco> --tensor-ring 40 --method greedy --slice-outputs --max-width 10 --contract --quiet)
  kspin_cli_test("tnco-cli: a circuit is not contracted in a real dtype" 2 "--dtype float64 would drop the imaginary parts"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/small.qsim --contract --dtype float64)
  kspin_cli_test("tnco-cli: an open qubit outside the circuit exits 2" 2 "open qubit 3 outside \\[0, 3\\)"
    COMMAND $<TARGET_FILE:kspin-tnco> ${TNCO_DATA}/small.qsim --open-qubits 0,3)
  if(KSPIN_WITH_MPI)
    add_test(NAME "tnco-cli: 2 MPI ranks contract the slices of 2 threads, 4 ranks those of 4"
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kspin-tnco> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
              "-DARGUMENTS=${TNCO_DATA}/line12.qsim --method greedy --max-width 5 --dtype complex128"
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_contract_check.cmake)
    # Alone: oversubscribed ranks poll at full speed while they wait.
    set_tests_properties("tnco-cli: 2 MPI ranks contract the slices of 2 threads, 4 ranks those of 4" PROPERTIES RUN_SERIAL TRUE)
  endif()
  kspin_cli_test("tnco-cli: rejects a missing file" 1 "kspin-tnco: kspin: [^\n]*/nonexistent.json"
    COMMAND $<TARGET_FILE:kspin-tnco> /nonexistent.json)
  # Ctrl-C (SIGINT after 1 s of a 60 s partition search) gives back the best path, status
  # interrupted, exit 130.
  # --foreground: without it, timeout signals the program and then its whole process group, two
  # SIGINTs, and a second one ends a kspin program at once by design (kspin/core/interrupt.hpp).
  find_program(KSPIN_TIMEOUT timeout)
  if(KSPIN_TIMEOUT)
    kspin_cli_test("tnco-cli: SIGINT gives back the best path so far" 130
      "\"log10_flops\": [0-9.]+, .*\"status\": \"interrupted\", \"interrupted\": true"
      COMMAND ${KSPIN_TIMEOUT} --foreground --preserve-status -s INT 1 $<TARGET_FILE:kspin-tnco> --tensor-ring 300
              --method partition --time-limit 60 --json --quiet)
  endif()
endif()
