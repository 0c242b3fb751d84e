#pragma once
//! \file memory_budget.hpp
//! Refusing a run that would not fit in memory before it allocates: each stage estimates the
//! bytes it needs from its counts (pixels, samples, faces) and checks them here against the
//! limit (`semireg --max-memory`; by default the machine's available memory).
#include <cstdint>
#include <string>

#include "semireg/domain/core/error.hpp"

namespace semireg {

//! An estimate above the memory limit. An InvalidOptions (exit 2): the user changes an option
//! (named in the message) or raises --max-memory.
class MemoryLimitExceeded : public InvalidOptions {
 public:
  using InvalidOptions::InvalidOptions;
};

//! MemAvailable from /proc/meminfo, in bytes; 0 if it cannot be read.
std::uint64_t available_memory_bytes();

//! The limit every estimate is checked against (process-wide, like the progress switch).
//! 0 (the default): the available memory at the time of each check.
void set_memory_limit(std::uint64_t bytes);
//! The limit in bytes: the set value, else the available memory, else no limit (UINT64_MAX).
std::uint64_t memory_limit();

//! \throws MemoryLimitExceeded "<what> needs about <estimate> (<how>), more than the memory
//! limit of <limit> (<source>); <advice>" if estimate > memory_limit().
void check_memory(std::uint64_t estimate, const std::string& what, const std::string& how,
                  const std::string& advice);

//! "3.2 GiB", "512 MiB", "10 KiB", "17 B".
std::string format_bytes(std::uint64_t bytes);
//! "8G", "512M", "1.5GiB", "100k", "123" (bytes); binary units (k = 1024).
//! \throws InvalidOptions naming `option` and the accepted forms.
std::uint64_t parse_byte_size(const std::string& text, const std::string& option = "--max-memory");

}  // namespace semireg
