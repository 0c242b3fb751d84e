// PLY reader: ascii, binary_little_endian, binary_big_endian. Reads vertex x/y/z and
// red/green/blue (uchar 0-255 or float 0-1), face vertex_indices / vertex_index lists, crease
// tags as an `edge` element with vertex1 / vertex2 / crease (the sharpness; what semireg's
// writer writes) and corner tags as a `corner` element with vertex / corner; every other
// element and property is skipped by its declared type.
#include <cstring>
#include <string>

#include "io/io_detail.hpp"

namespace semireg::domain::detail {

namespace {

enum class Type { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

bool parse_type(std::string_view s, Type& t) {
  if (s == "char" || s == "int8")
    t = Type::kInt8;
  else if (s == "uchar" || s == "uint8")
    t = Type::kUInt8;
  else if (s == "short" || s == "int16")
    t = Type::kInt16;
  else if (s == "ushort" || s == "uint16")
    t = Type::kUInt16;
  else if (s == "int" || s == "int32")
    t = Type::kInt32;
  else if (s == "uint" || s == "uint32")
    t = Type::kUInt32;
  else if (s == "float" || s == "float32")
    t = Type::kFloat32;
  else if (s == "double" || s == "float64")
    t = Type::kFloat64;
  else
    return false;
  return true;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUInt8:
      return 1;
    case Type::kInt16:
    case Type::kUInt16:
      return 2;
    case Type::kInt32:
    case Type::kUInt32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 1;
}

bool is_float(Type t) { return t == Type::kFloat32 || t == Type::kFloat64; }

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUInt8;
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> props;
};

// Reads values one at a time from the body, ascii or binary, with bounds checks.
class Body {
 public:
  Body(const std::string& file, std::string_view data, bool ascii, bool big_endian)
      : file_(file), data_(data), ascii_(ascii), big_(big_endian) {}

  //! Reads one value of type t as a double; `what` names the element for messages.
  double read(Type t, const std::string& what) {
    if (ascii_) {
      std::string_view tok = next_token();
      if (tok.empty()) fail(file_, "truncated: file ends inside " + what);
      double v;
      if (!parse_double(tok, v)) fail(file_, what + ": " + quote(tok) + " is not a number");
      if (!is_float(t) && (v != std::floor(v) || std::fabs(v) > 4294967295.0))
        fail(file_, what + ": " + quote(tok) + " is not an integer of the declared type");
      return v;
    }
    const std::size_t n = type_size(t);
    if (pos_ + n > data_.size()) fail(file_, "truncated: file ends inside " + what);
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const std::uint16_t probe = 1;
    const bool host_little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    if (big_ == host_little) std::reverse(b, b + n);
    switch (t) {
      case Type::kInt8: {
        std::int8_t x;
        std::memcpy(&x, b, 1);
        return x;
      }
      case Type::kUInt8:
        return b[0];
      case Type::kInt16: {
        std::int16_t x;
        std::memcpy(&x, b, 2);
        return x;
      }
      case Type::kUInt16: {
        std::uint16_t x;
        std::memcpy(&x, b, 2);
        return x;
      }
      case Type::kInt32: {
        std::int32_t x;
        std::memcpy(&x, b, 4);
        return x;
      }
      case Type::kUInt32: {
        std::uint32_t x;
        std::memcpy(&x, b, 4);
        return x;
      }
      case Type::kFloat32: {
        float x;
        std::memcpy(&x, b, 4);
        return x;
      }
      case Type::kFloat64: {
        double x;
        std::memcpy(&x, b, 8);
        return x;
      }
    }
    return 0.0;
  }

  std::size_t remaining() const { return data_.size() - std::min(pos_, data_.size()); }
  bool at_end() {
    if (ascii_) {
      while (pos_ < data_.size() && is_space(data_[pos_])) ++pos_;
    }
    return pos_ >= data_.size();
  }

