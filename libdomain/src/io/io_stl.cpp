// STL reader, ascii and binary. A binary file is exactly 84 + 50 n bytes; anything else must be
// ascii ("solid ..."). STL stores each facet's corners separately, so exactly coincident corners
// are welded here; facets that then name one vertex twice (zero-length edges) are dropped.
#include <cstring>
#include <string>
#include <unordered_map>

#include "io/io_detail.hpp"
#include "semireg/domain/core/position_key.hpp"

namespace semireg::domain::detail {

namespace {

// Welds corners with identical positions; fills soup positions/indices. Non-finite corners
// are kept apart (check_soup reports them).
void weld(const std::vector<Vec3>& corners, const std::vector<std::int64_t>& offsets,
          PolygonSoup& soup, ReadReport& report) {
  PositionMap<int> index;  // bit-identical positions weld (-0 == +0)
  index.reserve(corners.size() / 4 + 1);
  std::vector<int> id(corners.size());
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const Vec3& p = corners[c];
    if (!p.allFinite()) {
      id[c] = static_cast<int>(soup.positions.size());
      soup.positions.push_back(p);
      continue;
    }
    auto [it, inserted] =
        index.emplace(position_key(p.x(), p.y(), p.z()), static_cast<int>(soup.positions.size()));
    if (inserted) soup.positions.push_back(p);
    id[c] = it->second;
  }
  report.num_welded_vertices = static_cast<int>(corners.size() - soup.positions.size());
  int dropped = 0;
  std::vector<int> poly;
  for (std::size_t f = 0; f + 1 < offsets.size(); ++f) {
    poly.assign(id.begin() + offsets[f], id.begin() + offsets[f + 1]);
    std::vector<int> sorted = poly;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      ++dropped;
      continue;
    }
    soup.indices.insert(soup.indices.end(), poly.begin(), poly.end());
    soup.offsets.push_back(static_cast<std::int64_t>(soup.indices.size()));
  }
  if (dropped > 0)
    report.warnings.push_back("dropped " + std::to_string(dropped) +
                              " degenerate facets with two corners at the same point");
}

}  // namespace

PolygonSoup parse_stl(const std::string& file, std::string_view text, ReadReport& report) {
  std::vector<Vec3> corners;
  std::vector<std::int64_t> offsets{0};
  std::uint32_t n = 0;
  if (text.size() >= 84)
    std::memcpy(&n, text.data() + 80, 4);  // little-endian on every host we build for
  const bool binary = text.size() >= 84 && text.size() == 84 + 50 * static_cast<std::uint64_t>(n);
  std::size_t start = !binary && has_utf8_bom(text) ? 3 : 0;
  while (start < text.size() && is_space(text[start])) ++start;
  // Binary headers often start with "solid" too: a NUL byte early on says binary.
  const bool has_nul =
      std::memchr(text.data(), 0, std::min<std::size_t>(text.size(), 4096)) != nullptr;
  const bool starts_solid = text.compare(start, 5, "solid") == 0 && !has_nul;
  if (binary) {
    report.format = "stl-binary";
    corners.reserve(3 * static_cast<std::size_t>(n));
    for (std::uint32_t f = 0; f < n; ++f) {
      const char* rec = text.data() + 84 + 50 * static_cast<std::size_t>(f);
      float v[12];
      std::memcpy(v, rec, sizeof v);
      for (int k = 0; k < 3; ++k) corners.emplace_back(v[3 + 3 * k], v[4 + 3 * k], v[5 + 3 * k]);
      offsets.push_back(static_cast<std::int64_t>(corners.size()));
    }
  } else if (starts_solid) {
    report.format = "stl-ascii";
    // Token stream: facet normal nx ny nz outer loop (vertex x y z)+ endloop endfacet
    std::size_t pos = start;
    auto next = [&]() -> std::string_view {
      while (pos < text.size() && is_space(text[pos])) ++pos;
      std::size_t b = pos;
      while (pos < text.size() && !is_space(text[pos])) ++pos;
      return text.substr(b, pos - b);
    };
    // "solid [name]": the name runs to the end of the line.
    pos = text.find_first_of("\r\n", start);
    if (pos == std::string_view::npos) pos = text.size();
    bool ended = false;
    std::int64_t facet = 0;
    while (true) {
      std::string_view t = next();
      if (t.empty()) break;
      if (t == "endsolid") {
        ended = true;
        break;
      }
      if (t != "facet")
        fail(file, "ascii STL: expected 'facet' or 'endsolid' before facet " +
                       std::to_string(facet) + ", found " + quote(t));
      const std::string what = "facet " + std::to_string(facet);
      // normal (ignored) until "outer"
      for (t = next(); !t.empty() && t != "outer"; t = next()) {
      }
      if (t.empty()) fail(file, "truncated: file ends inside " + what);
      if (next() != "loop") fail(file, what + ": expected 'outer loop'");
      for (t = next(); t == "vertex"; t = next()) {
        Vec3 p;
        for (int k = 0; k < 3; ++k) {
          std::string_view c = next();
          if (c.empty()) fail(file, "truncated: file ends inside " + what);
          if (!parse_double(c, p[k]))
            fail(file, what + ": coordinate " + quote(c) + " is not a number");
        }
        corners.push_back(p);
      }
      if (t.empty()) fail(file, "truncated: file ends inside " + what);
      if (t != "endloop") fail(file, what + ": expected 'vertex' or 'endloop', found " + quote(t));
      t = next();
      if (t.empty()) fail(file, "truncated: file ends inside " + what);
      if (t != "endfacet") fail(file, what + ": expected 'endfacet', found " + quote(t));
      const std::int64_t nc = static_cast<std::int64_t>(corners.size()) - offsets.back();
      if (nc < 3) fail(file, what + " has " + std::to_string(nc) + " vertices (at least 3 needed)");
      offsets.push_back(static_cast<std::int64_t>(corners.size()));
      ++facet;
    }
    if (!ended)
      fail(file, "truncated: ascii STL without 'endsolid' after facet " + std::to_string(facet));
    // "endsolid [name]"; anything after that line (a second solid?) is not read.
    pos = std::min(text.find_first_of("\r\n", pos), text.size());
    const std::string_view after = next();
    if (!after.empty())
      report.trailing_content =
          std::to_string(text.size() - static_cast<std::size_t>(after.data() - text.data())) +
          " bytes after 'endsolid' (first: " + quote(after) +
          "); semireg reads the first solid only";
    if (facet == 0) fail(file, "ascii STL without facets");
  } else if (text.size() < 84) {
    fail(file, "not an STL file: " + std::to_string(text.size()) +
                   " bytes, too short for binary STL, and it does not start with 'solid'");
  } else {
    fail(file, "binary STL size mismatch: the header announces " + std::to_string(n) +
                   " triangles (" + std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) +
                   " bytes) but the file has " + std::to_string(text.size()) +
                   " bytes (truncated or not an STL file)");
  }
  if (corners.size() > 2'000'000'000u) fail(file, "too many facets");
  report.num_input_vertices = static_cast<int>(corners.size());
  report.num_input_polygons = static_cast<int>(offsets.size() - 1);
  PolygonSoup soup;
  weld(corners, offsets, soup, report);
  return soup;
}

}  // namespace semireg::domain::detail
