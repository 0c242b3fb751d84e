#pragma once
//! \file cut_graph.hpp
//! A cut graph for a component of any genus and any number of boundary loops,
//! so that `cut_along_edges` (cut.hpp) turns the component into a topological disk.
//!
//! Construction (tree-cotree, Eppstein 2003; greedy system of loops, Erickson & Whittlesey 2005),
//! on the closed surface S' obtained by collapsing every boundary loop of the component to one
//! node (S' has genus g and no boundary):
//!   1. T: a shortest-path tree of S' (3D edge lengths), rooted at the longest boundary loop's
//!      node, or at the vertex nearest the centroid for a closed component;
//!   2. C: a spanning tree of the dual graph over the edges not in T, built as a maximum spanning
//!      tree for the loop length d(u) + |uv| + d(v), so the 2g edges left over (in neither T nor
//!      crossed by C) close the shortest loops through the root;
//!   3. the graph = those 2g loops (leftover edge + its two tree paths) plus the tree paths from
//!      the root to every boundary node, i.e. shortest paths joining the b boundary loops;
//!   4. prune: repeatedly drop edges at degree-1 nodes that are not boundary nodes.
//! Lifted back to the component (boundary nodes become their loops, which cut_along_edges treats
//! as already cut), the graph H = edges ∪ boundary is connected, has cycle rank 2g + b and a
//! connected complement, so the cut mesh is a disk (Euler characteristic 1, one boundary loop).
//! A closed genus-0 component is cut along the shortest path between the ends of an approximate
//! diameter (the rule of cut_to_disk); a disk needs no cut (empty result).
#include <array>
#include <string>
#include <vector>

#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

struct CutGraphOptions {
  bool shortest_loops = true;  //!< dual tree as a maximum spanning tree by loop length (greedy
                               //!< system of loops); false = breadth-first dual tree (any loops)
  int num_diameter_sweeps =
      2;                  //!< closed genus 0: Dijkstra sweeps for the diameter's ends; [2, 16]
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

struct CutGraphReport {
  int num_vertices = 0;  //!< referenced vertices of the component
  int num_faces = 0;
  int genus = 0;
  int num_boundary_loops = 0;
  int num_loops = 0;           //!< 2g homotopy-basis loops of the tree-cotree step
  int num_boundary_paths = 0;  //!< b - 1 tree paths joining the boundary loops
  int num_cut_edges = 0;       //!< edges returned (interior edges of the component)
  int num_pruned_edges = 0;    //!< edges removed by pruning
  double cut_length = 0.0;     //!< 3D length of the returned edges
  double seconds = 0.0;
  std::vector<std::string> warnings;
  std::string brief() const;
};

//! Chooses the cut graph of one connected component (any genus, any number of boundary loops):
//! interior edges as (vertex, vertex) pairs of `component`, sorted, each edge once, such that
//! cut_along_edges(component, result) is a topological disk. Empty for a disk.
//! \pre one connected, oriented 2-manifold component.
//! \throw InvalidOptions for bad options; InvalidInput if the mesh is empty, has an index out of
//!        range, a repeated vertex in a face, is not an oriented manifold (first offending
//!        element named), has a pinched boundary vertex or several components.
std::vector<std::array<int, 2>> compute_cut_graph(const TriMesh& component,
                                                  const CutGraphOptions& options = {},
                                                  CutGraphReport* report = nullptr);

}  // namespace semireg::domain
