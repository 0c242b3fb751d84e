#include "semireg/domain/core/memory_budget.hpp"

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

namespace semireg {

namespace {
std::atomic<std::uint64_t> g_limit{0};
}  // namespace

std::uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  return 0;
}

void set_memory_limit(std::uint64_t bytes) { g_limit = bytes; }

std::uint64_t memory_limit() {
  if (const std::uint64_t set = g_limit) return set;
  const std::uint64_t avail = available_memory_bytes();
  return avail ? avail : std::numeric_limits<std::uint64_t>::max();
}

void check_memory(std::uint64_t estimate, const std::string& what, const std::string& how,
                  const std::string& advice) {
  const std::uint64_t limit = memory_limit();
  if (estimate <= limit) return;
  const std::string source =
      g_limit ? "--max-memory" : "the available memory; --max-memory sets another limit";
  throw MemoryLimitExceeded(what + " needs about " + format_bytes(estimate) + " (" + how +
                            "), more than the memory limit of " + format_bytes(limit) + " (" +
                            source + "); " + advice);
}

std::string format_bytes(std::uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024 && u < 6) {
    v /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : v < 10 ? "%.1f %s" : "%.0f %s", v, units[u]);
  return buf;
}

std::uint64_t parse_byte_size(const std::string& text, const std::string& option) {
  auto bad = [&]() -> std::uint64_t {
    throw InvalidOptions(option + " = '" + text +
                         "': expected a size such as 8G, 512M, 1.5GiB or a number of bytes (> 0)");
  };
  size_t i = 0;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.'))
    ++i;
  if (i == 0) return bad();
  double value = 0;
  try {
    size_t used = 0;
    value = std::stod(text.substr(0, i), &used);
    if (used != i) return bad();
  } catch (const std::exception&) {
    return bad();
  }
  std::string unit = text.substr(i);
  for (char& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (unit.size() >= 2 && unit.back() == 'b') unit.pop_back();  // "gb", "gib" -> "g", "gi"
  if (unit.size() == 2 && unit[1] == 'i') unit.pop_back();
  const std::string prefixes = "kmgtp";
  double scale = 1;
  if (unit.size() == 1 && prefixes.find(unit[0]) != std::string::npos)
    scale = std::pow(1024.0, static_cast<double>(prefixes.find(unit[0]) + 1));
  else if (!unit.empty() && unit != "b")
    return bad();
  const double bytes = value * scale;
  if (!(bytes >= 1) || bytes > 1.8e19) return bad();
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace semireg
