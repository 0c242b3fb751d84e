#include "semireg/multires/loop_refiner.hpp"

#include <opensubdiv/far/error.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <unordered_map>

#include "semireg/domain/core/error.hpp"

namespace semireg::multires {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

constexpr int kMaxLevels = kMaxLoopLevels;

// OpenSubdiv reports through a global C callback: collect the text per thread and turn it into
// an exception after the call returns (throwing through OpenSubdiv's frames is not safe).
thread_local std::string t_osd_errors;
void osd_error(Far::ErrorType, const char* message) {
  if (!t_osd_errors.empty()) t_osd_errors += "; ";
  t_osd_errors += message ? message : "(no message)";
}
void osd_warning(const char*) {}  // warnings are informational; the checks below are stricter
void install_callbacks() {
  static std::once_flag once;
  std::call_once(once, [] {
    Far::SetErrorCallback(osd_error);
    Far::SetWarningCallback(osd_warning);
  });
}
std::string take_osd_errors() {
  std::string s;
  s.swap(t_osd_errors);
  return s;
}

// Primvar type for PrimvarRefiner: three doubles. Clear / AddWithWeight are the names
// OpenSubdiv's PrimvarRefiner calls.
struct P3 {
  double v[3];
  // NOLINTNEXTLINE(readability-identifier-naming)
  void Clear(void* = nullptr) { v[0] = v[1] = v[2] = 0.0; }
  // NOLINTNEXTLINE(readability-identifier-naming)
  void AddWithWeight(const P3& s, double w) {
    v[0] += w * s.v[0];
    v[1] += w * s.v[1];
    v[2] += w * s.v[2];
  }
};

std::vector<P3> to_p3(const Eigen::MatrixX3d& m) {
  std::vector<P3> out(static_cast<size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (int c = 0; c < 3; ++c) out[static_cast<size_t>(i)].v[c] = m(i, c);
  return out;
}
Eigen::MatrixX3d from_p3(const std::vector<P3>& p) {
  Eigen::MatrixX3d m(static_cast<Eigen::Index>(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i)
    for (int c = 0; c < 3; ++c) m(static_cast<Eigen::Index>(i), c) = p[i].v[c];
  return m;
}

[[noreturn]] void bad_topology(const std::string& what) {
  throw InvalidInput("loop refiner: base mesh " + what);
}

// Rejects what Loop refinement cannot represent faithfully: the refiner accepts non-manifold
// input, but the hierarchy (frames, resampling, the .smr) assumes a manifold oriented surface.
// Returns the pinned corners (boundary vertices with exactly one incident face).
std::vector<int> check_topology(const domain::TriMesh& base) {
  const int nv = base.num_vertices();
  const int nf = base.num_faces();
  if (nf == 0) bad_topology("has no faces");
  std::vector<int> valence(static_cast<size_t>(nv), 0);
  for (int f = 0; f < nf; ++f) {
    const domain::Face& t = base.faces[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv) {
        std::ostringstream os;
        os << "face " << f << " has vertex index " << t[k] << " out of range [0, " << nv << ")";
        bad_topology(os.str());
      }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      bad_topology("face " + std::to_string(f) + " repeats a vertex (degenerate triangle)");
    for (int k = 0; k < 3; ++k) ++valence[static_cast<size_t>(t[k])];
  }
  for (int v = 0; v < nv; ++v)
    if (valence[static_cast<size_t>(v)] == 0)
      bad_topology("vertex " + std::to_string(v) + " is used by no face");

  // Directed edges: each at most once (else a non-manifold edge or flipped orientation).
  auto key = [](int a, int b) {
    return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
  };
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(3 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const domain::Face& t = base.faces[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      auto [it, fresh] = directed.emplace(key(a, b), f);
      if (!fresh) {
        std::ostringstream os;
        os << "has edge (" << a << ", " << b << ") twice in the same direction (faces "
           << it->second << " and " << f
           << "): non-manifold edge or inconsistent orientation; Loop refinement needs a "
              "manifold, consistently oriented triangle mesh";
        bad_topology(os.str());
      }
    }
  }
  // Vertex manifoldness: the link of every vertex (opposite edges b->c of its faces) is one
  // path or one cycle.
  std::vector<std::vector<std::pair<int, int>>> link(static_cast<size_t>(nv));
  for (const domain::Face& t : base.faces)
    for (int k = 0; k < 3; ++k)
      link[static_cast<size_t>(t[k])].emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
  std::vector<int> corners;
  for (int v = 0; v < nv; ++v) {
    const auto& l = link[static_cast<size_t>(v)];
    std::unordered_map<int, int> next;
    std::unordered_map<int, int> indeg;
    for (auto [b, c] : l) {
      next[b] = c;
      ++indeg[c];
      indeg.emplace(b, 0);
    }
    int start = l.front().first, num_starts = 0;
    for (auto [u, d] : indeg)
      if (d == 0) {
        start = u;
        ++num_starts;
      }
    size_t walked = 0;
    int u = start;
    while (walked <= l.size()) {
      auto it = next.find(u);
      if (it == next.end()) break;
      u = it->second;
      ++walked;
      if (u == start) break;
    }
    if (num_starts > 1 || walked != l.size()) {
      std::ostringstream os;
      os << "vertex " << v << " is non-manifold (its " << l.size()
         << " incident faces form more than one fan); Loop refinement needs a manifold mesh";
      bad_topology(os.str());
    }
    if (num_starts == 1 && l.size() == 1) corners.push_back(v);
  }
  return corners;
}

// The base's sharp-feature tags as OpenSubdiv takes them: every crease an interior or boundary
// edge of the base, finite sharpness >= 0 (clamped to SHARPNESS_INFINITE), duplicates combined
// with max, sharpness 0 dropped; user corners combined with the pinned boundary corners by max.
struct BaseTags {
  std::vector<int> crease_pairs;
  std::vector<float> crease_weights;
  std::vector<int> corners;
  std::vector<float> corner_weights;
  std::vector<domain::CreaseEdge> creases;     // level 0, as the writers see them
  std::vector<domain::CornerVertex> corners0;  // user corners of level 0
};

double checked_sharpness(double s, const std::string& what) {
  if (!std::isfinite(s) || s < 0.0) {
    std::ostringstream os;
    os << what << " has sharpness " << s << ": must be finite and >= 0";
    bad_topology(os.str());
  }
  return std::min(s, domain::kInfiniteSharpness);
}

BaseTags base_tags(const domain::TriMesh& base, const std::vector<int>& pinned) {
  const int nv = base.num_vertices();
  auto key = [](int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
  };
  std::unordered_map<uint64_t, int> faces_of_edge;
  for (const domain::Face& t : base.faces)
    for (int k = 0; k < 3; ++k) ++faces_of_edge[key(t[k], t[(k + 1) % 3])];
  std::map<uint64_t, double> edges;  // ordered: the same tags give the same arrays
  for (size_t i = 0; i < base.creases.size(); ++i) {
    const domain::CreaseEdge& c = base.creases[i];
    const std::string what = "crease " + std::to_string(i) + " (" + std::to_string(c.v0) + ", " +
                             std::to_string(c.v1) + ")";
    if (c.v0 < 0 || c.v0 >= nv || c.v1 < 0 || c.v1 >= nv || c.v0 == c.v1)
      bad_topology(what + " does not name two distinct vertices in [0, " + std::to_string(nv) +
                   ")");
    if (!faces_of_edge.count(key(c.v0, c.v1))) bad_topology(what + " is not an edge of the mesh");
    double& s = edges[key(c.v0, c.v1)];
    s = std::max(s, checked_sharpness(c.sharpness, what));
  }
  std::map<int, double> verts;
  for (int v : pinned) verts[v] = domain::kInfiniteSharpness;
  std::map<int, double> user;
  for (size_t i = 0; i < base.corners.size(); ++i) {
    const domain::CornerVertex& c = base.corners[i];
    const std::string what =
        "corner " + std::to_string(i) + " (vertex " + std::to_string(c.v) + ")";
    if (c.v < 0 || c.v >= nv) bad_topology(what + " is outside [0, " + std::to_string(nv) + ")");
    const double s = checked_sharpness(c.sharpness, what);
    verts[c.v] = std::max(verts[c.v], s);
    user[c.v] = std::max(user[c.v], s);
  }
  BaseTags t;
  for (auto [k, s] : edges) {
    // A boundary edge is infinitely sharp by the boundary rule already: no tag needed.
    if (s <= 0.0 || faces_of_edge[k] < 2) continue;
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
    t.crease_pairs.insert(t.crease_pairs.end(), {a, b});
    t.crease_weights.push_back(static_cast<float>(s));
    t.creases.push_back({a, b, s});
  }
  for (auto [v, s] : verts) {
    if (s <= 0.0) continue;
    t.corners.push_back(v);
    t.corner_weights.push_back(static_cast<float>(s));
  }
  for (auto [v, s] : user)  // the sharpness OpenSubdiv uses: max with a pinned corner
    if (s > 0.0) t.corners0.push_back({v, verts[v]});
  return t;
}

}  // namespace

void LoopOptions::validate() const {
  if (num_levels < 1 || num_levels > kMaxLevels)
    throw InvalidOptions("LoopOptions.num_levels = " + std::to_string(num_levels) +
                         ": must be in [1, " + std::to_string(kMaxLevels) + "]");
}

struct LoopRefiner::Impl {
  int num_levels = 1;
  int num_base_vertices = 0;
  std::vector<int> verts_per_face;
  std::vector<int> base_indices;
  std::vector<int> corners;  // pinned boundary corners (one incident face)
  BaseTags tags;             // creases and corners as OpenSubdiv takes them
  // Each level's sharp edges and user corners (inherited as OpenSubdiv refines them).
  std::vector<std::vector<domain::CreaseEdge>> level_creases;
  std::vector<std::vector<domain::CornerVertex>> level_corners;
  std::unique_ptr<Far::TopologyRefiner> refiner;  // refined to L-1, full topology
  std::vector<std::vector<domain::Face>> faces;

  mutable std::mutex mutex;
  // limit_refiners[j]: refined to j with full topology in level j (j < L-1), built lazily.
  mutable std::vector<std::unique_ptr<Far::TopologyRefiner>> limit_refiners;
  mutable std::vector<Eigen::SparseMatrix<double>> steps;  // built together, lazily
  mutable std::vector<std::unique_ptr<Eigen::SparseMatrix<double>>> to_finest;

  std::unique_ptr<Far::TopologyRefiner> make_refiner(int max_level) const {
    Far::TopologyDescriptor desc;
    desc.numVertices = num_base_vertices;
    desc.numFaces = static_cast<int>(verts_per_face.size());
    desc.numVertsPerFace = verts_per_face.data();
    desc.vertIndicesPerFace = base_indices.data();
    desc.numCorners = static_cast<int>(tags.corners.size());
    desc.cornerVertexIndices = tags.corners.empty() ? nullptr : tags.corners.data();
    desc.cornerWeights = tags.corner_weights.empty() ? nullptr : tags.corner_weights.data();
    desc.numCreases = static_cast<int>(tags.crease_weights.size());
    desc.creaseVertexIndexPairs = tags.crease_pairs.empty() ? nullptr : tags.crease_pairs.data();
    desc.creaseWeights = tags.crease_weights.empty() ? nullptr : tags.crease_weights.data();

    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    // Semi-sharp creases lose 1 of sharpness per level (OpenSubdiv's "normal" crease method,
    // also USD's default); kept as the .smr documents it.
    sdc.SetCreasingMethod(Sdc::Options::CREASE_UNIFORM);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    install_callbacks();
    take_osd_errors();
    std::unique_ptr<Far::TopologyRefiner> r(
        Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc)));
    std::string errors = take_osd_errors();
    if (!r)
      bad_topology("rejected by OpenSubdiv: " +
                   (errors.empty() ? std::string("no reason given") : errors));
    if (max_level > 0) {
      Far::TopologyRefiner::UniformOptions uo(max_level);
      uo.fullTopologyInLastLevel = true;
      uo.orderVerticesFromFacesFirst = false;  // parent vertices first, with their indices
      r->RefineUniform(uo);
      errors = take_osd_errors();
      if (!errors.empty()) bad_topology("refinement failed in OpenSubdiv: " + errors);
    }
    return r;
  }

