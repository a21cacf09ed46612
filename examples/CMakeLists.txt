# The programs. Each is installed by `cmake --install` (into <prefix>/bin).
set(kspin_programs kspin-demo kspin-maxcut kspin-mimo kspin-rl kspin-tnco)

add_executable(kspin-demo demo/kspin_demo.cpp)
target_link_libraries(kspin-demo PRIVATE kspin::kspin kspin_warnings)

# The README's snippets, one per family, run in turn (not installed): one unity translation unit,
# built without optimization: it shows that the snippets compile and run, not their speed (this
# unit alone: 107 s to compile at -O0, 135 s at -O2, on the 2-core CI machine).
add_executable(kspin-quickstart quickstart/main.cpp quickstart/engine.cpp quickstart/maxcut.cpp quickstart/qubo.cpp quickstart/tnco.cpp quickstart/contract.cpp
               quickstart/rl.cpp quickstart/mimo.cpp)
target_link_libraries(kspin-quickstart PRIVATE kspin::kspin kspin_warnings)
set_target_properties(kspin-quickstart PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kspin-quickstart PRIVATE -O0)
endif()

add_executable(kspin-maxcut maxcut/kspin_maxcut.cpp)
target_link_libraries(kspin-maxcut PRIVATE kspin::kspin kspin_warnings)

# Massive-MIMO beamforming (App. F): every method side by side; the SLSQP baseline needs NLopt.
add_executable(kspin-mimo mimo/kspin_mimo.cpp)
if(KSPIN_WITH_NLOPT)
  target_link_libraries(kspin-mimo PRIVATE kspin::slsqp kspin_warnings)
else()
  target_link_libraries(kspin-mimo PRIVATE kspin::kspin kspin_warnings)
endif()

add_executable(kspin-rl rl/kspin_rl.cpp)
target_link_libraries(kspin-rl PRIVATE kspin::kspin kspin_warnings)

# The MuJoCo adapter example (examples/mujoco/): the six Gymnasium v4 locomotion tasks and your
# own MJCF models through MuJoCo 2.2's C API; its train command is kspin-rl's (kspin/rl/algo/train_program.hpp).
if(KSPIN_WITH_MUJOCO)
  add_executable(kspin-mujoco mujoco/kspin_mujoco.cpp)
  target_link_libraries(kspin-mujoco PRIVATE kspin_mujoco_adapter kspin_warnings)
  list(APPEND kspin_programs kspin-mujoco)
endif()

# Tensor-network contraction ordering (App. E).
add_executable(kspin-tnco tnco/kspin_tnco.cpp)
target_link_libraries(kspin-tnco PRIVATE kspin::kspin kspin_warnings)

# Work over MPI ranks (kspin/core/mpi.hpp) when MPI is there: seed sweeps (kspin-rl, kspin-mujoco),
# search portfolios (kspin-maxcut) and the slices of a contraction (kspin-tnco --contract).
foreach(program kspin-rl kspin-mujoco kspin-maxcut kspin-tnco)
  if(TARGET ${program})
    if(KSPIN_WITH_MPI)
      target_link_libraries(${program} PRIVATE MPI::MPI_CXX)
      target_compile_definitions(${program} PRIVATE KSPIN_WITH_MPI=1)
    endif()
  endif()
endforeach()

if(KSPIN_INSTALL)
  install(TARGETS ${kspin_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
