// The mesh readers on arbitrary bytes (libFuzzer): the first byte picks PLY, OFF, OBJ, legacy
// VTK or VTP; every reader must return a valid mesh or a Status, never crash or hang.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "salient/io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::vector<uint8_t> bytes(data + 1, data + size);
  auto read = [&]() -> salient::Expected<salient::Mesh> {
    switch (data[0] % 5) {
      case 0: return salient::read_ply(bytes);
      case 1: return salient::read_off(bytes);
      case 2: return salient::read_obj_bytes(bytes);
      case 3: return salient::read_vtk(bytes);
      default: return salient::read_vtp(bytes);
    }
  };
  const salient::Expected<salient::Mesh> mesh = read();
  if (mesh && !salient::validate(*mesh)) std::abort();  // what a reader returns is always valid
  return 0;
}
