// OFF reader: [C][N]OFF header, counts, vertex lines (xyz [normal] [colour]), face lines
// (n i1 .. in [face colour]). Line based; '#' starts a comment.
#include <string>

#include "io/io_detail.hpp"

namespace semireg::domain::detail {

namespace {

// Next line with content (comments stripped), split into tokens. False at end of file.
bool next_tokens(LineReader& lines, std::vector<std::string_view>& tok) {
  std::string_view line;
  while (lines.next(line)) {
    std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    split(line, tok);
    if (!tok.empty()) return true;
  }
  return false;
}

bool is_integer_token(std::string_view t) {
  std::int64_t v;
  return parse_int(t, v);
}

}  // namespace

PolygonSoup parse_off(const std::string& file, std::string_view text, ReadReport& report) {
  LineReader lines(text);
  std::vector<std::string_view> tok;
  if (!next_tokens(lines, tok)) fail(file, "no OFF header (only comments or blank lines)");

  // Header keyword: [ST][C][N][4][n]OFF; semireg reads OFF, COFF, NOFF, CNOFF.
  bool has_color = false, has_normal = false;
  std::size_t first_count = 0;
  std::string_view kw = tok[0];
  if (kw.size() >= 3 && kw.substr(kw.size() - 3) == "OFF") {
    std::string_view prefix = kw.substr(0, kw.size() - 3);
    for (char c : prefix) {
      if (c == 'C')
        has_color = true;
      else if (c == 'N')
        has_normal = true;
      else
        fail(file,
             "unsupported OFF variant " + quote(kw) + " (semireg reads OFF, COFF, NOFF, CNOFF)");
    }
    if (tok.size() > 1 && tok[1] == "BINARY") fail(file, "binary OFF is not supported");
    first_count = 1;
  } else {
    std::int64_t probe;
    if (!parse_int(kw, probe))
      fail(file, "not an OFF file: first line is " + quote(kw) + ", expected 'OFF'");
    report.warnings.push_back("OFF header keyword missing; read as plain OFF");
  }
  report.format = has_color ? "coff" : "off";

  // Counts may follow the keyword on the same line.
  std::vector<std::string_view> counts(tok.begin() + static_cast<std::ptrdiff_t>(first_count),
                                       tok.end());
  if (counts.empty()) {
    if (!next_tokens(lines, tok))
      fail(file, "truncated: no vertex/face counts after the OFF header");
    counts = tok;
  }
  std::int64_t nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_int(counts[0], nv) || !parse_int(counts[1], nf))
    fail(file, "bad counts line at line " + std::to_string(lines.line_no()) +
                   ": expected '#vertices #faces #edges'");
  if (nv < 0 || nf < 0)
    fail(file,
         "negative vertex or face count (" + std::to_string(nv) + ", " + std::to_string(nf) + ")");
  if (nv > 2'000'000'000 || nf > 2'000'000'000)
    fail(file, "header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, more than semireg can index");