  const Far::TopologyRefiner& limit_refiner(int level) const {
    if (level == num_levels - 1) return *refiner;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = limit_refiners[static_cast<size_t>(level)];
    if (!slot) slot = make_refiner(level);
    return *slot;
  }

  // Level 0: the base's tags; finer levels: OpenSubdiv's inherited edge and vertex sharpness
  // (interior edges only: boundary edges are sharp by the boundary rule; user corners keep
  // their vertex index, pinned boundary corners are not listed).
  void collect_level_tags() {
    level_creases.assign(static_cast<size_t>(num_levels), {});
    level_corners.assign(static_cast<size_t>(num_levels), {});
    level_creases[0] = tags.creases;
    level_corners[0] = tags.corners0;
    for (int l = 1; l < num_levels; ++l) {
      const Far::TopologyLevel& tl = refiner->GetLevel(l);
      auto& ce = level_creases[static_cast<size_t>(l)];
      if (!tags.creases.empty())
        for (int e = 0; e < tl.GetNumEdges(); ++e) {
          const double s = tl.GetEdgeSharpness(e);
          if (!(s > 0.0) || tl.GetEdgeFaces(e).size() < 2) continue;
          Far::ConstIndexArray ev = tl.GetEdgeVertices(e);
          ce.push_back({ev[0], ev[1], s});
        }
      for (const domain::CornerVertex& c : tags.corners0) {
        const double s = tl.GetVertexSharpness(c.v);
        if (s > 0.0) level_corners[static_cast<size_t>(l)].push_back({c.v, s});
      }
    }
  }

