#pragma once
//! \file topology.hpp
//! Combinatorial facts about a TriMesh: components, boundary loops, Euler characteristic, genus,
//! manifoldness. Used by validation and by every stage that must keep the input's topology.
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct ComponentTopology {
  int num_vertices = 0;
  int num_edges = 0;
  int num_faces = 0;
  int num_boundary_loops = 0;
  int euler_characteristic = 0;  //!< V - E + F
  int genus = 0;                 //!< (2 - chi - b) / 2, for an orientable manifold component
};

struct Topology {
  int num_vertices = 0;  //!< vertices referenced by at least one face
  int num_edges = 0;
  int num_faces = 0;
  int num_components = 0;  //!< face-connected (through shared vertices) components
  int num_boundary_loops = 0;
  int euler_characteristic = 0;
  int genus = 0;                     //!< sum of the per-component genera
  int num_boundary_edges = 0;        //!< edges with exactly one incident face
  int num_nonmanifold_edges = 0;     //!< edges with more than two incident faces
  int num_nonmanifold_vertices = 0;  //!< vertices whose incident faces form more than one fan
  bool oriented = true;              //!< every interior edge used once in each direction
  std::vector<ComponentTopology> components;

  //! Edge-manifold and vertex-manifold.
  bool is_manifold() const { return num_nonmanifold_edges == 0 && num_nonmanifold_vertices == 0; }
};

//! Counts for `mesh` (isolated vertices are not counted). O(F log F). Faces with an index
//! outside [0, #V) are skipped. Boundary loops are counted as the cycle rank of the boundary-edge
//! graph (#boundary edges - #boundary vertices + #its components), which is the number of
//! boundary loops of a manifold and stays meaningful at pinched vertices.
Topology analyze_topology(const TriMesh& mesh);

}  // namespace semireg::domain
