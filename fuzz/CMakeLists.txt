# libFuzzer targets (clang only; scripts/fuzz.sh builds and runs them). The whole project is
# compiled with -fsanitize=fuzzer-no-link,address,undefined by the top-level CMakeLists when
# SALIENT_FUZZ is on, so coverage reaches into the libraries.
foreach(target decode_fuzzer read_fuzzer encode_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE salient::salient)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
