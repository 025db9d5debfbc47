# Benchmarks (Google Benchmark); the comparison scripts beside them run the competitor too.
# None of these is a test: nothing here is timed under CTest.
add_executable(codec_bench codec_bench.cpp)
target_link_libraries(codec_bench PRIVATE salient::salient benchmark::benchmark)
add_executable(eval_bench eval_bench.cpp)
target_link_libraries(eval_bench PRIVATE salient::salient benchmark::benchmark)
# A generated scalar field (heat from a hot and a cold patch) on a shared mesh, for rd_claim.sh.
add_executable(heat_field heat_field.cpp)
target_link_libraries(heat_field PRIVATE salient::salient)
