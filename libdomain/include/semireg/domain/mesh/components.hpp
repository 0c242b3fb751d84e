#pragma once
//! \file components.hpp
//! Several connected components: split a mesh into its face-connected
//! components so each is cut, flattened and decomposed on its own, and merge the per-component
//! results back into one mesh.
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

//! One connected component of a mesh, with the maps back to the mesh it came from.
struct Component {
  TriMesh mesh;  //!< the component: only its referenced vertices, faces in input order
  std::vector<int> vertex_map;  //!< #V(component): component vertex -> mesh vertex
  std::vector<int> face_map;    //!< #F(component): component face -> mesh face
};

//! Splits `mesh` into its face-connected components, where two faces are connected when they
//! share a vertex (the convention of analyze_topology). Components are ordered by their smallest
//! face index; inside a component vertices keep their relative input order and faces their input
//! order. Unreferenced vertices belong to no component. Colours are carried along.
//! \throw InvalidInput if a face has a vertex index outside [0, #V).
std::vector<Component> split_components(const TriMesh& mesh);

//! Concatenates meshes: vertices and faces of meshes[0], then meshes[1] (indices offset), ...
//! Colours are kept when every non-empty input has them, otherwise dropped.
//! \throw InvalidInput if a face of some input has a vertex index outside that input's range.
TriMesh merge_components(const std::vector<TriMesh>& meshes);

}  // namespace semireg::domain
