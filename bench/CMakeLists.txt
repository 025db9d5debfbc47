# Benchmarks (Google Benchmark); the comparison scripts beside them run the competitor too.
# None of these is a test: nothing here is timed under CTest.
add_executable(codec_bench codec_bench.cpp)
target_link_libraries(codec_bench PRIVATE salient::salient benchmark::benchmark)
add_executable(eval_bench eval_bench.cpp)
target_link_libraries(eval_bench PRIVATE salient::salient benchmark::benchmark)
