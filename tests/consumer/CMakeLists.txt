# A project outside salient that uses its installed CMake package (CTest's consumer_test).
cmake_minimum_required(VERSION 3.22)
project(salient_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(salient CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE salient::decoder)
