#pragma once
//! \file edge_curves.hpp
//! Paper §3.3: edge curves between the regions of a quantized shape image (marching squares on
//! the label image, segments linked into curves between junctions), plus the domain boundary
//! and the seams as curves, all in the uv plane of the flat cut mesh M1.
#include <array>
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/quantize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

enum class NodeKind {
  Junction,  //!< three or more regions meet inside the domain (at a cell centre)
  Boundary,  //!< on the domain boundary: a region curve ends here, a seam/boundary
             //!< piece starts, or the twin of such a point on the other seam side
};

//! An end point of curves.
struct CurveNode {
  Vec2 uv = Vec2::Zero();
  NodeKind kind = NodeKind::Junction;
  int cut_vertex = -1;  //!< Boundary nodes: the M1 boundary vertex (uv = its exact uv), else -1
  int twin = -1;        //!< Boundary nodes on a seam: the node at the same input vertex on the
                        //!< other side (itself at a seam tip); -1 otherwise
};

enum class CurveKind {
  RegionBoundary,  //!< between two regions, from marching squares
  DomainBoundary,  //!< a piece of a real mesh boundary (boundary_seam == -1)
  Seam,            //!< a piece of one side of a seam
};

//! One curve of the network: a polyline in uv between two nodes, or a closed loop.
struct EdgeCurve {
  CurveKind kind = CurveKind::RegionBoundary;
  std::vector<Vec2> uv;  //!< polyline; uv.front() = node(from).uv, uv.back() = node(to).uv.
                         //!< Closed curve without node: from = to = -1, front() == back()
  int from = -1;         //!< node index of uv.front(), or -1 (closed, no node)
  int to = -1;           //!< node index of uv.back(), or -1 (closed, no node)
  std::array<int, 2> regions{-1, -1};  //!< region on the left / right walking from -> to in uv
                                       //!< (-1 = outside the domain)
  std::vector<int> cut_vertices;       //!< DomainBoundary / Seam: M1 vertices, uv[i] = uv of
                                       //!< cut_vertices[i] (consecutive along the boundary loop)
  int seam = -1;                       //!< Seam: index into CutMesh::seams
  int seam_side = -1;                  //!< Seam: 0 or 1 (CutMesh::Seam::sides)
  int twin = -1;                       //!< Seam: the curve on the other side over the same input
                  //!< vertices (its cut_vertices map to the same input vertices,
                  //!< possibly in reverse order)
  bool closed() const { return uv.size() > 1 && from == to && uv.front() == uv.back(); }
};

struct CurveNetwork {
  std::vector<CurveNode> nodes;
  std::vector<EdgeCurve> curves;
};

struct EdgeCurvesOptions {
  double seam_match_px = 8.0;   //!< region curves meeting the two sides of a seam at seam
                                //!< points closer than this (pixels, in uv) share one seam
                                //!< point (so no sliver seam piece appears); >= 0
  double merge_nodes_px = 3.0;  //!< two nodes joined by a region curve shorter than this (pixels,
                                //!< in uv) merge into one and the curve is dropped; a boundary
                                //!< node keeps its place, junctions meet at their mean; >= 0
  void validate() const;        //!< throws InvalidOptions naming the field, value and rule
};

struct EdgeCurvesReport {
  int num_nodes = 0;
  int num_junctions = 0;  //!< interior junction nodes (>= 3 regions)
  int num_boundary_nodes = 0;
  int num_region_curves = 0;
  int num_closed_curves = 0;    //!< region curves without a junction
  int num_boundary_curves = 0;  //!< DomainBoundary curves
  int num_seam_curves = 0;
  int num_saddles = 0;         //!< two-label saddle cells resolved by the saddle rule
  int num_dropped_points = 0;  //!< marching-squares points outside the uv domain, dropped
  int num_merged_nodes = 0;    //!< node merges along curves shorter than merge_nodes_px
  int num_dropped_curves = 0;  //!< degenerate region curves dropped (e.g. both ends snapped
                               //!< to one boundary vertex with nothing in between)
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! Extract the curve network of a region map (paper §3.3).
//! Marching squares on the region labels (grid at pixel centres; background and the outside of
//! the image count as label -1); a curve point sits at the middle of each cell edge whose two
//! labels differ. Cells whose corners carry >= 3 labels hold a node at the cell centre: an
//! interior Junction if no corner is -1, otherwise the curve ends on the domain boundary and
//! is snapped to the nearest M1 boundary vertex. Two-label saddles: the smaller region id
//! connects across the cell (background never does). Curves touching -1 (the raster outline)
//! are replaced by the exact boundary loop of M1, split at every boundary node and wherever the
//! boundary edge's seam/side changes; on a seam, each node's twin on the other side is a node.
//! \param uv  #V(M1) uv coordinates (Parameterization::uv).
//! \post every RegionBoundary point lies inside the uv polygon of the boundary loop; every
//! Boundary node is a boundary vertex of M1; Seam curves come in twin pairs.
//! \throw InvalidInput when sizes disagree (regions vs image, uv vs M1).
CurveNetwork extract_edge_curves(const RegionMap& regions, const ShapeImage& image,
                                 const CutMesh& cut, const std::vector<Vec2>& uv,
                                 const EdgeCurvesOptions& options = {},
                                 EdgeCurvesReport* report = nullptr);

}  // namespace semireg::domain
