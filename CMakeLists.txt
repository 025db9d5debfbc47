cmake_minimum_required(VERSION 3.22)
project(salient VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SALIENT_BUILD_TESTS "Build the tests" ON)
option(SALIENT_BUILD_BENCH "Build the benchmarks" ON)
option(SALIENT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SALIENT_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)

if(SALIENT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SALIENT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# Contexts are derived in IEEE double arithmetic (docs/FORMAT.md §5): encoder and decoder must
# round identically, so no fused multiply-add contraction and no fast-math, on any compiler.
add_compile_options(-ffp-contract=off -fno-fast-math)

find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json REQUIRED)
# Eigen (header only) for the 3x3 symmetric eigen-decompositions of the curvature tensors.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Metrics (src/metrics): Embree 3 for closest points and ray casting, TBB for parallel loops,
# stb_image_write (header only) for PNG views.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)
# meshoptimizer's simplifier draws the reference line of `salient rd` (src/rd/reference.cpp).
find_package(meshoptimizer REQUIRED)

add_subdirectory(src)
add_subdirectory(tools/salient)

if(SALIENT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SALIENT_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SALIENT_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
