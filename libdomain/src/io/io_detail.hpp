#pragma once
// Internal to the mesh readers: the polygon soup a parser produces, text scanning helpers, and
// the error helper. Not installed.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/io/mesh_io.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain::detail {

//! What a parser produces: positions, optional colours, polygons as a flat index list.
struct PolygonSoup {
  std::vector<Vec3> positions;
  std::vector<Color> colors;             // empty or one per position
  std::vector<int> indices;              // all polygons' corners, concatenated
  std::vector<std::int64_t> offsets{0};  // polygon p is indices[offsets[p] .. offsets[p+1])
  //! Added to a stored index to give the value written in the file (OBJ counts from 1).
  int index_base = 0;
  //! Indices beyond int are stored clamped (out of range either way); the first one above
  //! and the first one below keep their written value so messages quote the file.
  std::int64_t first_high_corner = -1, first_high_value = 0;
  std::int64_t first_low_corner = -1, first_low_value = 0;
  //! OBJ `t crease` / `t corner` tags (0-based vertex indices, OpenSubdiv's shape format) or
  //! PLY `edge` / `corner` items, and the line (item) each came from, checked against the faces
  //! once they are known.
  std::vector<CreaseEdge> creases;
  std::vector<CornerVertex> corners;
  std::vector<std::int64_t> crease_lines, corner_lines;
  //! The tags came from PLY `edge` / `corner` elements: their "lines" are item indices.
  bool tags_from_ply = false;
  std::int64_t num_polygons() const { return static_cast<std::int64_t>(offsets.size()) - 1; }

  //! Appends one corner; `stored` is the 0-based index, `written` the value in the file.
  void push_index(std::int64_t stored, std::int64_t written) {
    constexpr std::int64_t kMax = std::numeric_limits<int>::max(),
                           kMin = std::numeric_limits<int>::min();
    const std::int64_t corner = static_cast<std::int64_t>(indices.size());
    if (stored > kMax && first_high_corner < 0)
      first_high_corner = corner, first_high_value = written;
    if (stored < kMin && first_low_corner < 0) first_low_corner = corner, first_low_value = written;
    indices.push_back(static_cast<int>(std::clamp(stored, kMin, kMax)));
  }
  //! The value corner `c` had in the file, for messages.
  std::int64_t written_index(std::int64_t c) const {
    if (c == first_high_corner) return first_high_value;
    if (c == first_low_corner) return first_low_value;
    return static_cast<std::int64_t>(indices[c]) + index_base;
  }
};

[[noreturn]] inline void fail(const std::string& file, const std::string& message) {
  throw InvalidInput(file + ": " + message);
}

std::string format_point(const Vec3& p);  // "(x, y, z)" with %.6g

//! Checks that every polygon corner is in range, no polygon repeats a vertex, and every
//! coordinate is finite; throws naming the first offender. `what_face` names faces ("face",
//! "facet").
void check_soup(const std::string& file, const PolygonSoup& soup, const char* what_face = "face");

//! Reserve at most what the file could hold: a header's counts are not trusted.
inline std::size_t capped(std::int64_t announced, std::size_t file_bytes,
                          std::size_t min_bytes_each) {
  std::size_t cap = file_bytes / (min_bytes_each ? min_bytes_each : 1) + 1;
  return announced < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(announced), cap);
}

// ---- text scanning

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

//! Splits `line` at whitespace into `out` (views into `line`).
inline void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0, n = line.size();
  while (i < n) {
    while (i < n && is_space(line[i])) ++i;
    std::size_t j = i;
    while (j < n && !is_space(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
}

//! Reads lines from a buffer, counting them (1-based) for messages. A line ends at "\n",
//! "\r\n" or a lone "\r" (classic Mac files: read as one huge line otherwise).
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find_first_of("\r\n", pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    terminator_ = end >= text_.size() ? 0 : (text_.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    pos_ = end + (terminator_ ? terminator_ : 1);
    ++line_no_;
    return true;
  }
  int line_no() const { return line_no_; }
  std::size_t pos() const { return pos_; }
  //! Length of the last line's terminator: 0 (end of text), 1 ("\n" or "\r") or 2 ("\r\n").
  int terminator() const { return terminator_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_no_ = 0;
  int terminator_ = 0;
};

//! True if `text` starts with the UTF-8 byte order mark (EF BB BF), which editors on Windows
//! put in front of plain ASCII files.
inline bool has_utf8_bom(std::string_view text) { return text.substr(0, 3) == "\xEF\xBB\xBF"; }

//! Parses a whole token as a double (accepts a leading '+', "nan", "inf"). False if not a number.
inline bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  if (ec == std::errc::result_out_of_range) {
    // Overflow to infinity / underflow to zero: keep the information, validation reports it.
    out = (tok.front() == '-') ? -HUGE_VAL : HUGE_VAL;
    bool underflow = tok.find_first_of("eE") != std::string_view::npos &&
                     tok.find('-', tok.find_first_of("eE")) != std::string_view::npos;
    if (underflow) out = 0.0;
    return true;
  }
  return ec == std::errc() && p == tok.data() + tok.size();
}

//! Parses a whole token as an integer. False if not an integer (or beyond int64).
inline bool parse_int(std::string_view tok, std::int64_t& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc() && p == tok.data() + tok.size();
}

//! Why parse_int refused `tok`, for messages: " is not an integer", or, for digits beyond 64 bits,
//! " is out of range" (calling 99999999999999999999 "not an integer" misleads).
inline std::string why_not_int(std::string_view tok) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  std::int64_t v;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc::result_out_of_range && p == tok.data() + tok.size()
             ? " is out of range"
             : " is not an integer";
}

inline std::string quote(std::string_view tok) {
  std::string s(tok.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + s + (tok.size() > 40 ? "...'" : "'");
}

//! read_mesh on a file already in memory; `ext` is the lower-case extension (".off" ...).
//! Used by read_mesh and by the fuzz targets.
TriMesh read_mesh_text(const std::string& path, const std::string& ext, std::string_view text,
                       ReadReport* report, const ReadOptions& options = {});

// ---- the parsers (io_*.cpp). `text` is the whole file.
PolygonSoup parse_off(const std::string& file, std::string_view text, ReadReport& report);
PolygonSoup parse_obj(const std::string& file, std::string_view text, ReadReport& report);
PolygonSoup parse_ply(const std::string& file, std::string_view text, ReadReport& report);
PolygonSoup parse_stl(const std::string& file, std::string_view text, ReadReport& report);

}  // namespace semireg::domain::detail
