// OBJ reader: `v x y z [w | r g b]` and `f i[/t][/n] ...` (1-based; negative = relative to the
// vertices read so far, as the format defines); OpenSubdiv's `t crease` and `t corner` tags.
// Other statements (and other tags) are ignored and counted.
#include <cmath>
#include <map>
#include <string>

#include "io/io_detail.hpp"

namespace semireg::domain::detail {

namespace {

// `t NAME ni/nf[/ns] ints... floats... strings...` (OpenSubdiv's shape format). Reads `crease`
// (pairs of 0-based vertex indices, one sharpness or one per pair) and `corner` (vertices, one
// sharpness or one per vertex) into the soup; returns false for another tag name (ignored).
bool parse_tag(const std::string& file, const std::vector<std::string_view>& tok,
               std::int64_t line_no, PolygonSoup& soup) {
  const std::string where = " (line " + std::to_string(line_no) + ")";
  if (tok.size() < 2) fail(file, "tag" + where + " has no name");
  const std::string_view name = tok[1];
  if (name != "crease" && name != "corner") return false;
  const std::string what = "'t " + std::string(name) + "' tag" + where;
  if (tok.size() < 3) fail(file, what + " has no counts (expected e.g. 2/1)");
  std::int64_t counts[3] = {0, 0, 0};
  {
    std::string_view c = tok[2];
    int k = 0;
    for (; k < 3 && !c.empty(); ++k) {
      const std::size_t slash = c.find('/');
      if (!parse_int(c.substr(0, slash), counts[k]) || counts[k] < 0 || counts[k] > 1'000'000)
        fail(file, what + ": counts " + quote(tok[2]) + " are not ni/nf[/ns]");
      c = slash == std::string_view::npos ? std::string_view() : c.substr(slash + 1);
    }
    if (k < 2 || !c.empty()) fail(file, what + ": counts " + quote(tok[2]) + " are not ni/nf[/ns]");
  }
  const std::int64_t ni = counts[0], nf = counts[1], ns = counts[2];
  const bool crease = name == "crease";
  const std::int64_t items = crease ? ni / 2 : ni;
  if (ni < 1 || (crease && ni % 2 != 0) || (nf != 1 && nf != items) || ns != 0)
    fail(file, what + ": counts " + quote(tok[2]) +
                   (crease ? " must be 2k/1 or 2k/k (vertex pairs, one sharpness or one per pair)"
                           : " must be k/1 or k/k (vertices, one sharpness or one per vertex)"));
  if (static_cast<std::int64_t>(tok.size()) != 3 + ni + nf)
    fail(file, what + " has " + std::to_string(tok.size() - 3) + " values, its counts " +
                   quote(tok[2]) + " say " + std::to_string(ni + nf));
  std::vector<int> idx(static_cast<std::size_t>(ni));
  for (std::int64_t k = 0; k < ni; ++k) {
    std::int64_t i;
    const std::string_view t = tok[static_cast<std::size_t>(3 + k)];
    if (!parse_int(t, i)) fail(file, what + ": vertex " + quote(t) + why_not_int(t));
    if (i < 0 || i >= 2'000'000'000)
      fail(file, what + ": vertex " + quote(t) + " is not a 0-based vertex index");
    idx[static_cast<std::size_t>(k)] = static_cast<int>(i);
  }
  std::vector<double> sharp(static_cast<std::size_t>(nf));
  for (std::int64_t k = 0; k < nf; ++k) {
    const std::string_view t = tok[static_cast<std::size_t>(3 + ni + k)];
    double x;
    if (!parse_double(t, x) || !std::isfinite(x) || x < 0.0)
      fail(file, what + ": sharpness " + quote(t) + " is not a finite number >= 0");
    sharp[static_cast<std::size_t>(k)] = x;
  }
  for (std::int64_t k = 0; k < items; ++k) {
    const double sk = sharp[static_cast<std::size_t>(nf == 1 ? 0 : k)];
    if (crease) {
      soup.creases.push_back({idx[size_t(2 * k)], idx[size_t(2 * k + 1)], sk});
      soup.crease_lines.push_back(line_no);
    } else {
      soup.corners.push_back({idx[size_t(k)], sk});
      soup.corner_lines.push_back(line_no);
    }
  }
  return true;
}

}  // namespace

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
    } else if (kw == "t" && parse_tag(file, tok, lines.line_no(), soup)) {
      any_statement = true;
    } else {
      if (kw == "vt" || kw == "vn" || kw == "o" || kw == "g" || kw == "s" || kw == "usemtl" ||
          kw == "mtllib" || kw == "l" || kw == "p" || kw == "vp")
        any_statement = true;
      std::string key = kw == "t" && tok.size() > 1 ? "t " + std::string(tok[1].substr(0, 24))
                                                    : std::string(kw.substr(0, 16));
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