 private:
  std::string_view next_token() {
    while (pos_ < data_.size() && is_space(data_[pos_])) ++pos_;
    std::size_t b = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    return data_.substr(b, pos_ - b);
  }
  const std::string& file_;
  std::string_view data_;
  bool ascii_, big_;
  std::size_t pos_ = 0;
};

struct Header {
  std::vector<Element> elements;
  bool ascii = false, big_endian = false;
  std::size_t body_start = 0;  //!< offset of the first byte after the header
};

Property parse_property(const std::string& file, const std::vector<std::string_view>& tok,
                        const std::string& where) {
  Property p;
  if (tok.size() >= 5 && tok[1] == "list") {
    p.is_list = true;
    if (!parse_type(tok[2], p.count_type) || !parse_type(tok[3], p.type))
      fail(file, "unknown property type" + where);
    if (is_float(p.count_type)) fail(file, "list count type must be an integer type" + where);
    p.name = std::string(tok[4]);
  } else if (tok.size() >= 3) {
    if (!parse_type(tok[1], p.type)) fail(file, "unknown property type " + quote(tok[1]) + where);
    p.name = std::string(tok[2]);
  } else {
    fail(file, "bad property line" + where);
  }
  return p;
}

Header parse_header(const std::string& file, std::string_view text) {
  if (text.substr(0, 3) != "ply" || text.size() < 4 || (text[3] != '\n' && text[3] != '\r'))
    fail(file, "not a PLY file: it does not start with the line 'ply'");
  // Header lines end as the first one does. A CR-only header's "end_header\r" may be followed
  // by binary data starting with byte 0x0A, which is then data, not part of a "\r\n".
  const bool cr_only = text[3] == '\r' && text.compare(3, 2, "\r\n") != 0;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  lines.next(line);
  Header h;
  bool have_format = false, ended = false;
  while (lines.next(line)) {
    split(line, tok);
    if (tok.empty()) continue;
    auto where = [&] { return " (header line " + std::to_string(lines.line_no()) + ")"; };
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "format") {
      if (tok.size() < 2) fail(file, "bad format line" + where());
      if (tok[1] == "ascii")
        h.ascii = true;
      else if (tok[1] == "binary_little_endian")
        h.big_endian = false;
      else if (tok[1] == "binary_big_endian")
        h.big_endian = true;
      else
        fail(file, "unknown PLY format " + quote(tok[1]) + where());
      have_format = true;
    } else if (tok[0] == "element") {
      std::int64_t n;
      if (tok.size() < 3 || !parse_int(tok[2], n) || n < 0)
        fail(file, "bad element line" + where() + ": expected 'element <name> <count>'");
      if (n > 2'000'000'000)
        fail(file, "element " + quote(tok[1]) + " announces " + std::to_string(n) +
                       " items, more than semireg can index");
      h.elements.push_back({std::string(tok[1]), n, {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) fail(file, "property before any element" + where());
      h.elements.back().props.push_back(parse_property(file, tok, where()));
    } else {
      fail(file, "unexpected header line " + quote(line) + where());
    }
  }
  if (!ended) fail(file, "truncated: the PLY header has no 'end_header'");
  if (!have_format) fail(file, "the PLY header has no 'format' line");
  h.body_start = lines.pos() - (cr_only && lines.terminator() == 2 ? 1 : 0);
  return h;
}

// The fewest bytes one item of `el` takes in the body (bounds the reservations).
std::size_t min_item_bytes(const Element& el, bool ascii) {
  std::size_t min_bytes = ascii ? 2 * el.props.size() : 0;
  for (const Property& p : el.props)
    min_bytes += ascii ? 0 : (p.is_list ? type_size(p.count_type) : type_size(p.type));
  return min_bytes;
}

// Reads (and drops) the values of one list property.
void skip_list(const std::string& file, Body& body, const Property& p, const std::string& what) {
  double n = body.read(p.count_type, what);
  if (n < 0) fail(file, what + ": negative list length");
  for (std::int64_t q = 0; q < static_cast<std::int64_t>(n); ++q) body.read(p.type, what);
}

// Reads one item of `el`: its scalar properties into vals[k] (k = the property's index), its
// lists dropped.
void read_scalars(const std::string& file, const Element& el, Body& body, const std::string& what,
                  std::vector<double>& vals) {
  for (std::size_t k = 0; k < el.props.size(); ++k) {
    const Property& p = el.props[k];
    if (p.is_list)
      skip_list(file, body, p, what);
    else
      vals[k] = body.read(p.type, what);
  }
}

void read_vertices(const std::string& file, const Element& el, bool ascii, Body& body,
                   PolygonSoup& soup) {
  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1;
  for (std::size_t k = 0; k < el.props.size(); ++k) {
    const std::string& n = el.props[k].name;
    if (el.props[k].is_list) continue;
    if (n == "x")
      ix = static_cast<int>(k);
    else if (n == "y")
      iy = static_cast<int>(k);
    else if (n == "z")
      iz = static_cast<int>(k);
    else if (n == "red" || n == "r" || n == "diffuse_red")
      ir = static_cast<int>(k);
    else if (n == "green" || n == "g" || n == "diffuse_green")
      ig = static_cast<int>(k);
    else if (n == "blue" || n == "b" || n == "diffuse_blue")
      ib = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(file, "the vertex element lacks x, y or z");
  const bool color = ir >= 0 && ig >= 0 && ib >= 0;
  const std::size_t min_bytes = min_item_bytes(el, ascii);
  soup.positions.reserve(capped(el.count, body.remaining(), min_bytes));
  if (color) soup.colors.reserve(capped(el.count, body.remaining(), min_bytes));
  std::vector<double> vals(el.props.size());
  for (std::int64_t v = 0; v < el.count; ++v) {
    const std::string what = "vertex " + std::to_string(v);
    read_scalars(file, el, body, what, vals);
    soup.positions.emplace_back(vals[ix], vals[iy], vals[iz]);
    if (color) {
      Color c;
      const int ic[3] = {ir, ig, ib};
      for (int q = 0; q < 3; ++q) {
        const double x = vals[ic[q]];
        const bool f = is_float(el.props[ic[q]].type);
        c[q] = static_cast<float>(std::clamp(f ? x : x / 255.0, 0.0, 1.0));
      }
      soup.colors.push_back(c);
    }
  }
}

void read_faces(const std::string& file, const Element& el, bool ascii, Body& body,
                PolygonSoup& soup) {
  int il = -1;
  for (std::size_t k = 0; k < el.props.size(); ++k)
    if (el.props[k].is_list &&
        (el.props[k].name == "vertex_indices" || el.props[k].name == "vertex_index"))
      il = static_cast<int>(k);
  if (il < 0) fail(file, "the face element has no vertex_indices list");
  if (is_float(el.props[il].type)) fail(file, "face vertex_indices must be integers");
  soup.offsets.reserve(capped(el.count, body.remaining(), min_item_bytes(el, ascii)) + 1);
  for (std::int64_t f = 0; f < el.count; ++f) {
    const std::string what = "face " + std::to_string(f);
    for (std::size_t k = 0; k < el.props.size(); ++k) {
      const Property& p = el.props[k];
      if (!p.is_list) {
        body.read(p.type, what);
        continue;
      }
      if (static_cast<int>(k) != il) {
        skip_list(file, body, p, what);
        continue;
      }
      double n = body.read(p.count_type, what);
      if (n < 0) fail(file, what + ": negative list length");
      if (n < 3)
        fail(file, what + " has " + std::to_string(static_cast<std::int64_t>(n)) +
                       " vertices (at least 3 needed)");
      for (std::int64_t q = 0; q < static_cast<std::int64_t>(n); ++q) {
        // Any PLY integer type (up to uint32) is exact in an int64.
        const auto written = static_cast<std::int64_t>(body.read(p.type, what));
        soup.push_index(written, written);
      }
    }
    soup.offsets.push_back(static_cast<std::int64_t>(soup.indices.size()));
  }
}

// The index of the scalar property `name` of `el`, -1 if it has none.
int scalar_property(const Element& el, const char* name) {
  for (std::size_t k = 0; k < el.props.size(); ++k)
    if (!el.props[k].is_list && el.props[k].name == name) return static_cast<int>(k);
  return -1;
}

// An element that carries crease tags: `edge` with integer vertex1, vertex2 and a crease
// sharpness, or `corner` with an integer vertex and a corner sharpness. An edge element without
// a sharpness (a wireframe) is no tag list.
bool is_tag_element(const Element& el) {
  const bool edge = el.name == "edge";
  if (!edge && el.name != "corner") return false;
  const int a = scalar_property(el, edge ? "vertex1" : "vertex");
  const int b = edge ? scalar_property(el, "vertex2") : a;
  const int s = scalar_property(el, edge ? "crease" : "corner");
  return a >= 0 && b >= 0 && s >= 0 && !is_float(el.props[a].type) && !is_float(el.props[b].type);
}

// Crease (`edge`) or corner tags, with the item index as their "line" for messages; items with
// sharpness 0 are no tags (PLY edge lists often carry every edge).
void read_tags(const std::string& file, const Element& el, Body& body, PolygonSoup& soup) {
  const bool edge = el.name == "edge";
  const int ia = scalar_property(el, edge ? "vertex1" : "vertex");
  const int ib = edge ? scalar_property(el, "vertex2") : ia;
  const int is = scalar_property(el, edge ? "crease" : "corner");
  std::vector<double> vals(el.props.size());
  for (std::int64_t i = 0; i < el.count; ++i) {
    const std::string what = el.name + " " + std::to_string(i);
    read_scalars(file, el, body, what, vals);
    const double s = vals[is];
    if (!(s >= 0.0)) fail(file, what + ": sharpness " + std::to_string(s) + " (must be >= 0)");
    if (s == 0.0) continue;
    const double a = vals[ia], b = vals[ib];
    if (a < 0 || b < 0 || a > 2e9 || b > 2e9) fail(file, what + ": vertex index out of range");
    if (edge) {
      soup.creases.push_back({static_cast<int>(a), static_cast<int>(b), s});
      soup.crease_lines.push_back(i);
    } else {
      soup.corners.push_back({static_cast<int>(a), s});
      soup.corner_lines.push_back(i);
    }
  }
  soup.tags_from_ply = true;
}

// Skips other elements (edges, materials...) value by value: binary needs their sizes.
void skip_element(const std::string& file, const Element& el, Body& body, ReadReport& report) {
  if (el.count > 0)
    report.warnings.push_back("PLY element '" + el.name + "' (" + std::to_string(el.count) +
                              " items) ignored");
  // An element without properties has no data to skip, whatever its (maybe absurd) count:
  // looping over it would only spin (fuzz: "element vertexe 0367236804" took > 10 s).
  if (el.props.empty()) return;
  for (std::int64_t i = 0; i < el.count; ++i) {
    const std::string what = el.name + " " + std::to_string(i);
    for (const Property& p : el.props) {
      if (p.is_list)
        skip_list(file, body, p, what);
      else
        body.read(p.type, what);
    }
  }
}

}  // namespace

PolygonSoup parse_ply(const std::string& file, std::string_view text, ReadReport& report) {
  const Header h = parse_header(file, text);
  report.format = h.ascii ? "ply-ascii" : "ply-binary";
  Body body(file, text.substr(std::min(h.body_start, text.size())), h.ascii, h.big_endian);
  PolygonSoup soup;
  bool seen_vertex = false;
  std::int64_t num_vertices = 0, num_polygons = 0;
  for (const Element& el : h.elements) {
    if (el.name == "vertex") {
      if (seen_vertex) fail(file, "two vertex elements");
      seen_vertex = true;
      num_vertices = el.count;
      read_vertices(file, el, h.ascii, body, soup);
    } else if (el.name == "face") {
      if (!seen_vertex) fail(file, "the face element comes before the vertex element");
      num_polygons = el.count;
      read_faces(file, el, h.ascii, body, soup);
    } else if (is_tag_element(el)) {
      read_tags(file, el, body, soup);
    } else {
      skip_element(file, el, body, report);
    }
  }
  if (!seen_vertex) fail(file, "the PLY file has no vertex element");
  if (!body.at_end())
    report.trailing_content =
        std::to_string(body.remaining()) + " bytes after the last element the PLY header announces";
  report.num_input_vertices = static_cast<int>(num_vertices);
  report.num_input_polygons = static_cast<int>(num_polygons);
  return soup;
}

}  // namespace semireg::domain::detail
