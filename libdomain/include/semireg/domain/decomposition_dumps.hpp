#pragma once
//! \file decomposition_dumps.hpp
//! The `--dump-dir` panels of the regions and curves stages (paper Figure 5 e–h) and the face
//! clustering output. Every file is written atomically (IoError on failure, no partial file).
#include <functional>
#include <string>

#include "semireg/domain/cut.hpp"
#include "semireg/domain/edge_curves.hpp"
#include "semireg/domain/mesh.hpp"
#include "semireg/domain/quantize.hpp"
#include "semireg/domain/shape_image.hpp"

namespace semireg::domain {

//! A distinct, deterministic colour for region `region` (golden-ratio hue walk); grey for -1.
Color region_color(int region);

//! quantized.png: every valid pixel coloured by its K-means cluster centre ((n + 1) / 2),
//! background black. Row y = 0 (smallest v) is the bottom row of the picture.
void write_quantized_png(const std::string& path, const RegionMap& regions);

//! regions.png: a distinct colour per region (region_color), background black.
void write_regions_png(const std::string& path, const RegionMap& regions);

//! curves.png: the regions (dimmed), the curves on top (region curves white, domain boundary
//! yellow, seams cyan), nodes marked (junctions red, boundary nodes magenta), at `scale` × the
//! image resolution (1..8).
void write_curves_png(const std::string& path, const RegionMap& regions,
                      const ShapeImage& image, const CurveNetwork& network, int scale = 2);

//! Maps a uv point to the surface (p^-1, e.g. InverseMap).
using LiftFunction = std::function<Vec3(const Vec2&)>;

//! wireframe.obj: every curve mapped to 3D as an OBJ polyline (`v` records, one `l` record per
//! curve). Points that are M1 vertices (boundary/seam curves, boundary nodes) use the exact
//! vertex position of `cut.mesh`; every other point goes through `lift`. Seam twins are written
//! once (side 0).
void write_wireframe_obj(const std::string& path, const CurveNetwork& network, const CutMesh& cut,
                         const LiftFunction& lift);

//! partition.ply: the INPUT mesh (ascii PLY) with each face coloured by its region
//! (region_color of regions.face_region of an M1 face mapped through cut.input_face).
//! \throw InvalidInput when cut.input_face does not index `input`'s faces.
void write_partition_ply(const std::string& path, const TriMesh& input, const CutMesh& cut,
                         const RegionMap& regions);

}  // namespace semireg::domain
