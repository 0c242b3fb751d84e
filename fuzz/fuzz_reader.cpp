// libFuzzer target for one mesh reader (the extension comes from SEMIREG_FUZZ_EXT): parse the
// bytes as that format, then validate. Any semireg::Error is a correct answer; a crash, a
// sanitizer report, a leak or an uncaught exception is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/io_detail.hpp"
#include "semireg/domain/core/error.hpp"
#include "semireg/domain/mesh/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace semireg::domain;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    ReadReport report;
    TriMesh mesh = detail::read_mesh_text("fuzz" SEMIREG_FUZZ_EXT, SEMIREG_FUZZ_EXT, text, &report);
    ValidationReport vr;
    validate_and_repair(std::move(mesh), "fuzz" SEMIREG_FUZZ_EXT, {}, &vr);
    (void)vr.to_json();
  } catch (const semireg::Error&) {
  }
  return 0;
}
