#pragma once
//! \file cut.hpp
//! Paper §3.1: cut a mesh component to a topological disk M1, keeping the cut as seams.
//!
//! Any topology: the cut is a *cut graph* (a set of input edges). `cut_along_edges` turns any
//! cut graph into the cut mesh and its seams; the stage `cut_to_disk` only chooses the graph:
//! nothing on a disk, a shortest path (or a tree of them) on a closed genus-0 component, and the
//! tree-cotree cut graph of cut_graph.hpp for genus > 0 or several boundary loops. Seams are the
//! chains of the graph between its nodes (graph vertices of degree != 2 or on the input
//! boundary), each appearing twice on the disk boundary.
#include <array>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

//! One 3D curve of the input that appears twice on the boundary of the flat domain.
struct Seam {
  std::vector<int> input_vertices;  //!< the curve, as input-vertex indices, in order
  std::array<std::vector<int>, 2>
      sides;  //!< cut-mesh vertex chains; sides[s][i] copies input_vertices[i]
  //!< sides[0] is the copy whose boundary edges run along input_vertices in the boundary-loop
  //!< direction, sides[1] the one traversed backwards (the loop meets it from its end).
};

//! The cut mesh M1 of one connected component: a topological disk.
struct CutMesh {
  TriMesh mesh;                    //!< M1 (same orientation as the input)
  std::vector<int> input_vertex;   //!< #V(M1): the input vertex each cut vertex came from
  std::vector<int> input_face;     //!< #F(M1): the input face each cut face came from
  std::vector<int> boundary;       //!< the disk's boundary loop: cut-mesh vertices in order;
                                   //!< counter-clockwise (interior on the left, the order of the
                                   //!< boundary faces' halfedges)
  std::vector<int> boundary_seam;  //!< per boundary edge (boundary[i], boundary[i+1 mod n]):
                                   //!< the seam it belongs to, or -1 for a real boundary edge
  std::vector<Seam> seams;

  // Which seam side each boundary edge is on, and where.
  std::vector<int>
      boundary_seam_side;  //!< per boundary edge: 0/1 = which side of its seam, -1 = real boundary
  std::vector<int>
      boundary_seam_index;     //!< per boundary edge: i such that the edge joins
                               //!< sides[s][i] and sides[s][i+1] of its seam, -1 = real boundary
  int num_input_vertices = 0;  //!< #V of the component the cut was made on

  int num_boundary_edges() const { return static_cast<int>(boundary.size()); }
  //! The boundary edge i as (cut vertex, next cut vertex) in loop order.
  std::array<int, 2> boundary_edge(int i) const {
    return {boundary[i], boundary[(i + 1) % boundary.size()]};
  }
};

//! How a closed genus-0 component is cut.
enum class ClosedCut {
  diameter_path,  //!< shortest edge path between the two ends of an approximate diameter
};

struct CutOptions {
  ClosedCut closed_cut = ClosedCut::diameter_path;  //!< cut-path rule for closed genus-0 components
  int num_diameter_sweeps = 2;  //!< Dijkstra sweeps approximating the diameter's ends; in [2, 16]
  int num_extremities = 2;      //!< closed genus 0: the cut is a tree of shortest paths joining
                                //!< this many far-apart vertices (2 = the diameter path, then
                                //!< farthest-point sampling); in [2, 64]
  void validate() const;        //!< throws InvalidOptions naming the field, value and rule
};

struct CutReport {
  int num_input_vertices = 0;
  int num_input_faces = 0;
  int num_boundary_loops = 0;  //!< of the input component
  int genus = 0;               //!< of the input component
  int num_cut_edges = 0;       //!< edges of the cut graph (0 for a disk)
  double cut_length = 0.0;     //!< 3D length of the cut graph
  int num_seams = 0;
  int num_cut_vertices = 0;       //!< #V(M1)
  int num_boundary_vertices = 0;  //!< length of M1's boundary loop
  double seconds = 0.0;
  std::vector<std::string> warnings;
  std::string brief() const;
};

//! Stage 1 (paper §3.1): cut `component` to a topological disk.
//! A component with one boundary loop (a disk) is used as is: M1 = the mesh, identity maps, no
//! seams, boundary_seam all -1. A closed genus-0 component is cut along the shortest edge path
//! between the ends of an approximate diameter (double Dijkstra sweep), which becomes one seam;
//! with num_extremities > 2, the farthest vertex from the cut so far is joined to it by its
//! shortest path, repeatedly (a tree: one seam per branch). Any other genus or number of
//! boundary loops is cut along compute_cut_graph's graph (cut_graph.hpp).
//! \pre one connected, oriented 2-manifold component (what validation guarantees).
//! \throw InvalidInput if the mesh is empty, not oriented/manifold, has several components or a
//!        pinched boundary vertex. \throw ProcessingError if no cut path or cut graph exists.
CutMesh cut_to_disk(const TriMesh& component, const CutOptions& options = {},
                    CutReport* report = nullptr);

//! Cut `component` along the undirected edges `cut_edges` (pairs of input vertex indices, each
//! an edge of the mesh; real boundary edges are ignored) and build M1 with its seams.
//! Every vertex is split into one copy per fan wedge between cut/boundary edges. Vertex copies
//! keep the input order: the first copy of the k-th referenced input vertex is cut vertex k;
//! extra copies follow. Faces keep their order (input_face[f] = f).
//! \throw InvalidInput if an edge is not in the mesh or the mesh is not an oriented manifold.
//! \throw ProcessingError if the result is not a topological disk (one boundary loop, chi = 1).
CutMesh cut_along_edges(const TriMesh& component, const std::vector<std::array<int, 2>>& cut_edges);

//! Cut augmentation (Gu, Gortler, Hoppe 2002): the cut of `cut` (its seams' input edges) plus the
//! shortest edge path (3D lengths) from input vertex `from` to the nearest input vertex on the
//! disk boundary of `cut`, cut again with cut_along_edges (still a disk: the path is a slit).
//! `*path_length` (optional) receives the path's 3D length.
//! \throw InvalidInput if `from` is out of range or already on the disk boundary.
CutMesh augment_cut(const TriMesh& component, const CutMesh& cut, int from,
                    double* path_length = nullptr);

//! Checks the invariants of a CutMesh (sizes, maps, boundary loop, seams pair up vertex for
//! vertex through input_vertex, disk topology). Returns an empty string if all hold, else the
//! first violated one. Used by tests and as a debug guard by later stages.
std::string check_cut_mesh(const CutMesh& cut);

}  // namespace semireg::domain
