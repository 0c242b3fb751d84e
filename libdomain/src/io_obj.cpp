// OBJ reader: `v x y z [w | r g b]` and `f i[/t][/n] ...` (1-based; negative = relative to the
// vertices read so far, as the format defines). Other statements are ignored and counted.
#include <map>
#include <string>

#include "io_detail.hpp"

namespace semireg::domain::detail {

PolygonSoup parse_obj(const std::string& file, std::string_view text, ReadReport& report) {
  report.format = "obj";
  LineReader lines(text);
  std::vector<std::string_view> tok;
  std::string_view line;
  PolygonSoup soup;
  soup.index_base = 1;  // messages quote OBJ indices as written (from 1)
  std::vector<Color> colors;
  std::int64_t num_with_color = 0;
  std::map<std::string, int> ignored;
  bool any_statement = false;
  while (lines.next(line)) {
    std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    auto where = [&] { return " (line " + std::to_string(lines.line_no()) + ")"; };
    if (kw == "v") {
      any_statement = true;
      const std::size_t v = soup.positions.size();
      if (tok.size() < 4)
        fail(file, "vertex " + std::to_string(v) + where() + " has " +
                       std::to_string(tok.size() - 1) + " numbers, expected 3 coordinates");
      Vec3 p;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[1 + k], p[k]))
          fail(file, "vertex " + std::to_string(v) + where() + ": coordinate " + quote(tok[1 + k]) +
                         " is not a number");
      soup.positions.push_back(p);
      Color c{0.f, 0.f, 0.f};
      if (tok.size() >= 7) {  // the common `v x y z r g b` extension
        for (int k = 0; k < 3; ++k) {
          double x;
          if (!parse_double(tok[4 + k], x))
            fail(file, "vertex " + std::to_string(v) + where() + ": colour " + quote(tok[4 + k]) +
                           " is not a number");
          float xf;
          auto [p2, ec] =
              std::from_chars(tok[4 + k].data(), tok[4 + k].data() + tok[4 + k].size(), xf);
          (void)p2;
          c[k] = ec == std::errc() ? xf : static_cast<float>(x);  // float parse: exact round trip
          c[k] = std::clamp(c[k], 0.0f, 1.0f);
        }
        ++num_with_color;
      }
      colors.push_back(c);
    } else if (kw == "f") {
      any_statement = true;
      const std::int64_t f = soup.num_polygons();
      if (tok.size() < 4)
        fail(file, "face " + std::to_string(f) + where() + " has " +
                       std::to_string(tok.size() - 1) + " vertices (at least 3 needed)");
      const std::int64_t nv = static_cast<std::int64_t>(soup.positions.size());
      for (std::size_t k = 1; k < tok.size(); ++k) {
        std::string_view t = tok[k].substr(0, tok[k].find('/'));
        std::int64_t i;
        if (!parse_int(t, i))
          fail(file,
               "face " + std::to_string(f) + where() + ": index " + quote(tok[k]) + why_not_int(t));
        if (i == 0)
          fail(file,
               "face " + std::to_string(f) + where() + ": vertex index 0 (OBJ indices start at 1)");
        const std::int64_t stored =
            i > 0 ? i - 1 : nv + i;  // negative: relative to the vertices so far
        if (stored < 0)
          fail(file, "face " + std::to_string(f) + where() + ": relative index " + quote(tok[k]) +
                         " points before the first vertex");
        soup.push_index(stored, i);
      }
      soup.offsets.push_back(static_cast<std::int64_t>(soup.indices.size()));
    } else {
      if (kw == "vt" || kw == "vn" || kw == "o" || kw == "g" || kw == "s" || kw == "usemtl" ||
          kw == "mtllib" || kw == "l" || kw == "p" || kw == "vp")
        any_statement = true;
      std::string key(kw.substr(0, 16));
      if (ignored.size() < 20 || ignored.count(key)) ++ignored[key];
    }
  }
  if (!any_statement) fail(file, "not an OBJ file: no 'v' or 'f' statements");
  if (num_with_color > 0) {
    if (num_with_color == static_cast<std::int64_t>(soup.positions.size()))
      soup.colors = std::move(colors);
    else
      report.warnings.push_back("only " + std::to_string(num_with_color) + " of " +
                                std::to_string(soup.positions.size()) +
                                " vertices have colours; colours ignored");
  }
  if (!ignored.empty()) {
    std::string w = "ignored OBJ statements:";
    for (const auto& [k, n] : ignored) w += " " + quote(k) + " x" + std::to_string(n);
    report.warnings.push_back(w);
  }
  if (soup.positions.size() > 2'000'000'000u) fail(file, "too many vertices");
  report.num_input_vertices = static_cast<int>(soup.positions.size());
  report.num_input_polygons = static_cast<int>(soup.num_polygons());
  return soup;
}

}  // namespace semireg::domain::detail
