add_executable(kspin-demo demo/kspin_demo.cpp)
target_link_libraries(kspin-demo PRIVATE kspin::kspin kspin_warnings)
if(KSPIN_INSTALL)
  install(TARGETS kspin-demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

add_executable(kspin-quickstart quickstart/quickstart.cpp)
target_link_libraries(kspin-quickstart PRIVATE kspin::kspin kspin_warnings)

add_executable(kspin-maxcut maxcut/kspin_maxcut.cpp)
target_link_libraries(kspin-maxcut PRIVATE kspin::kspin kspin_warnings)
if(KSPIN_INSTALL)
  install(TARGETS kspin-maxcut RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Massive-MIMO beamforming (App. F): every method side by side; the SLSQP baseline needs NLopt.
find_package(NLopt REQUIRED)
add_executable(kspin-mimo mimo/kspin_mimo.cpp)
target_link_libraries(kspin-mimo PRIVATE kspin::kspin kspin_warnings NLopt::nlopt)
add_executable(kspin-rl rl/kspin_rl.cpp)
target_link_libraries(kspin-rl PRIVATE kspin::kspin kspin_warnings)
