#pragma once
//! \file position_key.hpp
//! Exact position keys: a point's three coordinates as their bit patterns (-0 taken as +0, so
//! the key's equality is the coordinates' ==), with a hash. For welding bit-identical vertices
//! and for finding exactly coincident samples without sorting every point.
#include <array>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <unordered_set>

namespace semireg::domain {

using PositionKey = std::array<std::uint64_t, 3>;

inline PositionKey position_key(double x, double y, double z) {
  const double c[3] = {x == 0.0 ? 0.0 : x, y == 0.0 ? 0.0 : y, z == 0.0 ? 0.0 : z};  // -0 == +0
  PositionKey k;
  std::memcpy(k.data(), c, sizeof c);
  return k;
}

struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
    h ^= k[1] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h ^= k[2] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

using PositionSet = std::unordered_set<PositionKey, PositionKeyHash>;
template <class T>
using PositionMap = std::unordered_map<PositionKey, T, PositionKeyHash>;

}  // namespace semireg::domain
