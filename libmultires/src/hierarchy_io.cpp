#include "semireg/multires/hierarchy_io.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "semireg/domain/atomic_file.hpp"
#include "semireg/domain/error.hpp"
#include "semireg/domain/version.hpp"

namespace semireg::multires {

namespace {

constexpr char kMagic[8] = {'S', 'E', 'M', 'I', 'R', 'E', 'G', 'H'};
constexpr uint32_t kVersion = 1;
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
    if (v > 0xffffffffULL) throw InvalidInput("smr writer: count " + std::to_string(v) + " exceeds 32 bits");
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
  Reader(const std::string& path, const std::vector<unsigned char>& data, size_t end)
      : path_(path), data_(data), end_(end) {}
  [[noreturn]] void fail(const std::string& msg) const {
    throw InvalidInput(path_ + ": " + msg + " (at byte " + std::to_string(pos_) + ")");
  }
  void need(uint64_t n, const std::string& what) const {
    if (n > end_ - pos_)
      fail("truncated: " + what + " needs " + std::to_string(n) + " bytes, " + std::to_string(end_ - pos_) + " left");
  }
  template <class T>
  T pod(const std::string& what) {
    need(sizeof(T), what);
    unsigned char b[sizeof(T)];
    std::memcpy(b, data_.data() + pos_, sizeof(T));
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
    std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& path_;
  const std::vector<unsigned char>& data_;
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

void write_hierarchy(const Hierarchy& h, const std::string& path, const SmrWriteOptions& options) {
  options.validate();
  h.check(path);
  const LoopRefiner& r = *h.refiner;
  const int L = h.num_levels;
  const bool with_control = options.include_control_points && static_cast<int>(h.control.size()) == L;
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
  for (int j = 1; j < L; ++j) w.matrix(h.details[static_cast<size_t>(j)]);
  if (with_control)
    for (int j = 0; j < L; ++j) {
      const auto& c = h.control[static_cast<size_t>(j)];
      if (c.rows() != r.num_vertices(j) || !c.allFinite())
        throw InvalidInput(path + ": control points of level " + std::to_string(j) + " are inconsistent");
      w.matrix(c);
    }
  for (const domain::Color& c : h.colors)
    for (int k = 0; k < 3; ++k) w.pod(c[k]);
  nlohmann::ordered_json prov;
  prov["input_file"] = h.provenance.input_file;
  prov["input_hash"] = h.provenance.input_hash;
  prov["version"] = h.provenance.version.empty() ? std::string(semireg::version()) : h.provenance.version;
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
    out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  });
}

Hierarchy read_hierarchy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open hierarchy file");
  std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InvalidInput(path + ": read error");
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw InvalidInput(path + ": not a semireg hierarchy (.smr) file (bad magic)");
  if (data.size() < sizeof kMagic + 4 + 8)
    throw InvalidInput(path + ": truncated (" + std::to_string(data.size()) + " bytes)");
  {
    Reader head(path, data, data.size());
    head.text(sizeof kMagic, "magic");
    const uint32_t version = head.u32("version");
    if (version != kVersion)
      throw InvalidInput(path + ": format version " + std::to_string(version) + " is not supported (this is " +
                         std::to_string(kVersion) + ")");
  }
  const size_t body = data.size() - 8;
  Reader tail(path, data, data.size());
  uint64_t stored;
  std::memcpy(&stored, data.data() + body, 8);
  if (!little_endian_host()) {
    auto* b = reinterpret_cast<unsigned char*>(&stored);
    std::reverse(b, b + 8);
  }
  const uint64_t actual = fnv1a64(data.data(), body);
  if (stored != actual)
    throw InvalidInput(path + ": checksum mismatch (stored " + hex64(stored) + ", computed " + hex64(actual) +
                       "): the file is corrupted or truncated (" + std::to_string(data.size()) + " bytes)");

  Reader rd(path, data, body);
  rd.text(sizeof kMagic, "magic");
  rd.u32("version");
  const uint32_t flags = rd.u32("flags");
  if (flags & ~(kFlagColors | kFlagControl)) rd.fail("unknown flags " + std::to_string(flags));
  if (rd.u32("scheme") != kSchemeLoop) rd.fail("unsupported subdivision scheme (only 1 = Loop)");
  if (rd.u32("boundary") != kBoundaryEdgeAndCorner) rd.fail("unsupported boundary rule (only 2 = edge and corner)");
  if (rd.u32("corners") != kCornersOneFacePinned) rd.fail("unsupported corner rule (only 1)");
  if (rd.u32("frames") != kFrameLimitNormalFirstEdge) rd.fail("unsupported frame convention (only 1)");
  const uint32_t L = rd.u32("level count");
  if (L < 1 || L > kMaxLevelsInFile) rd.fail("level count " + std::to_string(L) + " outside [1, 8]");
  const uint32_t nv0 = rd.u32("base vertex count"), nf0 = rd.u32("base face count");
  std::vector<uint32_t> nv(L), nf(L);
  for (auto& n : nv) n = rd.u32("per-level vertex counts");
  for (auto& n : nf) n = rd.u32("per-level face counts");
  if (nv[0] != nv0 || nf[0] != nf0) rd.fail("per-level counts disagree with the base mesh counts");
  rd.need(uint64_t(nf0) * 12 + uint64_t(nv0) * 24, "base mesh");
  domain::TriMesh base;
  base.faces.resize(nf0);
  for (uint32_t f = 0; f < nf0; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = rd.u32("base faces");
      if (v >= nv0) rd.fail("base face " + std::to_string(f) + " has vertex index " + std::to_string(v) + " >= " + std::to_string(nv0));
      base.faces[f][k] = static_cast<int>(v);
    }
  Eigen::MatrixX3d p0 = rd.matrix(nv0, "base positions");
  base.positions.resize(nv0);
  for (uint32_t i = 0; i < nv0; ++i) base.positions[i] = p0.row(i).transpose();

  Hierarchy h;
  LoopOptions lo;
  lo.num_levels = static_cast<int>(L);
  try {
    h.refiner = std::make_shared<const LoopRefiner>(base, lo);
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": " + e.what());
  }
  for (uint32_t j = 0; j < L; ++j)
    if (nv[j] != static_cast<uint32_t>(h.refiner->num_vertices(int(j))) ||
        nf[j] != static_cast<uint32_t>(h.refiner->num_faces(int(j))))
      rd.fail("level " + std::to_string(j) + " counts (" + std::to_string(nv[j]) + " vertices, " +
              std::to_string(nf[j]) + " faces) disagree with the Loop refinement of the base");
  h.num_levels = static_cast<int>(L);
  h.base = base;
  h.details.resize(L);
  h.details[0].resize(0, 3);
  for (uint32_t j = 1; j < L; ++j) h.details[j] = rd.matrix(nv[j], "details of level " + std::to_string(j));
  if (flags & kFlagControl) {
    h.control.resize(L);
    for (uint32_t j = 0; j < L; ++j) h.control[j] = rd.matrix(nv[j], "control points of level " + std::to_string(j));
  }
  if (flags & kFlagColors) {
    const uint32_t n = nv[L - 1];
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
  if (rd.pos() != body) rd.fail(std::to_string(body - rd.pos()) + " unexpected bytes before the checksum");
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
