#pragma once
//! \file cut.hpp
//! Paper §3.1: cut a mesh component to a topological disk M1, keeping the cut as seams.
//! (Owner: decomposition stage 1. Fields may be added; the ones below are relied on downstream.)
#include <array>
#include <vector>

#include "semireg/domain/mesh.hpp"

namespace semireg::domain {

//! One 3D curve of the input that appears twice on the boundary of the flat domain.
struct Seam {
  std::vector<int> input_vertices;           //!< the curve, as input-vertex indices, in order
  std::array<std::vector<int>, 2> sides;     //!< cut-mesh vertex chains; sides[s][i] copies input_vertices[i]
};

//! The cut mesh M1 of one connected component: a topological disk.
struct CutMesh {
  TriMesh mesh;                    //!< M1 (same orientation as the input)
  std::vector<int> input_vertex;   //!< #V(M1): the input vertex each cut vertex came from
  std::vector<int> input_face;     //!< #F(M1): the input face each cut face came from
  std::vector<int> boundary;       //!< the disk's boundary loop: cut-mesh vertices in order
  std::vector<int> boundary_seam;  //!< per boundary edge (boundary[i], boundary[i+1 mod n]):
                                   //!< the seam it belongs to, or -1 for a real boundary edge
  std::vector<Seam> seams;
};

}  // namespace semireg::domain
