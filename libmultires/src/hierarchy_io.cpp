#include "semireg/multires/hierarchy_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/domain/io/atomic_file.hpp"
#include "semireg/domain/io/input_file.hpp"

namespace semireg::multires {

namespace {

constexpr char kMagic[8] = {'S', 'E', 'M', 'I', 'R', 'E', 'G', 'H'};
constexpr uint32_t kVersion = 2;        // written; 2 added the crease/corner section
constexpr uint32_t kOldestVersion = 1;  // still read
constexpr uint32_t kFlagColors = 1u << 0;
constexpr uint32_t kFlagControl = 1u << 1;
constexpr uint32_t kSchemeLoop = 1;
constexpr uint32_t kBoundaryEdgeAndCorner = 2;  // = OpenSubdiv Sdc VTX_BOUNDARY_EDGE_AND_CORNER
constexpr uint32_t kCornersOneFacePinned = 1;
constexpr uint32_t kFrameLimitNormalFirstEdge = 1;
constexpr int kMaxLevelsInFile = 8;

bool little_endian_host() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// Everything is assembled little-endian in memory, then written in one go.
class Writer {
 public:
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    buf_.insert(buf_.end(), c, c + n);
  }
  template <class T>
  void pod(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (!little_endian_host()) std::reverse(b, b + sizeof(T));
    bytes(b, sizeof(T));
  }
  void u32(uint64_t v) {
    if (v > 0xffffffffULL)
      throw InvalidInput("smr writer: count " + std::to_string(v) + " exceeds 32 bits");
    pod(static_cast<uint32_t>(v));
  }
  void matrix(const Eigen::MatrixX3d& m) {
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (int c = 0; c < 3; ++c) pod(m(i, c));
  }
  const std::vector<unsigned char>& data() const { return buf_; }

