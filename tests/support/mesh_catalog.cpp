#include "support/mesh_catalog.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "semireg/domain/core/error.hpp"
#include "support/paths.hpp"

namespace semireg::test {

MeshCatalog::MeshCatalog(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files) {
    CatalogMesh m;
    m.name = p.filename().string();
    m.path = p.string();
    try {
      m.mesh = domain::load_mesh(m.path, &m.report);
      meshes_.push_back(std::move(m));
    } catch (const InvalidInput& e) {
      rejected_.push_back({m.name, m.path, e.what()});
    }
  }
}

namespace {
template <class Pred>
std::vector<const CatalogMesh*> select(const std::vector<CatalogMesh>& all, Pred pred) {
  std::vector<const CatalogMesh*> out;
  for (const CatalogMesh& m : all)
    if (pred(m)) out.push_back(&m);
  return out;
}
}  // namespace

std::vector<const CatalogMesh*> MeshCatalog::closed_genus0() const {
  return select(meshes_, [](const CatalogMesh& m) {
    const auto& t = m.report.topology;
    return t.num_components == 1 && t.num_boundary_loops == 0 && t.genus == 0;
  });
}
std::vector<const CatalogMesh*> MeshCatalog::with_boundary() const {
  return select(meshes_,
                [](const CatalogMesh& m) { return m.report.topology.num_boundary_loops > 0; });
}
std::vector<const CatalogMesh*> MeshCatalog::genus_positive() const {
  return select(meshes_, [](const CatalogMesh& m) { return m.report.topology.genus > 0; });
}
std::vector<const CatalogMesh*> MeshCatalog::several_components() const {
  return select(meshes_, [](const CatalogMesh& m) { return m.report.topology.num_components > 1; });
}
std::vector<const CatalogMesh*> MeshCatalog::small(int max_faces) const {
  return select(meshes_,
                [max_faces](const CatalogMesh& m) { return m.mesh.num_faces() <= max_faces; });
}
const CatalogMesh* MeshCatalog::find(const std::string& name) const {
  for (const CatalogMesh& m : meshes_)
    if (m.name == name) return &m;
  return nullptr;
}
const RejectedMesh* MeshCatalog::find_rejected(const std::string& name) const {
  for (const RejectedMesh& m : rejected_)
    if (m.name == name) return &m;
  return nullptr;
}

const MeshCatalog& catalog() {
  static const MeshCatalog instance(mesh_dir());
  return instance;
}

}  // namespace semireg::test
