# A project outside the kspin tree that finds an installed kspin with find_package().
cmake_minimum_required(VERSION 3.20)
project(kspin_consumer LANGUAGES CXX)

find_package(kspin 0.1 REQUIRED)

add_executable(kspin_consumer main.cpp all_headers.cpp)
target_link_libraries(kspin_consumer PRIVATE kspin::kspin)