 private:
  std::vector<unsigned char> buf_;
};

class Reader {
 public:
  Reader(const std::string& path, const unsigned char* data, size_t end)
      : path_(path), data_(data), end_(end) {}
  [[noreturn]] void fail(const std::string& msg) const {
    throw InvalidInput(path_ + ": " + msg + " (at byte " + std::to_string(pos_) + ")");
  }
  void need(uint64_t n, const std::string& what) const {
    if (n > end_ - pos_)
      fail("truncated: " + what + " needs " + std::to_string(n) + " bytes, " +
           std::to_string(end_ - pos_) + " left");
  }
  template <class T>
  T pod(const std::string& what) {
    need(sizeof(T), what);
    unsigned char b[sizeof(T)];
    std::memcpy(b, data_ + pos_, sizeof(T));
    if (!little_endian_host()) std::reverse(b, b + sizeof(T));
    pos_ += sizeof(T);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  uint32_t u32(const std::string& what) { return pod<uint32_t>(what); }
  Eigen::MatrixX3d matrix(uint64_t rows, const std::string& what) {
    need(rows * 24, what);
    Eigen::MatrixX3d m(static_cast<Eigen::Index>(rows), 3);
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (int c = 0; c < 3; ++c) {
        double v = pod<double>(what);
        if (!std::isfinite(v)) fail(what + ": row " + std::to_string(i) + " is not finite");
        m(i, c) = v;
      }
    return m;
  }
  std::string text(uint64_t n, const std::string& what) {
    need(n, what);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& path_;
  const unsigned char* data_;
  size_t end_;
  size_t pos_ = 0;
};

std::string hex64(uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace

uint64_t fnv1a64(const void* data, size_t size, uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  uint64_t h = seed;
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hash_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open to hash");
  uint64_t h = 0xcbf29ce484222325ULL;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h = fnv1a64(buf.data(), static_cast<size_t>(in.gcount()), h);
  }
  if (in.bad()) throw InvalidInput(path + ": read error while hashing");
  return "fnv1a64:" + hex64(h);
}

namespace {
// Version 2: the base's crease and corner tags, as given (the refiner combines duplicates).
void write_tags(Writer& w, const domain::TriMesh& base) {
  w.u32(base.creases.size());
  for (const domain::CreaseEdge& c : base.creases) {
    w.u32(static_cast<uint64_t>(c.v0));
    w.u32(static_cast<uint64_t>(c.v1));
    w.pod(c.sharpness);
  }
  w.u32(base.corners.size());
  for (const domain::CornerVertex& c : base.corners) {
    w.u32(static_cast<uint64_t>(c.v));
    w.pod(c.sharpness);
  }
}
}  // namespace

void write_hierarchy(const Hierarchy& h, const std::string& path, const SmrWriteOptions& options) {
  options.validate();
  h.check(path);
  const LoopRefiner& r = *h.refiner;
  const int L = h.num_levels;
  const bool with_control =
      options.include_control_points && static_cast<int>(h.control.size()) == L;
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.u32(kVersion);
  w.u32((h.colors.empty() ? 0u : kFlagColors) | (with_control ? kFlagControl : 0u));
  w.u32(kSchemeLoop);
  w.u32(kBoundaryEdgeAndCorner);
  w.u32(kCornersOneFacePinned);
  w.u32(kFrameLimitNormalFirstEdge);
  w.u32(static_cast<uint64_t>(L));
  w.u32(static_cast<uint64_t>(h.base.num_vertices()));
  w.u32(static_cast<uint64_t>(h.base.num_faces()));
  for (int j = 0; j < L; ++j) w.u32(static_cast<uint64_t>(r.num_vertices(j)));
  for (int j = 0; j < L; ++j) w.u32(static_cast<uint64_t>(r.num_faces(j)));
  for (const domain::Face& f : h.base.faces)
    for (int k = 0; k < 3; ++k) w.u32(static_cast<uint64_t>(f[k]));
  for (const domain::Vec3& p : h.base.positions)
    for (int c = 0; c < 3; ++c) w.pod(p[c]);
  write_tags(w, h.base);
  for (int j = 1; j < L; ++j) w.matrix(h.details[static_cast<size_t>(j)]);
  if (with_control)
    for (int j = 0; j < L; ++j) {
      const auto& c = h.control[static_cast<size_t>(j)];
      if (c.rows() != r.num_vertices(j) || !c.allFinite())
        throw InvalidInput(path + ": control points of level " + std::to_string(j) +
                           " are inconsistent");
      w.matrix(c);
    }
  for (const domain::Color& c : h.colors)
    for (int k = 0; k < 3; ++k) w.pod(c[k]);
  nlohmann::ordered_json prov;
  prov["input_file"] = h.provenance.input_file;
  prov["input_hash"] = h.provenance.input_hash;
  prov["version"] =
      h.provenance.version.empty() ? std::string(semireg::version()) : h.provenance.version;
  prov["writer"] = std::string("semireg ") + semireg::version();
  if (!h.provenance.options_json.empty()) {
    try {
      prov["options"] = nlohmann::ordered_json::parse(h.provenance.options_json);
    } catch (const nlohmann::json::exception& e) {
      throw InvalidInput(path + ": provenance options are not valid JSON: " + e.what());
    }
  } else {
    prov["options"] = nlohmann::ordered_json::object();
  }
  const std::string text = prov.dump();
  w.u32(text.size());
  w.bytes(text.data(), text.size());
  const uint64_t sum = fnv1a64(w.data().data(), w.data().size());
  w.pod(sum);
  const auto& data = w.data();
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(data.data()),
              static_cast<std::streamsize>(data.size()));
  });
}

