// libFuzzer target for the .smr reader (parse_hierarchy, the bytes read_hierarchy reads). The
// harness rewrites the last 8 bytes with the checksum of the rest, so mutations reach every check
// after it instead of stopping at "checksum mismatch" (the checksum is no security boundary:
// anyone can recompute it). A hierarchy that reads is also synthesised to its finest level.
// Any semireg::Error is a correct answer; a crash, a sanitizer report, a leak, an uncaught
// exception or the RSS limit is a bug.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "semireg/multires/hierarchy_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace semireg::multires;
  std::vector<unsigned char> bytes(data, data + size);
  if (size >= 8) {
    const std::uint64_t sum = fnv1a64(bytes.data(), size - 8);
    for (int k = 0; k < 8; ++k) bytes[size - 8 + k] = static_cast<unsigned char>(sum >> (8 * k));
  }
  try {
    Hierarchy h = parse_hierarchy("fuzz.smr", bytes.data(), bytes.size());
    (void)h.level_mesh(h.num_levels - 1);
  } catch (const semireg::Error&) {
  }
  return 0;
}
