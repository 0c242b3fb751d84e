#pragma once
// The mesh catalog: every file in data/meshes loaded once per test process through load_mesh,
// sorted into named groups computed from the validation report (nothing hard-coded), so tests can
// iterate e.g. `for (const auto* m : catalog().closed_genus0())`.
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"
#include "semireg/domain/mesh/validate.hpp"

namespace semireg::test {

struct CatalogMesh {
  std::string name;  //!< file name, e.g. "bunny00.off"
  std::string path;
  domain::TriMesh mesh;  //!< after validate_and_repair
  domain::ValidationReport report;
};

struct RejectedMesh {
  std::string name;
  std::string path;
  std::string message;  //!< the InvalidInput message
};

class MeshCatalog {
 public:
  //! Loads every .obj/.off/.ply/.stl of `dir` (sorted by name).
  explicit MeshCatalog(const std::string& dir);

  const std::vector<CatalogMesh>& all() const { return meshes_; }     //!< every mesh that loads
  const std::vector<RejectedMesh>& bad() const { return rejected_; }  //!< every mesh rejected
  std::vector<const CatalogMesh*> closed_genus0() const;   //!< 1 component, no boundary, genus 0
  std::vector<const CatalogMesh*> with_boundary() const;   //!< at least one boundary loop
  std::vector<const CatalogMesh*> genus_positive() const;  //!< total genus > 0
  std::vector<const CatalogMesh*> several_components() const;  //!< more than one component
  //! Meshes with at most `max_faces` faces (for tests that are slow per mesh).
  std::vector<const CatalogMesh*> small(int max_faces) const;
  //! nullptr if `name` did not load.
  const CatalogMesh* find(const std::string& name) const;
  const RejectedMesh* find_rejected(const std::string& name) const;
  std::size_t num_files() const { return meshes_.size() + rejected_.size(); }

 private:
  std::vector<CatalogMesh> meshes_;
  std::vector<RejectedMesh> rejected_;
};

//! The catalog over data/meshes, loaded on first use and cached for the process.
const MeshCatalog& catalog();

}  // namespace semireg::test