  void build_steps() const {  // \pre mutex held
    if (!steps.empty() || num_levels < 2) return;
    Far::StencilTableFactoryReal<double>::Options so;
    so.generateOffsets = true;
    so.generateControlVerts = false;
    so.generateIntermediateLevels = true;
    so.factorizeIntermediateLevels = false;  // level l stencils index level l-1 vertices
    so.maxLevel = static_cast<unsigned>(num_levels - 1);
    take_osd_errors();
    std::unique_ptr<const Far::StencilTableReal<double>> table(
        Far::StencilTableFactoryReal<double>::Create(*refiner, so));
    std::string errors = take_osd_errors();
    if (!table) throw ProcessingError("loop refiner: OpenSubdiv stencil table failed: " + errors);
    const auto& sizes = table->GetSizes();
    const auto& offsets = table->GetOffsets();
    const auto& indices = table->GetControlIndices();
    const auto& weights = table->GetWeights();
    int row0 = 0;
    for (int j = 0; j + 1 < num_levels; ++j) {
      const int rows = refiner->GetLevel(j + 1).GetNumVertices();
      const int cols = refiner->GetLevel(j).GetNumVertices();
      if (row0 + rows > table->GetNumStencils())
        throw ProcessingError("loop refiner: OpenSubdiv stencil table has too few stencils");
      std::vector<Eigen::Triplet<double>> trips;
      for (int r = 0; r < rows; ++r) {
        const int s = row0 + r;
        for (int k = 0; k < sizes[static_cast<size_t>(s)]; ++k) {
          const int at = offsets[static_cast<size_t>(s)] + k;
          const int c = indices[static_cast<size_t>(at)];
          if (c < 0 || c >= cols)
            throw ProcessingError("loop refiner: OpenSubdiv stencil index out of range");
          trips.emplace_back(r, c, weights[static_cast<size_t>(at)]);
        }
      }
      Eigen::SparseMatrix<double> m(rows, cols);
      m.setFromTriplets(trips.begin(), trips.end());
      steps.push_back(std::move(m));
      row0 += rows;
    }
  }
};