namespace {

constexpr size_t kFixedHeader = sizeof kMagic + 10 * 4;  // magic, version .. F_0

// Per-level counts of uniform Loop refinement from the base: every edge gains a vertex, every
// face splits into four and every edge into two, plus three inner edges per face. Exact for
// any triangle mesh (OpenSubdiv numbers a non-manifold edge once, too).
struct ExpectedCounts {
  std::vector<uint64_t> vertices, faces;
};
ExpectedCounts loop_counts(uint64_t v0, uint64_t e0, uint64_t f0, uint32_t levels) {
  ExpectedCounts c;
  uint64_t v = v0, e = e0, f = f0;
  for (uint32_t j = 0; j < levels; ++j) {
    c.vertices.push_back(v);
    c.faces.push_back(f);
    v += e;
    e = 2 * e + 3 * f;
    f *= 4;
  }
  return c;
}

// The header up to the per-level counts, with every count checked against F_j = F_0 4^j and
// against the bytes the file holds, before any of them sizes an allocation.
struct SmrHeader {
  uint32_t version = 0, flags = 0, levels = 0;
  std::vector<uint32_t> nv, nf;
};
SmrHeader read_header(Reader& rd, size_t body) {
  SmrHeader h;
  rd.text(sizeof kMagic, "magic");
  h.version = rd.u32("version");
  h.flags = rd.u32("flags");
  // Never ignored: a flag may add a block, and skipping it would misread what follows.
  if (const uint32_t unknown = h.flags & ~(kFlagColors | kFlagControl))
    rd.fail("unknown flag bits " + hex64(unknown).substr(8) +
            " (this reader knows bits 0 and 1); a newer writer may have added a block");
  if (rd.u32("scheme") != kSchemeLoop) rd.fail("unsupported subdivision scheme (only 1 = Loop)");
  if (rd.u32("boundary") != kBoundaryEdgeAndCorner)
    rd.fail("unsupported boundary rule (only 2 = edge and corner)");
  if (rd.u32("corners") != kCornersOneFacePinned) rd.fail("unsupported corner rule (only 1)");
  if (rd.u32("frames") != kFrameLimitNormalFirstEdge)
    rd.fail("unsupported frame convention (only 1)");
  h.levels = rd.u32("level count");
  if (h.levels < 1 || h.levels > kMaxLevelsInFile)
    rd.fail("level count " + std::to_string(h.levels) + " outside [1, 8]");
  const uint32_t nv0 = rd.u32("base vertex count"), nf0 = rd.u32("base face count");
  h.nv.resize(h.levels);
  h.nf.resize(h.levels);
  for (auto& n : h.nv) n = rd.u32("per-level vertex counts");
  for (auto& n : h.nf) n = rd.u32("per-level face counts");
  if (h.nv[0] != nv0 || h.nf[0] != nf0)
    rd.fail("per-level counts disagree with the base mesh counts");
  for (uint32_t j = 1; j < h.levels; ++j)
    if (uint64_t(h.nf[j]) != uint64_t(nf0) << (2 * j))
      rd.fail("level " + std::to_string(j) + " has " + std::to_string(h.nf[j]) +
              " faces, not F_0 * 4^" + std::to_string(j) + " = " +
              std::to_string(uint64_t(nf0) << (2 * j)));
  // Bytes the counts need, all in 64 bits (at most 8 levels of 2^32 vertices: no overflow).
  uint64_t need = uint64_t(nf0) * 12 + uint64_t(nv0) * 24 + 4;
  if (h.version >= 2) need += 8;  // crease and corner counts
  for (uint32_t j = 1; j < h.levels; ++j) need += uint64_t(h.nv[j]) * 24;
  if (h.flags & kFlagControl)
    for (uint32_t j = 0; j < h.levels; ++j) need += uint64_t(h.nv[j]) * 24;
  if (h.flags & kFlagColors) need += uint64_t(h.nv[h.levels - 1]) * 12;
  if (need > body - rd.pos())
    rd.fail("the counts in the header (" + std::to_string(h.levels) + " levels, " +
            std::to_string(h.nv[h.levels - 1]) + " finest vertices) need " + std::to_string(need) +
            " more bytes, the file holds " + std::to_string(body - rd.pos()));
  return h;
}

double read_sharpness(Reader& rd, const std::string& what) {
  const double s = rd.pod<double>(what);
  if (!std::isfinite(s) || s < 0.0) rd.fail(what + " has sharpness that is not finite and >= 0");
  return s;
}

// The crease and corner section (version 2); counts checked against the bytes left before they
// size anything, indices against the base. Whether a crease is an edge the refiner checks.
void read_tags(Reader& rd, uint32_t nv0, domain::TriMesh* base) {
  const uint32_t nc = rd.u32("crease count");
  rd.need(uint64_t(nc) * 16 + 4, "creases");
  base->creases.resize(nc);
  for (uint32_t i = 0; i < nc; ++i) {
    domain::CreaseEdge& c = base->creases[i];
    const std::string what = "crease " + std::to_string(i);
    const uint32_t a = rd.u32(what), b = rd.u32(what);
    if (a >= nv0 || b >= nv0 || a == b)
      rd.fail(what + " (" + std::to_string(a) + ", " + std::to_string(b) +
              ") does not name two distinct base vertices below " + std::to_string(nv0));
    c.v0 = static_cast<int>(a);
    c.v1 = static_cast<int>(b);
    c.sharpness = read_sharpness(rd, what);
  }
  const uint32_t nk = rd.u32("corner count");
  rd.need(uint64_t(nk) * 12, "corners");
  base->corners.resize(nk);
  for (uint32_t i = 0; i < nk; ++i) {
    const std::string what = "corner " + std::to_string(i);
    const uint32_t v = rd.u32(what);
    if (v >= nv0) rd.fail(what + " has vertex " + std::to_string(v) + " >= " + std::to_string(nv0));
    base->corners[i].v = static_cast<int>(v);
    base->corners[i].sharpness = read_sharpness(rd, what);
  }
}

domain::TriMesh read_base(Reader& rd, const SmrHeader& head) {
  const uint32_t nv0 = head.nv[0], nf0 = head.nf[0];
  domain::TriMesh base;
  base.faces.resize(nf0);
  for (uint32_t f = 0; f < nf0; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = rd.u32("base faces");
      if (v >= nv0)
        rd.fail("base face " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                " >= " + std::to_string(nv0));
      base.faces[f][k] = static_cast<int>(v);
    }
  Eigen::MatrixX3d p0 = rd.matrix(nv0, "base positions");
  base.positions.resize(nv0);
  for (uint32_t i = 0; i < nv0; ++i) base.positions[i] = p0.row(i).transpose();
  if (head.version >= 2) read_tags(rd, nv0, &base);
  const ExpectedCounts expected =
      loop_counts(nv0, static_cast<uint64_t>(domain::count_edges(base)), nf0, head.levels);
  for (uint32_t j = 1; j < head.levels; ++j)
    if (head.nv[j] != expected.vertices[j])
      rd.fail("level " + std::to_string(j) + " has " + std::to_string(head.nv[j]) +
              " vertices, the Loop refinement of the base has " +
              std::to_string(expected.vertices[j]));
  return base;
}

void check_magic_and_version(const std::string& path, const unsigned char* data, size_t size) {
  if (size < sizeof kMagic || std::memcmp(data, kMagic, sizeof kMagic) != 0)
    throw InvalidInput(path + ": not a semireg hierarchy (.smr) file (bad magic)");
  if (size < sizeof kMagic + 4 + 8)
    throw InvalidInput(path + ": truncated (" + std::to_string(size) + " bytes)");
  uint32_t version;
  std::memcpy(&version, data + sizeof kMagic, 4);
  if (!little_endian_host()) {
    auto* b = reinterpret_cast<unsigned char*>(&version);
    std::reverse(b, b + 4);
  }
  if (version < kOldestVersion || version > kVersion)
    throw InvalidInput(path + ": format version " + std::to_string(version) +
                       " is not supported (this reads " + std::to_string(kOldestVersion) + " to " +
                       std::to_string(kVersion) +
                       (version > kVersion ? "; a newer semireg wrote it)" : ")"));
}

}  // namespace

