// Decodes a .spm stream with the installed salient::decoder and prints what it got:
// "VERTICES TRIANGLES COMPLETE". Usage: consumer STREAM.spm
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "salient/decoder.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer STREAM.spm\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  salient::Expected<salient::DecodeResult> r = salient::decode(bytes);
  if (!r) {
    std::fprintf(stderr, "consumer: %s\n", r.status().to_string().c_str());
    return 1;
  }
  std::printf("%zu %zu %s\n", r->mesh.vertex_count(), r->mesh.triangles.size(), r->complete ? "complete" : "partial");
  return 0;
}