LoopRefiner::LoopRefiner(const domain::TriMesh& base, const LoopOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  Impl& m = *impl_;
  m.num_levels = options.num_levels;
  m.num_base_vertices = base.num_vertices();
  m.corners = check_topology(base);
  m.tags = base_tags(base, m.corners);
  m.verts_per_face.assign(base.faces.size(), 3);
  m.base_indices.reserve(3 * base.faces.size());
  for (const domain::Face& f : base.faces)
    m.base_indices.insert(m.base_indices.end(), f.begin(), f.end());
  m.refiner = m.make_refiner(m.num_levels - 1);
  m.limit_refiners.resize(static_cast<size_t>(m.num_levels));
  m.to_finest.resize(static_cast<size_t>(m.num_levels));

  m.faces.resize(static_cast<size_t>(m.num_levels));
  for (int l = 0; l < m.num_levels; ++l) {
    const Far::TopologyLevel& tl = m.refiner->GetLevel(l);
    auto& fl = m.faces[static_cast<size_t>(l)];
    fl.resize(static_cast<size_t>(tl.GetNumFaces()));
    for (int f = 0; f < tl.GetNumFaces(); ++f) {
      Far::ConstIndexArray fv = tl.GetFaceVertices(f);
      if (fv.size() != 3) throw ProcessingError("loop refiner: OpenSubdiv produced a non-triangle");
      fl[static_cast<size_t>(f)] = {fv[0], fv[1], fv[2]};
    }
  }
  m.collect_level_tags();
}

