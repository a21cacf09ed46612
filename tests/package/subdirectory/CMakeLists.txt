# A parent project that vendors kspin with add_subdirectory(): only the library target comes
# with it (no tests, examples, benchmarks or install rules of kspin's own).
cmake_minimum_required(VERSION 3.20)
project(kspin_parent LANGUAGES CXX)

add_subdirectory(${KSPIN_SOURCE_DIR} kspin)
foreach(target kspin_core_tests kspin-demo kspin_bench)
  if(TARGET ${target})
    message(FATAL_ERROR "add_subdirectory(kspin) defined ${target}")
  endif()
endforeach()

add_executable(kspin_consumer ../main.cpp)
target_link_libraries(kspin_consumer PRIVATE kspin::kspin)
