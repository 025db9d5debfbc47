// Encode and decode throughput of the codec on generated spheres (no files needed).
//
//   build/bench/codec_bench                       all benchmarks
//   build/bench/codec_bench --benchmark_filter=Decode
//
// Counters: "vertices/s" counts vertices of the input (encode) or of the decoded level of detail
// (decode); "bpv" is 8 × stream bytes / vertices of the full mesh.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/samples.h"

namespace {

constexpr int kPositionBits = 14;

const salient::Mesh& sphere(size_t vertices) {
  static std::map<size_t, salient::Mesh> cache;
  auto it = cache.find(vertices);
  if (it == cache.end()) it = cache.emplace(vertices, salient::make_sample(salient::SampleKind::kSphere, vertices)).first;
  return it->second;
}

salient::StreamParams params() {
  salient::StreamParams p;
  p.position_bits = kPositionBits;
  return p;
}

// The encoded sphere, or an empty vector if encoding failed (the benchmark then reports it).
const std::vector<uint8_t>& stream(size_t vertices, std::string* error) {
  static std::map<size_t, salient::Expected<salient::EncodeResult>> cache;
  auto it = cache.find(vertices);
  if (it == cache.end()) it = cache.emplace(vertices, salient::encode(sphere(vertices), params())).first;
  static const std::vector<uint8_t> empty;
  if (!it->second) {
    *error = it->second.status().to_string();
    return empty;
  }
  return it->second->bytes;
}

void set_rate_counters(benchmark::State& state, uint64_t vertices_per_iteration, uint64_t bytes, uint64_t full_vertices) {
  state.counters["vertices/s"] =
      benchmark::Counter(static_cast<double>(vertices_per_iteration), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bpv"] = 8.0 * static_cast<double>(bytes) / static_cast<double>(std::max<uint64_t>(1, full_vertices));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
}

void BM_Encode(benchmark::State& state) {
  const salient::Mesh& mesh = sphere(static_cast<size_t>(state.range(0)));
  const salient::StreamParams p = params();
  uint64_t bytes = 0;
  for (auto _ : state) {
    salient::Expected<salient::EncodeResult> r = salient::encode(mesh, p);
    if (!r) {
      state.SkipWithError(r.status().to_string().c_str());
      return;
    }
    bytes = r->bytes.size();
    benchmark::DoNotOptimize(r->bytes.data());
  }
  set_rate_counters(state, mesh.vertex_count(), bytes, mesh.vertex_count());
}

// Decodes the first range(1) percent of the stream of a sphere of range(0) vertices.
void BM_Decode(benchmark::State& state) {
  const size_t vertices = static_cast<size_t>(state.range(0));
  std::string error;
  const std::vector<uint8_t>& bytes = stream(vertices, &error);
  if (bytes.empty()) {
    state.SkipWithError(error.c_str());
    return;
  }
  salient::Expected<salient::StreamHeader> header = salient::read_header(bytes);
  if (!header) {
    state.SkipWithError(header.status().to_string().c_str());
    return;
  }
  salient::DecodeOptions options;
  options.max_bytes =
      std::max<uint64_t>(header->header_bytes, bytes.size() * static_cast<uint64_t>(state.range(1)) / 100);
  uint64_t decoded_vertices = 0;
  uint64_t used = 0;
  for (auto _ : state) {
    salient::Expected<salient::DecodeResult> r = salient::decode(bytes, options);
    if (!r) {
      state.SkipWithError(r.status().to_string().c_str());
      return;
    }
    decoded_vertices = r->mesh.vertex_count();
    used = r->bytes_used;
    benchmark::DoNotOptimize(r->mesh.positions.data());
  }
  set_rate_counters(state, decoded_vertices, used, sphere(vertices).vertex_count());
  state.counters["decoded_vertices"] = static_cast<double>(decoded_vertices);
}

// The whole stream fed in 4 KiB chunks, as it would arrive over a network, then one mesh taken.
void BM_ProgressiveFeed(benchmark::State& state) {
  const size_t vertices = static_cast<size_t>(state.range(0));
  std::string error;
  const std::vector<uint8_t>& bytes = stream(vertices, &error);
  if (bytes.empty()) {
    state.SkipWithError(error.c_str());
    return;
  }
  constexpr size_t kChunk = 4096;
  uint64_t decoded_vertices = 0;
  for (auto _ : state) {
    salient::ProgressiveDecoder decoder;
    for (size_t at = 0; at < bytes.size(); at += kChunk) {
      const size_t n = std::min(kChunk, bytes.size() - at);
      salient::Status s = decoder.feed(std::span<const uint8_t>(bytes).subspan(at, n));
      if (!s) {
        state.SkipWithError(s.to_string().c_str());
        return;
      }
    }
    salient::Mesh mesh = decoder.current_mesh();
    decoded_vertices = mesh.vertex_count();
    benchmark::DoNotOptimize(mesh.positions.data());
  }
  set_rate_counters(state, decoded_vertices, bytes.size(), sphere(vertices).vertex_count());
}

BENCHMARK(BM_Encode)->ArgName("vertices")->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Decode)
    ->ArgNames({"vertices", "percent"})
    ->Args({10000, 100})
    ->Args({100000, 100})
    ->Args({100000, 10})
    ->Args({100000, 25})
    ->Args({100000, 50})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProgressiveFeed)->ArgName("vertices")->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