LoopRefiner::~LoopRefiner() = default;
LoopRefiner::LoopRefiner(LoopRefiner&&) noexcept = default;
LoopRefiner& LoopRefiner::operator=(LoopRefiner&&) noexcept = default;

int LoopRefiner::num_levels() const { return impl_->num_levels; }

static void check_level(int level, int num_levels, const char* what) {
  if (level < 0 || level >= num_levels)
    throw InvalidOptions(std::string("loop refiner: ") + what + " level " + std::to_string(level) +
                         " outside [0, " + std::to_string(num_levels - 1) + "]");
}

int LoopRefiner::num_vertices(int level) const {
  check_level(level, impl_->num_levels, "vertex count of");
  return impl_->refiner->GetLevel(level).GetNumVertices();
}
int LoopRefiner::num_faces(int level) const {
  check_level(level, impl_->num_levels, "face count of");
  return impl_->refiner->GetLevel(level).GetNumFaces();
}
int LoopRefiner::num_edges(int level) const {
  check_level(level, impl_->num_levels, "edge count of");
  return impl_->refiner->GetLevel(level).GetNumEdges();
}
const std::vector<domain::Face>& LoopRefiner::faces(int level) const {
  check_level(level, impl_->num_levels, "faces of");
  return impl_->faces[static_cast<size_t>(level)];
}
const std::vector<int>& LoopRefiner::pinned_corners() const { return impl_->corners; }
bool LoopRefiner::has_creases() const {
  return !impl_->tags.creases.empty() || !impl_->tags.corners0.empty();
}
const std::vector<domain::CreaseEdge>& LoopRefiner::creases(int level) const {
  check_level(level, impl_->num_levels, "creases of");
  return impl_->level_creases[static_cast<size_t>(level)];
}
const std::vector<domain::CornerVertex>& LoopRefiner::corners(int level) const {
  check_level(level, impl_->num_levels, "corners of");
  return impl_->level_corners[static_cast<size_t>(level)];
}

static void check_rows(const Eigen::MatrixX3d& m, int expected, int level, const char* what) {
  if (m.rows() != expected)
    throw InvalidInput(std::string("loop refiner: ") + what + " got " + std::to_string(m.rows()) +
                       " control points for level " + std::to_string(level) + ", which has " +
                       std::to_string(expected) + " vertices");
}

domain::TriMesh LoopRefiner::mesh(int level, const Eigen::MatrixX3d& positions) const {
  check_rows(positions, num_vertices(level), level, "mesh");
  domain::TriMesh out;
  out.faces = faces(level);
  out.creases = creases(level);
  out.corners = corners(level);
  out.positions.resize(static_cast<size_t>(positions.rows()));
  for (Eigen::Index i = 0; i < positions.rows(); ++i)
    out.positions[static_cast<size_t>(i)] = positions.row(i).transpose();
  return out;
}

Eigen::MatrixX3d LoopRefiner::refine(int level, const Eigen::MatrixX3d& coarse) const {
  if (level < 0 || level + 1 >= impl_->num_levels)
    throw InvalidOptions("loop refiner: refine from level " + std::to_string(level) +
                         " needs 0 <= level < " + std::to_string(impl_->num_levels - 1));
  check_rows(coarse, num_vertices(level), level, "refine");
  std::vector<P3> src = to_p3(coarse);
  std::vector<P3> dst(static_cast<size_t>(num_vertices(level + 1)));
  Far::PrimvarRefinerReal<double> pr(*impl_->refiner);
  P3* out = dst.data();
  pr.Interpolate(level + 1, src.data(), out);
  return from_p3(dst);
}

Eigen::MatrixX3d LoopRefiner::refine_to(int from_level, int to_level,
                                        const Eigen::MatrixX3d& coarse) const {
  check_level(from_level, impl_->num_levels, "refine_to from");
  check_level(to_level, impl_->num_levels, "refine_to to");
  if (to_level < from_level)
    throw InvalidOptions("loop refiner: refine_to from level " + std::to_string(from_level) +
                         " to coarser level " + std::to_string(to_level));
  check_rows(coarse, num_vertices(from_level), from_level, "refine_to");
  if (from_level == to_level) return coarse;
  Far::PrimvarRefinerReal<double> pr(*impl_->refiner);
  std::vector<P3> src = to_p3(coarse), dst;
  for (int l = from_level; l < to_level; ++l) {
    dst.assign(static_cast<size_t>(num_vertices(l + 1)), P3{});
    P3* out = dst.data();
    pr.Interpolate(l + 1, src.data(), out);
    src.swap(dst);
  }
  return from_p3(src);
}

