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
option(SALIENT_PYTHON "Build the Python module in bindings/python (position-independent libraries)" OFF)
if(SALIENT_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
option(SALIENT_WASM "Build only salient::decoder and the WebAssembly decoder of web/ (emcmake)" OFF)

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

# The WebAssembly decoder needs none of the packages below: the decoder target depends on none.
# It builds without exceptions or RTTI (docs/style.md: the decoder path never throws).
# SALIENT_WASM_SIMD lets the compiler use WebAssembly's 128-bit SIMD: off, as measured on a
# 200k-vertex sphere in Node 20 it decoded in the same CPU time (1.04-1.08 s either way), and
# on the 1M-vertex sphere 15% slower (best of seven, alternating with the default build); the
# package would be 78 KB gzipped against 73 KB (issue 11 asks for at most 80).
if(SALIENT_WASM)
  option(SALIENT_WASM_SIMD "WebAssembly decoder with -msimd128" OFF)
  add_compile_options(-fno-exceptions -fno-rtti)
  # Post-MVP features every engine of 2021 on has (Chrome 75, Firefox 79, Safari 15, Node 16):
  # bulk memory makes memset and memcpy one instruction each (without it, memset ran as a
  # WASM loop, 9% of a 1M-vertex decode's profile, zero-filling the big arrays); saturating
  # float-to-int and sign extension are single instructions instead of checked sequences.
  # Compile and link both: the link picks the matching libc.
  add_compile_options(-mbulk-memory -mnontrapping-fptoint -msign-ext)
  add_link_options(-mbulk-memory -mnontrapping-fptoint -msign-ext)
  if(SALIENT_WASM_SIMD)
    add_compile_options(-msimd128)
  endif()
  add_subdirectory(src)
  add_subdirectory(web/wasm)
  return()
endif()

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
if(SALIENT_PYTHON)
  add_subdirectory(bindings/python)
endif()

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
