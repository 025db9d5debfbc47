// Time of salient::evaluate (include/salient/metrics.h) on generated spheres: an original of
// about 100k vertices against a coarser one of about 50k, with the default options (100k area
// samples per surface plus every vertex, 10 views of 256×256).
//
//   build/bench/eval_bench
//   build/bench/eval_bench --benchmark_filter=Geometry     distances and colours only (views 0)
//
// Counters: "queries/s" counts closest-point queries (samples and vertices of both surfaces) per
// second of wall time; "rays/s" the rays of both meshes' views.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <string>

#include "salient/metrics.h"
#include "salient/samples.h"

namespace {

const salient::Mesh& sphere(size_t vertices) {
  static std::map<size_t, salient::Mesh> cache;
  auto it = cache.find(vertices);
  if (it == cache.end())
    it = cache.emplace(vertices, salient::make_sample(salient::SampleKind::kSphere, vertices)).first;
  return it->second;
}

void run(benchmark::State& state, int views) {
  const salient::Mesh& a = sphere(static_cast<size_t>(state.range(0)));
  const salient::Mesh& b = sphere(static_cast<size_t>(state.range(1)));
  salient::EvalOptions options;
  options.views = views;
  double hausdorff = 0;
  for (auto _ : state) {
    salient::Expected<salient::EvalResult> r = salient::evaluate(a, b, options);
    if (!r) {
      state.SkipWithError(r.status().to_string().c_str());
      return;
    }
    // No benchmark::DoNotOptimize on the double: with GCC its "+m,r" constraint can clobber
    // floating-point values (google/benchmark#903), and evaluate() cannot be elided anyway.
    hausdorff = r->hausdorff;
  }
  const double queries =
      2.0 * static_cast<double>(options.samples) + static_cast<double>(a.vertex_count() + b.vertex_count());
  const double rays = 2.0 * views * options.image_size * options.image_size;
  state.counters["queries/s"] = benchmark::Counter(queries, benchmark::Counter::kIsIterationInvariantRate);
  if (views > 0) state.counters["rays/s"] = benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["hausdorff_ppm"] = hausdorff * 1e6;  // of the bounding-box diagonal
}

void BM_Eval(benchmark::State& state) { run(state, 10); }
void BM_EvalGeometry(benchmark::State& state) { run(state, 0); }

BENCHMARK(BM_Eval)->Args({100000, 50000})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EvalGeometry)->Args({100000, 50000})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