void LoopRefiner::limit(const Eigen::MatrixX3d& finest, Eigen::MatrixX3d* positions,
                        Eigen::MatrixX3d* normals) const {
  limit_at(impl_->num_levels - 1, finest, positions, normals);
}

void LoopRefiner::limit_at(int level, const Eigen::MatrixX3d& control, Eigen::MatrixX3d* positions,
                           Eigen::MatrixX3d* normals) const {
  check_level(level, impl_->num_levels, "limit at");
  const int nv = num_vertices(level);
  check_rows(control, nv, level, "limit");
  const Far::TopologyRefiner& r = impl_->limit_refiner(level);
  std::vector<P3> src = to_p3(control);
  std::vector<P3> pos(static_cast<size_t>(nv)), t1(static_cast<size_t>(nv)),
      t2(static_cast<size_t>(nv));
  Far::PrimvarRefinerReal<double> pr(r);
  take_osd_errors();
  P3 *out_pos = pos.data(), *out_t1 = t1.data(), *out_t2 = t2.data();
  pr.Limit(src.data(), out_pos, out_t1, out_t2);
  std::string errors = take_osd_errors();
  if (!errors.empty())
    throw ProcessingError("loop refiner: OpenSubdiv limit evaluation failed: " + errors);
  if (positions) *positions = from_p3(pos);
  if (normals) {
    normals->resize(nv, 3);
    std::vector<domain::Vec3> fallback;
    for (int v = 0; v < nv; ++v) {
      const P3& a = t1[static_cast<size_t>(v)];
      const P3& b = t2[static_cast<size_t>(v)];
      domain::Vec3 n =
          domain::Vec3(a.v[0], a.v[1], a.v[2]).cross(domain::Vec3(b.v[0], b.v[1], b.v[2]));
      double len = n.norm();
      if (!(len > 0.0) || !std::isfinite(len)) {
        if (fallback.empty()) fallback = domain::vertex_normals(mesh(level, control));
        n = fallback[static_cast<size_t>(v)];
      } else {
        n /= len;
      }
      normals->row(v) = n.transpose();
    }
  }
}

const Eigen::SparseMatrix<double>& LoopRefiner::step_matrix(int j) const {
  if (j < 0 || j + 1 >= impl_->num_levels)
    throw InvalidOptions("loop refiner: step matrix from level " + std::to_string(j) +
                         " needs 0 <= level < " + std::to_string(impl_->num_levels - 1));
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->build_steps();
  return impl_->steps[static_cast<size_t>(j)];
}

const Eigen::SparseMatrix<double>& LoopRefiner::subdivision_matrix(int j) const {
  check_level(j, impl_->num_levels, "subdivision matrix from");
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mutex);
  m.build_steps();
  const int top = m.num_levels - 1;
  if (!m.to_finest[static_cast<size_t>(top)]) {
    const int n = m.refiner->GetLevel(top).GetNumVertices();
    auto id = std::make_unique<Eigen::SparseMatrix<double>>(n, n);
    id->setIdentity();
    m.to_finest[static_cast<size_t>(top)] = std::move(id);
  }
  for (int l = top - 1; l >= j; --l) {
    auto& slot = m.to_finest[static_cast<size_t>(l)];
    if (slot) continue;
    const auto& finer = *m.to_finest[static_cast<size_t>(l) + 1];
    slot = std::make_unique<Eigen::SparseMatrix<double>>(
        l + 1 == top ? m.steps[static_cast<size_t>(l)]
                     : Eigen::SparseMatrix<double>(finer * m.steps[static_cast<size_t>(l)]));
  }
  return *m.to_finest[static_cast<size_t>(j)];
}

int LoopRefiner::first_neighbor(int level, int v) const {
  check_level(level, impl_->num_levels, "first neighbour at");
  const Far::TopologyLevel& tl = impl_->refiner->GetLevel(level);
  if (v < 0 || v >= tl.GetNumVertices())
    throw InvalidOptions("loop refiner: vertex " + std::to_string(v) + " outside level " +
                         std::to_string(level));
  Far::ConstIndexArray edges = tl.GetVertexEdges(v);
  Far::ConstIndexArray ev = tl.GetEdgeVertices(edges[0]);
  return ev[0] == v ? ev[1] : ev[0];
}

}  // namespace semireg::multires