Hierarchy read_hierarchy(const std::string& path) {
  InputFile in(path, "hierarchy (.smr) file");
  // Magic and version before the rest is read: a large file of another kind costs 20 bytes.
  std::vector<unsigned char> data(
      static_cast<size_t>(std::min<uint64_t>(in.size(), sizeof kMagic + 4 + 8)));
  in.read(data.data(), data.size());
  check_magic_and_version(path, data.data(), data.size());
  const size_t head = data.size();
  data.resize(static_cast<size_t>(in.size()));
  in.read(data.data() + head, data.size() - head);
  return parse_hierarchy(path, data.data(), data.size());
}

Hierarchy parse_hierarchy(const std::string& path, const unsigned char* data, size_t size) {
  check_magic_and_version(path, data, size);
  const size_t body = size - 8;
  uint64_t stored;
  std::memcpy(&stored, data + body, 8);
  if (!little_endian_host()) {
    auto* b = reinterpret_cast<unsigned char*>(&stored);
    std::reverse(b, b + 8);
  }
  const uint64_t actual = fnv1a64(data, body);
  if (stored != actual)
    throw InvalidInput(path + ": checksum mismatch (stored " + hex64(stored) + ", computed " +
                       hex64(actual) + "): the file is corrupted or truncated (" +
                       std::to_string(size) + " bytes)");
  if (body < kFixedHeader)
    throw InvalidInput(path + ": truncated (" + std::to_string(size) + " bytes)");

  Reader rd(path, data, body);
  const SmrHeader head = read_header(rd, body);
  const uint32_t L = head.levels;
  domain::TriMesh base = read_base(rd, head);

  check_hierarchy_memory(head.nf[0], static_cast<int>(L), HierarchyUse::read, path,
                         "read it on a machine with more memory");
  Hierarchy h;
  LoopOptions lo;
  lo.num_levels = static_cast<int>(L);
  try {
    h.refiner = std::make_shared<const LoopRefiner>(base, lo);
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": " + e.what());
  }
  for (uint32_t j = 0; j < L; ++j)
    if (head.nv[j] != static_cast<uint32_t>(h.refiner->num_vertices(int(j))) ||
        head.nf[j] != static_cast<uint32_t>(h.refiner->num_faces(int(j))))
      rd.fail("level " + std::to_string(j) + " counts (" + std::to_string(head.nv[j]) +
              " vertices, " + std::to_string(head.nf[j]) +
              " faces) disagree with the Loop refinement of the base");
  h.num_levels = static_cast<int>(L);
  h.base = base;
  h.details.resize(L);
  h.details[0].resize(0, 3);
  for (uint32_t j = 1; j < L; ++j)
    h.details[j] = rd.matrix(head.nv[j], "details of level " + std::to_string(j));
  if (head.flags & kFlagControl) {
    h.control.resize(L);
    for (uint32_t j = 0; j < L; ++j)
      h.control[j] = rd.matrix(head.nv[j], "control points of level " + std::to_string(j));
  }
  if (head.flags & kFlagColors) {
    const uint32_t n = head.nv[L - 1];
    rd.need(uint64_t(n) * 12, "colours");
    h.colors.resize(n);
    for (uint32_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        float c = rd.pod<float>("colours");
        if (!std::isfinite(c)) rd.fail("colour " + std::to_string(i) + " is not finite");
        h.colors[i][k] = c;
      }
  }
  const uint32_t len = rd.u32("provenance length");
  const std::string text = rd.text(len, "provenance");
  if (rd.pos() != body)
    rd.fail(std::to_string(body - rd.pos()) + " unexpected bytes before the checksum");
  try {
    nlohmann::ordered_json prov = nlohmann::ordered_json::parse(text);
    h.provenance.input_file = prov.value("input_file", "");
    h.provenance.input_hash = prov.value("input_hash", "");
    h.provenance.version = prov.value("version", "");
    if (prov.contains("options") && !(prov["options"].is_object() && prov["options"].empty()))
      h.provenance.options_json = prov["options"].dump();
  } catch (const nlohmann::json::exception& e) {
    throw InvalidInput(path + ": provenance is not valid JSON: " + e.what());
  }
  // Stored control points are the exact ones that were written; otherwise synthesise.
  if (h.control.empty()) h.resynthesize();
  h.check(path);
  return h;
}

}  // namespace semireg::multires
