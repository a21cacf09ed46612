# The programs. Each is installed by `cmake --install` (into <prefix>/bin).
set(kspin_programs kspin-demo kspin-maxcut kspin-mimo kspin-rl kspin-tnco)

add_executable(kspin-demo demo/kspin_demo.cpp)
target_link_libraries(kspin-demo PRIVATE kspin::kspin kspin_warnings)

add_executable(kspin-quickstart quickstart/quickstart.cpp)  # the README's example, not installed
target_link_libraries(kspin-quickstart PRIVATE kspin::kspin kspin_warnings)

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

# Tensor-network contraction ordering (App. E).
add_executable(kspin-tnco tnco/kspin_tnco.cpp)
target_link_libraries(kspin-tnco PRIVATE kspin::kspin kspin_warnings)

if(KSPIN_INSTALL)
  install(TARGETS ${kspin_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