  // A short last line is a cut file, not a syntax error: say so.
  auto cut = [&] {
    return lines.pos() >= text.size() ? std::string("truncated: ") : std::string();
  };
  PolygonSoup soup;
  // Every vertex line holds at least "0 0 0\n" (6 bytes), every face line "3 0 0 0\n" (8 bytes).
  soup.positions.reserve(capped(nv, text.size(), 6));
  std::vector<std::array<double, 4>> raw_colors;
  bool colors_integer = true;
  for (std::int64_t v = 0; v < nv; ++v) {
    if (!next_tokens(lines, tok))
      fail(file, "truncated: file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
                     " vertices announced by the header (first missing: vertex " +
                     std::to_string(v) + ")");
    Vec3 p;
    if (tok.size() < 3)
      fail(file, cut() + "vertex " + std::to_string(v) + " (line " +
                     std::to_string(lines.line_no()) + ") has " + std::to_string(tok.size()) +
                     " numbers, expected 3 coordinates");
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tok[k], p[k]))
        fail(file, "vertex " + std::to_string(v) + " (line " + std::to_string(lines.line_no()) +
                       "): coordinate " + quote(tok[k]) + " is not a number");
    soup.positions.push_back(p);
    if (has_color) {
      const std::size_t c0 = has_normal ? 6 : 3;
      std::array<double, 4> c{0, 0, 0, 1};
      if (tok.size() < c0 + 3)
        fail(file, "vertex " + std::to_string(v) + " (line " + std::to_string(lines.line_no()) +
                       "): COFF vertex without a colour");
      for (std::size_t k = 0; k < 3 && k + c0 < tok.size(); ++k) {
        if (!parse_double(tok[c0 + k], c[k]))
          fail(file, "vertex " + std::to_string(v) + ": colour " + quote(tok[c0 + k]) +
                         " is not a number");
        colors_integer = colors_integer && is_integer_token(tok[c0 + k]);
      }
      raw_colors.push_back(c);
    }
  }
  if (has_color) {
    // OFF colours are 0-255 integers or 0-1 floats; integers everywhere means the former.
    const double scale = colors_integer ? 1.0 / 255.0 : 1.0;
    soup.colors.reserve(raw_colors.size());
    for (const auto& c : raw_colors)
      soup.colors.push_back({static_cast<float>(std::clamp(c[0] * scale, 0.0, 1.0)),
                             static_cast<float>(std::clamp(c[1] * scale, 0.0, 1.0)),
                             static_cast<float>(std::clamp(c[2] * scale, 0.0, 1.0))});
  }

  soup.offsets.reserve(capped(nf, text.size(), 8) + 1);
  soup.indices.reserve(3 * capped(nf, text.size(), 8));
  int num_face_colors = 0;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!next_tokens(lines, tok))
      fail(file, "truncated: file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                     " faces announced by the header (first missing: face " + std::to_string(f) +
                     ")");
    std::int64_t n;
    if (!parse_int(tok[0], n))
      fail(file, "face " + std::to_string(f) + " (line " + std::to_string(lines.line_no()) +
                     "): vertex count " + quote(tok[0]) + " is not an integer");
    if (n < 3)
      fail(file, "face " + std::to_string(f) + " (line " + std::to_string(lines.line_no()) +
                     ") has " + std::to_string(n) + " vertices (at least 3 needed)");
    if (static_cast<std::int64_t>(tok.size()) - 1 < n)
      fail(file, cut() + "face " + std::to_string(f) + " (line " + std::to_string(lines.line_no()) +
                     ") announces " + std::to_string(n) + " vertices but lists " +
                     std::to_string(tok.size() - 1));
    for (std::int64_t k = 1; k <= n; ++k) {
      std::int64_t i;
      if (!parse_int(tok[k], i))
        fail(file, "face " + std::to_string(f) + " (line " + std::to_string(lines.line_no()) +
                       "): index " + quote(tok[k]) + why_not_int(tok[k]));
      soup.push_index(i, i);  // check_soup names out-of-range ones
    }
    soup.offsets.push_back(static_cast<std::int64_t>(soup.indices.size()));
    if (static_cast<std::int64_t>(tok.size()) - 1 > n) ++num_face_colors;
  }
  if (num_face_colors > 0)
    report.warnings.push_back(std::to_string(num_face_colors) + " face colours ignored");
  // More faces than announced used to be read silently short (a closed sphere became open).
  if (next_tokens(lines, tok)) {
    const int first_line = lines.line_no();
    std::int64_t more = 1;
    while (next_tokens(lines, tok)) ++more;
    report.trailing_content = std::to_string(more) + " more line" + (more > 1 ? "s" : "") +
                              " after the " + std::to_string(nf) +
                              " faces the OFF header announces (first: line " +
                              std::to_string(first_line) + ")";
  }
  report.num_input_vertices = static_cast<int>(nv);
  report.num_input_polygons = static_cast<int>(nf);
  return soup;
}

}  // namespace semireg::domain::detail
