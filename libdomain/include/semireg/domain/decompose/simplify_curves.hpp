#pragma once
//! \file simplify_curves.hpp
//! Paper §3.4: simplify the edge curves of the flat domain into coarse polylines with a
//! Douglas-Peucker variant whose farthest point is chosen in 3D, endpoints fixed.
//!
//! - Seams: the two uv copies of a seam are one 3D curve. They are simplified once, on the chain
//!   of input vertices (exact 3D), and every kept vertex goes to both copies, so the two sides of
//!   the base mesh meet vertex for vertex (stitching is then a merge of known pairs).
//! - Domain-boundary curves are simplified on their M1 vertex chains (exact 3D).
//! - Region curves use p^-1 of their uv points (given by the caller in `position`).
//! - A shortcut that crosses (or overlaps, or duplicates) an already simplified segment in uv is
//!   refined until no conflict remains; when the new segment cannot be refined (it is one input
//!   segment), the older one is refined instead. A bucket grid keeps this near-linear.
//! - A closed curve without junction keeps at least 3 vertices; two curves that simplify to the
//!   same segment (a region with two corners) conflict and are refined.
#include <string>
#include <vector>

#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/mesh/mesh.hpp"

namespace semireg::domain {

enum class SimplifyCurveKind { Region, DomainBoundary, Seam };

//! One edge curve to simplify (a view of the edge-curve network in the form this stage needs).
struct CurveToSimplify {
  SimplifyCurveKind kind = SimplifyCurveKind::Region;
  std::vector<Vec2>
      uv;  //!< #P >= 2 polyline points in uv; closed curves repeat the first point last
  std::vector<Vec3>
      position;  //!< #P points in 3D: p^-1(uv) for region curves, exact M1 positions otherwise
  std::vector<int>
      cut_vertex;        //!< empty, or #P: the M1 vertex at each point (-1 = none); required for
                         //!< DomainBoundary and Seam curves (every point is an M1 boundary vertex)
  int from_node = -1;    //!< junction at uv.front(), -1 for a closed curve without junction
  int to_node = -1;      //!< junction at uv.back()
  int region_left = -1;  //!< region on each side (-1 = outside the domain)
  int region_right = -1;
  int seam = -1;  //!< Seam curves: index into CutMesh::seams
};

struct SimplifyCurvesOptions {
  double epsilon_percent = 1.5;  //!< DP tolerance in 3D, percent of the bounding-box diagonal; > 0
  int max_refinements =
      100000;             //!< cap on conflict refinements (a ProcessingError beyond it); >= 0
  void validate() const;  //!< throws InvalidOptions naming the field, value and rule
};

struct SimplifiedVertex {
  Vec2 uv = Vec2::Zero();
  Vec3 position = Vec3::Zero();  //!< 3D: exact M1 position for boundary vertices, else p^-1(uv)
  int cut_vertex = -1;           //!< M1 vertex (every domain-boundary vertex has one), else -1
  int node = -1;                 //!< junction of the curve network, else -1
};

struct SimplifiedCurve {
  int curve = -1;  //!< index of the input curve
  SimplifyCurveKind kind = SimplifyCurveKind::Region;
  std::vector<int> vertices;  //!< >= 2 indices into SimplifiedNetwork::vertices, in curve order
  int region_left = -1;
  int region_right = -1;
};

//! The simplified polylines. Vertices are shared: a junction (or a boundary M1 vertex) appears
//! once.
struct SimplifiedNetwork {
  std::vector<SimplifiedVertex> vertices;
  std::vector<SimplifiedCurve> curves;  //!< one per input curve, same order
  double epsilon = 0.0;                 //!< the absolute 3D tolerance used
};

struct SimplifyCurvesReport {
  int num_curves = 0;
  int points_before = 0;             //!< sum of input curve points
  int points_after = 0;              //!< vertices of the simplified network
  int num_segments = 0;              //!< simplified segments (seams counted per side)
  int num_conflict_refinements = 0;  //!< splits caused by crossings / overlaps in uv (and reroutes)
  int num_rerouted_ends = 0;         //!< region-curve ends rerouted from their node past a crossing
  int num_collapsed_loops = 0;       //!< node-to-same-node region curves squeezed to their node
  double max_error = 0.0;  //!< largest 3D distance of an input point to its simplified segment
  std::vector<std::string> warnings;
  double seconds = 0.0;
  std::string brief() const;
};

//! Simplify `curves` with the 3D tolerance epsilon_percent * diagonal / 100.
//! \pre curves form a planar network in uv whose input polylines do not cross each other
//!      except at shared endpoints; seam curves reference CutMesh seams through `seam` and
//!      `cut_vertex` (they may be split at junctions differently on the two sides); `diagonal`
//!      is the input's bounding-box diagonal (> 0).
//! \post every input point lies within epsilon (3D) of its simplified segment, unless a
//!      conflict refinement added vertices (which only lowers the error); no two simplified
//!      segments cross, overlap or coincide in uv; both sides of a seam have the same 3D polyline.
//! \throw InvalidInput for malformed curves (sizes, missing cut vertices); ProcessingError when
//!        a crossing cannot be removed (two input segments cross).
SimplifiedNetwork simplify_curves(const std::vector<CurveToSimplify>& curves, const CutMesh& cut,
                                  double diagonal, const SimplifyCurvesOptions& options = {},
                                  SimplifyCurvesReport* report = nullptr);

}  // namespace semireg::domain
