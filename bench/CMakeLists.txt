# Benchmarks (Google Benchmark); the comparison scripts beside them run the competitor too.
