// The memory limit: sizes as the user types them, the available memory, the refusal message.
#include "semireg/domain/core/memory_budget.hpp"

#include <gtest/gtest.h>

namespace semireg {
namespace {

TEST(MemoryBudget, parses_sizes_in_binary_units) {
  EXPECT_EQ(parse_byte_size("123"), 123u);
  EXPECT_EQ(parse_byte_size("100k"), 100u * 1024);
  EXPECT_EQ(parse_byte_size("512M"), 512ull << 20);
  EXPECT_EQ(parse_byte_size("8G"), 8ull << 30);
  EXPECT_EQ(parse_byte_size("8GB"), 8ull << 30);
  EXPECT_EQ(parse_byte_size("1.5GiB"), 3ull << 29);
  EXPECT_EQ(parse_byte_size("2t"), 2ull << 40);
  for (const char* bad : {"", "G", "-1", "0", "12Q", "1.2.3G", "8 G", "1e3"})
    EXPECT_THROW(parse_byte_size(bad), InvalidOptions) << bad;
  try {
    parse_byte_size("lots");
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("--max-memory = 'lots'"), std::string::npos) << e.what();
  }
}

TEST(MemoryBudget, formats_bytes) {
  EXPECT_EQ(format_bytes(17), "17 B");
  EXPECT_EQ(format_bytes(10 * 1024), "10 KiB");
  EXPECT_EQ(format_bytes(3435973836ull), "3.2 GiB");
}

TEST(MemoryBudget, default_limit_is_the_available_memory) {
  set_memory_limit(0);
  const std::uint64_t avail = available_memory_bytes();
  ASSERT_GT(avail, 0u);  // Linux: /proc/meminfo has MemAvailable
  // Within 25 % of a fresh reading (other processes allocate meanwhile).
  EXPECT_NEAR(double(memory_limit()), double(avail), 0.25 * double(avail));
}

TEST(MemoryBudget, refuses_an_estimate_above_the_limit_naming_the_option) {
  set_memory_limit(1ull << 30);
  EXPECT_NO_THROW(check_memory(1ull << 30, "stage", "how", "lower --x"));
  try {
    check_memory(3ull << 30, "shape image", "8192 x 8192 pixels", "lower --image-size");
    ADD_FAILURE() << "no refusal";
  } catch (const MemoryLimitExceeded& e) {
    EXPECT_STREQ(e.what(),
                 "shape image needs about 3.0 GiB (8192 x 8192 pixels), more than the memory limit "
                 "of 1.0 GiB (--max-memory); lower --image-size");
  }
  set_memory_limit(0);
}

}  // namespace
}  // namespace semireg
