#pragma once
// Internal (decompose.cpp): make the decomposition follow the sharp curves of the input.
// Two steps: the regions are split along the patches the sharp curves cut the surface into (so
// every sharp curve that separates patches is a region boundary, which the curve simplification
// keeps), and after the base is built its vertices on a patch boundary are snapped onto the
// sharp curve (exact input edges) and the base edges between patches tagged as creases.
#include <array>
#include <vector>

#include "semireg/domain/decompose/base_mesh.hpp"
#include "semireg/domain/decompose/cut.hpp"
#include "semireg/domain/decompose/quantize.hpp"
#include "semireg/domain/decompose/shape_image.hpp"
#include "semireg/domain/decompose/triangulate.hpp"
#include "semireg/domain/query/creases.hpp"

namespace semireg::domain::detail {

//! Split every region of `regions` by the patch of its pixels' input faces (`input_patch`, per
//! face of the component M1 was cut from): region r becomes one region per patch it covers.
//! Pieces below `min_fraction` of the valid pixels merge into the same-patch neighbour they
//! touch most (blur slivers along a sharp curve); pieces with no such neighbour stay.
//! Labels, face_region, mean_normal, area_3d and region_cluster are all rebuilt.
void split_regions_at_patches(RegionMap& regions, const ShapeImage& image, const CutMesh& cut,
                              const std::vector<int>& input_patch, double min_fraction);

//! The constraint edges of `tri` between regions of two different patches (each region's patch
//! is the majority over its M1 faces, `m1_face_region`): the pieces of the sharp curves the
//! region boundaries follow, which build_base_mesh's angle repair must keep.
std::vector<std::array<int, 2>> sharp_constraint_edges(const PlanarTriangulation& tri,
                                                       const CutMesh& cut,
                                                       const std::vector<int>& m1_face_region,
                                                       const std::vector<int>& input_patch);

//! Snap `base` (built from M1 = `cut` of `input`, with the parametric triangles in the uv frame
//! `uv`) onto the sharp curves and tag its creases and corners: a base vertex whose faces lie in
//! two patches moves to the closest point of a sharp edge between those patches, one in three
//! or more patches to the closest input vertex in all of them; moves longer than `tolerance`
//! are not made (counted as unsnapped). Base edges between faces of two patches whose ends both
//! lie on a sharp curve become creases (the sharpness of the closest sharp edge); vertices with
//! three or more crease / boundary edges corners. `m1_face_region` gives each M1 face's region,
//! which decides each base region's patch (majority). A snap that leaves a face below
//! `min_angle_deg` or turns it over is undone (the base stays valid).
void align_base_to_creases(BaseMesh& base, const TriMesh& input, const CutMesh& cut,
                           const std::vector<Vec2>& uv, const SharpFeatures& sharp,
                           const std::vector<int>& input_patch,
                           const std::vector<int>& m1_face_region, double tolerance,
                           double min_angle_deg, CreaseReport& report);

//! Sharp edges of `input` whose two faces lie in one patch (no region boundary follows them).
int count_unaligned_edges(const TriMesh& input, const SharpFeatures& sharp,
                          const std::vector<int>& input_patch);

}  // namespace semireg::domain::detail
